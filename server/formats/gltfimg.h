/* gltfimg: the base-colour image of a glTF primitive, as gltfin keeps it:
 * which image its material's baseColorTexture names, and that image's
 * bytes (a bufferView's, or a base64 data URI's) checked to be a PNG or a
 * JPEG of a size a browser can draw. The bytes are kept as they are: a
 * PNG is checked to be whole (formats/pngcheck: its chunks, CRCs and data
 * inflated and counted), and so is a JPEG (formats/jpegcheck: decoded
 * through to its EOI). */
#ifndef ZHEST_GLTFIMG_H
#define ZHEST_GLTFIMG_H

#include <stddef.h>
#include <stdint.h>

#include <jansson.h>

#include "formats/vrmin.h"
#include "model/mesh.h"

#define GLTFIMG_MAX_IMAGES 16
#define GLTFIMG_MAX_BYTES (16u << 20) /* one image */
#define GLTFIMG_MAX_TOTAL (32u << 20) /* all of an avatar's */
#define GLTFIMG_MAX_SIDE 4096         /* pixels; WebGL 1 on small GPUs draws no larger */

/* Where primitive `prim`'s base-colour image is: *image its index in the
 * file's images (-1 for a primitive without one), and *view its
 * bufferView (-1 when the image is a data URI). Returns 0, or -EINVAL
 * with *fault naming the field: a material, texture or image that is not
 * there, a texture that samples another set than TEXCOORD_0, a texture
 * with no PNG or JPEG source, an image in an outside file. */
int gltfimg_source(const json_t *root, const json_t *prim, long *image, long *view,
                   struct gltf_fault *fault);

/* Makes image `image` of root into *out: from `bytes` (len, the
 * bufferView's) when given, else from its data URI. On success out->data
 * is malloc'd, owned by the caller. Returns 0; -EINVAL with *fault for an
 * image that is not a whole PNG or JPEG, or whose mimeType says another
 * kind; -EFBIG with *fault past GLTFIMG_MAX_BYTES or GLTFIMG_MAX_SIDE; or
 * -ENOMEM. */
int gltfimg_read(const json_t *root, long image, const uint8_t *bytes, size_t len,
                 struct mesh_image *out, struct gltf_fault *fault);

#endif
