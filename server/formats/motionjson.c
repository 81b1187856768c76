/* motionjson: Motion JSON streamed into one buffer (see motionjson.h). */
#include "formats/motionjson.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* The widest number written: "-9223372036854775808" with a point, a comma. */
#define NUM_MAX 24

struct out {
    char *p;
    size_t len, cap;
    int failed;
};

/* Makes room for n more bytes. Returns 0 or -ENOMEM (then o->failed). */
static int reserve(struct out *o, size_t n)
{
    size_t cap = o->cap ? o->cap : 4096;
    char *p;

    if (o->failed)
        return -ENOMEM;
    if (o->len + n <= o->cap)
        return 0;
    while (cap < o->len + n)
        cap *= 2;
    p = realloc(o->p, cap);
    if (!p) {
        o->failed = 1;
        return -ENOMEM;
    }
    o->p = p;
    o->cap = cap;
    return 0;
}

static void put(struct out *o, const char *s, size_t n)
{
    if (reserve(o, n) == 0) {
        memcpy(o->p + o->len, s, n);
        o->len += n;
    }
}

static void puts_(struct out *o, const char *s)
{
    put(o, s, strlen(s));
}

/* A JSON string: quotes, and \", \\ and \u00XX for control bytes; UTF-8
 * passes through as it is. */
static void put_string(struct out *o, const char *s)
{
    static const char hex[] = "0123456789abcdef";

    put(o, "\"", 1);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        char esc[6] = {'\\', 'u', '0', '0', hex[c >> 4], hex[c & 15]};

        if (c == '"' || c == '\\')
            put(o, (const char[]){'\\', (char)c}, 2);
        else if (c < 0x20)
            put(o, esc, sizeof esc);
        else
            put(o, (const char *)&c, 1);
    }
    put(o, "\"", 1);
}

/* "00" to "99", two digits at a time. */
static const char pairs[201] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                               "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                               "8081828384858687888990919293949596979899";

/* Writes u in decimal at p; returns the length. */
static size_t whole(unsigned long long u, char *p)
{
    char tmp[NUM_MAX];
    size_t n = sizeof tmp;

    while (u >= 100) {
        n -= 2;
        memcpy(tmp + n, pairs + 2 * (u % 100), 2);
        u /= 100;
    }
    if (u >= 10) {
        n -= 2;
        memcpy(tmp + n, pairs + 2 * u, 2);
    } else {
        tmp[--n] = (char)('0' + u);
    }
    memcpy(p, tmp + n, sizeof tmp - n);
    return sizeof tmp - n;
}

/* Writes v / 10^decimals (decimals 0 to 3) as the shortest decimal (no
 * trailing zeros, no point for a whole number) at p, which has NUM_MAX
 * bytes. Returns the length. */
static size_t fixed(long long v, int decimals, char *p)
{
    static const unsigned scale[] = {1, 10, 100, 1000};
    unsigned long long u = v < 0 ? 0ull - (unsigned long long)v : (unsigned long long)v;
    unsigned frac = (unsigned)(u % scale[decimals]);
    size_t len = 0;
    char digits[3];
    int keep = decimals;

    if (v < 0)
        p[len++] = '-';
    len += whole(u / scale[decimals], p + len);
    if (frac == 0)
        return len;
    for (int i = decimals - 1; i >= 0; i--, frac /= 10)
        digits[i] = (char)('0' + frac % 10);
    while (digits[keep - 1] == '0')
        keep--;
    p[len++] = '.';
    memcpy(p + len, digits, (size_t)keep);
    return len + (size_t)keep;
}

/* A row of n numbers, each round(x[i] * scale) / 10^decimals: the same
 * rounding as motion_to_json's. */
static void put_row(struct out *o, const float *x, int n, int degrees, double scale, int decimals)
{
    if (reserve(o, (size_t)n * NUM_MAX + 2) < 0)
        return;
    o->p[o->len++] = '[';
    for (int i = 0; i < n; i++) {
        double v;

        if (i)
            o->p[o->len++] = ',';
        if (x[i] == 0.0f) { /* most of them: bones and morphs at rest */
            o->p[o->len++] = '0';
            continue;
        }
        v = degrees ? (double)glm_deg(x[i]) * scale : (double)x[i] * scale;
        /* Non-finite or beyond what a long long holds: never from a motion
         * that rendered, and written as 0 rather than as invalid JSON. */
        o->len += fixed(!(fabs(v) < 9e18) ? 0 : fabs(v) < 0x1p52 ? motion_round(v) : (long long)round(v), decimals,
                        o->p + o->len);
    }
    o->p[o->len++] = ']';
}

/* The rows of n numbers each of frames `rows` (nframes of them), each
 * written as put_row does; a row the same bit for bit as the one before
 * (a held pose: a quarter of a ten-word sentence's frames, most of its
 * face's) is the same text, copied. */
static void put_rows(struct out *o, const float *rows, int nframes, int n, int degrees, double scale,
                     int decimals)
{
    size_t row = sizeof(float) * (size_t)n, at = 0, len = 0;

    for (int f = 0; f < nframes; f++) {
        const float *x = &rows[(size_t)f * (size_t)n];

        if (f)
            put(o, ",", 1);
        if (f && n > 0 && memcmp(x, x - n, row) == 0 && reserve(o, len) == 0) {
            memcpy(o->p + o->len, o->p + at, len);
            o->len += len;
            continue;
        }
        at = o->len;
        put_row(o, x, n, degrees, scale, decimals);
        len = o->len - at;
    }
}

/* A small JSON value as jansson writes it compactly, into the buffer. */
static void put_json(struct out *o, const json_t *j)
{
    size_t n = json_dumpb(j, NULL, 0, JSON_COMPACT | JSON_REAL_PRECISION(7));

    if (n == 0) {
        o->failed = 1;
        return;
    }
    if (reserve(o, n) == 0)
        o->len += json_dumpb(j, o->p + o->len, n, JSON_COMPACT | JSON_REAL_PRECISION(7));
}

int motionjson_write(const struct motion *m, const struct skel *s, const char *avatar_id,
                     const json_t *segments, const json_t *words, char **out, size_t *len)
{
    struct out o = {0};
    int nchan = m->nbones * 3;
    char num[NUM_MAX];

    if (m->nbones != s->n || m->nframes < 0 || m->nmorphs < 0)
        return -EINVAL;
    /* Room for what an answer most likely takes (2.7 bytes a number in a
     * ten-word sentence), so that it is not moved as it grows. */
    reserve(&o, (size_t)m->nframes * (size_t)(nchan + m->nmorphs) * 4 + 8192);
    puts_(&o, "{\"fps\":");
    put(&o, num, fixed(m->fps, 0, num));
    puts_(&o, ",\"avatar\":");
    put_string(&o, avatar_id);
    puts_(&o, ",\"bones\":[");
    for (int b = 0; b < s->n; b++) {
        if (b)
            put(&o, ",", 1);
        put_string(&o, s->bones[b].name);
    }
    puts_(&o, "],\"frames\":[");
    /* Two decimals of a degree are far below what the eye can see. */
    put_rows(&o, m->frames, m->nframes, nchan, 1, 100.0, 2);
    puts_(&o, "],\"morphs\":{\"names\":[");
    for (int i = 0; i < m->nmorphs; i++) {
        if (i)
            put(&o, ",", 1);
        put_string(&o, m->morph_names[i]);
    }
    puts_(&o, "],\"frames\":[");
    put_rows(&o, m->morphs, m->nframes, m->nmorphs, 0, 1000.0, 3);
    puts_(&o, "]},\"segments\":");
    if (segments)
        put_json(&o, segments);
    else
        puts_(&o, "[]");
    if (words) {
        puts_(&o, ",\"words\":");
        put_json(&o, words);
    }
    put(&o, "}", 2); /* with the NUL */
    if (o.failed) {
        free(o.p);
        return -ENOMEM;
    }
    /* The answer is kept (the cache counts its length): no slack. */
    *out = o.len < o.cap ? realloc(o.p, o.len) : o.p;
    if (!*out)
        *out = o.p;
    *len = o.len - 1;
    return 0;
}
