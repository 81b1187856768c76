/* gltfin: an avatar read from a humanoid glTF 2.0 binary (GLB): a VRM 1.0
 * (VRMC_vrm) or VRM 0.x (VRM) file, as VRM applications and our own
 * model.glb write them, or a glTF humanoid whose nodes are named as our
 * bones or Mixamo's.
 *
 * The human bones (formats/vrmin.h) become the bones of the conventions'
 * skeleton, in skel_default's order; the optional ones a file lacks
 * (upperChest, jaw, toes) are left out and missing eyes are placed on the
 * head. The rest pose is brought to the conventions: every node's
 * transform (rotations, scales, a root in centimetres) is baked into the
 * mesh, a figure facing -Z (VRM 0.x) is turned to face +Z, the arms,
 * hands and fingers are straightened into the T-pose (arms along +-X,
 * palms down) by re-posing the skin, the feet are put on Y = 0. Every
 * mesh node and triangle primitive is kept (skinned ones at their rest
 * pose, the others on the bone above their node), with up to 4 weights
 * per vertex moved from the file's joints onto the nearest human bone at
 * or above each. The colour is the material's base colour factor times
 * COLOR_0; a base-colour texture (PNG or JPEG, in the GLB or a data URI,
 * sampled at TEXCOORD_0) is kept as its bytes, the primitive's triangles
 * a part of the mesh drawn with it (formats/gltfimg.h; alpha, samplers
 * and the other maps are not kept). Face morphs become ARKit morphs
 * (vrmin_morphs). Capsules are fitted to the skin (avatar_fit_capsules).
 *
 * Views compressed with EXT_meshopt_compression (zhestd's own model.glb,
 * gltfpack's files) are decoded (formats/moptdec.h); Draco and
 * KHR_meshopt_compression are refused.
 *
 * Everything read is bounds-checked: offsets and lengths against the
 * chunk, counts against the limits below, indices against their arrays,
 * numbers for being finite. */
#ifndef ZHEST_GLTFIN_H
#define ZHEST_GLTFIN_H

#include <stddef.h>
#include <stdint.h>

#include "formats/vrmin.h"
#include "model/avatar.h"

#define GLTFIN_MAX_BYTES (64u << 20)
#define GLTFIN_MAX_JSON (16u << 20)
#define GLTFIN_MAX_NODES 4096
#define GLTFIN_MAX_VERTS (1u << 18)
#define GLTFIN_MAX_TRIS (1u << 19)
#define GLTFIN_MAX_DECODED (256u << 20) /* EXT_meshopt_compression views, decoded, in all */

/* Reads GLB `data` (len bytes) into *out: skeleton, mesh, morphs and
 * capsules; id and name are left empty, revision 0. On success *out owns
 * its arrays (avatar_free). Returns 0; -EINVAL with *fault naming the
 * field (not a GLB, not a humanoid, a bone signing needs missing, a bad
 * offset, count or index); -EFBIG with *fault for a file or mesh over the
 * limits; or -ENOMEM. Nothing is left in *out on failure. */
int gltfin_read(const uint8_t *data, size_t len, struct avatar *out, struct gltf_fault *fault);

#endif
