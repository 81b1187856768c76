/* Unit tests of the store (a temporary SQLite database: migrations, the
 * avatar round trip, signs and search, motions, settings), of UTF-8 case
 * folding and of motion clips made from key states. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "model/avatar.h"
#include "model/motion.h"
#include "store/seed.h"
#include "store/store.h"
#include "notation/text.h"
#include "tmpdb.h"

struct fixture {
    struct tmpdb db;
    struct store *st;
};

static int setup(void **state)
{
    struct fixture *f = calloc(1, sizeof(*f));

    if (tmpdb_open(&f->db, &f->st) < 0)
        return -1;
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    struct fixture *f = *state;

    store_close(f->st);
    tmpdb_remove(&f->db);
    free(f);
    return 0;
}

static void test_migrated(void **state)
{
    struct fixture *f = *state;
    struct store *again = NULL;
    char err[256];
    int v = -1, n = -1;

    assert_int_equal(store_version(f->st, &v), 0);
    assert_true(v >= 1);
    assert_int_equal(store_count_signs(f->st, &n), 0);
    assert_int_equal(n, 0);
    /* Opening again applies nothing new and keeps the version. */
    assert_int_equal(store_open(f->db.path, "schema", &again, err, sizeof(err)), 0);
    assert_int_equal(store_version(again, &n), 0);
    assert_int_equal(n, v);
    store_close(again);
    /* A schema folder without migrations is an error that says so. */
    assert_true(store_open(f->db.path, "/nonexistent", &again, err, sizeof(err)) < 0);
    assert_non_null(strstr(err, "/nonexistent"));
}

static void test_avatar_round_trip(void **state)
{
    struct fixture *f = *state;
    struct avatar a, b;
    const struct mesh *m = &a.mesh;

    assert_int_equal(avatar_generate(&a), 0);
    assert_int_equal(store_avatar_put(f->st, &a), 0);
    assert_int_equal(store_avatar_get(f->st, a.id, &b), 0);
    assert_string_equal(b.name, a.name);
    assert_int_equal(b.revision, 1);
    assert_int_equal(b.skel.n, a.skel.n);
    for (int i = 0; i < a.skel.n; i++) {
        assert_string_equal(b.skel.bones[i].name, a.skel.bones[i].name);
        assert_int_equal(b.skel.bones[i].parent, a.skel.bones[i].parent);
        assert_int_equal(b.skel.bones[i].order, a.skel.bones[i].order);
        for (int k = 0; k < 3; k++)
            assert_float_equal(b.skel.bones[i].offset[k], a.skel.bones[i].offset[k], 1e-6);
        assert_float_equal(b.capsule_radius[i], a.capsule_radius[i], 0);
    }
    assert_int_equal(b.mesh.nverts, m->nverts);
    assert_int_equal(b.mesh.ntris, m->ntris);
    assert_int_equal(b.mesh.nmorphs, m->nmorphs);
    assert_memory_equal(b.mesh.pos, m->pos, 3 * sizeof(float) * m->nverts);
    assert_memory_equal(b.mesh.idx, m->idx, 3 * sizeof(uint32_t) * m->ntris);
    assert_memory_equal(b.mesh.weights, m->weights, 4 * sizeof(float) * m->nverts);
    assert_memory_equal(b.mesh.joints, m->joints, 4 * m->nverts);
    assert_memory_equal(b.mesh.morph_pos, m->morph_pos,
                        (size_t)m->nmorphs * 3 * sizeof(float) * m->nverts);
    assert_string_equal(b.mesh.morph_names[0], m->morph_names[0]);
    /* Putting it again is an update: the revision moves on. */
    assert_int_equal(store_avatar_put(f->st, &a), 0);
    avatar_free(&b);
    assert_int_equal(store_avatar_get(f->st, a.id, &b), 0);
    assert_int_equal(b.revision, 2);
    avatar_free(&b);
    assert_int_equal(store_avatar_get(f->st, "nobody", &b), -ENOENT);
    avatar_free(&a);
}

/* An avatar's textures (parts and PNG/JPEG bytes) come back as put;
 * putting it again replaces them; parts that do not cover the triangles
 * are refused, and nothing of them is written. */
static void test_avatar_textures(void **state)
{
    static const uint8_t png[] = {0x89, 'P', 'N', 'G', 1, 2, 3}, jpg[] = {0xFF, 0xD8, 0xFF, 9};
    struct fixture *f = *state;
    struct avatar a, b;
    struct mesh *m = &a.mesh;

    assert_int_equal(avatar_generate(&a), 0);
    m->nparts = 3;
    m->parts = calloc(3, sizeof(*m->parts));
    m->parts[0] = (struct mesh_part){0, 10, 1};
    m->parts[1] = (struct mesh_part){10, 5, -1};
    m->parts[2] = (struct mesh_part){15, m->ntris - 15, 0};
    m->nimages = 2;
    m->images = calloc(2, sizeof(*m->images));
    m->images[0] = (struct mesh_image){"image/png", malloc(sizeof(png)), sizeof(png)};
    m->images[1] = (struct mesh_image){"image/jpeg", malloc(sizeof(jpg)), sizeof(jpg)};
    memcpy(m->images[0].data, png, sizeof(png));
    memcpy(m->images[1].data, jpg, sizeof(jpg));
    assert_int_equal(store_avatar_put(f->st, &a), 0);
    assert_int_equal(store_avatar_get(f->st, a.id, &b), 0);
    assert_int_equal(b.mesh.nparts, 3);
    assert_memory_equal(b.mesh.parts, m->parts, 3 * sizeof(*m->parts));
    assert_int_equal(b.mesh.nimages, 2);
    for (int i = 0; i < 2; i++) {
        assert_string_equal(b.mesh.images[i].mime, m->images[i].mime);
        assert_int_equal(b.mesh.images[i].len, m->images[i].len);
        assert_memory_equal(b.mesh.images[i].data, m->images[i].data, m->images[i].len);
    }
    avatar_free(&b);
    /* One image fewer: the second is gone from the store too. */
    m->parts[0].image = 0;
    m->nimages = 1;
    assert_int_equal(store_avatar_put(f->st, &a), 0);
    assert_int_equal(store_avatar_get(f->st, a.id, &b), 0);
    assert_int_equal(b.mesh.nimages, 1);
    assert_int_equal(b.mesh.parts[0].image, 0);
    avatar_free(&b);
    m->parts[2].ntris--;
    assert_int_equal(store_avatar_put(f->st, &a), -EINVAL);
    assert_int_equal(store_avatar_get(f->st, a.id, &b), 0);
    assert_int_equal(b.revision, 2);
    assert_int_equal(b.mesh.parts[2].ntris, m->ntris - 15);
    avatar_free(&b);
    m->nimages = 2; /* so that avatar_free frees both */
    avatar_free(&a);
}

static int collect(void *ctx, const struct store_sign *s)
{
    char *out = ctx;

    strcat(out, s->gloss);
    strcat(out, ";");
    return 0;
}

static void test_signs_and_search(void **state)
{
    struct fixture *f = *state;
    struct store_sign s;
    char got[512] = "", folded[64];
    int total = 0;
    int64_t id;

    assert_int_equal(store_begin(f->st), 0);
    id = tmpdb_add_sign(f->st, "ПРИВІТ", "привіт", "sign");
    tmpdb_add_sign(f->st, "ПРИЙТИ", "прийти", "sign");
    tmpdb_add_sign(f->st, "А", "а", "letter");
    assert_int_equal(store_commit(f->st), 0);

    assert_int_equal(store_sign_get(f->st, id, &s), 0);
    assert_string_equal(s.gloss, "ПРИВІТ");
    assert_int_equal(s.nwords, 1);
    assert_string_equal(s.words[0], "привіт");
    assert_int_equal(s.revision, 1);
    assert_null(s.description);
    store_sign_clear(&s);
    assert_int_equal(store_sign_get(f->st, 9999, &s), -ENOENT);

    assert_true(text_fold("ПРИ", folded, sizeof(folded)) > 0);
    assert_int_equal(store_sign_search(f->st, folded, NULL, 0, 10, 0, &total, collect, got), 0);
    assert_int_equal(total, 2);
    assert_string_equal(got, "ПРИВІТ;ПРИЙТИ;");
    got[0] = '\0';
    assert_int_equal(store_sign_search(f->st, folded, NULL, 0, 1, 1, &total, collect, got), 0);
    assert_string_equal(got, "ПРИЙТИ;");
    got[0] = '\0';
    assert_int_equal(store_sign_search(f->st, "", NULL, 0, 10, 0, &total, collect, got), 0);
    assert_int_equal(total, 3);
    assert_string_equal(got, "А;ПРИВІТ;ПРИЙТИ;"); /* letters first, then by gloss */
    got[0] = '\0';
    assert_int_equal(store_sign_search(f->st, "zz", NULL, 0, 10, 0, &total, collect, got), 0);
    assert_int_equal(total, 0);
    assert_string_equal(got, "");
}

static void test_rollback_writes_nothing(void **state)
{
    struct fixture *f = *state;
    int n = 0;

    assert_int_equal(store_begin(f->st), 0);
    tmpdb_add_sign(f->st, "ТИМЧАСОВО", "тимчасово", "sign");
    store_rollback(f->st);
    assert_int_equal(store_count_signs(f->st, &n), 0);
    assert_int_equal(n, 0);
}

static void test_settings(void **state)
{
    struct fixture *f = *state;
    char v[32];

    assert_int_equal(store_setting_get(f->st, "koef", v, sizeof(v)), -ENOENT);
    assert_int_equal(store_setting_put(f->st, "koef", "41.5"), 0);
    assert_int_equal(store_setting_get(f->st, "koef", v, sizeof(v)), 0);
    assert_string_equal(v, "41.5");
}

/* Seeding fills an empty database once: the two built-in avatars (the
 * default and the shorter "compact" of issue 11), the neutral posture
 * first, every sign with a stored motion that starts from it. */
static void test_seed(void **state)
{
    struct fixture *f = *state;
    struct store_sign s;
    struct motion neutral, m;
    char err[256] = "", ids[4][AVATAR_ID_MAX];
    int n = 0, n2 = 0;

    assert_int_equal(seed_load(f->st, "schema", err, sizeof(err)), 0);
    assert_int_equal(store_count_avatars(f->st, &n), 0);
    assert_int_equal(n, 2);
    assert_int_equal(store_avatar_ids(f->st, ids, 4, &n), 0);
    assert_int_equal(n, 2);
    assert_string_equal(ids[0], "compact");
    assert_string_equal(ids[1], "default");
    assert_int_equal(store_count_signs(f->st, &n), 0);
    assert_true(n >= 4);
    assert_int_equal(seed_load(f->st, "schema", err, sizeof(err)), 0);
    assert_int_equal(store_count_signs(f->st, &n2), 0);
    assert_int_equal(n2, n);

    assert_int_equal(store_sign_get(f->st, 1, &s), 0);
    assert_string_equal(s.kind, "posture");
    store_sign_clear(&s);
    assert_int_equal(store_motion_get(f->st, 1, "default", &neutral), 0);
    assert_int_equal(store_motion_get(f->st, 2, "default", &m), 0);
    assert_int_equal(m.nbones, neutral.nbones);
    assert_memory_equal(m.frames, neutral.frames, sizeof(float) * 3 * (size_t)m.nbones);
    assert_true(m.nframes > 30);
    assert_true(m.nkeys >= 3);
    motion_free(&m);
    motion_free(&neutral);
    assert_int_equal(store_motion_get(f->st, 2, "nobody", &m), -ENOENT);
}

/* A broken seed file changes nothing. */
static void test_seed_failure_is_atomic(void **state)
{
    struct fixture *f = *state;
    char err[256] = "";
    int n = -1;

    assert_true(seed_load(f->st, "/nonexistent", err, sizeof(err)) < 0);
    assert_non_null(strstr(err, "/nonexistent"));
    assert_int_equal(store_count_avatars(f->st, &n), 0);
    assert_int_equal(n, 0);
}

static void test_text_fold(void **state)
{
    char out[64];

    (void)state;
    assert_int_equal(text_fold("ПРИВІТ Ґанок ЄЇІ", out, sizeof(out)), (int)strlen("привіт ґанок єїі"));
    assert_string_equal(out, "привіт ґанок єїі");
    assert_true(text_fold("Сім’я", out, sizeof(out)) > 0);
    assert_string_equal(out, "сім'я");
    assert_true(text_fold("СІМʼЯ", out, sizeof(out)) > 0);
    assert_string_equal(out, "сім'я");
    assert_int_equal(text_fold("\xff", out, sizeof(out)), -EINVAL);
    assert_int_equal(text_fold("\xd0", out, sizeof(out)), -EINVAL);       /* truncated */
    assert_int_equal(text_fold("\xc0\xaf", out, sizeof(out)), -EINVAL);   /* overlong */
    assert_int_equal(text_fold("ПРИВІТ", out, 6), -ENOSPC);
    assert_true(text_valid("привіт\tсвіт"));
    assert_false(text_valid("a\x01"));
    assert_false(text_valid("\xed\xa0\x80")); /* a surrogate */
}

static int collate(const char *a, const char *b)
{
    return text_collate(a, (int)strlen(a), b, (int)strlen(b));
}

/* The Ukrainian alphabet's order, whatever the code points say. */
static void test_collation(void **state)
{
    static const char *const alphabet[] = {"А", "Б", "В", "Г", "Ґ", "Д", "Е", "Є", "Ж", "З", "И",
                                           "І", "Ї", "Й", "К", "Л", "М", "Н", "О", "П", "Р", "С",
                                           "Т", "У", "Ф", "Х", "Ц", "Ч", "Ш", "Щ", "Ь", "Ю", "Я"};

    (void)state;
    for (size_t i = 0; i + 1 < sizeof(alphabet) / sizeof(alphabet[0]); i++) {
        assert_true(collate(alphabet[i], alphabet[i + 1]) < 0);
        assert_true(collate(alphabet[i + 1], alphabet[i]) > 0);
    }
    assert_true(collate("їжа", "ЙТИ") < 0);
    assert_true(collate("ДЕНЬ", "ДЕСЯТЬ") < 0);
    assert_true(collate("ДО", "ДОБРЕ") < 0);
    assert_true(collate("10", "А") < 0);
    assert_int_equal(collate("мама", "мама"), 0);
    assert_true(collate("мама", "МАМА") != 0); /* equal letters, distinct strings */
}

static void test_motion_from_keys(void **state)
{
    struct skel s;
    struct motion m;
    char names[2][MESH_MORPH_NAME_MAX] = {"jawOpen", "browInnerUp"};
    char err[128] = "";
    json_t *keys = json_loads("[{\"at\":0,\"pose\":{\"head\":[0,0,170]}},"
                              "{\"at\":1,\"pose\":{\"head\":[0,0,-170]},\"face\":{\"jawOpen\":1}}]",
                              0, NULL);
    int head;

    (void)state;
    skel_default(&s);
    head = skel_find(&s, "head");
    assert_int_equal(motion_from_keys(keys, &s, NULL, 2, names, &m, err, sizeof(err)), 0);
    assert_int_equal(m.fps, 30);
    assert_int_equal(m.nframes, 31);
    /* 170 to -170 goes the short way, through 180, not back through 0. */
    assert_float_equal(fabsf(m.frames[15 * 3 * s.n + 3 * head + 2]), glm_rad(180.0f), 1e-4);
    assert_float_equal(m.morphs[30 * 2 + 0], 1.0f, 1e-6);
    assert_float_equal(m.morphs[15 * 2 + 0], 0.5f, 1e-6);
    assert_float_equal(m.morphs[15 * 2 + 1], 0.0f, 0);
    motion_free(&m);
    json_decref(keys);

    keys = json_loads("[{\"at\":0,\"pose\":{\"tail\":[0,0,0]}}]", 0, NULL);
    assert_int_equal(motion_from_keys(keys, &s, NULL, 2, names, &m, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "keys[0].pose.tail"));
    json_decref(keys);
    keys = json_loads("[{\"at\":0},{\"at\":0}]", 0, NULL);
    assert_int_equal(motion_from_keys(keys, &s, NULL, 2, names, &m, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "keys[1].at"));
    json_decref(keys);
    keys = json_loads("[{\"at\":0,\"face\":{\"jawOpen\":2}}]", 0, NULL);
    assert_int_equal(motion_from_keys(keys, &s, NULL, 2, names, &m, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "keys[0].face.jawOpen"));
    json_decref(keys);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_migrated, setup, teardown),
        cmocka_unit_test_setup_teardown(test_avatar_round_trip, setup, teardown),
        cmocka_unit_test_setup_teardown(test_avatar_textures, setup, teardown),
        cmocka_unit_test_setup_teardown(test_signs_and_search, setup, teardown),
        cmocka_unit_test_setup_teardown(test_rollback_writes_nothing, setup, teardown),
        cmocka_unit_test_setup_teardown(test_settings, setup, teardown),
        cmocka_unit_test_setup_teardown(test_seed, setup, teardown),
        cmocka_unit_test_setup_teardown(test_seed_failure_is_atomic, setup, teardown),
        cmocka_unit_test(test_text_fold),
        cmocka_unit_test(test_collation),
        cmocka_unit_test(test_motion_from_keys),
    };

    return cmocka_run_group_tests_name("store", tests, NULL, NULL);
}
