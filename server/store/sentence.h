/* sentence: what a sentence request asks to be signed, resolved against the
 * dictionary into its signs. Either a list (sign ids, words or glosses), or
 * Ukrainian text as people write it: read word by word with no fixed
 * number of words, the longest phrase of up to SENTENCE_PHRASE words that
 * is an entry signed as one, an inflected word signed by its lemma
 * (morph.h), a number by its sign or digit by digit, and any other word
 * fingerspelled. The signs are at most SENTENCE_MAX_SIGNS. */
#ifndef ZHEST_SENTENCE_H
#define ZHEST_SENTENCE_H

#include <stddef.h>

#include <jansson.h>

#include "engine/sequence.h"
#include "notation/inv.h"
#include "notation/morph.h"
#include "notation/sigml.h"
#include "store/lexicon.h"
#include "store/store.h"

#define SENTENCE_MAX_SIGNS SEQUENCE_MAX_PARTS
#define SENTENCE_PHRASE 3     /* words tried together as one dictionary entry */
#define SENTENCE_WORD_CHARS 40 /* letters of one word */

/* Why a request cannot be signed, as the API answers it. */
struct sentence_error {
    int status;       /* 400, 413 or 503 */
    const char *code; /* invalid, unknown_sign, unknown_word, too_large, unavailable */
    char message[256];
    char field[32];   /* "text", "signs[2]" */
};

struct sentence {
    struct store *st;
    struct morph *morph; /* NULL: inflected forms are not looked up */
    struct lexicon *lex; /* NULL: every word asked of the store */
    unsigned gen;        /* the dictionary's generation, for lex */
    int nsigns;
    struct store_sign signs[SENTENCE_MAX_SIGNS]; /* their names only (lexicon_sign) */
    int word[SENTENCE_MAX_SIGNS];   /* index in words of the word each sign renders, or -1 */
    int letter[SENTENCE_MAX_SIGNS]; /* 1 when it spells a letter of a word */
    json_t *words; /* text only: per word or phrase, what it became and how */
    struct sentence_error err;
};

/* Starts an empty sentence read from st through lex at generation gen
 * (lexicon.h; lex and morph may be NULL). */
void sentence_init(struct sentence *s, struct store *st, struct morph *morph, struct lexicon *lex,
                   unsigned gen);

/* Frees the words; s can be started again. */
void sentence_clear(struct sentence *s);

/* Adds item i of a list: a sign id (JSON integer) or a word or gloss of
 * the dictionary (JSON string). Returns 0, or < 0 with s->err set. */
int sentence_sign(struct sentence *s, const json_t *item, size_t i);

/* Adds the signs of UTF-8 text and sets s->words: one object per word or
 * phrase, {"text", "how", "fingerspelled"} with "sign" and "gloss" when it
 * became one sign and "lemma" when found by its lemma; how is "word" (a
 * form the entry lists), "lemma", "phrase", "number" or "fingerspelled".
 * Returns 0, or < 0 with s->err set (the text has no words, a word is
 * longer than SENTENCE_WORD_CHARS letters or has a letter with no sign,
 * too many signs, the store cannot be read). */
int sentence_text(struct sentence *s, const char *text);

/* Adds the signs of a SiGML document (read by sigml_parse, notation/sigml.h):
 * each <hns_sign> becomes an entry made on the spot, not stored: id
 * -(1 + its index), kind "sign", its gloss and its description as JSON
 * text, read against inv. s->words gets one {"text": gloss, "how":
 * "sigml", "approximations": [...]} per sign, and each sign renders its
 * own. Returns 0, or < 0 with s->err set (field "sigml", the message
 * naming the sign by number and gloss and the symbol by position). */
int sentence_sigml(struct sentence *s, const struct sigml_doc *doc, const struct inventory *inv);

#endif
