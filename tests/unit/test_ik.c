/* Unit tests of ik_arm on the default skeleton: reachable targets in front
 * of the body are reached within 1 mm with the asked hand orientation, all
 * angles inside rom_range, the elbow bent the right way and hanging low;
 * orientations the wrist's range forbids are reported with the reachable
 * one; unreachable targets give -ERANGE; the two arms mirror each other;
 * contacts with body sites land on the skin; given the body's solids, the
 * arm keeps out of them; asked for the nearest orientation, an unreachable
 * one is given up with the elbow kept down, and a hand hanging at the chest
 * is held with the elbow below the shoulder-wrist line. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <math.h>
#include <string.h>

#include "engine/body.h"
#include "engine/collide.h"
#include "engine/hand.h"
#include "engine/ik.h"
#include "engine/rom.h"

#define POS_TOL 1e-3f  /* metres */
#define ROT_TOL 3.0f   /* degrees */
#define SLACK 1e-4f    /* radians, for rom_check */

static struct avatar avatar;
static const struct skel *skel;

static int setup(void **state)
{
    (void)state;
    if (avatar_generate(&avatar) < 0)
        return -1;
    skel = &avatar.skel;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    avatar_free(&avatar);
    return 0;
}

static int side_bone(int side, const char *name)
{
    char full[SKEL_NAME_MAX];

    snprintf(full, sizeof(full), "%s%s", side == HAND_LEFT ? "left" : "right", name);
    return skel_find(skel, full);
}

/* The palm's centre in the hand bone's frame (the palm faces local -Y). */
static void palm_point(int side, vec3 out)
{
    glm_vec3_copy((vec3){side == HAND_LEFT ? 0.05f : -0.05f, -0.02f, 0}, out);
}

/* The straight index fingertip in the hand bone's frame. */
static void fingertip_point(int side, vec3 out)
{
    int distal = side_bone(side, "IndexDistal");

    glm_vec3_copy((float *)skel->bones[distal].tail, out);
    for (int b = distal; b != side_bone(side, "Hand"); b = skel->bones[b].parent)
        glm_vec3_add(out, (float *)skel->bones[b].offset, out);
}

/* A world orientation given for the right hand, mirrored (x negated) for
 * the left one. */
static void orientation(int side, const vec3 palm_right, const vec3 fingers_right, mat4 out)
{
    vec3 palm, fingers;
    float m = side == HAND_LEFT ? -1.0f : 1.0f;

    glm_vec3_copy((vec3){m * palm_right[0], palm_right[1], palm_right[2]}, palm);
    glm_vec3_copy((vec3){m * fingers_right[0], fingers_right[1], fingers_right[2]}, fingers);
    assert_int_equal(hand_orientation(side, palm, fingers, out), 0);
}

static float rotation_error_deg(const mat4 a, const mat4 b)
{
    float tr = 0;

    for (int i = 0; i < 3; i++)
        tr += glm_vec3_dot((float *)a[i], (float *)b[i]);
    return glm_deg(acosf(glm_clamp((tr - 1) / 2, -1, 1)));
}

/* A solved pose measured by forward kinematics. */
struct result {
    int rc;
    float miss, pos_err, rot_err;
    vec3 shoulder, elbow, wrist, point;
    float angles[3 * SKEL_MAX_BONES];
};

static void solve_with(int side, const vec3 target, const mat4 rot, const vec3 point,
                       const struct ik_body *body, struct result *r)
{
    mat4 g[SKEL_MAX_BONES];
    int hand = side_bone(side, "Hand");

    memset(r, 0, sizeof(*r));
    r->rc = ik_arm(skel, side, target, rot, point, body, r->angles, &r->miss);
    assert_int_equal(skel_fk(skel, r->angles, g), 0);
    glm_mat4_mulv3(g[hand], (float *)point, 1.0f, r->point);
    r->pos_err = glm_vec3_distance(r->point, (float *)target);
    r->rot_err = rotation_error_deg(g[hand], rot);
    skel_bone_start(g, side_bone(side, "UpperArm"), r->shoulder);
    skel_bone_start(g, side_bone(side, "LowerArm"), r->elbow);
    skel_bone_start(g, hand, r->wrist);
}

/* The right arm's body for solves that keep out of it: the torso's solids
 * at rest, in the caller's solids (the body points into them) and cb
 * (static in the caller, as collide_init fills it whole). */
static void rest_arm_body(struct collide_body *cb, struct collide_solids *solids, struct ik_body *body)
{
    mat4 g[SKEL_MAX_BONES];
    float rest[3 * SKEL_MAX_BONES] = {0};

    assert_int_equal(collide_init(&avatar, cb), 0);
    assert_int_equal(skel_fk(skel, rest, g), 0);
    collide_solids_pose(cb, g, solids);
    assert_int_equal(collide_arm_body(cb, solids, HAND_RIGHT, body), 0);
}

/* The palm normal and the fingers' direction of the right hand in r. */
static void right_hand_axes(const struct result *r, vec3 palm, vec3 fingers)
{
    mat4 g[SKEL_MAX_BONES];
    int hand = side_bone(HAND_RIGHT, "Hand");

    assert_int_equal(skel_fk(skel, r->angles, g), 0);
    glm_vec3_negate_to(g[hand][1], palm);
    glm_vec3_negate_to(g[hand][0], fingers);
}

static void solve(int side, const vec3 target, const mat4 rot, const vec3 point, struct result *r)
{
    solve_with(side, target, rot, point, NULL, r);
}

/* Every angle inside its range; the elbow bent forwards only (the left
 * forearm's y is never positive, the right one's never negative). */
static void assert_anatomical(int side, const struct result *r)
{
    int bone = -1, axis = -1;
    float flex = r->angles[3 * side_bone(side, "LowerArm") + 1];

    if (rom_check(skel, r->angles, SLACK, &bone, &axis) < 0)
        print_error("%s axis %d out of range\n", skel->bones[bone].name, axis);
    assert_int_equal(rom_check(skel, r->angles, SLACK, &bone, &axis), 0);
    assert_true(side == HAND_LEFT ? flex <= SLACK : flex >= -SLACK);
}

/* The elbow hangs below the middle of the shoulder-wrist line. */
static void assert_elbow_low(const struct result *r)
{
    assert_true(r->elbow[1] < 0.5f * (r->shoulder[1] + r->wrist[1]));
}

/* A family of orientations and the box of targets (for the right hand;
 * x mirrored for the left) where the wrist's range allows them. */
struct family {
    const char *name;
    vec3 palm, fingers;
    float x[2], y[2], z[2];
};

static const struct family families[] = {
    {"palm down, fingers away", {0, -1, 0}, {0, 0, 1}, {-0.15f, -0.08f}, {1.15f, 1.40f}, {0.25f, 0.35f}},
    {"palm self, fingers left", {0, 0, -1}, {1, 0, 0}, {-0.15f, -0.08f}, {1.20f, 1.35f}, {0.25f, 0.35f}},
    {"palm self, fingers up", {0, 0, -1}, {0, 1, 0}, {-0.08f, -0.08f}, {1.40f, 1.55f}, {0.25f, 0.35f}},
};

#define GRID 4

static void test_reach_grid(void **state)
{
    float worst_pos = 0, worst_rot = 0;
    int n = 0;

    (void)state;
    for (int side = HAND_LEFT; side <= HAND_RIGHT; side++)
        for (size_t f = 0; f < sizeof(families) / sizeof(families[0]); f++)
            for (int i = 0; i < GRID * GRID * GRID; i++) {
                const struct family *fam = &families[f];
                float m = side == HAND_LEFT ? -1.0f : 1.0f;
                vec3 t = {m * glm_lerp(fam->x[0], fam->x[1], (float)(i % GRID) / (GRID - 1)),
                          glm_lerp(fam->y[0], fam->y[1], (float)(i / GRID % GRID) / (GRID - 1)),
                          glm_lerp(fam->z[0], fam->z[1], (float)(i / (GRID * GRID)) / (GRID - 1))};
                struct result r;
                vec3 point;
                mat4 rot;

                orientation(side, fam->palm, fam->fingers, rot);
                palm_point(side, point);
                solve(side, t, rot, point, &r);
                if (r.rc != 0 || r.pos_err > POS_TOL || r.rot_err > ROT_TOL)
                    print_error("%s side %d at (%.2f %.2f %.2f): rc %d, %.5f m, %.1f deg\n", fam->name, side,
                                t[0], t[1], t[2], r.rc, r.pos_err, r.rot_err);
                assert_int_equal(r.rc, 0);
                assert_float_equal(r.miss, 0, 0);
                assert_true(r.pos_err < POS_TOL);
                assert_true(r.rot_err < ROT_TOL);
                assert_anatomical(side, &r);
                assert_elbow_low(&r);
                worst_pos = fmaxf(worst_pos, r.pos_err);
                worst_rot = fmaxf(worst_rot, r.rot_err);
                n++;
            }
    print_message("reach grid: %d solves, worst position %.2f mm, worst orientation %.2f deg\n", n,
                  1000 * worst_pos, worst_rot);
}

/* Palm away with the fingers up (the fingerspelling hand) in front of the
 * shoulder needs about 90 degrees of pronation, 10 or more past the
 * forearm's range: the point is still reached, the angles stay in range and
 * the reachable orientation is reported. Palm up with the fingers away
 * needs slightly more supination than the range. */
/* Solves for a case written for the right hand, mirrored to `side`: the
 * palm (or, with fingertip, the index tip) to target with the hand's palm
 * and fingers facing as given. */
static void solve_case(int side, const vec3 palm, const vec3 fingers, const vec3 target,
                       bool fingertip, struct result *r)
{
    float m = side == HAND_LEFT ? -1.0f : 1.0f;
    vec3 t = {m * target[0], target[1], target[2]}, point;
    mat4 rot;

    orientation(side, palm, fingers, rot);
    if (fingertip)
        fingertip_point(side, point);
    else
        palm_point(side, point);
    solve(side, t, rot, point, r);
}

static void test_reachable_orientation(void **state)
{
    static const struct {
        const char *name;
        vec3 palm, fingers, target;
        float max_err;
    } cases[] = {
        {"fingerspelling, palm away, fingers up", {0, 0, 1}, {0, 1, 0}, {-0.15f, 1.45f, 0.30f}, 20},
        {"palm away, fingers up, at the eyes", {0, 0, 1}, {0, 1, 0}, {-0.15f, 1.55f, 0.30f}, 8},
        {"palm up, fingers away", {0, 1, 0}, {0, 0, 1}, {-0.12f, 1.25f, 0.30f}, 8},
    };

    (void)state;
    for (int side = HAND_LEFT; side <= HAND_RIGHT; side++)
        for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); c++) {
            struct result r;

            solve_case(side, cases[c].palm, cases[c].fingers, cases[c].target, false, &r);
            print_message("%s, side %d: position %.2f mm, orientation off by %.1f deg\n", cases[c].name, side,
                          1000 * r.pos_err, r.rot_err);
            assert_int_equal(r.rc, 0);
            assert_true(r.pos_err < POS_TOL);
            assert_true(r.rot_err < cases[c].max_err);
            assert_anatomical(side, &r);
            assert_elbow_low(&r);
        }
}

static void test_unreachable(void **state)
{
    (void)state;
    for (int side = HAND_LEFT; side <= HAND_RIGHT; side++) {
        float m = side == HAND_LEFT ? 1.0f : -1.0f;
        vec3 t = {m * 0.5f, 1.5f, 1.2f}, point, toward, arm;
        struct result r;
        mat4 rot;

        orientation(side, (vec3){0, -1, 0}, (vec3){0, 0, 1}, rot);
        palm_point(side, point);
        solve(side, t, rot, point, &r);
        assert_int_equal(r.rc, -ERANGE);
        assert_true(r.miss > 0.3f);
        assert_float_equal(r.miss, r.pos_err, 1e-4f);
        assert_anatomical(side, &r);
        /* the arm straight out towards it */
        assert_float_equal(r.angles[3 * side_bone(side, "LowerArm") + 1], 0, 1e-3f);
        glm_vec3_sub(r.wrist, r.shoulder, arm);
        glm_vec3_sub(t, r.shoulder, toward);
        glm_vec3_normalize(arm);
        glm_vec3_normalize(toward);
        assert_true(glm_vec3_dot(arm, toward) > 0.99f);
    }
}

static void test_mirror(void **state)
{
    static const float targets[][3] = {{-0.12f, 1.25f, 0.3f}, {-0.05f, 1.35f, 0.25f}, {-0.2f, 1.5f, 0.3f}};
    static const char *bones[] = {"UpperArm", "LowerArm", "Hand"};

    (void)state;
    for (size_t t = 0; t < sizeof(targets) / sizeof(targets[0]); t++) {
        vec3 right_t, left_t, rp, lp;
        struct result right, left;
        mat4 rr, lr;

        glm_vec3_copy((float *)targets[t], right_t);
        glm_vec3_copy((vec3){-right_t[0], right_t[1], right_t[2]}, left_t);
        orientation(HAND_RIGHT, (vec3){0, 0, -1}, (vec3){0.5f, 0.8f, 0}, rr);
        orientation(HAND_LEFT, (vec3){0, 0, -1}, (vec3){0.5f, 0.8f, 0}, lr);
        palm_point(HAND_RIGHT, rp);
        palm_point(HAND_LEFT, lp);
        solve(HAND_RIGHT, right_t, rr, rp, &right);
        solve(HAND_LEFT, left_t, lr, lp, &left);
        assert_int_equal(right.rc, left.rc);
        for (size_t b = 0; b < sizeof(bones) / sizeof(bones[0]); b++) {
            const float *a = &right.angles[3 * side_bone(HAND_RIGHT, bones[b])];
            const float *c = &left.angles[3 * side_bone(HAND_LEFT, bones[b])];

            assert_float_equal(a[0], c[0], 1e-3f);
            assert_float_equal(a[1], -c[1], 1e-3f);
            assert_float_equal(a[2], -c[2], 1e-3f);
        }
    }
}

/* Touching a body site: the hand point goes onto the site, within 1 cm of
 * the skin; held 5 cm out along the normal it stays clear. */
static void test_contacts(void **state)
{
    static const struct {
        int level;
        bool fingertip;
        vec3 palm, fingers; /* for the right hand */
    } cases[] = {
        {LEVEL_CHEST, false, {0, 0, -1}, {1, 0, 0}},     /* the palm flat on the chest */
        /* the index tip on the face: the finger up and back towards it, the palm to the left and the body */
        {LEVEL_CHIN, true, {1, 0, -0.5f}, {0.2f, 0.7f, -0.7f}},
        {LEVEL_MOUTH, true, {1, 0, -0.5f}, {0.2f, 0.7f, -0.7f}},
        {LEVEL_FOREHEAD, true, {1, 0, -0.5f}, {0.2f, 0.8f, -0.6f}},
    };

    (void)state;
    for (int side = HAND_LEFT; side <= HAND_RIGHT; side++)
        for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); c++)
            for (int away = 0; away <= 1; away++) {
                struct body_site site;
                struct result r;
                vec3 point, t;
                mat4 rot;
                float d;

                assert_int_equal(body_site(&avatar, cases[c].level, SIDE_CENTRE, &site), 0);
                glm_vec3_copy(site.point, t);
                glm_vec3_muladds(site.normal, away ? 0.05f : 0.0f, t);
                orientation(side, cases[c].palm, cases[c].fingers, rot);
                if (cases[c].fingertip)
                    fingertip_point(side, point);
                else
                    palm_point(side, point);
                solve(side, t, rot, point, &r);
                d = body_distance(&avatar, r.point);
                print_message("%s side %d %s: rc %d, %.2f mm from the target, %.1f mm from the skin, "
                              "orientation off by %.1f deg\n",
                              phon_id(PHON_LEVEL, cases[c].level), side, away ? "5 cm out" : "contact", r.rc,
                              1000 * r.pos_err, 1000 * d, r.rot_err);
                assert_int_equal(r.rc, 0);
                assert_anatomical(side, &r);
                if (away)
                    assert_true(d > 0.04f);
                else
                    assert_true(fabsf(d) < 0.01f);
            }
}

/* How deep the arm of a solved pose goes into the body: the upper arm
 * from 40% of its length (below the armpit) and the forearm's first 60%,
 * as ik.h leaves the armpit and the wrist out. */
static float arm_in_body(const struct result *r, const struct ik_body *body)
{
    vec3 a, b;

    glm_vec3_lerp((float *)r->shoulder, (float *)r->elbow, 0.4f, a);
    glm_vec3_lerp((float *)r->elbow, (float *)r->wrist, 0.6f, b);
    return fmaxf(body->depth(body->ctx, a, r->elbow, body->upper_radius),
                 body->depth(body->ctx, r->elbow, b, body->fore_radius));
}

/* With the body's solids to keep out of (collide.h), the elbow goes out
 * instead of the arm into the chest, the hand still on its target;
 * without them, the same contacts (the palm on the chest, across to its
 * other side the most) put the arm into it. */
static void test_keeps_out_of_body(void **state)
{
    static const struct {
        int side;
        vec3 palm, fingers; /* for the right hand */
    } cases[] = {
        {SIDE_CENTRE, {0, 0, -1}, {1, 0, 0}},
        {SIDE_LEFT, {0, 0, -1}, {1, 0, 0}},
        {SIDE_RIGHT, {0, 0, -1}, {1, 0, 0}},
    };
    static struct collide_body cb;
    struct collide_solids solids;
    struct ik_body body;
    float worst_free = 0.0f;

    (void)state;
    rest_arm_body(&cb, &solids, &body);
    for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); c++) {
        struct body_site site;
        struct result free_arm, kept;
        vec3 point;
        mat4 rot;
        float before, after;

        assert_int_equal(body_site(&avatar, LEVEL_CHEST, cases[c].side, &site), 0);
        orientation(HAND_RIGHT, cases[c].palm, cases[c].fingers, rot);
        palm_point(HAND_RIGHT, point);
        solve(HAND_RIGHT, site.point, rot, point, &free_arm);
        solve_with(HAND_RIGHT, site.point, rot, point, &body, &kept);
        before = arm_in_body(&free_arm, &body);
        after = arm_in_body(&kept, &body);
        print_message("target %zu: arm %.1f mm into the body when free, %.1f mm when kept out; "
                      "%.2f mm from the target, orientation off by %.1f deg\n",
                      c, 1000 * before, 1000 * after, 1000 * kept.pos_err, kept.rot_err);
        worst_free = fmaxf(worst_free, before);
        assert_true(after < 0.015f);
        assert_int_equal(kept.rc, 0);
        assert_true(kept.pos_err < POS_TOL);
        assert_anatomical(HAND_RIGHT, &kept);
    }
    assert_true(worst_free > 0.03f);
}

/* Head level and over the head, where signs touch the ear, the temple, the
 * forehead and the top of the head: the point is reached within 1 mm with
 * every angle in range; at the ear the elbow is out to the side (for the
 * right hand on the signer's right), over the head above the shoulder and
 * not across the body. */
static void test_head_level(void **state)
{
    static const struct {
        const char *name;
        bool fingertip, overhead;
        float out; /* metres: the elbow at least this far out to the side of the shoulder */
        vec3 palm, fingers, target; /* for the right hand */
    } cases[] = {
        /* the finger up and in towards the ear: straight up would put the wrist at the shoulder */
        {"index at the ear, palm left", true, false, 0.05f, {1, 0, 0}, {0.5f, 0.85f, 0}, {-0.08f, 1.62f, 0}},
        {"index at the temple", true, false, -1, {1, 0, 0}, {0, 1, 0}, {-0.07f, 1.65f, 0.06f}},
        {"palm on the top of the head", false, true, 0, {0, -1, 0}, {1, 0, 0}, {0, 1.72f, 0}},
        {"palm over the head", false, true, 0, {0, -1, 0}, {1, 0, 0}, {0.04f, 1.78f, 0}},
        {"palm over the head, fingers away", false, true, 0, {0, -1, 0}, {0, 0, 1}, {-0.02f, 1.80f, 0.05f}},
        {"palm away at the forehead", false, false, -1, {0, 0, 1}, {0, 1, 0}, {-0.03f, 1.64f, 0.12f}},
        {"salute at the forehead", true, false, -1, {0, -1, 0}, {1, 0, 0.3f}, {-0.04f, 1.66f, 0.10f}},
    };

    (void)state;
    for (int side = HAND_LEFT; side <= HAND_RIGHT; side++)
        for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); c++) {
            float m = side == HAND_LEFT ? -1.0f : 1.0f;
            struct result r;

            solve_case(side, cases[c].palm, cases[c].fingers, cases[c].target, cases[c].fingertip, &r);
            print_message("%s, side %d: rc %d, position %.2f mm, orientation off by %.1f deg, elbow "
                          "%.0f mm out, %.0f mm up\n",
                          cases[c].name, side, r.rc, 1000 * r.pos_err, r.rot_err,
                          -1000 * m * (r.elbow[0] - r.shoulder[0]), 1000 * (r.elbow[1] - r.shoulder[1]));
            assert_int_equal(r.rc, 0);
            assert_true(r.pos_err < POS_TOL);
            assert_anatomical(side, &r);
            assert_true(-m * (r.elbow[0] - r.shoulder[0]) > cases[c].out);
            if (cases[c].overhead)
                assert_true(r.elbow[1] > r.shoulder[1]);
        }
}

static void test_einval(void **state)
{
    float angles[3 * SKEL_MAX_BONES] = {0}, miss;
    mat4 rot = GLM_MAT4_IDENTITY_INIT;

    (void)state;
    assert_int_equal(ik_arm(skel, 2, (vec3){0, 1.3f, 0.3f}, rot, (vec3){0, 0, 0}, NULL, angles, &miss), -EINVAL);
    assert_int_equal(ik_arm(skel, HAND_LEFT, (vec3){NAN, 1.3f, 0.3f}, rot, (vec3){0, 0, 0}, NULL, angles, &miss),
                     -EINVAL);
    assert_int_equal(ik_arm(NULL, HAND_LEFT, (vec3){0, 1.3f, 0.3f}, rot, (vec3){0, 0, 0}, NULL, angles, &miss),
                     -EINVAL);
}

/* The right hand before the chest's centre, palm up, fingers away: with
 * the wrist's flexion kept to 78% of its range, the asked orientation at
 * the swivel that keeps every angle in range lifts the elbow over the
 * shoulder (the forearm pointing forward from in front of the shoulder
 * needs more supination than the forearm turns, so the whole arm turns
 * out). Asked for the nearest orientation (ik_body.nearest), the arm keeps
 * its elbow below the shoulder, every angle in range and the palm centre
 * on the target, and turns the hand as little as that allows: at least one
 * of the palm and the fingers stays within 30 degrees of the asked
 * direction. Where the asked orientation reads right without the search
 * (palm down, fingers away, to the right) the pose is the plain solve's. */
static void test_nearest_orientation(void **state)
{
    static struct collide_body cb;
    struct collide_solids solids;
    struct ik_body body;
    mat4 rot;
    vec3 point, target = {0.0f, 1.27f, 0.37f}, palm, fingers;
    struct result r, plain;

    (void)state;
    rest_arm_body(&cb, &solids, &body);
    body.wrist_share = 0.78f;
    body.nearest = 1;
    palm_point(HAND_RIGHT, point);
    orientation(HAND_RIGHT, (vec3){0, 1, 0}, (vec3){0, 0, 1}, rot);
    solve_with(HAND_RIGHT, target, rot, point, &body, &r);
    right_hand_axes(&r, palm, fingers);
    print_message("palm up, fingers away: palm %.0f deg off, fingers %.0f deg off, elbow %.1f cm over the shoulder\n",
                  glm_deg(glm_vec3_angle(palm, (vec3){0, 1, 0})), glm_deg(glm_vec3_angle(fingers, (vec3){0, 0, 1})),
                  100 * (r.elbow[1] - r.shoulder[1]));
    assert_int_equal(r.rc, 0);
    assert_true(r.pos_err < POS_TOL);
    assert_anatomical(HAND_RIGHT, &r);
    assert_true(r.elbow[1] <= r.shoulder[1] + 0.01f);
    assert_true(fminf(glm_vec3_angle(palm, (vec3){0, 1, 0}), glm_vec3_angle(fingers, (vec3){0, 0, 1})) <
                glm_rad(30.0f));
    body.nearest = 0;
    solve_with(HAND_RIGHT, target, rot, point, &body, &plain);
    assert_true(plain.elbow[1] > plain.shoulder[1] + 0.01f);
    body.nearest = 1;

    orientation(HAND_RIGHT, (vec3){0, -1, 0}, (vec3){0, 0, 1}, rot);
    target[0] = -0.12f;
    solve_with(HAND_RIGHT, target, rot, point, &body, &r);
    body.nearest = 0;
    solve_with(HAND_RIGHT, target, rot, point, &body, &plain);
    print_message("palm down, fingers away: orientation off by %.1f deg, as without the search\n", r.rot_err);
    assert_int_equal(r.rc, 0);
    assert_true(r.rot_err < 30.0f);
    assert_memory_equal(r.angles, plain.angles, sizeof(float) * 3 * (size_t)skel->n);
}

/* A hand held still in the air at the chest, palm to the body and fingers
 * hanging down (the letters Л, П, Т): the plain solve holds the elbow out
 * at shoulder height with the forearm across the chest, which no signer
 * does; asked for the nearest orientation, the elbow hangs below the middle
 * of the shoulder-wrist line while the hand still reads as asked (palm and
 * fingers within 30 degrees), on its target, every angle in range. */
static void test_hanging_hand(void **state)
{
    static struct collide_body cb;
    struct collide_solids solids;
    struct ik_body body;
    mat4 rot;
    vec3 point, target = {-0.19f, 1.27f, 0.39f}, palm, fingers;
    struct result r, plain;

    (void)state;
    rest_arm_body(&cb, &solids, &body);
    body.wrist_share = 0.78f;
    glm_vec3_copy((vec3){-0.05f, 0, 0}, point); /* the hand's centre on its axis */
    orientation(HAND_RIGHT, (vec3){0, 0, -1}, (vec3){0, -1, 0}, rot);
    solve_with(HAND_RIGHT, target, rot, point, &body, &plain);
    body.nearest = 1;
    solve_with(HAND_RIGHT, target, rot, point, &body, &r);
    right_hand_axes(&r, palm, fingers);
    print_message("palm self, fingers down: elbow %.1f cm below the shoulder (plain solve %.1f), "
                  "palm %.0f deg off, fingers %.0f deg off\n",
                  100 * (r.shoulder[1] - r.elbow[1]), 100 * (plain.shoulder[1] - plain.elbow[1]),
                  glm_deg(glm_vec3_angle(palm, (vec3){0, 0, -1})), glm_deg(glm_vec3_angle(fingers, (vec3){0, -1, 0})));
    assert_true(plain.elbow[1] > 0.5f * (plain.shoulder[1] + plain.wrist[1]));
    assert_int_equal(r.rc, 0);
    assert_true(r.pos_err < POS_TOL);
    assert_anatomical(HAND_RIGHT, &r);
    assert_elbow_low(&r);
    assert_true(glm_vec3_angle(palm, (vec3){0, 0, -1}) < glm_rad(30.0f));
    assert_true(glm_vec3_angle(fingers, (vec3){0, -1, 0}) < glm_rad(30.0f));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reach_grid), cmocka_unit_test(test_reachable_orientation),
        cmocka_unit_test(test_unreachable), cmocka_unit_test(test_mirror),
        cmocka_unit_test(test_contacts),   cmocka_unit_test(test_head_level),
        cmocka_unit_test(test_keeps_out_of_body), cmocka_unit_test(test_nearest_orientation),
        cmocka_unit_test(test_hanging_hand),
        cmocka_unit_test(test_einval),
    };

    return cmocka_run_group_tests(tests, setup, teardown);
}
