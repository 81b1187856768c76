/* The procedural default avatar: mesh validity, skin weights that keep
 * joints round when bent, face morphs, capsules and determinism. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model/avatar.h"

static struct avatar av;

static int setup(void **state)
{
    (void)state;
    return avatar_generate(&av);
}

static int teardown(void **state)
{
    (void)state;
    avatar_free(&av);
    return 0;
}

static int bone(const char *name)
{
    int i = skel_find(&av.skel, name);

    assert_true(i >= 0);
    return i;
}

/* Linear blend skinning as paper §3: v' = sum_i w_i G_i B_i^-1 v, where the
 * bind matrix B_i is the translation to the bone's rest start (rest frames
 * are parallel to the world axes). Caller owns out (3 * nverts floats). */
static void skin(const float *angles, float *out)
{
    mat4 g[SKEL_MAX_BONES];
    vec3 rest[SKEL_MAX_BONES];
    const struct mesh *m = &av.mesh;

    assert_int_equal(skel_fk(&av.skel, angles, g), 0);
    skel_rest_positions(&av.skel, rest);
    for (uint32_t i = 0; i < m->nverts; i++) {
        vec3 p = {0, 0, 0};

        for (int j = 0; j < MESH_INFLUENCES; j++) {
            float w = m->weights[4 * i + j];
            int b = m->joints[4 * i + j];
            vec3 local, moved;

            if (w == 0)
                continue;
            glm_vec3_sub(&m->pos[3 * i], rest[b], local);
            glm_mat4_mulv3(g[b], local, 1, moved);
            glm_vec3_muladds(moved, w, p);
        }
        glm_vec3_copy(p, &out[3 * i]);
    }
}

static void test_identity(void **state)
{
    (void)state;
    assert_string_equal(av.id, "default");
    assert_true(av.name[0] != '\0');
    assert_int_equal(av.skel.n, 55);
}

static void test_deterministic(void **state)
{
    struct avatar b;
    const struct mesh *x = &av.mesh, *y = &b.mesh;
    size_t n = x->nverts;

    (void)state;
    assert_int_equal(avatar_generate(&b), 0);
    assert_int_equal(x->nverts, y->nverts);
    assert_int_equal(x->ntris, y->ntris);
    assert_int_equal(x->nmorphs, y->nmorphs);
    assert_memory_equal(x->pos, y->pos, 3 * n * sizeof(float));
    assert_memory_equal(x->nrm, y->nrm, 3 * n * sizeof(float));
    assert_memory_equal(x->uv, y->uv, 2 * n * sizeof(float));
    assert_memory_equal(x->color, y->color, 3 * n * sizeof(float));
    assert_memory_equal(x->joints, y->joints, 4 * n);
    assert_memory_equal(x->weights, y->weights, 4 * n * sizeof(float));
    assert_memory_equal(x->idx, y->idx, 3 * (size_t)x->ntris * sizeof(uint32_t));
    assert_memory_equal(x->morph_names, y->morph_names, (size_t)x->nmorphs * MESH_MORPH_NAME_MAX);
    assert_memory_equal(x->morph_pos, y->morph_pos, (size_t)x->nmorphs * 3 * n * sizeof(float));
    assert_memory_equal(av.capsule_radius, b.capsule_radius, sizeof(av.capsule_radius));
    avatar_free(&b);
}

static void test_free_zeroes(void **state)
{
    struct avatar b;

    (void)state;
    memset(&b, 0, sizeof(b));
    avatar_free(&b); /* safe on a zeroed avatar */
    assert_int_equal(avatar_generate(&b), 0);
    avatar_free(&b);
    assert_null(b.mesh.pos);
    assert_int_equal(b.mesh.nverts, 0);
    assert_int_equal(b.skel.n, 0);
}

static void test_counts_and_indices(void **state)
{
    const struct mesh *m = &av.mesh;

    (void)state;
    assert_true(m->ntris >= 10000);
    assert_true(m->ntris < 150000);
    for (uint32_t i = 0; i < 3 * m->ntris; i++)
        assert_true(m->idx[i] < m->nverts);
}

static void test_finite_and_uv(void **state)
{
    const struct mesh *m = &av.mesh;

    (void)state;
    for (uint32_t i = 0; i < 3 * m->nverts; i++) {
        assert_true(isfinite(m->pos[i]) && isfinite(m->nrm[i]));
        assert_true(m->color[i] >= 0 && m->color[i] <= 1);
    }
    for (uint32_t i = 0; i < 2 * m->nverts; i++)
        assert_true(m->uv[i] >= 0 && m->uv[i] <= 1);
    for (uint32_t i = 0; i < m->nverts; i++) {
        assert_true(m->pos[3 * i + 1] > -0.001f && m->pos[3 * i + 1] < 1.75f); /* stands on y = 0 */
        assert_true(fabsf(m->pos[3 * i]) < 0.95f && fabsf(m->pos[3 * i + 2]) < 0.3f);
    }
}

static void face_normal(const struct mesh *m, uint32_t t, vec3 out)
{
    const uint32_t *k = &m->idx[3 * t];
    vec3 e1, e2;

    glm_vec3_sub(&m->pos[3 * k[1]], &m->pos[3 * k[0]], e1);
    glm_vec3_sub(&m->pos[3 * k[2]], &m->pos[3 * k[0]], e2);
    glm_vec3_cross(e1, e2, out);
}

static void test_no_degenerate_triangles(void **state)
{
    const struct mesh *m = &av.mesh;

    (void)state;
    for (uint32_t t = 0; t < m->ntris; t++) {
        const uint32_t *k = &m->idx[3 * t];
        vec3 f;

        assert_true(k[0] != k[1] && k[1] != k[2] && k[0] != k[2]);
        face_normal(m, t, f);
        assert_true(glm_vec3_norm(f) > 1e-12f);
    }
}

static void test_normals_unit(void **state)
{
    const struct mesh *m = &av.mesh;

    (void)state;
    for (uint32_t i = 0; i < m->nverts; i++)
        assert_float_equal(glm_vec3_norm(&m->nrm[3 * i]), 1.0f, 1e-4f);
}

/* Counter-clockwise seen from outside: the winding's normal agrees with the
 * smooth normals of its corners. */
static void test_winding_consistent(void **state)
{
    const struct mesh *m = &av.mesh;
    uint32_t bad = 0;

    (void)state;
    for (uint32_t t = 0; t < m->ntris; t++) {
        const uint32_t *k = &m->idx[3 * t];
        vec3 f, n = {0, 0, 0};

        face_normal(m, t, f);
        for (int j = 0; j < 3; j++)
            glm_vec3_add(n, &m->nrm[3 * k[j]], n);
        bad += glm_vec3_dot(f, n) <= 0;
    }
    assert_true(bad <= m->ntris / 500);
}

/* Outward: normals point away from the body's vertical axis on the torso. */
static void test_normals_outward(void **state)
{
    const struct mesh *m = &av.mesh;
    int spine = bone("spine");
    uint32_t n = 0, out = 0;

    (void)state;
    for (uint32_t i = 0; i < m->nverts; i++) {
        const float *p = &m->pos[3 * i], *nr = &m->nrm[3 * i];

        if (m->joints[4 * i] != spine || m->weights[4 * i] < 0.99f)
            continue;
        n++;
        out += p[0] * nr[0] + p[2] * nr[2] > 0;
    }
    assert_true(n > 100);
    assert_true(out >= n * 99 / 100);
}

static void test_weights(void **state)
{
    const struct mesh *m = &av.mesh;

    (void)state;
    for (uint32_t i = 0; i < m->nverts; i++) {
        float sum = 0;

        for (int j = 0; j < MESH_INFLUENCES; j++) {
            float w = m->weights[4 * i + j];

            assert_true(isfinite(w) && w >= 0 && w <= 1);
            assert_true(m->joints[4 * i + j] < av.skel.n);
            if (w == 0)
                assert_int_equal(m->joints[4 * i + j], 0);
            for (int k = 0; k < j; k++)
                if (w > 0)
                    assert_true(m->joints[4 * i + k] != m->joints[4 * i + j]);
            sum += w;
        }
        assert_float_equal(sum, 1.0f, 1e-5f);
    }
}

static void test_rest_skinning_is_identity(void **state)
{
    const struct mesh *m = &av.mesh;
    float *p = malloc(3 * sizeof(float) * m->nverts);

    (void)state;
    assert_non_null(p);
    skin(NULL, p);
    for (uint32_t i = 0; i < 3 * m->nverts; i++)
        assert_float_equal(p[i], m->pos[i], 1e-5f);
    free(p);
}

/* One joint check: bend `child` by `angles` (degrees) and look at the slabs
 * of vertices that blend `parent` and `child`, at offsets across the band
 * from the child's start along `axis`. Each slab must keep its shape: the
 * closest vertex to the slab's centre keeps >= keep_min of its rest
 * distance and the RMS distance >= keep_rms. Nothing may move more than 5 cm from
 * where its heaviest bone alone would take it. */
struct joint_check {
    const char *parent, *child;
    float angles[3];
    vec3 axis;
    float from, to, half; /* slab offsets and half thickness (m) */
    float keep_min, keep_rms; /* least ratios of posed to rest */
};

struct slab {
    int n;
    vec3 c0, c1;     /* centroid at rest and posed */
    float min0, min1, rms0, rms1;
};

static bool in_slab(const struct mesh *m, uint32_t i, int pb, int cb, const vec3 origin, const vec3 axis,
                    float s, float half)
{
    bool p = false, c = false;
    vec3 rel;

    for (int j = 0; j < MESH_INFLUENCES; j++) {
        int b = m->joints[4 * i + j];

        if (m->weights[4 * i + j] == 0)
            continue;
        if (b != pb && b != cb)
            return false;
        p |= b == pb;
        c |= b == cb;
    }
    glm_vec3_sub(&m->pos[3 * i], (float *)origin, rel);
    return p && c && fabsf(glm_vec3_dot(rel, (float *)axis) - s) <= half;
}

static float axis_distance(const float *p, const vec3 origin, const vec3 axis)
{
    vec3 rel;

    glm_vec3_sub((float *)p, (float *)origin, rel);
    glm_vec3_muladds((float *)axis, -glm_vec3_dot(rel, (float *)axis), rel);
    return glm_vec3_norm(rel);
}

/* Keeps the slab's outer skin only: caps of neighbouring parts tucked
 * inside a limb (the palm's dome in the forearm) are no cross-section.
 * Returns the new count. */
static int outer_skin(const struct mesh *m, const vec3 origin, const vec3 axis, uint32_t *ids, int n)
{
    float far = 0;
    int k = 0;

    for (int i = 0; i < n; i++)
        far = fmaxf(far, axis_distance(&m->pos[3 * ids[i]], origin, axis));
    for (int i = 0; i < n; i++)
        if (axis_distance(&m->pos[3 * ids[i]], origin, axis) >= 0.75f * far)
            ids[k++] = ids[i];
    return k;
}

static void slab_stats(const float *pos, const uint32_t *ids, int n, vec3 c, float *min, float *rms)
{
    float sum = 0;

    glm_vec3_zero(c);
    for (int k = 0; k < n; k++)
        glm_vec3_muladds((float *)&pos[3 * ids[k]], 1.0f / (float)n, c);
    *min = INFINITY;
    for (int k = 0; k < n; k++) {
        float d = glm_vec3_distance((float *)&pos[3 * ids[k]], c);

        *min = fminf(*min, d);
        sum += d * d;
    }
    *rms = sqrtf(sum / (float)n);
}

static void check_joint(const struct joint_check *jc)
{
    const struct mesh *m = &av.mesh;
    float angles[3 * SKEL_MAX_BONES] = {0};
    int pb = bone(jc->parent), cb = bone(jc->child);
    vec3 rest[SKEL_MAX_BONES];
    float *posed = malloc(3 * sizeof(float) * m->nverts);
    uint32_t *ids = malloc(sizeof(uint32_t) * m->nverts);
    mat4 g[SKEL_MAX_BONES];

    assert_non_null(posed);
    assert_non_null(ids);
    for (int k = 0; k < 3; k++)
        angles[3 * cb + k] = glm_rad(jc->angles[k]);
    skin(angles, posed);
    skel_rest_positions(&av.skel, rest);
    for (float s = jc->from; s <= jc->to + 1e-6f; s += jc->half) {
        int n = 0;
        vec3 c0, c1;
        float min0, min1, rms0, rms1;

        for (uint32_t i = 0; i < m->nverts; i++)
            if (in_slab(m, i, pb, cb, rest[cb], jc->axis, s, jc->half))
                ids[n++] = i;
        n = outer_skin(m, rest[cb], jc->axis, ids, n);
        assert_true(n >= 8);
        slab_stats(m->pos, ids, n, c0, &min0, &rms0);
        slab_stats(posed, ids, n, c1, &min1, &rms1);
        assert_true(min1 >= jc->keep_min * min0);
        assert_true(rms1 >= jc->keep_rms * rms0);
    }
    /* No vertex far from its heaviest bone's rigid motion. */
    assert_int_equal(skel_fk(&av.skel, angles, g), 0);
    for (uint32_t i = 0; i < m->nverts; i++) {
        int b = m->joints[4 * i];
        vec3 local, rigid;

        glm_vec3_sub(&m->pos[3 * i], rest[b], local);
        glm_mat4_mulv3(g[b], local, 1, rigid);
        assert_true(glm_vec3_distance(rigid, &posed[3 * i]) < 0.05f);
    }
    free(ids);
    free(posed);
}

static void test_elbow_bend_round(void **state)
{
    struct joint_check jc = {"leftUpperArm", "leftLowerArm", {0, -90, 0}, {1, 0, 0}, -0.03f, 0.03f, 0.004f, 0.6f, 0.75f};

    (void)state;
    check_joint(&jc);
}

static void test_wrist_bend_round(void **state)
{
    struct joint_check jc = {"leftLowerArm", "leftHand", {0, 0, -90}, {1, 0, 0}, -0.06f, 0.012f, 0.004f, 0.6f, 0.75f};

    (void)state;
    check_joint(&jc);
}

/* Pronation: the twist spreads along the forearm; halfway through the
 * blend linear skinning keeps cos 45 deg of the radius, never a pinch. */
static void test_wrist_twist_round(void **state)
{
    struct joint_check jc = {"leftLowerArm", "leftHand", {90, 0, 0}, {1, 0, 0}, -0.06f, 0.012f, 0.004f, 0.6f, 0.65f};

    (void)state;
    check_joint(&jc);
}

static void test_knuckle_bend_round(void **state)
{
    struct joint_check jc = {"rightIndexProximal", "rightIndexIntermediate", {0, 0, 90}, {-1, 0, 0},
                             -0.003f, 0.003f, 0.0013f, 0.6f, 0.75f};

    (void)state;
    check_joint(&jc);
}

static void test_knee_bend_round(void **state)
{
    struct joint_check jc = {"leftUpperLeg", "leftLowerLeg", {90, 0, 0}, {0, -1, 0}, -0.04f, 0.04f, 0.01f, 0.6f, 0.75f};

    (void)state;
    check_joint(&jc);
}

/* Fingers are separate: at rest no vertex of one finger lies inside the
 * capsule of the neighbouring finger's bone. */
static void test_fingers_apart(void **state)
{
    static const char *names[] = {"leftIndexIntermediate", "leftMiddleIntermediate", "leftRingIntermediate",
                                  "leftLittleIntermediate"};
    const struct mesh *m = &av.mesh;
    vec3 rest[SKEL_MAX_BONES];

    (void)state;
    skel_rest_positions(&av.skel, rest);
    for (int f = 0; f + 1 < 4; f++) {
        int a = bone(names[f]), b = bone(names[f + 1]);

        for (uint32_t i = 0; i < m->nverts; i++) {
            const float *p = &m->pos[3 * i];

            if (m->joints[4 * i] != a || m->weights[4 * i] < 0.99f)
                continue;
            /* distance to the neighbour's axis (a line along x at rest) */
            float dy = p[1] - rest[b][1], dz = p[2] - rest[b][2];

            assert_true(sqrtf(dy * dy + dz * dz) > 0.6f * av.capsule_radius[b]);
        }
    }
}

/* The thumb is on the palm's front (+z) edge in the T-pose, near the wrist,
 * and long enough to reach the index fingertip's neighbourhood. */
static void test_thumb_placement(void **state)
{
    vec3 rest[SKEL_MAX_BONES];
    mat4 g[SKEL_MAX_BONES];
    vec3 tip;
    int d = bone("leftThumbDistal"), meta = bone("leftThumbMetacarpal");
    const struct mesh *m = &av.mesh;
    float zmax = -1;

    (void)state;
    skel_rest_positions(&av.skel, rest);
    assert_int_equal(skel_fk(&av.skel, NULL, g), 0);
    skel_bone_end(&av.skel, g, d, tip);
    assert_true(tip[2] > rest[bone("leftIndexProximal")][2]);
    for (uint32_t i = 0; i < m->nverts; i++)
        if (m->joints[4 * i] == d)
            zmax = fmaxf(zmax, m->pos[3 * i + 2]);
    assert_true(zmax > tip[2] - 0.002f);
    assert_true(av.capsule_radius[meta] > 0.008f);
}

static bool has_morph(const char *name)
{
    for (int k = 0; k < av.mesh.nmorphs; k++)
        if (strcmp(av.mesh.morph_names[k], name) == 0)
            return true;
    return false;
}

static void test_morph_names(void **state)
{
    static const char *want[] = {"browInnerUp", "browDownLeft", "browDownRight", "eyeBlinkLeft",
                                 "eyeBlinkRight", "eyeWideLeft", "jawOpen", "mouthSmileLeft",
                                 "mouthSmileRight", "mouthFunnel", "mouthPucker", "cheekPuff"};
    const char *segs[] = {"brows", "eyes", "mouth", "cheeks"};
    int seen[4] = {0};

    (void)state;
    assert_true(av.mesh.nmorphs >= 12);
    for (size_t i = 0; i < sizeof(want) / sizeof(want[0]); i++)
        assert_true(has_morph(want[i]));
    for (int k = 0; k < av.mesh.nmorphs; k++) {
        const char *s = avatar_morph_segment(av.mesh.morph_names[k]);

        assert_non_null(s);
        for (int j = 0; j < 4; j++)
            seen[j] += strcmp(s, segs[j]) == 0;
    }
    for (int j = 0; j < 4; j++)
        assert_true(seen[j] > 0);
}

static void test_morph_segment(void **state)
{
    (void)state;
    assert_string_equal(avatar_morph_segment("browInnerUp"), "brows");
    assert_string_equal(avatar_morph_segment("eyeBlinkLeft"), "eyes");
    assert_string_equal(avatar_morph_segment("jawOpen"), "mouth");
    assert_string_equal(avatar_morph_segment("mouthPucker"), "mouth");
    assert_string_equal(avatar_morph_segment("cheekPuff"), "cheeks");
    assert_null(avatar_morph_segment("tongueOut"));
    assert_null(avatar_morph_segment(NULL));
}

static const float *morph(const char *name)
{
    for (int k = 0; k < av.mesh.nmorphs; k++)
        if (strcmp(av.mesh.morph_names[k], name) == 0)
            return &av.mesh.morph_pos[(size_t)k * 3 * av.mesh.nverts];
    fail_msg("no morph %s", name);
    return NULL;
}

/* Every morph moves something, only on the face, and by a sensible amount. */
static void test_morphs_local(void **state)
{
    const struct mesh *m = &av.mesh;
    vec3 rest[SKEL_MAX_BONES];
    const float *eye;

    (void)state;
    skel_rest_positions(&av.skel, rest);
    eye = rest[bone("leftEye")];
    for (int k = 0; k < m->nmorphs; k++) {
        const float *tm = &m->morph_pos[(size_t)k * 3 * m->nverts];
        int moved = 0;

        for (uint32_t i = 0; i < m->nverts; i++) {
            const float *p = &m->pos[3 * i];
            float len = glm_vec3_norm((float *)&tm[3 * i]);

            assert_true(isfinite(len) && len < 0.03f);
            if (len == 0)
                continue;
            moved++;
            assert_true(p[1] > eye[1] - 0.14f && p[1] < eye[1] + 0.08f);
            assert_true(p[2] > eye[2] - 0.11f && fabsf(p[0]) < 0.09f);
        }
        assert_true(moved > 10);
    }
}

/* Mean offset of the vertices a morph moves by 0.5 mm or more, and on
 * which side they are. */
static void morph_mean(const char *name, vec3 mean, float *min_x, float *max_x)
{
    const float *tm = morph(name);
    int n = 0;

    glm_vec3_zero(mean);
    *min_x = INFINITY, *max_x = -INFINITY;
    for (uint32_t i = 0; i < av.mesh.nverts; i++) {
        if (glm_vec3_norm((float *)&tm[3 * i]) < 0.0005f)
            continue;
        glm_vec3_add(mean, (float *)&tm[3 * i], mean);
        *min_x = fminf(*min_x, av.mesh.pos[3 * i]);
        *max_x = fmaxf(*max_x, av.mesh.pos[3 * i]);
        n++;
    }
    assert_true(n > 0);
    glm_vec3_scale(mean, 1.0f / (float)n, mean);
}

static void test_morph_directions(void **state)
{
    vec3 d;
    float lo, hi;

    (void)state;
    morph_mean("eyeBlinkLeft", d, &lo, &hi);
    assert_true(d[1] < -0.003f && lo > 0); /* lids come down, left eye only */
    morph_mean("eyeBlinkRight", d, &lo, &hi);
    assert_true(d[1] < -0.003f && hi < 0);
    morph_mean("jawOpen", d, &lo, &hi);
    assert_true(d[1] < -0.001f);
    morph_mean("mouthSmileLeft", d, &lo, &hi);
    assert_true(d[1] > 0 && lo > -0.004f);
    morph_mean("mouthFrownRight", d, &lo, &hi);
    assert_true(d[1] < 0 && hi < 0.004f);
    morph_mean("browInnerUp", d, &lo, &hi);
    assert_true(d[1] > 0);
    morph_mean("browDownLeft", d, &lo, &hi);
    assert_true(d[1] < 0 && lo > -0.004f);
    morph_mean("mouthPucker", d, &lo, &hi);
    assert_true(d[2] > 0.002f);
}

/* A closed upper lid covers the pupil: the lid reaches below the eye's
 * centre in front of it. */
static void test_blink_closes(void **state)
{
    const float *tm = morph("eyeBlinkLeft");
    vec3 rest[SKEL_MAX_BONES];
    float lowest = INFINITY;

    (void)state;
    skel_rest_positions(&av.skel, rest);
    const float *eye = rest[bone("leftEye")];

    for (uint32_t i = 0; i < av.mesh.nverts; i++) {
        const float *p = &av.mesh.pos[3 * i];

        if (glm_vec3_norm((float *)&tm[3 * i]) == 0 || fabsf(p[0] - eye[0]) > 0.003f)
            continue;
        lowest = fminf(lowest, p[1] + tm[3 * i + 1]);
    }
    assert_true(lowest < eye[1] - 0.004f);
}

static void test_capsules(void **state)
{
    static const char *body[] = {"hips", "spine", "chest", "upperChest", "neck", "head", "leftUpperArm",
                                 "leftLowerArm", "leftHand", "rightUpperArm", "rightHand", "leftUpperLeg"};
    static const char *fingers[] = {"Thumb", "Index", "Middle", "Ring", "Little"};
    static const char *seg[] = {"Proximal", "Intermediate", "Distal"};
    char name[SKEL_NAME_MAX];

    (void)state;
    for (size_t i = 0; i < sizeof(body) / sizeof(body[0]); i++)
        assert_true(av.capsule_radius[bone(body[i])] > 0.01f);
    for (int side = 0; side < 2; side++)
        for (int f = 0; f < 5; f++)
            for (int s = 0; s < 3; s++) {
                float r;

                if (f == 0 && s == 1)
                    continue; /* the thumb has no intermediate */
                snprintf(name, sizeof(name), "%s%s%s", side ? "right" : "left", fingers[f], seg[s]);
                r = av.capsule_radius[bone(name)];
                assert_true(r >= 0.005f && r <= 0.015f);
            }
    assert_true(av.capsule_radius[bone("leftUpperArm")] >= 0.03f && av.capsule_radius[bone("leftUpperArm")] <= 0.07f);
    assert_true(av.capsule_radius[bone("head")] > 0.05f && av.capsule_radius[bone("head")] < 0.13f);
    for (int i = av.skel.n; i < SKEL_MAX_BONES; i++)
        assert_true(av.capsule_radius[i] == 0);
}

/* The compact built-in avatar: the default's proportions changed as
 * avatar.h says (0.9 of the height; arms 0.92 and hands 0.84 of that;
 * head 1.06), standing on the same floor, its own capsules. */
static void test_compact(void **state)
{
    struct avatar c;
    float lo_c = INFINITY, lo_d = INFINITY;
    vec3 rc[SKEL_MAX_BONES], rd[SKEL_MAX_BONES];
    int head = bone("head"), arm = bone("leftUpperArm"), hand = bone("leftHand");

    (void)state;
    assert_int_equal(avatar_builtin(2, &c), -EINVAL);
    assert_string_equal(avatar_builtin_id(1), "compact");
    assert_null(avatar_builtin_id(2));
    assert_int_equal(avatar_builtin(1, &c), 0);
    assert_string_equal(c.id, "compact");
    assert_int_equal(c.skel.n, av.skel.n);
    assert_int_equal(c.mesh.nverts, av.mesh.nverts);
    skel_rest_positions(&c.skel, rc);
    skel_rest_positions(&av.skel, rd);
    /* Hips, neck and head start at 0.9 of their heights. */
    for (int b = 0; b <= head; b++)
        assert_true(fabsf(rc[b][1] - 0.9f * rd[b][1]) < 1e-4f);
    assert_true(fabsf(c.skel.bones[head].tail[1] - 0.9f * 1.06f * av.skel.bones[head].tail[1]) < 1e-5f);
    assert_true(fabsf(c.skel.bones[arm].tail[0] - 0.9f * 0.92f * av.skel.bones[arm].tail[0]) < 1e-5f);
    assert_true(fabsf(c.skel.bones[hand].tail[0] - 0.9f * 0.84f * av.skel.bones[hand].tail[0]) < 1e-5f);
    for (uint32_t i = 0; i < c.mesh.nverts; i++) {
        lo_c = fminf(lo_c, c.mesh.pos[3 * i + 1]);
        lo_d = fminf(lo_d, av.mesh.pos[3 * i + 1]);
    }
    assert_true(fabsf(lo_c - lo_d) < 1e-3f);
    assert_true(c.capsule_radius[hand] < av.capsule_radius[hand]);
    assert_true(c.capsule_radius[hand] > 0.7f * av.capsule_radius[hand]);
    avatar_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_identity),
        cmocka_unit_test(test_deterministic),
        cmocka_unit_test(test_free_zeroes),
        cmocka_unit_test(test_counts_and_indices),
        cmocka_unit_test(test_finite_and_uv),
        cmocka_unit_test(test_no_degenerate_triangles),
        cmocka_unit_test(test_normals_unit),
        cmocka_unit_test(test_winding_consistent),
        cmocka_unit_test(test_normals_outward),
        cmocka_unit_test(test_weights),
        cmocka_unit_test(test_rest_skinning_is_identity),
        cmocka_unit_test(test_elbow_bend_round),
        cmocka_unit_test(test_wrist_bend_round),
        cmocka_unit_test(test_wrist_twist_round),
        cmocka_unit_test(test_knuckle_bend_round),
        cmocka_unit_test(test_knee_bend_round),
        cmocka_unit_test(test_fingers_apart),
        cmocka_unit_test(test_thumb_placement),
        cmocka_unit_test(test_morph_names),
        cmocka_unit_test(test_morph_segment),
        cmocka_unit_test(test_morphs_local),
        cmocka_unit_test(test_morph_directions),
        cmocka_unit_test(test_blink_closes),
        cmocka_unit_test(test_capsules),
        cmocka_unit_test(test_compact),
    };

    return cmocka_run_group_tests(tests, setup, teardown);
}
