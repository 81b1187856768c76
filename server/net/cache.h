/* cache: a bounded, thread-safe LRU of response blobs (with their gzip
 * form and ETag) by string key, for answers that are costly to build and
 * the same every time: motions, sequences. Keys carry the revisions they
 * were built from, so a changed sign or avatar simply misses. */
#ifndef ZHEST_CACHE_H
#define ZHEST_CACHE_H

#include <stddef.h>
#include <stdint.h>

#include "net/blob.h"

struct cache;

struct cache_stats {
    size_t entries;
    size_t bytes;
    uint64_t hits;
    uint64_t misses;
    uint64_t evictions;
};

/* A cache holding at most max_bytes of blobs (plain + gzip + key). On
 * success *out is owned by the caller (cache_free). Returns 0 or -ENOMEM. */
int cache_new(size_t max_bytes, struct cache **out);

/* Drops every entry's reference and frees the cache. NULL is fine. */
void cache_free(struct cache *c);

/* A new reference to the blob under key (the caller unrefs it), or NULL. */
struct blob *cache_get(struct cache *c, const char *key);

/* Stores b under key, taking a reference of its own, replacing what was
 * there and evicting the least recently used entries beyond the budget.
 * A blob larger than the whole budget is not kept. Returns 0 or -ENOMEM. */
int cache_put(struct cache *c, const char *key, struct blob *b);

void cache_get_stats(struct cache *c, struct cache_stats *out);

#endif
