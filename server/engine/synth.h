/* synth: a sign's formal description turned into motion on one avatar
 * (paper §6): key states of the generalised skeleton from the handshape,
 * orientation and location of each phase, reached by arm IK on this
 * avatar's own proportions, movements from the trajectory generators,
 * two-handed symmetry, and the face as morph-weight tracks. */
#ifndef ZHEST_SYNTH_H
#define ZHEST_SYNTH_H

#include "model/avatar.h"
#include "engine/collide.h"
#include "notation/desc.h"
#include "model/motion.h"

struct synth_opts {
    int left_handed; /* mirror the whole sign: the left hand dominates */
};

/* Synthesises d on the avatar of `body` (from collide_init: the solids
 * its arms keep out of). Bones the sign does not move keep `neutral`
 * (s->n triples, radians: the neutral posture). On success *m owns its
 * arrays (motion_free): one key state per phase and every frame at
 * MOTION_FPS. On failure err names the field (e.g. a location out of this
 * avatar's reach). Returns 0, -EINVAL, -ERANGE or -ENOMEM. */
int synth_sign(const struct desc *d, const struct collide_body *body, const float *neutral,
               const struct synth_opts *opts, struct motion *m, struct desc_error *err);

/* Mirrors a motion left to right in place: left and right bones swap, with
 * (x, -y, -z) angles, and so do the *Left / *Right morph targets. */
void synth_mirror(const struct skel *s, struct motion *m);

#endif
