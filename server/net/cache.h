/* cache: a bounded, thread-safe LRU of response blobs (with their gzip
 * form and ETag), for answers that are costly to build and the same every
 * time: motions, sequences. An entry's key is the SHA-256 of what the
 * answer depends on (the normalised request, the avatar's and the
 * dictionary's revisions), written field by field with cache_key_*: a key
 * of any length is kept whole, so two requests never share an entry
 * unless they say the same thing. */
#ifndef ZHEST_CACHE_H
#define ZHEST_CACHE_H

#include <stddef.h>
#include <stdint.h>

#include "net/blob.h"

#define CACHE_KEY_BYTES 32

struct cache;

struct cache_key {
    unsigned char b[CACHE_KEY_BYTES];
};

/* A key being written: begin, add fields, end. */
struct cache_keyer {
    struct evp_md_ctx_st *md;
    int failed;
};

struct cache_stats {
    size_t entries;
    size_t bytes;
    uint64_t hits;
    uint64_t misses;
    uint64_t evictions;
};

/* Starts a key. Returns 0 or -ENOMEM (then end fails too). */
int cache_key_begin(struct cache_keyer *k);
/* Adds one field: its length, then its bytes, so that the fields "ab","c"
 * and "a","bc" give different keys. A NULL string is a field of its own,
 * unlike "". */
void cache_key_bytes(struct cache_keyer *k, const void *data, size_t len);
void cache_key_str(struct cache_keyer *k, const char *s);
void cache_key_int(struct cache_keyer *k, long long v);
/* Finishes the key into *out and releases k. Returns 0 or -ENOMEM. */
int cache_key_end(struct cache_keyer *k, struct cache_key *out);

/* A cache holding at most max_bytes of blobs (plain + gzip + entry). On
 * success *out is owned by the caller (cache_free). Returns 0 or -ENOMEM. */
int cache_new(size_t max_bytes, struct cache **out);

/* Drops every entry's reference and frees the cache. NULL is fine. */
void cache_free(struct cache *c);

/* A new reference to the blob under key (the caller unrefs it), or NULL. */
struct blob *cache_get(struct cache *c, const struct cache_key *key);

/* Stores b under key, taking a reference of its own, replacing what was
 * there and evicting the least recently used entries beyond the budget.
 * A blob larger than the whole budget is not kept. Returns 0 or -ENOMEM. */
int cache_put(struct cache *c, const struct cache_key *key, struct blob *b);

void cache_get_stats(struct cache *c, struct cache_stats *out);

#endif
