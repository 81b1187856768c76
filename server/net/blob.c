/* blob: immutable response bodies with their gzip form and ETag (see
 * blob.h). */
#include "net/blob.h"

#include <errno.h>
#include <limits.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <openssl/evp.h>
#include <zlib.h>

#define ETAG_HEX 32 /* SHA-256 truncated to 128 bits */
#define ETAG_LEN (ETAG_HEX + 6) /* quotes, "-gz", NUL */

struct blob {
    atomic_uint refs;
    void *data;
    size_t len;
    void *gz; /* NULL when not kept or not smaller */
    size_t gz_len;
    char etag[ETAG_LEN];
    char etag_gz[ETAG_LEN];
    char name[ETAG_HEX + 1];
    char type[]; /* content type */
};

/* Writes the hex digits of data's digest into digits, its quoted strong
 * ETag into etag and its gzip twin into etag_gz. Returns 0 or -ENOMEM. */
static int etag_make(const void *data, size_t len, char digits[ETAG_HEX + 1], char etag[ETAG_LEN],
                     char etag_gz[ETAG_LEN])
{
    static const char hex[] = "0123456789abcdef";
    unsigned char md[EVP_MAX_MD_SIZE];

    if (!EVP_Digest(data, len, md, NULL, EVP_sha256(), NULL))
        return -ENOMEM;
    for (int i = 0; i < ETAG_HEX / 2; i++) {
        digits[2 * i] = hex[md[i] >> 4];
        digits[2 * i + 1] = hex[md[i] & 15];
    }
    digits[ETAG_HEX] = '\0';
    snprintf(etag, ETAG_LEN, "\"%s\"", digits);
    snprintf(etag_gz, ETAG_LEN, "\"%s-gz\"", digits);
    return 0;
}

/* Compresses data in the gzip format at zlib level 1..9. On success *out
 * (malloc'd, owned by the caller) holds *outlen bytes. Returns 0, -ENOMEM,
 * or -EFBIG when the result would not be smaller than the input (then *out
 * is NULL). */
static int gzip_make(const void *data, size_t len, int level, void **out, size_t *outlen)
{
    z_stream z = {0};
    unsigned char *buf = NULL;
    int rc = -ENOMEM;

    *out = NULL;
    if (len > UINT_MAX)
        return -EFBIG;
    if (deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        return -ENOMEM;
    z.avail_out = (uInt)deflateBound(&z, (uLong)len);
    buf = malloc(z.avail_out);
    if (!buf)
        goto out;
    z.next_in = (Bytef *)data;
    z.avail_in = (uInt)len;
    z.next_out = buf;
    if (deflate(&z, Z_FINISH) != Z_STREAM_END)
        goto out;
    rc = -EFBIG;
    if (z.total_out >= len)
        goto out;
    *out = buf;
    *outlen = z.total_out;
    buf = NULL;
    rc = 0;
out:
    deflateEnd(&z);
    free(buf);
    return rc;
}

int blob_new(const char *content_type, void *data, size_t len, int gzip, struct blob **out)
{
    size_t tlen = strlen(content_type) + 1;
    struct blob *b = NULL;
    int rc = -EINVAL;

    if (gzip < 0 || gzip > 9)
        goto fail;
    rc = -ENOMEM;
    b = calloc(1, sizeof *b + tlen);
    if (!b)
        goto fail;
    memcpy(b->type, content_type, tlen);
    b->data = data;
    b->len = len;
    atomic_init(&b->refs, 1);
    rc = etag_make(data, len, b->name, b->etag, b->etag_gz);
    if (rc < 0)
        goto fail;
    rc = gzip ? gzip_make(data, len, gzip, &b->gz, &b->gz_len) : 0;
    if (rc < 0 && rc != -EFBIG)
        goto fail;
    *out = b;
    return 0;
fail:
    free(b);
    free(data);
    return rc;
}

void blob_ref(struct blob *b)
{
    atomic_fetch_add_explicit(&b->refs, 1, memory_order_relaxed);
}

void blob_unref(struct blob *b)
{
    if (!b || atomic_fetch_sub_explicit(&b->refs, 1, memory_order_acq_rel) != 1)
        return;
    free(b->data);
    free(b->gz);
    free(b);
}

size_t blob_size(const struct blob *b)
{
    return b->len;
}

size_t blob_gzip_size(const struct blob *b)
{
    return b->gz ? b->gz_len : 0;
}

const char *blob_type(const struct blob *b)
{
    return b->type;
}

const char *blob_etag(const struct blob *b, int gz)
{
    return gz ? b->etag_gz : b->etag;
}

const char *blob_name(const struct blob *b)
{
    return b->name;
}

const void *blob_bytes(const struct blob *b, int gz, size_t *len)
{
    *len = gz ? b->gz_len : b->len;
    return gz ? b->gz : b->data;
}
