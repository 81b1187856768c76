/* rom: joint ranges of reference/anatomy.md on the skeleton's Euler axes.
 *
 * Axes of the rest pose (skeleton.c): the left arm lies along +X, palm down
 * (-Y), thumb forward (+Z). For a left-side bone a negative z turns +X
 * towards -Y (finger and wrist flexion, lowering the arm), a negative y turns
 * +X towards +Z (radial abduction of a finger, radial deviation of the
 * wrist, flexion of the shoulder, bending the elbow). The tables below are
 * written for the left side; the right side negates y and z.
 *
 * Shoulder (upperArm, order ZXY, so z elevates in the coronal plane first,
 * x twists about the arm, y swings it): z -95..130 (arm hanging is -90, the
 * abduction of 180 reaches +90), x -90..70 (external 90 / internal 70
 * rotation), y -135..60 (135 forward across the body, 60 back), which
 * contain every posture of the signing space. z goes 40 past the vertical
 * because a raised arm turned out (the hand on or over the head, the elbow
 * out and up) sits near this order's gimbal lock at x = -90, where z and y
 * share one elevation: the arm up and a little back (y > 0, the extension
 * and horizontal abduction of a hand over the head) decomposes as z past
 * 90 with y back, and a box stopping at 90 would forbid it.
 *
 * Thumb: ThumbMetacarpal is the CMC saddle joint. z (negative) carries its
 * palmar abduction, 45, with 15 of extension; y its motion in the palm's
 * plane: the rest thumb already lies about 40 degrees out from the hand's
 * axis, the index metacarpal splays about 10 degrees radially, so +40
 * brings the thumb alongside the index and -35 gives the 60 of radial
 * abduction measured from the index metacarpal; x turns its forward part
 * towards the palm, the metacarpal's pronation in opposition, 0..45 (15
 * back). The MCP (ThumbProximal, -10..55) and IP (ThumbDistal, -15..80) are
 * hinges about an axis perpendicular to the bone whose flexion turns the
 * thumb towards its pad, which faces the palm's side and the fingers; their
 * Euler ranges are the box of that hinge. */
#include "engine/rom.h"

#include <errno.h>
#include <math.h>
#include <string.h>

/* One bone's range in degrees for the left side (or a central bone). */
struct rom_def {
    const char *name;
    float min[3];
    float max[3];
};

static const struct rom_def central[] = {
    {"spine", {-15, -15, -10}, {20, 15, 10}},
    {"chest", {-10, -10, -8}, {12, 10, 8}},
    {"upperChest", {-8, -10, -6}, {10, 10, 6}},
    {"neck", {-40, -50, -40}, {40, 50, 40}},
    {"head", {-40, -70, -40}, {45, 70, 40}},
    {"jaw", {-2, -5, -5}, {25, 5, 5}},
};

/* Left-side names without the "left" prefix. */
static const struct rom_def sided[] = {
    {"Eye", {-25, -35, -1}, {25, 35, 1}},
    {"Shoulder", {-10, -25, -10}, {10, 15, 25}},
    {"UpperArm", {-90, -135, -95}, {70, 60, 130}},
    {"LowerArm", {-80, -150, -2}, {80, 0, 2}},
    {"Hand", {-5, -20, -80}, {5, 35, 70}},
    {"ThumbMetacarpal", {-15, -35, -45}, {45, 40, 15}},
    {"IndexProximal", {-10, -20, -90}, {10, 20, 45}},
    {"IndexIntermediate", {-5, -5, -105}, {5, 5, 0}},
    {"IndexDistal", {-5, -5, -80}, {5, 5, 0}},
    {"MiddleProximal", {-10, -10, -90}, {10, 10, 45}},
    {"MiddleIntermediate", {-5, -5, -105}, {5, 5, 0}},
    {"MiddleDistal", {-5, -5, -80}, {5, 5, 0}},
    {"RingProximal", {-10, -10, -90}, {10, 10, 45}},
    {"RingIntermediate", {-5, -5, -105}, {5, 5, 0}},
    {"RingDistal", {-5, -5, -80}, {5, 5, 0}},
    {"LittleProximal", {-10, -20, -90}, {10, 20, 45}},
    {"LittleIntermediate", {-5, -5, -105}, {5, 5, 0}},
    {"LittleDistal", {-5, -5, -80}, {5, 5, 0}},
};

/* The thumb's hinges: flexion range in degrees (negative = hyperextension). */
static const struct hinge_def {
    const char *name;
    float min, max;
} hinges[] = {{"ThumbProximal", -10, 55}, {"ThumbDistal", -15, 80}};

/* How far the thumb's pad turns from facing the palm's side (-Y) towards the
 * fingers, degrees: the hinge curls the thumb down and across the palm. */
#define THUMB_PAD_TURN 40.0f
/* Samples of a hinge's range when boxing its Euler angles, and the box's
 * margin (degrees) for the curvature between samples. */
#define HINGE_SAMPLES 16
#define HINGE_MARGIN 1.0f

#define N(a) ((int)(sizeof(a) / sizeof((a)[0])))

/* The side of a bone name: +1 for "left...", -1 for "right...", 0 for a
 * central bone; *base gets the name without the prefix. */
static float name_side(const char *name, const char **base)
{
    if (strncmp(name, "left", 4) == 0) {
        *base = name + 4;
        return 1.0f;
    }
    if (strncmp(name, "right", 5) == 0) {
        *base = name + 5;
        return -1.0f;
    }
    *base = name;
    return 0.0f;
}

static const struct rom_def *find_def(const struct rom_def *defs, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (strcmp(defs[i].name, name) == 0)
            return &defs[i];
    return NULL;
}

static const struct hinge_def *find_hinge(const struct skel *s, int b, float *side)
{
    const char *base;

    *side = name_side(s->bones[b].name, &base);
    if (*side == 0.0f)
        return NULL;
    for (int i = 0; i < N(hinges); i++)
        if (strcmp(hinges[i].name, base) == 0)
            return &hinges[i];
    return NULL;
}

/* The hinge axis of a thumb phalanx of side `side` (+1 left, -1 right): the
 * bone's direction crossed with its pad's direction, so a positive turn
 * moves the bone towards the pad. */
static void hinge_axis(const struct skel_bone *bone, float side, vec3 axis)
{
    vec3 dir, across, pad, up = {0, 1, 0};
    float turn = glm_rad(THUMB_PAD_TURN);

    glm_vec3_normalize_to((float *)bone->tail, dir);
    /* Up x dir points from the thumb towards the fingers on the left hand. */
    glm_vec3_cross(up, dir, across);
    glm_vec3_scale(across, side, across);
    glm_vec3_normalize(across);
    glm_vec3_scale(up, -cosf(turn), pad);
    glm_vec3_muladds(across, sinf(turn), pad);
    glm_vec3_cross(dir, pad, axis);
    glm_vec3_normalize(axis);
}

int rom_thumb_hinge(const struct skel *s, int b, vec3 axis, float *min, float *max)
{
    const struct hinge_def *h;
    float side;

    if (b < 0 || b >= s->n)
        return -EINVAL;
    h = find_hinge(s, b, &side);
    if (!h)
        return -EINVAL;
    hinge_axis(&s->bones[b], side, axis);
    *min = glm_rad(h->min);
    *max = glm_rad(h->max);
    return 0;
}

/* The Euler box (bone b's order) of the rotations of its hinge. */
static void hinge_box(const struct skel *s, int b, vec3 min, vec3 max)
{
    vec3 axis, e;
    float lo, hi, margin = glm_rad(HINGE_MARGIN);
    mat4 m;

    rom_thumb_hinge(s, b, axis, &lo, &hi);
    glm_vec3_fill(min, GLM_PIf);
    glm_vec3_fill(max, -GLM_PIf);
    for (int i = 0; i <= HINGE_SAMPLES; i++) {
        glm_rotate_make(m, lo + (hi - lo) * (float)i / HINGE_SAMPLES, axis);
        skel_euler_decompose(s->bones[b].order, m, e);
        glm_vec3_minv(min, e, min);
        glm_vec3_maxv(max, e, max);
    }
    glm_vec3_subs(min, margin, min);
    glm_vec3_adds(max, margin, max);
}

/* A table range in radians, mirrored for the right side: y and z change
 * sign, so their bounds swap. */
static void def_range(const struct rom_def *d, float side, vec3 min, vec3 max)
{
    for (int a = 0; a < 3; a++) {
        int mirror = side < 0 && a > 0;

        min[a] = glm_rad(mirror ? -d->max[a] : d->min[a]);
        max[a] = glm_rad(mirror ? -d->min[a] : d->max[a]);
    }
}

void rom_range(const struct skel *s, int b, vec3 min, vec3 max)
{
    const struct rom_def *d;
    const char *base;
    float side, hinge_side;

    glm_vec3_fill(min, -GLM_PIf);
    glm_vec3_fill(max, GLM_PIf);
    if (b < 0 || b >= s->n)
        return;
    if (find_hinge(s, b, &hinge_side)) {
        hinge_box(s, b, min, max);
        return;
    }
    side = name_side(s->bones[b].name, &base);
    d = side != 0.0f ? find_def(sided, N(sided), base) : find_def(central, N(central), base);
    if (d)
        def_range(d, side, min, max);
}

void rom_clamp(const struct skel *s, int b, float *xyz)
{
    vec3 min, max;

    rom_range(s, b, min, max);
    for (int a = 0; a < 3; a++)
        xyz[a] = glm_clamp(xyz[a], min[a], max[a]);
}

int rom_check(const struct skel *s, const float *angles, float slack, int *bone, int *axis)
{
    for (int b = 0; b < s->n; b++) {
        vec3 min, max;

        rom_range(s, b, min, max);
        for (int a = 0; a < 3; a++) {
            float v = angles[3 * b + a];

            /* A NaN fails both comparisons, so test for the inside. */
            if (v >= min[a] - slack && v <= max[a] + slack)
                continue;
            if (bone)
                *bone = b;
            if (axis)
                *axis = a;
            return -ERANGE;
        }
    }
    return 0;
}
