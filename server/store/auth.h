/* auth: API tokens for authoring. A token is made from 32 random bytes,
 * shown once, and only its SHA-256 is stored; a presented token is hashed
 * and compared with every stored hash in constant time. */
#ifndef ZHEST_AUTH_H
#define ZHEST_AUTH_H

#include <stddef.h>
#include <stdint.h>

#include "store/store.h"

#define AUTH_TOKEN_MAX 80 /* "zt_" + 64 hex digits + NUL, with room */
#define AUTH_HASH_LEN 32

/* Makes a new token called name (1..64 bytes of UTF-8), valid until
 * `expires` (ISO 8601 UTC as auth_moment writes it; NULL: never), and
 * stores its hash. The token is written to out (NUL-terminated) and is not
 * kept. Returns 0, -EINVAL for a bad name, or another negative error code. */
int auth_token_create(struct store *st, const char *name, const char *expires,
                      char out[AUTH_TOKEN_MAX]);

/* The moment `seconds` from now as ISO 8601 UTC, "YYYY-MM-DDTHH:MM:SSZ",
 * into out (AUTH_MOMENT_LEN bytes). */
#define AUTH_MOMENT_LEN 21
void auth_moment(long long seconds, char out[AUTH_MOMENT_LEN]);

/* Checks an Authorization header value ("Bearer <token>") and records the
 * token's use. Returns 0 for a stored token that has not expired, -EACCES
 * when there is no bearer token at all and -EKEYEXPIRED for one that has
 * expired (answer 401 to both), -EPERM for a token that is not known
 * (answer 403), or -EIO. */
int auth_check(struct store *st, const char *authorization);

/* An Idempotency-Key as zhestd takes it: 1 to 64 of A-Z a-z 0-9 - _ . : */
int auth_idem_key_valid(const char *key);

/* SHA-256 of len bytes at data into out. Returns 0 or -EIO. */
int auth_digest(const void *data, size_t len, uint8_t out[AUTH_HASH_LEN]);

#endif
