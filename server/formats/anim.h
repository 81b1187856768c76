/* anim: an avatar's GLB with a motion added as a glTF animation, for
 * three.js's AnimationMixer, Blender and other glTF players. One sampler
 * per bone (LINEAR, the frames' times in seconds, rotations as unit
 * quaternions of each bone's Euler angles in its order, kept in one
 * hemisphere from frame to frame) and one for the mesh's morph weights (in
 * the mesh's targetNames order; morphs the motion lacks stay 0). Bone
 * translations do not change (no root motion in the conventions). */
#ifndef ZHEST_ANIM_H
#define ZHEST_ANIM_H

#include <stddef.h>
#include <stdint.h>

#include "model/motion.h"
#include "model/skeleton.h"

/* Reads the avatar GLB `glb` (len bytes, as glb_write makes it: the bones
 * of s as nodes 0..s->n-1, one skinned mesh node) and writes it again with
 * motion m as the animation called `name`. On success *out is malloc'd,
 * owned by the caller. Returns 0, -EINVAL for a GLB or motion that does not
 * fit s, or -ENOMEM. */
int anim_glb(const uint8_t *glb, size_t len, const struct skel *s, const struct motion *m,
             const char *name, uint8_t **out, size_t *outlen);

/* Motion m of skeleton s as a VRM Animation (.vrma: a GLB with
 * VRMC_vrm_animation): the bones as nodes in the T-pose, their rotations
 * as above, and each morph as a custom expression (its node's
 * translation.x is the weight), as the avatar's VRMC_vrm names them. On
 * success *out is malloc'd, owned by the caller. Returns 0, -EINVAL for a
 * motion that does not fit s or a skeleton without VRM's required bones,
 * or -ENOMEM. */
int anim_vrma(const struct skel *s, const struct motion *m, const char *name, uint8_t **out,
              size_t *outlen);

#endif
