/* body: the locations of paper §4 on a given avatar. Each level x side is a
 * point on the body surface with its outward normal, found from the
 * avatar's skeleton (heights) and mesh (the surface), so the same location
 * lands on the right body point on any avatar. */
#ifndef ZHEST_BODY_H
#define ZHEST_BODY_H

#include "model/avatar.h"
#include "notation/phon.h"

struct body_site {
    vec3 point;  /* on the skin, world space, rest pose */
    vec3 normal; /* outward unit normal there */
    float seen_y; /* the height a hand at the site is seen at: the point's
                   * own, but the shoulder's top for neck_shoulders */
};

/* The site of location (level, side) on avatar a; side is the signer's own
 * left, centre or right. Returns 0 or -EINVAL. */
int body_site(const struct avatar *a, int level, int side, struct body_site *out);

/* The distance from p to the avatar's body surface (torso, neck, head, and
 * for below_waist the thighs) in the rest pose, negative inside. */
float body_distance(const struct avatar *a, const vec3 p);

/* A spatial index of the body's skin vertices, for distances asked many
 * times near the skin (a hand pressed on the body): one lookup is a few
 * grid cells instead of a pass over the mesh. */
struct body_grid;

/* Builds the index of avatar a's body skin. *out is owned by the caller
 * (body_grid_free) and refers to a's mesh, which must outlive it. Returns 0
 * or -ENOMEM. */
int body_grid_new(const struct avatar *a, struct body_grid **out);
void body_grid_free(struct body_grid *g);

/* The signed distance from p to the nearest body skin within BODY_GRID_REACH
 * (negative under the skin, by the nearest vertex's normal: right near the
 * skin, where it is used), or BODY_GRID_REACH when no skin is that near. */
#define BODY_GRID_REACH 0.04f
float body_grid_distance(const struct body_grid *g, const vec3 p);

#endif
