/* vrm: the VRMC_vrm (VRM 1.0) extension of an avatar's glTF, so that VRM
 * applications and @pixiv/three-vrm see a humanoid: meta with the licence
 * fields, humanoid.humanBones (the 55 skeleton names are VRM 1.0's own
 * bone names, so every bone maps to the node of the same index) and
 * expressions: the VRM presets (aa, ih, ou, ee, oh, blink, happy, ...)
 * as blends of the ARKit morph targets, and every morph as a custom
 * expression of its own name. The rest pose already is what VRM 1.0 asks
 * for (T-pose, facing +Z, no node rotations), so no pose data is added. */
#ifndef ZHEST_VRM_H
#define ZHEST_VRM_H

#include <jansson.h>

#include "model/avatar.h"

/* The VRMC_vrm object of avatar a, whose glTF has the bones as nodes
 * 0..n-1 and the morph targets on the mesh of node `mesh_node`. Bones
 * whose names are not VRM humanoid bones are left out (VRM allows other
 * nodes). On success *out is a new reference owned by the caller. Returns
 * 0, -ENOENT when a bone VRM requires (hips, spine, head, the arms and
 * legs down to hands and feet) is missing, or -ENOMEM. */
int vrm_extension(const struct avatar *a, int mesh_node, json_t **out);

/* humanoid.humanBones of skeleton s, whose bones are nodes 0..n-1: {name:
 * {"node": i}} for the bones with VRM names. As vrm_extension: 0, -ENOENT
 * or -ENOMEM; on success *out is a new reference owned by the caller. */
int vrm_human_bones(const struct skel *s, json_t **out);

#endif
