/* Unit tests of blobs' gzip forms: made on first use, once for every
 * thread that asks at the same time, inflating (zlib's inflate, the
 * decoder side) to the very body; none when not asked for or not smaller;
 * a thread's reused quick stream compresses one answer after another. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include <zlib.h>

#include "net/blob.h"

#define THREADS 8

/* n bytes of JSON-like text, different for each seed. */
static char *text(size_t n, unsigned seed)
{
    char *p = malloc(n);

    assert_non_null(p);
    for (size_t i = 0; i < n; i++)
        p[i] = "[0,12.5,-3,0,0,7]\n"[(i + seed * (i / 97)) % 18];
    return p;
}

/* The gzip form of b inflates to exactly its body. */
static void inflates_to_body(struct blob *b)
{
    size_t zlen, len;
    const unsigned char *z = blob_bytes(b, 1, &zlen);
    const void *body = blob_bytes(b, 0, &len);
    unsigned char *out = malloc(len + 1);
    z_stream s = {0};

    assert_non_null(out);
    assert_true(zlen > 18 && zlen < len);
    assert_int_equal(z[0], 0x1f); /* the gzip magic */
    assert_int_equal(z[1], 0x8b);
    assert_int_equal(inflateInit2(&s, 15 + 16), Z_OK);
    s.next_in = (Bytef *)z;
    s.avail_in = (uInt)zlen;
    s.next_out = out;
    s.avail_out = (uInt)len + 1;
    assert_int_equal(inflate(&s, Z_FINISH), Z_STREAM_END);
    assert_int_equal(s.total_out, len);
    assert_memory_equal(out, body, len);
    inflateEnd(&s);
    free(out);
}

static void test_gzip_form_inflates_to_body(void **state)
{
    struct blob *b;

    (void)state;
    for (int level = 1; level <= 9; level += 4) {
        assert_int_equal(blob_new("application/json", text(200000, 3), 200000, level, &b), 0);
        assert_true(blob_gzip_size(b) > 0);
        inflates_to_body(b);
        blob_unref(b);
    }
}

/* One thread compresses answer after answer with its reused stream. */
static void test_quick_stream_is_reset_between_answers(void **state)
{
    struct blob *b;

    (void)state;
    for (unsigned i = 0; i < 5; i++) {
        size_t n = 1000 + 50000 * i;

        assert_int_equal(blob_new("application/json", text(n, i), n, BLOB_GZIP_QUICK, &b), 0);
        inflates_to_body(b);
        blob_unref(b);
    }
}

static void test_no_gzip_form(void **state)
{
    unsigned char *noise = malloc(4096);
    struct blob *b;
    uint32_t x = 2463534242u;

    (void)state;
    assert_int_equal(blob_new("application/json", text(5000, 1), 5000, 0, &b), 0);
    assert_int_equal(blob_gzip_size(b), 0);
    blob_unref(b);
    assert_non_null(noise);
    for (int i = 0; i < 4096; i++) { /* xorshift32: incompressible */
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        noise[i] = (unsigned char)x;
    }
    assert_int_equal(blob_new("application/octet-stream", noise, 4096, BLOB_GZIP_QUICK, &b), 0);
    assert_int_equal(blob_gzip_size(b), 0);
    blob_unref(b);
}

struct race {
    pthread_barrier_t go;
    struct blob *b;
    const void *seen[THREADS];
    size_t len[THREADS];
};

struct racer {
    struct race *r;
    int i;
};

static void *ask(void *arg)
{
    struct racer *me = arg;

    pthread_barrier_wait(&me->r->go);
    me->r->seen[me->i] = blob_bytes(me->r->b, 1, &me->r->len[me->i]);
    return NULL;
}

/* Threads that all ask for a fresh blob's gzip form at once get one and
 * the same form. */
static void test_made_once_for_all_threads(void **state)
{
    static struct race r;
    struct racer who[THREADS];
    pthread_t t[THREADS];

    (void)state;
    assert_int_equal(blob_new("application/json", text(1 << 20, 5), 1 << 20, BLOB_GZIP_LASTING, &r.b), 0);
    assert_int_equal(pthread_barrier_init(&r.go, NULL, THREADS), 0);
    for (int i = 0; i < THREADS; i++) {
        who[i] = (struct racer){.r = &r, .i = i};
        assert_int_equal(pthread_create(&t[i], NULL, ask, &who[i]), 0);
    }
    for (int i = 0; i < THREADS; i++)
        assert_int_equal(pthread_join(t[i], NULL), 0);
    for (int i = 0; i < THREADS; i++) {
        assert_non_null(r.seen[i]);
        assert_ptr_equal(r.seen[i], r.seen[0]);
        assert_int_equal(r.len[i], blob_gzip_size(r.b));
    }
    inflates_to_body(r.b);
    pthread_barrier_destroy(&r.go);
    blob_unref(r.b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gzip_form_inflates_to_body),
        cmocka_unit_test(test_quick_stream_is_reset_between_answers),
        cmocka_unit_test(test_no_gzip_form),
        cmocka_unit_test(test_made_once_for_all_threads),
    };

    return cmocka_run_group_tests_name("blob", tests, NULL, NULL);
}
