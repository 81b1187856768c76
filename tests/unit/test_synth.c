/* Unit tests of synthesis on the default avatar: every inventory member and
 * every seed sign synthesises, every joint stays in range, contacts land on
 * the skin, the arms stay out of the body, letters differ where their
 * descriptions differ, a pointing index sweeps without turning away,
 * left-handed signing mirrors, and bad descriptions are refused with the field's path. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/body.h"
#include "engine/collide.h"
#include "engine/hand.h"
#include "notation/desc.h"
#include "notation/inv.h"
#include "engine/rom.h"
#include "engine/synth.h"

#define RANGE_SLACK 0.0175f /* 1 degree */
#define CONTACT_MM 10.0f
#define ARM_SINK_MM 15.0f /* arm skin under the body's: capsule IK against a skinned mesh */
#define ARMPIT 0.5f       /* of the upper arm from the shoulder: left out of the arm check */
#define ARM_EVERY 3       /* frames between two checks of arms and hands */
#define CROSSED_MM 25.0f  /* the left arm in the right one's capsules (ik's slack is 10) */
#define STEP_DEG 20.0f    /* a bone turns at most this far between two frames at 30 fps (issue 9) */

static struct avatar avatar;
static struct collide_body body;
static struct body_grid *grid;
static struct inventory inv;
static json_t *lexicon;
static float neutral[SKEL_MAX_BONES * 3];

static int setup(void **state)
{
    json_t *doc = json_load_file("schema/seed/inventory.json", 0, NULL);
    json_t *demo = json_load_file("schema/seed/signs.json", 0, NULL);
    struct motion m;
    char err[256];

    (void)state;
    lexicon = json_load_file("schema/seed/lexicon.json", 0, NULL);
    if (!doc || !demo || !lexicon || avatar_generate(&avatar) < 0 || collide_init(&avatar, &body) < 0 ||
        body_grid_new(&avatar, &grid) < 0 ||
        inv_load(doc, &inv, err, sizeof(err)) < 0)
        return -1;
    /* The neutral posture is the first hand-keyed entry. */
    if (motion_from_keys(json_object_get(json_array_get(json_object_get(demo, "signs"), 0), "keys"),
                         &avatar.skel, NULL, 0, NULL, &m, err, sizeof(err)) < 0)
        return -1;
    memcpy(neutral, m.frames, sizeof(float) * 3 * (size_t)avatar.skel.n);
    motion_free(&m);
    json_decref(doc);
    json_decref(demo);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    inv_free(&inv);
    body_grid_free(grid);
    avatar_free(&avatar);
    json_decref(lexicon);
    return 0;
}

/* Parses and synthesises; on failure prints the field and message. */
static int make(const json_t *description, int left, struct motion *m, struct desc_error *err)
{
    struct synth_opts o = {.left_handed = left};
    struct desc d;
    int rc = desc_parse(description, &inv, &d, err);

    if (rc == 0)
        rc = synth_sign(&d, &body, neutral, &o, m, err);
    return rc;
}

static void assert_joints_in_range(const struct motion *m, const char *what)
{
    for (int f = 0; f < m->nframes; f++) {
        int bone = -1, axis = -1;

        if (rom_check(&avatar.skel, &m->frames[(size_t)f * 3 * (size_t)m->nbones], RANGE_SLACK,
                      &bone, &axis) < 0) {
            vec3 lo, hi;

            rom_range(&avatar.skel, bone, lo, hi);
            fail_msg("%s: frame %d: %s axis %d = %.1f deg outside [%.1f, %.1f]", what, f,
                     avatar.skel.bones[bone].name, axis,
                     glm_deg(m->frames[(size_t)f * 3 * (size_t)m->nbones + 3 * (size_t)bone + (size_t)axis]),
                     glm_deg(lo[axis]), glm_deg(hi[axis]));
        }
    }
}

/* 1 when bone b is a hand or one of its fingers. */
static int hand_bone(int b)
{
    const char *n = avatar.skel.bones[b].name;

    return (strncmp(n, "right", 5) == 0 || strncmp(n, "left", 4) == 0) &&
           (strstr(n, "Hand") || strstr(n, "Thumb") || strstr(n, "Index") ||
            strstr(n, "Middle") || strstr(n, "Ring") || strstr(n, "Little"));
}

/* Vertex v of the mesh skinned (linear blend, as the page does) by the
 * global matrices g, rest the bones' rest positions. */
static void skinned(const mat4 *g, const vec3 *rest, uint32_t v, vec3 out)
{
    const struct mesh *me = &avatar.mesh;

    glm_vec3_zero(out);
    for (int j = 0; j < MESH_INFLUENCES; j++) {
        int b = me->joints[4 * v + j];
        vec3 local, t;

        glm_vec3_sub(&me->pos[3 * v], (float *)rest[b], local);
        glm_mat4_mulv3((vec4 *)g[b], local, 1.0f, t);
        glm_vec3_muladds(t, me->weights[4 * v + j], out);
    }
}

/* Which limb's skin vertex v is, as the body must keep it out: LIMB_HAND
 * bound mostly to a hand or finger, LIMB_ARM to a forearm or to an upper
 * arm below its top half (the armpit and the shoulder, whose skin folds
 * against the chest's side), else 0. */
enum { LIMB_ARM = 1, LIMB_HAND };

static int limb_skin(uint32_t v, const vec3 *rest)
{
    const struct mesh *me = &avatar.mesh;
    const char *n = avatar.skel.bones[me->joints[4 * v]].name;
    int b = me->joints[4 * v];
    vec3 off;

    if (me->weights[4 * v] < 0.5f)
        return 0;
    if (hand_bone(b))
        return LIMB_HAND;
    if (strstr(n, "LowerArm"))
        return LIMB_ARM;
    if (!strstr(n, "UpperArm"))
        return 0;
    glm_vec3_sub(&me->pos[3 * v], (float *)rest[b], off);
    return glm_vec3_dot(off, avatar.skel.bones[b].tail) > ARMPIT * glm_vec3_norm2(avatar.skel.bones[b].tail)
               ? LIMB_ARM
               : 0;
}

static float exact_distance(const vec3 p)
{
    return body_distance(&avatar, p);
}

/* The grid's signed distance: right within BODY_GRID_REACH of the skin,
 * which a limb crossing into the body passes on its way in. */
static float grid_distance(const vec3 p)
{
    return body_grid_distance(grid, p);
}

/* The smallest signed distance (metres, negative inside) from the posed
 * skin of `limb` to the body's, by `dist`: every `every`th vertex, of the
 * right side only when right_only. */
static float skin_to_body(const float *pose, int limb, int right_only, uint32_t every,
                          float (*dist)(const vec3 p))
{
    const struct mesh *me = &avatar.mesh;
    mat4 g[SKEL_MAX_BONES];
    vec3 rest[SKEL_MAX_BONES];
    float best = INFINITY;

    skel_fk(&avatar.skel, pose, g);
    skel_rest_positions(&avatar.skel, rest);
    for (uint32_t v = 0; v < me->nverts; v += every) {
        vec3 p;

        if (limb_skin(v, rest) != limb ||
            (right_only && strncmp(avatar.skel.bones[me->joints[4 * v]].name, "right", 5) != 0))
            continue;
        skinned(g, rest, v, p);
        best = fminf(best, dist(p));
    }
    return best;
}

/* The right hand's skin (a sample) to the body, exactly: about 0 when it
 * touches. */
static float hand_to_body(const float *pose)
{
    return skin_to_body(pose, LIMB_HAND, 1, 17, exact_distance);
}

/* How deep (metres) the left arm (the upper arm below the armpit, the
 * forearm's elbow side: what ik.h keeps out) goes into the capsules of the
 * right hand group (forearm, hand, fingers), which it was solved against:
 * crossed forearms lie one over the other. */
static float arms_crossed(const float *pose)
{
    int up = skel_find(&avatar.skel, "leftUpperArm"), fore = skel_find(&avatar.skel, "leftLowerArm");
    int hand = skel_find(&avatar.skel, "leftHand");
    struct collide_solids right = {.n = 0};
    mat4 g[SKEL_MAX_BONES];
    vec3 a, b;

    skel_fk(&avatar.skel, pose, g);
    collide_solids_add_hand(&body, g, HAND_RIGHT, &right);
    glm_vec3_lerp(g[up][3], g[fore][3], ARMPIT, a);
    glm_vec3_lerp(g[fore][3], g[hand][3], 0.6f, b);
    return fmaxf(collide_capsule_depth(&right, a, g[fore][3], avatar.capsule_radius[up]),
                 collide_capsule_depth(&right, g[fore][3], b, avatar.capsule_radius[fore]));
}

/* The most (degrees) a bone's world rotation turns from pose a to pose b. */
static float frame_turn(const float *a, const float *b)
{
    mat4 ga[SKEL_MAX_BONES], gb[SKEL_MAX_BONES];
    float most = 0.0f;

    skel_fk(&avatar.skel, a, ga);
    skel_fk(&avatar.skel, b, gb);
    for (int i = 0; i < avatar.skel.n; i++) {
        float tr = 0.0f;

        for (int k = 0; k < 3; k++)
            tr += glm_vec3_dot(ga[i][k], gb[i][k]);
        most = fmaxf(most, glm_deg(acosf(glm_clamp(0.5f * (tr - 1.0f), -1.0f, 1.0f))));
    }
    return most;
}

/* Checks one seed entry; returns 0 or prints what is wrong and returns -1. */
static int check_entry(json_t *entry)
{
    const char *gloss = json_string_value(json_object_get(entry, "gloss"));
    json_t *desc = json_object_get(entry, "description"), *phases = json_object_get(desc, "phases");
    struct desc_error err;
    struct motion m;
    int bad = 0;

    if (make(desc, 0, &m, &err) < 0) {
        print_error("%s: %s: %s\n", gloss, err.field, err.message);
        return -1;
    }
    if (m.nframes < 5 || m.nkeys != (int)json_array_size(phases)) {
        print_error("%s: %d frames, %d keys\n", gloss, m.nframes, m.nkeys);
        bad = -1;
    }
    for (int f = 0; f < m.nframes; f++) {
        int bone = -1, axis = -1;

        if (rom_check(&avatar.skel, &m.frames[(size_t)f * 3 * (size_t)m.nbones], RANGE_SLACK, &bone,
                      &axis) < 0) {
            print_error("%s: frame %d: %s axis %d out of range\n", gloss, f,
                        avatar.skel.bones[bone].name, axis);
            bad = -1;
            break;
        }
    }
    for (int f = 1; f < m.nframes; f++) {
        float turn = frame_turn(&m.frames[(size_t)(f - 1) * 3 * (size_t)m.nbones],
                                &m.frames[(size_t)f * 3 * (size_t)m.nbones]);

        if (turn > STEP_DEG) {
            print_error("%s: frame %d: a bone turns %.1f degrees in one frame\n", gloss, f, turn);
            bad = -1;
            break;
        }
    }
    for (int f = 0; f < m.nframes; f += ARM_EVERY) {
        const float *pose = &m.frames[(size_t)f * 3 * (size_t)m.nbones];
        float arm = skin_to_body(pose, LIMB_ARM, 0, 1, grid_distance);
        float hand = skin_to_body(pose, LIMB_HAND, 0, 1, grid_distance);
        float crossed = arms_crossed(pose);

        if (-arm * 1000.0f > ARM_SINK_MM || -hand * 1000.0f > CONTACT_MM || crossed * 1000.0f > CROSSED_MM) {
            print_error("%s: frame %d: an arm is %.1f mm and a hand %.1f mm inside the body, the left arm "
                        "%.1f mm in the right\n", gloss, f, -arm * 1000.0f, -hand * 1000.0f, crossed * 1000.0f);
            bad = -1;
            break;
        }
    }
    for (int k = 0; k < m.nkeys; k++) {
        json_t *ph = json_array_get(phases, (size_t)k);
        const float *key = &m.key_states[(size_t)k * 3 * (size_t)m.nbones];
        json_t *dom = json_object_get(json_object_get(ph, "dominant"), "location");
        float d = json_is_true(json_object_get(dom, "contact")) ? hand_to_body(key) : 0.0f;

        if (fabsf(d) * 1000.0f > CONTACT_MM) {
            print_error("%s: phase %d: the hand is %.1f mm from the body, not touching it\n", gloss,
                        k, d * 1000.0f);
            bad = -1;
        }
    }
    motion_free(&m);
    return bad;
}

static void test_lexicon_synthesises(void **state)
{
    json_t *entry;
    size_t i;
    int failed = 0;

    (void)state;
    assert_true(json_array_size(json_object_get(lexicon, "signs")) >= 83);
    json_array_foreach(json_object_get(lexicon, "signs"), i, entry)
        failed += check_entry(entry) < 0;
    assert_int_equal(failed, 0);
}

/* One-phase description of the dominant hand, for the inventory sweeps. */
static json_t *one(const char *shape, const char *palm, const char *fingers, const char *level,
                   const char *side, int contact)
{
    return json_pack("{s:[{s:{s:s, s:s, s:s, s:{s:s, s:s, s:b}}}]}", "phases", "dominant",
                     "handshape", shape, "palm", palm, "fingers", fingers, "location", "level",
                     level, "side", side, "contact", contact);
}

static void synth_ok(json_t *d, const char *what)
{
    struct desc_error err;
    struct motion m;

    if (make(d, 0, &m, &err) < 0)
        fail_msg("%s: %s: %s", what, err.field, err.message);
    assert_joints_in_range(&m, what);
    motion_free(&m);
    json_decref(d);
}

static void test_every_handshape(void **state)
{
    (void)state;
    for (int i = 0; i < inv.nshapes; i++)
        synth_ok(one(inv.shapes[i].id, "away", "up", "chest", "right", 0), inv.shapes[i].id);
}

static void test_every_orientation(void **state)
{
    (void)state;
    for (int p = 0; p < PALM_N; p++)
        for (int f = 0; f < DIR_N; f++) {
            vec3 pv, fv;
            char what[64];

            phon_palm_axis(p, pv);
            phon_direction_axis(f, fv);
            if (fabsf(glm_vec3_dot(pv, fv)) > 0.5f)
                continue;
            snprintf(what, sizeof(what), "palm %s, fingers %s", phon_id(PHON_PALM, p),
                     phon_id(PHON_DIRECTION, f));
            synth_ok(one("flat", phon_id(PHON_PALM, p), phon_id(PHON_DIRECTION, f), "chest",
                         "centre", 0),
                     what);
        }
}

static void test_every_location(void **state)
{
    (void)state;
    for (int l = 0; l < LEVEL_N; l++)
        for (int s = 0; s < SIDE_N; s++)
            for (int c = 0; c < 2; c++) {
                char what[96];

                snprintf(what, sizeof(what), "%s %s %s", phon_id(PHON_LEVEL, l),
                         phon_id(PHON_SIDE, s), c ? "contact" : "no contact");
                /* Over the head the flat hand lies on it; at the waist and
                 * below the index points down (at the thigh the palm faces
                 * in, so the fingertip reaches); elsewhere up. */
                synth_ok(l == LEVEL_ABOVE_HEAD
                             ? one("flat", "down", "away", phon_id(PHON_LEVEL, l), phon_id(PHON_SIDE, s), c)
                             : one("index", l == LEVEL_BELOW_WAIST ? "left" : "self",
                                   l >= LEVEL_WAIST ? "down" : "up", phon_id(PHON_LEVEL, l),
                                   phon_id(PHON_SIDE, s), c),
                         what);
            }
}

/* The right hand flat on the left cheek, brow and temple (palm to the
 * face, fingers up), its forearm across the face: the fingers point up, as
 * the description says, within 30 degrees (measured along the middle
 * finger in the posed skeleton), not leaning over to the left. */
static void test_left_face_fingers_up(void **state)
{
    static const char *const levels[] = {"brows", "eyes_ears", "cheeks"};
    int mid = skel_find(&avatar.skel, "rightMiddleProximal"), tip = skel_find(&avatar.skel, "rightMiddleDistal");

    (void)state;
    for (size_t k = 0; k < sizeof(levels) / sizeof(levels[0]); k++) {
        json_t *d = one("flat", "self", "up", levels[k], "left", 1);
        struct desc_error err;
        struct motion m;
        mat4 g[SKEL_MAX_BONES];
        vec3 a, b;
        float off;

        assert_int_equal(make(d, 0, &m, &err), 0);
        skel_fk(&avatar.skel, m.frames, g);
        skel_bone_start(g, mid, a);
        skel_bone_end(&avatar.skel, g, tip, b);
        glm_vec3_sub(b, a, b);
        off = glm_deg(glm_vec3_angle(b, (vec3){0, 1, 0}));
        print_message("%s left contact: fingers %.0f deg from up\n", levels[k], (double)off);
        assert_true(off < 30.0f);
        motion_free(&m);
        json_decref(d);
    }
}

/* The right hand held in the air before the left thigh is beyond the
 * arm's reach: it stops short, up and in, but stays before the left thigh
 * (its knuckles at least 90% as far left as the thigh's bone), not pulled
 * across to the midline. */
static void test_far_hand_keeps_side(void **state)
{
    json_t *d = one("flat", "self", "down", "below_waist", "left", 0);
    int knuckle = skel_find(&avatar.skel, "rightMiddleProximal"), thigh = skel_find(&avatar.skel, "leftUpperLeg");
    vec3 rest[SKEL_MAX_BONES], k;
    mat4 g[SKEL_MAX_BONES];
    struct desc_error err;
    struct motion m;

    (void)state;
    assert_int_equal(make(d, 0, &m, &err), 0);
    skel_rest_positions(&avatar.skel, rest);
    skel_fk(&avatar.skel, m.frames, g);
    skel_bone_start(g, knuckle, k);
    print_message("knuckles at x %.3f, the left thigh's bone at %.3f\n", (double)k[0], (double)rest[thigh][0]);
    assert_true(k[0] >= 0.9f * rest[thigh][0]);
    motion_free(&m);
    json_decref(d);
}

/* The right hand on the left thigh is beyond the arm's reach as the trunk
 * stands: the signer leans (the spine turns inside its range) and the
 * hand touches the skin; on the right thigh no lean is needed. */
static void test_lean_reaches_far_contact(void **state)
{
    int spine = skel_find(&avatar.skel, "spine");

    (void)state;
    for (int s = SIDE_LEFT; s <= SIDE_RIGHT; s += SIDE_RIGHT - SIDE_LEFT) {
        json_t *d = one("index", "left", "down", "below_waist", phon_id(PHON_SIDE, s), 1);
        struct desc_error err;
        struct motion m;
        float lean, touch;

        if (make(d, 0, &m, &err) < 0)
            fail_msg("%s: %s: %s", phon_id(PHON_SIDE, s), err.field, err.message);
        assert_joints_in_range(&m, phon_id(PHON_SIDE, s));
        lean = glm_vec3_norm(&m.key_states[3 * spine]);
        touch = hand_to_body(m.key_states);
        print_message("thigh %s: spine turned %.1f deg, hand %.1f mm from the skin\n",
                      phon_id(PHON_SIDE, s), glm_deg(lean), 1000.0f * touch);
        assert_true(fabsf(touch) * 1000.0f < CONTACT_MM);
        if (s == SIDE_LEFT)
            assert_true(lean > glm_rad(3.0f));
        else
            assert_true(lean < 1e-4f);
        motion_free(&m);
        json_decref(d);
    }
}

/* ВИ: the index, palm down, points away from chest right and sweeps 25 cm
 * to the left. Where the arm could not keep the finger pointing away at
 * the end of the sweep (it turned to the left, 33 degrees), the key state
 * is placed where it can: the straight index points away within 30
 * degrees at the key state and in the last frame. */
static void test_sweep_keeps_pointing(void **state)
{
    json_t *d = one("index", "down", "away", "chest", "right", 0);
    json_t *ph = json_array_get(json_object_get(d, "phases"), 0);
    int prox = skel_find(&avatar.skel, "rightIndexProximal"), dist = skel_find(&avatar.skel, "rightIndexDistal");
    struct desc_error err;
    struct motion m;

    (void)state;
    json_object_set_new(json_object_get(ph, "dominant"), "distance", json_real(0.3));
    json_object_set_new(ph, "movement", json_pack("{s:s, s:f}", "direction", "left", "size", 0.25));
    if (make(d, 0, &m, &err) < 0)
        fail_msg("%s: %s", err.field, err.message);
    for (int k = 0; k < 2; k++) {
        const float *pose = k ? &m.frames[(size_t)(m.nframes - 1) * (size_t)m.nbones * 3] : m.key_states;
        mat4 g[SKEL_MAX_BONES];
        vec3 from, to;
        float off;

        assert_int_equal(skel_fk(&avatar.skel, pose, g), 0);
        skel_bone_start(g, prox, from);
        glm_mat4_mulv3(g[dist], avatar.skel.bones[dist].tail, 1.0f, to);
        glm_vec3_sub(to, from, to);
        off = glm_deg(glm_vec3_angle(to, (vec3){0, 0, 1}));
        print_message("ВИ %s: the index %.0f deg from away\n", k ? "last frame" : "key state", off);
        assert_true(off < 30.0f);
    }
    motion_free(&m);
    json_decref(d);
}

static json_t *moving(const char *key, const char *id, const char *speed, int repeat, int hands)
{
    json_t *d = one("flat", "away", "up", "chest", hands == 2 ? "centre" : "right", 0);
    json_t *ph = json_array_get(json_object_get(d, "phases"), 0);

    json_object_set_new(ph, "movement", json_pack("{s:s, s:s, s:i}", key, id, "speed", speed,
                                                  "repeat", repeat));
    if (hands == 2)
        json_object_set_new(d, "hands", json_integer(2));
    return d;
}

static void test_every_movement(void **state)
{
    (void)state;
    for (int i = 0; i < MOVE_N; i++)
        for (int s = 0; s < SPEED_N; s++)
            synth_ok(moving("direction", phon_id(PHON_MOVE, i), phon_id(PHON_SPEED, s), 1 + s, 2),
                     phon_id(PHON_MOVE, i));
    for (int i = 0; i < PATH_N; i++)
        for (int h = 1; h <= 2; h++)
            synth_ok(moving("path", phon_id(PHON_PATH, i), "normal", h, h), phon_id(PHON_PATH, i));
    for (int i = 0; i < WRIST_N; i++)
        synth_ok(moving("wrist", phon_id(PHON_WRIST, i), "fast", 2, 1), phon_id(PHON_WRIST, i));
}

/* --- movement manners, measured on the frames --- */

/* The right hand's movement of description d: n (returned) frames of the
 * wrist's world position into p, and the speed (m/frame) from each frame
 * to the next into v (n - 1 of them). */
static int hand_track(json_t *d, vec3 *p, float *v, int max)
{
    int b = skel_find(&avatar.skel, "rightHand"), n;
    struct desc_error err;
    struct motion m;

    if (make(d, 0, &m, &err) < 0)
        fail_msg("%s: %s", err.field, err.message);
    assert_joints_in_range(&m, "manner");
    n = m.nframes < max ? m.nframes : max;
    for (int f = 0; f < n; f++) {
        mat4 g[SKEL_MAX_BONES];

        skel_fk(&avatar.skel, &m.frames[(size_t)f * 3 * (size_t)m.nbones], g);
        glm_vec3_copy(g[b][3], p[f]);
        if (f > 0)
            v[f - 1] = glm_vec3_distance(p[f], p[f - 1]);
    }
    motion_free(&m);
    json_decref(d);
    return n;
}

/* A flat hand at the chest moving `key` = id (size 0.15 m), with field =
 * value in its movement (field NULL: none). */
static json_t *manner_sign(const char *key, const char *id, const char *field, const char *value)
{
    json_t *d = one("flat", "away", "up", "chest", "right", 0);
    json_t *ph = json_array_get(json_object_get(d, "phases"), 0);
    json_t *mv = json_pack("{s:s, s:f}", key, id, "size", 0.15);

    if (field)
        json_object_set_new(mv, field, json_string(value));
    json_object_set_new(ph, "movement", mv);
    return d;
}

#define TRACK_MAX 600

/* Of speeds v (n), the peak, the first frame moving faster than 5% of it
 * (*first) and the last (*last). */
static float moving_span(const float *v, int n, int *first, int *last)
{
    float peak = 0.0f;

    for (int i = 0; i < n; i++)
        peak = fmaxf(peak, v[i]);
    *first = *last = -1;
    for (int i = 0; i < n; i++)
        if (v[i] > 0.05f * peak) {
            if (*first < 0)
                *first = i;
            *last = i;
        }
    return peak;
}

/* The longest run of frames slower than 5% of peak between first and last. */
static int still_inside(const float *v, float peak, int first, int last)
{
    int run = 0, most = 0;

    for (int i = first; i <= last; i++) {
        run = v[i] < 0.05f * peak ? run + 1 : 0;
        most = run > most ? run : most;
    }
    return most;
}

/* Tense (NOTATION.md): slower, held before and after each stroke.
 * Halting: at speed up to its end, then stopped dead. A plain stroke eases
 * in and out and, repeated, turns back without a stop. */
static void test_tense_and_halting(void **state)
{
    static vec3 p[TRACK_MAX];
    static float v[3][TRACK_MAX];
    const char *const manner[3] = {"plain", "tense", "halt"};
    int n[3], first[3], last[3], still[2];
    float peak[3], end[3];

    (void)state;
    for (int i = 0; i < 3; i++) {
        n[i] = hand_track(manner_sign("direction", "left", "manner", manner[i]), p, v[i], TRACK_MAX) - 1;
        peak[i] = moving_span(v[i], n[i], &first[i], &last[i]);
        /* the faster of the last two moving frames, of the peak */
        end[i] = fmaxf(v[i][last[i]], v[i][last[i] - 1]) / peak[i];
        print_message("%s: still for %d frames before the stroke, moving %d, peak %.1f mm/frame, "
                      "its last two frames at most %.0f%% of it\n", manner[i], first[i],
                      last[i] - first[i] + 1, 1000.0f * peak[i], 100.0f * end[i]);
    }
    assert_true(first[1] >= first[0] + 3);                           /* held before */
    assert_true(last[1] - first[1] > (last[0] - first[0]) * 5 / 4); /* slower */
    assert_true(peak[1] < 0.85f * peak[0]);
    assert_true(end[2] > 0.8f);                                      /* stopped at speed */
    assert_true(end[0] < 0.5f);                                      /* eased out */
    /* twice from the start: the tense hand stops between going and coming back */
    for (int i = 0; i < 2; i++) {
        json_t *d = manner_sign("direction", "left", "manner", manner[i]);

        json_object_set_new(json_object_get(json_array_get(json_object_get(d, "phases"), 0), "movement"),
                            "repeat", json_integer(2));
        n[i] = hand_track(d, p, v[i], TRACK_MAX) - 1;
        peak[i] = moving_span(v[i], n[i], &first[i], &last[i]);
        still[i] = still_inside(v[i], peak[i], first[i], last[i]);
        print_message("%s twice: still for %d frames between the strokes\n", manner[i], still[i]);
    }
    assert_true(still[0] <= 2);
    assert_true(still[1] >= 8);
}

/* A zigzag (the inventory: four sharp corners, up and down in turn, up
 * first, travelling to the signer's left): the hand's vertical way changes
 * sign four times while it travels left. */
static void test_zigzag(void **state)
{
    static vec3 p[TRACK_MAX];
    static float v[TRACK_MAX];
    int n, first, last, changes = 0, way = 0, first_way = 0;

    (void)state;
    n = hand_track(manner_sign("path", "zigzag", NULL, NULL), p, v, TRACK_MAX);
    moving_span(v, n - 1, &first, &last);
    for (int f = first; f <= last; f++) {
        float dy = p[f + 1][1] - p[f][1];
        int w = dy > 2e-4f ? 1 : dy < -2e-4f ? -1 : 0;

        if (w && way && w != way)
            changes++;
        if (w && !first_way)
            first_way = w;
        if (w)
            way = w;
    }
    print_message("zigzag: %d changes of vertical way, travelled %.1f cm left\n", changes,
                  100.0f * (p[last + 1][0] - p[first][0]));
    assert_int_equal(changes, 4);
    assert_int_equal(first_way, 1);
    assert_true(p[last + 1][0] - p[first][0] > 0.1f); /* +X: the signer's left */
}

/* Finger play (the inventory: the four fingers bend and stretch in turn,
 * index first): each knuckle bends, and not together. */
static void test_finger_play(void **state)
{
    static const char *const bones[4] = {"rightIndexProximal", "rightMiddleProximal", "rightRingProximal",
                                         "rightLittleProximal"};
    json_t *d = manner_sign("direction", "left", NULL, NULL);
    struct desc_error err;
    struct motion m;
    float lo[4], hi[4], mean[4] = {0}, cov = 0, var[2] = {0};
    int half[4];

    (void)state;
    json_object_set_new(json_array_get(json_object_get(d, "phases"), 0), "movement",
                        json_pack("{s:s, s:i}", "wrist", "finger_play", "repeat", 2));
    if (make(d, 0, &m, &err) < 0)
        fail_msg("%s: %s", err.field, err.message);
    assert_joints_in_range(&m, "finger play");
    for (int k = 0; k < 4; k++) {
        int b = skel_find(&avatar.skel, bones[k]);

        lo[k] = INFINITY;
        hi[k] = -INFINITY;
        half[k] = -1;
        for (int f = 0; f < m.nframes; f++) {
            float z = m.frames[(size_t)f * 3 * (size_t)m.nbones + 3 * (size_t)b + 2];

            lo[k] = fminf(lo[k], z);
            hi[k] = fmaxf(hi[k], z);
            mean[k] += z / (float)m.nframes;
        }
        /* the first frame past half way: which finger bends first */
        for (int f = 0; f < m.nframes && half[k] < 0; f++)
            if (m.frames[(size_t)f * 3 * (size_t)m.nbones + 3 * (size_t)b + 2] > 0.5f * (lo[k] + hi[k]))
                half[k] = f;
        print_message("finger play: %s bends %.0f deg, half way first at frame %d\n", bones[k],
                      glm_deg(hi[k] - lo[k]), half[k]);
        assert_true(hi[k] - lo[k] > glm_rad(15.0f));
    }
    for (int k = 1; k < 4; k++)
        assert_true(half[k] > half[k - 1]);
    /* the index and the little finger out of phase: little correlation */
    for (int f = 0; f < m.nframes; f++) {
        int bi = skel_find(&avatar.skel, bones[0]), bl = skel_find(&avatar.skel, bones[3]);
        float a = m.frames[(size_t)f * 3 * (size_t)m.nbones + 3 * (size_t)bi + 2] - mean[0];
        float c = m.frames[(size_t)f * 3 * (size_t)m.nbones + 3 * (size_t)bl + 2] - mean[3];

        cov += a * c;
        var[0] += a * a;
        var[1] += c * c;
    }
    print_message("finger play: index and little finger correlate %.2f\n", cov / sqrtf(var[0] * var[1]));
    assert_true(cov / sqrtf(var[0] * var[1]) < 0.5f);
    motion_free(&m);
    json_decref(d);
}

/* A two-handed phase moving `direction` with relation `key` = id; the
 * relation stands in for the hand's `replaced` field, and `field` = value
 * gives the other of palm and fingers. */
static void relation_ok(const char *key, const char *id, const char *replaced, const char *field,
                        const char *value, const char *direction)
{
    json_t *d = moving("direction", direction, "normal", 1, 2);
    json_t *ph = json_array_get(json_object_get(d, "phases"), 0);
    json_t *dom = json_object_get(ph, "dominant");

    json_object_set_new(ph, key, json_string(id));
    json_object_del(dom, replaced);
    json_object_set_new(dom, field, json_string(value));
    synth_ok(d, id);
}

static void test_every_relation_and_symmetry(void **state)
{
    (void)state;
    /* A relation sets the palms (or the fingers); the hand gives the rest. */
    for (int r = 0; r < PREL_N; r++) {
        int upright = r == PREL_FACING_HORIZONTAL || r == PREL_FACING_VERTICAL_PADS ||
                      r == PREL_FACING_TOUCHING || r == PREL_BOTH_SELF_APART ||
                      r == PREL_AWAY_INDEX_SIDES;

        relation_ok("relation", phon_id(PHON_PALM_RELATION, r), "palm", "fingers",
                    upright ? "up" : "away", "down");
    }
    for (int r = 0; r < DREL_N; r++) {
        int vertical = r == DREL_TOWARDS_V_APART || r == DREL_TOWARDS_V_TOUCHING;

        relation_ok("finger_relation", phon_id(PHON_DIRECTION_RELATION, r), "fingers", "palm",
                    vertical ? "self" : "down", "up");
    }
    for (int s = 0; s < SYM_N; s++) {
        json_t *d = moving("path", "circle_cw", "normal", 2, 2);

        json_object_set_new(d, "symmetry", json_string(phon_id(PHON_SYMMETRY, s)));
        synth_ok(d, phon_id(PHON_SYMMETRY, s));
    }
}

/* The left hand's posed skin, for to_left_hand. */
static vec3 left_skin[16384];
static int nleft;

static float to_left_hand(const vec3 p)
{
    float best = INFINITY;

    for (int i = 0; i < nleft; i++)
        best = fminf(best, glm_vec3_distance((float *)p, left_skin[i]));
    return best;
}

/* The smallest distance (metres) between the two hands' skins in pose:
 * every third vertex of the right hand against every one of the left. */
static float hands_gap(const float *pose)
{
    const struct mesh *me = &avatar.mesh;
    mat4 g[SKEL_MAX_BONES];
    vec3 rest[SKEL_MAX_BONES];

    skel_fk(&avatar.skel, pose, g);
    skel_rest_positions(&avatar.skel, rest);
    nleft = 0;
    for (uint32_t w = 0; w < me->nverts && nleft < (int)(sizeof(left_skin) / sizeof(left_skin[0])); w++)
        if (limb_skin(w, rest) == LIMB_HAND && strncmp(avatar.skel.bones[me->joints[4 * w]].name, "left", 4) == 0)
            skinned(g, rest, w, left_skin[nleft++]);
    return skin_to_body(pose, LIMB_HAND, 1, 3, to_left_hand);
}

/* Two hands whose relation says they touch ("з торканням", "торкаючись")
 * still touch at the key state when the arms cannot give them the asked
 * orientation where they were put and their place is sought: БУДЬ ЛАСКА's
 * flat hands palm to palm with the fingers up, ДИТИНА's backs, БРАТ's index
 * sides, ПРАЦЮВАТИ's fists, 30 cm in front of the chest. Touching: within
 * 15 mm, the meaning check's contact gap. */
static void test_touching_hands_meet(void **state)
{
    static const struct {
        const char *shape, *relation, *fingers;
    } cases[] = {
        {"flat", "facing_touching", "up"},     {"flat", "up_backs_touching", "left"},
        {"index", "down_index_sides", "away"}, {"fist", "up_down_touching", "away"},
    };

    (void)state;
    for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); c++) {
        json_t *d = one(cases[c].shape, "down", cases[c].fingers, "chest", "centre", 0);
        json_t *ph = json_array_get(json_object_get(d, "phases"), 0);
        json_t *dom = json_object_get(ph, "dominant");
        struct desc_error err;
        struct motion m;
        float gap;

        json_object_set_new(d, "hands", json_integer(2));
        json_object_set_new(ph, "relation", json_string(cases[c].relation));
        json_object_del(dom, "palm");
        json_object_set_new(dom, "distance", json_real(0.3));
        if (make(d, 0, &m, &err) < 0)
            fail_msg("%s: %s: %s", cases[c].relation, err.field, err.message);
        gap = hands_gap(m.key_states);
        assert_true(nleft > 0 && nleft < (int)(sizeof(left_skin) / sizeof(left_skin[0])));
        if (gap > 0.015f)
            fail_msg("%s (%s, fingers %s): the hands are %.1f mm apart", cases[c].relation, cases[c].shape,
                     cases[c].fingers, gap * 1000.0f);
        motion_free(&m);
        json_decref(d);
    }
}

static void test_face_and_head(void **state)
{
    static const int sets[] = {PHON_BROWS, PHON_EYES, PHON_MOUTH};
    static const char *const keys[] = {"brows", "eyes", "mouth"};
    struct desc_error err;
    struct motion m;

    (void)state;
    for (int k = 0; k < 3; k++)
        for (int i = 1; i < phon_count(sets[k]); i++) {
            json_t *d = one("flat", "away", "up", "chest", "right", 0);
            float peak = 0;

            json_object_set_new(json_array_get(json_object_get(d, "phases"), 0), "face",
                                json_pack("{s:s}", keys[k], phon_id(sets[k], i)));
            assert_int_equal(make(d, 0, &m, &err), 0);
            for (int w = 0; w < m.nframes * m.nmorphs; w++)
                peak = fmaxf(peak, m.morphs[w]);
            assert_true(peak >= 0.3f); /* every non-neutral face id moves some morph */
            motion_free(&m);
            json_decref(d);
        }
    for (int h = 1; h < HEAD_N; h++) {
        json_t *d = one("flat", "away", "up", "chest", "right", 0);
        int head = skel_find(&avatar.skel, "head");
        float moved = 0;

        json_object_set_new(json_array_get(json_object_get(d, "phases"), 0), "head",
                            json_string(phon_id(PHON_HEAD, h)));
        assert_int_equal(make(d, 0, &m, &err), 0);
        for (int f = 0; f < m.nframes; f++)
            for (int a = 0; a < 3; a++)
                moved = fmaxf(moved, fabsf(m.frames[(size_t)f * 3 * (size_t)m.nbones + 3 * (size_t)head + (size_t)a]));
        assert_true(glm_deg(moved) >= 5.0f);
        motion_free(&m);
        json_decref(d);
    }
}

static json_t *letter(const char *gloss)
{
    json_t *e;
    size_t i;

    json_array_foreach(json_object_get(lexicon, "signs"), i, e)
        if (strcmp(json_string_value(json_object_get(e, "gloss")), gloss) == 0)
            return json_object_get(e, "description");
    fail_msg("no entry %s", gloss);
    return NULL;
}

/* The largest finger-joint angle difference between two letters' first key. */
static float finger_difference(const struct motion *a, const struct motion *b)
{
    float most = 0;

    for (int i = 0; i < avatar.skel.n; i++) {
        const char *n = avatar.skel.bones[i].name;

        if (strncmp(n, "right", 5) != 0 || (!strstr(n, "Index") && !strstr(n, "Middle") &&
                                            !strstr(n, "Ring") && !strstr(n, "Little") && !strstr(n, "Thumb")))
            continue;
        for (int k = 0; k < 3; k++)
            most = fmaxf(most, fabsf(a->key_states[3 * i + k] - b->key_states[3 * i + k]));
    }
    return glm_deg(most);
}

static void test_letters_differ(void **state)
{
    static const char *const alphabet[] = {"А", "Б", "В", "Г", "Д", "Е", "Ж", "И", "І", "К", "М",
                                           "Н", "О", "Р", "С", "У", "Ф", "Х", "Ч", "Ш", "Ю", "Я"};
    static const char *const same_shape[][2] = {{"Г", "Ґ"}, {"Ш", "Щ"}, {"І", "Ї"}, {"И", "Й"}};
    struct motion m[sizeof(alphabet) / sizeof(alphabet[0])], a, b;
    struct desc_error err;
    const size_t n = sizeof(alphabet) / sizeof(alphabet[0]);

    (void)state;
    for (size_t i = 0; i < n; i++)
        assert_int_equal(make(letter(alphabet[i]), 0, &m[i], &err), 0);
    /* Letters with different handshapes differ clearly in their fingers. */
    for (size_t i = 0; i < n; i++)
        for (size_t j = i + 1; j < n; j++) {
            float d = finger_difference(&m[i], &m[j]);

            if (d < 15.0f)
                fail_msg("%s and %s: fingers differ by only %.1f degrees", alphabet[i], alphabet[j], d);
        }
    for (size_t i = 0; i < n; i++)
        motion_free(&m[i]);
    /* Letters that differ only by movement differ in their motion. */
    for (size_t i = 0; i < sizeof(same_shape) / sizeof(same_shape[0]); i++) {
        float most = 0;
        int frames;

        assert_int_equal(make(letter(same_shape[i][0]), 0, &a, &err), 0);
        assert_int_equal(make(letter(same_shape[i][1]), 0, &b, &err), 0);
        frames = a.nframes < b.nframes ? a.nframes : b.nframes;
        for (size_t c = 0; c < (size_t)frames * 3 * (size_t)a.nbones; c++)
            most = fmaxf(most, fabsf(a.frames[c] - b.frames[c]));
        if (a.nframes == b.nframes && glm_deg(most) < 5.0f)
            fail_msg("%s and %s play the same motion", same_shape[i][0], same_shape[i][1]);
        motion_free(&a);
        motion_free(&b);
    }
}

static void test_left_handed_mirrors(void **state)
{
    struct desc_error err;
    struct motion r, l;
    int rh = skel_find(&avatar.skel, "rightHand"), lh = skel_find(&avatar.skel, "leftHand");

    (void)state;
    assert_int_equal(make(letter("Д"), 0, &r, &err), 0);
    assert_int_equal(make(letter("Д"), 1, &l, &err), 0);
    assert_int_equal(r.nframes, l.nframes);
    for (int f = 0; f < r.nframes; f++) {
        const float *fr = &r.frames[(size_t)f * 3 * (size_t)r.nbones], *fl = &l.frames[(size_t)f * 3 * (size_t)l.nbones];

        assert_float_equal(fl[3 * lh + 0], fr[3 * rh + 0], 1e-6);
        assert_float_equal(fl[3 * lh + 1], -fr[3 * rh + 1], 1e-6);
        assert_float_equal(fl[3 * lh + 2], -fr[3 * rh + 2], 1e-6);
    }
    motion_free(&r);
    motion_free(&l);
}

/* Bad descriptions: 400-style errors that name the field's path. */
static void test_errors_name_the_field(void **state)
{
    static const struct {
        const char *json, *field;
    } cases[] = {
        {"[]", "description"},
        {"{\"phases\":[]}", "phases"},
        {"{\"phases\":[{}]}", "phases[0].dominant"},
        {"{\"hands\":3,\"phases\":[]}", "hands"},
        {"{\"phases\":[{\"dominant\":{\"handshape\":\"nope\",\"palm\":\"away\",\"fingers\":\"up\",\"location\":{\"level\":\"chest\"}}}]}", "phases[0].dominant.handshape"},
        {"{\"phases\":[{\"dominant\":{\"handshape\":\"flat\",\"palm\":\"away\",\"fingers\":\"up\",\"location\":{\"level\":\"knee\"}}}]}", "phases[0].dominant.location.level"},
        {"{\"phases\":[{\"dominant\":{\"handshape\":\"flat\",\"palm\":\"up\",\"fingers\":\"up\",\"location\":{\"level\":\"chest\"}}}]}", "phases[0].dominant.fingers"},
        {"{\"phases\":[{\"dominant\":{\"handshape\":\"flat\",\"palm\":\"away\",\"fingers\":\"up\",\"location\":{\"level\":\"chest\",\"contact\":\"yes\"}}}]}", "phases[0].dominant.location.contact"},
        {"{\"phases\":[{\"dominant\":{\"handshape\":{\"fingers\":{\"index\":\"wiggly\"}},\"palm\":\"away\",\"fingers\":\"up\",\"location\":{\"level\":\"chest\"}}}]}", "phases[0].dominant.handshape.fingers.index"},
        {"{\"phases\":[{\"dominant\":{\"handshape\":\"flat\",\"palm\":\"away\",\"fingers\":\"up\",\"location\":{\"level\":\"chest\"}},\"movement\":{\"direction\":\"up\",\"path\":\"circle_cw\"}}]}", "phases[0].movement.path"},
        {"{\"phases\":[{\"dominant\":{\"handshape\":\"flat\",\"palm\":\"away\",\"fingers\":\"up\",\"location\":{\"level\":\"chest\"}},\"movement\":{\"direction\":\"together_horizontal\"}}]}", "phases[0].movement.direction"},
        {"{\"phases\":[{\"dominant\":{\"handshape\":\"flat\",\"palm\":\"away\",\"fingers\":\"up\",\"location\":{\"level\":\"chest\"}},\"relation\":\"facing_touching\"}]}", "phases[0].relation"},
        {"{\"phases\":[{\"dominant\":{\"handshape\":\"flat\",\"palm\":\"away\",\"fingers\":\"up\",\"location\":{\"level\":\"chest\"}},\"movement\":{\"direction\":\"up\",\"repeat\":9}}]}", "phases[0].movement.repeat"},
        {"{\"phases\":[{\"dominant\":{\"handshape\":\"flat\",\"palm\":\"away\",\"fingers\":\"up\",\"location\":{\"level\":\"chest\"}},\"face\":{\"brows\":\"wild\"}}]}", "phases[0].face.brows"},
        {"{\"phases\":[{\"dominant\":{\"handshape\":\"flat\",\"palm\":\"away\",\"fingers\":\"up\",\"location\":{\"level\":\"chest\"},\"colour\":1}}]}", "phases[0].dominant.colour"},
    };
    struct desc d;
    struct desc_error err;

    (void)state;
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        json_t *j = json_loads(cases[i].json, 0, NULL);

        assert_non_null(j);
        assert_int_equal(desc_parse(j, &inv, &d, &err), -EINVAL);
        if (strcmp(err.field, cases[i].field) != 0)
            fail_msg("case %zu: field %s, expected %s (%s)", i, err.field, cases[i].field, err.message);
        assert_true(strlen(err.message) > 0);
        json_decref(j);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_errors_name_the_field),
        cmocka_unit_test(test_every_handshape),
        cmocka_unit_test(test_every_orientation),
        cmocka_unit_test(test_every_location),
        cmocka_unit_test(test_lean_reaches_far_contact),
        cmocka_unit_test(test_left_face_fingers_up),
        cmocka_unit_test(test_far_hand_keeps_side),
        cmocka_unit_test(test_every_movement),
        cmocka_unit_test(test_tense_and_halting),
        cmocka_unit_test(test_zigzag),
        cmocka_unit_test(test_finger_play),
        cmocka_unit_test(test_sweep_keeps_pointing),
        cmocka_unit_test(test_every_relation_and_symmetry),
        cmocka_unit_test(test_touching_hands_meet),
        cmocka_unit_test(test_face_and_head),
        cmocka_unit_test(test_letters_differ),
        cmocka_unit_test(test_left_handed_mirrors),
        cmocka_unit_test(test_lexicon_synthesises),
    };

    return cmocka_run_group_tests_name("synth", tests, setup, teardown);
}
