/* Unit tests of sentence resolution (store/sentence) under ASan, over a
 * small dictionary in a temporary database and the hunspell-uk dictionary:
 * 100 words and more (a 100-word array once overflowed), the limits,
 * lemmas, phrases, numbers digit by digit, fingerspelling, and sign lists.
 * Expected signs come from Ukrainian: маму is a form of мама. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "notation/morph.h"
#include "store/sentence.h"
#include "store/store.h"
#include "tmpdb.h"

struct fixture {
    struct tmpdb db;
    struct store *st;
    struct morph *morph;
    struct sentence sen;
};

static int setup(void **state)
{
    static const char *const letters[][2] = {{"Ж", "ж"}, {"О", "о"}, {"Р", "р"}, {"Н", "н"},
                                             {"У", "у"}, {"Л", "л"}, {"Ь", "ь"}, {"Б", "б"}};
    struct fixture *f = calloc(1, sizeof(*f));

    if (tmpdb_open(&f->db, &f->st) < 0)
        return -1;
    if (morph_open(MORPH_DICT_DEFAULT, &f->morph) < 0) {
        fprintf(stderr, "no hunspell dictionary at %s\n", MORPH_DICT_DEFAULT);
        return -1;
    }
    store_begin(f->st);
    tmpdb_add_sign(f->st, "МАМА", "мама", "sign");
    tmpdb_add_sign(f->st, "ЯК", "як", "sign");
    tmpdb_add_sign(f->st, "ЯК СПРАВИ", "як справи", "sign");
    tmpdb_add_sign(f->st, "ОДИН", "1", "sign");
    tmpdb_add_sign(f->st, "ДВА", "2", "sign");
    tmpdb_add_sign(f->st, "ДЕСЯТЬ", "10", "sign");
    for (size_t i = 0; i < sizeof(letters) / sizeof(letters[0]); i++)
        tmpdb_add_sign(f->st, letters[i][0], letters[i][1], "letter");
    store_commit(f->st);
    sentence_init(&f->sen, f->st, f->morph, NULL, 0);
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    struct fixture *f = *state;

    sentence_clear(&f->sen);
    morph_free(f->morph);
    store_close(f->st);
    tmpdb_remove(&f->db);
    free(f);
    return 0;
}

/* "мама мама ... " with n words. */
static char *repeat(const char *word, int n)
{
    size_t len = strlen(word) + 1;
    char *s = malloc(len * (size_t)n + 1);

    s[0] = '\0';
    for (int i = 0; i < n; i++) {
        strcat(s, word);
        strcat(s, " ");
    }
    return s;
}

static const char *how(const struct sentence *s, size_t w)
{
    return json_string_value(json_object_get(json_array_get(s->words, w), "how"));
}

static void glosses(const struct sentence *s, char *out, size_t len)
{
    out[0] = '\0';
    for (int i = 0; i < s->nsigns; i++)
        snprintf(out + strlen(out), len - strlen(out), "%s%s", i ? " " : "", s->signs[i].gloss);
}

static void test_many_words(void **state)
{
    struct fixture *f = *state;
    char *text = repeat("мама", 100);

    assert_int_equal(sentence_text(&f->sen, text), 0);
    assert_int_equal(f->sen.nsigns, 100);
    assert_int_equal((int)json_array_size(f->sen.words), 100);
    for (int i = 0; i < 100; i++) {
        assert_string_equal(f->sen.signs[i].gloss, "МАМА");
        assert_int_equal(f->sen.word[i], i);
    }
    free(text);
    sentence_clear(&f->sen);
    /* More than a sentence holds: 413 naming text. */
    text = repeat("мама", SENTENCE_MAX_SIGNS + 1);
    assert_int_equal(sentence_text(&f->sen, text), -E2BIG);
    assert_int_equal(f->sen.err.status, 413);
    assert_string_equal(f->sen.err.field, "text");
    free(text);
}

static void test_refused(void **state)
{
    struct fixture *f = *state;
    char text[128];

    snprintf(text, sizeof(text), "мама %s", "аааааааааааааааааааааааааааааааааааааааааа"); /* 41 */
    assert_int_equal(sentence_text(&f->sen, text), -EINVAL);
    assert_int_equal(f->sen.err.status, 400);
    assert_non_null(strstr(f->sen.err.message, "word 2"));
    sentence_clear(&f->sen);
    assert_int_equal(sentence_text(&f->sen, " ... !"), -EINVAL);
    assert_string_equal(f->sen.err.message, "the text has no words");
    sentence_clear(&f->sen);
    /* A letter with no sign to spell it: the word is named. */
    assert_int_equal(sentence_text(&f->sen, "мама Оля"), -EINVAL);
    assert_string_equal(f->sen.err.code, "unknown_word");
    assert_non_null(strstr(f->sen.err.message, "Оля"));
}

static void test_lemmas_phrases_numbers(void **state)
{
    struct fixture *f = *state;
    char got[256];

    assert_int_equal(sentence_text(&f->sen, "Маму, мамою! Як справи? як 2 10 120 Жорж"), 0);
    glosses(&f->sen, got, sizeof(got));
    /* 120: no sign for the number or for 0, so 0 is spelled нуль. */
    assert_string_equal(got, "МАМА МАМА ЯК СПРАВИ ЯК ДВА ДЕСЯТЬ ОДИН ДВА Н У Л Ь Ж О Р Ж");
    assert_string_equal(how(&f->sen, 0), "lemma");
    assert_string_equal(json_string_value(json_object_get(json_array_get(f->sen.words, 0), "lemma")),
                        "мама");
    assert_string_equal(how(&f->sen, 1), "lemma");
    assert_string_equal(how(&f->sen, 2), "phrase");
    assert_string_equal(how(&f->sen, 3), "word");
    assert_string_equal(how(&f->sen, 4), "number");
    assert_string_equal(how(&f->sen, 6), "number");
    assert_string_equal(how(&f->sen, 7), "fingerspelled");
    assert_int_equal(f->sen.letter[8], 1); /* Н of нуль */
    assert_int_equal(f->sen.word[8], 6);
    assert_null(json_object_get(json_array_get(f->sen.words, 6), "sign"));
    assert_non_null(json_object_get(json_array_get(f->sen.words, 5), "sign"));
}

static void test_without_morphology(void **state)
{
    struct fixture *f = *state;

    sentence_init(&f->sen, f->st, NULL, NULL, 0);
    assert_int_equal(sentence_text(&f->sen, "мама"), 0);
    assert_string_equal(how(&f->sen, 0), "word");
    sentence_clear(&f->sen);
    /* маму is spelled, and this dictionary has no М: refused by name. */
    assert_int_equal(sentence_text(&f->sen, "маму"), -EINVAL);
    assert_string_equal(f->sen.err.code, "unknown_word");
}

static void test_sign_list(void **state)
{
    struct fixture *f = *state;
    json_t *word = json_string("МАМА"), *id = json_integer(2), *bad = json_string("нісенітниця");

    assert_int_equal(sentence_sign(&f->sen, word, 0), 0);
    assert_int_equal(sentence_sign(&f->sen, id, 1), 0);
    assert_int_equal(f->sen.nsigns, 2);
    assert_string_equal(f->sen.signs[1].gloss, "ЯК");
    assert_int_equal(f->sen.word[0], -1);
    assert_int_equal(sentence_sign(&f->sen, bad, 2), -EINVAL);
    assert_string_equal(f->sen.err.field, "signs[2]");
    assert_null(f->sen.words);
    json_decref(word);
    json_decref(id);
    json_decref(bad);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_many_words, setup, teardown),
        cmocka_unit_test_setup_teardown(test_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_lemmas_phrases_numbers, setup, teardown),
        cmocka_unit_test_setup_teardown(test_without_morphology, setup, teardown),
        cmocka_unit_test_setup_teardown(test_sign_list, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
