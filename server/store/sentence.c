#include "store/sentence.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "notation/sigml.h"
#include "notation/text.h"

#define WORD_BYTES (4 * SENTENCE_WORD_CHARS + 1)
#define PHRASE_BYTES (SENTENCE_PHRASE * WORD_BYTES)

void sentence_init(struct sentence *s, struct store *st, struct morph *morph, struct lexicon *lex,
                   unsigned gen)
{
    memset(s, 0, sizeof(*s));
    s->st = st;
    s->morph = morph;
    s->lex = lex;
    s->gen = gen;
}

void sentence_clear(struct sentence *s)
{
    json_decref(s->words);
    sentence_init(s, s->st, s->morph, s->lex, s->gen);
}

/* Sets s->err; returns rc. */
static int fail(struct sentence *s, int rc, int status, const char *code, const char *field,
                const char *fmt, ...)
{
    va_list ap;

    s->err.status = status;
    s->err.code = code;
    snprintf(s->err.field, sizeof(s->err.field), "%s", field);
    va_start(ap, fmt);
    vsnprintf(s->err.message, sizeof(s->err.message), fmt, ap);
    va_end(ap);
    return rc;
}

/* Appends sign id, rendering word `word` (or -1). */
static int add(struct sentence *s, int64_t id, int word, int letter, const char *field)
{
    int rc;

    if (s->nsigns == SENTENCE_MAX_SIGNS)
        return fail(s, -E2BIG, 413, "too_large", field,
                    "the sentence has more than %d signs and letters", SENTENCE_MAX_SIGNS);
    rc = lexicon_sign(s->lex, s->st, s->gen, id, &s->signs[s->nsigns]);
    if (rc == -ENOENT)
        return fail(s, rc, 400, "unknown_sign", field, "no sign has this id");
    if (rc < 0)
        return fail(s, rc, 503, "unavailable", field, "the dictionary cannot be read");
    s->word[s->nsigns] = word;
    s->letter[s->nsigns] = letter;
    s->nsigns++;
    return 0;
}

int sentence_sign(struct sentence *s, const json_t *v, size_t i)
{
    char field[32], folded[512];
    int64_t id = 0;

    snprintf(field, sizeof(field), "signs[%zu]", i);
    if (json_is_integer(v))
        id = json_integer_value(v);
    else if (json_is_string(v) && text_fold(json_string_value(v), folded, sizeof(folded)) >= 0 &&
             lexicon_word(s->lex, s->st, s->gen, folded, 0, &id) < 0)
        id = 0;
    if (id <= 0)
        return fail(s, -EINVAL, 400, "unknown_sign", field,
                    "not a sign id, word or gloss of the dictionary");
    return add(s, id, -1, 0, field);
}

/* The sign of a case-folded word or phrase: 1 and *id when the dictionary
 * has one, 0 when not, < 0 when it cannot be read. */
static int lookup(struct sentence *s, const char *folded, int letter, int64_t *id)
{
    int rc = lexicon_word(s->lex, s->st, s->gen, folded, letter, id);

    if (rc == -ENOENT)
        return 0;
    if (rc < 0)
        return fail(s, rc, 503, "unavailable", "text", "the dictionary cannot be read");
    return 1;
}

/* Records word w of the text: what it was written as and how it was signed. */
static int note(struct sentence *s, const char *text, const char *how, int from, const char *lemma)
{
    json_t *o = json_pack("{s:s, s:s, s:b}", "text", text, "how", how, "fingerspelled",
                          strcmp(how, "fingerspelled") == 0);

    /* One sign for the word: say which. */
    if (o && s->nsigns == from + 1 && !s->letter[from]) {
        json_object_set_new(o, "sign", json_integer(s->signs[from].id));
        json_object_set_new(o, "gloss", json_string(s->signs[from].gloss));
    }
    if (o && lemma)
        json_object_set_new(o, "lemma", json_string(lemma));
    if (!o || json_array_append_new(s->words, o) < 0)
        return fail(s, -ENOMEM, 503, "unavailable", "text", "out of memory");
    return 0;
}

/* Signs word w (or a phrase) as sign id, and records how. */
static int sign_word(struct sentence *s, int64_t id, const char *text, const char *how, int w,
                     const char *lemma)
{
    int rc = add(s, id, w, 0, "text");

    return rc < 0 ? rc : note(s, text, how, s->nsigns - 1, lemma);
}

/* Fingerspells `word` (word w of the text): a letter sign per character. */
static int spell(struct sentence *s, const char *word, int w)
{
    char ch[8], folded[16];
    int64_t id;
    int n, rc;

    for (const char *p = word; (n = text_char(p, ch, sizeof(ch))) > 0; p += n) {
        if (text_fold(ch, folded, sizeof(folded)) < 0 || strcmp(folded, "'") == 0)
            continue;
        rc = lookup(s, folded, 1, &id);
        if (rc == 0)
            return fail(s, -EINVAL, 400, "unknown_word", "text",
                        "word %d (\"%s\") has no sign, and \"%s\" no letter to spell it", w + 1,
                        word, ch);
        if (rc > 0)
            rc = add(s, id, w, 1, "text");
        if (rc < 0)
            return rc;
    }
    return 0;
}

/* A number: its own sign when the dictionary has one (1 to 10 in the seed),
 * else each digit's sign, else the digit's name fingerspelled. */
static int number(struct sentence *s, const char *digits, int w)
{
    static const char *const names[10] = {"нуль", "один", "два", "три", "чотири",
                                          "п'ять", "шість", "сім", "вісім", "дев'ять"};
    int64_t id;
    int rc = lookup(s, digits, 0, &id);

    if (rc > 0)
        return add(s, id, w, 0, "text");
    for (const char *d = digits; rc == 0 && *d; d++) {
        char one[2] = {*d, '\0'};
        int found = lookup(s, one, 0, &id);

        rc = found > 0 ? add(s, id, w, 0, "text") : found == 0 ? spell(s, names[*d - '0'], w) : found;
    }
    return rc;
}

/* Signs one word (w of the text): as written, by its lemma, as a number,
 * or fingerspelled. */
static int word(struct sentence *s, const char *text, int w)
{
    char folded[WORD_BYTES], lemmas[MORPH_LEMMAS_MAX][MORPH_WORD_MAX];
    int from = s->nsigns, n = 0, rc;
    int64_t id;

    if (text[0] >= '0' && text[0] <= '9') {
        rc = number(s, text, w);
        return rc < 0 ? rc : note(s, text, "number", from, NULL);
    }
    if (text_fold(text, folded, sizeof(folded)) < 0)
        return fail(s, -EINVAL, 400, "invalid", "text", "the text is not UTF-8");
    rc = lookup(s, folded, 0, &id);
    if (rc != 0)
        return rc < 0 ? rc : sign_word(s, id, text, "word", w, NULL);
    morph_lemmas(s->morph, text, lemmas, &n);
    for (int i = 0; i < n; i++) {
        rc = lookup(s, lemmas[i], 0, &id);
        if (rc != 0)
            return rc < 0 ? rc : sign_word(s, id, text, "lemma", w, lemmas[i]);
    }
    rc = spell(s, text, w);
    return rc < 0 ? rc : note(s, text, "fingerspelled", from, NULL);
}

/* Reads the next word of the text into out; 1, 0 at the end, or < 0. */
static int next_word(struct sentence *s, const char **p, char *out, int nth)
{
    int rc = text_next_word(p, out, WORD_BYTES);

    if (rc == -ENOSPC || (rc > 0 && text_chars(out) > SENTENCE_WORD_CHARS))
        return fail(s, -EINVAL, 400, "invalid", "text", "word %d is longer than %d letters", nth + 1,
                    SENTENCE_WORD_CHARS);
    if (rc < 0)
        return fail(s, rc, 400, "invalid", "text", "the text is not UTF-8");
    return rc > 0;
}

/* The longest phrase of 2..n words of win that is an entry: its length
 * (0 for none) and *id, or < 0. phrase gets its text as written. */
static int phrase(struct sentence *s, char (*win)[WORD_BYTES], int n, char *text, int64_t *id)
{
    char folded[PHRASE_BYTES];
    int head;

    if (n < 2 || text_fold(win[0], folded, sizeof(folded)) < 0)
        return 0;
    head = lexicon_phrase_head(s->lex, s->st, s->gen, folded);
    if (head == -ENOENT)
        return 0; /* no phrase begins with this word */
    if (head < 0)
        return fail(s, head, 503, "unavailable", "text", "the dictionary cannot be read");
    for (int len = n; len >= 2; len--) {
        int rc;

        text[0] = '\0';
        for (int k = 0; k < len; k++) {
            if (k)
                strcat(text, " ");
            strcat(text, win[k]);
        }
        if (text_fold(text, folded, sizeof(folded)) < 0)
            continue;
        rc = lookup(s, folded, 0, id);
        if (rc != 0)
            return rc < 0 ? rc : len;
    }
    return 0;
}

int sentence_text(struct sentence *s, const char *text)
{
    /* The words not yet signed: a window of the next SENTENCE_PHRASE. */
    char win[SENTENCE_PHRASE][WORD_BYTES], joined[PHRASE_BYTES];
    const char *p = text;
    int nwin = 0, nread = 0, more = 1, rc = 0;

    s->words = json_array();
    if (!s->words)
        return fail(s, -ENOMEM, 503, "unavailable", "text", "out of memory");
    for (;;) {
        int64_t id;
        int len, w = (int)json_array_size(s->words);

        while (more && nwin < SENTENCE_PHRASE) {
            rc = next_word(s, &p, win[nwin], nread);
            if (rc < 0)
                return rc;
            more = rc;
            nwin += rc;
            nread += rc;
        }
        if (nwin == 0)
            break;
        len = phrase(s, win, nwin, joined, &id);
        if (len < 0)
            return len;
        rc = len > 0 ? sign_word(s, id, joined, "phrase", w, NULL) : word(s, win[0], w);
        if (rc < 0)
            return rc;
        len = len ? len : 1;
        memmove(win, win + len, (size_t)(nwin - len) * sizeof(win[0]));
        nwin -= len;
    }
    if (nread == 0)
        return fail(s, -EINVAL, 400, "invalid", "text", "the text has no words");
    return 0;
}

/* Sign i of doc as an entry made on the spot, with its word. */
static int sigml_entry(struct sentence *s, const struct sigml_doc *doc, int i, const struct inventory *inv)
{
    const struct sigml_sign *g = &doc->signs[i];
    struct store_sign *e = &s->signs[s->nsigns];
    json_t *notes = json_array(), *d = NULL;
    struct hns_error herr;
    int rc = notes ? sigml_sign_description(g, inv, &d, notes, &herr) : -ENOMEM;

    if (rc == -EINVAL) {
        json_decref(notes);
        return fail(s, rc, 400, "invalid", "sigml", "sign %d%s%s%s: symbol %d%s%s%s: %s", i + 1,
                    g->gloss[0] ? " (" : "", g->gloss, g->gloss[0] ? ")" : "", herr.pos,
                    herr.name[0] ? " (" : "", herr.name, herr.name[0] ? ")" : "", herr.message);
    }
    memset(e, 0, sizeof(*e));
    e->id = -(1 + (int64_t)i);
    snprintf(e->gloss, sizeof(e->gloss), "%s", g->gloss);
    snprintf(e->kind, sizeof(e->kind), "sign");
    e->description = rc == 0 ? json_dumps(d, JSON_COMPACT | JSON_REAL_PRECISION(7)) : NULL;
    if (e->description)
        rc = json_array_append_new(s->words, json_pack("{s:s, s:s, s:O}", "text", g->gloss, "how",
                                                       "sigml", "approximations", notes));
    json_decref(d);
    json_decref(notes);
    if (rc < 0 || !e->description) {
        store_sign_clear(e);
        return fail(s, -ENOMEM, 503, "unavailable", "sigml", "out of memory");
    }
    s->word[s->nsigns] = i;
    s->letter[s->nsigns] = 0;
    s->nsigns++;
    return 0;
}

int sentence_sigml(struct sentence *s, const struct sigml_doc *doc, const struct inventory *inv)
{
    int rc = 0;

    /* SIGML_MAX_SIGNS (100) is below SENTENCE_MAX_SIGNS: the parser bounds it */
    s->words = json_array();
    if (!s->words)
        rc = fail(s, -ENOMEM, 503, "unavailable", "sigml", "out of memory");
    for (int i = 0; rc == 0 && i < doc->nsigns; i++)
        rc = sigml_entry(s, doc, i, inv);
    return rc;
}
