/* pngcheck: whether bytes are a whole PNG that a browser can decode, read
 * as far as that needs and no further: the signature, a valid IHDR first,
 * every chunk inside the bytes with its CRC right, a PLTE before the data
 * of a palette image, one run of IDAT chunks, IEND, and the IDAT data a
 * zlib stream that inflates to exactly the picture's filtered rows
 * (Adam7-interlaced or not). No pixel is kept. A PNG cut short anywhere
 * fails one of these. */
#ifndef ZHEST_PNGCHECK_H
#define ZHEST_PNGCHECK_H

#include <stddef.h>
#include <stdint.h>

/* The picture's size from the IHDR of the n bytes at b (the header
 * only). Returns 0 or -EINVAL. */
int pngcheck_size(const uint8_t *b, size_t n, uint32_t *w, uint32_t *h);

/* Checks the whole of the n bytes at b, inflating its data (call it once
 * the size is known to be one worth decoding: a picture inflates to about
 * 4 bytes a pixel). Returns 0; -EINVAL with *why (a static phrase such as
 * "has IDAT data that ends before the picture does") for bytes that are
 * not a whole PNG; or -ENOMEM. */
int pngcheck(const uint8_t *b, size_t n, const char **why);

#endif
