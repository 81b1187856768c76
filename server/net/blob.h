/* blob: an immutable response body shared between requests (a GLB, a
 * cached answer, a static file): its ETag is computed at creation, its
 * gzip form once, the first time it is asked for (blob_gzip_size or
 * blob_bytes with gz 1), so that a daemon whose GLB nobody fetches
 * compressed never compresses it. Reference-counted, safe to use from every
 * thread. The HTTP layer sends blobs; the cache keeps them. */
#ifndef ZHEST_BLOB_H
#define ZHEST_BLOB_H

#include <stddef.h>

struct blob;

/* Gzip levels for blob_new. Bodies that live long (the GLB, the avatar,
 * static files): zlib's default 6, since 9 took 2.4 times as long on the
 * 14.4 MB plain GLB (1,088 against 462 ms) for 0.3% fewer bytes and 3.3
 * times on the 0.81 MB compressed one for 0.6%. Answers made on a request
 * (a ten-word sentence, 126 KB of JSON or 99 KB binary): 1, the fastest
 * with LZ77; 2 saved 4.5% of the JSON's gzip bytes (1% of the binary's)
 * for 31% more time, 3 6.4% for 68%. */
#define BLOB_GZIP_LASTING 6
#define BLOB_GZIP_QUICK 1

/* Creates a blob from `data`, taking ownership of it (freed with free()).
 * `gzip` is the level (1..9) of a gzip form kept beside it once made, 0
 * for none. On success *out holds one reference. Returns 0, -EINVAL or
 * -ENOMEM. */
int blob_new(const char *content_type, void *data, size_t len, int gzip, struct blob **out);
void blob_ref(struct blob *b);
void blob_unref(struct blob *b);
size_t blob_size(const struct blob *b);
/* The gzip form's size, made now if it was not yet; 0 without gzip (none
 * asked, none smaller than the body, or no memory to make it). */
size_t blob_gzip_size(const struct blob *b);

const char *blob_type(const struct blob *b);
/* The quoted ETag of the identity form (gz 0) or of the gzip form (gz 1). */
const char *blob_etag(const struct blob *b, int gz);
/* The identity form's content address: 32 hex digits of its SHA-256, the
 * same for the same bytes in every run. */
const char *blob_name(const struct blob *b);
/* The bytes of the identity form (gz 0) or of the gzip form (gz 1, which
 * blob_gzip_size must have found); owned by the blob. */
const void *blob_bytes(const struct blob *b, int gz, size_t *len);

#endif
