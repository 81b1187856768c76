#include "store/auth.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>
#include <time.h>

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/rand.h>

#include "notation/text.h"

#define TOKEN_PREFIX "zt_"
#define TOKEN_BYTES 32
#define NAME_MAX_LEN 64

int auth_digest(const void *data, size_t n, uint8_t out[AUTH_HASH_LEN])
{
    unsigned int len = 0;

    return EVP_Digest(data, n, out, &len, EVP_sha256(), NULL) == 1 && len == AUTH_HASH_LEN ? 0 : -EIO;
}

static int hash_token(const char *token, uint8_t hash[AUTH_HASH_LEN])
{
    return auth_digest(token, strlen(token), hash);
}

int auth_idem_key_valid(const char *key)
{
    size_t n = key ? strlen(key) : 0;

    return n >= 1 && n <= 64 &&
           strspn(key, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_.:") == n;
}

void auth_moment(long long seconds, char out[AUTH_MOMENT_LEN])
{
    time_t t = time(NULL) + (time_t)seconds;
    struct tm tm;

    strftime(out, AUTH_MOMENT_LEN, "%Y-%m-%dT%H:%M:%SZ", gmtime_r(&t, &tm));
}

int auth_token_create(struct store *st, const char *name, const char *expires,
                      char out[AUTH_TOKEN_MAX])
{
    static const char hex[] = "0123456789abcdef";
    uint8_t raw[TOKEN_BYTES], hash[AUTH_HASH_LEN];
    char *p = out + strlen(TOKEN_PREFIX);
    int rc;

    if (!name || !*name || strlen(name) > NAME_MAX_LEN || !text_valid(name))
        return -EINVAL;
    if (RAND_bytes(raw, sizeof(raw)) != 1)
        return -EIO;
    memcpy(out, TOKEN_PREFIX, strlen(TOKEN_PREFIX));
    for (size_t i = 0; i < sizeof(raw); i++) {
        *p++ = hex[raw[i] >> 4];
        *p++ = hex[raw[i] & 15];
    }
    *p = '\0';
    OPENSSL_cleanse(raw, sizeof(raw));
    rc = hash_token(out, hash);
    if (rc == 0)
        rc = store_token_put(st, name, hash, expires);
    if (rc < 0)
        OPENSSL_cleanse(out, AUTH_TOKEN_MAX);
    return rc;
}

/* Folds every stored hash into *found without stopping at a match, so the
 * time taken does not tell how far a guess got. */
struct match {
    uint8_t hash[AUTH_HASH_LEN];
    int found, expired;
    int64_t id;
};

static int compare(void *ctx, int64_t id, const uint8_t *hash, int expired)
{
    struct match *m = ctx;
    int same = CRYPTO_memcmp(m->hash, hash, AUTH_HASH_LEN) == 0;

    m->found |= same;
    m->id = same ? id : m->id;
    m->expired = same ? expired : m->expired;
    return 0;
}

int auth_check(struct store *st, const char *authorization)
{
    struct match m = {.found = 0};
    const char *token;
    int rc;

    if (!authorization || strncasecmp(authorization, "Bearer ", 7) != 0)
        return -EACCES;
    token = authorization + 7;
    while (*token == ' ')
        token++;
    if (!*token)
        return -EACCES;
    rc = hash_token(token, m.hash);
    if (rc == 0)
        rc = store_token_each(st, compare, &m);
    if (rc == 0 && m.found && m.expired)
        return -EKEYEXPIRED; /* not a use: last_used stays */
    if (rc == 0 && m.found)
        rc = store_token_used(st, m.id);
    if (rc < 0)
        return rc;
    return m.found ? 0 : -EPERM;
}
