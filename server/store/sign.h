/* sign: a dictionary entry's motion on one avatar: synthesised from its
 * formal description, or played from its hand-keyed key states (the
 * demonstrations and the neutral posture). */
#ifndef ZHEST_SIGN_H
#define ZHEST_SIGN_H

#include "model/avatar.h"
#include "notation/desc.h"
#include "notation/inv.h"
#include "model/motion.h"
#include "store/store.h"
#include "engine/synth.h"

/* Makes the motion of entry s on the avatar of `body` (from collide_init).
 * `neutral` (s->n triples, radians) is the posture that bones the entry
 * leaves alone keep; NULL only for the neutral posture itself. On success *m owns its arrays
 * (motion_free). On failure err names the field. Returns 0, -EINVAL,
 * -ERANGE or -ENOMEM. */
int sign_motion(const struct store_sign *s, const struct inventory *inv, const struct collide_body *body,
                const float *neutral, const struct synth_opts *opts, struct motion *m,
                struct desc_error *err);

/* The neutral posture on avatar a: frame 0 of the stored motion of the
 * first entry of kind "posture", written to out (a->skel.n triples).
 * Returns 0, -ENOENT or < 0. */
int sign_neutral(struct store *st, const struct avatar *a, float *out);

#endif
