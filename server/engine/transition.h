/* transition: the movement between two signs (paper §5, formula 4;
 * DESIGN.md 6).
 *
 * Between the last frame a of one sign and the first frame b of the next,
 * every joint angle moves from a to b in k frames, the short way round;
 * k = koef * L_max, where L_max is the farthest any bone end must travel in
 * the root (hips) frame. A transition whose straight interpolation would
 * make a hand pass through the body or the other hand goes through
 * intermediate ("via") states instead. */
#ifndef ZHEST_TRANSITION_H
#define ZHEST_TRANSITION_H

#include "engine/collide.h"
#include "model/motion.h"
#include "model/skeleton.h"

enum transition_mode {
    TRANSITION_LINEAR, /* formula (4) exactly: equal steps */
    TRANSITION_SMOOTH  /* minimum jerk s(t) = 10t^3 - 15t^4 + 6t^5 over the same k frames */
};

/* Even a tiny change takes this many frames (133 ms at 30 fps): a pose
 * jump between two signs reads as a glitch, not as a transition. */
#define TRANSITION_MIN_FRAMES 4

/* Frames per metre the farthest bone end travels, at MOTION_FPS: 8, the
 * farthest bone end at 3.75 m/s on average, a fluent signer's pace between
 * signs (0.5 m in 4 frames). Replaced by transition_estimate_koef when
 * recorded transitions exist. */
#define TRANSITION_KOEF_DEFAULT 8.0f

/* The most any angle channel, or the world rotation of any bone but a
 * finger's, should turn in one frame at MOTION_FPS (degrees): human-looking
 * motion turns no joint more than 20 deg a frame at 30 fps (issue 9); the
 * margin is for rounding. A sentence speeds a sign up no further
 * (sequence.c). A finger's tip adds up the turns of the hand and of its
 * three joints (250 deg from curled to straight), so each of its joints
 * counts as a channel instead. */
#define TRANSITION_STEP 19.5f

/* At most this many intermediate states in one transition. */
#define TRANSITION_MAX_VIA 5

/* How much deeper than the end poses a frame may penetrate (metres). */
#define TRANSITION_COLLIDE_SLACK 0.005f

/* L_max of formula (4) in metres: the largest distance between bone i's
 * end in pose a and in pose b over all bones, each expressed in the frame
 * of the root bone (hips) of its own pose, so moving the root itself does
 * not count. a and b hold s->n angle triples (radians). */
float transition_lmax(const struct skel *s, const float *a, const float *b);

/* k = ceil(koef * lmax), and at least TRANSITION_MIN_FRAMES. */
int transition_frames(float koef, float lmax);

/* The frames of one leg from pose a to pose b (s->n angle triples,
 * radians) in mode: formula (4)'s k = ceil(koef * L_max) and at least
 * `least`, or more where that would turn a joint more than TRANSITION_STEP
 * between two of its frames (checked over the frames themselves: koef 8
 * alone turns a hand's world rotation up to 50 deg a frame). */
int transition_leg_frames(const struct skel *s, const float *a, const float *b, float koef,
                          int mode, int least);

/* The largest turn between poses a and b (s->n angle triples, radians)
 * in degrees: of any angle channel (the short way round) or of the world
 * rotation of any bone but a finger's. */
float transition_step(const struct skel *s, const float *a, const float *b);

/* The k-1 in-between frames i = 1..k-1 of formula (4) into out
 * ((k-1) * nchan floats, caller-owned): theta_i = a + d * w(i/k), with d
 * = b - a taken the short way round (wrapped into (-pi, pi]) and w(t) = t
 * (TRANSITION_LINEAR) or s(t) (TRANSITION_SMOOTH). Angles are not wrapped
 * afterwards, so 170 deg -> -170 deg passes 175, 180, 185 deg. Nothing is
 * written for k <= 1. */
void transition_fill(int nchan, const float *a, const float *b, int k, int mode, float *out);

/* Re-estimates koef (paper: k / L averaged over recorded transitions).
 * Each clip is one recorded transition from its first frame to its last:
 * k = nframes - 1 frames (at clip fps, rescaled to MOTION_FPS), L =
 * transition_lmax(s, first, last). koef = sum k / sum L, the average
 * weighted by distance (short, noisy transitions count less). Clips with
 * fewer than 2 frames, a different bone count or L < 1 cm are skipped.
 * Returns 0, or -ENOENT when no clip is usable. */
int transition_estimate_koef(const struct skel *s, const struct motion *clips, int nclips,
                             float *koef);

/* The transition from pose a to pose b (s->n angle triples, radians) for
 * sentence assembly: formula (4) frames with k from transition_leg_frames
 * (no joint faster than TRANSITION_STEP a frame), checked frame by
 * frame against the collision pairs of cb. Contacts the end poses already
 * make are allowed: each pair may penetrate as deep as it does in a or b,
 * plus TRANSITION_COLLIDE_SLACK. When a frame goes deeper, the transition
 * goes through intermediate states instead (candidates with the arms
 * brought forward and apart, from halfway or from either end pose as it
 * stands, or one arm moving before the other; each leg is itself a
 * formula-(4) transition with its own k, checked again and routed in turn,
 * three levels deep). When that does not clear, the route is planned again
 * between the end poses with each hand first stood off what it touches
 * (out along the contacts' normals and forward, by IK with the end
 * orientation; an end whose stand-off is itself too deep is left as it
 * stands), so a contact is left and reached head-on; the legs to and
 * from the stand-offs are routed too. At most TRANSITION_MAX_VIA via states; if no
 * plan clears, the one with the shallowest excess is used.
 *
 * On success *frames (malloc'd, owned by the caller: free()) holds *nframes
 * frames of s->n triples: the in-between frames, not a nor b, with every
 * via state included as a frame of its own; *via says how many via states
 * were used. Returns 0, -EINVAL (koef <= 0 or a bad mode) or -ENOMEM. */
int transition_plan(const struct collide_body *cb, const struct skel *s, const float *a,
                    const float *b, float koef, int mode, float **frames, int *nframes, int *via);

#endif
