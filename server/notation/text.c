#include "notation/text.h"

#include <errno.h>
#include <stdint.h>
#include <string.h>

/* Decodes one code point at s; returns its length in bytes or 0 if the
 * bytes are not minimal, valid UTF-8. */
static int decode(const unsigned char *s, uint32_t *cp)
{
    if (s[0] < 0x80) {
        *cp = s[0];
        return 1;
    }
    if ((s[0] & 0xE0) == 0xC0 && (s[1] & 0xC0) == 0x80) {
        *cp = (uint32_t)(s[0] & 0x1F) << 6 | (s[1] & 0x3F);
        return *cp >= 0x80 ? 2 : 0;
    }
    if ((s[0] & 0xF0) == 0xE0 && (s[1] & 0xC0) == 0x80 && (s[2] & 0xC0) == 0x80) {
        *cp = (uint32_t)(s[0] & 0x0F) << 12 | (uint32_t)(s[1] & 0x3F) << 6 | (s[2] & 0x3F);
        return *cp >= 0x800 && (*cp < 0xD800 || *cp > 0xDFFF) ? 3 : 0;
    }
    if ((s[0] & 0xF8) == 0xF0 && (s[1] & 0xC0) == 0x80 && (s[2] & 0xC0) == 0x80 &&
        (s[3] & 0xC0) == 0x80) {
        *cp = (uint32_t)(s[0] & 0x07) << 18 | (uint32_t)(s[1] & 0x3F) << 12 |
              (uint32_t)(s[2] & 0x3F) << 6 | (s[3] & 0x3F);
        return *cp >= 0x10000 && *cp <= 0x10FFFF ? 4 : 0;
    }
    return 0;
}

static int encode(uint32_t cp, char *out)
{
    if (cp < 0x80) {
        out[0] = (char)cp;
        return 1;
    }
    if (cp < 0x800) {
        out[0] = (char)(0xC0 | cp >> 6);
        out[1] = (char)(0x80 | (cp & 0x3F));
        return 2;
    }
    if (cp < 0x10000) {
        out[0] = (char)(0xE0 | cp >> 12);
        out[1] = (char)(0x80 | ((cp >> 6) & 0x3F));
        out[2] = (char)(0x80 | (cp & 0x3F));
        return 3;
    }
    out[0] = (char)(0xF0 | cp >> 18);
    out[1] = (char)(0x80 | ((cp >> 12) & 0x3F));
    out[2] = (char)(0x80 | ((cp >> 6) & 0x3F));
    out[3] = (char)(0x80 | (cp & 0x3F));
    return 4;
}

static uint32_t fold(uint32_t cp)
{
    if (cp >= 'A' && cp <= 'Z')
        return cp + 0x20;
    if (cp >= 0x0410 && cp <= 0x042F) /* А..Я */
        return cp + 0x20;
    if (cp >= 0x0400 && cp <= 0x040F) /* Ѐ..Џ, among them Є І Ї */
        return cp + 0x50;
    if (cp == 0x0490) /* Ґ */
        return 0x0491;
    if (cp == 0x2019 || cp == 0x02BC) /* ’ and ʼ read as ' */
        return '\'';
    return cp;
}

int text_fold(const char *s, char *out, size_t outlen)
{
    const unsigned char *p = (const unsigned char *)s;
    size_t n = 0;

    while (*p) {
        uint32_t cp;
        char buf[4];
        int len = decode(p, &cp), w;

        if (len == 0)
            return -EINVAL;
        w = encode(fold(cp), buf);
        if (n + (size_t)w + 1 > outlen)
            return -ENOSPC;
        memcpy(out + n, buf, (size_t)w);
        n += (size_t)w;
        p += len;
    }
    if (outlen == 0)
        return -ENOSPC;
    out[n] = '\0';
    return (int)n;
}

int text_chars(const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    uint32_t cp;
    int n = 0, len;

    for (; *p; p += len, n++)
        if ((len = decode(p, &cp)) == 0)
            return -EINVAL;
    return n;
}

int text_valid(const char *s)
{
    const unsigned char *p = (const unsigned char *)s;

    while (*p) {
        uint32_t cp;
        int len = decode(p, &cp);

        if (len == 0 || (cp < 0x20 && cp != '\t' && cp != '\n') || cp == 0x7F)
            return 0;
        p += len;
    }
    return 1;
}

int text_line(const char *t, int max_chars, size_t max_bytes)
{
    int n = t ? text_chars(t) : -1;

    return n > 0 && n <= max_chars && strlen(t) < max_bytes && text_valid(t) && !strchr(t, '\n');
}

static int is_apostrophe(uint32_t cp)
{
    return cp == '\'' || cp == 0x2019 || cp == 0x02BC;
}

static int is_digit(uint32_t cp)
{
    return cp >= '0' && cp <= '9';
}

/* Letters and digits of the scripts a Ukrainian text is written in. */
static int is_word_char(uint32_t cp)
{
    return (cp >= '0' && cp <= '9') || (cp >= 'A' && cp <= 'Z') || (cp >= 'a' && cp <= 'z') ||
           (cp >= 0x00C0 && cp <= 0x024F && cp != 0x00D7 && cp != 0x00F7) ||
           (cp >= 0x0400 && cp <= 0x04FF);
}

int text_next_word(const char **p, char *word, size_t len)
{
    const unsigned char *s = (const unsigned char *)*p;
    size_t n = 0;
    uint32_t cp;
    int l = 0, digits = 0;

    /* Skip to the first letter. */
    while (*s && (l = decode(s, &cp)) > 0 && !is_word_char(cp))
        s += l;
    if (*s && l == 0)
        return -EINVAL;
    while (*s) {
        const unsigned char *next;
        uint32_t after;

        l = decode(s, &cp);
        if (l == 0)
            return -EINVAL;
        /* An apostrophe belongs to the word only between two letters; a
         * number ends where letters start (2024-му, 5G). */
        next = s + l;
        if (is_word_char(cp) ? n > 0 && is_digit(cp) != digits
                             : !(is_apostrophe(cp) && n > 0 && !digits && *next &&
                                 decode(next, &after) > 0 && is_word_char(after) && !is_digit(after)))
            break;
        if (n == 0)
            digits = is_digit(cp);
        if (n + (size_t)l + 1 > len)
            return -ENOSPC;
        memcpy(word + n, s, (size_t)l);
        n += (size_t)l;
        s = next;
    }
    word[n] = '\0';
    *p = (const char *)s;
    return (int)n;
}

int text_char(const char *s, char *out, size_t len)
{
    uint32_t cp;
    int l;

    if (!*s)
        return 0;
    l = decode((const unsigned char *)s, &cp);
    if (l == 0 || (size_t)l + 1 > len)
        return -EINVAL;
    memcpy(out, s, (size_t)l);
    out[l] = '\0';
    return l;
}

/* The place of a lower-case code point in the Ukrainian alphabet: Cyrillic
 * letters by the alphabet, everything else after them by code point. */
static uint32_t alphabet_rank(uint32_t cp)
{
    static const char order[] = "абвгґдеєжзиіїйклмнопрстуфхцчшщьюя";
    const unsigned char *p = (const unsigned char *)order;
    uint32_t c, rank = 1;
    int len;

    if (cp < 0x80)
        return cp; /* digits, spaces and Latin before Cyrillic */
    for (; *p; p += len, rank++) {
        len = decode(p, &c);
        if (c == cp)
            return 0x100 + rank;
    }
    return 0x200 + cp;
}

/* Decodes one code point of a[0..len), case-folded; 0 at the end. */
static int next_folded(const unsigned char **p, const unsigned char *end, uint32_t *cp)
{
    unsigned char buf[5] = {0};
    size_t n = (size_t)(end - *p) < 4 ? (size_t)(end - *p) : 4;
    int len;

    if (*p >= end)
        return 0;
    memcpy(buf, *p, n);
    len = decode(buf, cp);
    if (len == 0) {
        *cp = 0x10FFFF + (uint32_t)**p; /* a stray byte sorts last */
        len = 1;
    }
    *cp = fold(*cp);
    *p += len;
    return len;
}

int text_collate(const char *a, int alen, const char *b, int blen)
{
    const unsigned char *pa = (const unsigned char *)a, *pb = (const unsigned char *)b;
    const unsigned char *ea = pa + alen, *eb = pb + blen;
    uint32_t ca, cb;

    for (;;) {
        int la = next_folded(&pa, ea, &ca), lb = next_folded(&pb, eb, &cb);

        if (!la || !lb) {
            if (la || lb)
                return la ? 1 : -1;
            break;
        }
        if (ca != cb)
            return alphabet_rank(ca) < alphabet_rank(cb) ? -1 : 1;
    }
    /* Equal but for case: keep the order total and stable. */
    {
        int m = memcmp(a, b, (size_t)(alen < blen ? alen : blen));

        return m ? m : alen - blen;
    }
}
