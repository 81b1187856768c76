/* hand: the configuration of a hand (paper §4): finger states and mutual
 * position to finger joint angles, the thumb's position to its three
 * joints, and palm orientation with finger direction to the hand's world
 * orientation. Works on any avatar: angles follow the skeleton's axes and
 * the thumb is placed by IK on the avatar's own finger lengths. */
#ifndef ZHEST_HAND_H
#define ZHEST_HAND_H

#include "notation/handshape.h"
#include "notation/phon.h"
#include "model/skeleton.h"

enum hand_side { HAND_LEFT = 0, HAND_RIGHT = 1 };

/* Writes the 15 finger bones' angles of hand `side` for `shape` into
 * angles (s->n triples, radians); other bones are untouched. Every angle
 * stays inside rom_range. Returns 0 or -EINVAL (a skeleton without
 * those bones). */
int hand_pose(const struct skel *s, int side, const struct handshape *shape, float *angles);

/* The world rotation of the hand bone of `side` whose palm faces `palm` and
 * whose axis (wrist to knuckles) points along `fingers` (unit vectors in
 * world space). The two are made orthogonal, keeping `fingers`. Returns 0,
 * or -EINVAL when they are (nearly) parallel. */
int hand_orientation(int side, const vec3 palm, const vec3 fingers, mat4 out);

#endif
