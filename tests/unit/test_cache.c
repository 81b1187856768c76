/* Unit tests of the response cache: hits and misses, replacement, LRU
 * eviction within the byte budget, and blobs outliving their eviction
 * while a reader still holds them. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdlib.h>
#include <string.h>

#include "net/cache.h"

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
    assert_null(cache_get(c, "k"));
    assert_int_equal(cache_put(c, "k", b), 0);
    got = cache_get(c, "k");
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
    cache_put(c, "k", a);
    cache_put(c, "k", b);
    got = cache_get(c, "k");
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
        cache_put(c, keys[i], b[i]);
    }
    got = cache_get(c, "k0"); /* k0 is now the most recent, k1 the oldest */
    blob_unref(got);
    b[3] = blob_of(1000, 'd');
    cache_put(c, "k3", b[3]);
    got = cache_get(c, "k1");
    assert_null(got);
    for (int i = 0; i < 4; i++) {
        if (i == 1)
            continue;
        got = cache_get(c, keys[i]);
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
    assert_int_equal(cache_put(c, "big", b), 0);
    assert_null(cache_get(c, "big"));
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
    cache_put(c, "a", a);
    blob_unref(a);
    held = cache_get(c, "a");
    cache_put(c, "b", b); /* evicts a */
    blob_unref(b);
    assert_null(cache_get(c, "a"));
    assert_int_equal(blob_size(held), 600);
    blob_unref(held);
    cache_free(c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hit_and_miss),
        cmocka_unit_test(test_replace),
        cmocka_unit_test(test_lru_eviction),
        cmocka_unit_test(test_too_big_is_not_kept),
        cmocka_unit_test(test_reference_outlives_eviction),
    };

    return cmocka_run_group_tests_name("cache", tests, NULL, NULL);
}
