/* Unit tests of body: the 36 location sites of paper §4 on the default
 * avatar lie on its skin, in the order of the levels, on the right sides,
 * with outward unit normals; the signed body distance is ~0 on the skin,
 * positive outside and negative inside (also where parts overlap); a
 * skeleton without the optional jaw and upper chest finds the same sites. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/body.h"

static struct avatar avatar;
static struct body_site sites[LEVEL_N][SIDE_N];

static int setup(void **state)
{
    (void)state;
    if (avatar_generate(&avatar) < 0)
        return -1;
    for (int l = 0; l < LEVEL_N; l++)
        for (int s = 0; s < SIDE_N; s++)
            if (body_site(&avatar, l, s, &sites[l][s]) < 0)
                return -1;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    avatar_free(&avatar);
    return 0;
}

/* p + t * n */
static void along(const struct body_site *b, float t, vec3 out)
{
    glm_vec3_copy((float *)b->point, out);
    glm_vec3_muladds((float *)b->normal, t, out);
}

static void test_sites_on_skin(void **state)
{
    (void)state;
    for (int l = 0; l < LEVEL_N; l++)
        for (int s = 0; s < SIDE_N; s++) {
            float d = body_distance(&avatar, sites[l][s].point);

            if (fabsf(d) >= 0.002f)
                print_error("%s side %d: %.4f m off the skin\n", phon_id(PHON_LEVEL, l), s, d);
            assert_true(fabsf(d) < 0.002f);
        }
}

static void test_normals_outward(void **state)
{
    vec3 out, in;

    (void)state;
    for (int l = 0; l < LEVEL_N; l++)
        for (int s = 0; s < SIDE_N; s++) {
            const struct body_site *b = &sites[l][s];

            assert_float_equal(glm_vec3_norm((float *)b->normal), 1.0f, 1e-4f);
            along(b, 0.01f, out);
            along(b, -0.005f, in);
            assert_true(body_distance(&avatar, out) > 0.005f);
            assert_true(body_distance(&avatar, in) < 0);
        }
    /* above the head the hand is held straight over the crown */
    assert_float_equal(sites[LEVEL_ABOVE_HEAD][SIDE_CENTRE].normal[1], 1.0f, 1e-6f);
    /* the ears face outwards to their own side */
    assert_true(sites[LEVEL_EYES_EARS][SIDE_LEFT].normal[0] > 0.5f);
    assert_true(sites[LEVEL_EYES_EARS][SIDE_RIGHT].normal[0] < -0.5f);
}

static void test_level_order(void **state)
{
    (void)state;
    for (int s = 0; s < SIDE_N; s++)
        for (int l = 1; l < LEVEL_N; l++) {
            float above = sites[l - 1][s].point[1], below = sites[l][s].point[1];

            if (below >= above)
                print_error("%s (%.3f) not below %s (%.3f), side %d\n", phon_id(PHON_LEVEL, l), below,
                            phon_id(PHON_LEVEL, l - 1), above, s);
            assert_true(below < above);
        }
}

static void test_sides(void **state)
{
    (void)state;
    for (int l = 0; l < LEVEL_N; l++) {
        const float *left = sites[l][SIDE_LEFT].point, *right = sites[l][SIDE_RIGHT].point;

        assert_true(left[0] > 0.005f);
        assert_true(right[0] < -0.005f);
        assert_true(fabsf(sites[l][SIDE_CENTRE].point[0]) < 0.001f);
        /* the avatar is symmetric, so are its sites */
        assert_float_equal(left[0], -right[0], 0.002f);
        assert_float_equal(left[1], right[1], 0.002f);
        assert_float_equal(left[2], right[2], 0.002f);
    }
    /* the sides of below_waist are the fronts of the thighs */
    assert_true(sites[LEVEL_BELOW_WAIST][SIDE_LEFT].normal[2] > 0.9f);
    assert_true(sites[LEVEL_BELOW_WAIST][SIDE_LEFT].point[0] > 0.05f);
}

/* The eye line is the eyes' opening on the skin: between the lowest and
 * the highest vertex that the left blink moves, in front of the eye and
 * at the ear beside it; the eye bone (the eyeball's centre) may lie lower
 * than the lids' middle. */
static void test_eye_line_on_lids(void **state)
{
    const struct mesh *m = &avatar.mesh;
    float lo = INFINITY, hi = -INFINITY;
    int t = 0;

    (void)state;
    while (t < m->nmorphs && strcmp(m->morph_names[t], "eyeBlinkLeft") != 0)
        t++;
    assert_true(t < m->nmorphs);
    for (uint32_t v = 0; v < m->nverts; v++) {
        const float *d = &m->morph_pos[((size_t)t * m->nverts + v) * 3];

        if (m->pos[3 * v] > 0 && glm_vec3_norm((float *)d) > 0.002f) {
            lo = fminf(lo, m->pos[3 * v + 1]);
            hi = fmaxf(hi, m->pos[3 * v + 1]);
        }
    }
    print_message("left blink moves y %.3f..%.3f; eye line %.3f\n", (double)lo, (double)hi,
                  (double)sites[LEVEL_EYES_EARS][SIDE_LEFT].point[1]);
    for (int s = 0; s < SIDE_N; s++) {
        assert_true(sites[LEVEL_EYES_EARS][s].point[1] > lo);
        assert_true(sites[LEVEL_EYES_EARS][s].point[1] < hi);
    }
}

static void test_site_einval(void **state)
{
    struct body_site b;

    (void)state;
    assert_int_equal(body_site(&avatar, LEVEL_N, SIDE_LEFT, &b), -EINVAL);
    assert_int_equal(body_site(&avatar, -1, SIDE_LEFT, &b), -EINVAL);
    assert_int_equal(body_site(&avatar, LEVEL_CHEST, SIDE_N, &b), -EINVAL);
    assert_int_equal(body_site(NULL, LEVEL_CHEST, SIDE_LEFT, &b), -EINVAL);
}

static void test_distance_sign(void **state)
{
    (void)state;
    /* 29 cm in front of the chest (front at z ~ 0.11) */
    assert_float_equal(body_distance(&avatar, (vec3){0, 1.33f, 0.40f}), 0.29f, 0.01f);
    assert_true(body_distance(&avatar, (vec3){0, 1.30f, 0}) < -0.05f);
    /* inside the head where the neck's hidden end runs up into it: the
     * sign must still say inside */
    assert_true(body_distance(&avatar, (vec3){0, 1.58f, 0.07f}) < 0);
    assert_true(body_distance(&avatar, (vec3){0, 1.62f, 0.06f}) < 0);
    /* inside the hips where the thighs start */
    assert_true(body_distance(&avatar, (vec3){0.09f, 0.90f, 0}) < 0);
    /* beside the body, between the arm and the torso */
    assert_true(body_distance(&avatar, (vec3){0.3f, 1.1f, 0}) > 0.1f);
}

/* Removes bone `name` from a's skeleton as a rig without it would have
 * it: its children hang from its parent (their offsets joined), its skin
 * goes to its parent. a's joints must be its own copy. */
static void drop_bone(struct avatar *a, const char *name)
{
    struct skel *s = &a->skel;
    int d = skel_find(s, name), p = s->bones[d].parent;

    for (int j = d + 1; j < s->n; j++) {
        if (s->bones[j].parent == d) {
            s->bones[j].parent = p;
            glm_vec3_add(s->bones[j].offset, s->bones[d].offset, s->bones[j].offset);
        } else if (s->bones[j].parent > d) {
            s->bones[j].parent--;
        }
    }
    memmove(&s->bones[d], &s->bones[d + 1], sizeof(s->bones[0]) * (size_t)(s->n - d - 1));
    memmove(&a->capsule_radius[d], &a->capsule_radius[d + 1], sizeof(float) * (size_t)(s->n - d - 1));
    s->n--;
    for (uint32_t i = 0; i < MESH_INFLUENCES * a->mesh.nverts; i++)
        if (a->mesh.joints[i] == d)
            a->mesh.joints[i] = (uint8_t)p;
        else if (a->mesh.joints[i] > d)
            a->mesh.joints[i]--;
}

/* VRM makes the jaw and the upper chest optional and Mixamo rigs lack the
 * jaw: without them every site is still found, within 1 cm of where the
 * full skeleton puts it; without the head, none is. */
static void test_optional_bones(void **state)
{
    struct avatar lean = avatar;
    float worst = 0;
    struct body_site b;

    (void)state;
    lean.mesh.joints = malloc(MESH_INFLUENCES * (size_t)avatar.mesh.nverts);
    memcpy(lean.mesh.joints, avatar.mesh.joints, MESH_INFLUENCES * (size_t)avatar.mesh.nverts);
    drop_bone(&lean, "jaw");
    drop_bone(&lean, "upperChest");
    assert_int_equal(skel_validate(&lean.skel), 0);
    assert_int_equal(lean.skel.n, avatar.skel.n - 2);
    for (int l = 0; l < LEVEL_N; l++) {
        for (int s = 0; s < SIDE_N; s++) {
            float d;

            assert_int_equal(body_site(&lean, l, s, &b), 0);
            d = glm_vec3_distance(b.point, sites[l][s].point);
            worst = fmaxf(worst, d);
            if (d > 0.01f)
                fail_msg("level %d side %d: %.1f mm from the full skeleton's site", l, s,
                         (double)(1000 * d));
        }
    }
    print_message("without jaw and upper chest: sites within %.1f mm\n", (double)(1000 * worst));
    drop_bone(&lean, "head");
    assert_int_equal(body_site(&lean, LEVEL_CHEST, SIDE_CENTRE, &b), -EINVAL);
    free(lean.mesh.joints);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sites_on_skin),  cmocka_unit_test(test_normals_outward),
        cmocka_unit_test(test_level_order),    cmocka_unit_test(test_sides),
        cmocka_unit_test(test_site_einval),    cmocka_unit_test(test_distance_sign),
        cmocka_unit_test(test_eye_line_on_lids),
        cmocka_unit_test(test_optional_bones),
    };

    return cmocka_run_group_tests(tests, setup, teardown);
}
