/* ik: inverse kinematics of an arm (shoulder, elbow, wrist) with a natural
 * elbow: the hand bone is given a world orientation and one point of the
 * hand (in the hand bone's frame, e.g. a fingertip or the palm's contact
 * point) is brought to a world target. The clavicle stays at its pose;
 * upperArm, lowerArm and hand get angles inside rom_range, the elbow
 * never bends backwards, and forearm pronation takes the wrist's twist. */
#ifndef ZHEST_IK_H
#define ZHEST_IK_H

#include "model/skeleton.h"

/* What the arm keeps out of, when it may: `depth` says how far (metres)
 * the capsule a..b of `radius` (world space) goes into the body, 0 when
 * clear; the radii are the upper arm's and the forearm's. The swivel of
 * the elbow is then chosen to keep both out as well as the joint ranges
 * allow, weighing depth over the hand's orientation where both cannot be
 * had. The top of the upper arm (the armpit) and the wrist end of the
 * forearm (where a hand touching the body brings it) are not checked. */
struct ik_body {
    float (*depth)(const void *ctx, const vec3 a, const vec3 b, float radius);
    const void *ctx;
    float upper_radius, fore_radius;
    /* 0..1: the share of each wrist limit the solve may use (a signer turns
     * the forearm and moves the elbow before bending the wrist to its end);
     * 0 for the whole range */
    float wrist_share;
    /* 1: keep the elbow near where it is in the pose solved from (the
     * frames of a movement, so that the arm never flips to another branch);
     * 0: only the natural elbow counts (a key state, solved from rest) */
    int keep_elbow;
    /* 1: where no swivel gives the asked orientation inside the joint
     * ranges, the nearest orientation that the ranges allow there is
     * sought, the forearm and elbow taking what the wrist cannot (a key
     * state of a hand in the air); 0: the angles are clamped and the point
     * brought back, position first */
    int nearest;
};

/* Solves the arm of side (enum hand_side) of skeleton s. `angles` (s->n
 * triples, radians) holds the pose to start from (the torso, clavicle and
 * fingers as they are to be) and receives the arm's angles. *miss gets the
 * remaining distance in metres between the hand point and the target (0
 * when reached). `body` may be NULL: nothing to keep out of. Returns 0,
 * or -ERANGE when the target is beyond reach (the closest pose is
 * written), or -EINVAL. */
int ik_arm(const struct skel *s, int side, const vec3 target, const mat4 hand_rot,
           const vec3 hand_point, const struct ik_body *body, float *angles, float *miss);

#endif
