/* blob: an immutable response body shared between requests (a GLB, a
 * cached answer, a static file): its gzip form and its ETag are computed
 * once, at creation. Reference-counted, safe to use from every thread. The
 * HTTP layer sends blobs; the cache keeps them. */
#ifndef ZHEST_BLOB_H
#define ZHEST_BLOB_H

#include <stddef.h>

struct blob;

/* Gzip levels for blob_new: the best for bodies that live long (the
 * GLB, the avatar), the quickest for answers made on a request (a
 * ten-word sentence: a quarter less time than level 3 for 4 to 7% more
 * bytes). */
#define BLOB_GZIP_BEST 9
#define BLOB_GZIP_QUICK 1

/* Creates a blob from `data`, taking ownership of it (freed with free()).
 * `gzip` is the level (1..9) of a gzip form kept beside it, 0 for none. On
 * success *out holds one reference. Returns 0, -EINVAL or -ENOMEM. */
int blob_new(const char *content_type, void *data, size_t len, int gzip, struct blob **out);
void blob_ref(struct blob *b);
void blob_unref(struct blob *b);
size_t blob_size(const struct blob *b);
size_t blob_gzip_size(const struct blob *b); /* 0 without gzip */

const char *blob_type(const struct blob *b);
/* The quoted ETag of the identity form (gz 0) or of the gzip form (gz 1). */
const char *blob_etag(const struct blob *b, int gz);
/* The identity form's content address: 32 hex digits of its SHA-256, the
 * same for the same bytes in every run. */
const char *blob_name(const struct blob *b);
/* The bytes of the identity form (gz 0) or of the gzip form (gz 1, which
 * must exist); owned by the blob. */
const void *blob_bytes(const struct blob *b, int gz, size_t *len);

#endif
