/* blob: immutable response bodies with their gzip form and ETag (see
 * blob.h). */
#include "net/blob.h"

#include <errno.h>
#include <limits.h>
#include <pthread.h>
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
    int level;            /* of the gzip form, 0 for none */
    atomic_int gz_made;   /* 1 once gz and gz_len are final (release) */
    pthread_mutex_t lock; /* held while the gzip form is made */
    void *gz;             /* NULL when not made, not asked for or not smaller */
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

static pthread_key_t quick_key;
static pthread_once_t quick_once = PTHREAD_ONCE_INIT;
static int quick_ok;

static void quick_free(void *z)
{
    deflateEnd(z);
    free(z);
}

static void quick_init(void)
{
    quick_ok = pthread_key_create(&quick_key, quick_free) == 0;
}

/* This thread's stream at BLOB_GZIP_QUICK, reset and owned by the thread
 * (freed when it ends); NULL when it cannot be had. Answers are compressed
 * with it rather than a stream made anew: deflateInit2's allocations and
 * the faults of their fresh pages took 0.145 ms, deflating a ten-word
 * sentence 0.2 ms. */
static z_stream *quick_stream(void)
{
    z_stream *z;

    pthread_once(&quick_once, quick_init);
    if (!quick_ok)
        return NULL;
    z = pthread_getspecific(quick_key);
    if (z)
        return deflateReset(z) == Z_OK ? z : NULL;
    z = calloc(1, sizeof *z);
    if (!z)
        return NULL;
    if (deflateInit2(z, BLOB_GZIP_QUICK, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
        free(z);
        return NULL;
    }
    if (pthread_setspecific(quick_key, z) != 0) {
        quick_free(z);
        return NULL;
    }
    return z;
}

/* Compresses data in the gzip format at zlib level 1..9. On success *out
 * (malloc'd, owned by the caller) holds *outlen bytes. Returns 0, -ENOMEM,
 * or -EFBIG when the result would not be smaller than the input (then *out
 * is NULL). */
static int gzip_make(const void *data, size_t len, int level, void **out, size_t *outlen)
{
    z_stream own = {0};
    z_stream *z = level == BLOB_GZIP_QUICK ? quick_stream() : NULL;
    unsigned char *buf = NULL, *fit;
    int rc = -ENOMEM;

    *out = NULL;
    if (len > UINT_MAX)
        return -EFBIG;
    if (!z) {
        z = &own;
        if (deflateInit2(z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
            return -ENOMEM;
    }
    z->avail_out = (uInt)deflateBound(z, (uLong)len);
    buf = malloc(z->avail_out);
    if (!buf)
        goto out;
    z->next_in = (Bytef *)data;
    z->avail_in = (uInt)len;
    z->next_out = buf;
    if (deflate(z, Z_FINISH) != Z_STREAM_END)
        goto out;
    rc = -EFBIG;
    if (z->total_out >= len)
        goto out;
    /* The bound is about the input's size; the cache counts gz_len. */
    fit = realloc(buf, z->total_out);
    *out = fit ? fit : buf;
    *outlen = z->total_out;
    buf = NULL;
    rc = 0;
out:
    if (z == &own)
        deflateEnd(z);
    free(buf);
    return rc;
}

/* Makes b's gzip form if it was asked for and is not made yet: once, by
 * the first thread to need it, while the others wait for it. A failure
 * leaves the blob without one (served as it is). */
static void gzip_once(const struct blob *cb)
{
    struct blob *b = (struct blob *)cb; /* made once, then immutable */

    if (!b->level || atomic_load_explicit(&b->gz_made, memory_order_acquire))
        return;
    pthread_mutex_lock(&b->lock);
    if (!atomic_load_explicit(&b->gz_made, memory_order_relaxed)) {
        if (gzip_make(b->data, b->len, b->level, &b->gz, &b->gz_len) < 0)
            b->gz = NULL;
        atomic_store_explicit(&b->gz_made, 1, memory_order_release);
    }
    pthread_mutex_unlock(&b->lock);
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
    atomic_init(&b->gz_made, 0);
    b->level = gzip;
    rc = etag_make(data, len, b->name, b->etag, b->etag_gz);
    if (rc == 0 && pthread_mutex_init(&b->lock, NULL) != 0)
        rc = -ENOMEM;
    if (rc < 0)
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
    pthread_mutex_destroy(&b->lock);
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
    gzip_once(b);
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
    if (gz)
        gzip_once(b);
    *len = gz ? b->gz_len : b->len;
    return gz ? b->gz : b->data;
}
