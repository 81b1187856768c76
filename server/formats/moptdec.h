/* moptdec: a bufferView compressed with EXT_meshopt_compression decoded
 * back into the bytes it describes, with Debian's libmeshoptimizer: the
 * vertex codec (mode ATTRIBUTES) and its filters (OCTAHEDRAL, QUATERNION,
 * EXPONENTIAL), the index codecs (TRIANGLES, INDICES). The decoders are
 * safe on untrusted data; what is checked here is the extension's JSON:
 * its counts and strides against the codec's rules and the limit, its
 * bytes against the BIN chunk. */
#ifndef ZHEST_MOPTDEC_H
#define ZHEST_MOPTDEC_H

#include <stddef.h>
#include <stdint.h>

#include <jansson.h>

#define MOPTDEC_MAX_BYTES (64u << 20) /* one view, decoded */

/* Decodes the view whose EXT_meshopt_compression object is `ext`, reading
 * its compressed bytes from `bin` (binlen, buffer 0: the GLB's BIN chunk).
 * On success *out is malloc'd, owned by the caller, *len = count *
 * byteStride bytes. Returns 0; -EINVAL with *why (a static sentence) for
 * an extension that is malformed, outside the chunk, or data that does
 * not decode; -EFBIG past MOPTDEC_MAX_BYTES; -ENOMEM. */
int moptdec_view(const json_t *ext, const uint8_t *bin, size_t binlen, uint8_t **out, size_t *len,
                 const char **why);

#endif
