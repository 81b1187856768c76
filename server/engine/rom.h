/* rom: the active ranges of motion of reference/anatomy.md, per bone and
 * Euler axis, so that synthesis can keep every joint inside them and the
 * tests can check it. Ranges are for the skeleton's own axes and orders
 * (server/skeleton.c): the left side is written out, the right side is its
 * mirror image (y and z angles change sign). */
#ifndef ZHEST_ROM_H
#define ZHEST_ROM_H

#include "model/skeleton.h"

/* The range [min, max] in radians of each angle (x, y, z) of bone b. Bones
 * without an anatomical limit get [-pi, pi]. */
void rom_range(const struct skel *s, int b, vec3 min, vec3 max);

/* Clamps bone b's three angles (radians) into its range. */
void rom_clamp(const struct skel *s, int b, float *xyz);

/* Checks every angle of a pose (s->n triples, radians) against its range
 * with a tolerance of `slack` radians. Returns 0, or -ERANGE with the first
 * offending bone and axis in *bone and *axis. */
int rom_check(const struct skel *s, const float *angles, float slack, int *bone, int *axis);

/* The hinge of a thumb phalanx (ThumbProximal = MCP, ThumbDistal = IP, of
 * either side): its flexion axis in the bone's own frame (a rotation by a
 * positive angle about it curls the thumb towards its pad) and its flexion
 * range in radians (negative = hyperextension). rom_range of these bones is
 * the Euler box of that hinge over its range. Returns 0, or -EINVAL for any
 * other bone. */
int rom_thumb_hinge(const struct skel *s, int b, vec3 axis, float *min, float *max);

#endif
