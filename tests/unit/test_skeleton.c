/* Unit tests of the skeleton: the six rotation orders and whole-skeleton
 * poses against the shared vectors (tests/vectors/euler.json, also checked
 * by the page's code), and the default skeleton's invariants. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <math.h>
#include <string.h>

#include <jansson.h>

#include "model/skeleton.h"

#define VECTORS "tests/vectors/euler.json"
#define EPS 1e-5f

static json_t *vectors;

static int load_vectors(void **state)
{
    json_error_t err;

    (void)state;
    vectors = json_load_file(VECTORS, 0, &err);
    if (!vectors)
        fprintf(stderr, "%s:%d: %s\n", VECTORS, err.line, err.text);
    return vectors ? 0 : -1;
}

static int free_vectors(void **state)
{
    (void)state;
    json_decref(vectors);
    return 0;
}

static void deg_triple(json_t *arr, vec3 out)
{
    for (int k = 0; k < 3; k++)
        out[k] = glm_rad((float)json_number_value(json_array_get(arr, k)));
}

static void test_euler_orders(void **state)
{
    json_t *cases = json_object_get(vectors, "euler"), *c;
    size_t i;
    int seen[7] = {0};

    (void)state;
    assert_true(json_array_size(cases) >= 6);
    json_array_foreach(cases, i, c) {
        int order;
        vec3 a;
        mat4 m;

        assert_int_equal(skel_order_parse(json_string_value(json_object_get(c, "order")), &order), 0);
        seen[order] = 1;
        deg_triple(json_object_get(c, "angles_deg"), a);
        assert_int_equal(skel_euler(order, a, m), 0);
        for (int r = 0; r < 3; r++)
            for (int col = 0; col < 3; col++) {
                json_t *row = json_array_get(json_object_get(c, "matrix"), r);
                float want = (float)json_number_value(json_array_get(row, col));

                /* cglm is column-major: m[col][row]. */
                assert_float_equal(m[col][r], want, EPS);
            }
    }
    for (int o = SKEL_XYZ; o <= SKEL_ZYX; o++)
        assert_true(seen[o]);
}

static void skel_from_json(json_t *bones, struct skel *s)
{
    json_t *b;
    size_t i;

    memset(s, 0, sizeof(*s));
    json_array_foreach(bones, i, b) {
        struct skel_bone *sb = &s->bones[i];

        strncpy(sb->name, json_string_value(json_object_get(b, "name")), SKEL_NAME_MAX - 1);
        sb->parent = (int)json_integer_value(json_object_get(b, "parent"));
        for (int k = 0; k < 3; k++) {
            sb->offset[k] = (float)json_number_value(json_array_get(json_object_get(b, "offset"), k));
            sb->tail[k] = (float)json_number_value(json_array_get(json_object_get(b, "tail"), k));
        }
        assert_int_equal(skel_order_parse(json_string_value(json_object_get(b, "order")), &sb->order), 0);
        s->n++;
    }
    assert_int_equal(skel_validate(s), 0);
}

static void test_poses(void **state)
{
    json_t *poses = json_object_get(vectors, "poses"), *p;
    size_t i;

    (void)state;
    assert_true(json_array_size(poses) >= 3);
    json_array_foreach(poses, i, p) {
        struct skel s;
        float angles[SKEL_MAX_BONES * 3] = {0};
        mat4 global[SKEL_MAX_BONES];
        json_t *pose = json_object_get(p, "angles_deg"), *v, *ends;
        const char *name;

        skel_from_json(json_object_get(json_object_get(p, "skeleton"), "bones"), &s);
        json_object_foreach(pose, name, v) {
            int b = skel_find(&s, name);

            assert_true(b >= 0);
            deg_triple(v, &angles[3 * b]);
        }
        assert_int_equal(skel_fk(&s, angles, global), 0);
        ends = json_object_get(p, "ends");
        json_object_foreach(ends, name, v) {
            vec3 end;
            int b = skel_find(&s, name);

            assert_true(b >= 0);
            skel_bone_end(&s, global, b, end);
            for (int k = 0; k < 3; k++)
                assert_float_equal(end[k], (float)json_number_value(json_array_get(v, k)), EPS);
        }
    }
}

static void test_order_names(void **state)
{
    int order = 0;

    (void)state;
    for (int o = SKEL_XYZ; o <= SKEL_ZYX; o++) {
        assert_int_equal(skel_order_parse(skel_order_name(o), &order), 0);
        assert_int_equal(order, o);
    }
    assert_null(skel_order_name(0));
    assert_null(skel_order_name(7));
    assert_int_equal(skel_order_parse("XXY", &order), -EINVAL);
    assert_int_equal(skel_order_parse("zxy", &order), -EINVAL);
    assert_int_equal(skel_order_parse(NULL, &order), -EINVAL);
}

/* The default skeleton: 55 VRM bones, valid, adult-sized, symmetric. */
static void test_default_skeleton(void **state)
{
    static const char *names[] = {"hips", "spine", "chest", "upperChest", "neck", "head", "jaw",
                                  "leftEye", "rightEye", "leftShoulder", "leftUpperArm",
                                  "leftLowerArm", "leftHand", "leftThumbMetacarpal",
                                  "leftThumbProximal", "leftThumbDistal", "leftIndexDistal",
                                  "leftLittleDistal", "rightRingIntermediate", "leftToes",
                                  "rightUpperLeg", "rightFoot"};
    struct skel s;
    vec3 rest[SKEL_MAX_BONES];
    mat4 global[SKEL_MAX_BONES];
    vec3 top, toe, lhand, rhand;

    (void)state;
    assert_int_equal(skel_default(&s), 0);
    assert_int_equal(s.n, 55);
    assert_int_equal(skel_validate(&s), 0);
    for (size_t i = 0; i < sizeof(names) / sizeof(names[0]); i++)
        assert_true(skel_find(&s, names[i]) >= 0);
    for (int i = 0; i < s.n; i++)
        assert_int_equal(s.bones[i].order,
                         strstr(s.bones[i].name, "LowerArm") ? SKEL_YXZ : SKEL_ZXY);

    /* Rest pose: the global matrix is a pure translation to the rest start. */
    skel_rest_positions(&s, rest);
    assert_int_equal(skel_fk(&s, NULL, global), 0);
    for (int i = 0; i < s.n; i++) {
        vec3 p;

        skel_bone_start(global, i, p);
        for (int k = 0; k < 3; k++)
            assert_float_equal(p[k], rest[i][k], EPS);
    }

    skel_bone_end(&s, global, skel_find(&s, "head"), top);
    skel_bone_end(&s, global, skel_find(&s, "leftToes"), toe);
    assert_true(top[1] > 1.65f && top[1] < 1.75f);
    assert_true(toe[1] >= 0.0f && toe[1] < 0.05f && toe[2] > 0.1f);

    /* T-pose: the left hand on +X, the right mirrored. */
    skel_bone_end(&s, global, skel_find(&s, "leftMiddleDistal"), lhand);
    skel_bone_end(&s, global, skel_find(&s, "rightMiddleDistal"), rhand);
    assert_true(lhand[0] > 0.8f);
    assert_float_equal(lhand[0], -rhand[0], EPS);
    assert_float_equal(lhand[1], rhand[1], EPS);
}

/* Bending the elbow of the default skeleton: forearm length is kept and the
 * hand moves forward (+Z), the convention synthesis relies on. */
static void test_default_elbow_flexion(void **state)
{
    struct skel s;
    float angles[SKEL_MAX_BONES * 3] = {0};
    mat4 global[SKEL_MAX_BONES];
    vec3 elbow, wrist;
    int lower;

    (void)state;
    skel_default(&s);
    lower = skel_find(&s, "leftLowerArm");
    angles[3 * lower + 1] = glm_rad(-90.0f);
    assert_int_equal(skel_fk(&s, angles, global), 0);
    skel_bone_start(global, lower, elbow);
    skel_bone_end(&s, global, lower, wrist);
    assert_float_equal(glm_vec3_distance(elbow, wrist), 0.25f, EPS);
    assert_float_equal(wrist[2] - elbow[2], 0.25f, EPS);
    assert_float_equal(wrist[0], elbow[0], EPS);
}

/* Decomposing a matrix gives angles that rebuild it, in every order,
 * including at gimbal lock where the angles themselves are not unique. */
static void test_decompose(void **state)
{
    static const float cases[][3] = {{30, -45, 60}, {-20, 75, 110}, {170, -10, 5}, {0, 90, 0},
                                     {45, -90, 30}, {0, 0, 0}, {-179, 1, 179}};

    (void)state;
    for (int o = SKEL_XYZ; o <= SKEL_ZYX; o++)
        for (size_t c = 0; c < sizeof(cases) / sizeof(cases[0]); c++) {
            vec3 a = {glm_rad(cases[c][0]), glm_rad(cases[c][1]), glm_rad(cases[c][2])}, back;
            mat4 m, m2;

            /* The middle angle of the order must be the one in [-90, 90]. */
            skel_euler(o, a, m);
            assert_int_equal(skel_euler_decompose(o, m, back), 0);
            skel_euler(o, back, m2);
            for (int r = 0; r < 3; r++)
                for (int col = 0; col < 3; col++)
                    assert_float_equal(m[col][r], m2[col][r], 1e-4f);
        }
    {
        vec3 a = {glm_rad(30), glm_rad(-45), glm_rad(60)}, back;
        mat4 m;

        skel_euler(SKEL_ZXY, a, m);
        skel_euler_decompose(SKEL_ZXY, m, back);
        for (int k = 0; k < 3; k++)
            assert_float_equal(back[k], a[k], 1e-5f);
        assert_int_equal(skel_euler_decompose(0, m, back), -EINVAL);
    }
}

static void test_invalid(void **state)
{
    struct skel s;
    mat4 m, global[SKEL_MAX_BONES];
    vec3 a = {0, 0, 0};
    float angles[SKEL_MAX_BONES * 3] = {0};

    (void)state;
    assert_int_equal(skel_euler(0, a, m), -EINVAL);
    assert_int_equal(skel_euler(7, a, m), -EINVAL);
    skel_default(&s);
    s.bones[3].parent = 10; /* after itself */
    assert_int_equal(skel_validate(&s), -EINVAL);
    skel_default(&s);
    strcpy(s.bones[5].name, "hips");
    assert_int_equal(skel_validate(&s), -EINVAL);
    skel_default(&s);
    s.bones[2].order = 9;
    assert_int_equal(skel_validate(&s), -EINVAL);
    assert_int_equal(skel_fk(&s, angles, global), -EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_euler_orders),
        cmocka_unit_test(test_poses),
        cmocka_unit_test(test_order_names),
        cmocka_unit_test(test_default_skeleton),
        cmocka_unit_test(test_default_elbow_flexion),
        cmocka_unit_test(test_decompose),
        cmocka_unit_test(test_invalid),
    };

    return cmocka_run_group_tests_name("skeleton", tests, load_vectors, free_vectors);
}
