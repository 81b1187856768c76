/* motion: a clip of frames of Euler joint angles (paper formula 2) and face
 * morph weights, made from key states, and its Motion JSON (DESIGN.md 5). */
#ifndef ZHEST_MOTION_H
#define ZHEST_MOTION_H

#include <jansson.h>

#include "model/avatar.h"
#include "model/skeleton.h"

#define MOTION_FPS 30
#define MOTION_MAX_MORPHS 64

struct motion {
    int fps;
    int nbones;
    int nframes;
    float *frames;  /* nframes * nbones * 3, radians, skeleton order */
    int nmorphs;
    char (*morph_names)[MESH_MORPH_NAME_MAX];
    float *morphs;  /* nframes * nmorphs, 0..1 */
    int nkeys;
    int *key_frames;   /* nkeys frame numbers, increasing, the first 0 */
    float *key_states; /* nkeys * nbones * 3, radians */
    float *key_morphs; /* nkeys * nmorphs */
};

/* Builds m->frames and m->morphs from the key states already in *m (fps,
 * nbones, nkeys, key_frames, key_states, nmorphs, morph_names, key_morphs):
 * between two keys every angle eases in and out (cosine), the short way
 * round. Returns 0, -EINVAL for bad keys or -ENOMEM. */
int motion_render(struct motion *m);

/* round(v), half away from zero, for |v| < 2^52 (the writers' range
 * check comes first) without a call to libm: the answers' writers round
 * every number they write. */
static inline long long motion_round(double v)
{
    long long t = (long long)v;
    double f = v - (double)t; /* exact below 2^52 */

    /* Without branches: which way a number rounds is a coin toss. */
    return t + (f >= 0.5) - (f <= -0.5);
}

/* out = a + t (b - a) over n values; with `angles` the differences go the
 * short way round (no 350 degree spins). out may be a or b. */
void motion_lerp(int n, const float *a, const float *b, float t, int angles, float *out);

/* Parses hand-keyed states: [{"at": seconds, "pose": {bone: [x,y,z] deg},
 * "face": {morph: w}}, ...]. Bones a key leaves out keep `base` (nbones * 3
 * radians, e.g. the neutral posture; NULL for zeros); morphs left out are 0.
 * On success *m owns its arrays (motion_free) and is rendered. On failure
 * err names the offending field. Returns 0, -EINVAL or -ENOMEM. */
int motion_from_keys(const json_t *keys, const struct skel *s, const float *base,
                     int nmorphs, const char (*morph_names)[MESH_MORPH_NAME_MAX],
                     struct motion *m, char *err, size_t errlen);

/* Motion JSON of m for avatar `avatar_id`: fps, bones, frames in degrees,
 * morphs, and `segments` (stolen; may be NULL). Returns a new reference
 * owned by the caller in *out. Returns 0 or -ENOMEM. */
int motion_to_json(const struct motion *m, const struct skel *s, const char *avatar_id,
                   json_t *segments, json_t **out);

/* A sign's segment of Motion JSON: {"kind", "sign", "gloss", "start",
 * "end", "keys"}, where keys are the frames (offset by `start`) at which
 * each key state of m is reached, so a client or a check can find where
 * each phase is held. `sign` < 0 and gloss NULL leave those out. Returns
 * a new reference owned by the caller, or NULL without memory. */
json_t *motion_segment(const struct motion *m, const char *kind, long long sign,
                       const char *gloss, int start);

void motion_free(struct motion *m);

#endif
