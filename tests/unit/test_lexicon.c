/* Unit tests of the lexicon (store/lexicon) under ASan, over a small
 * dictionary in a temporary database: its answers are the store's, a
 * missing word stays missing while the generation stays, and a new
 * generation sees the dictionary as it is now. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>

#include "store/lexicon.h"
#include "store/store.h"
#include "tmpdb.h"

struct fixture {
    struct tmpdb db;
    struct store *st;
    struct lexicon *lx;
    int64_t mama, posture;
};

static int setup(void **state)
{
    struct fixture *f = calloc(1, sizeof(*f));

    if (!f || tmpdb_open(&f->db, &f->st) < 0 || lexicon_new(&f->lx) < 0)
        return -1;
    f->posture = tmpdb_add_sign(f->st, "ПОЧАТКОВЕ ПОЛОЖЕННЯ", "нейтральна поза", "posture");
    f->mama = tmpdb_add_sign(f->st, "МАМА", "мама", "sign");
    tmpdb_add_sign(f->st, "ЯК СПРАВИ", "як справи", "sign");
    tmpdb_add_sign(f->st, "М", "м", "letter");
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    struct fixture *f = *state;

    lexicon_free(f->lx);
    store_close(f->st);
    tmpdb_remove(&f->db);
    free(f);
    return 0;
}

static void test_answers(void **state)
{
    struct fixture *f = *state;
    struct store_sign s;
    int64_t id = 0;

    /* Twice: once from the store, once kept; the same both times. */
    for (int i = 0; i < 2; i++) {
        assert_int_equal(lexicon_word(f->lx, f->st, 1, "мама", 0, &id), 0);
        assert_int_equal(id, f->mama);
        assert_int_equal(lexicon_word(f->lx, f->st, 1, "мама", 1, &id), -ENOENT); /* not a letter */
        assert_int_equal(lexicon_word(f->lx, f->st, 1, "м", 1, &id), 0);
        assert_int_equal(lexicon_word(f->lx, f->st, 1, "тато", 0, &id), -ENOENT);
        assert_int_equal(lexicon_phrase_head(f->lx, f->st, 1, "як"), 0);
        assert_int_equal(lexicon_phrase_head(f->lx, f->st, 1, "мама"), -ENOENT);
        /* "нейтральна поза" is the posture's, which no text signs. */
        assert_int_equal(lexicon_phrase_head(f->lx, f->st, 1, "нейтральна"), -ENOENT);
        assert_int_equal(lexicon_sign(f->lx, f->st, 1, f->mama, &s), 0);
        assert_string_equal(s.gloss, "МАМА");
        assert_string_equal(s.kind, "sign");
        assert_null(s.description);
        assert_int_equal(s.nwords, 0);
        assert_int_equal(lexicon_posture(f->lx, f->st, 1, &s), 0);
        assert_int_equal(s.id, f->posture);
        assert_int_equal(lexicon_sign(f->lx, f->st, 1, 9999, &s), -ENOENT);
    }
}

static void test_generations(void **state)
{
    struct fixture *f = *state;
    int64_t id = 0, tato;

    assert_int_equal(lexicon_word(f->lx, f->st, 1, "тато", 0, &id), -ENOENT);
    tato = tmpdb_add_sign(f->st, "ТАТО", "тато", "sign");
    /* The writer has not moved the generation on: the kept answer holds. */
    assert_int_equal(lexicon_word(f->lx, f->st, 1, "тато", 0, &id), -ENOENT);
    assert_int_equal(lexicon_word(f->lx, f->st, 2, "тато", 0, &id), 0);
    assert_int_equal(id, tato);
    assert_int_equal(store_sign_delete(f->st, tato), 0);
    assert_int_equal(lexicon_word(f->lx, f->st, 3, "тато", 0, &id), -ENOENT);
    /* Without a lexicon every question goes to the store. */
    assert_int_equal(lexicon_word(NULL, f->st, 0, "мама", 0, &id), 0);
    assert_int_equal(id, f->mama);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_answers, setup, teardown),
        cmocka_unit_test_setup_teardown(test_generations, setup, teardown),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
