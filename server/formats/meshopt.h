/* meshopt: the encodings of the compressed GLB (EXT_meshopt_compression
 * with KHR_mesh_quantization), on Debian's libmeshoptimizer: quantisers
 * that turn an avatar's float arrays into the integer or filtered forms a
 * glTF loader reads back, and the vertex and index codecs that compress
 * them. The page decodes them with the meshoptimizer npm decoder, three.js
 * with the same decoder. */
#ifndef ZHEST_MESHOPT_H
#define ZHEST_MESHOPT_H

#include <stddef.h>
#include <stdint.h>

/* The filters of EXT_meshopt_compression, applied after decoding. */
enum mopt_filter { MOPT_FILTER_NONE, MOPT_FILTER_OCTAHEDRAL, MOPT_FILTER_EXPONENTIAL };

/* The filter's name in the extension's JSON, NULL for none. */
const char *mopt_filter_name(enum mopt_filter f);

/* Exponential filter: count vectors of ncomp floats (an exponent for each
 * component, `bits` of signed mantissa) into enc (ncomp * count words), and the
 * floats a decoder gives back into dec (same size), so that accessor
 * bounds match the decoded data exactly. */
void mopt_exp(const float *v, size_t count, int ncomp, int bits, uint32_t *enc, float *dec);

/* Octahedral filter of count unit normals (3 floats each) into 4 signed
 * bytes per vertex (`bits` <= 8 of precision). */
void mopt_oct8(const float *nrm, size_t count, int bits, int8_t *out);

/* n values in [0, 1] (clamped) as unsigned normalised 16-bit integers. */
void mopt_unorm16(const float *v, size_t n, uint16_t *out);

/* count RGB triples in [0, 1] (clamped) as unsigned normalised bytes,
 * 4 bytes per vertex (the fourth 255) so that each vertex is aligned. */
void mopt_rgb8(const float *rgb, size_t count, uint8_t *out);

/* count groups of 4 weights summing to 1 as unsigned normalised 16-bit
 * integers that sum to exactly 65535 (the largest absorbs the rounding),
 * and their joints, with joint 0 where a weight rounded to zero. */
void mopt_weights16(const float *w, const uint8_t *joints, size_t count, uint16_t *wout,
                    uint8_t *jout);

/* Compresses count elements of stride bytes (a multiple of 4, at most 256)
 * with the vertex codec (mode ATTRIBUTES). On success *out is malloc'd,
 * owned by the caller, *len its size. Returns 0, -EINVAL or -ENOMEM. */
int mopt_attributes(const void *elems, size_t count, size_t stride, uint8_t **out, size_t *len);

/* Compresses count triangle-list indices (count a multiple of 3, each
 * below nverts) with the index codec (mode TRIANGLES). Ownership as
 * mopt_attributes. Returns 0, -EINVAL or -ENOMEM. */
int mopt_triangles(const uint32_t *idx, size_t count, size_t nverts, uint8_t **out, size_t *len);

#endif
