/* The movement generators of paper §4: where every direction and path
 * starts and ends, the geometry of each path family, the hand's mirror,
 * repetition, the four speeds, continuity and the refusals. Expected values
 * are written out from the documented conventions (movement.c), not taken
 * from the code's tables. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <errno.h>
#include <math.h>

#include "engine/movement.h"

#define SIZE 0.2f
#define N 400       /* samples of a trace */
#define D 0.70710678f
#define NKINDS (MOVE_N + PATH_N)

static const float hands[2] = {1.0f, -1.0f};

static struct desc_movement mv(int direction, int path, float size, int repeat, int speed)
{
    return (struct desc_movement){direction, path, size, repeat, speed, 0, 0, 0, DESC_REPEAT_FROM_START,
                                  DESC_AMP_STEADY, DESC_MANNER_PLAIN};
}

/* Kind i of all of them: the directions, then the paths. */
static struct desc_movement kind(int i, int repeat, int speed)
{
    return i < MOVE_N ? mv(i, -1, SIZE, repeat, speed) : mv(-1, i - MOVE_N, SIZE, repeat, speed);
}

static void at(const struct desc_movement *m, float hand, float t, vec3 out)
{
    assert_int_equal(movement_at(m, hand, t, out), 0);
    assert_true(isfinite(out[0]) && isfinite(out[1]) && isfinite(out[2]));
}

/* n + 1 samples at t = i / n into p (the caller's, n + 1 long). */
static void trace(const struct desc_movement *m, float hand, int n, vec3 *p)
{
    for (int i = 0; i <= n; i++)
        at(m, hand, (float)i / (float)n, p[i]);
}

static void assert_near3(const vec3 got, float x, float y, float z, float tol)
{
    if (fabsf(got[0] - x) > tol || fabsf(got[1] - y) > tol || fabsf(got[2] - z) > tol)
        fail_msg("got (%g, %g, %g), want (%g, %g, %g) +- %g", got[0], got[1], got[2], x, y, z, tol);
}

/* A wave of `path` travelling `travel` ends at `end`; along the way it stays
 * off axis `flat` and swings along axis `swing` by more than `least` sizes. */
static void wave_swing(int path, int travel, const vec3 end, int flat, int swing, float least)
{
    struct desc_movement w = mv(-1, path, SIZE, 1, SPEED_NORMAL);
    float most = 0.0f;
    vec3 p;

    w.travel = 1 + travel;
    at(&w, 1, 1.0f, p);
    assert_near3(p, end[0], end[1], end[2], 1e-4f);
    for (int i = 0; i <= 40; i++) {
        at(&w, 1, i / 40.0f, p);
        assert_float_equal(p[flat], 0, 1e-5f);
        most = fmaxf(most, fabsf(p[swing]));
    }
    assert_true(most > least * SIZE);
}

/* Step i -> i + 1 along component c, or its length for c = -1. */
static float step(vec3 *p, int i, int c)
{
    return c < 0 ? glm_vec3_distance(p[i], p[i + 1]) : fabsf(p[i + 1][c] - p[i][c]);
}

/* The longest step between consecutive samples of a trace of n + 1. */
static float max_step(const struct desc_movement *m, float hand, int n, vec3 *p)
{
    float longest = 0;

    trace(m, hand, n, p);
    for (int k = 0; k < n; k++)
        longest = fmaxf(longest, step(p, k, -1));
    return longest;
}

/* Runs of at least min_len consecutive steps no longer than eps; the sample
 * where each begins goes to first[] (up to cap of them; first may be NULL). */
static int still_runs(vec3 *p, int n, int c, float eps, int min_len, int *first, int cap)
{
    int runs = 0, len = 0;

    for (int i = 0; i <= n; i++) {
        if (i < n && step(p, i, c) <= eps) {
            len++;
            continue;
        }
        if (len >= min_len) {
            if (first && runs < cap)
                first[runs] = i - len;
            runs++;
        }
        len = 0;
    }
    return runs;
}

/* Turning points of component c: sign changes of its steps, still ones skipped. */
static int turns(vec3 *p, int n, int c)
{
    int count = 0, last = 0;

    for (int i = 0; i < n; i++) {
        float d = p[i + 1][c] - p[i][c];
        int sign = d > 1e-7f ? 1 : d < -1e-7f ? -1 : 0;

        if (sign && last && sign != last)
            count++;
        if (sign)
            last = sign;
    }
    return count;
}

/* Arrivals within tol of `end`, each after leaving the start (within tol of 0). */
static int arrivals(vec3 *p, int n, vec3 end, float tol)
{
    vec3 zero = {0, 0, 0};
    int count = 0, away = 0;

    for (int i = 0; i <= n; i++) {
        if (!away && glm_vec3_distance(p[i], end) < tol) {
            count++;
            away = 1;
        } else if (away && glm_vec3_distance(p[i], zero) < tol) {
            away = 0;
        }
    }
    return count;
}

/* The signed area in the plane of axes (a, b): positive when the loop turns
 * from a towards b. */
static float signed_area(vec3 *p, int n, vec3 a, vec3 b)
{
    float area = 0;

    for (int i = 0; i < n; i++) {
        float x0 = glm_vec3_dot(p[i], a), y0 = glm_vec3_dot(p[i], b);
        float x1 = glm_vec3_dot(p[i + 1], a), y1 = glm_vec3_dot(p[i + 1], b);

        area += 0.5f * (x0 * y1 - x1 * y0);
    }
    return area;
}

static void test_all_start_at_zero(void **state)
{
    static const int repeats[] = {1, 3, 6};
    vec3 p;

    (void)state;
    for (int i = 0; i < NKINDS; i++)
        for (int r = 0; r < 3; r++)
            for (int s = 0; s < SPEED_N; s++)
                for (int h = 0; h < 2; h++) {
                    struct desc_movement m = kind(i, repeats[r], s);

                    at(&m, hands[h], 0.0f, p);
                    assert_true(glm_vec3_norm(p) < 1e-6f);
                }
}

/* Unit vectors for the hand on the signer's right (+1) and on the left (-1),
 * in the signer's frame: +X left, +Y up, +Z away. */
static const struct {
    int dir;
    float right[3], left[3];
} ends[] = {
    {MOVE_LEFT, {1, 0, 0}, {-1, 0, 0}},      {MOVE_RIGHT, {-1, 0, 0}, {1, 0, 0}},
    {MOVE_UP, {0, 1, 0}, {0, 1, 0}},         {MOVE_DOWN, {0, -1, 0}, {0, -1, 0}},
    {MOVE_UP_LEFT, {D, D, 0}, {-D, D, 0}},   {MOVE_UP_RIGHT, {-D, D, 0}, {D, D, 0}},
    {MOVE_DOWN_RIGHT, {-D, -D, 0}, {D, -D, 0}}, {MOVE_DOWN_LEFT, {D, -D, 0}, {-D, -D, 0}},
    /* towards the midline: the right hand lives on -X */
    {MOVE_TOGETHER_H, {1, 0, 0}, {-1, 0, 0}}, {MOVE_APART_H, {-1, 0, 0}, {1, 0, 0}},
    {MOVE_TOGETHER_V, {0, -1, 0}, {0, 1, 0}}, {MOVE_APART_V, {0, 1, 0}, {0, -1, 0}},
    {MOVE_ALTERNATE_UP_DOWN, {0, 1, 0}, {0, -1, 0}},
    {MOVE_SELF, {0, 0, -1}, {0, 0, -1}},     {MOVE_AWAY, {0, 0, 1}, {0, 0, 1}},
    /* out of the frontal plane: half way between two axes */
    {MOVE_AWAY_LEFT, {D, 0, D}, {-D, 0, D}},   {MOVE_AWAY_RIGHT, {-D, 0, D}, {D, 0, D}},
    {MOVE_SELF_LEFT, {D, 0, -D}, {-D, 0, -D}}, {MOVE_SELF_RIGHT, {-D, 0, -D}, {D, 0, -D}},
    {MOVE_UP_AWAY, {0, D, D}, {0, D, D}},      {MOVE_UP_SELF, {0, D, -D}, {0, D, -D}},
    {MOVE_DOWN_AWAY, {0, -D, D}, {0, -D, D}},  {MOVE_DOWN_SELF, {0, -D, -D}, {0, -D, -D}},
};

static void test_directions_end_along_their_vector(void **state)
{
    static const int repeats[] = {1, 2, 5};
    int seen[MOVE_N] = {0};

    (void)state;
    assert_int_equal(sizeof(ends) / sizeof(ends[0]), MOVE_N);
    for (int e = 0; e < MOVE_N; e++) {
        assert_int_equal(seen[ends[e].dir]++, 0);
        for (int h = 0; h < 2; h++) {
            const float *u = h == 0 ? ends[e].right : ends[e].left;

            for (int r = 0; r < 3; r++)
                for (int s = 0; s < SPEED_N; s++) {
                    struct desc_movement m = mv(ends[e].dir, -1, SIZE, repeats[r], s);
                    vec3 p;

                    at(&m, hands[h], 1.0f, p);
                    assert_near3(p, SIZE * u[0], SIZE * u[1], SIZE * u[2], 1e-5f);
                }
        }
    }
}

/* On the way a direction stays on its line, between the start and the end. */
static void test_directions_are_straight(void **state)
{
    (void)state;
    for (int e = 0; e < MOVE_N; e++)
        for (int h = 0; h < 2; h++) {
            struct desc_movement m = mv(ends[e].dir, -1, SIZE, 2, SPEED_NORMAL);
            const float *w = h == 0 ? ends[e].right : ends[e].left;
            vec3 u = {w[0], w[1], w[2]}, p, off;

            for (int i = 0; i <= 50; i++) {
                at(&m, hands[h], i / 50.0f, p);
                float along = glm_vec3_dot(p, u);

                glm_vec3_scale(u, along, off);
                glm_vec3_sub(p, off, off);
                assert_true(glm_vec3_norm(off) < 1e-6f);
                assert_true(along > -1e-6f && along < SIZE + 1e-6f);
            }
        }
}

/* Strokes follow minimum jerk; alternate_up_down swings as a sine, its
 * hands in antiphase, one continuous cosine over its repetitions. */
static void test_profiles(void **state)
{
    struct desc_movement up = mv(MOVE_UP, -1, SIZE, 1, SPEED_NORMAL);
    struct desc_movement alt = mv(MOVE_ALTERNATE_UP_DOWN, -1, SIZE, 3, SPEED_NORMAL);
    vec3 p, q;

    (void)state;
    at(&up, 1, 0.25f, p);
    assert_float_equal(p[1], SIZE * 0.103515625f, 1e-6f);
    at(&up, 1, 0.5f, p);
    assert_float_equal(p[1], SIZE * 0.5f, 1e-6f);
    for (int i = 0; i <= 100; i++) {
        float t = i / 100.0f;

        at(&alt, 1, t, p);
        at(&alt, -1, t, q);
        assert_float_equal(p[1], SIZE * 0.5f * (1.0f - cosf(5.0f * GLM_PIf * t)), 1e-5f);
        assert_float_equal(q[1], -p[1], 1e-7f);
    }
    at(&alt, 1, 0.1f, p);
    at(&alt, -1, 0.1f, q);
    assert_true(p[1] > 0 && q[1] < 0);
}

static void test_closed(void **state)
{
    (void)state;
    for (int i = 0; i < NKINDS; i++) {
        struct desc_movement m = kind(i, 3, SPEED_NORMAL);
        int want = i == MOVE_N + PATH_CIRCLE_CW || i == MOVE_N + PATH_CIRCLE_CCW ||
                   i == MOVE_N + PATH_RHOMBUS ||
                   (i >= MOVE_N + PATH_CIRCLE_H_CW && i <= MOVE_N + PATH_CIRCLE_BACKWARD);

        assert_int_equal(movement_closed(&m), want);
        if (!want)
            continue;
        for (int r = 1; r <= 3; r++)
            for (int s = 0; s < SPEED_N; s++)
                for (int h = 0; h < 2; h++) {
                    struct desc_movement c = kind(i, r, s);
                    vec3 p;

                    at(&c, hands[h], 1.0f, p);
                    assert_true(glm_vec3_norm(p) < 1e-6f);
                }
    }
}

/* A circle of diameter SIZE hanging from its start: centre SIZE/2 below. */
static void test_circle_radius(void **state)
{
    static vec3 p[N + 1];

    (void)state;
    for (int path = PATH_CIRCLE_CW; path <= PATH_CIRCLE_CCW; path++)
        for (int h = 0; h < 2; h++) {
            struct desc_movement m = mv(-1, path, SIZE, 2, SPEED_NORMAL);
            vec3 centre = {0, -SIZE / 2, 0};
            float lo = 1, hi = -1;

            trace(&m, hands[h], N, p);
            for (int i = 0; i <= N; i++) {
                assert_float_equal(glm_vec3_distance(p[i], centre), SIZE / 2, 0.01f * SIZE / 2);
                lo = fminf(lo, p[i][0]);
                hi = fmaxf(hi, p[i][0]);
            }
            assert_float_equal(lo, -SIZE / 2, 1e-3f);
            assert_float_equal(hi, SIZE / 2, 1e-3f);
        }
}

/* As seen by the viewer facing the signer (looking along -Z, up +Y):
 * circle_cw is clockwise for the right hand, circle_ccw the other way, and
 * the left hand's (mirrored) circles turn the opposite way. */
static void test_circle_winding(void **state)
{
    static vec3 p[N + 1];
    vec3 forward = {0, 0, -1}, up = {0, 1, 0}, right;
    float disc = GLM_PIf * SIZE * SIZE / 4;

    (void)state;
    glm_vec3_cross(forward, up, right);
    for (int h = 0; h < 2; h++) {
        struct desc_movement cw = mv(-1, PATH_CIRCLE_CW, SIZE, 1, SPEED_NORMAL);
        struct desc_movement ccw = mv(-1, PATH_CIRCLE_CCW, SIZE, 1, SPEED_NORMAL);
        float a_cw, a_ccw;

        trace(&cw, hands[h], N, p);
        a_cw = signed_area(p, N, right, up);
        trace(&ccw, hands[h], N, p);
        a_ccw = signed_area(p, N, right, up);
        /* counter-clockwise on the viewer's screen is positive */
        assert_float_equal(a_cw, -hands[h] * disc, 0.02f * disc);
        assert_float_equal(a_ccw, hands[h] * disc, 0.02f * disc);
    }
    /* and the right hand's cw circle sets off to the viewer's right */
    {
        struct desc_movement cw = mv(-1, PATH_CIRCLE_CW, SIZE, 1, SPEED_NORMAL);
        vec3 q;

        at(&cw, 1, 0.1f, q);
        assert_true(glm_vec3_dot(q, right) > 0);
    }
}

/* Repetitions twice to the signer's left: from the start the hand goes,
 * comes back and goes again (ending a size away); continuing, the second
 * starts where the first ended (two sizes away, one half way); reversed,
 * the second comes back along the first (ending where it began). A circle
 * reversed makes its second lap the other way round; an arc reversed
 * passes its top again on the way back. */
static void test_repetition_manner(void **state)
{
    struct desc_movement m = mv(MOVE_LEFT, -1, SIZE, 2, SPEED_NORMAL);
    vec3 p;

    (void)state;
    at(&m, 1, 1.0f, p);
    assert_near3(p, SIZE, 0, 0, 1e-5f);
    m.repetition = DESC_REPEAT_CONTINUE;
    at(&m, 1, 0.5f, p);
    assert_near3(p, SIZE, 0, 0, 1e-5f);
    at(&m, 1, 1.0f, p);
    assert_near3(p, 2 * SIZE, 0, 0, 1e-5f);
    m.repetition = DESC_REPEAT_REVERSE;
    at(&m, 1, 0.5f, p);
    assert_near3(p, SIZE, 0, 0, 1e-5f);
    at(&m, 1, 1.0f, p);
    assert_near3(p, 0, 0, 0, 1e-5f);
    {
        struct desc_movement a = mv(-1, PATH_SEMICIRCLE_UP, SIZE, 2, SPEED_NORMAL);

        a.repetition = DESC_REPEAT_REVERSE;
        at(&a, 1, 0.25f, p);
        assert_near3(p, SIZE / 2, SIZE / 2, 0, 1e-4f);
        at(&a, 1, 0.75f, p);
        assert_near3(p, SIZE / 2, SIZE / 2, 0, 1e-4f);
        at(&a, 1, 1.0f, p);
        assert_near3(p, 0, 0, 0, 1e-5f);
    }
    {
        /* circle_cw sets off towards +X; early in the second lap it is on the
         * +X side again, reversed on the -X side */
        struct desc_movement c = mv(-1, PATH_CIRCLE_CW, SIZE, 2, SPEED_NORMAL), r;
        vec3 q;

        r = c;
        r.repetition = DESC_REPEAT_REVERSE;
        at(&c, 1, 0.6f, p);
        at(&r, 1, 0.6f, q);
        assert_true(p[0] > 0.1f * SIZE);
        assert_true(q[0] < -0.1f * SIZE);
        at(&r, 1, 0.5f, q);
        assert_near3(q, 0, 0, 0, 1e-5f);
        at(&r, 1, 1.0f, q);
        assert_near3(q, 0, 0, 0, 1e-5f);
    }
}

/* The lowest point of a circle's lap i of two, in sizes (its depth). */
static float lap_depth(const struct desc_movement *m, int i)
{
    float low = 0.0f;
    vec3 p;

    for (int k = 0; k <= 100; k++) {
        at(m, 1, 0.5f * ((float)i + k / 100.0f), p);
        low = fminf(low, p[1]);
    }
    return -low / m->size;
}

/* Increasing, a circle's second lap reaches lower than its first (a
 * spiral: from half the size to one and a half times it), decreasing the
 * other way; a straight movement ends 1.5 sizes away, steady 1. */
static void test_amplitude(void **state)
{
    struct desc_movement c = mv(-1, PATH_CIRCLE_CW, SIZE, 2, SPEED_NORMAL), s = mv(MOVE_UP, -1, SIZE, 1, SPEED_NORMAL);
    vec3 p;

    (void)state;
    assert_float_equal(lap_depth(&c, 0), 1.0f, 1e-3f);
    assert_float_equal(lap_depth(&c, 1), 1.0f, 1e-3f);
    c.amplitude = DESC_AMP_INCREASING;
    assert_true(lap_depth(&c, 1) > 1.2f * lap_depth(&c, 0));
    at(&c, 1, 1.0f, p);
    assert_near3(p, 0, 0, 0, 1e-5f);
    c.amplitude = DESC_AMP_DECREASING;
    assert_true(lap_depth(&c, 0) > 1.2f * lap_depth(&c, 1));
    s.amplitude = DESC_AMP_INCREASING;
    at(&s, 1, 1.0f, p);
    assert_near3(p, 0, 1.5f * SIZE, 0, 1e-5f);
    s.amplitude = 7;
    assert_int_equal(movement_check(&s), -EINVAL);
}

/* A circle drawn as an ellipse: as wide as its size along the long axis,
 * half that across it, in the circle's own plane; it still ends where it
 * started, and from its own start half a lap reaches across the short or
 * the long axis. A direction cannot be an ellipse. */
static void test_ellipse(void **state)
{
    static const struct {
        int path, axis;
        float extent[3]; /* the hand's range along X, Y, Z, in sizes */
        float half[3];   /* where half a lap takes it from the path's own start */
    } c[] = {
        {PATH_CIRCLE_CW, MOVE_LEFT, {1, 0.5f, 0}, {0, -0.5f, 0}},
        {PATH_CIRCLE_CCW, MOVE_UP, {0.5f, 1, 0}, {0, -1, 0}},
        {PATH_CIRCLE_H_CW, MOVE_AWAY, {0.5f, 0, 1}, {0, 0, 1}},
        {PATH_CIRCLE_FORWARD, MOVE_AWAY, {0, 0.5f, 1}, {0, -0.5f, 0}},
    };
    vec3 p, lo, hi;

    (void)state;
    for (size_t k = 0; k < sizeof(c) / sizeof(c[0]); k++) {
        struct desc_movement m = mv(-1, c[k].path, SIZE, 1, SPEED_NORMAL);

        m.ellipse = 1 + c[k].axis;
        glm_vec3_fill(lo, 1e9f);
        glm_vec3_fill(hi, -1e9f);
        for (int i = 0; i <= 200; i++) {
            at(&m, 1, i / 200.0f, p);
            glm_vec3_minv(lo, p, lo);
            glm_vec3_maxv(hi, p, hi);
        }
        for (int a = 0; a < 3; a++)
            assert_float_equal(hi[a] - lo[a], SIZE * c[k].extent[a], 2e-3f);
        at(&m, 1, 0.5f, p);
        assert_near3(p, SIZE * c[k].half[0], SIZE * c[k].half[1], SIZE * c[k].half[2], 1e-4f);
        at(&m, 1, 1.0f, p);
        assert_near3(p, 0, 0, 0, 1e-5f);
    }
    {
        struct desc_movement d = mv(MOVE_UP, -1, SIZE, 1, SPEED_NORMAL);

        d.ellipse = 1 + MOVE_LEFT;
        assert_int_equal(movement_check(&d), -EINVAL);
    }
}

/* A circle from another starting point (HamNoSys's clock positions): the
 * hand leaves from its key state, half a lap later it is at the point
 * opposite the start, a diameter away, and a lap ends where it began; the
 * path's own start changes nothing. */
static void test_circle_start(void **state)
{
    static const struct {
        int path, start;
        float half[3]; /* where half a lap takes the hand, in diameters */
    } c[] = {
        {PATH_CIRCLE_CW, MOVE_LEFT, {-1, 0, 0}},   {PATH_CIRCLE_CCW, MOVE_DOWN, {0, 1, 0}},
        {PATH_CIRCLE_CW, MOVE_UP_RIGHT, {D, -D, 0}}, {PATH_CIRCLE_H_CW, MOVE_AWAY, {0, 0, -1}},
        {PATH_CIRCLE_FORWARD, MOVE_SELF, {0, 0, 1}},
    };
    vec3 p;

    (void)state;
    for (size_t k = 0; k < sizeof(c) / sizeof(c[0]); k++) {
        struct desc_movement m = mv(-1, c[k].path, SIZE, 1, SPEED_NORMAL);

        m.start = 1 + c[k].start;
        at(&m, 1, 0.0f, p);
        assert_near3(p, 0, 0, 0, 1e-6f);
        at(&m, 1, 0.5f, p);
        assert_near3(p, SIZE * c[k].half[0], SIZE * c[k].half[1], SIZE * c[k].half[2], 1e-4f);
        at(&m, 1, 1.0f, p);
        assert_near3(p, 0, 0, 0, 1e-5f);
        /* the left hand's circle is the mirror image */
        at(&m, -1, 0.5f, p);
        assert_near3(p, -SIZE * c[k].half[0], SIZE * c[k].half[1], SIZE * c[k].half[2], 1e-4f);
    }
    for (int t = 0; t <= 10; t++) {
        struct desc_movement own = mv(-1, PATH_CIRCLE_CW, SIZE, 2, SPEED_NORMAL), top = own;
        vec3 q;

        top.start = 1 + MOVE_UP;
        at(&own, 1, t / 10.0f, p);
        at(&top, 1, t / 10.0f, q);
        assert_near3(q, p[0], p[1], p[2], 1e-6f);
    }
}

/* An arc or a wave sent another way: it ends a size away that way, the
 * arc's top half way there, the bulge and the waves still vertical when
 * the way is level; the left hand's is the mirror image. */
static void test_travel(void **state)
{
    static const struct {
        int path, travel;
        float end[3], mid[3]; /* in sizes */
    } c[] = {
        {PATH_SEMICIRCLE_UP, MOVE_AWAY, {0, 0, 1}, {0, 0.5f, 0.5f}},
        {PATH_SEMICIRCLE_DOWN, MOVE_RIGHT, {-1, 0, 0}, {-0.5f, -0.5f, 0}},
        {PATH_SEMICIRCLE_UP, MOVE_AWAY_LEFT, {D, 0, D}, {D / 2, 0.5f, D / 2}},
        {PATH_SEMICIRCLE_UP, MOVE_LEFT, {1, 0, 0}, {0.5f, 0.5f, 0}},
        /* the arcs that bulge sideways travel up of their own, or any way across their bulge */
        {PATH_SEMICIRCLE_LEFT, -1, {0, 1, 0}, {0.5f, 0.5f, 0}},
        {PATH_SEMICIRCLE_RIGHT, MOVE_AWAY, {0, 0, 1}, {-0.5f, 0, 0.5f}},
        /* a diagonal way: the bulge is the part of its own that is across the chord */
        {PATH_SEMICIRCLE_UP, MOVE_UP_LEFT, {D, D, 0}, {0, D, 0}},
        {PATH_SEMICIRCLE_DOWN, MOVE_DOWN_AWAY, {0, -D, D}, {0, -D, 0}},
    };
    vec3 p;

    (void)state;
    for (size_t k = 0; k < sizeof(c) / sizeof(c[0]); k++)
        for (int h = 0; h < 2; h++) {
            struct desc_movement m = mv(-1, c[k].path, SIZE, 1, SPEED_NORMAL);

            m.travel = c[k].travel < 0 ? 0 : 1 + c[k].travel;
            at(&m, hands[h], 1.0f, p);
            assert_near3(p, hands[h] * SIZE * c[k].end[0], SIZE * c[k].end[1], SIZE * c[k].end[2], 1e-5f);
            at(&m, hands[h], 0.5f, p);
            assert_near3(p, hands[h] * SIZE * c[k].mid[0], SIZE * c[k].mid[1], SIZE * c[k].mid[2], 1e-4f);
        }
    /* a wave travelling to self swings up and down; travelling up, sideways
     * in the frontal plane */
    wave_swing(PATH_WAVE_SHALLOW, MOVE_SELF, (vec3){0, 0, -SIZE}, 0, 1, 0.1f);
    wave_swing(PATH_WAVE_DEEP, MOVE_UP, (vec3){0, SIZE, 0}, 2, 0, 0.3f);
    {
        /* an arc cannot travel along its bulge; nothing but arcs and waves travels */
        struct desc_movement a = mv(-1, PATH_SEMICIRCLE_UP, SIZE, 1, SPEED_NORMAL);
        struct desc_movement c = mv(-1, PATH_CIRCLE_CW, SIZE, 1, SPEED_NORMAL);
        struct desc_movement d = mv(MOVE_UP, -1, SIZE, 1, SPEED_NORMAL);

        a.travel = 1 + MOVE_DOWN;
        c.travel = d.travel = 1 + MOVE_LEFT;
        assert_int_equal(movement_check(&a), -EINVAL);
        assert_int_equal(movement_check(&c), -EINVAL);
        assert_int_equal(movement_check(&d), -EINVAL);
        a.travel = 1 + MOVE_TOGETHER_H;
        assert_int_equal(movement_check(&a), -EINVAL);
    }
}

/* The circles of the other two planes: the horizontal one from its point
 * nearest the body, its centre SIZE/2 away (never behind the start), turning
 * clockwise or not as seen from above (about -Y or +Y by the right-hand
 * rule; the mirrored left hand the other way); the sagittal one hanging
 * from its top, moving away (forward) or towards the body there, the same
 * for both hands. */
static void test_circle_planes(void **state)
{
    static const struct {
        int path;
        vec3 centre, axis; /* the turn of the right hand, right-hand rule */
        int mirrored;      /* the left hand turns the other way */
    } c[] = {
        {PATH_CIRCLE_H_CW, {0, 0, SIZE / 2}, {0, -1, 0}, 1},
        {PATH_CIRCLE_H_CCW, {0, 0, SIZE / 2}, {0, 1, 0}, 1},
        {PATH_CIRCLE_FORWARD, {0, -SIZE / 2, 0}, {1, 0, 0}, 0},
        {PATH_CIRCLE_BACKWARD, {0, -SIZE / 2, 0}, {-1, 0, 0}, 0},
    };
    static vec3 p[N + 1];

    (void)state;
    for (size_t k = 0; k < sizeof(c) / sizeof(c[0]); k++)
        for (int h = 0; h < 2; h++) {
            struct desc_movement m = mv(-1, c[k].path, SIZE, 1, SPEED_NORMAL);
            vec3 turn = {0, 0, 0}, a, b, x;
            float sense = c[k].mirrored ? (float)hands[h] : 1.0f;

            trace(&m, hands[h], N, p);
            for (int i = 0; i <= N; i++) {
                assert_float_equal(glm_vec3_distance(p[i], (float *)c[k].centre), SIZE / 2, 0.01f * SIZE / 2);
                assert_float_equal(glm_vec3_dot(p[i], (float *)c[k].axis), 0.0f, 1e-6f); /* in its plane */
                if (c[k].centre[2] > 0)
                    assert_true(p[i][2] > -1e-6f);
            }
            for (int i = 0; i < N; i++) {
                glm_vec3_sub(p[i], (float *)c[k].centre, a);
                glm_vec3_sub(p[i + 1], (float *)c[k].centre, b);
                glm_vec3_cross(a, b, x);
                glm_vec3_add(turn, x, turn);
            }
            /* twice the area swept, along the axis of the turn */
            assert_float_equal(glm_vec3_dot(turn, (float *)c[k].axis) / 2,
                               sense * GLM_PIf * SIZE * SIZE / 4, 0.02f * GLM_PIf * SIZE * SIZE / 4);
        }
}

/* Semicircles: diameter SIZE from the start to SIZE sideways (towards the
 * midline: +X for the right hand), bulging one way by SIZE/2. */
static void test_semicircles(void **state)
{
    static const struct {
        int path;
        int axis;
        float sign;
    } bulges[] = {
        {PATH_SEMICIRCLE_DOWN, 1, -1},
        {PATH_SEMICIRCLE_UP, 1, 1},
        {PATH_SEMICIRCLE_AWAY, 2, 1},
        {PATH_SEMICIRCLE_SELF, 2, -1},
    };
    static vec3 p[N + 1];

    (void)state;
    for (int b = 0; b < 4; b++)
        for (int h = 0; h < 2; h++) {
            struct desc_movement m = mv(-1, bulges[b].path, SIZE, 1, SPEED_NORMAL);
            vec3 mid = {hands[h] * SIZE / 2, 0, 0};
            int other = 3 - bulges[b].axis;
            float peak = 0;

            trace(&m, hands[h], N, p);
            assert_near3(p[N], hands[h] * SIZE, 0, 0, 1e-6f);
            for (int i = 0; i <= N; i++) {
                float bulge = bulges[b].sign * p[i][bulges[b].axis];

                assert_true(bulge > -1e-6f);
                assert_true(fabsf(p[i][other]) < 1e-6f);
                assert_float_equal(glm_vec3_distance(p[i], mid), SIZE / 2, 1e-5f);
                peak = fmaxf(peak, bulge);
            }
            assert_float_equal(peak, SIZE / 2, 1e-4f);
        }
}

/* The distance from p to the segment a-b. */
static float to_segment(vec3 p, vec3 a, vec3 b)
{
    vec3 ab, ap, foot;
    float f;

    glm_vec3_sub(b, a, ab);
    glm_vec3_sub(p, a, ap);
    f = glm_clamp(glm_vec3_dot(ap, ab) / glm_vec3_norm2(ab), 0, 1);
    glm_vec3_copy(a, foot);
    glm_vec3_muladds(ab, f, foot);
    return glm_vec3_distance(p, foot);
}

/* A diamond hanging from the start, diagonals SIZE: it visits its four
 * corners, keeps to its four edges and turns four times (one at the start). */
static void test_rhombus(void **state)
{
    static vec3 p[N + 1];
    const float r = SIZE / 2;

    (void)state;
    for (int h = 0; h < 2; h++) {
        struct desc_movement m = mv(-1, PATH_RHOMBUS, SIZE, 1, SPEED_NORMAL);
        vec3 corner[5] = {{0, 0, 0}, {hands[h] * r, -r, 0}, {0, -SIZE, 0}, {-hands[h] * r, -r, 0},
                          {0, 0, 0}};
        vec3 heading = {0, 0, 0}, first = {0, 0, 0}, d;
        int turned = 0;

        trace(&m, hands[h], N, p);
        for (int c = 0; c < 4; c++) {
            float nearest = 1;

            for (int i = 0; i <= N; i++)
                nearest = fminf(nearest, glm_vec3_distance(p[i], corner[c]));
            assert_true(nearest < 1e-4f);
        }
        for (int i = 0; i <= N; i++) {
            float off = 1;

            for (int e = 0; e < 4; e++)
                off = fminf(off, to_segment(p[i], corner[e], corner[e + 1]));
            assert_true(off < 1e-5f);
        }
        for (int i = 0; i < N; i++) {
            if (step(p, i, -1) < 1e-5f)
                continue;
            glm_vec3_sub(p[i + 1], p[i], d);
            glm_vec3_normalize(d);
            if (glm_vec3_norm(heading) > 0 && glm_vec3_dot(d, heading) < 0.5f)
                turned++;
            if (glm_vec3_norm(first) == 0)
                glm_vec3_copy(d, first);
            glm_vec3_copy(d, heading);
        }
        turned += glm_vec3_dot(heading, first) < 0.5f;
        assert_int_equal(turned, 4);
    }
}

/* Waves travel SIZE sideways oscillating twice vertically (three crossings
 * of the level between the ends); the deep one more than twice as deep. */
static void test_waves(void **state)
{
    static vec3 p[N + 1];
    float amp[2];

    (void)state;
    for (int w = 0; w < 2; w++) {
        struct desc_movement m = mv(-1, w ? PATH_WAVE_DEEP : PATH_WAVE_SHALLOW, SIZE, 1, SPEED_NORMAL);
        int crossings = 0, last = 0;

        amp[w] = 0;
        trace(&m, 1, N, p);
        assert_near3(p[N], SIZE, 0, 0, 1e-5f);
        for (int i = 0; i <= N; i++) {
            int sign = p[i][1] > 1e-6f ? 1 : p[i][1] < -1e-6f ? -1 : 0;

            amp[w] = fmaxf(amp[w], fabsf(p[i][1]));
            if (sign && last && sign != last)
                crossings++;
            if (sign)
                last = sign;
            if (i < N)
                assert_true(p[i + 1][0] >= p[i][0]);
        }
        assert_int_equal(crossings, 3);
    }
    assert_float_equal(amp[0], 0.15f * SIZE, 0.003f * SIZE);
    assert_float_equal(amp[1], 0.35f * SIZE, 0.003f * SIZE);
    assert_true(amp[1] / amp[0] > 2);
}

/* The curve: chord SIZE at 45 deg sideways and up, setting off sideways,
 * arriving upwards, bowed below its chord. */
static void test_curve(void **state)
{
    static vec3 p[N + 1];
    struct desc_movement m = mv(-1, PATH_CURVE, SIZE, 1, SPEED_NORMAL);

    (void)state;
    for (int h = 0; h < 2; h++) {
        trace(&m, hands[h], N, p);
        assert_near3(p[N], hands[h] * D * SIZE, D * SIZE, 0, 1e-5f);
        for (int i = 0; i < N; i++) {
            assert_true(hands[h] * (p[i + 1][0] - p[i][0]) >= 0);
            assert_true(p[i + 1][1] >= p[i][1]);
            assert_true(p[i][1] <= hands[h] * p[i][0] + 1e-6f);
        }
        assert_true(fabsf(p[1][0]) > 5 * fabsf(p[1][1]));
        assert_true(fabsf(p[N][1] - p[N - 1][1]) > 5 * fabsf(p[N][0] - p[N - 1][0]));
    }
}

/* Three stairs down and sideways (chord SIZE): x never goes back and rests
 * while the hand drops, y rests while it travels, and the hand pauses on
 * the two inner landings. */
static void test_stepped(void **state)
{
    static vec3 p[N + 1];
    struct desc_movement m = mv(-1, PATH_STEPPED, SIZE, 1, SPEED_NORMAL);
    int landing[2];

    (void)state;
    trace(&m, 1, N, p);
    assert_near3(p[N], D * SIZE, -D * SIZE, 0, 1e-5f);
    for (int i = 0; i < N; i++) {
        assert_true(p[i + 1][0] >= p[i][0]);
        assert_true(p[i + 1][1] <= p[i][1]);
    }
    assert_int_equal(still_runs(p, N, 0, 0.0f, 10, NULL, 0), 3);
    assert_int_equal(still_runs(p, N, 1, 0.0f, 10, NULL, 0), 3);
    assert_int_equal(still_runs(p, N, -1, 1e-4f * SIZE, 10, landing, 2), 2);
    for (int l = 0; l < 2; l++)
        assert_near3(p[landing[l] + 1], D * SIZE * (l + 1) / 3, -D * SIZE * (l + 1) / 3, 0, 1e-5f);
}

/* n goes and n - 1 returns: the end is reached n times, with 2n - 2 turns
 * in between, for a direction and a path; a circle's laps likewise. */
static void test_repetition(void **state)
{
    static vec3 p[3 * N + 1];
    vec3 top = {0, SIZE, 0}, side = {SIZE, 0, 0}, bottom = {0, -SIZE, 0};

    (void)state;
    for (int n = 1; n <= 6; n++) {
        struct desc_movement up = mv(MOVE_UP, -1, SIZE, n, SPEED_NORMAL);
        struct desc_movement semi = mv(-1, PATH_SEMICIRCLE_DOWN, SIZE, n, SPEED_NORMAL);
        struct desc_movement circ = mv(-1, PATH_CIRCLE_CW, SIZE, n, SPEED_NORMAL);

        trace(&up, 1, 3 * N, p);
        assert_int_equal(arrivals(p, 3 * N, top, 1e-3f * SIZE), n);
        assert_int_equal(turns(p, 3 * N, 1), 2 * n - 2);
        trace(&semi, 1, 3 * N, p);
        assert_int_equal(arrivals(p, 3 * N, side, 1e-3f * SIZE), n);
        assert_int_equal(turns(p, 3 * N, 0), 2 * n - 2);
        assert_near3(p[3 * N], SIZE, 0, 0, 1e-6f);
        trace(&circ, 1, 3 * N, p);
        assert_int_equal(arrivals(p, 3 * N, bottom, 2e-2f * SIZE), n);
    }
}

static void test_durations(void **state)
{
    (void)state;
    for (int i = 0; i < NKINDS; i++)
        for (int r = 1; r <= 6; r++) {
            struct desc_movement m = kind(i, r, SPEED_NORMAL);
            float normal = movement_duration(&m);
            int legs = movement_closed(&m) ? 1 : 2 * r - 1;

            m.speed = SPEED_FAST;
            float fast = movement_duration(&m);
            m.speed = SPEED_SLOW;
            float slow = movement_duration(&m);
            m.speed = SPEED_INTERMITTENT;
            float inter = movement_duration(&m);

            assert_true(normal >= 0.3f * r - 1e-6f);
            assert_true(fast < normal && normal < slow);
            assert_float_equal(fast / normal, 0.6f, 1e-5f);
            assert_float_equal(slow / normal, 1.6f, 1e-5f);
            /* two holds of 0.12 s in every traversal */
            assert_float_equal(inter - normal, legs * 2 * 0.12f, 1e-4f);
        }
}

/* From a hand speed of 0.4 m/s along the path, at least 0.3 s a repetition. */
static void test_duration_from_path_length(void **state)
{
    struct desc_movement line = mv(MOVE_RIGHT, -1, 0.4f, 1, SPEED_NORMAL);
    struct desc_movement circ = mv(-1, PATH_CIRCLE_CCW, 0.2f, 1, SPEED_NORMAL);
    struct desc_movement semi = mv(-1, PATH_SEMICIRCLE_UP, 0.2f, 1, SPEED_NORMAL);
    struct desc_movement tiny = mv(MOVE_UP, -1, 0.05f, 2, SPEED_NORMAL);

    (void)state;
    assert_float_equal(movement_duration(&line), 1.0f, 1e-5f);
    assert_float_equal(movement_duration(&circ), GLM_PIf * 0.2f / 0.4f, 0.01f);
    assert_float_equal(movement_duration(&semi), GLM_PIf * 0.1f / 0.4f, 0.01f);
    assert_float_equal(movement_duration(&tiny), 0.6f, 1e-5f);
    line.repeat = 3;
    assert_float_equal(movement_duration(&line), 3.0f, 1e-5f);
}

/* Intermittent: the traversal in three equal pieces with two holds of about
 * 0.12 s between them, and still the whole way; normal speed never holds. */
static void test_intermittent(void **state)
{
    static vec3 p[1000 + 1];
    struct desc_movement m = mv(MOVE_RIGHT, -1, 0.3f, 1, SPEED_INTERMITTENT);
    struct desc_movement circ = mv(-1, PATH_CIRCLE_CW, SIZE, 1, SPEED_INTERMITTENT);
    float dur = movement_duration(&m);
    int min_len = (int)(0.1f / dur * 1000), hold[2];

    (void)state;
    float peak = max_step(&m, 1, 1000, p);

    assert_int_equal(still_runs(p, 1000, -1, 1e-7f, min_len, hold, 2), 2);
    /* each piece slows to rest before its hold rather than stopping dead */
    for (int k = 0; k < 2; k++)
        assert_true(step(p, hold[k] - 1, -1) < 0.05f * peak);
    assert_near3(p[hold[0]], -0.1f, 0, 0, 1e-5f);
    assert_near3(p[hold[1]], -0.2f, 0, 0, 1e-5f);
    assert_near3(p[1000], -0.3f, 0, 0, 1e-6f);
    assert_int_equal(still_runs(p, 1000, -1, 1e-7f, (int)(0.14f / dur * 1000), NULL, 0), 0);

    dur = movement_duration(&circ);
    trace(&circ, -1, 1000, p);
    assert_int_equal(still_runs(p, 1000, -1, 1e-7f, (int)(0.1f / dur * 1000), hold, 2), 2);
    /* a third and two thirds of the way round: 120 and 240 deg from the top */
    assert_near3(p[hold[0]], -SIZE / 2 * sinf(GLM_PIf * 2 / 3), SIZE / 2 * (cosf(GLM_PIf * 2 / 3) - 1),
                 0, 1e-5f);
    assert_near3(p[hold[1]], -SIZE / 2 * sinf(GLM_PIf * 4 / 3), SIZE / 2 * (cosf(GLM_PIf * 4 / 3) - 1),
                 0, 1e-5f);
    assert_true(glm_vec3_norm(p[1000]) < 1e-6f);

    m.speed = SPEED_NORMAL;
    trace(&m, 1, 1000, p);
    assert_int_equal(still_runs(p, 1000, -1, 1e-7f, 20, NULL, 0), 0);
}

/* No jumps, whatever the kind, speed, repetition or hand: one repetition in
 * 200 samples never steps a tenth of the size; repeated ones are sampled
 * four times finer and their longest step must shrink with it, which a
 * jump would not. */
static void test_continuity(void **state)
{
    static vec3 p[4 * 200 * 6 + 1];
    static const int repeats[] = {2, 6};

    (void)state;
    for (int i = 0; i < NKINDS; i++)
        for (int s = 0; s < SPEED_N; s++)
            for (int h = 0; h < 2; h++) {
                struct desc_movement m = kind(i, 1, s);

                assert_true(max_step(&m, hands[h], 200, p) < SIZE / 10);
                for (int r = 0; r < 2; r++) {
                    int n = 200 * repeats[r];

                    m = kind(i, repeats[r], s);
                    assert_true(max_step(&m, hands[h], 4 * n, p) < max_step(&m, hands[h], n, p) / 2);
                }
            }
}

/* At normal speed one stroke moves the hand at a natural pace: its peak
 * speed between 0.4 and 1.2 m/s for every kind. */
static void test_peak_speed(void **state)
{
    static vec3 p[1000 + 1];

    (void)state;
    for (int i = 0; i < NKINDS; i++) {
        struct desc_movement m = kind(i, 1, SPEED_NORMAL);
        float peak = max_step(&m, 1, 1000, p) / (movement_duration(&m) / 1000);

        assert_true(peak > 0.4f && peak < 1.2f);
    }
}

/* The left hand mirrors the right one's X, except in the vertical
 * two-handed directions, where it mirrors Y instead (their X is 0). */
static void test_mirror(void **state)
{
    (void)state;
    for (int i = 0; i < NKINDS; i++) {
        int vertical = i == MOVE_TOGETHER_V || i == MOVE_APART_V || i == MOVE_ALTERNATE_UP_DOWN;

        for (int s = 0; s < SPEED_N; s++) {
            struct desc_movement m = kind(i, 2, s);

            for (int k = 0; k <= 50; k++) {
                vec3 r, l;

                at(&m, 1, k / 50.0f, r);
                at(&m, -1, k / 50.0f, l);
                if (vertical)
                    assert_near3(l, r[0], -r[1], r[2], 1e-7f);
                else
                    assert_near3(l, -r[0], r[1], r[2], 1e-7f);
            }
        }
    }
}

/* Finite and bounded at the extremes of size and repetition. */
static void test_finite_and_bounded(void **state)
{
    static const float sizes[] = {0.005f, 0.6f};

    (void)state;
    for (int i = 0; i < NKINDS; i++)
        for (int z = 0; z < 2; z++)
            for (int s = 0; s < SPEED_N; s++) {
                struct desc_movement m = kind(i, 6, s);

                m.size = sizes[z];
                assert_true(isfinite(movement_duration(&m)) && movement_duration(&m) > 0);
                for (int k = 0; k <= 300; k++) {
                    vec3 p;

                    at(&m, -1, k / 300.0f, p);
                    assert_true(glm_vec3_norm(p) <= 1.05f * sizes[z]);
                }
            }
}

static void assert_refused(struct desc_movement m, float hand, float t)
{
    vec3 out = {42, 42, 42};

    assert_int_equal(movement_at(&m, hand, t, out), -EINVAL);
    assert_near3(out, 42, 42, 42, 0);
}

static void test_einval(void **state)
{
    struct desc_movement ok = mv(MOVE_UP, -1, SIZE, 1, SPEED_NORMAL);
    struct desc_movement bad[] = {
        mv(MOVE_UP, PATH_RHOMBUS, SIZE, 1, SPEED_NORMAL),
        mv(-1, -1, SIZE, 1, SPEED_NORMAL),
        mv(MOVE_N, -1, SIZE, 1, SPEED_NORMAL),
        mv(-2, PATH_CURVE, SIZE, 1, SPEED_NORMAL),
        mv(-1, PATH_N, SIZE, 1, SPEED_NORMAL),
        mv(MOVE_UP, -1, 0.0049f, 1, SPEED_NORMAL),
        mv(MOVE_UP, -1, 0.61f, 1, SPEED_NORMAL),
        mv(MOVE_UP, -1, NAN, 1, SPEED_NORMAL),
        mv(MOVE_UP, -1, INFINITY, 1, SPEED_NORMAL),
        mv(MOVE_UP, -1, SIZE, 0, SPEED_NORMAL),
        mv(MOVE_UP, -1, SIZE, 7, SPEED_NORMAL),
        mv(MOVE_UP, -1, SIZE, 1, -1),
        mv(-1, PATH_CIRCLE_CW, SIZE, 1, SPEED_N),
    };
    vec3 a, b;

    (void)state;
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        assert_refused(bad[i], 1, 0.5f);
        assert_int_equal(movement_check(&bad[i]), -EINVAL);
        assert_float_equal(movement_duration(&bad[i]), 0, 0);
        assert_int_equal(movement_closed(&bad[i]), 0);
    }
    bad[12].speed = SPEED_NORMAL;
    assert_int_equal(movement_closed(&bad[12]), 1);
    assert_int_equal(movement_check(&ok), 0);
    assert_int_equal(movement_check(NULL), -EINVAL);
    assert_int_equal(movement_at(NULL, 1, 0.5f, a), -EINVAL);
    assert_int_equal(movement_at(&ok, 1, 0.5f, NULL), -EINVAL);
    assert_refused(ok, 0, 0.5f);
    assert_refused(ok, 2, 0.5f);
    assert_refused(ok, 0.5f, 0.5f);
    assert_refused(ok, NAN, 0.5f);
    assert_refused(ok, 1, -0.01f);
    assert_refused(ok, 1, 1.01f);
    assert_refused(ok, 1, NAN);
    /* rounding overshoots are clamped */
    at(&ok, 1, 1.0f + 5e-5f, a);
    at(&ok, 1, 1.0f, b);
    assert_near3(a, b[0], b[1], b[2], 0);
    at(&ok, 1, -5e-5f, a);
    assert_near3(a, 0, 0, 0, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_all_start_at_zero),
        cmocka_unit_test(test_directions_end_along_their_vector),
        cmocka_unit_test(test_directions_are_straight),
        cmocka_unit_test(test_profiles),
        cmocka_unit_test(test_closed),
        cmocka_unit_test(test_circle_radius),
        cmocka_unit_test(test_circle_winding),
        cmocka_unit_test(test_circle_start),
        cmocka_unit_test(test_ellipse),
        cmocka_unit_test(test_repetition_manner),
        cmocka_unit_test(test_amplitude),
        cmocka_unit_test(test_travel),
        cmocka_unit_test(test_circle_planes),
        cmocka_unit_test(test_semicircles),
        cmocka_unit_test(test_rhombus),
        cmocka_unit_test(test_waves),
        cmocka_unit_test(test_curve),
        cmocka_unit_test(test_stepped),
        cmocka_unit_test(test_repetition),
        cmocka_unit_test(test_durations),
        cmocka_unit_test(test_duration_from_path_length),
        cmocka_unit_test(test_intermittent),
        cmocka_unit_test(test_continuity),
        cmocka_unit_test(test_peak_speed),
        cmocka_unit_test(test_mirror),
        cmocka_unit_test(test_finite_and_bounded),
        cmocka_unit_test(test_einval),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
