/* lexicon: what a sentence asks of the dictionary (which sign a folded word
 * or letter is, whether a word begins a phrase, what a sign is called,
 * which sign is the neutral posture),
 * kept in memory for one generation of the dictionary, so that a sentence
 * of words met before reads no SQLite. The generation is a number the
 * dictionary's writers bump after each commit; the caller reads it before
 * it asks, so what is kept under a generation is never older than it.
 * Asked with another generation, the lexicon forgets what it holds. Safe
 * to use from every thread; a NULL lexicon asks the store every time. */
#ifndef ZHEST_LEXICON_H
#define ZHEST_LEXICON_H

#include <stdint.h>

#include "store/store.h"

struct lexicon;

/* On success *out is owned by the caller (lexicon_free). Returns 0 or -ENOMEM. */
int lexicon_new(struct lexicon **out);
void lexicon_free(struct lexicon *lx); /* NULL is fine */

/* store_word_sign through the lexicon: 0 and *id, -ENOENT or < 0. */
int lexicon_word(struct lexicon *lx, struct store *st, unsigned gen, const char *folded, int letter,
                 int64_t *id);

/* store_phrase_head through the lexicon: 0, -ENOENT or < 0. */
int lexicon_phrase_head(struct lexicon *lx, struct store *st, unsigned gen, const char *word);

/* Sign `id` as a sentence names it: *out gets its id, gloss, kind,
 * verified, demo and revision; its words and texts are left empty (NULL),
 * so it needs no store_sign_clear. Returns 0, -ENOENT or < 0. */
int lexicon_sign(struct lexicon *lx, struct store *st, unsigned gen, int64_t id,
                 struct store_sign *out);

/* The neutral posture (store_posture_id) as lexicon_sign gives it. */
int lexicon_posture(struct lexicon *lx, struct store *st, unsigned gen, struct store_sign *out);

#endif
