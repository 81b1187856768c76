/* skeleton: the generalised skeleton of paper formula (1) and (2).
 *
 * Bone i has a parent index (-1 for the root), an offset (where the bone
 * starts, relative to the parent's start, in the parent's rest frame), a tail
 * d_i (the bone's end point in its own frame) and a rotation order. In the
 * rest pose every angle is zero and every local frame is parallel to the
 * world axes (+Y up, the figure faces +Z, its left hand on +X). Bones are
 * stored parent before child, so one forward pass computes every global
 * matrix. */
#ifndef ZHEST_SKELETON_H
#define ZHEST_SKELETON_H

#include <cglm/cglm.h>

#define SKEL_MAX_BONES 64
#define SKEL_NAME_MAX 32

/* The paper's order codes 1..6. Order "ABC" means R = R_A * R_B * R_C acting
 * on column vectors (BVH channel order, three.js Euler.order). */
enum skel_order {
    SKEL_XYZ = 1,
    SKEL_XZY = 2,
    SKEL_YXZ = 3,
    SKEL_YZX = 4,
    SKEL_ZXY = 5,
    SKEL_ZYX = 6
};

#define SKEL_DEFAULT_ORDER SKEL_ZXY
/* The forearms use YXZ: flexion about Y, then pronation about the
 * forearm's own axis (X), so each angle is one anatomical motion. */
#define SKEL_FOREARM_ORDER SKEL_YXZ

struct skel_bone {
    char name[SKEL_NAME_MAX];
    int parent; /* index of the parent bone, -1 for the root */
    vec3 offset;
    vec3 tail;
    int order; /* enum skel_order */
};

struct skel {
    int n;
    struct skel_bone bones[SKEL_MAX_BONES];
};

/* Parses "XYZ".."ZYX" into *order. Returns 0 or -EINVAL. */
int skel_order_parse(const char *s, int *order);

/* The three-letter name of an order, or NULL for an invalid code. */
const char *skel_order_name(int order);

/* The rotation matrix of Euler angles (x, y, z) in radians applied in
 * `order`. Returns 0 or -EINVAL for an invalid order. */
int skel_euler(int order, const vec3 angles, mat4 out);

/* The Euler angles (x, y, z) in radians, in `order`, of rotation matrix m
 * (its upper 3x3), with the middle angle in [-pi/2, pi/2]. At gimbal lock
 * the last angle is 0. skel_euler(order, angles) gives m back. Returns 0 or
 * -EINVAL. */
int skel_euler_decompose(int order, const mat4 m, vec3 angles);

/* Fills *s with the 55 VRM humanoid bones of an adult about 1.7 m tall.
 * Always succeeds; returns 0. */
int skel_default(struct skel *s);

/* The index of the bone called `name`, or -1. */
int skel_find(const struct skel *s, const char *name);

/* Checks that parents precede children, names are unique and orders are
 * valid. Returns 0 or -EINVAL. */
int skel_validate(const struct skel *s);

/* Forward kinematics. `angles` holds s->n triples (x, y, z) in radians, or
 * is NULL for the rest pose. Writes the global matrix of every bone,
 * G_i = G_parent * T(offset_i) * R_i, into global[0..n-1] (caller-owned). */
int skel_fk(const struct skel *s, const float *angles, mat4 *global);

/* The global position of bone i's start and end (its tail) from global
 * matrices computed by skel_fk. */
void skel_bone_start(const mat4 *global, int i, vec3 out);
void skel_bone_end(const struct skel *s, const mat4 *global, int i, vec3 out);

/* The rest-pose global position of the start of every bone (caller-owned
 * array of s->n vec3). */
void skel_rest_positions(const struct skel *s, vec3 *out);

#endif
