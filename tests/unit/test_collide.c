/* Unit tests of collision capsules and collision-free transitions on the
 * default avatar: a hand inside the chest is caught, the neutral posture
 * and a chin contact are not, and every transition between two seed signs
 * (or the neutral posture) stays out of the body and the other hand. */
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
#include <time.h>

#include "engine/body.h"
#include "engine/collide.h"
#include "notation/desc.h"
#include "notation/inv.h"
#include "engine/synth.h"
#include "engine/transition.h"

#define NCHAN (SKEL_MAX_BONES * 3)
#define MAX_STATES 160
#define GLOSS_MAX 64
#define WORST_SHOWN 8

/* One sign's end states: where a transition into it lands and where one
 * out of it starts. */
struct sign_ends {
    char gloss[GLOSS_MAX];
    float first[NCHAN], last[NCHAN];
};

static struct avatar avatar;
static struct inventory inv;
static struct collide_body body;
static float neutral[NCHAN];
static struct sign_ends signs[MAX_STATES];
static int nsigns;

/* The neutral posture: the first hand-keyed entry of signs.json. */
static int load_neutral(void)
{
    json_t *demo = json_load_file("schema/seed/signs.json", 0, NULL);
    struct motion m;
    char err[256];
    int rc = -1;

    if (demo && motion_from_keys(json_object_get(json_array_get(json_object_get(demo, "signs"), 0),
                                                 "keys"),
                                 &avatar.skel, NULL, 0, NULL, &m, err, sizeof(err)) == 0) {
        memcpy(neutral, m.frames, sizeof(float) * 3 * (size_t)avatar.skel.n);
        motion_free(&m);
        rc = 0;
    }
    json_decref(demo);
    return rc;
}

/* Synthesises one lexicon entry and keeps its first and last frames. A
 * sign this avatar cannot make is left out (test_synth reports it).
 * Returns 0, or -1 when there is no room for it. */
static int add_sign(const json_t *entry)
{
    const char *gloss = json_string_value(json_object_get(entry, "gloss"));
    struct synth_opts o = {0};
    struct sign_ends *e = &signs[nsigns];
    size_t n = 3 * (size_t)avatar.skel.n;
    struct desc_error err;
    struct motion m;
    struct desc d;

    if (nsigns >= MAX_STATES)
        return -1;
    if (desc_parse(json_object_get(entry, "description"), &inv, &d, &err) < 0 ||
        synth_sign(&d, &body, neutral, &o, &m, &err) < 0) {
        print_message("skipped %s: %s: %s\n", gloss, err.field, err.message);
        return 0;
    }
    snprintf(e->gloss, sizeof(e->gloss), "%s", gloss);
    memcpy(e->first, m.frames, sizeof(float) * n);
    memcpy(e->last, &m.frames[(size_t)(m.nframes - 1) * n], sizeof(float) * n);
    motion_free(&m);
    nsigns++;
    return 0;
}

/* Every seed sign, synthesised once, and the neutral posture as a state of
 * its own (sentences start and end there). */
static int setup(void **state)
{
    json_t *doc = json_load_file("schema/seed/inventory.json", 0, NULL);
    json_t *lexicon = json_load_file("schema/seed/lexicon.json", 0, NULL), *entry;
    char err[256];
    size_t i;
    int rc = -1;

    (void)state;
    if (!doc || !lexicon || avatar_generate(&avatar) < 0 ||
        inv_load(doc, &inv, err, sizeof(err)) < 0 || collide_init(&avatar, &body) < 0 ||
        load_neutral() < 0)
        goto out;
    snprintf(signs[0].gloss, GLOSS_MAX, "(neutral)");
    memcpy(signs[0].first, neutral, sizeof(neutral));
    memcpy(signs[0].last, neutral, sizeof(neutral));
    nsigns = 1;
    json_array_foreach(json_object_get(lexicon, "signs"), i, entry)
        if (add_sign(entry) < 0)
            goto out;
    rc = 0;
out:
    json_decref(doc);
    json_decref(lexicon);
    return rc;
}

static int teardown(void **state)
{
    (void)state;
    inv_free(&inv);
    avatar_free(&avatar);
    return 0;
}

static int bone(const char *name)
{
    int b = skel_find(&avatar.skel, name);

    assert_true(b >= 0);
    return b;
}

static void set_deg(float *pose, const char *name, float x, float y, float z)
{
    int b = bone(name);

    pose[3 * b] = glm_rad(x);
    pose[3 * b + 1] = glm_rad(y);
    pose[3 * b + 2] = glm_rad(z);
}

static const struct sign_ends *find_sign(const char *gloss)
{
    for (int i = 0; i < nsigns; i++)
        if (strcmp(signs[i].gloss, gloss) == 0)
            return &signs[i];
    fail_msg("no sign %s", gloss);
    return NULL;
}

static int is_hand_group(int b, const char *side)
{
    return strncmp(avatar.skel.bones[b].name, side, strlen(side)) == 0;
}

/* The parts: 17 hand-group capsules a side, then the body's; the pairs:
 * each side's hand group against every body part, and against the other
 * side's 17. */
static void test_pairs(void **state)
{
    (void)state;
    assert_true(body.nparts > 2 * 17 + 6);
    assert_int_equal(body.npairs, 2 * 17 * (body.nparts - 2 * 17) + 17 * 17);
    for (int p = 0; p < body.npairs; p++) {
        int a = body.parts[body.pairs[p].a].bone, b = body.parts[body.pairs[p].b].bone;

        assert_true(body.parts[body.pairs[p].a].radius > 0.0f &&
                    body.parts[body.pairs[p].b].radius > 0.0f);
        assert_int_not_equal(avatar.skel.bones[a].parent, b);
        assert_int_not_equal(avatar.skel.bones[b].parent, a);
    }
}

/* The skin's front at height y on the midline: where body_distance turns
 * positive going forward. */
static float skin_front(float y)
{
    vec3 p = {0.0f, y, 0.0f};

    while (p[2] < 0.3f && body_distance(&avatar, p) < 0.0f)
        p[2] += 0.002f;
    return p[2];
}

/* The body fitted to the skin: the chest's front is within 2 cm of the
 * skin there (a round capsule with the 80th percentile radius stood 4 cm
 * proud of it), and the head's parts end above the chin, which is the
 * jaw's. */
static void test_fitted_to_skin(void **state)
{
    int chest = bone("chest"), head = bone("head"), jaw = bone("jaw");
    vec3 rest[SKEL_MAX_BONES];
    float front = 0.0f, head_low = INFINITY, skin = skin_front(1.25f);

    (void)state;
    skel_rest_positions(&avatar.skel, rest);
    for (int i = 0; i < body.nparts; i++) {
        const struct collide_part *q = &body.parts[i];
        float y0 = rest[q->bone][1] + fminf(q->p0[1], q->p1[1]) - q->radius;

        if (q->bone == chest)
            front = fmaxf(front, rest[chest][2] + q->p0[2] + q->radius);
        if (q->bone == head)
            head_low = fminf(head_low, y0);
    }
    printf("chest front: skin %.3f m, parts %.3f m; head parts down to %.3f m\n", skin, front,
           head_low);
    assert_true(fabsf(front - skin) < 0.02f);
    assert_true(head_low > rest[jaw][1] + avatar.skel.bones[jaw].tail[1]);
}

/* The left arm swung down and across the body in the coronal plane (upper
 * arm 130 deg below horizontal, elbow straight): the elbow lands on the
 * body's midline, so the forearm lies inside the torso. */
static void test_arm_inside_chest(void **state)
{
    float pose[NCHAN];
    int a, b;
    float d;

    (void)state;
    memcpy(pose, neutral, sizeof(pose));
    set_deg(pose, "leftUpperArm", 0, 0, -130);
    set_deg(pose, "leftLowerArm", 0, 0, 0);
    d = collide_depth(&body, pose, &a, &b);
    assert_true(d > 0.03f);
    assert_true(is_hand_group(a, "left"));
    assert_true(b == bone("hips") || b == bone("spine") || b == bone("chest") ||
                b == bone("upperChest"));
}

/* The neutral posture: arms hanging, hands at the thighs, clear of all. */
static void test_neutral_clear(void **state)
{
    (void)state;
    assert_true(collide_depth(&body, neutral, NULL, NULL) < 0.002f);
}

/* ДЯКУЮ ends with the fingertips on the chin: that contact is the sign's,
 * so the transition into it is not sent round it, and no frame on the way
 * goes deeper than the contact itself. */
static void test_chin_contact_allowed(void **state)
{
    const struct sign_ends *s = find_sign("ДЯКУЮ");
    float *frames = NULL;
    int n, via;

    (void)state;
    assert_int_equal(transition_plan(&body, &avatar.skel, neutral, s->first,
                                     TRANSITION_KOEF_DEFAULT, TRANSITION_SMOOTH, &frames, &n, &via),
                     0);
    printf("ДЯКУЮ first frame: depth %.1f mm; via %d, %d frames\n",
           1000.0f * collide_depth(&body, s->first, NULL, NULL), via, n);
    free(frames);
    assert_int_equal(via, 0);
}

/* The worst excess over the allowance of every frame of a plan from a to
 * b: each pair may go as deep as the end poses do (collide_allowance). */
static float plan_excess(const float *a, const float *b, const float *frames, int n)
{
    float da[COLLIDE_MAX_PAIRS], db[COLLIDE_MAX_PAIRS], d[COLLIDE_MAX_PAIRS];
    float allow[COLLIDE_MAX_PAIRS], worst = 0.0f;
    mat4 g[SKEL_MAX_BONES];

    skel_fk(&avatar.skel, a, g);
    collide_pair_depths(&body, g, da);
    skel_fk(&avatar.skel, b, g);
    collide_pair_depths(&body, g, db);
    collide_allowance(&body, da, db, allow);
    for (int f = 0; f < n; f++) {
        skel_fk(&avatar.skel, &frames[(size_t)f * 3 * (size_t)avatar.skel.n], g);
        collide_pair_depths(&body, g, d);
        for (int p = 0; p < body.npairs; p++)
            worst = fmaxf(worst, d[p] - allow[p]);
    }
    return worst;
}

struct pair_result {
    int from, to, via;
    float excess;
};

/* Keeps the WORST_SHOWN deepest results, deepest first. */
static void keep_worst(struct pair_result *worst, struct pair_result r)
{
    int j = WORST_SHOWN - 1;

    if (r.excess <= worst[j].excess)
        return;
    for (; j > 0 && worst[j - 1].excess < r.excess; j--)
        worst[j] = worst[j - 1];
    worst[j] = r;
}

/* THE transition test: from every state's last frame to every other's
 * first frame, no frame penetrates more than 5 mm beyond what the two end
 * states already do. */
static void test_every_pair(void **state)
{
    struct pair_result worst[WORST_SHOWN];
    int pairs = 0, with_via = 0, above = 0, vias[TRANSITION_MAX_VIA + 1] = {0};
    double seconds;
    struct timespec t0, t1;
    long frames_total = 0;

    (void)state;
    for (int i = 0; i < WORST_SHOWN; i++)
        worst[i] = (struct pair_result){-1, -1, 0, -1.0f};
    clock_gettime(CLOCK_MONOTONIC, &t0);
    for (int i = 0; i < nsigns; i++) {
        for (int j = 0; j < nsigns; j++) {
            float *frames;
            int n, via;

            if (i == j)
                continue;
            assert_int_equal(transition_plan(&body, &avatar.skel, signs[i].last, signs[j].first,
                                             TRANSITION_KOEF_DEFAULT, TRANSITION_SMOOTH, &frames,
                                             &n, &via),
                             0);
            struct pair_result r = {i, j, via, plan_excess(signs[i].last, signs[j].first, frames, n)};

            keep_worst(worst, r);
            above += r.excess > TRANSITION_COLLIDE_SLACK;
            pairs++;
            with_via += via > 0;
            vias[via]++;
            frames_total += n;
            free(frames);
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    seconds = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    printf("%d pairs of %d states: %d needed via states (", pairs, nsigns, with_via);
    for (int v = 1; v <= TRANSITION_MAX_VIA; v++)
        printf("%s%d: %d", v > 1 ? ", " : "", v, vias[v]);
    printf("); %ld frames; worst excess %.1f mm, %d pairs above the slack; %.1f s, %.2f ms a "
           "transition (with the check)\n",
           frames_total, 1000.0f * fmaxf(worst[0].excess, 0.0f), above, seconds,
           1000.0 * seconds / pairs);
    for (int i = 0; i < WORST_SHOWN && worst[i].from >= 0; i++)
        printf("  %s -> %s: %.1f mm beyond the end poses, %d via\n", signs[worst[i].from].gloss,
               signs[worst[i].to].gloss, 1000.0f * worst[i].excess, worst[i].via);
    assert_true(pairs >= 100 * 99);
    assert_true(worst[0].excess <= TRANSITION_COLLIDE_SLACK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pairs),
        cmocka_unit_test(test_fitted_to_skin),
        cmocka_unit_test(test_arm_inside_chest),
        cmocka_unit_test(test_neutral_clear),
        cmocka_unit_test(test_chin_contact_allowed),
        cmocka_unit_test(test_every_pair),
    };

    return cmocka_run_group_tests(tests, setup, teardown);
}
