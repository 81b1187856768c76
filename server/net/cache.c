#include "net/cache.h"

#include <errno.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include <openssl/evp.h>

#define CACHE_BUCKETS 1024

struct entry {
    struct cache_key key;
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

/* SHA-256 fetched once: an implicit fetch on every key would take the
 * provider store's lock on every request. */
static pthread_once_t sha256_once = PTHREAD_ONCE_INIT;
static EVP_MD *sha256;

static void sha256_fetch(void)
{
    sha256 = EVP_MD_fetch(NULL, "SHA256", NULL);
}

int cache_key_begin(struct cache_keyer *k)
{
    pthread_once(&sha256_once, sha256_fetch);
    k->failed = 0;
    k->md = EVP_MD_CTX_new();
    if (!k->md || !EVP_DigestInit_ex(k->md, sha256 ? sha256 : EVP_sha256(), NULL))
        k->failed = 1;
    return k->failed ? -ENOMEM : 0;
}

/* Adds n as 8 bytes, little-endian. */
static void add_length(struct cache_keyer *k, uint64_t n)
{
    unsigned char le[8];

    for (int i = 0; i < 8; i++)
        le[i] = (unsigned char)(n >> (8 * i));
    if (!k->failed && !EVP_DigestUpdate(k->md, le, sizeof le))
        k->failed = 1;
}

void cache_key_bytes(struct cache_keyer *k, const void *data, size_t len)
{
    add_length(k, len);
    if (!k->failed && !EVP_DigestUpdate(k->md, data, len))
        k->failed = 1;
}

void cache_key_str(struct cache_keyer *k, const char *s)
{
    if (s)
        cache_key_bytes(k, s, strlen(s));
    else
        add_length(k, UINT64_MAX); /* a length no string has */
}

void cache_key_int(struct cache_keyer *k, long long v)
{
    cache_key_bytes(k, &v, sizeof v);
}

int cache_key_end(struct cache_keyer *k, struct cache_key *out)
{
    unsigned int n = 0;

    if (!k->failed && (!EVP_DigestFinal_ex(k->md, out->b, &n) || n != CACHE_KEY_BYTES))
        k->failed = 1;
    EVP_MD_CTX_free(k->md);
    k->md = NULL;
    return k->failed ? -ENOMEM : 0;
}

/* The key is a digest already: its first bytes are as good as any hash. */
static size_t bucket_of(const struct cache_key *key)
{
    uint64_t h;

    memcpy(&h, key->b, sizeof h);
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

static struct entry **find(struct cache *c, const struct cache_key *key)
{
    struct entry **p = &c->buckets[bucket_of(key)];

    while (*p && memcmp((*p)->key.b, key->b, CACHE_KEY_BYTES) != 0)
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
    free(e);
}

struct blob *cache_get(struct cache *c, const struct cache_key *key)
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

int cache_put(struct cache *c, const struct cache_key *key, struct blob *b)
{
    size_t bytes = blob_size(b) + blob_gzip_size(b) + sizeof(struct entry);
    struct entry *e, **slot;

    if (bytes > c->max_bytes)
        return 0;
    e = calloc(1, sizeof(*e));
    if (!e)
        return -ENOMEM;
    e->key = *key;
    blob_ref(b);
    e->blob = b;
    e->bytes = bytes;
    pthread_mutex_lock(&c->lock);
    slot = find(c, key);
    if (*slot)
        drop(c, slot);
    while (c->oldest && c->stats.bytes + bytes > c->max_bytes) {
        drop(c, find(c, &c->oldest->key));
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
        drop(c, find(c, &c->oldest->key));
    pthread_mutex_destroy(&c->lock);
    free(c);
}
