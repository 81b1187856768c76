/* Unit tests of hand (handshapes, the thumb's IK, orientation) and rom
 * (joint ranges): every shape stays inside the ranges, the hands are mirror
 * images, fingertips land where the states say, the thumb touches what it
 * should, fingers do not pass through each other, and the hand's rotation
 * puts the palm and fingers where they were asked to be. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <math.h>
#include <string.h>

#include "engine/hand.h"
#include "engine/rom.h"

#define SLACK 1e-4f
#define MIRROR_EPS 1e-4f
/* Capsule radii of the check (metres), close to the default avatar's
 * (avatar.c: fingers 7..9 mm, tapering to 6..7 mm at the tips; thumb 9.5
 * to 15 mm, its metacarpal inside the palm's mass), and the overlap allowed
 * where the shape means a contact, and elsewhere (rounding). */
#define FINGER_R 0.008f
#define TIP_R 0.007f
#define THUMB_R 0.009f
#define CONTACT_OVERLAP 0.003f
#define FREE_OVERLAP 0.0005f

static struct skel skel;

static const char *const segs[FINGER_N][3] = {
    {"ThumbMetacarpal", "ThumbProximal", "ThumbDistal"},
    {"IndexProximal", "IndexIntermediate", "IndexDistal"},
    {"MiddleProximal", "MiddleIntermediate", "MiddleDistal"},
    {"RingProximal", "RingIntermediate", "RingDistal"},
    {"LittleProximal", "LittleIntermediate", "LittleDistal"},
};

/* World positions of a posed hand: each segment's start and end. */
struct hand_geo {
    vec3 start[FINGER_N][3];
    vec3 end[FINGER_N][3];
    vec3 hand; /* the hand bone's start */
};

static int setup(void **state)
{
    (void)state;
    return skel_default(&skel);
}

static int bone(int side, const char *name)
{
    char full[SKEL_NAME_MAX];

    snprintf(full, sizeof(full), "%s%s", side == HAND_LEFT ? "left" : "right", name);
    return skel_find(&skel, full);
}

/* Poses one hand of the rest skeleton; angles gets s->n triples. */
static void pose(const int st[FINGER_N], int mutual, int thumb, int side, float *angles)
{
    struct handshape shape;

    memset(angles, 0, sizeof(float) * 3 * (size_t)skel.n);
    handshape_make(st, mutual, thumb, &shape);
    assert_int_equal(hand_pose(&skel, side, &shape, angles), 0);
}

static void geometry(const float *angles, int side, struct hand_geo *g)
{
    mat4 global[SKEL_MAX_BONES];

    assert_int_equal(skel_fk(&skel, angles, global), 0);
    skel_bone_start(global, bone(side, "Hand"), g->hand);
    for (int f = 0; f < FINGER_N; f++) {
        for (int j = 0; j < 3; j++) {
            int b = bone(side, segs[f][j]);

            assert_true(b >= 0);
            skel_bone_start(global, b, g->start[f][j]);
            skel_bone_end(&skel, global, b, g->end[f][j]);
        }
    }
}

static void posed_geometry(const int st[FINGER_N], int mutual, int thumb, int side,
                           struct hand_geo *g)
{
    float angles[3 * SKEL_MAX_BONES];

    pose(st, mutual, thumb, side, angles);
    geometry(angles, side, g);
}

static void all_states(int st[FINGER_N], int state)
{
    for (int f = 0; f < FINGER_N; f++)
        st[f] = state;
}

/* Handshapes of the fingerspelling alphabet and a few more, for the
 * whole-hand checks. */
static const struct letter {
    const char *name;
    int st[FINGER_N];
    int mutual, thumb;
} letters[] = {
    {"fist", {0, FSTATE_PRESSED, FSTATE_PRESSED, FSTATE_PRESSED, FSTATE_PRESSED}, MUTUAL_TOGETHER,
     THUMB_ACROSS},
    {"A", {0, FSTATE_PRESSED, FSTATE_PRESSED, FSTATE_PRESSED, FSTATE_PRESSED}, MUTUAL_TOGETHER,
     THUMB_SIDE},
    {"V flat", {0, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_STRAIGHT},
     MUTUAL_TOGETHER, THUMB_SIDE},
    {"five", {0, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_STRAIGHT},
     MUTUAL_SPREAD, THUMB_OUT},
    {"G index", {0, FSTATE_STRAIGHT, FSTATE_PRESSED, FSTATE_PRESSED, FSTATE_PRESSED},
     MUTUAL_TOGETHER, THUMB_OUT},
    {"Z index", {0, FSTATE_STRAIGHT, FSTATE_PRESSED, FSTATE_PRESSED, FSTATE_PRESSED},
     MUTUAL_TOGETHER, THUMB_HOLDS},
    {"D two", {0, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_PRESSED, FSTATE_PRESSED},
     MUTUAL_TOGETHER, THUMB_HOLDS},
    {"K V", {0, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_PRESSED, FSTATE_PRESSED}, MUTUAL_SPREAD,
     THUMB_HOLDS},
    {"E pads", {0, FSTATE_HALF_BENT, FSTATE_HALF_BENT, FSTATE_HALF_BENT, FSTATE_HALF_BENT},
     MUTUAL_PADS, THUMB_OPPOSED},
    {"I", {0, FSTATE_PRESSED, FSTATE_PRESSED, FSTATE_STRAIGHT, FSTATE_STRAIGHT}, MUTUAL_TOGETHER,
     THUMB_HOLDS},
    {"M", {0, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_PRESSED}, MUTUAL_SPREAD,
     THUMB_HOLDS},
    {"N", {0, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_BENT, FSTATE_STRAIGHT}, MUTUAL_TOGETHER,
     THUMB_TOUCH_RING},
    {"O", {0, FSTATE_HALF_BENT, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_STRAIGHT},
     MUTUAL_SPREAD, THUMB_TOUCH_INDEX},
    {"R", {0, FSTATE_STRAIGHT, FSTATE_BENT, FSTATE_STRAIGHT, FSTATE_STRAIGHT}, MUTUAL_TOGETHER,
     THUMB_TOUCH_MIDDLE},
    {"S C", {0, FSTATE_HALF_BENT, FSTATE_HALF_BENT, FSTATE_HALF_BENT, FSTATE_HALF_BENT},
     MUTUAL_TOGETHER, THUMB_OPPOSED},
    {"U Y", {0, FSTATE_PRESSED, FSTATE_PRESSED, FSTATE_PRESSED, FSTATE_STRAIGHT},
     MUTUAL_TOGETHER, THUMB_OUT},
    {"F", {0, FSTATE_STRAIGHT_HORIZONTAL, FSTATE_STRAIGHT_HORIZONTAL, FSTATE_STRAIGHT_HORIZONTAL,
           FSTATE_STRAIGHT_HORIZONTAL},
     MUTUAL_TOGETHER, THUMB_SIDE},
    {"Kh hook", {0, FSTATE_BENT, FSTATE_PRESSED, FSTATE_PRESSED, FSTATE_PRESSED}, MUTUAL_TOGETHER,
     THUMB_HOLDS},
    {"Ch pinch", {0, FSTATE_HALF_BENT, FSTATE_PRESSED, FSTATE_PRESSED, FSTATE_PRESSED},
     MUTUAL_TOGETHER, THUMB_TOUCH_INDEX},
    {"Sh", {0, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_PRESSED},
     MUTUAL_TOGETHER, THUMB_HOLDS},
    {"Yu", {0, FSTATE_HALF_BENT, FSTATE_HALF_BENT, FSTATE_HALF_BENT, FSTATE_STRAIGHT},
     MUTUAL_PADS, THUMB_OPPOSED},
    {"Ya", {0, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_PRESSED, FSTATE_PRESSED}, MUTUAL_STACKED,
     THUMB_HOLDS},
};

#define N(a) ((int)(sizeof(a) / sizeof((a)[0])))

/* ---- rom ---------------------------------------------------------------- */

static void assert_range_deg(int b, int axis, float min, float max)
{
    vec3 lo, hi;

    rom_range(&skel, b, lo, hi);
    assert_float_equal(glm_deg(lo[axis]), min, 1e-3f);
    assert_float_equal(glm_deg(hi[axis]), max, 1e-3f);
}

/* anatomy.md's ranges on the skeleton's axes, and their mirror images. */
static void test_rom_values(void **state)
{
    (void)state;
    assert_range_deg(bone(HAND_LEFT, "IndexProximal"), 2, -90, 45);
    assert_range_deg(bone(HAND_RIGHT, "IndexProximal"), 2, -45, 90);
    assert_range_deg(bone(HAND_LEFT, "IndexProximal"), 1, -20, 20);
    assert_range_deg(bone(HAND_LEFT, "MiddleProximal"), 1, -10, 10);
    assert_range_deg(bone(HAND_LEFT, "RingIntermediate"), 2, -105, 0);
    assert_range_deg(bone(HAND_RIGHT, "LittleDistal"), 2, 0, 80);
    assert_range_deg(bone(HAND_LEFT, "LowerArm"), 1, -150, 0);
    assert_range_deg(bone(HAND_RIGHT, "LowerArm"), 1, 0, 150);
    assert_range_deg(bone(HAND_RIGHT, "LowerArm"), 0, -80, 80);
    assert_range_deg(bone(HAND_LEFT, "Hand"), 2, -80, 70);
    assert_range_deg(bone(HAND_RIGHT, "Hand"), 1, -35, 20);
    assert_range_deg(skel_find(&skel, "hips"), 0, -180, 180);
    assert_range_deg(bone(HAND_LEFT, "UpperLeg"), 1, -180, 180);
    assert_range_deg(skel_find(&skel, "head"), 1, -70, 70);
}

/* Every right bone's range is its left twin's mirror: x as it is, y and z
 * negated (so their bounds swap). */
static void test_rom_mirror(void **state)
{
    (void)state;
    for (int b = 0; b < skel.n; b++) {
        const char *name = skel.bones[b].name;
        char twin[SKEL_NAME_MAX];
        vec3 lmin, lmax, rmin, rmax;

        if (strncmp(name, "left", 4) != 0)
            continue;
        snprintf(twin, sizeof(twin), "right%s", name + 4);
        rom_range(&skel, b, lmin, lmax);
        rom_range(&skel, skel_find(&skel, twin), rmin, rmax);
        assert_float_equal(rmin[0], lmin[0], 1e-5f);
        assert_float_equal(rmax[0], lmax[0], 1e-5f);
        for (int a = 1; a < 3; a++) {
            assert_float_equal(rmin[a], -lmax[a], 1e-5f);
            assert_float_equal(rmax[a], -lmin[a], 1e-5f);
        }
    }
}

static void test_rom_clamp(void **state)
{
    int b = bone(HAND_LEFT, "IndexProximal");
    float xyz[3] = {glm_rad(50), glm_rad(-3), glm_rad(-120)};
    float inside[3] = {0, glm_rad(5), glm_rad(-30)};

    (void)state;
    rom_clamp(&skel, b, xyz);
    assert_float_equal(glm_deg(xyz[0]), 10, 1e-3f);
    assert_float_equal(glm_deg(xyz[1]), -3, 1e-3f);
    assert_float_equal(glm_deg(xyz[2]), -90, 1e-3f);
    rom_clamp(&skel, b, inside);
    assert_float_equal(glm_deg(inside[1]), 5, 1e-4f);
    assert_float_equal(glm_deg(inside[2]), -30, 1e-4f);
}

static void test_rom_check(void **state)
{
    float angles[3 * SKEL_MAX_BONES] = {0};
    int b = -1, axis = -1, elbow = bone(HAND_RIGHT, "LowerArm");

    (void)state;
    assert_int_equal(rom_check(&skel, angles, 0, &b, &axis), 0);
    /* The right elbow bends with a positive y; a negative one is backwards. */
    angles[3 * elbow + 1] = glm_rad(-10);
    assert_int_equal(rom_check(&skel, angles, SLACK, &b, &axis), -ERANGE);
    assert_int_equal(b, elbow);
    assert_int_equal(axis, 1);
    assert_int_equal(rom_check(&skel, angles, glm_rad(11), &b, &axis), 0);
    angles[3 * elbow + 1] = NAN;
    assert_int_equal(rom_check(&skel, angles, SLACK, &b, &axis), -ERANGE);
}

/* The thumb's hinges: a unit axis across the bone whose positive turn
 * moves the bone's end towards the palm's side, mirrored between hands;
 * other bones have none. */
static void test_rom_thumb_hinge(void **state)
{
    vec3 axis[2], tail, moved;
    float min, max;
    mat4 m;

    (void)state;
    assert_int_equal(rom_thumb_hinge(&skel, bone(HAND_LEFT, "IndexDistal"), axis[0], &min, &max),
                     -EINVAL);
    assert_int_equal(
        rom_thumb_hinge(&skel, bone(HAND_LEFT, "ThumbMetacarpal"), axis[0], &min, &max), -EINVAL);
    for (int side = HAND_LEFT; side <= HAND_RIGHT; side++) {
        int b = bone(side, "ThumbDistal");

        assert_int_equal(rom_thumb_hinge(&skel, b, axis[side], &min, &max), 0);
        assert_float_equal(glm_deg(min), -15, 1e-3f);
        assert_float_equal(glm_deg(max), 80, 1e-3f);
        assert_float_equal(glm_vec3_norm(axis[side]), 1, 1e-5f);
        glm_vec3_copy(skel.bones[b].tail, tail);
        assert_float_equal(glm_vec3_dot(axis[side], tail), 0, 1e-6f);
        glm_rotate_make(m, glm_rad(30), axis[side]);
        glm_mat4_mulv3(m, tail, 0, moved);
        assert_true(moved[1] < tail[1] - 0.005f);
    }
    assert_float_equal(axis[HAND_RIGHT][0], axis[HAND_LEFT][0], 1e-5f);
    assert_float_equal(axis[HAND_RIGHT][1], -axis[HAND_LEFT][1], 1e-5f);
    assert_float_equal(axis[HAND_RIGHT][2], -axis[HAND_LEFT][2], 1e-5f);
}

/* ---- hand shapes --------------------------------------------------------- */

static void test_shape_make(void **state)
{
    int st[FINGER_N] = {0, FSTATE_STRAIGHT_HORIZONTAL, FSTATE_BENT, FSTATE_HALF_BENT, 99};
    struct handshape s;

    (void)state;
    handshape_make(st, MUTUAL_SPREAD, THUMB_OUT, &s);
    assert_int_equal(s.mutual, MUTUAL_SPREAD);
    assert_int_equal(s.thumb, THUMB_OUT);
    assert_float_equal(s.flex[FINGER_INDEX][0], 88, 1e-5f);
    assert_float_equal(s.flex[FINGER_INDEX][1], 0, 1e-5f);
    assert_float_equal(s.flex[FINGER_MIDDLE][1], 92, 1e-5f);
    assert_float_equal(s.flex[FINGER_RING][0], 40, 1e-5f);
    /* An unknown state folds the finger, and a folded finger does not spread. */
    assert_float_equal(s.flex[FINGER_LITTLE][1], 98, 1e-5f);
    assert_float_equal(s.spread[FINGER_LITTLE], 0, 1e-5f);
    assert_float_equal(s.spread[FINGER_INDEX], 15, 1e-5f);
    assert_float_equal(s.spread[FINGER_RING], 5, 1e-5f);
    handshape_make(st, MUTUAL_TOGETHER, THUMB_OUT, &s);
    for (int f = 0; f < FINGER_N; f++)
        assert_float_equal(s.spread[f], 0, 1e-5f);
}

/* Every finger state with every mutual position and thumb position, both
 * hands, and every letter's shape, stays inside rom. */
static void test_poses_inside_rom(void **state)
{
    float angles[3 * SKEL_MAX_BONES];
    int st[FINGER_N], b = -1, axis = -1;

    (void)state;
    for (int s = 0; s < FSTATE_N; s++)
        for (int m = 0; m < MUTUAL_N; m++)
            for (int t = 0; t < THUMB_N; t++)
                for (int side = HAND_LEFT; side <= HAND_RIGHT; side++) {
                    all_states(st, s);
                    pose(st, m, t, side, angles);
                    if (rom_check(&skel, angles, SLACK, &b, &axis) < 0)
                        fail_msg("state %d mutual %d thumb %d side %d: %s axis %d = %.1f deg", s,
                                 m, t, side, skel.bones[b].name, axis,
                                 glm_deg(angles[3 * b + axis]));
                }
    for (int i = 0; i < N(letters); i++)
        for (int side = HAND_LEFT; side <= HAND_RIGHT; side++) {
            pose(letters[i].st, letters[i].mutual, letters[i].thumb, side, angles);
            assert_int_equal(rom_check(&skel, angles, SLACK, &b, &axis), 0);
        }
}

/* Only the posed hand's 15 finger bones change. */
static void test_pose_touches_only_fingers(void **state)
{
    float angles[3 * SKEL_MAX_BONES];
    int st[FINGER_N];

    (void)state;
    all_states(st, FSTATE_PRESSED);
    for (int i = 0; i < 3 * skel.n; i++)
        angles[i] = 0.25f;
    {
        struct handshape shape;

        handshape_make(st, MUTUAL_TOGETHER, THUMB_ACROSS, &shape);
        assert_int_equal(hand_pose(&skel, HAND_LEFT, &shape, angles), 0);
    }
    for (int b = 0; b < skel.n; b++) {
        int finger = 0;

        for (int f = 0; f < FINGER_N; f++)
            for (int j = 0; j < 3; j++)
                finger |= b == bone(HAND_LEFT, segs[f][j]);
        if (finger)
            continue;
        for (int a = 0; a < 3; a++)
            assert_float_equal(angles[3 * b + a], 0.25f, 0);
    }
}

static void assert_mirrored(const struct hand_geo *l, const struct hand_geo *r)
{
    for (int f = 0; f < FINGER_N; f++)
        for (int j = 0; j < 3; j++) {
            assert_float_equal(l->end[f][j][0], -r->end[f][j][0], MIRROR_EPS);
            assert_float_equal(l->end[f][j][1], r->end[f][j][1], MIRROR_EPS);
            assert_float_equal(l->end[f][j][2], r->end[f][j][2], MIRROR_EPS);
        }
}

/* The two hands are mirror images in x, joint by joint. */
static void test_mirror(void **state)
{
    struct hand_geo l, r;
    int st[FINGER_N];

    (void)state;
    for (int s = 0; s < FSTATE_N; s++)
        for (int t = 0; t < THUMB_N; t++)
            for (int m = 0; m < MUTUAL_N; m++) {
                all_states(st, s);
                posed_geometry(st, m, t, HAND_LEFT, &l);
                posed_geometry(st, m, t, HAND_RIGHT, &r);
                assert_mirrored(&l, &r);
            }
    for (int i = 0; i < N(letters); i++) {
        posed_geometry(letters[i].st, letters[i].mutual, letters[i].thumb, HAND_LEFT, &l);
        posed_geometry(letters[i].st, letters[i].mutual, letters[i].thumb, HAND_RIGHT, &r);
        assert_mirrored(&l, &r);
    }
}

/* A point in the hand's frame at rest: along the fingers, the palm's
 * normal side (negative = palmward) and radial. */
static void hand_local(const struct hand_geo *g, int side, const vec3 p, vec3 out)
{
    glm_vec3_sub((float *)p, (float *)g->hand, out);
    out[0] *= side == HAND_LEFT ? 1.0f : -1.0f;
}

/* straight: the tip is far out along the axis, in the palm's plane;
 * pressed: the tip is back near the palm, within 3 cm of its plane;
 * straight_horizontal: the finger stands at about 90 degrees to the palm. */
static void test_fingertips(void **state)
{
    struct hand_geo g;
    int st[FINGER_N];

    (void)state;
    for (int side = HAND_LEFT; side <= HAND_RIGHT; side++) {
        for (int f = FINGER_INDEX; f < FINGER_N; f++) {
            vec3 tip, knuckle, dir;

            all_states(st, FSTATE_STRAIGHT);
            posed_geometry(st, MUTUAL_TOGETHER, THUMB_SIDE, side, &g);
            hand_local(&g, side, g.end[f][2], tip);
            hand_local(&g, side, g.start[f][0], knuckle);
            assert_true(tip[0] > knuckle[0] + 0.07f);
            assert_float_equal(tip[1], 0, 0.002f);

            all_states(st, FSTATE_PRESSED);
            posed_geometry(st, MUTUAL_TOGETHER, THUMB_ACROSS, side, &g);
            hand_local(&g, side, g.end[f][2], tip);
            assert_true(tip[0] < knuckle[0]);
            assert_true(tip[1] < 0 && tip[1] > -0.03f);

            all_states(st, FSTATE_STRAIGHT_HORIZONTAL);
            posed_geometry(st, MUTUAL_TOGETHER, THUMB_SIDE, side, &g);
            hand_local(&g, side, g.end[f][2], tip);
            glm_vec3_sub(tip, knuckle, dir);
            glm_vec3_normalize(dir);
            /* 88 degrees from the hand's axis, pointing palmward. */
            assert_float_equal(glm_deg(acosf(dir[0])), 88, 2);
            assert_true(dir[1] < -0.99f);
        }
    }
}

/* THUMB_TOUCH_x brings the thumb's tip within 1.5 cm of finger x's tip,
 * whatever that finger's state, on both hands. */
static void test_touch(void **state)
{
    static const int states[] = {FSTATE_STRAIGHT, FSTATE_HALF_BENT, FSTATE_BENT,
                                 FSTATE_STRAIGHT_HORIZONTAL};
    struct hand_geo g;

    (void)state;
    for (int t = THUMB_TOUCH_INDEX; t <= THUMB_TOUCH_LITTLE; t++) {
        int f = FINGER_INDEX + t - THUMB_TOUCH_INDEX;

        for (int i = 0; i < N(states); i++)
            for (int side = HAND_LEFT; side <= HAND_RIGHT; side++) {
                int st[FINGER_N] = {0, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_STRAIGHT,
                                    FSTATE_STRAIGHT};
                float d;

                st[f] = states[i];
                posed_geometry(st, MUTUAL_TOGETHER, t, side, &g);
                d = glm_vec3_distance(g.end[FINGER_THUMB][2], g.end[f][2]);
                if (d > 0.015f)
                    fail_msg("thumb %d state %d side %d: %.1f mm", t, states[i], side, d * 1e3f);
            }
    }
}

/* pads: the four tips gather in a row at the thumb's tip, which meets the
 * middle one; an open hand's tips are far from it. */
static void test_pads(void **state)
{
    int st[FINGER_N];
    struct hand_geo g;

    (void)state;
    all_states(st, FSTATE_HALF_BENT);
    posed_geometry(st, MUTUAL_PADS, THUMB_OPPOSED, HAND_RIGHT, &g);
    for (int f = FINGER_INDEX; f < FINGER_N; f++)
        assert_true(glm_vec3_distance(g.end[FINGER_THUMB][2], g.end[f][2]) < 0.045f);
    assert_true(glm_vec3_distance(g.end[FINGER_THUMB][2], g.end[FINGER_MIDDLE][2]) < 0.016f);
    posed_geometry(st, MUTUAL_TOGETHER, THUMB_OPPOSED, HAND_RIGHT, &g);
    assert_true(glm_vec3_distance(g.end[FINGER_THUMB][2], g.end[FINGER_MIDDLE][2]) > 0.03f);
}

/* The other thumb positions: where the inventory says the thumb goes. */
static void test_thumb_positions(void **state)
{
    int fist[FINGER_N] = {0, FSTATE_PRESSED, FSTATE_PRESSED, FSTATE_PRESSED, FSTATE_PRESSED};
    int open[FINGER_N] = {0, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_STRAIGHT, FSTATE_STRAIGHT};
    int c[FINGER_N] = {0, FSTATE_HALF_BENT, FSTATE_HALF_BENT, FSTATE_HALF_BENT, FSTATE_HALF_BENT};
    struct hand_geo g;
    vec3 tip, base, index, d;

    (void)state;
    for (int side = HAND_LEFT; side <= HAND_RIGHT; side++) {
        /* out: straight, 70..90 degrees from the fingers in the palm's plane. */
        posed_geometry(open, MUTUAL_TOGETHER, THUMB_OUT, side, &g);
        hand_local(&g, side, g.end[FINGER_THUMB][2], tip);
        hand_local(&g, side, g.start[FINGER_THUMB][0], base);
        glm_vec3_sub(tip, base, d);
        assert_true(glm_deg(atan2f(d[2], d[0])) > 68 && glm_deg(atan2f(d[2], d[0])) < 90);

        /* side: along the index, on its radial side, not across the palm. */
        posed_geometry(open, MUTUAL_TOGETHER, THUMB_SIDE, side, &g);
        hand_local(&g, side, g.end[FINGER_THUMB][2], tip);
        hand_local(&g, side, g.start[FINGER_INDEX][0], index);
        assert_true(tip[2] > index[2] + 0.01f && tip[2] < index[2] + 0.03f);
        assert_true(tip[0] > index[0]);

        /* across: the tip lies on the fist's front, between index and ring. */
        posed_geometry(fist, MUTUAL_TOGETHER, THUMB_ACROSS, side, &g);
        hand_local(&g, side, g.end[FINGER_THUMB][2], tip);
        assert_true(tip[1] < -0.04f);
        assert_true(tip[2] < 0.03f && tip[2] > -0.01f);

        /* opposed: 3..5 cm from the index tip. */
        posed_geometry(c, MUTUAL_TOGETHER, THUMB_OPPOSED, side, &g);
        assert_float_equal(glm_vec3_distance(g.end[FINGER_THUMB][2], g.end[FINGER_INDEX][2]),
                           0.04f, 0.01f);
    }
}

/* The angle in degrees of finger f's proximal phalanx from the hand's axis
 * in the palm's plane, positive radially. */
static float finger_angle(const struct hand_geo *g, int f)
{
    vec3 d;

    glm_vec3_sub((float *)g->end[f][0], (float *)g->start[f][0], d);
    return glm_deg(atan2f(d[2], fabsf(d[0])));
}

/* The index and middle tips are clearly further apart spread than together. */
static void test_spread(void **state)
{
    int st[FINGER_N];
    struct hand_geo spread, together;
    float ds, dt;

    (void)state;
    all_states(st, FSTATE_STRAIGHT);
    posed_geometry(st, MUTUAL_SPREAD, THUMB_OUT, HAND_RIGHT, &spread);
    posed_geometry(st, MUTUAL_TOGETHER, THUMB_OUT, HAND_RIGHT, &together);
    ds = glm_vec3_distance(spread.end[FINGER_INDEX][2], spread.end[FINGER_MIDDLE][2]);
    dt = glm_vec3_distance(together.end[FINGER_INDEX][2], together.end[FINGER_MIDDLE][2]);
    assert_true(ds > dt + 0.012f);
    /* ... and the fan is symmetric about the hand's axis: the index turns
     * out as far as the little finger does. */
    assert_float_equal(finger_angle(&spread, FINGER_INDEX), -finger_angle(&spread, FINGER_LITTLE),
                       0.5f);
    assert_float_equal(finger_angle(&together, FINGER_INDEX), 0, 0.5f);
}

/* ---- no interpenetration ------------------------------------------------ */

/* The distance between segments p0..p1 and q0..q1. */
static float segment_distance(const vec3 p0, const vec3 p1, const vec3 q0, const vec3 q1)
{
    vec3 u, v, w, a, b;
    float uu, uv, vv, uw, vw, det, s, t;

    glm_vec3_sub((float *)p1, (float *)p0, u);
    glm_vec3_sub((float *)q1, (float *)q0, v);
    glm_vec3_sub((float *)p0, (float *)q0, w);
    uu = glm_vec3_dot(u, u);
    uv = glm_vec3_dot(u, v);
    vv = glm_vec3_dot(v, v);
    uw = glm_vec3_dot(u, w);
    vw = glm_vec3_dot(v, w);
    det = uu * vv - uv * uv;
    s = det > 1e-12f ? glm_clamp((uv * vw - vv * uw) / det, 0, 1) : 0;
    t = glm_clamp((uv * s + vw) / vv, 0, 1);
    s = glm_clamp((uv * t - uw) / uu, 0, 1);
    glm_vec3_lerp((float *)p0, (float *)p1, s, a);
    glm_vec3_lerp((float *)q0, (float *)q1, t, b);
    return glm_vec3_distance(a, b);
}

/* Whether the shape means fingers f and g to touch: the thumb in a contact
 * position, fingers together or crossed, or tips gathered. */
static int contact_intended(const struct letter *l, int f, int g)
{
    if (f == FINGER_THUMB)
        return l->mutual == MUTUAL_PADS || (l->thumb != THUMB_OUT && l->thumb != THUMB_OPPOSED);
    if (l->mutual == MUTUAL_PADS || l->mutual == MUTUAL_STACKED)
        return 1;
    return l->mutual != MUTUAL_SPREAD && g == f + 1;
}

static float capsule_radius(int f, int j)
{
    if (f == FINGER_THUMB)
        return THUMB_R;
    return j == 2 ? TIP_R : FINGER_R;
}

/* The thinnest gap between two fingers' capsules (negative = overlap), and
 * the segments where it is. */
static float finger_gap(const struct hand_geo *h, int f, int g, int seg[2])
{
    float gap = INFINITY;

    for (int j = 0; j < 3; j++)
        for (int k = 0; k < 3; k++) {
            float d = segment_distance(h->start[f][j], h->end[f][j], h->start[g][k], h->end[g][k]);
            float r = capsule_radius(f, j) + capsule_radius(g, k);

            if (d - r < gap) {
                gap = d - r;
                seg[0] = j;
                seg[1] = k;
            }
        }
    return gap;
}

static void test_no_interpenetration(void **state)
{
    struct hand_geo h;
    int overlaps = 0;

    (void)state;
    for (int i = 0; i < N(letters); i++) {
        const struct letter *l = &letters[i];

        for (int side = HAND_LEFT; side <= HAND_RIGHT; side++) {
            posed_geometry(l->st, l->mutual, l->thumb, side, &h);
            for (int f = 0; f < FINGER_N; f++)
                for (int g = f + 1; g < FINGER_N; g++) {
                    float allowed = contact_intended(l, f, g) ? CONTACT_OVERLAP : FREE_OVERLAP;
                    int seg[2];
                    float gap = finger_gap(&h, f, g, seg);

                    if (gap >= -allowed)
                        continue;
                    print_message("%s side %d: finger %d segment %d and finger %d segment %d "
                                  "overlap %.1f mm\n",
                                  l->name, side, f, seg[0], g, seg[1], -gap * 1e3f);
                    overlaps++;
                }
        }
    }
    assert_int_equal(overlaps, 0);
}

/* ---- orientation -------------------------------------------------------- */

static void assert_vec3_near(const vec3 a, const vec3 b, float eps)
{
    for (int i = 0; i < 3; i++)
        assert_float_equal(a[i], b[i], eps);
}

/* For all 36 palm x direction pairs and both hands: the 24 perpendicular
 * ones give a rotation taking the hand's local finger axis to `fingers`
 * and its palm normal (-Y) to `palm`; the 12 parallel ones are refused. */
static void test_orientation(void **state)
{
    int valid = 0;

    (void)state;
    for (int side = HAND_LEFT; side <= HAND_RIGHT; side++)
        for (int p = 0; p < PALM_N; p++)
            for (int d = 0; d < DIR_N; d++) {
                vec3 palm, fingers, axis = {side == HAND_LEFT ? 1.0f : -1.0f, 0, 0};
                vec3 normal = {0, -1, 0}, got;
                mat4 r;
                int rc;

                phon_palm_axis(p, palm);
                phon_direction_axis(d, fingers);
                rc = hand_orientation(side, palm, fingers, r);
                if (fabsf(glm_vec3_dot(palm, fingers)) > 0.5f) {
                    assert_int_equal(rc, -EINVAL);
                    continue;
                }
                assert_int_equal(rc, 0);
                valid++;
                glm_mat4_mulv3(r, axis, 0, got);
                assert_vec3_near(got, fingers, 1e-6f);
                glm_mat4_mulv3(r, normal, 0, got);
                assert_vec3_near(got, palm, 1e-6f);
                assert_float_equal(glm_mat4_det(r), 1, 1e-5f);
            }
    assert_int_equal(valid, 2 * 24);
}

/* Oblique input keeps the fingers and tilts the palm normal into the
 * perpendicular plane; nearly parallel input and a bad side are refused. */
static void test_orientation_orthogonalises(void **state)
{
    vec3 fingers = {0, 0.6f, 0.8f}, palm = {0, -0.3f, 1}, axis = {-1, 0, 0}, normal = {0, -1, 0};
    vec3 got, near = {0, 0.62f, 0.78f}, tilted = {0, -0.8f, 0.6f};
    mat4 r;

    (void)state;
    assert_int_equal(hand_orientation(HAND_RIGHT, palm, fingers, r), 0);
    glm_mat4_mulv3(r, axis, 0, got);
    assert_vec3_near(got, fingers, 1e-6f);
    glm_mat4_mulv3(r, normal, 0, got);
    assert_vec3_near(got, tilted, 1e-6f);
    assert_int_equal(hand_orientation(HAND_RIGHT, near, fingers, r), -EINVAL);
    assert_int_equal(hand_orientation(7, palm, fingers, r), -EINVAL);
}

/* The palm and direction enums list the axes in different orders. */
static void test_axes(void **state)
{
    vec3 v, away = {0, 0, 1}, self = {0, 0, -1}, left = {1, 0, 0}, down = {0, -1, 0}, zero = {0};

    (void)state;
    phon_palm_axis(PALM_AWAY, v);
    assert_vec3_near(v, away, 0);
    phon_direction_axis(DIR_AWAY, v);
    assert_vec3_near(v, away, 0);
    phon_palm_axis(PALM_SELF, v);
    assert_vec3_near(v, self, 0);
    phon_direction_axis(DIR_SELF, v);
    assert_vec3_near(v, self, 0);
    phon_direction_axis(DIR_LEFT, v);
    assert_vec3_near(v, left, 0);
    phon_palm_axis(PALM_DOWN, v);
    assert_vec3_near(v, down, 0);
    phon_palm_axis(PALM_N, v);
    assert_vec3_near(v, zero, 0);
    phon_direction_axis(-1, v);
    assert_vec3_near(v, zero, 0);
}

/* A skeleton without a hand's finger bones, or a bad side, is refused. */
static void test_pose_invalid(void **state)
{
    struct skel broken = skel;
    struct handshape shape;
    float angles[3 * SKEL_MAX_BONES] = {0};
    int st[FINGER_N] = {0};

    (void)state;
    handshape_make(st, MUTUAL_TOGETHER, THUMB_SIDE, &shape);
    assert_int_equal(hand_pose(&skel, 2, &shape, angles), -EINVAL);
    strcpy(broken.bones[bone(HAND_RIGHT, "RingDistal")].name, "rightRingTip");
    assert_int_equal(hand_pose(&broken, HAND_RIGHT, &shape, angles), -EINVAL);
    assert_int_equal(hand_pose(&broken, HAND_LEFT, &shape, angles), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rom_values),
        cmocka_unit_test(test_rom_mirror),
        cmocka_unit_test(test_rom_clamp),
        cmocka_unit_test(test_rom_check),
        cmocka_unit_test(test_rom_thumb_hinge),
        cmocka_unit_test(test_shape_make),
        cmocka_unit_test(test_poses_inside_rom),
        cmocka_unit_test(test_pose_touches_only_fingers),
        cmocka_unit_test(test_mirror),
        cmocka_unit_test(test_fingertips),
        cmocka_unit_test(test_touch),
        cmocka_unit_test(test_pads),
        cmocka_unit_test(test_thumb_positions),
        cmocka_unit_test(test_spread),
        cmocka_unit_test(test_no_interpenetration),
        cmocka_unit_test(test_orientation),
        cmocka_unit_test(test_orientation_orthogonalises),
        cmocka_unit_test(test_axes),
        cmocka_unit_test(test_pose_invalid),
    };

    return cmocka_run_group_tests(tests, setup, NULL);
}
