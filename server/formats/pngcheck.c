#include "formats/pngcheck.h"

#include <errno.h>
#include <string.h>

#include <zlib.h>

#define CHUNK_MAX 0x7FFFFFFFu /* the PNG spec's limit on a chunk's length */

static const uint8_t SIGNATURE[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};

static uint32_t be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

/* Bits per pixel of a colour type and bit depth the spec allows; 0 for others. */
static unsigned pixel_bits(unsigned type, unsigned depth)
{
    switch (type) {
    case 0: /* grey */
        return depth == 1 || depth == 2 || depth == 4 || depth == 8 || depth == 16 ? depth : 0;
    case 3: /* palette */
        return depth == 1 || depth == 2 || depth == 4 || depth == 8 ? depth : 0;
    case 2: /* RGB */
    case 4: /* grey + alpha */
    case 6: /* RGBA */
        return depth == 8 || depth == 16 ? depth * (type == 2 ? 3 : type == 4 ? 2 : 4) : 0;
    default:
        return 0;
    }
}

/* The bytes the IDAT stream inflates to: each row of each pass, a filter
 * byte and its pixels. 7 Adam7 passes (start x, y, step x, y), or 1. */
static uint64_t raw_bytes(uint32_t w, uint32_t h, unsigned bits, int interlaced)
{
    static const unsigned adam7[7][4] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                                         {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};
    static const unsigned whole[1][4] = {{0, 0, 1, 1}};
    const unsigned(*pass)[4] = interlaced ? adam7 : whole;
    uint64_t total = 0;

    for (int p = 0; p < (interlaced ? 7 : 1); p++) {
        uint64_t pw = w > pass[p][0] ? (w - pass[p][0] + pass[p][2] - 1) / pass[p][2] : 0;
        uint64_t ph = h > pass[p][1] ? (h - pass[p][1] + pass[p][3] - 1) / pass[p][3] : 0;

        if (pw && ph)
            total += ph * (1 + (pw * bits + 7) / 8);
    }
    return total;
}

/* Inflates one IDAT chunk's data, counting the output into *got and
 * throwing it away. Returns 0 (the stream goes on in the next chunk), 1 at
 * the stream's end, -EINVAL with *why, or -ENOMEM. */
static int inflate_chunk(z_stream *z, const uint8_t *data, uint32_t len, uint64_t want, uint64_t *got,
                         const char **why)
{
    uint8_t scratch[16384];
    int zr;

    z->next_in = (Bytef *)data;
    z->avail_in = len;
    do {
        z->next_out = scratch;
        z->avail_out = sizeof(scratch);
        zr = inflate(z, Z_NO_FLUSH);
        *got += sizeof(scratch) - z->avail_out;
        if (zr == Z_MEM_ERROR)
            return -ENOMEM;
        if (zr != Z_OK && zr != Z_STREAM_END && zr != Z_BUF_ERROR) {
            *why = "has IDAT data that is not a zlib stream";
            return -EINVAL;
        }
        if (*got > want) {
            *why = "has IDAT data that inflates to more than the picture";
            return -EINVAL;
        }
    } while (zr == Z_OK && (z->avail_in > 0 || z->avail_out == 0));
    return zr == Z_STREAM_END;
}

/* The IHDR's picture size and, through *bits and *interlaced, its pixel
 * layout. Returns 0 or -EINVAL with *why. */
static int header(const uint8_t *b, size_t n, uint32_t *w, uint32_t *h, unsigned *bits, int *interlaced,
                  const char **why)
{
    const uint8_t *c = b + 8;

    *why = "is cut short before the end of its IHDR chunk";
    if (n < 8 + 25 || memcmp(b, SIGNATURE, 8) != 0 || be32(c) != 13 || memcmp(c + 4, "IHDR", 4) != 0)
        return -EINVAL;
    *w = be32(c + 8);
    *h = be32(c + 12);
    *bits = pixel_bits(c[17], c[16]); /* colour type, bit depth */
    *interlaced = c[20];
    *why = "has an IHDR no decoder reads (size, bit depth, colour type or method)";
    if (!*bits || c[18] != 0 || c[19] != 0 || c[20] > 1 || *w == 0 || *h == 0 || *w > CHUNK_MAX ||
        *h > CHUNK_MAX)
        return -EINVAL;
    *why = NULL;
    return 0;
}

int pngcheck_size(const uint8_t *b, size_t n, uint32_t *w, uint32_t *h)
{
    unsigned bits;
    int interlaced;
    const char *why;

    return header(b, n, w, h, &bits, &interlaced, &why);
}

int pngcheck(const uint8_t *b, size_t n, const char **why)
{
    z_stream z;
    size_t at = 8;
    uint64_t want, got = 0;
    uint32_t w, h;
    unsigned bits;
    int interlaced, palette, seen_plte = 0, idat = 0, ended = 0, done = 0, rc;

    rc = header(b, n, &w, &h, &bits, &interlaced, why);
    if (rc < 0)
        return rc;
    want = raw_bytes(w, h, bits, interlaced);
    palette = b[8 + 8 + 9] == 3;
    memset(&z, 0, sizeof(z));
    if (inflateInit(&z) != Z_OK)
        return -ENOMEM;
    rc = -EINVAL;
    while (!ended) {
        const uint8_t *c = b + at;
        uint32_t len;

        if (n - at < 12) {
            *why = "ends before its IEND chunk (cut short?)";
            goto out;
        }
        len = be32(c);
        if (len > CHUNK_MAX || len > n - at - 12) {
            *why = "has a chunk that runs past the end of the bytes (cut short?)";
            goto out;
        }
        if ((uint32_t)crc32(crc32(0L, Z_NULL, 0), c + 4, len + 4) != be32(c + 8 + len)) {
            *why = "has a chunk whose CRC is wrong";
            goto out;
        }
        if (memcmp(c + 4, "IDAT", 4) == 0) {
            if (idat == 2 || (palette && !seen_plte)) {
                *why = idat == 2 ? "has IDAT chunks apart" : "is a palette image with no PLTE before its data";
                goto out;
            }
            idat = 1;
            /* Data after the stream's end is ignored, as decoders do. */
            if (!done) {
                int r = inflate_chunk(&z, c + 8, len, want, &got, why);

                if (r < 0) {
                    rc = r;
                    goto out;
                }
                done = r;
            }
        } else {
            idat = idat ? 2 : 0;
            seen_plte = seen_plte || memcmp(c + 4, "PLTE", 4) == 0;
            ended = memcmp(c + 4, "IEND", 4) == 0;
        }
        at += 12 + (size_t)len;
    }
    if (!idat) {
        *why = "has no IDAT chunk";
    } else if (!done || got != want) {
        *why = "has IDAT data that ends before the picture does";
    } else {
        *why = NULL;
        rc = 0;
    }
out:
    inflateEnd(&z);
    return rc;
}
