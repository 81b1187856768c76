/* pngcheck: whole PNGs pass and any cut or inconsistent one is refused.
 * The PNGs are built here from the specification's layout (signature,
 * chunks of length, type, data and CRC-32, zlib data of filtered rows);
 * the raw sizes are counted by hand in the comments. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <string.h>

#include <zlib.h>

#include "formats/pngcheck.h"

struct png {
    uint8_t b[4096];
    size_t n;
};

static void put32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

static void chunk(struct png *p, const char *type, const uint8_t *data, uint32_t len)
{
    uint8_t *c = p->b + p->n;

    assert_true(p->n + 12 + len <= sizeof(p->b));
    put32(c, len);
    memcpy(c + 4, type, 4);
    if (len)
        memcpy(c + 8, data, len);
    put32(c + 8 + len, (uint32_t)crc32(crc32(0L, Z_NULL, 0), c + 4, len + 4));
    p->n += 12 + len;
}

/* Signature and IHDR. */
static void start(struct png *p, uint32_t w, uint32_t h, uint8_t depth, uint8_t type, uint8_t interlace)
{
    static const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    uint8_t ihdr[13] = {0};

    memcpy(p->b, sig, 8);
    p->n = 8;
    put32(ihdr, w);
    put32(ihdr + 4, h);
    ihdr[8] = depth;
    ihdr[9] = type;
    ihdr[12] = interlace;
    chunk(p, "IHDR", ihdr, 13);
}

/* IDAT chunks of `raw` zero bytes deflated, cut into `pieces` chunks, with
 * a tEXt between the first two when `apart`; then IEND. */
static void finish(struct png *p, size_t raw, int pieces, int apart)
{
    uint8_t zeros[512] = {0}, z[1024];
    uLongf zn = sizeof(z);
    size_t at = 0;

    assert_true(raw <= sizeof(zeros));
    assert_int_equal(compress(z, &zn, zeros, raw), Z_OK);
    for (int i = 0; i < pieces; i++) {
        size_t len = i == pieces - 1 ? zn - at : zn / (size_t)pieces;

        chunk(p, "IDAT", z + at, (uint32_t)len);
        at += len;
        if (i == 0 && apart)
            chunk(p, "tEXt", (const uint8_t *)"a\0b", 3);
    }
    chunk(p, "IEND", NULL, 0);
}

static int check(const struct png *p, size_t n)
{
    const char *why = NULL;
    int rc = pngcheck(p->b, n, &why);

    assert_true(rc == 0 ? why == NULL : why != NULL && strlen(why) > 10);
    return rc;
}

/* 4x4 RGB, 8 bits: 4 rows of 1 filter byte + 12 = 52 bytes. */
static void rgb4(struct png *p, size_t raw, int pieces, int apart)
{
    start(p, 4, 4, 8, 2, 0);
    finish(p, raw, pieces, apart);
}

static void test_whole(void **state)
{
    struct png p;
    uint32_t w = 0, h = 0;

    (void)state;
    rgb4(&p, 52, 1, 0);
    assert_int_equal(check(&p, p.n), 0);
    assert_int_equal(pngcheck_size(p.b, p.n, &w, &h), 0);
    assert_int_equal(w, 4);
    assert_int_equal(h, 4);
    rgb4(&p, 52, 3, 0); /* the stream over three IDAT chunks */
    assert_int_equal(check(&p, p.n), 0);
    /* Trailing bytes after IEND are what decoders ignore. */
    p.b[p.n] = 0;
    assert_int_equal(check(&p, p.n + 1), 0);
}

/* Every length short of the whole file is refused. */
static void test_every_cut(void **state)
{
    struct png p;

    (void)state;
    rgb4(&p, 52, 2, 0);
    for (size_t n = 0; n < p.n; n++)
        assert_int_equal(check(&p, n), -EINVAL);
}

static void test_inconsistent(void **state)
{
    struct png p;

    (void)state;
    rgb4(&p, 51, 1, 0); /* a byte short of the picture */
    assert_int_equal(check(&p, p.n), -EINVAL);
    rgb4(&p, 53, 1, 0); /* a byte more */
    assert_int_equal(check(&p, p.n), -EINVAL);
    rgb4(&p, 52, 2, 1); /* IDAT chunks apart */
    assert_int_equal(check(&p, p.n), -EINVAL);
    rgb4(&p, 52, 1, 0);
    p.b[8 + 25 + 8] ^= 0x01; /* the IDAT's first data byte: its CRC no longer matches */
    assert_int_equal(check(&p, p.n), -EINVAL);
    start(&p, 4, 4, 8, 2, 0); /* no IDAT at all */
    chunk(&p, "IEND", NULL, 0);
    assert_int_equal(check(&p, p.n), -EINVAL);
    start(&p, 4, 4, 3, 2, 0); /* RGB at 3 bits, which no decoder reads */
    finish(&p, 52, 1, 0);
    assert_int_equal(check(&p, p.n), -EINVAL);
    start(&p, 0, 4, 8, 2, 0); /* no width */
    finish(&p, 0, 1, 0);
    assert_int_equal(check(&p, p.n), -EINVAL);
}

/* 3x3 grey, 8 bits, Adam7: passes 1, 4, 5, 6 and 7 hold 1, 1, 2, 1+1
 * and 3 pixels in 1, 1, 1, 2 and 1 rows: 9 pixel bytes and 6 filter
 * bytes, 15. */
static void test_interlaced(void **state)
{
    struct png p;

    (void)state;
    for (size_t raw = 14; raw <= 16; raw++) {
        start(&p, 3, 3, 8, 0, 1);
        finish(&p, raw, 1, 0);
        assert_int_equal(check(&p, p.n), raw == 15 ? 0 : -EINVAL);
    }
}

/* 2x2 palette at 1 bit: 2 rows of a filter byte and 1 byte, 4; only with a PLTE. */
static void test_palette(void **state)
{
    static const uint8_t plte[6] = {0, 0, 0, 255, 255, 255};
    struct png p;

    (void)state;
    start(&p, 2, 2, 1, 3, 0);
    chunk(&p, "PLTE", plte, 6);
    finish(&p, 4, 1, 0);
    assert_int_equal(check(&p, p.n), 0);
    start(&p, 2, 2, 1, 3, 0);
    finish(&p, 4, 1, 0);
    assert_int_equal(check(&p, p.n), -EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_whole),        cmocka_unit_test(test_every_cut),
        cmocka_unit_test(test_inconsistent), cmocka_unit_test(test_interlaced),
        cmocka_unit_test(test_palette),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
