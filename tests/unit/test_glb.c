/* Unit tests of the GLB writer: a tiny synthetic avatar (three bones, three
 * triangles, one morph) is written and read back, and the container, the
 * glTF document and the binary data are checked against the avatar. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include <meshoptimizer.h>

#include "formats/glb.h"

#define NV 5
#define NT 3
#define EPS 1e-6f

/* The synthetic avatar's arrays; tests that break it work on a copy of
 * the struct pointing at copies of the arrays they change. */
static float pos[3 * NV] = {-0.1f, 0.9f, 0,   0.1f, 0.9f, 0,   0.1f, 1.3f, 0,
                            -0.1f, 1.3f, 0,   0,    1.1f, 0.1f};
static float nrm[3 * NV] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
static float uv[2 * NV] = {0, 0, 1, 0, 1, 1, 0, 1, 0.5f, 0.5f};
static float color[3 * NV] = {0.8f, 0.6f, 0.5f, 0.8f, 0.6f, 0.5f, 0.1f, 0.1f, 0.1f,
                              0.1f, 0.1f, 0.1f, 0.9f, 0.2f, 0.2f};
static uint32_t idx[3 * NT] = {0, 1, 2, 0, 2, 3, 0, 1, 4};
/* Vertex 4 names joint 7 (no such bone) in a slot without weight: legal in
 * the avatar, written as joint 0. */
static uint8_t joints[4 * NV] = {0, 0, 0, 0, 0, 2, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 2, 1, 7, 0};
static float weights[4 * NV] = {1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 1, 0, 0, 0,
                                0.75f, 0.25f, 0, 0, 0.5f, 0.5f, 0, 0};
static char morph_names[1][MESH_MORPH_NAME_MAX] = {"jawOpen"};
static float morph_pos[3 * NV] = {0, 0, 0, 0, 0, 0, 0, 0.02f, 0, 0, 0, 0, 0, -0.05f, 0.02f};

static void add_bone(struct skel *s, const char *name, int parent, float x, float y, float z)
{
    struct skel_bone *b = &s->bones[s->n++];

    strcpy(b->name, name);
    b->parent = parent;
    b->offset[0] = x;
    b->offset[1] = y;
    b->offset[2] = z;
    b->tail[1] = 0.1f;
    b->order = SKEL_DEFAULT_ORDER;
}

static void make_avatar(struct avatar *a)
{
    memset(a, 0, sizeof(*a));
    strcpy(a->id, "tiny");
    strcpy(a->name, "Крихітка");
    add_bone(&a->skel, "hips", -1, 0, 1, 0);
    add_bone(&a->skel, "spine", 0, 0, 0.2f, 0);
    add_bone(&a->skel, "leftUpperLeg", 0, 0.1f, -0.05f, 0);
    a->capsule_radius[1] = 0.12f;
    a->mesh = (struct mesh){
        .nverts = NV, .ntris = NT, .pos = pos, .nrm = nrm, .uv = uv, .color = color, .idx = idx,
        .joints = joints, .weights = weights, .nmorphs = 1, .morph_names = morph_names,
        .morph_pos = morph_pos,
    };
}

/* A GLB read back: the document and the BIN chunk inside `data`. */
struct glb {
    uint8_t *data;
    size_t len;
    json_t *doc;
    const uint8_t *bin;
    size_t bin_len;
};

static uint32_t u32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* Writes `a` with `write` (glb_write or glb_write_meshopt), checks the
 * container and parses the JSON chunk. */
static void write_form_and_parse(const struct avatar *a,
                                 int (*write)(const struct avatar *, uint8_t **, size_t *),
                                 struct glb *g)
{
    uint32_t json_len;
    json_error_t jerr;

    assert_int_equal(write(a, &g->data, &g->len), 0);
    assert_true(g->len >= 28);
    assert_int_equal(u32(g->data), 0x46546C67);
    assert_int_equal(u32(g->data + 4), 2);
    assert_int_equal(u32(g->data + 8), g->len);
    json_len = u32(g->data + 12);
    assert_int_equal(u32(g->data + 16), 0x4E4F534A);
    assert_int_equal(json_len % 4, 0);
    assert_true(20 + json_len + 8 <= g->len);
    g->bin_len = u32(g->data + 20 + json_len);
    assert_int_equal(u32(g->data + 24 + json_len), 0x004E4942);
    assert_int_equal(g->bin_len % 4, 0);
    assert_int_equal(28 + json_len + g->bin_len, g->len);
    g->bin = g->data + 28 + json_len;
    /* Padding is spaces, which the JSON parser skips. */
    g->doc = json_loadb((const char *)g->data + 20, json_len, 0, &jerr);
    if (!g->doc)
        fail_msg("JSON chunk: %s", jerr.text);
}

static void write_and_parse(const struct avatar *a, struct glb *g)
{
    write_form_and_parse(a, glb_write, g);
}

static int setup(void **state)
{
    struct glb *g = calloc(1, sizeof(*g));
    struct avatar a;

    make_avatar(&a);
    write_and_parse(&a, g);
    *state = g;
    return 0;
}

static int teardown(void **state)
{
    struct glb *g = *state;

    json_decref(g->doc);
    free(g->data);
    free(g);
    return 0;
}

static json_t *get(json_t *doc, const char *array, json_int_t i)
{
    json_t *v = json_array_get(json_object_get(doc, array), (size_t)i);

    assert_non_null(v);
    return v;
}

static json_int_t int_of(json_t *obj, const char *key)
{
    json_t *v = json_object_get(obj, key);

    assert_true(json_is_integer(v));
    return json_integer_value(v);
}

static json_t *primitive(json_t *doc)
{
    return json_array_get(json_object_get(get(doc, "meshes", 0), "primitives"), 0);
}

static json_int_t attribute(json_t *doc, const char *name)
{
    return int_of(json_object_get(primitive(doc), "attributes"), name);
}

/* The bytes of accessor i, after checking its type and count. */
static const void *accessor_data(const struct glb *g, json_int_t i, int ctype, const char *type,
                                 size_t count)
{
    json_t *acc = get(g->doc, "accessors", i);
    json_t *view = get(g->doc, "bufferViews", int_of(acc, "bufferView"));

    assert_int_equal(int_of(acc, "componentType"), ctype);
    assert_string_equal(json_string_value(json_object_get(acc, "type")), type);
    assert_int_equal(int_of(acc, "count"), count);
    assert_null(json_object_get(acc, "byteOffset"));
    return g->bin + int_of(view, "byteOffset");
}

static void assert_floats(json_t *arr, const float *expect, int n)
{
    assert_int_equal(json_array_size(arr), n);
    for (int i = 0; i < n; i++)
        assert_float_equal(json_number_value(json_array_get(arr, i)), expect[i], EPS);
}

static void test_asset(void **state)
{
    struct glb *g = *state;
    json_t *asset = json_object_get(g->doc, "asset");

    assert_string_equal(json_string_value(json_object_get(asset, "version")), "2.0");
    assert_non_null(json_string_value(json_object_get(asset, "generator")));
    assert_string_equal(json_string_value(json_object_get(json_object_get(asset, "extras"), "id")),
                        "tiny");
    assert_string_equal(
        json_string_value(json_object_get(json_object_get(asset, "extras"), "name")), "Крихітка");
}

static void test_views_inside_buffer(void **state)
{
    struct glb *g = *state;
    json_t *views = json_object_get(g->doc, "bufferViews"), *v;
    json_int_t buffer_len = int_of(get(g->doc, "buffers", 0), "byteLength");
    size_t i;

    assert_int_equal(json_array_size(json_object_get(g->doc, "buffers")), 1);
    assert_null(json_object_get(get(g->doc, "buffers", 0), "uri"));
    assert_true(buffer_len <= (json_int_t)g->bin_len && buffer_len + 3 >= (json_int_t)g->bin_len);
    assert_true(json_array_size(views) > 0);
    json_array_foreach(views, i, v) {
        json_int_t off = int_of(v, "byteOffset"), len = int_of(v, "byteLength");

        assert_int_equal(int_of(v, "buffer"), 0);
        assert_int_equal(off % 4, 0);
        assert_true(len > 0 && off + len <= buffer_len);
        assert_null(json_object_get(v, "byteStride"));
    }
}

static void test_vertex_attributes(void **state)
{
    struct glb *g = *state;
    json_t *prim = primitive(g->doc);
    static const struct {
        const char *name;
        const float *data;
        const char *type;
        int ncomp;
    } floats[] = {
        {"POSITION", pos, "VEC3", 3},   {"NORMAL", nrm, "VEC3", 3},
        {"TEXCOORD_0", uv, "VEC2", 2},  {"COLOR_0", color, "VEC3", 3},
        {"WEIGHTS_0", weights, "VEC4", 4},
    };

    assert_int_equal(int_of(prim, "mode"), 4);
    assert_int_equal(int_of(prim, "material"), 0);
    for (size_t i = 0; i < sizeof(floats) / sizeof(floats[0]); i++) {
        const void *d = accessor_data(g, attribute(g->doc, floats[i].name), 5126, floats[i].type, NV);

        assert_memory_equal(d, floats[i].data, sizeof(float) * floats[i].ncomp * NV);
    }
    assert_memory_equal(accessor_data(g, int_of(prim, "indices"), 5125, "SCALAR", 3 * NT), idx,
                        sizeof(idx));
    assert_int_equal(int_of(get(g->doc, "bufferViews",
                                int_of(get(g->doc, "accessors", int_of(prim, "indices")),
                                       "bufferView")),
                            "target"),
                     34963);
}

static void test_joints_zero_weight_slots(void **state)
{
    struct glb *g = *state;
    const uint8_t *j = accessor_data(g, attribute(g->doc, "JOINTS_0"), 5121, "VEC4", NV);
    uint8_t expect[4 * NV];

    memcpy(expect, joints, sizeof(expect));
    expect[18] = 0; /* the weightless joint 7 of vertex 4 */
    assert_memory_equal(j, expect, sizeof(expect));
}

static void test_position_bounds(void **state)
{
    struct glb *g = *state;
    json_t *acc = get(g->doc, "accessors", attribute(g->doc, "POSITION"));
    static const float lo[3] = {-0.1f, 0.9f, 0}, hi[3] = {0.1f, 1.3f, 0.1f};

    assert_floats(json_object_get(acc, "min"), lo, 3);
    assert_floats(json_object_get(acc, "max"), hi, 3);
    /* Written exactly: the float read back from JSON is the stored float. */
    assert_true((float)json_number_value(json_array_get(json_object_get(acc, "max"), 1)) == 1.3f);
}

static void test_morph_targets(void **state)
{
    struct glb *g = *state;
    json_t *mesh = get(g->doc, "meshes", 0);
    json_t *targets = json_object_get(primitive(g->doc), "targets");
    json_t *names = json_object_get(json_object_get(mesh, "extras"), "targetNames");
    json_int_t t;
    json_t *acc;
    static const float lo[3] = {0, -0.05f, 0}, hi[3] = {0, 0.02f, 0.02f};

    assert_int_equal(json_array_size(targets), 1);
    assert_int_equal(json_object_size(json_array_get(targets, 0)), 1);
    t = int_of(json_array_get(targets, 0), "POSITION");
    assert_memory_equal(accessor_data(g, t, 5126, "VEC3", NV), morph_pos, sizeof(morph_pos));
    acc = get(g->doc, "accessors", t);
    assert_floats(json_object_get(acc, "min"), lo, 3);
    assert_floats(json_object_get(acc, "max"), hi, 3);
    assert_int_equal(json_array_size(names), 1);
    assert_string_equal(json_string_value(json_array_get(names, 0)), "jawOpen");
    assert_int_equal(json_array_size(json_object_get(mesh, "weights")), 1);
    assert_true(json_number_value(json_array_get(json_object_get(mesh, "weights"), 0)) == 0);
}

static void test_nodes_follow_skeleton(void **state)
{
    struct glb *g = *state;
    struct avatar a;
    json_t *nodes = json_object_get(g->doc, "nodes");

    make_avatar(&a);
    assert_int_equal(json_array_size(nodes), a.skel.n + 1);
    for (int i = 0; i < a.skel.n; i++) {
        json_t *node = json_array_get(nodes, i), *children = json_object_get(node, "children");
        size_t nchildren = 0;

        assert_string_equal(json_string_value(json_object_get(node, "name")), a.skel.bones[i].name);
        assert_floats(json_object_get(node, "translation"), a.skel.bones[i].offset, 3);
        assert_null(json_object_get(node, "rotation"));
        for (int j = 0; j < a.skel.n; j++) {
            if (a.skel.bones[j].parent != i)
                continue;
            assert_int_equal(json_integer_value(json_array_get(children, nchildren)), j);
            nchildren++;
        }
        assert_int_equal(json_array_size(children), nchildren);
        if (nchildren == 0)
            assert_null(children);
    }
    assert_float_equal(json_number_value(json_object_get(
                           json_object_get(json_array_get(nodes, 1), "extras"), "capsuleRadius")),
                       0.12f, EPS);
    assert_null(json_object_get(json_array_get(nodes, 0), "extras"));
}

static void test_mesh_node_and_scene(void **state)
{
    struct glb *g = *state;
    json_t *mesh_node = get(g->doc, "nodes", 3);
    json_t *scene = get(g->doc, "scenes", int_of(g->doc, "scene"));
    static const char *transforms[] = {"translation", "rotation", "scale", "matrix", "children"};

    assert_string_equal(json_string_value(json_object_get(mesh_node, "name")), "avatar");
    assert_int_equal(int_of(mesh_node, "mesh"), 0);
    assert_int_equal(int_of(mesh_node, "skin"), 0);
    for (size_t i = 0; i < sizeof(transforms) / sizeof(transforms[0]); i++)
        assert_null(json_object_get(mesh_node, transforms[i]));
    assert_int_equal(json_array_size(json_object_get(scene, "nodes")), 2);
    assert_int_equal(json_integer_value(json_array_get(json_object_get(scene, "nodes"), 0)), 0);
    assert_int_equal(json_integer_value(json_array_get(json_object_get(scene, "nodes"), 1)), 3);
}

static void test_skin_inverse_bind_matrices(void **state)
{
    struct glb *g = *state;
    json_t *skin = get(g->doc, "skins", 0), *jarr = json_object_get(skin, "joints");
    json_int_t ibm_acc = int_of(skin, "inverseBindMatrices");
    const float *ibm = accessor_data(g, ibm_acc, 5126, "MAT4", 3);
    struct avatar a;
    vec3 starts[3];

    make_avatar(&a);
    skel_rest_positions(&a.skel, starts);
    assert_int_equal(int_of(skin, "skeleton"), 0);
    assert_int_equal(json_array_size(jarr), 3);
    for (int i = 0; i < 3; i++) {
        mat4 m, fk[3], prod;

        assert_int_equal(json_integer_value(json_array_get(jarr, i)), i);
        memcpy(m, ibm + 16 * i, sizeof(m));
        /* Column-major: the translation is the fourth column. */
        for (int k = 0; k < 3; k++)
            assert_float_equal(m[3][k], -starts[i][k], EPS);
        assert_int_equal(skel_fk(&a.skel, NULL, fk), 0);
        glm_mat4_mul(m, fk[i], prod);
        for (int c = 0; c < 4; c++)
            for (int r = 0; r < 4; r++)
                assert_float_equal(prod[c][r], c == r ? 1.0f : 0.0f, EPS);
    }
    /* IBM data is not vertex data: its view has no target. */
    assert_null(json_object_get(
        get(g->doc, "bufferViews", int_of(get(g->doc, "accessors", ibm_acc), "bufferView")),
        "target"));
}

static void test_material(void **state)
{
    struct glb *g = *state;
    json_t *mat = get(g->doc, "materials", 0);
    json_t *pbr = json_object_get(mat, "pbrMetallicRoughness");
    static const float white[4] = {1, 1, 1, 1};

    assert_floats(json_object_get(pbr, "baseColorFactor"), white, 4);
    assert_true(json_number_value(json_object_get(pbr, "metallicFactor")) == 0);
    assert_float_equal(json_number_value(json_object_get(pbr, "roughnessFactor")), 0.8, EPS);
    assert_true(json_is_false(json_object_get(mat, "doubleSided")));
}

static void test_deterministic(void **state)
{
    struct glb *g = *state;
    struct avatar a;
    uint8_t *again;
    size_t len;

    make_avatar(&a);
    assert_int_equal(glb_write(&a, &again, &len), 0);
    assert_int_equal(len, g->len);
    assert_memory_equal(again, g->data, len);
    free(again);
}

static void test_without_morphs(void **state)
{
    struct avatar a;
    struct glb g = {0};

    (void)state;
    make_avatar(&a);
    a.mesh.nmorphs = 0;
    a.mesh.morph_names = NULL;
    a.mesh.morph_pos = NULL;
    write_and_parse(&a, &g);
    assert_null(json_object_get(primitive(g.doc), "targets"));
    assert_null(json_object_get(get(g.doc, "meshes", 0), "weights"));
    assert_null(json_object_get(get(g.doc, "meshes", 0), "extras"));
    json_decref(g.doc);
    free(g.data);
}

/* The compressed form's accessor i decoded with libmeshoptimizer's own
 * decoder into out (count * byteStride bytes); returns the stride. */
static size_t decode_view(const struct glb *g, json_int_t i, const char *mode, void *out)
{
    json_t *acc = get(g->doc, "accessors", i);
    json_t *view = get(g->doc, "bufferViews", int_of(acc, "bufferView"));
    json_t *ext = json_object_get(json_object_get(view, "extensions"), "EXT_meshopt_compression");
    const char *filter = json_string_value(json_object_get(ext, "filter"));
    size_t count = (size_t)int_of(ext, "count"), stride = (size_t)int_of(ext, "byteStride");
    const uint8_t *src = g->bin + int_of(ext, "byteOffset");
    size_t n = (size_t)int_of(ext, "byteLength");

    assert_non_null(ext);
    assert_int_equal(int_of(view, "buffer"), 1);
    assert_int_equal(int_of(ext, "buffer"), 0);
    assert_int_equal(int_of(view, "byteLength"), count * stride);
    assert_int_equal(int_of(acc, "count"), count);
    assert_string_equal(json_string_value(json_object_get(ext, "mode")), mode);
    if (strcmp(mode, "TRIANGLES") == 0) {
        assert_int_equal(meshopt_decodeIndexBuffer(out, count, stride, src, n), 0);
        return stride;
    }
    assert_int_equal(int_of(view, "byteStride"), stride);
    assert_int_equal(meshopt_decodeVertexBuffer(out, count, stride, src, n), 0);
    if (filter && strcmp(filter, "EXPONENTIAL") == 0)
        meshopt_decodeFilterExp(out, count, stride);
    else if (filter && strcmp(filter, "OCTAHEDRAL") == 0)
        meshopt_decodeFilterOct(out, count, stride);
    else
        assert_null(filter);
    return stride;
}

static void test_meshopt_form(void **state)
{
    struct avatar a;
    struct glb g = {0};
    float p[3 * NV], m[3 * NV];
    int8_t n[4 * NV];
    uint16_t w[4 * NV], tri[3 * NT];
    uint8_t j[4 * NV];
    json_t *targets, *fallback;

    (void)state;
    make_avatar(&a);
    write_form_and_parse(&a, glb_write_meshopt, &g);
    assert_string_equal(json_string_value(get(g.doc, "extensionsRequired", 0)), "EXT_meshopt_compression");
    assert_string_equal(json_string_value(get(g.doc, "extensionsRequired", 1)), "KHR_mesh_quantization");
    fallback = get(g.doc, "buffers", 1);
    assert_null(json_object_get(fallback, "uri"));
    assert_true(json_is_true(json_object_get(
        json_object_get(json_object_get(fallback, "extensions"), "EXT_meshopt_compression"), "fallback")));

    /* Positions to 2^-14 of each vertex's largest coordinate, and bounds
     * that are the decoded values exactly. */
    assert_int_equal(decode_view(&g, attribute(g.doc, "POSITION"), "ATTRIBUTES", p), 12);
    for (int i = 0; i < 3 * NV; i++)
        assert_float_equal(p[i], pos[i], 1.3f / 16384);
    assert_true((float)json_number_value(json_array_get(
                    json_object_get(get(g.doc, "accessors", attribute(g.doc, "POSITION")), "max"), 1)) ==
                p[7]);

    /* Morph offsets: zeros stay exact zeros beside small offsets. */
    targets = json_object_get(primitive(g.doc), "targets");
    decode_view(&g, int_of(json_array_get(targets, 0), "POSITION"), "ATTRIBUTES", m);
    for (int i = 0; i < 3 * NV; i++) {
        if (morph_pos[i] == 0)
            assert_true(m[i] == 0);
        else
            assert_float_equal(m[i], morph_pos[i], fabsf(morph_pos[i]) / 256);
    }

    /* Octahedral normals: +Z as (0, 0, 127) normalised bytes. */
    assert_int_equal(decode_view(&g, attribute(g.doc, "NORMAL"), "ATTRIBUTES", n), 4);
    assert_int_equal(int_of(get(g.doc, "accessors", attribute(g.doc, "NORMAL")), "componentType"), 5120);
    for (int v = 0; v < NV; v++) {
        assert_int_equal(n[4 * v], 0);
        assert_int_equal(n[4 * v + 2], 127);
    }

    /* 16-bit weights summing to exactly 65535; a weightless slot names joint 0. */
    assert_int_equal(decode_view(&g, attribute(g.doc, "WEIGHTS_0"), "ATTRIBUTES", w), 8);
    decode_view(&g, attribute(g.doc, "JOINTS_0"), "ATTRIBUTES", j);
    for (int v = 0; v < NV; v++) {
        long sum = 0;

        for (int k = 0; k < 4; k++) {
            sum += w[4 * v + k];
            assert_true(fabsf(w[4 * v + k] / 65535.0f - weights[4 * v + k]) <= 1.0f / 65535);
            assert_int_equal(j[4 * v + k], w[4 * v + k] ? joints[4 * v + k] : 0);
        }
        assert_int_equal(sum, 65535);
    }

    /* 16-bit indices: each triangle's corners, in the same cyclic order. */
    assert_int_equal(int_of(get(g.doc, "accessors", int_of(primitive(g.doc), "indices")), "componentType"), 5123);
    assert_int_equal(decode_view(&g, int_of(primitive(g.doc), "indices"), "TRIANGLES", tri), 2);
    for (int t = 0; t < NT; t++) {
        int r = tri[3 * t] == idx[3 * t] ? 0 : tri[3 * t + 1] == idx[3 * t] ? 1 : 2;

        for (int k = 0; k < 3; k++)
            assert_int_equal(tri[3 * t + (r + k) % 3], idx[3 * t + k]);
    }
    json_decref(g.doc);
    free(g.data);
}

static void assert_invalid(const struct avatar *a)
{
    uint8_t *out = NULL;
    size_t len = 0;

    assert_int_equal(glb_write(a, &out, &len), -EINVAL);
    assert_null(out);
    assert_int_equal(glb_write_meshopt(a, &out, &len), -EINVAL);
    assert_null(out);
}

static void test_invalid_avatars(void **state)
{
    struct avatar a;
    uint32_t bad_idx[3 * NT];
    uint8_t bad_joints[4 * NV];
    float bad_weights[4 * NV];
    float bad_pos[3 * NV];

    (void)state;
    make_avatar(&a);
    a.mesh.nverts = 0;
    assert_invalid(&a);

    make_avatar(&a);
    a.mesh.ntris = 0;
    assert_invalid(&a);

    make_avatar(&a);
    memcpy(bad_idx, idx, sizeof(idx));
    bad_idx[4] = NV;
    a.mesh.idx = bad_idx;
    assert_invalid(&a);

    make_avatar(&a);
    memcpy(bad_joints, joints, sizeof(joints));
    bad_joints[0] = 3; /* a weighted joint beyond the skeleton */
    a.mesh.joints = bad_joints;
    assert_invalid(&a);

    make_avatar(&a);
    memcpy(bad_joints, joints, sizeof(joints));
    bad_joints[5] = 0; /* vertex 1: joint 0 twice, both weighted */
    a.mesh.joints = bad_joints;
    assert_invalid(&a);

    make_avatar(&a);
    memcpy(bad_weights, weights, sizeof(weights));
    bad_weights[0] = 0.5f; /* vertex 0 sums to 0.5 */
    a.mesh.weights = bad_weights;
    assert_invalid(&a);

    make_avatar(&a);
    a.mesh.nrm = NULL;
    assert_invalid(&a);

    make_avatar(&a);
    memcpy(bad_pos, pos, sizeof(pos));
    bad_pos[7] = NAN; /* no JSON form for the bounds */
    a.mesh.pos = bad_pos;
    assert_invalid(&a);

    make_avatar(&a);
    a.skel.bones[2].parent = 2; /* a bone that is its own parent */
    assert_invalid(&a);

    make_avatar(&a);
    a.skel.bones[1].name[0] = (char)0xff; /* not UTF-8 */
    assert_invalid(&a);

    assert_int_equal(glb_write(NULL, NULL, NULL), -EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_asset, setup, teardown),
        cmocka_unit_test_setup_teardown(test_views_inside_buffer, setup, teardown),
        cmocka_unit_test_setup_teardown(test_vertex_attributes, setup, teardown),
        cmocka_unit_test_setup_teardown(test_joints_zero_weight_slots, setup, teardown),
        cmocka_unit_test_setup_teardown(test_position_bounds, setup, teardown),
        cmocka_unit_test_setup_teardown(test_morph_targets, setup, teardown),
        cmocka_unit_test_setup_teardown(test_nodes_follow_skeleton, setup, teardown),
        cmocka_unit_test_setup_teardown(test_mesh_node_and_scene, setup, teardown),
        cmocka_unit_test_setup_teardown(test_skin_inverse_bind_matrices, setup, teardown),
        cmocka_unit_test_setup_teardown(test_material, setup, teardown),
        cmocka_unit_test_setup_teardown(test_deterministic, setup, teardown),
        cmocka_unit_test(test_without_morphs),
        cmocka_unit_test(test_meshopt_form),
        cmocka_unit_test(test_invalid_avatars),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
