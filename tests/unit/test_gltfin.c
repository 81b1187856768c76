/* Unit tests of the humanoid glTF reader: the default avatar written as a
 * VRM 1.0 GLB by glb.c comes back as itself; the same file with its rest
 * pose spoiled in the ways real files differ (turned to face -Z and moved,
 * arms in an A-pose, a hand rolled, optional bones left out) comes back
 * in the conventions' T-pose; hostile and wrong files are refused with the
 * field named. Files are changed by editing their glTF JSON and packing
 * it again with the original BIN chunk. */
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

#include <jansson.h>

#include "formats/glb.h"
#include "formats/gltfin.h"
#include "jpegmake.h"

static struct avatar def;
static uint8_t *file;
static size_t file_len;

static uint32_t rd32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* A whole 64 x 32 JPEG, made by libjpeg in setup (jpegmake.h). */
static unsigned char *jpeg;
static size_t jpeg_len;

static int setup(void **state)
{
    (void)state;
    if (avatar_generate(&def) < 0 || glb_write(&def, &file, &file_len) < 0)
        return -1;
    jpegmake(64, 32, 0, &jpeg, &jpeg_len);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    avatar_free(&def);
    free(file);
    free(jpeg);
    return 0;
}

/* The file's glTF JSON (a new reference). */
static json_t *file_json(void)
{
    json_error_t e;

    return json_loadb((const char *)file + 20, rd32(file + 12), 0, &e);
}

/* Packs doc with the file's BIN chunk and reads it. */
static int read_doc(json_t *doc, struct avatar *a, struct gltf_fault *f)
{
    size_t jlen = rd32(file + 12), at = 20 + jlen;
    char *text = json_dumps(doc, JSON_COMPACT);
    uint8_t *glb;
    size_t len;
    int rc;

    assert_non_null(text);
    assert_int_equal(glb_pack(text, file + at + 8, rd32(file + at), &glb, &len), 0);
    rc = gltfin_read(glb, len, a, f);
    free(text);
    free(glb);
    return rc;
}

#define assert_vec3_near(a, b, eps) vec3_near(a, b, eps, __LINE__)

static void vec3_near(const float *a, const float *b, float eps, int line)
{
    for (int i = 0; i < 3; i++)
        if (!(fabsf(a[i] - b[i]) <= eps))
            fail_msg("line %d: (%g %g %g) is not within %g of (%g %g %g)", line, a[0], a[1], a[2],
                     eps, b[0], b[1], b[2]);
}

/* Every bone of the default avatar at its rest position, within eps. */
static void assert_same_skeleton(const struct avatar *a, float eps)
{
    vec3 ra[SKEL_MAX_BONES], rd[SKEL_MAX_BONES];

    skel_rest_positions(&a->skel, ra);
    skel_rest_positions(&def.skel, rd);
    for (int i = 0; i < def.skel.n; i++) {
        int j = skel_find(&a->skel, def.skel.bones[i].name);

        assert_true(j >= 0);
        assert_vec3_near(ra[j], rd[i], eps);
    }
}

static void test_round_trip(void **state)
{
    struct avatar a;
    struct gltf_fault f;

    (void)state;
    assert_int_equal(gltfin_read(file, file_len, &a, &f), 0);
    assert_int_equal(a.skel.n, def.skel.n);
    for (int i = 0; i < def.skel.n; i++) {
        const struct skel_bone *x = &a.skel.bones[i], *y = &def.skel.bones[i];

        assert_string_equal(x->name, y->name);
        assert_int_equal(x->parent, y->parent);
        assert_int_equal(x->order, y->order);
        assert_vec3_near(x->offset, y->offset, 1e-5f);
    }
    /* A tail between two bones is the next one's offset; one at a chain's
     * end (the crown, a fingertip, the chin) is read off the skin. */
    for (int i = 0; i < def.skel.n; i++)
        assert_vec3_near(a.skel.bones[i].tail, def.skel.bones[i].tail, 0.03f);
    assert_int_equal(a.mesh.nverts, def.mesh.nverts);
    assert_int_equal(a.mesh.ntris, def.mesh.ntris);
    for (uint32_t i = 0; i < def.mesh.nverts; i += 7) {
        assert_vec3_near(&a.mesh.pos[3 * i], &def.mesh.pos[3 * i], 1e-5f);
        assert_vec3_near(&a.mesh.nrm[3 * i], &def.mesh.nrm[3 * i], 1e-4f);
        assert_int_equal(a.mesh.joints[4 * i], def.mesh.joints[4 * i]);
        assert_true(fabsf(a.mesh.weights[4 * i] - def.mesh.weights[4 * i]) < 1e-6f);
    }
    assert_memory_equal(a.mesh.idx, def.mesh.idx, 3 * sizeof(uint32_t) * def.mesh.ntris);
    /* Each ARKit morph comes back by its own name (extras.targetNames and
     * the custom expressions), with its deltas. */
    assert_int_equal(a.mesh.nmorphs, def.mesh.nmorphs);
    for (int k = 0; k < def.mesh.nmorphs; k++) {
        int j = -1;

        for (int m = 0; m < a.mesh.nmorphs; m++)
            if (strcmp(a.mesh.morph_names[m], def.mesh.morph_names[k]) == 0)
                j = m;
        assert_true(j >= 0);
        for (uint32_t i = 0; i < def.mesh.nverts; i += 5)
            assert_vec3_near(&a.mesh.morph_pos[(size_t)j * 3 * a.mesh.nverts + 3 * i],
                             &def.mesh.morph_pos[(size_t)k * 3 * def.mesh.nverts + 3 * i], 1e-6f);
    }
    for (int i = 0; i < def.skel.n; i++)
        assert_true(fabsf(a.capsule_radius[i] - def.capsule_radius[i]) < 0.005f);
    avatar_free(&a);
}

static json_t *node_named(json_t *doc, const char *name, int *index)
{
    size_t i;
    json_t *n;

    json_array_foreach(json_object_get(doc, "nodes"), i, n) {
        if (strcmp(json_string_value(json_object_get(n, "name")), name) == 0) {
            if (index)
                *index = (int)i;
            return n;
        }
    }
    fail_msg("no node %s", name);
    return NULL;
}

/* The figure turned half round (facing -Z, its left hand on -X) and moved
 * by a new root node: it comes back facing +Z with its hips over the
 * origin and its feet on the floor. */
static void test_faces_minus_z(void **state)
{
    json_t *doc = file_json(), *nodes = json_object_get(doc, "nodes"), *scene;
    struct avatar a;
    struct gltf_fault f;
    int root = (int)json_array_size(nodes);

    (void)state;
    json_array_append_new(nodes, json_pack("{s:s, s:[f,f,f,f], s:[f,f,f], s:[i]}", "name", "turn",
                                           "rotation", 0.0, 1.0, 0.0, 0.0, "translation", 0.4, 0.3,
                                           -2.0, "children", 0));
    scene = json_object_get(json_array_get(json_object_get(doc, "scenes"), 0), "nodes");
    json_array_set_new(scene, 0, json_integer(root));
    assert_int_equal(read_doc(doc, &a, &f), 0);
    /* The soles, a fraction of a millimetre under the floor, are put on it. */
    assert_same_skeleton(&a, 5e-4f);
    json_decref(doc);
    avatar_free(&a);
}

/* Rotates node `name` by angle (radians) about axis, keeping the skin's
 * inverse bind matrices: the mesh is then bound in that pose. */
static void turn_node(json_t *doc, const char *name, float angle, vec3 axis)
{
    json_t *n = node_named(doc, name, NULL);
    versor q;

    glm_quatv(q, angle, axis);
    json_object_set_new(n, "rotation", json_pack("[f,f,f,f]", q[0], q[1], q[2], q[3]));
}

/* Arms lowered 40 degrees (an A-pose) and one hand rolled 30 degrees about
 * its axis: straightened back into the T-pose, bones and skin. */
static void test_a_pose(void **state)
{
    json_t *doc = file_json();
    struct avatar a;
    struct gltf_fault f;
    int hand;

    (void)state;
    turn_node(doc, "leftUpperArm", -0.7f, (vec3){0, 0, 1});
    turn_node(doc, "rightUpperArm", 0.7f, (vec3){0, 0, 1});
    turn_node(doc, "leftHand", 0.5f, (vec3){1, 0, 0});
    turn_node(doc, "rightLowerArm", 0.3f, (vec3){0, 1, 0});
    assert_int_equal(read_doc(doc, &a, &f), 0);
    assert_same_skeleton(&a, 1e-4f);
    /* Skin on one bone comes back where it was; skin blended across a
     * joint whose bones were turned differently (linear blend skinning
     * does not undo exactly) within a centimetre. */
    hand = skel_find(&def.skel, "leftHand");
    for (uint32_t i = 0; i < def.mesh.nverts; i++) {
        assert_vec3_near(&a.mesh.pos[3 * i], &def.mesh.pos[3 * i], 0.01f);
        if (def.mesh.weights[4 * i] == 1.0f && def.mesh.joints[4 * i] >= hand - 2)
            assert_vec3_near(&a.mesh.pos[3 * i], &def.mesh.pos[3 * i], 1e-4f);
    }
    json_decref(doc);
    avatar_free(&a);
}

static void drop_bone(json_t *doc, const char *name)
{
    json_t *bones = json_object_get(
        json_object_get(json_object_get(json_object_get(doc, "extensions"), "VRMC_vrm"), "humanoid"),
        "humanBones");

    assert_int_equal(json_object_del(bones, name), 0);
}

/* VRM's optional bones: without jaw and upperChest the skeleton has 53
 * bones; without eyes they are placed on the head where the default has
 * them (same proportions here). */
static void test_optional_bones(void **state)
{
    json_t *doc = file_json();
    struct avatar a;
    struct gltf_fault f;
    vec3 ra[SKEL_MAX_BONES], rd[SKEL_MAX_BONES];

    (void)state;
    drop_bone(doc, "jaw");
    drop_bone(doc, "upperChest");
    drop_bone(doc, "leftEye");
    drop_bone(doc, "rightEye");
    assert_int_equal(read_doc(doc, &a, &f), 0);
    assert_int_equal(a.skel.n, def.skel.n - 2);
    assert_int_equal(skel_find(&a.skel, "jaw"), -1);
    assert_int_equal(skel_find(&a.skel, "upperChest"), -1);
    skel_rest_positions(&a.skel, ra);
    skel_rest_positions(&def.skel, rd);
    assert_vec3_near(ra[skel_find(&a.skel, "leftEye")], rd[skel_find(&def.skel, "leftEye")], 1e-4f);
    /* The neck hangs from the chest now, where it was. */
    assert_int_equal(a.skel.bones[skel_find(&a.skel, "neck")].parent, skel_find(&a.skel, "chest"));
    assert_vec3_near(ra[skel_find(&a.skel, "neck")], rd[skel_find(&def.skel, "neck")], 1e-5f);
    json_decref(doc);
    avatar_free(&a);
}

/* The morph of def named `name`: its index, or a failure. */
static int def_morph(const char *name)
{
    for (int k = 0; k < def.mesh.nmorphs; k++)
        if (strcmp(def.mesh.morph_names[k], name) == 0)
            return k;
    fail_msg("no morph %s", name);
    return -1;
}

/* A VRM 1.0 file whose targets are not named as ARKit's (a VRoid-style
 * "Fcl_" name each) and whose only word on them is VRMC_vrm's preset
 * expressions: aa binds jawOpen's target at half weight, blinkLeft and
 * blinkRight the eyes'. They come back as the ARKit morphs the VRM 1.0
 * specification's presets mean (aa the open jaw), with the bound deltas
 * times the bind's weight, and no morph for an unbound target. */
static void test_vrm1_presets(void **state)
{
    json_t *doc = file_json(), *vrm, *mesh_node_binds, *names = json_array();
    const char *want[] = {"jawOpen", "eyeBlinkLeft", "eyeBlinkRight"};
    const double weight[] = {0.5, 1.0, 1.0};
    struct avatar a;
    struct gltf_fault f;
    json_int_t node = -1;
    size_t i;
    json_t *n;

    (void)state;
    json_array_foreach(json_object_get(doc, "nodes"), i, n)
        if (json_object_get(n, "mesh") && json_object_get(n, "skin"))
            node = (json_int_t)i;
    assert_true(node >= 0);
    for (int k = 0; k < def.mesh.nmorphs; k++) {
        char name[32];

        snprintf(name, sizeof(name), "Fcl_%d", k);
        json_array_append_new(names, json_string(name));
    }
    json_object_set_new(json_object_get(json_array_get(json_object_get(doc, "meshes"), 0), "extras"), "targetNames", names);
    vrm = json_object_get(json_object_get(doc, "extensions"), "VRMC_vrm");
    assert_non_null(vrm);
    mesh_node_binds = json_object();
    for (int m = 0; m < 3; m++)
        json_object_set_new(mesh_node_binds, m == 0 ? "aa" : m == 1 ? "blinkLeft" : "blinkRight",
                            json_pack("{s:[{s:I, s:i, s:f}]}", "morphTargetBinds", "node", node, "index",
                                      def_morph(want[m]), "weight", weight[m]));
    json_object_set_new(vrm, "expressions", json_pack("{s:o}", "preset", mesh_node_binds));
    assert_int_equal(read_doc(doc, &a, &f), 0);
    json_decref(doc);
    assert_int_equal(a.mesh.nmorphs, 3);
    for (int m = 0; m < 3; m++) {
        int j = -1, k = def_morph(want[m]);

        for (int x = 0; x < a.mesh.nmorphs; x++)
            if (strcmp(a.mesh.morph_names[x], want[m]) == 0)
                j = x;
        assert_true(j >= 0);
        for (uint32_t v = 0; v < def.mesh.nverts; v += 3) {
            vec3 d;

            glm_vec3_scale(&def.mesh.morph_pos[(size_t)k * 3 * def.mesh.nverts + 3 * v], (float)weight[m], d);
            assert_vec3_near(&a.mesh.morph_pos[(size_t)j * 3 * a.mesh.nverts + 3 * v], d, 1e-6f);
        }
    }
    avatar_free(&a);
}

static void expect_fault(json_t *doc, int want_rc, const char *field)
{
    struct avatar a;
    struct gltf_fault f;
    int rc = read_doc(doc, &a, &f);

    if (rc != want_rc || strcmp(f.field, field) != 0)
        fail_msg("rc %d (wanted %d), field '%s' (wanted '%s'): %s", rc, want_rc, f.field, field, f.message);
    assert_true(f.message[0] != '\0');
    assert_int_equal(a.mesh.nverts, 0);
    assert_null(a.mesh.pos);
    json_decref(doc);
}

/* Fingers of fewer joints (VRM makes Intermediate and Distal optional):
 * the index without its Distal, the little finger without its two last
 * joints, the right thumb without its Distal. The missing joints are
 * placed down the finger, so the skeleton keeps its 55 bones: the
 * straightened fingers' joints where the default has them (the same
 * proportions), the thumb's continuing its proximal bone's line. */
static void test_optional_fingers(void **state)
{
    static const char *const gone[] = {"leftIndexDistal", "leftLittleIntermediate", "leftLittleDistal",
                                       "rightThumbDistal"};
    json_t *doc = file_json();
    struct avatar a;
    struct gltf_fault f;
    vec3 ra[SKEL_MAX_BONES], rd[SKEL_MAX_BONES], seg;

    (void)state;
    for (size_t i = 0; i < 4; i++)
        drop_bone(doc, gone[i]);
    assert_int_equal(read_doc(doc, &a, &f), 0);
    json_decref(doc);
    assert_int_equal(a.skel.n, def.skel.n);
    skel_rest_positions(&a.skel, ra);
    skel_rest_positions(&def.skel, rd);
    for (size_t i = 0; i < 3; i++)
        assert_vec3_near(ra[skel_find(&a.skel, gone[i])], rd[skel_find(&def.skel, gone[i])], 1e-4f);
    /* The thumb: the default's length from the proximal joint, on the line
     * from the metacarpal's start through the proximal's. */
    {
        int d = skel_find(&a.skel, "rightThumbDistal"), p = skel_find(&a.skel, "rightThumbProximal"),
            m = skel_find(&a.skel, "rightThumbMetacarpal");
        vec3 line, cross;

        glm_vec3_sub(ra[d], ra[p], seg);
        assert_true(fabsf(glm_vec3_norm(seg) - glm_vec3_distance(rd[d], rd[p])) < 1e-4f);
        glm_vec3_sub(ra[p], ra[m], line);
        glm_vec3_cross(seg, line, cross);
        assert_true(glm_vec3_norm(cross) < 1e-4f * glm_vec3_norm(line) && glm_vec3_dot(seg, line) > 0);
    }
    /* Still refused: a finger without its Proximal. */
    doc = file_json();
    drop_bone(doc, "leftRingProximal");
    expect_fault(doc, -EINVAL, "extensions.VRMC_vrm.humanoid.humanBones.leftRingProximal");
    avatar_free(&a);
}


static void test_refusals(void **state)
{
    json_t *doc;
    struct avatar a;
    struct gltf_fault f;
    const uint8_t text[] = "{\"asset\":{\"version\":\"2.0\"}}";
    int n;

    (void)state;
    assert_int_equal(gltfin_read(text, sizeof(text), &a, &f), -EINVAL);
    assert_string_equal(f.field, "body");
    assert_int_equal(gltfin_read(file, 40, &a, &f), -EINVAL); /* cut short */
    assert_string_equal(f.field, "body");

    /* Without VRMC_vrm the nodes' names are read (the conventions' own, or
     * Mixamo's); with the hips named otherwise, nothing is a humanoid. */
    doc = file_json();
    json_object_del(json_object_get(doc, "extensions"), "VRMC_vrm");
    assert_int_equal(read_doc(doc, &a, &f), 0);
    assert_int_equal(a.skel.n, def.skel.n);
    avatar_free(&a);
    json_object_set_new(node_named(doc, "hips", NULL), "name", json_string("pelvis"));
    expect_fault(doc, -EINVAL, "extensions.VRMC_vrm");

    doc = file_json();
    drop_bone(doc, "leftIndexProximal");
    expect_fault(doc, -EINVAL, "extensions.VRMC_vrm.humanoid.humanBones.leftIndexProximal");

    doc = file_json();
    json_object_set_new(json_array_get(json_object_get(doc, "bufferViews"), 0), "byteOffset",
                        json_integer(1 << 30));
    expect_fault(doc, -EINVAL, "accessors[0]");

    doc = file_json();
    json_object_set_new(json_array_get(json_object_get(doc, "accessors"), 0), "count",
                        json_integer(1LL << 40));
    expect_fault(doc, -EFBIG, "accessors[0].count");

    doc = file_json();
    json_object_set_new(json_array_get(json_object_get(doc, "accessors"), 0), "byteOffset",
                        json_integer(-8));
    expect_fault(doc, -EINVAL, "accessors[0]");

    /* The hips made a child of their own hand: a circle. */
    doc = file_json();
    node_named(doc, "hips", &n);
    json_array_append_new(json_object_get(node_named(doc, "leftHand", NULL), "children"), json_integer(n));
    expect_fault(doc, -EINVAL, "nodes");

    doc = file_json();
    json_object_set_new(json_object_get(json_object_get(json_object_get(json_object_get(doc, "extensions"),
                                                                          "VRMC_vrm"),
                                                          "humanoid"),
                                         "humanBones"),
                        "head", json_pack("{s:i}", "node", 100000));
    expect_fault(doc, -EINVAL, "extensions.VRMC_vrm.humanoid.humanBones.head.node");
}

/* Bounded mutation: digits and punctuation of the glTF JSON changed at
 * random (a fixed seed), the file packed again; every outcome is an
 * avatar or a refusal naming a field, never a crash (ASan and UBSan
 * watch). */
static void test_mutations(void **state)
{
    json_t *doc = file_json();
    char *text = json_dumps(doc, JSON_COMPACT);
    size_t n = strlen(text), at = 20 + rd32(file + 12);
    uint32_t seed = 12345;
    int refused = 0;

    (void)state;
    for (int i = 0; i < 60; i++) {
        char *m = strdup(text);
        uint8_t *glb;
        size_t len;
        struct avatar a;
        struct gltf_fault f;
        int rc;

        for (int k = 0; k < 1 + i % 4; k++) {
            seed = seed * 1103515245u + 12345u;
            size_t p = (seed >> 8) % n;
            static const char subst[] = "0123456789-e.,:[]{}\"";

            m[p] = subst[(seed >> 3) % (sizeof(subst) - 1)];
        }
        assert_int_equal(glb_pack(m, file + at + 8, rd32(file + at), &glb, &len), 0);
        rc = gltfin_read(glb, len, &a, &f);
        if (rc == 0) {
            avatar_free(&a);
        } else {
            refused++;
            assert_true(f.field[0] != '\0' && f.message[0] != '\0');
            assert_null(a.mesh.pos);
        }
        free(glb);
        free(m);
    }
    assert_true(refused > 30);
    free(text);
    json_decref(doc);
}


/* A data URI of n bytes, in base64 (RFC 4648). Owned by the caller. */
static char *data_uri(const char *mime, const uint8_t *b, size_t n)
{
    static const char abc[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char *out = malloc(strlen(mime) + 16 + 4 * (n / 3 + 1)), *p;

    assert_non_null(out);
    p = out + sprintf(out, "data:%s;base64,", mime);
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)b[i] << 16 | (i + 1 < n ? (uint32_t)b[i + 1] << 8 : 0) | (i + 2 < n ? b[i + 2] : 0);

        *p++ = abc[v >> 18 & 63];
        *p++ = abc[v >> 12 & 63];
        *p++ = i + 1 < n ? abc[v >> 6 & 63] : '=';
        *p++ = i + 2 < n ? abc[v & 63] : '=';
    }
    *p = '\0';
    return out;
}

/* The default avatar's file with its material drawing image 0, a data URI
 * of bytes b (n) said to be `mime` (NULL: not said). */
static json_t *textured_doc(const uint8_t *b, size_t n, const char *mime)
{
    json_t *doc = file_json(), *img;
    char *uri = data_uri("image/jpeg", b, n);

    json_object_set_new(json_object_get(json_array_get(json_object_get(doc, "materials"), 0), "pbrMetallicRoughness"),
                        "baseColorTexture", json_pack("{s:i}", "index", 0));
    json_object_set_new(doc, "textures", json_pack("[{s:i}]", "source", 0));
    img = json_pack("{s:s}", "uri", uri);
    if (mime)
        json_object_set_new(img, "mimeType", json_string(mime));
    json_object_set_new(doc, "images", json_pack("[o]", img));
    free(uri);
    return doc;
}

/* A base-colour image is kept as its bytes, the triangles drawn with it a
 * part of the mesh; glb_write gives it back in the GLB (a bufferView),
 * where the reader finds the same bytes again. */
static void test_textures(void **state)
{
    json_t *doc = textured_doc(jpeg, jpeg_len, "image/jpeg");
    struct avatar a, b;
    struct gltf_fault f;
    uint8_t *glb;
    size_t len;

    (void)state;
    assert_int_equal(read_doc(doc, &a, &f), 0);
    json_decref(doc);
    assert_int_equal(a.mesh.nimages, 1);
    assert_string_equal(a.mesh.images[0].mime, "image/jpeg");
    assert_int_equal(a.mesh.images[0].len, jpeg_len);
    assert_memory_equal(a.mesh.images[0].data, jpeg, jpeg_len);
    assert_int_equal(a.mesh.nparts, 1);
    assert_int_equal(a.mesh.parts[0].first_tri, 0);
    assert_int_equal(a.mesh.parts[0].ntris, def.mesh.ntris);
    assert_int_equal(a.mesh.parts[0].image, 0);
    assert_memory_equal(a.mesh.uv, def.mesh.uv, 2 * sizeof(float) * def.mesh.nverts);

    /* Split into two parts, written and read again. */
    a.mesh.parts = realloc(a.mesh.parts, 2 * sizeof(*a.mesh.parts));
    a.mesh.parts[0] = (struct mesh_part){0, 100, -1};
    a.mesh.parts[1] = (struct mesh_part){100, a.mesh.ntris - 100, 0};
    a.mesh.nparts = 2;
    assert_int_equal(glb_write(&a, &glb, &len), 0);
    assert_int_equal(gltfin_read(glb, len, &b, &f), 0);
    free(glb);
    assert_int_equal(b.mesh.nimages, 1);
    assert_memory_equal(b.mesh.images[0].data, jpeg, jpeg_len);
    assert_int_equal(b.mesh.nparts, 2);
    assert_int_equal(b.mesh.parts[1].first_tri, 100);
    assert_int_equal(b.mesh.parts[1].image, 0);
    assert_int_equal(b.mesh.parts[0].image, -1);
    avatar_free(&b);
    /* So does the compressed writer; parts that do not cover the mesh are
     * not written. */
    assert_int_equal(glb_write_meshopt(&a, &glb, &len), 0);
    free(glb);
    a.mesh.parts[1].ntris--;
    assert_int_equal(glb_write(&a, &glb, &len), -EINVAL);
    avatar_free(&a);
}

static void test_texture_refusals(void **state)
{
    static const uint8_t gif[] = "GIF89a\x10\x00\x10\x00";
    uint8_t *big = malloc(jpeg_len);
    size_t sof = 2;
    json_t *doc;

    (void)state;
    doc = textured_doc(gif, sizeof(gif), NULL);
    expect_fault(doc, -EINVAL, "images[0].uri");
    doc = textured_doc(jpeg, jpeg_len, "image/png");
    expect_fault(doc, -EINVAL, "images[0].mimeType");
    assert_non_null(big);
    memcpy(big, jpeg, jpeg_len);
    while (big[sof] != 0xFF || big[sof + 1] != 0xC0)
        sof++;
    big[sof + 5] = 0x20; /* 8224 pixels high */
    doc = textured_doc(big, jpeg_len, NULL);
    expect_fault(doc, -EFBIG, "images[0].uri");
    free(big);
    /* Cut in half, or before its EOI (the header all there): not whole. */
    doc = textured_doc(jpeg, jpeg_len / 2, NULL);
    expect_fault(doc, -EINVAL, "images[0].uri");
    doc = textured_doc(jpeg, jpeg_len - 2, "image/jpeg");
    expect_fault(doc, -EINVAL, "images[0].uri");
    doc = textured_doc(jpeg, jpeg_len, NULL);
    json_object_set_new(json_array_get(json_object_get(doc, "images"), 0), "uri", json_string("skin.png"));
    expect_fault(doc, -EINVAL, "images[0].uri");
    doc = textured_doc(jpeg, jpeg_len, NULL);
    json_object_set_new(json_array_get(json_object_get(doc, "images"), 0), "uri",
                        json_string("data:image/png;base64,#not64#"));
    expect_fault(doc, -EINVAL, "images[0].uri");
    doc = textured_doc(jpeg, jpeg_len, NULL);
    json_object_set_new(json_object_get(json_object_get(json_array_get(json_object_get(doc, "materials"), 0),
                                                        "pbrMetallicRoughness"),
                                        "baseColorTexture"),
                        "texCoord", json_integer(1));
    expect_fault(doc, -EINVAL, "materials[0].pbrMetallicRoughness.baseColorTexture.texCoord");
    doc = textured_doc(jpeg, jpeg_len, NULL);
    json_object_del(json_array_get(json_object_get(doc, "textures"), 0), "source");
    expect_fault(doc, -EINVAL, "textures[0].source");
    doc = textured_doc(jpeg, jpeg_len, NULL);
    json_object_set_new(json_array_get(json_object_get(doc, "images"), 0), "bufferView", json_integer(9999));
    expect_fault(doc, -EINVAL, "images[0]");
}

/* The compressed form (EXT_meshopt_compression, KHR_mesh_quantization),
 * as zhestd serves model.glb, is decoded and read as the plain one: the
 * same skeleton, the mesh within the form's quantisation (positions about
 * 0.1 mm, 16-bit weights). */
static void test_meshopt_round_trip(void **state)
{
    struct avatar a;
    struct gltf_fault f;
    uint8_t *glb;
    size_t len;

    (void)state;
    assert_int_equal(glb_write_meshopt(&def, &glb, &len), 0);
    assert_true(len < file_len / 3);
    if (gltfin_read(glb, len, &a, &f) != 0)
        fail_msg("%s: %s", f.field, f.message);
    free(glb);
    assert_same_skeleton(&a, 1e-5f);
    assert_int_equal(a.mesh.nverts, def.mesh.nverts);
    /* The same triangles in order; the index codec may start one at another corner. */
    for (uint32_t t = 0; t < def.mesh.ntris; t++) {
        const uint32_t *x = &a.mesh.idx[3 * t], *y = &def.mesh.idx[3 * t];
        int r = x[0] == y[0] ? 0 : x[0] == y[1] ? 1 : 2;

        assert_true(x[0] == y[r] && x[1] == y[(r + 1) % 3] && x[2] == y[(r + 2) % 3]);
    }
    for (uint32_t i = 0; i < def.mesh.nverts; i++) {
        assert_vec3_near(&a.mesh.pos[3 * i], &def.mesh.pos[3 * i], 2e-4f);
        assert_true(fabsf(a.mesh.weights[4 * i] - def.mesh.weights[4 * i]) < 1e-4f);
        assert_int_equal(a.mesh.joints[4 * i], def.mesh.joints[4 * i]);
    }
    assert_int_equal(a.mesh.nmorphs, def.mesh.nmorphs);
    for (int k = 0; k < def.mesh.nmorphs; k++)
        assert_string_equal(a.mesh.morph_names[k], def.mesh.morph_names[k]);
    avatar_free(&a);
}

/* A compressed view that is malformed or does not decode is refused with
 * the view named; nothing is left. */
static void test_meshopt_refusals(void **state)
{
    static const struct {
        const char *key;
        long long value;
        int rc;
    } edits[] = {{"byteStride", 3, -EINVAL}, {"count", 1LL << 40, -EINVAL}, {"count", 1 << 26, -EFBIG},
                 {"byteLength", 1LL << 31, -EINVAL}, {"byteLength", 7, -EINVAL}, {"buffer", 1, -EINVAL}};
    uint8_t *glb;
    size_t len;

    (void)state;
    assert_int_equal(glb_write_meshopt(&def, &glb, &len), 0);
    for (size_t e = 0; e < sizeof(edits) / sizeof(edits[0]); e++) {
        size_t jlen = rd32(glb + 12), at = 20 + jlen;
        json_t *doc = json_loadb((const char *)glb + 20, jlen, 0, NULL), *ext;
        struct avatar a;
        struct gltf_fault f;
        uint8_t *bad;
        size_t badlen;
        char *text;
        int rc;

        /* View 0 holds the positions, which every reading needs. */
        ext = json_object_get(json_object_get(json_array_get(json_object_get(doc, "bufferViews"), 0), "extensions"),
                              "EXT_meshopt_compression");
        assert_non_null(ext);
        json_object_set_new(ext, edits[e].key, json_integer(edits[e].value));
        text = json_dumps(doc, JSON_COMPACT);
        assert_int_equal(glb_pack(text, glb + at + 8, rd32(glb + at), &bad, &badlen), 0);
        rc = gltfin_read(bad, badlen, &a, &f);
        if (rc != edits[e].rc || strcmp(f.field, "bufferViews[0].extensions.EXT_meshopt_compression") != 0)
            fail_msg("%s = %lld: rc %d, %s: %s", edits[e].key, edits[e].value, rc, f.field, f.message);
        assert_null(a.mesh.pos);
        free(bad);
        free(text);
        json_decref(doc);
    }
    free(glb);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_faces_minus_z),
        cmocka_unit_test(test_a_pose),
        cmocka_unit_test(test_optional_bones),
        cmocka_unit_test(test_vrm1_presets),
        cmocka_unit_test(test_optional_fingers),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_mutations),
        cmocka_unit_test(test_textures),
        cmocka_unit_test(test_texture_refusals),
        cmocka_unit_test(test_meshopt_round_trip),
        cmocka_unit_test(test_meshopt_refusals),
    };

    return cmocka_run_group_tests(tests, setup, teardown);
}
