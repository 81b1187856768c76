/* Unit tests of formula (4) on a two-bone skeleton, against numbers worked
 * out by hand: the in-between frames, the short way round, L_max in the
 * root frame, k from koef, the minimum-jerk mode, the frames a leg needs
 * to turn no joint more than TRANSITION_STEP a frame, and koef
 * re-estimated from recorded clips. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <math.h>
#include <string.h>

#include "engine/transition.h"

#define EPS 1e-5f

/* hips at the origin, 1 m long up +Y; arm from the hips' end, 1 m along +X. */
static void small_skel(struct skel *s)
{
    memset(s, 0, sizeof(*s));
    s->n = 2;
    s->bones[0] = (struct skel_bone){"hips", -1, {0, 0, 0}, {0, 1, 0}, SKEL_ZXY};
    s->bones[1] = (struct skel_bone){"arm", 0, {0, 1, 0}, {1, 0, 0}, SKEL_ZXY};
}

/* k = 4 from 0 to 1 rad: (1 - 0) / 4 * i = 0.25, 0.5, 0.75. */
static void test_linear_frames(void **state)
{
    float a = 0.0f, b = 1.0f, out[3];

    (void)state;
    transition_fill(1, &a, &b, 4, TRANSITION_LINEAR, out);
    assert_float_equal(out[0], 0.25f, EPS);
    assert_float_equal(out[1], 0.5f, EPS);
    assert_float_equal(out[2], 0.75f, EPS);
}

/* 170 deg -> -170 deg: the short difference is +20 deg, so k = 4 gives
 * 175, 180, 185 deg (through 180, not back through 0). */
static void test_short_way(void **state)
{
    float a = glm_rad(170.0f), b = glm_rad(-170.0f), out[3];

    (void)state;
    transition_fill(1, &a, &b, 4, TRANSITION_LINEAR, out);
    assert_float_equal(glm_deg(out[0]), 175.0f, 1e-3f);
    assert_float_equal(glm_deg(out[1]), 180.0f, 1e-3f);
    assert_float_equal(glm_deg(out[2]), 185.0f, 1e-3f);
}

/* s(t) = 10t^3 - 15t^4 + 6t^5: s(1/4) = 10/64 - 15/256 + 6/1024 =
 * 0.103515625, s(1/2) = 0.5, s(3/4) = 1 - s(1/4) = 0.896484375. */
static void test_smooth_frames(void **state)
{
    float a = 0.0f, b = 1.0f, lin[3], smo[3];

    (void)state;
    transition_fill(1, &a, &b, 4, TRANSITION_LINEAR, lin);
    transition_fill(1, &a, &b, 4, TRANSITION_SMOOTH, smo);
    assert_float_equal(smo[0], 0.103515625f, EPS);
    assert_float_equal(smo[1], 0.5f, EPS);
    assert_float_equal(smo[2], 0.896484375f, EPS);
    assert_float_equal(smo[1], lin[1], EPS); /* same k, same halfway point */
}

/* Velocity at both ends: with k = 100 the first step covers s(0.01) =
 * 9.85e-6 of the way (0.001 of the linear mode's 0.01 step), and the last
 * step as little (s is symmetric: 1 - s(0.99) = s(0.01)). */
static void test_smooth_rests_at_ends(void **state)
{
    float a = 0.0f, b = 1.0f, out[99];

    (void)state;
    transition_fill(1, &a, &b, 100, TRANSITION_SMOOTH, out);
    assert_float_equal(out[0], 9.85e-6f, 1e-7f);
    assert_true(1.0f - out[98] < 2e-5f); /* float cancellation near 1: ~1e-6 */
}

/* Arm z 0 -> 90 deg: its end goes from (1, 1, 0) to (0, 2, 0), sqrt(2) m;
 * the hips' end does not move. Turning the hips alone moves nothing in the
 * hips' own frame: L_max = 0. */
static void test_lmax_root_frame(void **state)
{
    struct skel s;
    float a[6] = {0}, b[6] = {0}, c[6] = {0};

    (void)state;
    small_skel(&s);
    b[5] = glm_rad(90.0f);
    assert_float_equal(transition_lmax(&s, a, b), sqrtf(2.0f), EPS);
    c[1] = glm_rad(90.0f);
    c[2] = glm_rad(40.0f);
    assert_float_equal(transition_lmax(&s, a, c), 0.0f, EPS);
}

/* ceil(30 * sqrt 2) = ceil(42.43) = 43; 10 * 0.5 = 5 exactly; 30 * 0.05 =
 * 1.5 -> 2, raised to the minimum. */
static void test_frames(void **state)
{
    (void)state;
    assert_int_equal(transition_frames(30.0f, sqrtf(2.0f)), 43);
    assert_int_equal(transition_frames(10.0f, 0.5f), 5);
    assert_int_equal(transition_frames(30.0f, 0.05f), TRANSITION_MIN_FRAMES);
}

/* Two recorded transitions at 30 fps: arm z 0 -> 90 deg (sqrt 2 m) in 43
 * frames (k = 42), and 0 -> 60 deg (chord 2 sin 30 = 1 m) in 31 (k = 30):
 * koef = (42 + 30) / (sqrt 2 + 1) = 29.8234. A 60 fps clip counts its
 * frames at 30: 61 frames -> k = 30 over 1 m. None: -ENOENT. */
/* The arm turning 90 deg about z: its channel and its world rotation turn
 * 90 deg; the hips turning 30 deg about y with the arm turning back 30 deg
 * about y: the channels turn 30 deg, the arm's world rotation not at all. */
static void test_steps(void **state)
{
    struct skel s;
    float a[6] = {0}, b[6] = {0};

    (void)state;
    small_skel(&s);
    b[5] = glm_rad(90.0f);
    assert_float_equal(transition_step(&s, a, b), 90.0f, 1e-3f);
    b[5] = 0.0f;
    b[1] = glm_rad(30.0f);
    b[4] = glm_rad(-30.0f);
    assert_float_equal(transition_step(&s, a, b), 30.0f, 1e-3f);
    assert_float_equal(transition_step(&s, a, a), 0.0f, 1e-3f);
}

/* The arm turning 90 deg about z (its end moves sqrt 2 m): at koef 1
 * formula (4) alone would take 2 frames, 45 deg each; held to
 * TRANSITION_STEP (19.5) it takes ceil(90 / 19.5) = 5 equal steps of 18
 * deg, or in minimum jerk, whose steepest step is 15/8 of the mean,
 * ceil(1.875 * 90 / 19.5) = 9 (its middle step w(5/9) - w(4/9) = 0.2072 of
 * 90 deg = 18.6 deg). koef 30 asks for more than that, ceil(30 sqrt 2) =
 * 43, and `least` more still. */
static void test_leg_frames(void **state)
{
    struct skel s;
    float a[6] = {0}, b[6] = {0};

    (void)state;
    small_skel(&s);
    b[5] = glm_rad(90.0f);
    assert_int_equal(transition_leg_frames(&s, a, b, 1.0f, TRANSITION_LINEAR, 2), 5);
    assert_int_equal(transition_leg_frames(&s, a, b, 1.0f, TRANSITION_SMOOTH, 2), 9);
    assert_int_equal(transition_leg_frames(&s, a, b, 30.0f, TRANSITION_LINEAR, 2), 43);
    assert_int_equal(transition_leg_frames(&s, a, b, 30.0f, TRANSITION_LINEAR, 50), 50);
    assert_int_equal(transition_leg_frames(&s, a, a, 1.0f, TRANSITION_LINEAR, 2), 2);
}

static void test_estimate_koef(void **state)
{
    static float f1[43 * 6], f2[31 * 6], f3[61 * 6];
    struct motion clips[3] = {{.fps = 30, .nbones = 2, .nframes = 43, .frames = f1},
                              {.fps = 30, .nbones = 2, .nframes = 31, .frames = f2},
                              {.fps = 60, .nbones = 2, .nframes = 61, .frames = f3}};
    struct skel s;
    float koef = 0.0f;

    (void)state;
    small_skel(&s);
    f1[42 * 6 + 5] = glm_rad(90.0f);
    f2[30 * 6 + 5] = glm_rad(60.0f);
    f3[60 * 6 + 5] = glm_rad(60.0f);
    assert_int_equal(transition_estimate_koef(&s, clips, 2, &koef), 0);
    assert_float_equal(koef, 72.0f / (sqrtf(2.0f) + 1.0f), 1e-3f);
    assert_int_equal(transition_estimate_koef(&s, &clips[2], 1, &koef), 0);
    assert_float_equal(koef, 30.0f, 1e-3f);
    assert_int_equal(transition_estimate_koef(&s, clips, 0, &koef), -ENOENT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linear_frames),   cmocka_unit_test(test_short_way),
        cmocka_unit_test(test_smooth_frames),   cmocka_unit_test(test_smooth_rests_at_ends),
        cmocka_unit_test(test_lmax_root_frame), cmocka_unit_test(test_frames),
        cmocka_unit_test(test_estimate_koef),   cmocka_unit_test(test_steps),
        cmocka_unit_test(test_leg_frames),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
