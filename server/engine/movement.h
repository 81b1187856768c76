/* movement: the trajectory generators of paper §4: every movement
 * direction and path as a function of time giving the displacement of the
 * hand from its key state, with repetition and the four speeds. */
#ifndef ZHEST_MOVEMENT_H
#define ZHEST_MOVEMENT_H

#include <cglm/cglm.h>

#include "notation/desc.h"


/* 0 when the movement is valid: exactly one of direction and path set (the
 * other -1), size 0.005..0.6 m, repeat 1..6, a known speed, a travel only
 * for arcs and waves (not along an arc's bulge), an ellipse only for closed
 * paths; else -EINVAL.
 * movement_duration and movement_closed answer 0 for a refused movement. */
int movement_check(const struct desc_movement *m);

/* How long the movement lasts, in seconds, repetitions and holds included. */
float movement_duration(const struct desc_movement *m);

/* The displacement (world, metres) of the hand at time t in [0, 1] of the
 * movement. `hand` is +1 for the hand on the signer's right, -1 for the one
 * on the left: two-handed directions (together, apart, alternating) and
 * mirrored paths depend on it. Directions end displaced (a repeated one
 * goes back between repetitions); closed paths end where they started.
 * Returns 0 or -EINVAL. */
int movement_at(const struct desc_movement *m, float hand, float t, vec3 out);

/* 1 when the movement ends where it started. */
int movement_closed(const struct desc_movement *m);

#endif
