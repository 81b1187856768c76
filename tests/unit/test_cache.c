/* Unit tests of the response cache: keys (SHA-256 of length-prefixed
 * fields, kept whole however long), hits and misses, replacement, LRU
 * eviction within the byte budget, and blobs outliving their eviction
 * while a reader still holds them. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "net/cache.h"

/* The key of one string field (from a small ring, so that a call can use
 * a few at once). */
static const struct cache_key *key(const char *s)
{
    static struct cache_key ring[8];
    static int next;
    struct cache_key *k = &ring[next++ % 8];
    struct cache_keyer w;

    assert_int_equal(cache_key_begin(&w), 0);
    cache_key_str(&w, s);
    assert_int_equal(cache_key_end(&w, k), 0);
    return k;
}

static void hex_of(const struct cache_key *k, char out[2 * CACHE_KEY_BYTES + 1])
{
    for (int i = 0; i < CACHE_KEY_BYTES; i++)
        snprintf(out + 2 * i, 3, "%02x", k->b[i]);
}

/* Digests from Python's hashlib: sha256(b"") and
 * sha256(struct.pack("<Q", 3) + b"abc"). */
static void test_key_is_sha256_of_fields(void **state)
{
    struct cache_keyer w;
    struct cache_key k;
    char hex[2 * CACHE_KEY_BYTES + 1];

    (void)state;
    assert_int_equal(cache_key_begin(&w), 0);
    assert_int_equal(cache_key_end(&w, &k), 0);
    hex_of(&k, hex);
    assert_string_equal(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    assert_int_equal(cache_key_begin(&w), 0);
    cache_key_bytes(&w, "abc", 3);
    assert_int_equal(cache_key_end(&w, &k), 0);
    hex_of(&k, hex);
    assert_string_equal(hex, "ce91dc5eec0139adf091900d225971d6ad246a845bad791b5693a9d0d55dd391");
}

static void key2(const char *a, const char *b, struct cache_key *out)
{
    struct cache_keyer w;

    assert_int_equal(cache_key_begin(&w), 0);
    cache_key_str(&w, a);
    cache_key_str(&w, b);
    assert_int_equal(cache_key_end(&w, out), 0);
}

/* Field boundaries, NULL and "", and a difference 5000 bytes in. */
static void test_keys_differ(void **state)
{
    struct cache_key x, y;
    char *a = malloc(5002), *b = malloc(5002);

    (void)state;
    key2("ab", "c", &x);
    key2("a", "bc", &y);
    assert_memory_not_equal(x.b, y.b, CACHE_KEY_BYTES);
    key2(NULL, "", &x);
    key2("", NULL, &y);
    assert_memory_not_equal(x.b, y.b, CACHE_KEY_BYTES);
    key2("", "", &y);
    assert_memory_not_equal(x.b, y.b, CACHE_KEY_BYTES);
    assert_non_null(a);
    assert_non_null(b);
    memset(a, 'x', 5001);
    a[5001] = '\0';
    memcpy(b, a, 5002);
    b[5000] = 'y';
    assert_memory_not_equal(key(a)->b, key(b)->b, CACHE_KEY_BYTES);
    assert_memory_equal(key(a)->b, key(a)->b, CACHE_KEY_BYTES);
    free(a);
    free(b);
}

static struct blob *blob_of(size_t len, char fill)
{
    char *data = malloc(len);
    struct blob *b = NULL;

    assert_non_null(data);
    memset(data, fill, len);
    assert_int_equal(blob_new("text/plain", data, len, 0, &b), 0);
    return b;
}

static void test_hit_and_miss(void **state)
{
    struct cache *c;
    struct blob *b = blob_of(100, 'a'), *got;
    struct cache_stats st;

    (void)state;
    assert_int_equal(cache_new(1 << 20, &c), 0);
    assert_null(cache_get(c, key("k")));
    assert_int_equal(cache_put(c, key("k"), b), 0);
    got = cache_get(c, key("k"));
    assert_ptr_equal(got, b);
    blob_unref(got);
    cache_get_stats(c, &st);
    assert_int_equal(st.entries, 1);
    assert_int_equal(st.hits, 1);
    assert_int_equal(st.misses, 1);
    assert_true(st.bytes >= 100);
    blob_unref(b);
    cache_free(c);
}

static void test_replace(void **state)
{
    struct cache *c;
    struct blob *a = blob_of(10, 'a'), *b = blob_of(20, 'b'), *got;
    struct cache_stats st;

    (void)state;
    assert_int_equal(cache_new(1 << 20, &c), 0);
    cache_put(c, key("k"), a);
    cache_put(c, key("k"), b);
    got = cache_get(c, key("k"));
    assert_ptr_equal(got, b);
    blob_unref(got);
    cache_get_stats(c, &st);
    assert_int_equal(st.entries, 1);
    blob_unref(a);
    blob_unref(b);
    cache_free(c);
}

/* With room for about three entries, the least recently used goes first. */
static void test_lru_eviction(void **state)
{
    struct cache *c;
    struct blob *b[4], *got;
    const char *keys[] = {"k0", "k1", "k2", "k3"};
    struct cache_stats st;

    (void)state;
    assert_int_equal(cache_new(3 * 1000 + 3 * 200, &c), 0);
    for (int i = 0; i < 3; i++) {
        b[i] = blob_of(1000, (char)('a' + i));
        cache_put(c, key(keys[i]), b[i]);
    }
    got = cache_get(c, key("k0")); /* k0 is now the most recent, k1 the oldest */
    blob_unref(got);
    b[3] = blob_of(1000, 'd');
    cache_put(c, key("k3"), b[3]);
    got = cache_get(c, key("k1"));
    assert_null(got);
    for (int i = 0; i < 4; i++) {
        if (i == 1)
            continue;
        got = cache_get(c, key(keys[i]));
        assert_ptr_equal(got, b[i]);
        blob_unref(got);
    }
    cache_get_stats(c, &st);
    assert_int_equal(st.entries, 3);
    assert_int_equal(st.evictions, 1);
    assert_true(st.bytes <= 3 * 1000 + 3 * 200);
    for (int i = 0; i < 4; i++)
        blob_unref(b[i]);
    cache_free(c);
}

static void test_too_big_is_not_kept(void **state)
{
    struct cache *c;
    struct blob *b = blob_of(5000, 'x');

    (void)state;
    assert_int_equal(cache_new(1000, &c), 0);
    assert_int_equal(cache_put(c, key("big"), b), 0);
    assert_null(cache_get(c, key("big")));
    blob_unref(b);
    cache_free(c);
}

/* A reader's reference keeps an evicted blob's bytes alive (ASan checks). */
static void test_reference_outlives_eviction(void **state)
{
    struct cache *c;
    struct blob *a = blob_of(600, 'a'), *b = blob_of(600, 'b'), *held;

    (void)state;
    assert_int_equal(cache_new(1000, &c), 0);
    cache_put(c, key("a"), a);
    blob_unref(a);
    held = cache_get(c, key("a"));
    cache_put(c, key("b"), b); /* evicts a */
    blob_unref(b);
    assert_null(cache_get(c, key("a")));
    assert_int_equal(blob_size(held), 600);
    blob_unref(held);
    cache_free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_key_is_sha256_of_fields),
        cmocka_unit_test(test_keys_differ),
        cmocka_unit_test(test_hit_and_miss),
        cmocka_unit_test(test_replace),
        cmocka_unit_test(test_lru_eviction),
        cmocka_unit_test(test_too_big_is_not_kept),
        cmocka_unit_test(test_reference_outlives_eviction),
    };

    return cmocka_run_group_tests_name("cache", tests, NULL, NULL);
}
