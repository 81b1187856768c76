/* glb: an avatar as a glTF 2.0 binary (GLB) that the web client and any
 * glTF viewer can load.
 *
 * Layout (the web client relies on it):
 * - nodes[i] for i < skel.n are the bones in skeleton order: name, the bone
 *   offset as translation (omitted when zero), no rotation, children = the
 *   bones whose parent is i, extras.capsuleRadius for bones with a capsule.
 * - nodes[skel.n] is the mesh node "avatar" (mesh 0, skin 0, no transform);
 *   scene 0 lists [0, skel.n].
 * - skins[0]: joints 0..n-1, skeleton 0, inverse bind matrices = inverses of
 *   the rest-pose global matrices.
 * - meshes[0]: one triangle primitive with POSITION, NORMAL, TEXCOORD_0,
 *   COLOR_0 (float VEC3), JOINTS_0 (unsigned byte VEC4), WEIGHTS_0 (float
 *   VEC4), UNSIGNED_INT indices, one POSITION target per morph; weights are
 *   zeros and extras.targetNames the morph names.
 * - material 0: white, metallic 0, roughness 0.8; vertex colours carry the look.
 * - an avatar with textures (mesh.parts) has one primitive per part, all
 *   sharing primitive 0's attributes and targets, with the part's
 *   triangles as indices and material 1 + its image (0 for none);
 *   material 1 + i is material 0 with baseColorTexture i, texture i has
 *   source image i, whose PNG or JPEG bytes are a bufferView of their own
 *   (plain in both forms).
 * - asset.extras: {"id", "name"} of the avatar.
 * - extensions.VRMC_vrm (formats/vrm.h) when the skeleton has VRM's
 *   required bones, listed in extensionsUsed.
 * The same avatar always gives the same bytes. */
#ifndef ZHEST_GLB_H
#define ZHEST_GLB_H

#include <stddef.h>
#include <stdint.h>

#include "model/avatar.h"

/* Writes *a as GLB. On success *out is a malloc'd buffer owned by the caller
 * (free with free()) and *len its size. Returns 0, -EINVAL for an avatar
 * that cannot be written (no vertices or triangles, a missing array, an
 * index or weighted joint out of range, weights that are negative or do not
 * sum to 1, a non-finite number, an invalid skeleton, a name that is not
 * UTF-8, more than 4 GiB), or -ENOMEM. Zero-weight joint slots are written
 * as joint 0. */
int glb_write(const struct avatar *a, uint8_t **out, size_t *len);

/* glb_write's avatar in its compressed form, for the wire: the same
 * document, except that vertex and index data are quantised and
 * compressed (EXT_meshopt_compression and KHR_mesh_quantization, both
 * required): POSITION and morph offsets as floats through the exponential
 * filter (about 0.1 mm), NORMAL as octahedral bytes, TEXCOORD_0, COLOR_0
 * and WEIGHTS_0 as normalised integers (WEIGHTS_0 16-bit, each group
 * summing to exactly 1), 16-bit indices when the mesh has at most 65,536
 * vertices; vertex order and triangle order are kept. Inverse bind
 * matrices stay plain floats. Same returns and ownership as glb_write,
 * and -EINVAL also when the codec refuses the data. */
int glb_write_meshopt(const struct avatar *a, uint8_t **out, size_t *len);

/* The GLB container of a glTF document: header, the JSON text padded with
 * spaces, the binary chunk (binlen bytes) padded with zeros. On success
 * *out is malloc'd, owned by the caller. Returns 0, -EINVAL beyond 4 GiB,
 * or -ENOMEM. */
int glb_pack(const char *json, const uint8_t *bin, size_t binlen, uint8_t **out, size_t *len);

#endif
