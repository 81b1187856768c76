/* text: UTF-8 helpers for dictionary look-up. */
#ifndef ZHEST_TEXT_H
#define ZHEST_TEXT_H

#include <stddef.h>

/* Writes the case-folded form of the UTF-8 string `s` to out (at most
 * outlen bytes, NUL-terminated): ASCII and Cyrillic capitals (including the
 * Ukrainian Ґ Є І Ї) to lower case, the apostrophes ' ’ ʼ to one form.
 * Returns the length written, or -EINVAL if s is not valid UTF-8, or
 * -ENOSPC if it does not fit. */
int text_fold(const char *s, char *out, size_t outlen);

/* 1 if s is valid UTF-8 without control characters other than tab and newline. */
int text_valid(const char *s);

/* The number of characters (code points) of valid UTF-8 s, or -EINVAL. */
int text_chars(const char *s);

/* 1 if t is one line of text (a gloss, a word, a provenance): 1 to
 * max_chars characters of valid UTF-8, shorter than max_bytes, no control
 * characters, no newline; 0 otherwise (and for NULL). */
int text_line(const char *t, int max_chars, size_t max_bytes);

/* Finds the next word at *p: a run of letters, with the apostrophes ' ’ ʼ
 * between two of them, or a run of digits (a number). Punctuation and
 * spaces separate words, and a number ends where letters start.
 * Copies it (not folded) to word, advances *p past it and returns its
 * length; returns 0 at the end of the text, -ENOSPC for a word longer
 * than len, or -EINVAL for bad UTF-8. */
int text_next_word(const char **p, char *word, size_t len);

/* The first character of the UTF-8 string s, copied to out (len >= 5);
 * returns its length in bytes, 0 at the end, or -EINVAL. */
int text_char(const char *s, char *out, size_t len);

/* Compares two UTF-8 strings in Ukrainian alphabetical order (А Б В Г Ґ Д
 * Е Є Ж З И І Ї Й К ... Я, case-insensitive, ties broken by bytes); <0, 0
 * or >0 like strcmp. The lengths are in bytes; the strings need no NUL. */
int text_collate(const char *a, int alen, const char *b, int blen);

#endif
