/* jpegcheck: whether bytes are a whole JPEG that a browser can decode,
 * found by decoding it through with libjpeg (every scan's entropy data
 * read and every row made, one row at a time, none kept) up to its EOI
 * marker. libjpeg says of a cut file only a warning (it makes up the rest
 * of the picture), so any warning refuses the bytes as well as any error. */
#ifndef ZHEST_JPEGCHECK_H
#define ZHEST_JPEGCHECK_H

#include <stddef.h>
#include <stdint.h>

#define JPEGCHECK_WHY_MAX 200

/* Checks the whole of the n bytes at b (call it once the frame's size is
 * known to be one worth decoding: the row buffer is width x components
 * bytes, a progressive picture's coefficients about 2 bytes a sample).
 * Returns 0; -EINVAL with why (a phrase such as "ends before its EOI
 * marker (cut short?)", at most JPEGCHECK_WHY_MAX bytes with its NUL)
 * for bytes that are not a whole JPEG; or -ENOMEM. */
int jpegcheck(const uint8_t *b, size_t n, char why[JPEGCHECK_WHY_MAX]);

#endif
