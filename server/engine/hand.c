/* hand: handshapes to finger angles, the thumb by IK, and the hand's
 * orientation.
 *
 * Geometry is worked out in the hand bone's own frame, where both hands
 * share three directions: the palm faces -Y, the radial (thumb) side is +Z,
 * and the fingers point along side * X with side = +1 for the left hand and
 * -1 for the right. Finger flexion is z = -side * angle and radial abduction
 * y = -side * angle, so one code path poses both hands as mirror images. */
#include "engine/hand.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "engine/rom.h"

/* anatomy.md's "touching the thumb tip" row: a finger the thumb cannot
 * reach in its own state is blended towards it until they meet. */
static const float touch_flex[3] = {55, 60, 40};
/* A finger held straight and bent at the knuckle (Ж's beak) meets the thumb
 * by coming down further at the knuckle, its other joints nearly straight:
 * rounded like touch_flex it would read as half bent. */
static const float touch_flex_level[3] = {100, 15, 10};
#define LEVEL_MCP 80.0f /* a finger this bent at the knuckle with straight joints is level */

/* Which way a positive spread turns each finger: +1 radially (towards the
 * thumb), -1 ulnarly. */
static const float spread_radial[FINGER_N] = {0, 1, 1, -1, -1};

/* A finger counts as folded (held down by THUMB_HOLDS) past this MCP + PIP
 * flexion, degrees. */
#define FOLDED_FLEX 120.0f
/* THUMB_HOLDS presses on at most this many folded fingers. */
#define HOLDS_MAX 2

/* Capsule radii of a finger and of the thumb (metres): contacts put the
 * surfaces, not the bone axes, together. */
#define FINGER_RADIUS 0.0085f
#define THUMB_RADIUS 0.0095f
#define CONTACT (FINGER_RADIUS + THUMB_RADIUS)

/* THUMB_OUT: the thumb's angle from the finger axis in the palm plane and
 * its tilt to the palm's side, degrees. */
#define OUT_ANGLE 75.0f
#define OUT_TILT 8.0f
/* THUMB_OPPOSED: the gap between the thumb tip and the index tip, metres. */
#define OPPOSED_GAP 0.04f
/* THUMB_TOUCH_x: a touch is made when the thumb's tip is this close to its
 * target (metres); the finger's blend towards touch_flex goes in steps. */
#define TOUCH_TOLERANCE 0.001f
#define TOUCH_GAP 0.014f /* tip to tip: the pads' surfaces meet */
#define TOUCH_STEPS 8

/* The thumb IK: damped least squares over the CMC's three Euler angles and
 * one flexion f of the MCP and IP together (each gets f times its maximum,
 * the natural distribution), from a fixed seed, a fixed number of steps. */
#define IK_ITERATIONS 80
#define IK_DAMPING 0.01f /* metres */
#define IK_DELTA 1e-3f   /* finite-difference step, radians */
#define IK_MAX_STEP 0.15f
#define FLEX_MIN -0.18f
#define FLEX_MAX 1.0f
#define THUMB_Q 4
/* How much the IP joint's waypoint counts against the tip's target. */
#define WRAP_WEIGHT 0.7f

/* PADS: the four fingers' flexion is scaled by a factor in this range so
 * their tips line up at the thumb's tip. */
#define PADS_SCALE_MIN 0.5f
#define PADS_SCALE_MAX 1.6f
#define PADS_SAMPLES 23

static const char *const seg_names[FINGER_N][3] = {
    {"ThumbMetacarpal", "ThumbProximal", "ThumbDistal"},
    {"IndexProximal", "IndexIntermediate", "IndexDistal"},
    {"MiddleProximal", "MiddleIntermediate", "MiddleDistal"},
    {"RingProximal", "RingIntermediate", "RingDistal"},
    {"LittleProximal", "LittleIntermediate", "LittleDistal"},
};

/* One hand being posed: its bones, its side's sign and the pose. */
struct hand_ctx {
    const struct skel *s;
    int bone[FINGER_N][3];
    float side;    /* +1 left, -1 right */
    float *angles; /* the caller's pose */
};

/* The thumb's IK variables: the CMC's Euler angles as the left hand has
 * them (the right hand's y and z are their negatives, so both hands run
 * the same iterations and come out as exact mirror images) and the
 * flexion f. */
struct thumb_q {
    float q[THUMB_Q];
    int free_flex; /* 0: f stays at its seed (a straight thumb) */
};

/* ---- bones and hand-frame kinematics ---------------------------------- */

/* Finds the hand's 15 finger bones and checks that each finger is a chain
 * hanging from the hand bone. Returns 0 or -EINVAL. */
static int find_bones(const struct skel *s, int side, struct hand_ctx *c)
{
    const char *prefix = side == HAND_LEFT ? "left" : "right";
    char name[SKEL_NAME_MAX];
    int hand;

    if (side != HAND_LEFT && side != HAND_RIGHT)
        return -EINVAL;
    snprintf(name, sizeof(name), "%sHand", prefix);
    hand = skel_find(s, name);
    for (int f = 0; f < FINGER_N; f++) {
        for (int j = 0; j < 3; j++) {
            int b, parent = j ? c->bone[f][j - 1] : hand;

            snprintf(name, sizeof(name), "%s%s", prefix, seg_names[f][j]);
            b = skel_find(s, name);
            if (hand < 0 || b < 0 || s->bones[b].parent != parent)
                return -EINVAL;
            c->bone[f][j] = b;
        }
    }
    c->s = s;
    c->side = side == HAND_LEFT ? 1.0f : -1.0f;
    return 0;
}

/* The matrix of segment j of finger f in the hand bone's frame, from the
 * current pose. */
static void segment_matrix(const struct hand_ctx *c, int f, int j, mat4 out)
{
    glm_mat4_identity(out);
    for (int k = 0; k <= j; k++) {
        const struct skel_bone *b = &c->s->bones[c->bone[f][k]];
        mat4 rot;

        skel_euler(b->order, &c->angles[3 * c->bone[f][k]], rot);
        glm_translate(out, (float *)b->offset);
        glm_mat4_mul(out, rot, out);
    }
}

/* A point of segment j of finger f, in the hand's frame: `along` 0 at the
 * segment's start, 1 at its end. */
static void segment_point(const struct hand_ctx *c, int f, int j, float along, vec3 out)
{
    vec3 local;
    mat4 m;

    segment_matrix(c, f, j, m);
    glm_vec3_scale((float *)c->s->bones[c->bone[f][j]].tail, along, local);
    glm_mat4_mulv3(m, local, 1.0f, out);
}

static void fingertip(const struct hand_ctx *c, int f, vec3 out)
{
    segment_point(c, f, 2, 1.0f, out);
}

/* The direction of segment j's local axis `axis` in the hand's frame. */
static void segment_axis(const struct hand_ctx *c, int f, int j, const vec3 axis, vec3 out)
{
    mat4 m;

    segment_matrix(c, f, j, m);
    glm_mat4_mulv3(m, (float *)axis, 0.0f, out);
    glm_vec3_normalize(out);
}

/* The side of segment j of finger f that faces the way the palm does (-Y):
 * the palm side of an open finger, the outside of a folded one. */
static void segment_palmward(const struct hand_ctx *c, int f, int j, vec3 out)
{
    vec3 back = {0, 1, 0};

    segment_axis(c, f, j, back, out);
    if (out[1] > 0.0f)
        glm_vec3_negate(out);
}

/* ---- the four fingers ------------------------------------------------- */

/* Poses finger f (index..little) with [MCP, PIP, DIP] flexion and MCP
 * spread, degrees, clamped into rom_range. */
static void finger_write(struct hand_ctx *c, int f, const float flex[3], float spread)
{
    for (int j = 0; j < 3; j++) {
        float *a = &c->angles[3 * c->bone[f][j]];

        a[0] = 0.0f;
        a[1] = j == 0 ? -c->side * glm_rad(spread_radial[f] * spread) : 0.0f;
        a[2] = -c->side * glm_rad(flex[j]);
        rom_clamp(c->s, c->bone[f][j], a);
    }
}

/* flex blended from `from` towards `to` by t in 0..1. */
static void flex_blend(const float from[3], const float to[3], float t, float out[3])
{
    for (int j = 0; j < 3; j++)
        out[j] = from[j] + (to[j] - from[j]) * t;
}

static void flex_scale(const float from[3], float k, float out[3])
{
    for (int j = 0; j < 3; j++)
        out[j] = from[j] * k;
}

/* ---- the thumb -------------------------------------------------------- */

/* The CMC's Euler angles of this hand from the left-hand ones (the map is
 * its own inverse). */
static void thumb_cmc(const struct hand_ctx *c, const float *q, float *out)
{
    out[0] = q[0];
    out[1] = c->side * q[1];
    out[2] = c->side * q[2];
}

/* Writes the thumb's three bones from its IK variables: the CMC as they
 * are, the MCP and IP as turns about their hinges. */
static void thumb_write(struct hand_ctx *c, const struct thumb_q *t)
{
    thumb_cmc(c, t->q, &c->angles[3 * c->bone[FINGER_THUMB][0]]);
    for (int j = 1; j < 3; j++) {
        int b = c->bone[FINGER_THUMB][j];
        float min, max;
        vec3 axis;
        mat4 m;

        rom_thumb_hinge(c->s, b, axis, &min, &max);
        glm_rotate_make(m, glm_clamp(t->q[3] * max, min, max), axis);
        skel_euler_decompose(c->s->bones[b].order, m, &c->angles[3 * b]);
        rom_clamp(c->s, b, &c->angles[3 * b]);
    }
}

/* The thumb's two IK points, in the hand's frame: its tip and its IP
 * joint (the distal phalanx's start). */
struct thumb_points {
    vec3 p[2];
};

/* Where those points should go, and how much each counts (0: free). */
struct thumb_goal {
    vec3 p[2];
    float weight[2];
};

static void thumb_points_at(struct hand_ctx *c, const struct thumb_q *t, struct thumb_points *pts)
{
    thumb_write(c, t);
    fingertip(c, FINGER_THUMB, pts->p[0]);
    segment_point(c, FINGER_THUMB, 2, 0.0f, pts->p[1]);
}

/* Keeps the IK variables inside the CMC's range and f's. */
static void thumb_clamp(const struct hand_ctx *c, struct thumb_q *t)
{
    vec3 cmc;

    thumb_cmc(c, t->q, cmc);
    rom_clamp(c->s, c->bone[FINGER_THUMB][0], cmc);
    thumb_cmc(c, cmc, t->q);
    t->q[3] = glm_clamp(t->q[3], FLEX_MIN, FLEX_MAX);
}

/* The weighted error of each point. */
static void thumb_error(const struct thumb_goal *g, const struct thumb_points *pts,
                        struct thumb_points *err)
{
    for (int i = 0; i < 2; i++) {
        glm_vec3_sub((float *)g->p[i], (float *)pts->p[i], err->p[i]);
        glm_vec3_scale(err->p[i], g->weight[i], err->p[i]);
    }
}

/* The Jacobian of the weighted points (their motion per unit of each
 * variable) by forward differences about `at`, the points of t. */
static void thumb_jacobian(struct hand_ctx *c, const struct thumb_q *t, const struct thumb_goal *g,
                           const struct thumb_points *at, struct thumb_points jac[THUMB_Q])
{
    for (int k = 0; k < THUMB_Q; k++) {
        struct thumb_q d = *t;
        struct thumb_points moved;

        memset(&jac[k], 0, sizeof(jac[k]));
        if (k == 3 && !t->free_flex)
            continue;
        d.q[k] += IK_DELTA;
        thumb_points_at(c, &d, &moved);
        for (int i = 0; i < 2; i++) {
            glm_vec3_sub(moved.p[i], (float *)at->p[i], jac[k].p[i]);
            glm_vec3_scale(jac[k].p[i], g->weight[i] / IK_DELTA, jac[k].p[i]);
        }
    }
}

static float points_dot(const struct thumb_points *a, const struct thumb_points *b)
{
    return glm_vec3_dot((float *)a->p[0], (float *)b->p[0]) +
           glm_vec3_dot((float *)a->p[1], (float *)b->p[1]);
}

/* One damped least-squares step: dq = (J^T J + damping^2 I)^-1 J^T err. */
static void dls_step(const struct thumb_points jac[THUMB_Q], const struct thumb_points *err,
                     float dq[THUMB_Q])
{
    mat4 a, inv;
    vec4 b, x;

    for (int col = 0; col < THUMB_Q; col++) {
        for (int row = 0; row < THUMB_Q; row++)
            a[col][row] = points_dot(&jac[row], &jac[col]);
        a[col][col] += IK_DAMPING * IK_DAMPING;
        b[col] = points_dot(&jac[col], err);
    }
    glm_mat4_inv(a, inv);
    glm_mat4_mulv(inv, b, x);
    for (int k = 0; k < THUMB_Q; k++)
        dq[k] = glm_clamp(x[k], -IK_MAX_STEP, IK_MAX_STEP);
}

/* Moves the thumb towards goal g (hand frame) from the seed in *t, writes
 * the result and returns the distance left between its tip and the tip's
 * goal (metres). */
static float thumb_solve(struct hand_ctx *c, struct thumb_q *t, const struct thumb_goal *g)
{
    struct thumb_points pts, err, jac[THUMB_Q];

    for (int i = 0; i < IK_ITERATIONS; i++) {
        float dq[THUMB_Q];

        thumb_points_at(c, t, &pts);
        thumb_error(g, &pts, &err);
        thumb_jacobian(c, t, g, &pts, jac);
        dls_step(jac, &err, dq);
        for (int k = 0; k < THUMB_Q; k++)
            t->q[k] += dq[k];
        thumb_clamp(c, t);
    }
    thumb_points_at(c, t, &pts);
    return glm_vec3_distance(pts.p[0], (float *)g->p[0]);
}

/* The seed of each thumb position: CMC (x, y, z) for the left hand,
 * degrees, its flexion f, and whether f is solved (0: the thumb stays
 * straight). */
static const struct thumb_seed {
    float cmc[3];
    float flex;
    int free_flex;
} seeds[THUMB_N] = {
    [THUMB_SIDE] = {{0, 25, 0}, 0.0f, 0},
    [THUMB_OUT] = {{0, -20, 0}, 0.0f, 0},
    [THUMB_ACROSS] = {{30, 30, -30}, 0.5f, 1},
    [THUMB_HOLDS] = {{30, 20, -30}, 0.5f, 1},
    [THUMB_TOUCH_INDEX] = {{25, 10, -25}, 0.3f, 1},
    [THUMB_TOUCH_MIDDLE] = {{30, 10, -30}, 0.3f, 1},
    [THUMB_TOUCH_RING] = {{35, 15, -35}, 0.4f, 1},
    [THUMB_TOUCH_LITTLE] = {{40, 20, -40}, 0.5f, 1},
    [THUMB_OPPOSED] = {{25, 0, -25}, 0.25f, 1},
};

static void thumb_seed(int position, struct thumb_q *t)
{
    const struct thumb_seed *sd = &seeds[position];

    for (int k = 0; k < 3; k++)
        t->q[k] = glm_rad(sd->cmc[k]);
    t->q[3] = sd->flex;
    t->free_flex = sd->free_flex;
}

/* Where the thumb starts (its CMC), in the hand's frame. */
static void thumb_base(const struct hand_ctx *c, vec3 out)
{
    glm_vec3_copy((float *)c->s->bones[c->bone[FINGER_THUMB][0]].offset, out);
}

/* The straight thumb's reach: the sum of its bones' lengths. */
static float thumb_reach(const struct hand_ctx *c)
{
    float len = 0.0f;

    for (int j = 0; j < 3; j++)
        len += glm_vec3_norm((float *)c->s->bones[c->bone[FINGER_THUMB][j]].tail);
    return len;
}

/* A straight thumb's target: its full reach from the base towards p. */
static void straight_towards(const struct hand_ctx *c, const vec3 p, vec3 out)
{
    vec3 base, dir;

    thumb_base(c, base);
    glm_vec3_sub((float *)p, base, dir);
    glm_vec3_normalize(dir);
    glm_vec3_copy(base, out);
    glm_vec3_muladds(dir, thumb_reach(c), out);
}

/* THUMB_SIDE: straight along the radial side of the index, passing its
 * knuckle (the thumb's base lies under the index metacarpal, so a line
 * aimed further out would cut through the finger). */
static void target_side(const struct hand_ctx *c, vec3 out)
{
    vec3 p, radial = {0, 0, CONTACT};

    segment_point(c, FINGER_INDEX, 0, 0.0f, p);
    glm_vec3_add(p, radial, p);
    straight_towards(c, p, out);
}

/* THUMB_OUT: straight, OUT_ANGLE from the finger axis in the palm's plane. */
static void target_out(const struct hand_ctx *c, vec3 out)
{
    float a = glm_rad(OUT_ANGLE), tilt = glm_rad(OUT_TILT);
    vec3 base, dir = {c->side * cosf(a), -sinf(tilt), sinf(a)};

    thumb_base(c, base);
    glm_vec3_normalize(dir);
    glm_vec3_copy(base, out);
    glm_vec3_muladds(dir, thumb_reach(c), out);
}

/* A point on the palm-facing surface of segment j of finger f (`along` its
 * length), where the thumb's axis lies when the thumb rests on it. */
static void segment_contact(const struct hand_ctx *c, int f, int j, float along, vec3 out)
{
    vec3 n;

    segment_point(c, f, j, along, out);
    segment_palmward(c, f, j, n);
    glm_vec3_muladds(n, CONTACT, out);
}

/* Where the thumb's IP joint goes when the thumb wraps round finger f's
 * fold: outside the far end of its middle phalanx (the DIP, which lies back
 * towards the wrist and within the thumb's reach), towards the radial side,
 * so that the thumb comes round the fold rather than through it. */
static void wrap_waypoint(const struct hand_ctx *c, int f, vec3 out)
{
    vec3 n, radial = {0, 0, 1};

    segment_point(c, f, 1, 1.0f, out);
    segment_palmward(c, f, 1, n);
    glm_vec3_add(n, radial, n);
    glm_vec3_normalize(n);
    glm_vec3_muladds(n, CONTACT, out);
}

static int is_folded(const struct handshape *shape, int f)
{
    return shape->flex[f][0] + shape->flex[f][1] >= FOLDED_FLEX;
}

/* THUMB_ACROSS: over the middle phalanges of the index and middle when
 * they are folded; in front of the palm at the middle and ring knuckles
 * when the fingers stand (four: the thumb laid across the palm, not along
 * the straight index, whose middle phalanx is out of its reach). */
static void goal_across(const struct hand_ctx *c, const struct handshape *shape, struct thumb_goal *g)
{
    vec3 p;

    if (!is_folded(shape, FINGER_INDEX)) {
        segment_contact(c, FINGER_MIDDLE, 0, 0.0f, g->p[0]);
        segment_contact(c, FINGER_RING, 0, 0.0f, p);
        glm_vec3_center(g->p[0], p, g->p[0]);
        return;
    }
    segment_contact(c, FINGER_INDEX, 1, 0.5f, g->p[0]);
    segment_contact(c, FINGER_MIDDLE, 1, 0.5f, p);
    glm_vec3_center(g->p[0], p, g->p[0]);
    wrap_waypoint(c, FINGER_INDEX, g->p[1]);
    g->weight[1] = WRAP_WEIGHT;
}

/* Whether THUMB_HOLDS holds finger f: the folded ones, or the middle and
 * ring when none is folded. */
static int is_held(const struct handshape *shape, int any_folded, int f)
{
    return any_folded ? is_folded(shape, f) : (f == FINGER_MIDDLE || f == FINGER_RING);
}

/* THUMB_HOLDS: over the middle phalanges, near their ends, of the first
 * HOLDS_MAX held fingers from the radial side (the thumb cannot reach
 * further round), on the outside of the fold, wrapping round the first. */
static void goal_holds(const struct hand_ctx *c, const struct handshape *shape,
                       struct thumb_goal *g)
{
    int n = 0, any = 0;

    for (int f = FINGER_INDEX; f < FINGER_N; f++)
        any |= is_folded(shape, f);
    glm_vec3_zero(g->p[0]);
    for (int f = FINGER_INDEX; f < FINGER_N && n < HOLDS_MAX; f++) {
        vec3 p;

        if (!is_held(shape, any, f))
            continue;
        if (n == 0)
            wrap_waypoint(c, f, g->p[1]);
        segment_contact(c, f, 1, 0.9f, p);
        glm_vec3_add(g->p[0], p, g->p[0]);
        n++;
    }
    glm_vec3_scale(g->p[0], 1.0f / (float)n, g->p[0]);
    g->weight[1] = WRAP_WEIGHT;
}

/* THUMB_TOUCH_x: the thumb's tip against the pad of finger f's tip. */
static void target_touch(const struct hand_ctx *c, int f, vec3 out)
{
    vec3 pad, palm = {0, -1, 0};

    fingertip(c, f, out);
    segment_axis(c, f, 2, palm, pad);
    glm_vec3_muladds(pad, TOUCH_GAP, out);
}

/* THUMB_OPPOSED: facing the index tip across a gap of OPPOSED_GAP, on the
 * line from that tip to the thumb's base. */
static void target_opposed(const struct hand_ctx *c, vec3 out)
{
    vec3 base, dir;

    fingertip(c, FINGER_INDEX, out);
    thumb_base(c, base);
    glm_vec3_sub(base, out, dir);
    glm_vec3_normalize(dir);
    glm_vec3_muladds(dir, OPPOSED_GAP, out);
}

static int touched_finger(int position)
{
    return FINGER_INDEX + position - THUMB_TOUCH_INDEX;
}

static int is_touch(int position)
{
    return position >= THUMB_TOUCH_INDEX && position <= THUMB_TOUCH_LITTLE;
}

/* The thumb's goal for thumb position `position`, from the fingers as
 * posed: its tip's target, and for the wrapping positions its IP's. */
static void thumb_goal(const struct hand_ctx *c, const struct handshape *shape, int position,
                       struct thumb_goal *g)
{
    memset(g, 0, sizeof(*g));
    g->weight[0] = 1.0f;
    if (position == THUMB_OUT)
        target_out(c, g->p[0]);
    else if (position == THUMB_ACROSS)
        goal_across(c, shape, g);
    else if (position == THUMB_HOLDS)
        goal_holds(c, shape, g);
    else if (position == THUMB_OPPOSED)
        target_opposed(c, g->p[0]);
    else if (is_touch(position))
        target_touch(c, touched_finger(position), g->p[0]);
    else
        target_side(c, g->p[0]);
}

/* Places the thumb for shape->thumb (THUMB_SIDE when unknown); returns the
 * distance left. */
static float thumb_place(struct hand_ctx *c, const struct handshape *shape)
{
    int position = shape->thumb >= 0 && shape->thumb < THUMB_N ? shape->thumb : THUMB_SIDE;
    struct thumb_goal goal;
    struct thumb_q t;

    thumb_seed(position, &t);
    thumb_write(c, &t);
    thumb_goal(c, shape, position, &goal);
    return thumb_solve(c, &t, &goal);
}

/* THUMB_TOUCH_x: when the thumb cannot reach finger f in its state, the
 * finger rounds towards touch_flex in steps until they meet. */
static void touch_reach(struct hand_ctx *c, const struct handshape *shape)
{
    int f = touched_finger(shape->thumb);
    float flex[3], miss = thumb_place(c, shape);
    const float *to = shape->flex[f][0] >= LEVEL_MCP && shape->flex[f][1] == 0.0f ? touch_flex_level : touch_flex;

    for (int i = 1; i <= TOUCH_STEPS && miss > TOUCH_TOLERANCE; i++) {
        flex_blend(shape->flex[f], to, (float)i / TOUCH_STEPS, flex);
        finger_write(c, f, flex, shape->spread[f]);
        miss = thumb_place(c, shape);
    }
}

/* ---- pads: fingertips gathered at the thumb's tip --------------------- */

/* How far finger f's tip is from the thumb's tip, ignoring the radial
 * (across-the-hand) offset, so the tips line up side by side. */
static float pads_miss(const struct hand_ctx *c, int f)
{
    vec3 tip, thumb, d;

    fingertip(c, f, tip);
    fingertip(c, FINGER_THUMB, thumb);
    glm_vec3_sub(tip, thumb, d);
    d[2] = 0.0f;
    return glm_vec3_norm(d);
}

/* Scales finger f's flexion so its tip meets the thumb's (a fixed scan). */
static void pads_finger(struct hand_ctx *c, const struct handshape *shape, int f)
{
    float flex[3], best = 0.0f, best_miss = INFINITY;

    for (int i = 0; i < PADS_SAMPLES; i++) {
        float k = PADS_SCALE_MIN + (PADS_SCALE_MAX - PADS_SCALE_MIN) * (float)i / (PADS_SAMPLES - 1);
        float miss;

        flex_scale(shape->flex[f], k, flex);
        finger_write(c, f, flex, shape->spread[f]);
        miss = pads_miss(c, f);
        if (miss < best_miss) {
            best_miss = miss;
            best = k;
        }
    }
    flex_scale(shape->flex[f], best, flex);
    finger_write(c, f, flex, shape->spread[f]);
}

/* MUTUAL_PADS: the thumb meets the index and middle tips, the fingers
 * round to its tip, and the thumb settles on them again. */
static void pads_gather(struct hand_ctx *c, const struct handshape *shape)
{
    struct handshape meet = *shape;

    for (int pass = 0; pass < 2; pass++) {
        meet.thumb = pass ? THUMB_TOUCH_MIDDLE : THUMB_TOUCH_INDEX;
        thumb_place(c, &meet);
        for (int f = FINGER_INDEX; f < FINGER_N; f++)
            pads_finger(c, shape, f);
    }
    thumb_place(c, &meet);
}

int hand_pose(const struct skel *s, int side, const struct handshape *shape, float *angles)
{
    struct hand_ctx c;
    int rc = find_bones(s, side, &c);

    if (rc < 0)
        return rc;
    c.angles = angles;
    for (int f = FINGER_INDEX; f < FINGER_N; f++)
        finger_write(&c, f, shape->flex[f], shape->spread[f]);
    if (shape->mutual == MUTUAL_PADS)
        pads_gather(&c, shape);
    else if (is_touch(shape->thumb))
        touch_reach(&c, shape);
    else
        thumb_place(&c, shape);
    return 0;
}

/* ---- orientation ------------------------------------------------------ */

/* The largest |cos| between palm and fingers that still fixes a rotation. */
#define PARALLEL_COS 0.95f

int hand_orientation(int side, const vec3 palm, const vec3 fingers, mat4 out)
{
    vec3 f, p, x, y, z;

    if (side != HAND_LEFT && side != HAND_RIGHT)
        return -EINVAL;
    glm_vec3_copy((float *)fingers, f);
    glm_vec3_copy((float *)palm, p);
    if (glm_vec3_norm(f) < 1e-6f || glm_vec3_norm(p) < 1e-6f)
        return -EINVAL;
    glm_vec3_normalize(f);
    glm_vec3_normalize(p);
    if (fabsf(glm_vec3_dot(f, p)) > PARALLEL_COS)
        return -EINVAL;
    /* Keep the fingers; make the palm normal perpendicular to them. */
    glm_vec3_muladds(f, -glm_vec3_dot(p, f), p);
    glm_vec3_normalize(p);
    /* Local X runs along the fingers on the left hand, against them on the
     * right; local -Y is the palm's normal. */
    glm_vec3_scale(f, side == HAND_LEFT ? 1.0f : -1.0f, x);
    glm_vec3_negate_to(p, y);
    glm_vec3_cross(x, y, z);
    glm_mat4_identity(out);
    glm_vec3_copy(x, out[0]);
    glm_vec3_copy(y, out[1]);
    glm_vec3_copy(z, out[2]);
    return 0;
}

