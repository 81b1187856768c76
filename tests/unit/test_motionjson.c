/* Unit tests of the streamed Motion JSON (formats/motionjson) and the
 * binary form (formats/motionbin) against the jansson tree of
 * motion_to_json, the path they replace: the same document, number for
 * number, once parsed; and the binary's layout read byte by byte. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "formats/motionbin.h"
#include "formats/motionjson.h"
#include "model/motion.h"
#include "model/skeleton.h"

#define FRAMES 7
#define MORPHS 3

static struct skel skel;

static int setup(void **state)
{
    (void)state;
    return skel_default(&skel);
}

/* A motion with angles of every kind: zero, tiny, negative, whole and
 * half hundredths, near +-180 and past a turn; weights from 0 to 1; its
 * last three frames the same. */
static void make_motion(struct motion *m)
{
    int nchan = skel.n * 3;

    memset(m, 0, sizeof(*m));
    m->fps = 30;
    m->nbones = skel.n;
    m->nframes = FRAMES;
    m->nmorphs = MORPHS;
    m->frames = calloc((size_t)FRAMES * (size_t)nchan, sizeof(float));
    m->morphs = calloc((size_t)FRAMES * MORPHS, sizeof(float));
    m->morph_names = calloc(MORPHS, sizeof(*m->morph_names));
    assert_non_null(m->frames);
    assert_non_null(m->morphs);
    assert_non_null(m->morph_names);
    strcpy(m->morph_names[0], "jawOpen");
    strcpy(m->morph_names[1], "browInnerUp");
    strcpy(m->morph_names[2], "mouth\"Smile\\Left");
    for (int f = 0; f < FRAMES; f++) {
        for (int c = 0; c < nchan; c++) {
            float deg = (c % 5 == 0) ? 0.0f : (float)((f * 37 + c * 11) % 3600 - 1800) / 9.7f;

            m->frames[(size_t)f * (size_t)nchan + (size_t)c] = glm_rad(deg);
        }
        for (int i = 0; i < MORPHS; i++)
            m->morphs[f * MORPHS + i] = (float)((f * 3 + i) % 8) / 7.0f;
    }
    m->frames[0 * nchan + 1] = glm_rad(179.996f);
    m->frames[0 * nchan + 2] = glm_rad(-179.996f);
    m->frames[0 * nchan + 3] = glm_rad(-0.004f); /* rounds to -0 */
    m->frames[0 * nchan + 4] = glm_rad(400.0f);  /* past a turn */
    m->frames[1 * nchan + 1] = glm_rad(0.006f); /* rounds to 0.01 */
    m->morphs[0] = 1.0f;
    m->morphs[1] = 0.0004f;
    /* The last three frames a held pose (written once, then copied). */
    for (int f = FRAMES - 2; f < FRAMES; f++) {
        memcpy(&m->frames[(size_t)f * (size_t)nchan], &m->frames[(size_t)(FRAMES - 3) * (size_t)nchan],
               sizeof(float) * (size_t)nchan);
        memcpy(&m->morphs[f * MORPHS], &m->morphs[(FRAMES - 3) * MORPHS], sizeof(float) * MORPHS);
    }
}

static json_t *segments(void)
{
    return json_pack("[{s:s, s:I, s:s, s:i, s:i}, {s:s, s:i, s:i, s:i}]", "kind", "sign", "sign",
                     (json_int_t)12, "gloss", "ДЯКУЮ", "start", 0, "end", 3, "kind", "transition",
                     "start", 4, "end", FRAMES - 1, "via", 1);
}

/* Whether two parsed documents are equal, numbers compared as numbers
 * (the streamed form writes 12 where jansson writes 12.0). */
static int same(const json_t *a, const json_t *b)
{
    const char *key;
    json_t *v;
    size_t i;

    if (json_is_number(a) && json_is_number(b))
        return json_number_value(a) == json_number_value(b);
    if (json_typeof(a) != json_typeof(b))
        return 0;
    if (json_is_array(a)) {
        if (json_array_size(a) != json_array_size(b))
            return 0;
        json_array_foreach(a, i, v) if (!same(v, json_array_get(b, i))) return 0;
        return 1;
    }
    if (json_is_object(a)) {
        if (json_object_size(a) != json_object_size(b))
            return 0;
        json_object_foreach((json_t *)a, key, v) if (!same(v, json_object_get(b, key))) return 0;
        return 1;
    }
    return json_equal(a, b);
}

static void test_json_matches_the_tree(void **state)
{
    struct motion m;
    json_t *segs = segments(), *words = json_pack("[{s:s, s:b}]", "text", "дякую", "fingerspelled", 0);
    json_t *tree = NULL, *parsed;
    char *text = NULL;
    size_t len = 0;

    (void)state;
    make_motion(&m);
    assert_int_equal(motionjson_write(&m, &skel, "default", segs, words, &text, &len), 0);
    assert_int_equal(strlen(text), len);
    parsed = json_loadb(text, len, JSON_REJECT_DUPLICATES, NULL);
    assert_non_null(parsed);
    json_incref(segs);
    assert_int_equal(motion_to_json(&m, &skel, "default", segs, &tree), 0);
    json_object_set(tree, "words", words);
    assert_true(same(tree, parsed));
    /* Spot checks of the rounding, by hand. */
    assert_true(json_number_value(json_array_get(json_array_get(json_object_get(parsed, "frames"), 0), 1)) == 180.0);
    assert_true(json_number_value(json_array_get(json_array_get(json_object_get(parsed, "frames"), 1), 1)) == 0.01);
    assert_non_null(strstr(text, "\"mouth\\\"Smile\\\\Left\""));
    assert_null(strstr(text, "-0,"));
    assert_null(strstr(text, "-0]"));
    json_decref(parsed);
    json_decref(tree);
    json_decref(words);
    json_decref(segs);
    free(text);
    motion_free(&m);
}

static void test_json_without_words_or_segments(void **state)
{
    struct motion m;
    json_t *parsed, *tree = NULL;
    char *text = NULL;
    size_t len;

    (void)state;
    make_motion(&m);
    assert_int_equal(motionjson_write(&m, &skel, "a", NULL, NULL, &text, &len), 0);
    parsed = json_loads(text, 0, NULL);
    assert_non_null(parsed);
    assert_null(json_object_get(parsed, "words"));
    assert_int_equal(motion_to_json(&m, &skel, "a", NULL, &tree), 0);
    assert_true(same(tree, parsed));
    json_decref(parsed);
    json_decref(tree);
    free(text);
    motion_free(&m);
}

/* Numbers of every length and kind over many frames: the streamed text
 * parses to the tree's numbers, value for value. */
static void test_json_numbers_over_a_sweep(void **state)
{
    enum { SWEEP_FRAMES = 400 };
    struct motion m;
    json_t *tree = NULL, *parsed;
    char *text = NULL;
    size_t len = 0;
    int nchan = skel.n * 3;
    unsigned seed = 12345;

    (void)state;
    make_motion(&m);
    m.nframes = SWEEP_FRAMES;
    m.frames = realloc(m.frames, sizeof(float) * SWEEP_FRAMES * (size_t)nchan);
    m.morphs = realloc(m.morphs, sizeof(float) * SWEEP_FRAMES * MORPHS);
    assert_non_null(m.frames);
    assert_non_null(m.morphs);
    for (int f = 0; f < SWEEP_FRAMES; f++) {
        for (int c = 0; c < nchan; c++) {
            int k = f * nchan + c;
            float deg;

            seed = seed * 1103515245u + 12345u;
            switch (k % 4) {
            case 0: /* every hundredth from -400 to 400 degrees, in turn */
                deg = (float)(k % 80001 - 40000) / 100.0f;
                break;
            case 1: /* anywhere in +-1000 */
                deg = (float)((seed >> 8) % 2000000) / 1000.0f - 1000.0f;
                break;
            case 2: /* large and small magnitudes */
                deg = powf(10.0f, (float)((seed >> 8) % 1600) / 100.0f - 4.0f) * ((seed & 1) ? -1.0f : 1.0f);
                break;
            default:
                deg = 0.0f;
            }
            m.frames[(size_t)k] = glm_rad(deg);
        }
        for (int i = 0; i < MORPHS; i++) /* thousandths from -0.5 to 1.5, and between */
            m.morphs[f * MORPHS + i] = (float)((f * MORPHS + i) % 2001 - 500) / 1000.0f + (i == 2 ? 0.0004f : 0.0f);
    }
    assert_int_equal(motionjson_write(&m, &skel, "default", NULL, NULL, &text, &len), 0);
    parsed = json_loadb(text, len, 0, NULL);
    assert_non_null(parsed);
    assert_int_equal(motion_to_json(&m, &skel, "default", NULL, &tree), 0);
    assert_true(same(tree, parsed));
    json_decref(parsed);
    json_decref(tree);
    free(text);
    motion_free(&m);
}

/* A few numbers written by hand: shortest decimals, no trailing zeros,
 * no point for a whole number, the sign only when not zero, and 0 for
 * what is not a number (which the tree cannot hold). */
static void test_json_numbers_as_written(void **state)
{
    static const struct {
        float deg;
        const char *text;
    } angles[] = {{1.5f, "1.5"},     {100.0f, "100"},     {0.1f, "0.1"},       {12.34f, "12.34"},
                  {-0.05f, "-0.05"}, {327.1f, "327.1"},   {-1234.56f, "-1234.56"}, {9.99f, "9.99"},
                  {10.0f, "10"},     {-0.001f, "0"},      {99.995f, "100"},    {NAN, "0"},
                  {-INFINITY, "0"}};
    static const struct {
        float w;
        const char *text;
    } weights[] = {{1.0f, "1"}, {0.1f, "0.1"}, {0.01f, "0.01"}, {0.001f, "0.001"}, {0.12f, "0.12"},
                   {0.5005f, "0.501"}, {0.0f, "0"}};
    struct motion m;
    char *text = NULL, want[64];
    size_t len = 0;
    int nchan = skel.n * 3;

    (void)state;
    make_motion(&m);
    m.nframes = 1;
    memset(m.frames, 0, sizeof(float) * (size_t)nchan);
    for (size_t i = 0; i < sizeof angles / sizeof *angles; i++)
        m.frames[i] = glm_rad(angles[i].deg);
    assert_int_equal(motionjson_write(&m, &skel, "a", NULL, NULL, &text, &len), 0);
    for (size_t i = 0; i < sizeof angles / sizeof *angles; i++) {
        snprintf(want, sizeof want, "%s%s,", i ? "," : "\"frames\":[[", angles[i].text);
        assert_non_null(strstr(text, want));
    }
    free(text);
    for (size_t i = 0; i < sizeof weights / sizeof *weights; i++) {
        m.morphs[0] = weights[i].w;
        assert_int_equal(motionjson_write(&m, &skel, "a", NULL, NULL, &text, &len), 0);
        snprintf(want, sizeof want, "\"frames\":[[%s,", weights[i].text);
        assert_non_null(strstr(strstr(text, "\"morphs\""), want));
        free(text);
    }
    motion_free(&m);
}

static unsigned u16(const unsigned char *p)
{
    return p[0] | (unsigned)p[1] << 8;
}

static uint32_t u32(const unsigned char *p)
{
    return u16(p) | (uint32_t)u16(p + 2) << 16;
}

/* The binary form holds the JSON form's numbers: angles x 100, weights x
 * 1000, the angle past a turn brought back by 360 degrees. */
static void test_binary_layout(void **state)
{
    struct motion m;
    json_t *segs = segments(), *tree = NULL, *meta;
    unsigned char *bin = NULL;
    size_t len = 0, at;
    int nchan = skel.n * 3;

    (void)state;
    make_motion(&m);
    assert_int_equal(motionbin_write(&m, &skel, "default", segs, NULL, &bin, &len), 0);
    assert_memory_equal(bin, "ZHM1", 4);
    assert_int_equal(u16(bin + 4), 1);
    assert_int_equal(u16(bin + 6), 30);
    assert_int_equal(u16(bin + 8), skel.n);
    assert_int_equal(u16(bin + 10), MORPHS);
    assert_int_equal(u32(bin + 12), FRAMES);
    meta = json_loadb((const char *)bin + 20, u32(bin + 16), 0, NULL);
    assert_non_null(meta);
    assert_string_equal(json_string_value(json_object_get(meta, "avatar")), "default");
    assert_int_equal(json_array_size(json_object_get(meta, "bones")), skel.n);
    assert_string_equal(json_string_value(json_array_get(json_object_get(meta, "morphs"), 2)),
                        "mouth\"Smile\\Left");
    assert_true(json_equal(json_object_get(meta, "segments"), segs));
    assert_null(json_object_get(meta, "words"));
    at = 20 + u32(bin + 16);
    at += at & 1;
    assert_int_equal(len, at + 2 * (size_t)FRAMES * (size_t)nchan + 2 * FRAMES * MORPHS);
    json_incref(segs);
    assert_int_equal(motion_to_json(&m, &skel, "default", segs, &tree), 0);
    for (int f = 0; f < FRAMES; f++) {
        json_t *row = json_array_get(json_object_get(tree, "frames"), (size_t)f);
        json_t *wrow = json_array_get(json_object_get(json_object_get(tree, "morphs"), "frames"), (size_t)f);

        for (int c = 0; c < nchan; c++) {
            double want = json_number_value(json_array_get(row, (size_t)c)) * 100.0;
            int16_t got = (int16_t)u16(bin + at + 2 * ((size_t)f * (size_t)nchan + (size_t)c));

            if (f == 0 && c == 4)
                want -= 36000.0;
            assert_true(fabs(got - want) < 0.5);
        }
        for (int i = 0; i < MORPHS; i++) {
            double want = json_number_value(json_array_get(wrow, (size_t)i)) * 1000.0;
            unsigned got = u16(bin + at + 2 * (size_t)FRAMES * (size_t)nchan + 2 * (size_t)(f * MORPHS + i));

            assert_true(fabs(got - want) < 0.5);
        }
    }
    json_decref(meta);
    json_decref(tree);
    json_decref(segs);
    free(bin);
    motion_free(&m);
}

static void test_refuses_a_motion_of_another_skeleton(void **state)
{
    struct motion m;
    unsigned char *bin = NULL;
    char *text = NULL;
    size_t len;

    (void)state;
    make_motion(&m);
    m.nbones = skel.n - 1;
    assert_int_equal(motionjson_write(&m, &skel, "a", NULL, NULL, &text, &len), -EINVAL);
    assert_int_equal(motionbin_write(&m, &skel, "a", NULL, NULL, &bin, &len), -EINVAL);
    assert_null(text);
    assert_null(bin);
    motion_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_json_matches_the_tree),
        cmocka_unit_test(test_json_without_words_or_segments),
        cmocka_unit_test(test_json_numbers_over_a_sweep),
        cmocka_unit_test(test_json_numbers_as_written),
        cmocka_unit_test(test_binary_layout),
        cmocka_unit_test(test_refuses_a_motion_of_another_skeleton),
    };

    return cmocka_run_group_tests_name("motionjson", tests, setup, NULL);
}
