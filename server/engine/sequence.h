/* sequence: a sentence as one motion (paper §5): the neutral posture, each
 * sign's motion with a transition before it (formula 4, collision-free, see
 * transition.h), and a transition back to the neutral posture; then the
 * whole resampled to the requested frame rate and speed. */
#ifndef ZHEST_SEQUENCE_H
#define ZHEST_SEQUENCE_H

#include <stdint.h>

#include <jansson.h>

#include "engine/collide.h"
#include "model/motion.h"
#include "engine/transition.h"

#define SEQUENCE_MAX_PARTS 200

/* The pace inside a sentence (frames at 30 fps). A sign's held poses (key
 * state, end) last at most 0.07 s each, the sign at least 0.6 s (its end
 * held longer); a letter of a fingerspelled word is held 2 frames, its
 * word's first and last 3 more. The step between two phases of a sign
 * takes what a transition between the same poses takes (formula 4), its
 * movements run up to SEQUENCE_SIGN_TEMPO (a letter's SEQUENCE_LETTER_TEMPO)
 * times faster than in citation form, but never so fast that a joint turns
 * more than TRANSITION_STEP a frame, nor slower than in citation form. A
 * sentence of one sign or letter is the dictionary's citation form: its
 * motion as synthesised, each key state held 0.5 s (0.2 s after a
 * movement), the whole at least 0.8 s (synth.c). README "The pace" gives
 * the figures. */
#define SEQUENCE_SIGN_HOLD 2
#define SEQUENCE_SIGN_LEAST 18
#define SEQUENCE_SIGN_TEMPO 3.0f
#define SEQUENCE_LETTER_HOLD 2
#define SEQUENCE_EDGE_HOLD 3
#define SEQUENCE_LETTER_TEMPO 2.0f
/* A step between two phases of a sign takes the frames of a transition
 * between the same poses (transition_leg_frames), at least these: a
 * repeated contact goes from one key state to the next in 2 frames. */
#define SEQUENCE_STEP_LEAST 2

/* One sign of the sentence. */
struct seq_part {
    const struct motion *m; /* on the sentence's avatar */
    float fastest;          /* sequence_fastest(skeleton, m) when the caller kept it; 0: found here */
    int64_t sign;
    const char *gloss;
    const char *kind;       /* "sign", or "letter" when fingerspelled */
    int word;               /* index of the word of the text it renders, or -1 */
};

/* A transition to plan: between the last frame `from` and the first frame
 * `to` (nchan angles each), with the sentence's koef and mode. */
struct seq_plan_key {
    const float *from, *to;
    int nchan;
    float koef;
    int mode;
};

/* Where planned transitions are kept between sentences, so that a pair of
 * poses planned once is not planned again. get returns 0 with a copy of
 * the plan (*frames malloc'd, the caller's; as transition_plan gives it)
 * or -ENOENT; put keeps a copy of a plan (or, out of room, does not). */
struct seq_memo {
    void *ctx;
    int (*get)(void *ctx, const struct seq_plan_key *k, float **frames, int *nframes, int *via);
    void (*put)(void *ctx, const struct seq_plan_key *k, const float *frames, int nframes, int via);
};

struct seq_opts {
    const struct seq_memo *memo; /* NULL: every transition planned */
    int mode;        /* enum transition_mode */
    float koef;      /* frames per metre */
    int fps;         /* of the answer, 10..60 */
    float speed;     /* 0.25..4 */
    int left_handed; /* mirror the whole sentence */
};

/* The most any joint turns (degrees, as transition_step measures it)
 * between two consecutive frames of m's movements on skeleton s (the steps
 * between its phases left out: a sentence re-times those): what caps the
 * tempo of m's movements inside a sentence. It depends on m and s alone and costs two forward
 * kinematics a frame, so a caller that keeps m keeps it beside it. */
float sequence_fastest(const struct skel *s, const struct motion *m);

/* Builds the sentence. `posture` is the neutral posture's motion (its
 * first frame is used) with its id and gloss. On success *out owns its
 * arrays (motion_free) and *segments is a new JSON array (the caller's
 * reference) listing every posture, sign and transition with its frames.
 * Returns 0, -EINVAL or -ENOMEM. */
int sequence_build(const struct collide_body *cb, const struct skel *s,
                   const struct seq_part *posture, const struct seq_part *parts, int nparts,
                   const struct seq_opts *o, struct motion *out, json_t **segments);

/* The fewest frames sequence_build can make of these parts (their .m set)
 * at o's fps and speed: the two posture frames, every part's own frames and
 * the shortest transition before each and back, resampled. For refusing a
 * sentence too long to build before building it. */
double sequence_frames_min(const struct seq_part *parts, int nparts, const struct seq_opts *o);

#endif
