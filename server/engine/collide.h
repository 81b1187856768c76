/* collide: does a pose make a hand pass through the body or the other hand?
 *
 * The hands are capsules: every hand-group bone (lowerArm, hand and its
 * finger bones) a capsule from its start to its end with the avatar's
 * capsule radius (avatar.h). The body is fitted to the skin here, because
 * round capsules with the 80th percentile radius are far fatter than a
 * flat torso or a neck: each torso bone (hips, spine, chest, upperChest)
 * is one or two flat-ended cylinders side by side (a stadium cross-section,
 * wide and shallow like the skin), the neck one thin cylinder, the head a
 * round capsule no lower than the skull's skin and the jaw another down to
 * the chin. The pairs checked are the ones a transition can get wrong
 * (paper §5, "collisions"): each side's hand group against every body part
 * and against the other side's hand group. A bone is never checked against
 * its own parent or child. */
#ifndef ZHEST_COLLIDE_H
#define ZHEST_COLLIDE_H

#include "model/avatar.h"
#include "engine/ik.h"

/* 2 x 17 hand-group parts, and at most 2 for each of the 7 body bones. */
#define COLLIDE_MAX_PARTS 64
/* 2 sides x 17 hand-group parts x 14 body parts + 17 x 17 across. */
#define COLLIDE_MAX_PAIRS 1024

/* The solids a contact slides over from one part into the next: the left
 * hand (palm and fingers), the right hand, the torso (its flat parts). */
enum { COLLIDE_SOLID_LEFT, COLLIDE_SOLID_RIGHT, COLLIDE_SOLID_TORSO, COLLIDE_SOLIDS };

/* A capsule riding on one bone: the segment p0..p1 (offsets from the
 * bone's start in the rest pose, moved by the bone's global matrix) and
 * its radius. A flat part is a cylinder cut off by the planes through p0
 * and p1 normal to it: the torso's parts stack into one body. `group` is
 * the part's bounding-sphere group: 0 the left hand group, 1 the right, 2
 * and on one body part each. `solid` is the COLLIDE_SOLID_* it belongs to,
 * -1 for none (the forearms, the head, the jaw). */
struct collide_part {
    int bone, flat, group, solid;
    vec3 p0, p1;
    float radius;
};

/* Two parts, by index into the parts: a of a hand group, b of the body or
 * the other hand group. */
struct collide_pair {
    int a, b;
};

/* The parts and pairs of one avatar, precomputed by collide_init. Holds a
 * pointer to the avatar, which must outlive it. */
struct collide_body {
    const struct avatar *avatar;
    int nparts, ngroups, npairs;
    struct collide_part parts[COLLIDE_MAX_PARTS];
    struct collide_pair pairs[COLLIDE_MAX_PAIRS];
};

/* Fills *out with the parts and checked pairs of avatar a. Returns 0, or
 * -EINVAL when a skeleton bone the pairs need (the VRM arm, torso, neck
 * and head bones) is missing or has no skin; upperChest and jaw, which VRM
 * makes optional, are checked when the skeleton has them with skin. */
int collide_init(const struct avatar *a, struct collide_body *out);

/* Penetration depth in metres of every pair, written into depth[0..npairs-1]
 * (caller-owned): the capsules' radii minus the distance of their segments,
 * 0 when apart. `global` comes from skel_fk of the pose. */
void collide_pair_depths(const struct collide_body *cb, const mat4 *global, float *depth);

/* The depth each pair may reach on the way between two poses with pair
 * depths da and db (from collide_pair_depths), into allow[0..npairs-1]
 * (caller-owned): the deeper of the two, and against a solid (the torso,
 * the other hand) the deepest of that part against any part of the solid,
 * since a solid's parts make one body and a contact slides from one into
 * the next: a thumb pressed into the other palm may go as deep into its
 * little finger. Between the hands that holds both ways. */
void collide_allowance(const struct collide_body *cb, const float *da, const float *db,
                       float *allow);

/* The deepest penetration in metres (0 when none) of the pair depths above
 * their allowance (allow[p] per pair; NULL for none), and which pair it is
 * (*pair; -1 when none; pair may be NULL). The transition planner allows
 * the contacts the end poses already make. */
float collide_excess(const struct collide_body *cb, const mat4 *global, const float *allow,
                     int *pair);

/* Which way hand group `side` (0 left, 1 right) gets away from what it
 * touches or nearly touches in a pose: the normals of its pairs closer
 * than `margin` (from the other part towards the hand group's), weighted
 * by how much closer, summed and normalised into out (zero when the sum
 * is). Returns the largest of those "closer by" (depth + margin; 0 when no
 * pair is that close). */
float collide_escape(const struct collide_body *cb, const mat4 *global, int side, float margin,
                     vec3 out);

/* Parts where a pose puts them, for the many checks of one arm against a
 * body that stands still: the body's own (torso, neck, head, jaw), and the
 * other arm's hand group when it is added. */
struct collide_solids {
    int n;
    vec3 p0[COLLIDE_MAX_PARTS], p1[COLLIDE_MAX_PARTS];
    float radius[COLLIDE_MAX_PARTS];
    int flat[COLLIDE_MAX_PARTS];
};

/* Fills *out with cb's body parts posed by `global` (from skel_fk). */
void collide_solids_pose(const struct collide_body *cb, const mat4 *global, struct collide_solids *out);

/* Adds the hand group of `side` (0 left, 1 right: the forearm, the hand
 * and its fingers) posed by `global` to the solids, for the other arm to
 * keep out of (crossed forearms lie one in front of the other). */
void collide_solids_add_hand(const struct collide_body *cb, const mat4 *global, int side,
                             struct collide_solids *out);

/* How deep in metres the capsule a..b of `radius` (world space) goes into
 * the posed body: the deepest over its parts, 0 when clear. */
float collide_capsule_depth(const struct collide_solids *bs, const vec3 a, const vec3 b, float radius);

/* What arm `side` (enum hand_side) of cb's avatar keeps out of in ik_arm:
 * the solids (which must outlive *out) with that arm's capsule radii.
 * Returns 0, or -EINVAL when the avatar has no such upper arm or forearm. */
int collide_arm_body(const struct collide_body *cb, const struct collide_solids *solids, int side,
                     struct ik_body *out);

/* The deepest penetration in metres (0 when none) of a pose (s->n angle
 * triples, radians), and the bones of its two parts (*pair_a, *pair_b; -1
 * when none; either may be NULL). */
float collide_depth(const struct collide_body *cb, const float *pose, int *pair_a, int *pair_b);

#endif
