#include "engine/sequence.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/synth.h"

/* The growing sentence at MOTION_FPS. */
struct sentence {
    int nchan, nmorphs;
    int nframes, cap;
    float *frames;
    float *morphs;
    json_t *segments;
};

static int grow(struct sentence *st, int more)
{
    int cap = st->cap ? st->cap : more > 256 ? more : 256;
    float *f, *w;

    if (st->nframes + more <= st->cap)
        return 0;
    while (cap < st->nframes + more)
        cap *= 2;
    f = realloc(st->frames, sizeof(float) * (size_t)cap * (size_t)st->nchan);
    if (!f)
        return -ENOMEM;
    st->frames = f;
    w = realloc(st->morphs, sizeof(float) * (size_t)cap * (size_t)(st->nmorphs ? st->nmorphs : 1));
    if (!w)
        return -ENOMEM;
    st->morphs = w;
    st->cap = cap;
    return 0;
}

/* Appends n frames of angles (and morph weights; NULL for zeros). */
static int append(struct sentence *st, const float *frames, const float *morphs, int n)
{
    int rc = grow(st, n);

    if (rc < 0)
        return rc;
    memcpy(&st->frames[(size_t)st->nframes * (size_t)st->nchan], frames,
           sizeof(float) * (size_t)n * (size_t)st->nchan);
    if (morphs)
        memcpy(&st->morphs[(size_t)st->nframes * (size_t)st->nmorphs], morphs,
               sizeof(float) * (size_t)n * (size_t)st->nmorphs);
    else
        memset(&st->morphs[(size_t)st->nframes * (size_t)st->nmorphs], 0,
               sizeof(float) * (size_t)n * (size_t)st->nmorphs);
    st->nframes += n;
    return 0;
}

/* Appends the segment of part p (NULL: a transition) that starts at
 * frame `start` and ends at the last frame so far. A part's segment
 * carries its key frames; the neutral posture's only frame is its key. */
static int add_segment(struct sentence *st, const struct seq_part *p, int start, int via)
{
    json_t *seg = p ? motion_segment(p->m, p->kind, p->sign, p->gloss, start)
                    : json_pack("{s:s, s:i, s:i, s:i}", "kind", "transition", "start", start,
                                "end", st->nframes - 1, "via", via);

    if (seg && p) {
        /* The neutral posture stands for one frame of its motion. */
        json_t *keys = json_object_get(seg, "keys");

        while (json_array_size(keys) > 1 &&
               json_integer_value(json_array_get(keys, json_array_size(keys) - 1)) >= st->nframes)
            json_array_remove(keys, json_array_size(keys) - 1);
        json_object_set_new(seg, "end", json_integer(st->nframes - 1));
    }
    if (seg && p && p->word >= 0)
        json_object_set_new(seg, "word", json_integer(p->word));
    return seg && json_array_append_new(st->segments, seg) == 0 ? 0 : -ENOMEM;
}

/* transition_plan, or the plan the memo kept of the same two poses. */
static int plan(const struct collide_body *cb, const struct skel *s, const float *from,
                const float *to, const struct seq_opts *o, float **frames, int *n, int *via)
{
    struct seq_plan_key k = {.from = from, .to = to, .nchan = s->n * 3, .koef = o->koef,
                             .mode = o->mode};
    int rc;

    if (o->memo && o->memo->get(o->memo->ctx, &k, frames, n, via) == 0)
        return 0;
    rc = transition_plan(cb, s, from, to, o->koef, o->mode, frames, n, via);
    if (rc == 0 && o->memo)
        o->memo->put(o->memo->ctx, &k, *frames, *n, *via);
    return rc;
}

/* The transition from the last frame to `to` (angles, morph weights). */
static int add_transition(struct sentence *st, const struct collide_body *cb, const struct skel *s,
                          const float *to, const float *to_morphs, const struct seq_opts *o)
{
    const float *from = &st->frames[(size_t)(st->nframes - 1) * (size_t)st->nchan];
    const float *from_m = &st->morphs[(size_t)(st->nframes - 1) * (size_t)st->nmorphs];
    float *frames = NULL, *weights = NULL, zero[MOTION_MAX_MORPHS] = {0};
    int n = 0, via = 0, start = st->nframes;
    int rc = plan(cb, s, from, to, o, &frames, &n, &via);

    if (rc == 0 && n > 0) {
        /* The face follows the same timing as the arms over the whole span. */
        weights = malloc(sizeof(float) * (size_t)n * (size_t)(st->nmorphs ? st->nmorphs : 1));
        rc = weights ? 0 : -ENOMEM;
        if (rc == 0)
            transition_fill(st->nmorphs, from_m, to_morphs ? to_morphs : zero, n + 1, o->mode,
                            weights);
        if (rc == 0)
            rc = append(st, frames, weights, n);
    }
    if (rc == 0 && n > 0)
        rc = add_segment(st, NULL, start, via);
    free(frames);
    free(weights);
    return rc;
}

/* How part i is played inside the sentence: how long (frames at
 * MOTION_FPS) it may hold a pose, how much faster its movements may go
 * than in citation form (signs are stored as a dictionary shows them
 * alone), and how long it lasts at least. A letter inside a fingerspelled
 * word is quicker than a sign, its word's first and last letters held a
 * little longer. */
static void pace_of(const struct seq_part *parts, int nparts, int i, int *hold, float *tempo,
                    int *least)
{
    const struct seq_part *p = &parts[i];
    int first, last;

    *hold = SEQUENCE_SIGN_HOLD;
    *tempo = SEQUENCE_SIGN_TEMPO;
    *least = SEQUENCE_SIGN_LEAST;
    if (strcmp(p->kind, "letter") != 0)
        return;
    *least = 0;
    first = i == 0 || strcmp(parts[i - 1].kind, "letter") != 0 || parts[i - 1].word != p->word;
    last = i == nparts - 1 || strcmp(parts[i + 1].kind, "letter") != 0 || parts[i + 1].word != p->word;
    *hold = SEQUENCE_LETTER_HOLD + (first || last ? SEQUENCE_EDGE_HOLD : 0);
    *tempo = SEQUENCE_LETTER_TEMPO;
}

/* 1 when frames a and b (n values) are the same pose. */
static int same_pose(const float *a, const float *b, int n)
{
    for (int k = 0; k < n; k++)
        if (fabsf(a[k] - b[k]) > 1e-6f)
            return 0;
    return 1;
}

/* 1 when frame f of m (f >= 1) differs from the one before. */
static int moves(const struct motion *m, int f)
{
    size_t nchan = 3 * (size_t)m->nbones;

    return !same_pose(&m->frames[(size_t)(f - 1) * nchan], &m->frames[(size_t)f * nchan], (int)nchan);
}

/* Whether frame f of m is one of its key frames. */
static int is_key(const struct motion *m, int f)
{
    for (int k = 0; k < m->nkeys; k++)
        if (m->key_frames[k] == f)
            return 1;
    return 0;
}

/* Whether the run of moving frames that frame f (moving) is in ends at a
 * key state: a step between two phases, which a sentence re-times
 * (add_part), not a movement. */
static int in_step(const struct motion *m, int f)
{
    while (f < m->nframes - 1 && !is_key(m, f) && moves(m, f + 1))
        f++;
    return is_key(m, f);
}

float sequence_fastest(const struct skel *s, const struct motion *m)
{
    size_t nchan = 3 * (size_t)s->n;
    float fastest = 0.0f;
    int step = 0;

    for (int f = 1; f < m->nframes; f++) {
        if (!moves(m, f))
            continue;
        /* A run's first moving frame decides for the whole run. */
        if (f == 1 || !moves(m, f - 1) || is_key(m, f - 1))
            step = in_step(m, f);
        if (!step)
            fastest = fmaxf(fastest, transition_step(s, &m->frames[(size_t)(f - 1) * nchan],
                                                     &m->frames[(size_t)f * nchan]));
    }
    return fastest;
}

/* The tempo p's movements can take: at most `tempo`, and no faster than
 * lets its fastest moving frame turn TRANSITION_STEP (transition.h), but
 * never slower than as stored. */
static float tempo_cap(const struct skel *s, const struct seq_part *p, float tempo)
{
    float fastest = p->fastest > 0.0f ? p->fastest : sequence_fastest(s, p->m);

    if (fastest * tempo > TRANSITION_STEP)
        tempo = fmaxf(1.0f, TRANSITION_STEP / fastest);
    return tempo;
}

/* Appends frame x of m (fractional: between its two frames, angles the
 * short way round). */
static int append_at(struct sentence *st, const struct motion *m, float x)
{
    float f[SKEL_MAX_BONES * 3], w[MOTION_MAX_MORPHS];
    int a = (int)floorf(x), b = a + 1 < m->nframes ? a + 1 : a;

    motion_lerp(st->nchan, &m->frames[(size_t)a * (size_t)st->nchan],
                &m->frames[(size_t)b * (size_t)st->nchan], x - (float)a, 1, f);
    motion_lerp(st->nmorphs, &m->morphs[(size_t)a * (size_t)st->nmorphs],
                &m->morphs[(size_t)b * (size_t)st->nmorphs], x - (float)a, 0, w);
    return append(st, f, w, 1);
}

/* Appends m's step between phases from frame `from` to its key frame `to`
 * as a transition between the same two poses in n frames (formula 4 in
 * the sentence's mode), the last of them the key state itself. */
static int append_step(struct sentence *st, const struct motion *m, int from, int to, int n,
                       int mode)
{
    size_t nchan = (size_t)st->nchan, nmorphs = (size_t)st->nmorphs;
    float *f = malloc(sizeof(float) * nchan * (size_t)n);
    float *w = malloc(sizeof(float) * (nmorphs ? nmorphs : 1) * (size_t)n);
    int rc = f && w ? 0 : -ENOMEM;

    if (rc == 0) {
        transition_fill(st->nchan, &m->frames[(size_t)from * nchan], &m->frames[(size_t)to * nchan], n,
                        mode, f);
        transition_fill(st->nmorphs, &m->morphs[(size_t)from * nmorphs],
                        &m->morphs[(size_t)to * nmorphs], n, mode, w);
        memcpy(&f[(size_t)(n - 1) * nchan], &m->frames[(size_t)to * nchan], sizeof(float) * nchan);
        memcpy(&w[(size_t)(n - 1) * nmorphs], &m->morphs[(size_t)to * nmorphs], sizeof(float) * nmorphs);
        rc = append(st, f, w, n);
    }
    free(f);
    free(w);
    return rc;
}

/* Appends part p with every run of a held pose cut to `hold` frames, and
 * its segment. A moving run that ends at a key state is the step between
 * two phases, timed (synth.c) for citation form: it takes the frames a
 * transition between the same poses takes (transition_leg_frames, at
 * least SEQUENCE_STEP_LEAST); every other moving run (a movement) is
 * resampled `tempo` times faster. Neither is made slower than as stored.
 * Each key frame ends a run, so that it is kept as it is and its key
 * follows it. */
static int add_part(struct sentence *st, const struct skel *s, const struct seq_part *p, int hold,
                    float tempo, int least, const struct seq_opts *o)
{
    const struct motion *m = p->m;
    struct motion view = *m;
    int *keys = calloc((size_t)(m->nkeys ? m->nkeys : 1), sizeof(int));
    int start = st->nframes, from = 0, rc = keys ? 0 : -ENOMEM;
    size_t nchan = 3 * (size_t)s->n;
    int citation = tempo <= 1.0f;

    tempo = tempo_cap(s, p, tempo);
    if (rc == 0)
        rc = append_at(st, m, 0.0f);
    for (int f = 1; rc == 0 && f < m->nframes; f++) {
        int moving = moves(m, f), key = is_key(m, f), n, step = 0;

        if (f < m->nframes - 1 && !key && moves(m, f + 1) == moving)
            continue;
        /* The run (from, f]. */
        if (moving && key && !citation)
            step = transition_leg_frames(s, &m->frames[(size_t)from * nchan], &m->frames[(size_t)f * nchan],
                                         o->koef, o->mode, SEQUENCE_STEP_LEAST);
        if (step > 0 && step < f - from) {
            rc = append_step(st, m, from, f, step, o->mode);
            n = 0;
        } else {
            n = !moving ? (f - from < hold ? f - from : hold)
                : step > 0 ? f - from
                           : (int)fmaxf(1.0f, lroundf((float)(f - from) / tempo));
        }
        for (int j = 1; rc == 0 && j <= n; j++)
            rc = append_at(st, m, moving ? (float)from + (float)(f - from) * (float)j / (float)n : (float)f);
        from = f;
        for (int k = 0; k < m->nkeys; k++)
            if (m->key_frames[k] == f)
                keys[k] = st->nframes - 1 - start;
    }
    while (rc == 0 && st->nframes - start < least)
        rc = append_at(st, m, (float)(m->nframes - 1));
    if (rc == 0) {
        struct seq_part shown = *p;

        view.nframes = st->nframes - start;
        view.key_frames = keys;
        shown.m = &view;
        rc = add_segment(st, &shown, start, 0);
    }
    free(keys);
    return rc;
}

/* Resamples the sentence by `factor` output frames per input frame, angles
 * the short way round, and scales the segments' frame numbers to match. */
static int resample(struct sentence *st, float factor, struct motion *out)
{
    int n = (int)lroundf((float)(st->nframes - 1) * factor) + 1;
    json_t *seg;
    size_t i;

    if (factor == 1.0f) {
        /* 30 fps at speed 1, the most asked: every frame as it is, so the
         * sentence's own arrays are the answer's (no copy). */
        out->frames = st->frames;
        out->morphs = st->morphs;
        out->nframes = st->nframes;
        st->frames = st->morphs = NULL;
        return 0;
    }
    out->frames = malloc(sizeof(float) * (size_t)n * (size_t)st->nchan);
    out->morphs = malloc(sizeof(float) * (size_t)n * (size_t)(st->nmorphs ? st->nmorphs : 1));
    if (!out->frames || !out->morphs)
        return -ENOMEM;
    for (int f = 0; f < n; f++) {
        float x = fminf((float)f / factor, (float)(st->nframes - 1));
        int a = (int)floorf(x), b = a + 1 < st->nframes ? a + 1 : a;

        motion_lerp(st->nchan, &st->frames[(size_t)a * (size_t)st->nchan],
                    &st->frames[(size_t)b * (size_t)st->nchan], x - (float)a, 1,
                    &out->frames[(size_t)f * (size_t)st->nchan]);
        motion_lerp(st->nmorphs, &st->morphs[(size_t)a * (size_t)st->nmorphs],
                    &st->morphs[(size_t)b * (size_t)st->nmorphs], x - (float)a, 0,
                    &out->morphs[(size_t)f * (size_t)st->nmorphs]);
    }
    out->nframes = n;
    json_array_foreach(st->segments, i, seg) {
        json_t *keys = json_object_get(seg, "keys"), *k;
        size_t j;

        for (const char *const *f = (const char *const[]){"start", "end", NULL}; *f; f++) {
            json_int_t v = json_integer_value(json_object_get(seg, *f));

            json_object_set_new(seg, *f, json_integer(lroundf((float)v * factor)));
        }
        json_array_foreach(keys, j, k)
            json_array_set_new(keys, j, json_integer(lroundf((float)json_integer_value(k) * factor)));
    }
    return 0;
}

/* Room for the frames the sentence will most likely take, so that it is
 * not moved as it grows: a part takes at most its own frames (holds cut,
 * movements quicker) or SEQUENCE_SIGN_LEAST, a transition a few. */
static int frames_likely(const struct seq_part *parts, int nparts)
{
    int n = 2 + 8 * (nparts + 1);

    for (int i = 0; i < nparts; i++)
        n += parts[i].m->nframes > SEQUENCE_SIGN_LEAST ? parts[i].m->nframes : SEQUENCE_SIGN_LEAST;
    return n;
}

int sequence_build(const struct collide_body *cb, const struct skel *s,
                   const struct seq_part *posture, const struct seq_part *parts, int nparts,
                   const struct seq_opts *o, struct motion *out, json_t **segments)
{
    struct sentence st = {.nchan = s->n * 3, .nmorphs = posture->m->nmorphs};
    const float *neutral = posture->m->frames;
    int rc = -EINVAL;

    memset(out, 0, sizeof(*out));
    if (nparts < 0 || nparts > SEQUENCE_MAX_PARTS || o->fps < 10 || o->fps > 60 ||
        !(o->speed >= 0.25f && o->speed <= 4.0f) || st.nmorphs > MOTION_MAX_MORPHS)
        return -EINVAL;
    st.segments = json_array();
    if (!st.segments)
        return -ENOMEM;
    rc = grow(&st, frames_likely(parts, nparts));
    if (rc == 0)
        rc = append(&st, neutral, NULL, 1);
    if (rc == 0)
        rc = add_segment(&st, posture, 0, 0);
    for (int i = 0; rc == 0 && i < nparts; i++) {
        if (parts[i].m->nbones != s->n || parts[i].m->nmorphs != st.nmorphs) {
            rc = -EINVAL;
            break;
        }
        int hold, least;
        float tempo;

        pace_of(parts, nparts, i, &hold, &tempo, &least);
        if (nparts == 1) {
            /* A sign or letter alone is the dictionary's: citation form. */
            hold = INT_MAX;
            tempo = 1.0f;
            least = 0;
        }
        rc = add_transition(&st, cb, s, parts[i].m->frames, parts[i].m->morphs, o);
        if (rc == 0)
            rc = add_part(&st, s, &parts[i], hold, tempo, least, o);
    }
    if (rc == 0)
        rc = add_transition(&st, cb, s, neutral, NULL, o);
    if (rc == 0) {
        int start = st.nframes;

        rc = append(&st, neutral, NULL, 1);
        if (rc == 0)
            rc = add_segment(&st, posture, start, 0);
    }
    if (rc == 0)
        rc = resample(&st, (float)o->fps / ((float)MOTION_FPS * o->speed), out);
    if (rc == 0) {
        out->fps = o->fps;
        out->nbones = s->n;
        out->nmorphs = st.nmorphs;
        out->morph_names = calloc((size_t)(st.nmorphs ? st.nmorphs : 1), sizeof(*out->morph_names));
        rc = out->morph_names ? 0 : -ENOMEM;
    }
    if (rc == 0) {
        if (st.nmorphs)
            memcpy(out->morph_names, posture->m->morph_names, sizeof(*out->morph_names) * (size_t)st.nmorphs);
        if (o->left_handed)
            synth_mirror(s, out);
        *segments = st.segments;
        st.segments = NULL;
    } else {
        motion_free(out);
    }
    json_decref(st.segments);
    free(st.frames);
    free(st.morphs);
    return rc;
}

double sequence_frames_min(const struct seq_part *parts, int nparts, const struct seq_opts *o)
{
    double n = 2.0 + (double)(nparts + 1) * (TRANSITION_MIN_FRAMES - 1);

    for (int i = 0; i < nparts; i++)
        n += parts[i].m->nframes;
    return (n - 1.0) * o->fps / (MOTION_FPS * (double)o->speed) + 1.0;
}
