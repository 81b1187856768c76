/* avatar: an avatar's skeleton, skinned mesh, face morph targets and
 * per-bone collision capsules, and the procedural default avatar.
 *
 * The mesh is in the rest (bind) pose of its skeleton, in world space
 * (metres, +Y up, facing +Z). Every array is owned by the avatar and freed by
 * avatar_free. */
#ifndef ZHEST_AVATAR_H
#define ZHEST_AVATAR_H

#include <stdint.h>

#include "model/mesh.h"
#include "model/skeleton.h"

#define AVATAR_ID_MAX 32
#define AVATAR_NAME_MAX 64


struct avatar {
    char id[AVATAR_ID_MAX];
    char name[AVATAR_NAME_MAX];
    int revision; /* bumped by the store when the avatar changes */
    struct skel skel;
    struct mesh mesh;
    /* Radius of each bone's collision capsule (from its start to its end),
     * derived from the mesh; 0 for bones with no capsule. */
    float capsule_radius[SKEL_MAX_BONES];
};

/* Generates the default avatar, deterministically: the same bytes on every
 * run. On success *a owns its arrays (free with avatar_free). Returns 0 or
 * -ENOMEM. */
int avatar_generate(struct avatar *a);

/* Fits each bone's capsule radius to a's skin: the 80th percentile
 * distance, from the bone's segment, of the vertices bound mostly to it
 * (outliers such as a nose or a thumb base do not inflate it); 0 for a
 * bone with no such vertex. Returns 0 or -ENOMEM. */
int avatar_fit_capsules(struct avatar *a);

/* The built-in avatars, made on first start: 0 is the default (as
 * avatar_generate), 1 "compact", the same figure about 1.53 m tall with
 * shorter arms, smaller hands and a larger head for its height. */
#define AVATAR_BUILTIN_N 2

/* Generates built-in avatar i (0 <= i < AVATAR_BUILTIN_N) with its id and
 * name, deterministically. On success *a owns its arrays (avatar_free).
 * Returns 0, -EINVAL for another i, or -ENOMEM. */
int avatar_builtin(int i, struct avatar *a);

/* The id of built-in avatar i, or NULL for another i. */
const char *avatar_builtin_id(int i);

/* Frees the arrays of *a and zeroes it. Safe on a zeroed avatar. */
void avatar_free(struct avatar *a);

/* The morph segment of an ARKit name: "brows", "eyes", "mouth", "cheeks",
 * or NULL for a name outside those groups. */
const char *avatar_morph_segment(const char *name);

#endif
