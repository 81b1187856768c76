/* movement: the trajectory generators of paper §4.
 *
 * Frame: the signer's own (DESIGN §2): +X the signer's left, +Y up, +Z away
 * from the body (the signer faces +Z), metres. Every shape below is written
 * at unit size for the hand on the signer's right (hand = +1); movement_at
 * scales it by `size` and, for hand = -1, negates X (the mirror image in the
 * midsagittal plane), so a 'mirror' two-handed sign is the same call with
 * the other hand's sign. The vertical two-handed directions
 * (together_vertical, apart_vertical, alternate_up_down) negate Y as well:
 * there the hands move opposite ways vertically, and hand = +1 (the right,
 * dominant hand) is the one that goes down in together_vertical. Nothing
 * else depends on the hand (Z never does). So left-handed signing is the
 * right-handed call with X negated afterwards, not a swap of the signs,
 * which would also swap the vertical roles.
 *
 * "Sideways" below is +X for hand = +1: the right hand travels towards the
 * midline, the left hand (mirrored) likewise. Open kinds end `size` from
 * where they started (the chord); closed kinds end where they started.
 *
 * Time is layered: t (0..1 of the whole movement) -> a leg (one traversal:
 * a go or a return of an open kind; all the laps of a closed one) and the
 * time within it -> the progress s along one traversal (the kind's profile,
 * or three pieces with holds when intermittent) -> the point. */
#include "engine/movement.h"

#include <errno.h>
#include <math.h>

#define MOVE_SIZE_MIN 0.005f
#define MOVE_SIZE_MAX 0.6f
#define MOVE_REPEAT_MAX 6
#define T_SLACK 1e-4f        /* rounding overshoot of t that is clamped, not refused */
#define HAND_SPEED 0.4f      /* m/s along the path: an unhurried signing hand */
#define MIN_STROKE_S 0.3f    /* no repetition is quicker than this, however small */
#define HOLD_S 0.12f         /* an intermittent movement's hold between pieces */
#define WAVE_CYCLES 2.0f     /* full sine oscillations over a wave's travel */
#define STEPS 3              /* the stairs of a stepped movement */
#define STEP_PAUSE 0.15f     /* the pause on each inner landing, fraction of the traversal */
#define LENGTH_SAMPLES 64    /* chords summed for a path's length (corners fall on samples) */
#define DIAG 0.70710678f     /* cos 45 deg */
#define ELLIPSE_SHORT 0.5f   /* an ellipse's short axis, of its long one (the size) */
#define AMP_LOW 0.5f         /* an increasing movement's scale at its start, of the size */
#define AMP_HIGH 1.5f        /* ... and at its end (a decreasing one the other way) */
#define ZIGZAG_SWING 0.25f   /* a zigzag's corners off its line each way, of the size */
#define TENSE_FACTOR 1.6f    /* a tense stroke's time, of a plain one's */
#define TENSE_HOLD_S 0.2f    /* ... held before and after it */
#define HALT_HOLD_S 0.25f    /* a halting stroke's stop after it */

typedef float (*profile_fn)(float f);
typedef void (*shape_fn)(float s, vec3 arg, vec3 out);

/* One movement kind: what a direction or path id stands for. */
struct kind {
    shape_fn shape;     /* the point at progress s of one traversal, unit size, hand +1 */
    vec3 arg;           /* the shape's parameter (see each shape) */
    profile_fn profile; /* progress over the time of one traversal */
    int closed;         /* ends where it started: repeats are laps, not returns */
    int y_hand;         /* Y follows the hand too (vertical two-handed directions) */
    /* Arcs and waves are drawn travelling +X and bending +Y, then set on
     * `travel` (their own way, or the movement's) and `bend` (the bulge or
     * the waves' swing, at right angles to the travel); zero for the rest. */
    vec3 travel, bend;
};

/* Minimum jerk: the speed profile of a natural point-to-point reach, at
 * rest at both ends so legs and pieces join without a jolt. The second half
 * is taken from its mirror image, 1 - minjerk(1 - f): straight on, float
 * rounding near 1 would make the hand tremble back and forth at the end. */
static float minjerk(float f)
{
    float g = f > 0.5f ? 1.0f - f : f;
    float h = g * g * g * (10.0f + g * (-15.0f + 6.0f * g));

    return f > 0.5f ? 1.0f - h : h;
}

/* Half a cosine: strung leg after leg it is one continuous sine, for the
 * alternating hands that swing rather than stop and start. */
static float sine(float f)
{
    return 0.5f * (1.0f - cosf(GLM_PIf * f));
}

/* For shapes that pace themselves (stop at their own corners). */
static float linear(float f)
{
    return f;
}

/* Which of n equal pieces separated by holds (each `hold` of the whole) the
 * time f falls in, and the time within it: 0..1, held at 1 during the hold
 * that follows the piece. (f = 1 falls in the last piece while hold > 0.) */
static void split(float f, int n, float hold, int *piece, float *within)
{
    float len = (1.0f - (float)(n - 1) * hold) / (float)n;
    int k = (int)(f / (len + hold));

    *piece = k;
    *within = glm_clamp((f - (float)k * (len + hold)) / len, 0.0f, 1.0f);
}

/* A straight stroke; arg: the unit direction. */
static void straight(float s, vec3 arg, vec3 out)
{
    glm_vec3_scale(arg, s, out);
}

/* Half a circle whose diameter is the chord to (1, 0, 0), bulging +Y
 * (the kind's bend sets it on its way). */
static void semicircle(float s, vec3 arg, vec3 out)
{
    (void)arg;
    out[0] = 0.5f * (1.0f - cosf(GLM_PIf * s));
    out[1] = 0.5f * sinf(GLM_PIf * s);
    out[2] = 0.0f;
}

/* A circle of diameter 1 in the frontal plane hanging from the start (its
 * centre 0.5 below), starting at its top; arg[0] = +1 goes first towards +X,
 * which is clockwise as seen by the viewer facing the signer (the viewer's
 * right is the signer's left, +X), -1 counter-clockwise. */
static void circle(float s, vec3 arg, vec3 out)
{
    float a = 2.0f * GLM_PIf * s;

    out[0] = arg[0] * 0.5f * sinf(a);
    out[1] = 0.5f * (cosf(a) - 1.0f);
    out[2] = 0.0f;
}

/* A circle of diameter 1 in the horizontal plane from its point nearest the
 * body (its centre 0.5 away, so that it never reaches into the body);
 * arg[0] = +1 sets off towards +X, which is clockwise as seen from above,
 * -1 counter-clockwise. */
static void circle_horizontal(float s, vec3 arg, vec3 out)
{
    float a = 2.0f * GLM_PIf * s;

    out[0] = arg[0] * 0.5f * sinf(a);
    out[1] = 0.0f;
    out[2] = 0.5f * (1.0f - cosf(a));
}

/* A circle of diameter 1 in the sagittal plane hanging from the start (its
 * centre 0.5 below); arg[2] = +1 sets off away from the body (+Z), -1
 * towards it. */
static void circle_sagittal(float s, vec3 arg, vec3 out)
{
    float a = 2.0f * GLM_PIf * s;

    out[0] = 0.0f;
    out[1] = 0.5f * (cosf(a) - 1.0f);
    out[2] = arg[2] * 0.5f * sinf(a);
}

/* A diamond in the frontal plane, vertical diagonal 1 hanging from the start
 * (its top corner), then the +X corner, the bottom, the -X corner and back
 * (clockwise as seen by the viewer); arg[0]: half the horizontal diagonal.
 * Each edge starts and stops, so the corners stay sharp. */
static void rhombus(float s, vec3 arg, vec3 out)
{
    vec3 corner[5] = {{0, 0, 0}, {arg[0], -0.5f, 0}, {0, -1, 0}, {-arg[0], -0.5f, 0}, {0, 0, 0}};
    int e = (int)(4.0f * s);

    if (e > 3)
        e = 3;
    glm_vec3_lerp(corner[e], corner[e + 1], minjerk(4.0f * s - (float)e), out);
}

/* Travel of 1 along +X with WAVE_CYCLES sine oscillations along +Y (the
 * kind's bend), that way first; arg[0]: their amplitude. */
static void wave(float s, vec3 arg, vec3 out)
{
    out[0] = s;
    out[1] = arg[0] * sinf(2.0f * GLM_PIf * WAVE_CYCLES * s);
    out[2] = 0.0f;
}

/* Travel of 1 along +X in five straight strokes swinging +Y and -Y in
 * turn (arg[0] the corners' distance off the line), the first and last half
 * as long; each starts and stops, so the four corners stay sharp. Strokes
 * take time by their length: the corners fall at s = x. */
static void zigzag(float s, vec3 arg, vec3 out)
{
    static const float x[6] = {0.0f, 0.125f, 0.375f, 0.625f, 0.875f, 1.0f};
    static const float y[6] = {0.0f, 1.0f, -1.0f, 1.0f, -1.0f, 0.0f};
    int e = 0;
    float f;

    while (e < 4 && s > x[e + 1])
        e++;
    f = minjerk(glm_clamp((s - x[e]) / (x[e + 1] - x[e]), 0.0f, 1.0f));
    out[0] = x[e] + (x[e + 1] - x[e]) * f;
    out[1] = arg[0] * (y[e] + (y[e + 1] - y[e]) * f);
    out[2] = 0.0f;
}

/* A quadratic Bezier to arg (the unit chord, sideways and up) through the
 * control point level with the start: it sets off sideways and arrives
 * moving up. */
static void curve(float s, vec3 arg, vec3 out)
{
    float u = 1.0f - s;

    out[0] = arg[0] * (1.0f - u * u); /* = s (2 - s), but monotone in float near the end */
    out[1] = arg[1] * s * s;
    out[2] = 0.0f;
}

/* A staircase of STEPS steps to arg (the unit chord, sideways and down):
 * each step moves sideways, then drops, then pauses on its landing. */
static void stepped(float s, vec3 arg, vec3 out)
{
    int k;
    float g;

    split(s, STEPS, STEP_PAUSE, &k, &g);
    out[0] = arg[0] * ((float)k + minjerk(glm_clamp(2.0f * g, 0.0f, 1.0f))) / STEPS;
    out[1] = arg[1] * ((float)k + minjerk(glm_clamp(2.0f * g - 1.0f, 0.0f, 1.0f))) / STEPS;
    out[2] = 0.0f;
}

#define DIRECTION(x, y, z, profile, y_hand) {straight, {x, y, z}, profile, 0, y_hand}

/* Unit vectors for the right hand; together/apart are towards/away from the
 * midline (the right hand is on -X), together_vertical brings the right
 * hand down and the left one up, apart_vertical and alternate_up_down send
 * the right hand up and the left one down. */
static const struct kind directions[MOVE_N] = {
    [MOVE_LEFT] = DIRECTION(1, 0, 0, minjerk, 0),
    [MOVE_RIGHT] = DIRECTION(-1, 0, 0, minjerk, 0),
    [MOVE_UP] = DIRECTION(0, 1, 0, minjerk, 0),
    [MOVE_DOWN] = DIRECTION(0, -1, 0, minjerk, 0),
    [MOVE_UP_LEFT] = DIRECTION(DIAG, DIAG, 0, minjerk, 0),
    [MOVE_UP_RIGHT] = DIRECTION(-DIAG, DIAG, 0, minjerk, 0),
    [MOVE_DOWN_RIGHT] = DIRECTION(-DIAG, -DIAG, 0, minjerk, 0),
    [MOVE_DOWN_LEFT] = DIRECTION(DIAG, -DIAG, 0, minjerk, 0),
    [MOVE_TOGETHER_H] = DIRECTION(1, 0, 0, minjerk, 0),
    [MOVE_APART_H] = DIRECTION(-1, 0, 0, minjerk, 0),
    [MOVE_TOGETHER_V] = DIRECTION(0, -1, 0, minjerk, 1),
    [MOVE_APART_V] = DIRECTION(0, 1, 0, minjerk, 1),
    [MOVE_ALTERNATE_UP_DOWN] = DIRECTION(0, 1, 0, sine, 1),
    [MOVE_SELF] = DIRECTION(0, 0, -1, minjerk, 0),
    [MOVE_AWAY] = DIRECTION(0, 0, 1, minjerk, 0),
    [MOVE_AWAY_LEFT] = DIRECTION(DIAG, 0, DIAG, minjerk, 0),
    [MOVE_AWAY_RIGHT] = DIRECTION(-DIAG, 0, DIAG, minjerk, 0),
    [MOVE_SELF_LEFT] = DIRECTION(DIAG, 0, -DIAG, minjerk, 0),
    [MOVE_SELF_RIGHT] = DIRECTION(-DIAG, 0, -DIAG, minjerk, 0),
    [MOVE_UP_AWAY] = DIRECTION(0, DIAG, DIAG, minjerk, 0),
    [MOVE_UP_SELF] = DIRECTION(0, DIAG, -DIAG, minjerk, 0),
    [MOVE_DOWN_AWAY] = DIRECTION(0, -DIAG, DIAG, minjerk, 0),
    [MOVE_DOWN_SELF] = DIRECTION(0, -DIAG, -DIAG, minjerk, 0),
};

/* An arc or a wave of the path's shape, travelling (x, y, z) and bending
 * (bx, by, bz). */
#define TRAVELLED(shape, amp, x, y, z, bx, by, bz) {shape, {amp, 0, 0}, minjerk, 0, 0, {x, y, z}, {bx, by, bz}}

static const struct kind paths[PATH_N] = {
    [PATH_SEMICIRCLE_DOWN] = TRAVELLED(semicircle, 0, 1, 0, 0, 0, -1, 0),
    [PATH_SEMICIRCLE_UP] = TRAVELLED(semicircle, 0, 1, 0, 0, 0, 1, 0),
    [PATH_SEMICIRCLE_AWAY] = TRAVELLED(semicircle, 0, 1, 0, 0, 0, 0, 1),
    [PATH_SEMICIRCLE_SELF] = TRAVELLED(semicircle, 0, 1, 0, 0, 0, 0, -1),
    [PATH_SEMICIRCLE_LEFT] = TRAVELLED(semicircle, 0, 0, 1, 0, 1, 0, 0),
    [PATH_SEMICIRCLE_RIGHT] = TRAVELLED(semicircle, 0, 0, 1, 0, -1, 0, 0),
    [PATH_CIRCLE_CW] = {circle, {1, 0, 0}, minjerk, 1, 0},
    [PATH_CIRCLE_CCW] = {circle, {-1, 0, 0}, minjerk, 1, 0},
    [PATH_RHOMBUS] = {rhombus, {0.5f, 0, 0}, linear, 1, 0},
    [PATH_WAVE_SHALLOW] = TRAVELLED(wave, 0.15f, 1, 0, 0, 0, 1, 0),
    [PATH_WAVE_DEEP] = TRAVELLED(wave, 0.35f, 1, 0, 0, 0, 1, 0),
    [PATH_CURVE] = {curve, {DIAG, DIAG, 0}, minjerk, 0, 0},
    [PATH_STEPPED] = {stepped, {DIAG, -DIAG, 0}, linear, 0, 0},
    [PATH_CIRCLE_H_CW] = {circle_horizontal, {1, 0, 0}, minjerk, 1, 0},
    [PATH_CIRCLE_H_CCW] = {circle_horizontal, {-1, 0, 0}, minjerk, 1, 0},
    [PATH_CIRCLE_FORWARD] = {circle_sagittal, {0, 0, 1}, minjerk, 1, 0},
    [PATH_CIRCLE_BACKWARD] = {circle_sagittal, {0, 0, -1}, minjerk, 1, 0},
    [PATH_ZIGZAG] = {zigzag, {ZIGZAG_SWING, 0, 0}, linear, 0, 0, {1, 0, 0}, {0, 1, 0}},
};

/* How each speed stretches the movement and into how many pieces it
 * breaks each traversal (holds of HOLD_S between them). */
static const struct {
    float factor;
    int pieces;
} speeds[SPEED_N] = {
    [SPEED_NORMAL] = {1.0f, 1},
    [SPEED_FAST] = {0.6f, 1},
    [SPEED_SLOW] = {1.6f, 1},
    [SPEED_INTERMITTENT] = {1.0f, 3},
};

/* How each manner stretches the strokes and holds before and after each
 * (seconds). */
static const struct {
    float factor, before, after;
} manners[DESC_MANNER_N] = {
    [DESC_MANNER_PLAIN] = {1.0f, 0.0f, 0.0f},
    [DESC_MANNER_TENSE] = {TENSE_FACTOR, TENSE_HOLD_S, TENSE_HOLD_S},
    [DESC_MANNER_HALT] = {1.0f, 0.0f, HALT_HOLD_S},
};

/* Sets an arc's or a wave's travel to the movement's own (m->travel) and
 * its bend at right angles to it: the bend's part across the travel. Where
 * nothing is left of it (an arc that would bulge the way it travels) an arc
 * is refused, and waves swing sideways (+X: waves travelling up or down).
 * Nothing else may travel another way. */
static int travel_frame(const struct desc_movement *m, struct kind *k)
{
    vec3 side = {1.0f, 0.0f, 0.0f}, along;

    if (m->travel == 0)
        return 0;
    if (m->travel < 0 || m->travel > MOVE_N || glm_vec3_norm(k->travel) == 0.0f ||
        directions[m->travel - 1].y_hand || m->travel - 1 == MOVE_TOGETHER_H || m->travel - 1 == MOVE_APART_H)
        return -EINVAL;
    glm_vec3_copy((float *)directions[m->travel - 1].arg, k->travel);
    glm_vec3_scale(k->travel, glm_vec3_dot(k->bend, k->travel), along);
    glm_vec3_sub(k->bend, along, k->bend);
    if (glm_vec3_norm(k->bend) < 1e-3f) {
        if (k->shape == semicircle)
            return -EINVAL;
        glm_vec3_copy(side, k->bend);
    }
    glm_vec3_normalize(k->bend);
    return 0;
}

/* The kind of a valid movement, copied out, set on its travel; -EINVAL
 * names no field, the notation's validator does that. */
static int movement_kind(const struct desc_movement *m, struct kind *k)
{
    if (!m || !(m->size >= MOVE_SIZE_MIN && m->size <= MOVE_SIZE_MAX) || m->repeat < 1 ||
        m->repeat > MOVE_REPEAT_MAX || m->speed < 0 || m->speed >= SPEED_N)
        return -EINVAL;
    if (m->direction >= 0 && m->direction < MOVE_N && m->path == -1)
        *k = directions[m->direction];
    else if (m->path >= 0 && m->path < PATH_N && m->direction == -1)
        *k = paths[m->path];
    else
        return -EINVAL;
    if (m->ellipse != 0 && (!k->closed || m->ellipse < 0 || m->ellipse > MOVE_N))
        return -EINVAL; /* only a closed path may be drawn as an ellipse */
    if (m->repetition < 0 || m->repetition >= DESC_REPEAT_N || m->amplitude < 0 || m->amplitude >= DESC_AMP_N ||
        m->manner < 0 || m->manner >= DESC_MANNER_N)
        return -EINVAL;
    return travel_frame(m, k);
}

/* The shapes take a mutable arg (cglm's functions do), so hand them a copy. */
static void kind_point(const struct kind *k, float s, vec3 out)
{
    vec3 arg = {k->arg[0], k->arg[1], k->arg[2]};

    k->shape(s, arg, out);
}

/* The length of one traversal at unit size. */
static float unit_length(const struct kind *k)
{
    vec3 prev, p;
    float len = 0.0f;

    kind_point(k, 0.0f, prev);
    for (int i = 1; i <= LENGTH_SAMPLES; i++) {
        kind_point(k, (float)i / LENGTH_SAMPLES, p);
        len += glm_vec3_distance(prev, p);
        glm_vec3_copy(p, prev);
    }
    return len;
}

/* Repeated from the start, open kinds go and come back (2n - 1 legs) and
 * closed ones make their n laps in a single leg, so a circle keeps circling
 * instead of stopping each lap. Continuing or reversing, every repetition
 * is a leg of its own (closed kinds continue as laps). */
static int legs(const struct kind *k, const struct desc_movement *m)
{
    if (m->repetition == DESC_REPEAT_REVERSE || (m->repetition == DESC_REPEAT_CONTINUE && !k->closed))
        return m->repeat;
    return k->closed ? 1 : 2 * m->repeat - 1;
}

/* Seconds in motion: the path at HAND_SPEED per repetition, at least
 * MIN_STROKE_S, times the repetitions and the speed's and manner's factors. */
static float motion_time(const struct kind *k, const struct desc_movement *m)
{
    float stroke = fmaxf(MIN_STROKE_S, unit_length(k) * m->size / HAND_SPEED);

    return stroke * (float)m->repeat * speeds[m->speed].factor * manners[m->manner].factor;
}

/* Seconds held: HOLD_S between consecutive pieces of every leg, and the
 * manner's before and after each leg. */
static float hold_time(const struct kind *k, const struct desc_movement *m)
{
    return (float)legs(k, m) * ((float)(speeds[m->speed].pieces - 1) * HOLD_S + manners[m->manner].before +
                                manners[m->manner].after);
}

/* The holds of a leg as fractions of it: before and after the stroke (the
 * manner's), and one between two pieces, of the stroke's own time. All 0
 * when there is none (which spares measuring the path on every sample). */
static void leg_holds(const struct kind *k, const struct desc_movement *m, float *before, float *after,
                      float *piece)
{
    float holds = hold_time(k, m), leg, stroke;

    *before = *after = *piece = 0.0f;
    if (holds == 0.0f)
        return;
    leg = (motion_time(k, m) + holds) / (float)legs(k, m);
    stroke = leg - manners[m->manner].before - manners[m->manner].after;
    *before = manners[m->manner].before / leg;
    *after = manners[m->manner].after / leg;
    *piece = HOLD_S / stroke;
}

/* A halting stroke's progress: from rest to full speed at its end (the
 * first half of minimum jerk, stretched), where it stops dead. */
static float halting(float f)
{
    return 2.0f * minjerk(0.5f * f);
}

/* Progress along one traversal at time f (0..1) of its leg: still during
 * the manner's holds, then the kind's own profile (a halting one where it
 * eases in and out), or pieces that each start and stop (whatever that
 * profile) with holds between them. */
static float leg_progress(const struct kind *k, const struct desc_movement *m, float f)
{
    int piece, pieces = speeds[m->speed].pieces;
    float within, before, after, hold;

    leg_holds(k, m, &before, &after, &hold);
    f = glm_clamp((f - before) / (1.0f - before - after), 0.0f, 1.0f);
    if (pieces == 1)
        return m->manner == DESC_MANNER_HALT && k->profile == minjerk ? halting(f) : k->profile(f);
    split(f, pieces, hold, &piece, &within);
    return ((float)piece + minjerk(within)) / (float)pieces;
}

/* Progress along one traversal at time t of the whole movement, and which
 * leg it is in (*leg): returns and reversed repetitions run it backwards;
 * laps wrap; continuing legs all run forwards. */
static float traversal_progress(const struct kind *k, const struct desc_movement *m, float t, int *leg)
{
    int n = legs(k, m);
    float w = t * (float)n;
    float s;

    *leg = (int)w < n - 1 ? (int)w : n - 1;
    s = leg_progress(k, m, w - (float)*leg);
    if (m->repetition == DESC_REPEAT_CONTINUE)
        return k->closed ? s * (float)m->repeat - floorf(s * (float)m->repeat) : s;
    if (k->closed && m->repetition == DESC_REPEAT_FROM_START) {
        s *= (float)m->repeat;
        return s - floorf(s);
    }
    return *leg % 2 ? 1.0f - s : s;
}

/* The scale of the movement at time t: steady 1, or growing from half the
 * size to one and a half times it (shrinking the other way). */
static float amplitude_at(const struct desc_movement *m, float t)
{
    if (m->amplitude == DESC_AMP_INCREASING)
        return AMP_LOW + (AMP_HIGH - AMP_LOW) * t;
    if (m->amplitude == DESC_AMP_DECREASING)
        return AMP_HIGH - (AMP_HIGH - AMP_LOW) * t;
    return 1.0f;
}

int movement_check(const struct desc_movement *m)
{
    struct kind k;

    return movement_kind(m, &k);
}

/* 0 for a movement movement_check refuses. */
float movement_duration(const struct desc_movement *m)
{
    struct kind k;

    if (movement_kind(m, &k))
        return 0.0f;
    return motion_time(&k, m) + hold_time(&k, m);
}

/* Where along a closed path its starting point m->start lies (0 to 1): the
 * eighth of a lap whose point, seen from the centre (half way to the point
 * half a lap on), goes that way; 0 for the path's own start. */
static float start_offset(const struct kind *k, const struct desc_movement *m)
{
    vec3 a, b, centre, v;
    float best = -2.0f, at = 0.0f;

    if (m->start <= 0 || m->start > MOVE_N || !k->closed)
        return 0.0f;
    kind_point(k, 0.0f, a);
    kind_point(k, 0.5f, b);
    glm_vec3_center(a, b, centre);
    for (int i = 0; i < 8; i++) {
        float d;

        kind_point(k, (float)i / 8.0f, v);
        glm_vec3_sub(v, centre, v);
        glm_vec3_normalize(v);
        d = glm_vec3_dot(v, (float *)directions[m->start - 1].arg);
        if (d > best) {
            best = d;
            at = (float)i / 8.0f;
        }
    }
    return at;
}

/* The point of closed kind k at progress s, drawn as m's ellipse: the part
 * across its long axis (in the plane) from the centre c halved. */
static void closed_point(const struct kind *k, const struct desc_movement *m, const vec3 c, float s,
                         vec3 out)
{
    vec3 v, a, along;

    kind_point(k, s, out);
    if (m->ellipse <= 0 || m->ellipse > MOVE_N)
        return;
    glm_vec3_copy((float *)directions[m->ellipse - 1].arg, a);
    glm_vec3_normalize(a);
    glm_vec3_sub(out, (float *)c, v);
    glm_vec3_scale(a, glm_vec3_dot(v, a), along);
    glm_vec3_sub(v, along, v);
    glm_vec3_scale(v, ELLIPSE_SHORT, v);
    glm_vec3_add((float *)c, along, out);
    glm_vec3_add(out, v, out);
}

/* On error `out` is left as it was. */
int movement_at(const struct desc_movement *m, float hand, float t, vec3 out)
{
    struct kind k;
    vec3 p, p0, centre, chord;
    float s0, s;
    int leg;

    if (movement_kind(m, &k) || !out || !(hand == 1.0f || hand == -1.0f) ||
        !(t >= -T_SLACK && t <= 1.0f + T_SLACK))
        return -EINVAL;
    /* a circle from another starting point: the same circle, displaced so
     * that the hand leaves from its key state */
    s0 = start_offset(&k, m);
    s = traversal_progress(&k, m, glm_clamp(t, 0.0f, 1.0f), &leg) + s0;
    if (s0 > 0.0f)
        s -= floorf(s); /* laps wrap */
    kind_point(&k, 0.0f, p0);
    kind_point(&k, 0.5f, p);
    glm_vec3_center(p0, p, centre);
    closed_point(&k, m, centre, s, p);
    closed_point(&k, m, centre, s0, p0);
    glm_vec3_sub(p, p0, p);
    if (m->repetition == DESC_REPEAT_CONTINUE && !k.closed) { /* from where the last one ended */
        kind_point(&k, 1.0f, chord);
        glm_vec3_sub(chord, p0, chord);
        glm_vec3_muladds(chord, (float)leg, p);
    }
    if (glm_vec3_norm(k.travel) > 0.0f) { /* drawn along +X, bending +Y */
        vec3 q;

        glm_vec3_scale(k.travel, p[0], q);
        glm_vec3_muladds(k.bend, p[1], q);
        glm_vec3_copy(q, p);
    }
    glm_vec3_scale(p, m->size * amplitude_at(m, glm_clamp(t, 0.0f, 1.0f)), p);
    vec3 mirror = {hand, k.y_hand ? hand : 1.0f, 1.0f};
    glm_vec3_mul(p, mirror, out);
    return 0;
}

/* 0 for a movement movement_check refuses. */
int movement_closed(const struct desc_movement *m)
{
    struct kind k;

    return movement_kind(m, &k) ? 0 : k.closed;
}
