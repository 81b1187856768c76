#include "net/cache.h"

#include <errno.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#define CACHE_BUCKETS 1024

struct entry {
    char *key;
    struct blob *blob;
    size_t bytes;
    struct entry *next_in_bucket;
    struct entry *newer, *older; /* the LRU list */
};

struct cache {
    pthread_mutex_t lock;
    size_t max_bytes;
    struct entry *buckets[CACHE_BUCKETS];
    struct entry *newest, *oldest;
    struct cache_stats stats;
};

/* FNV-1a: short keys, no adversary choosing them beyond sign ids. */
static size_t bucket_of(const char *key)
{
    uint64_t h = 1469598103934665603ull;

    for (const unsigned char *p = (const unsigned char *)key; *p; p++)
        h = (h ^ *p) * 1099511628211ull;
    return (size_t)(h % CACHE_BUCKETS);
}

int cache_new(size_t max_bytes, struct cache **out)
{
    struct cache *c = calloc(1, sizeof(*c));

    if (!c)
        return -ENOMEM;
    if (pthread_mutex_init(&c->lock, NULL) != 0) {
        free(c);
        return -ENOMEM;
    }
    c->max_bytes = max_bytes;
    *out = c;
    return 0;
}

static void lru_unlink(struct cache *c, struct entry *e)
{
    if (e->newer)
        e->newer->older = e->older;
    else
        c->newest = e->older;
    if (e->older)
        e->older->newer = e->newer;
    else
        c->oldest = e->newer;
    e->newer = e->older = NULL;
}

static void lru_push(struct cache *c, struct entry *e)
{
    e->older = c->newest;
    e->newer = NULL;
    if (c->newest)
        c->newest->newer = e;
    c->newest = e;
    if (!c->oldest)
        c->oldest = e;
}

static struct entry **find(struct cache *c, const char *key)
{
    struct entry **p = &c->buckets[bucket_of(key)];

    while (*p && strcmp((*p)->key, key) != 0)
        p = &(*p)->next_in_bucket;
    return p;
}

/* Removes *slot from its bucket and the list, and frees it. */
static void drop(struct cache *c, struct entry **slot)
{
    struct entry *e = *slot;

    *slot = e->next_in_bucket;
    lru_unlink(c, e);
    c->stats.entries--;
    c->stats.bytes -= e->bytes;
    blob_unref(e->blob);
    free(e->key);
    free(e);
}

struct blob *cache_get(struct cache *c, const char *key)
{
    struct blob *b = NULL;
    struct entry *e;

    pthread_mutex_lock(&c->lock);
    e = *find(c, key);
    if (e) {
        lru_unlink(c, e);
        lru_push(c, e);
        blob_ref(e->blob);
        b = e->blob;
        c->stats.hits++;
    } else {
        c->stats.misses++;
    }
    pthread_mutex_unlock(&c->lock);
    return b;
}

int cache_put(struct cache *c, const char *key, struct blob *b)
{
    size_t bytes = blob_size(b) + blob_gzip_size(b) + strlen(key) + sizeof(struct entry);
    struct entry *e, **slot;

    if (bytes > c->max_bytes)
        return 0;
    e = calloc(1, sizeof(*e));
    if (!e || !(e->key = strdup(key))) {
        free(e);
        return -ENOMEM;
    }
    blob_ref(b);
    e->blob = b;
    e->bytes = bytes;
    pthread_mutex_lock(&c->lock);
    slot = find(c, key);
    if (*slot)
        drop(c, slot);
    while (c->oldest && c->stats.bytes + bytes > c->max_bytes) {
        drop(c, find(c, c->oldest->key));
        c->stats.evictions++;
    }
    e->next_in_bucket = c->buckets[bucket_of(key)];
    c->buckets[bucket_of(key)] = e;
    lru_push(c, e);
    c->stats.entries++;
    c->stats.bytes += bytes;
    pthread_mutex_unlock(&c->lock);
    return 0;
}

void cache_get_stats(struct cache *c, struct cache_stats *out)
{
    pthread_mutex_lock(&c->lock);
    *out = c->stats;
    pthread_mutex_unlock(&c->lock);
}

void cache_free(struct cache *c)
{
    if (!c)
        return;
    while (c->oldest)
        drop(c, find(c, c->oldest->key));
    pthread_mutex_destroy(&c->lock);
    free(c);
}
