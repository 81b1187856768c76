/* morph: Ukrainian morphology for dictionary look-up. An inflected form
 * (маму, бачив) gives its lemmas, the dictionary forms (мама, бачити), from
 * a hunspell dictionary: Debian's hunspell-uk (/usr/share/hunspell/uk_UA)
 * through libhunspell's stemmer. */
#ifndef ZHEST_MORPH_H
#define ZHEST_MORPH_H

#define MORPH_DICT_DEFAULT "/usr/share/hunspell/uk_UA"
#define MORPH_WORD_MAX 256 /* bytes of one lemma, with its NUL */
#define MORPH_LEMMAS_MAX 8

struct morph;

/* Loads the dictionary path.aff + path.dic (the files must exist and the
 * .aff declare SET UTF-8, the encoding zhest's text is in). On success *out
 * is owned by the caller (morph_free). Returns 0, -ENOENT when a file is
 * missing, -ENOTSUP for another encoding, or -ENOMEM. */
int morph_open(const char *path, struct morph **out);

void morph_free(struct morph *m);

/* The lemmas of the UTF-8 word, case-folded (text_fold), without
 * duplicates and without the word itself, at most MORPH_LEMMAS_MAX: out
 * gets them in the dictionary's order, *n their number (0 for an unknown
 * word or when m is NULL: no dictionary). Safe to call from several
 * threads (hunspell is not: calls are serialised). Returns 0. */
int morph_lemmas(struct morph *m, const char *word, char (*out)[MORPH_WORD_MAX], int *n);

#endif
