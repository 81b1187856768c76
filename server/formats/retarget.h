/* retarget: a BVH recording onto a skeleton of the conventions (T-pose,
 * world-aligned local axes, facing +Z, +Y up).
 *
 * Joints are matched by name: the conventions' own (VRM) names, Mixamo's
 * (any "name:" prefix dropped; Spine/Spine1/Spine2 are spine, chest and
 * upperChest, Arm/ForeArm the upper and lower arm, Thumb1..3 metacarpal,
 * proximal and distal, Pinky the little finger, ToeBase the toes) and
 * those of mocap rigs that name the arm's joints (LeftShoulder, LeftElbow,
 * LeftWrist: there the "shoulder" is the upper arm). Joints that match
 * nothing (a buttock between hips and leg, Mixamo's finger ends) are
 * folded into the bones around them, since whole-body orientation is
 * carried over, not local angles. The difference between the recording's
 * rest pose and the T-pose (arms hanging, bones up to some tens of degrees
 * apart) is corrected bone by bone, the frame rate is resampled to
 * MOTION_FPS, and the root's translation is dropped. */
#ifndef ZHEST_RETARGET_H
#define ZHEST_RETARGET_H

#include <stddef.h>

#include "formats/bvh.h"
#include "model/motion.h"
#include "model/skeleton.h"

/* The bone of skeleton s that a joint called `name` is, by the names
 * above (ours, Mixamo's with or without its prefix; "LeftShoulder" the
 * collarbone, as in Mixamo and glTF humanoids), or -1. */
int retarget_joint_bone(const struct skel *s, const char *name);

/* Retargets recording b onto skeleton s. On success *m holds the frames
 * (MOTION_FPS, s->n bones, radians; no morphs, no keys; motion_free) and
 * driven[i] is 1 for every bone the recording moves: the bones it maps and
 * the unmapped ones between them (left at zero), 0 for the rest (a hand
 * the recording has no fingers for). Returns 0, -EINVAL with the unmapped
 * joint names and the missing bones in err when the hips, arms or hands
 * do not map, or -ENOMEM. */
int retarget_bvh(const struct bvh *b, const struct skel *s, struct motion *m, int *driven,
                 char *err, size_t errlen);

#endif
