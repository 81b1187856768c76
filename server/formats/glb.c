#include "formats/glb.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "formats/vrm.h"

/* Vertex data is copied into the BIN chunk as it lies in memory, and glTF
 * is little-endian. */
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "glb.c writes host-order floats; it needs a little-endian target"
#endif

#define GLB_MAGIC 0x46546C67u  /* "glTF" */
#define GLB_VERSION 2u
#define GLB_HEADER 12u
#define GLB_CHUNK_HEADER 8u
#define CHUNK_JSON 0x4E4F534Au /* "JSON" */
#define CHUNK_BIN 0x004E4942u  /* "BIN\0" */

/* 9 significant digits print every float exactly, so accessor min/max
 * match the binary data bit for bit. */
#define JSON_FLAGS (JSON_COMPACT | JSON_REAL_PRECISION(9))

#define WEIGHT_SUM_TOLERANCE 1e-3f

enum component { CT_UBYTE = 5121, CT_UINT = 5125, CT_FLOAT = 5126 };
enum view_target { TARGET_NONE = 0, TARGET_ARRAY = 34962, TARGET_ELEMENTS = 34963 };
enum { MODE_TRIANGLES = 4 };

/* The BIN chunk being filled and the bufferViews and accessors that
 * describe it, one view per accessor. */
struct builder {
    json_t *views;
    json_t *accessors;
    uint8_t *bin;
    size_t len;
    size_t cap;
};

static size_t pad4(size_t n)
{
    return (n + 3) & ~(size_t)3;
}

static int all_finite(const float *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* jansson refuses strings that are not UTF-8; names live in fixed arrays
 * that need not be NUL-terminated. */
static int name_ok(const char *s, size_t max)
{
    json_t *j = json_stringn(s, strnlen(s, max));

    json_decref(j);
    return j != NULL;
}

static int check_arrays(const struct mesh *m)
{
    if (m->nverts == 0 || m->ntris == 0 || m->nmorphs < 0)
        return -EINVAL;
    if (!m->pos || !m->nrm || !m->uv || !m->color || !m->idx || !m->joints || !m->weights)
        return -EINVAL;
    if (m->nmorphs > 0 && (!m->morph_names || !m->morph_pos))
        return -EINVAL;
    return 0;
}

/* The GLB header stores its length in 32 bits. Refuse a mesh whose binary
 * data would take more than half of that (the rest is room for the JSON
 * chunk), so that no size computed later can overflow; glb_pack checks the
 * exact total. */
static int check_size(const struct avatar *a)
{
    const struct mesh *m = &a->mesh;
    uint64_t per_vertex = 4 * (3 + 3 + 2 + 3 + 4 + 3 * (uint64_t)m->nmorphs) + 4;
    uint64_t bytes = per_vertex * m->nverts + 12 * (uint64_t)m->ntris + 64 * (uint64_t)a->skel.n;

    return bytes < UINT32_MAX / 2 ? 0 : -EINVAL;
}

static int check_indices(const struct mesh *m)
{
    for (size_t i = 0; i < 3 * (size_t)m->ntris; i++)
        if (m->idx[i] >= m->nverts)
            return -EINVAL;
    return 0;
}

/* Every influence that carries weight names a real joint, once; weights are
 * non-negative and sum to 1 (glTF skinning rules). The tolerance only
 * catches weights that were never normalised: the validator is stricter
 * (2e-7 per weight, summed in float32), which a float division meets. */
static int check_influences(const struct avatar *a)
{
    const struct mesh *m = &a->mesh;

    for (uint32_t v = 0; v < m->nverts; v++) {
        const uint8_t *j = &m->joints[MESH_INFLUENCES * v];
        const float *w = &m->weights[MESH_INFLUENCES * v];
        float sum = 0;

        for (int k = 0; k < MESH_INFLUENCES; k++) {
            if (!(w[k] >= 0))
                return -EINVAL;
            sum += w[k];
            if (w[k] == 0)
                continue;
            if (j[k] >= a->skel.n)
                return -EINVAL;
            for (int l = 0; l < k; l++)
                if (w[l] != 0 && j[l] == j[k])
                    return -EINVAL;
        }
        if (fabsf(sum - 1) > WEIGHT_SUM_TOLERANCE)
            return -EINVAL;
    }
    return 0;
}

/* Non-finite numbers have no JSON form (min/max, translations) and glTF
 * forbids them in accessors. */
static int check_floats(const struct avatar *a)
{
    const struct mesh *m = &a->mesh;
    size_t nv = m->nverts;

    if (!all_finite(m->pos, 3 * nv) || !all_finite(m->nrm, 3 * nv) || !all_finite(m->uv, 2 * nv) ||
        !all_finite(m->color, 3 * nv) || !all_finite(m->morph_pos, 3 * nv * (size_t)m->nmorphs))
        return -EINVAL;
    for (int i = 0; i < a->skel.n; i++)
        if (!all_finite(a->skel.bones[i].offset, 3))
            return -EINVAL;
    return all_finite(a->capsule_radius, (size_t)a->skel.n) ? 0 : -EINVAL;
}

static int check_names(const struct avatar *a)
{
    if (!name_ok(a->id, AVATAR_ID_MAX) || !name_ok(a->name, AVATAR_NAME_MAX))
        return -EINVAL;
    for (int i = 0; i < a->skel.n; i++)
        if (!name_ok(a->skel.bones[i].name, SKEL_NAME_MAX))
            return -EINVAL;
    for (int i = 0; i < a->mesh.nmorphs; i++)
        if (!name_ok(a->mesh.morph_names[i], MESH_MORPH_NAME_MAX))
            return -EINVAL;
    return 0;
}

/* Whatever would make the GLB malformed or jansson refuse a value is
 * refused here, so the writer below fails only for want of memory. */
static int check_avatar(const struct avatar *a)
{
    int err = skel_validate(&a->skel);

    if (!err)
        err = check_arrays(&a->mesh);
    if (!err)
        err = check_size(a);
    if (!err)
        err = check_indices(&a->mesh);
    if (!err)
        err = check_influences(a);
    if (!err)
        err = check_floats(a);
    if (!err)
        err = check_names(a);
    return err;
}

/* Adds `value` (a new reference, or NULL when creating it failed) to
 * `parent`: under `key`, or at the end of the array `parent` when key is
 * NULL. The reference is taken either way (released on failure), so callers
 * never clean up after it; *held, when given, borrows it. Returns 0 or
 * -ENOMEM. */
static int attach(json_t *parent, const char *key, json_t *value, json_t **held)
{
    int rc = key ? json_object_set_new(parent, key, value) : json_array_append_new(parent, value);

    if (held)
        *held = value;
    return rc ? -ENOMEM : 0;
}

/* Sets obj[key] to an array of the n floats v. Returns 0 or -ENOMEM. */
static int put_floats(json_t *obj, const char *key, const float *v, int n)
{
    json_t *arr;

    if (attach(obj, key, json_array(), &arr))
        return -ENOMEM;
    for (int i = 0; i < n; i++)
        if (attach(arr, NULL, json_real(v[i]), NULL))
            return -ENOMEM;
    return 0;
}

/* Copies n bytes to the end of the BIN data, zero-padded to 4 bytes so that
 * every view starts aligned for any component type; *offset is where they
 * start. Returns 0 or -ENOMEM. */
static int bin_append(struct builder *b, const void *data, size_t n, size_t *offset)
{
    size_t need = b->len + pad4(n);

    if (need > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        uint8_t *bin;

        while (cap < need)
            cap *= 2;
        bin = realloc(b->bin, cap);
        if (!bin)
            return -ENOMEM;
        b->bin = bin;
        b->cap = cap;
    }
    memcpy(b->bin + b->len, data, n);
    memset(b->bin + b->len + n, 0, need - b->len - n);
    *offset = b->len;
    b->len = need;
    return 0;
}

static size_t component_size(int ctype)
{
    return ctype == CT_UBYTE ? 1 : 4;
}

static const char *type_name(int ncomp)
{
    switch (ncomp) {
    case 1:
        return "SCALAR";
    case 2:
        return "VEC2";
    case 3:
        return "VEC3";
    case 4:
        return "VEC4";
    default:
        return "MAT4";
    }
}

/* Appends `count` elements of `ncomp` components of type `ctype` to the BIN
 * data, with a bufferView of their own (bound to `target` unless it is
 * TARGET_NONE) and an accessor, whose index is *index. Tightly packed views
 * of one accessor each need no byteStride. Returns 0 or -ENOMEM. */
static int add_accessor(struct builder *b, const void *data, size_t count, int ctype, int ncomp,
                        int target, int *index)
{
    size_t bytes = count * (size_t)ncomp * component_size(ctype);
    size_t view = json_array_size(b->views);
    json_t *v;
    size_t offset;
    int err;

    err = bin_append(b, data, bytes, &offset);
    if (err)
        return err;
    if (attach(b->views, NULL,
               json_pack("{s:i, s:I, s:I}", "buffer", 0, "byteOffset", (json_int_t)offset,
                         "byteLength", (json_int_t)bytes),
               &v))
        return -ENOMEM;
    if (target != TARGET_NONE && attach(v, "target", json_integer(target), NULL))
        return -ENOMEM;
    *index = (int)json_array_size(b->accessors);
    return attach(b->accessors, NULL,
                  json_pack("{s:I, s:i, s:I, s:s}", "bufferView", (json_int_t)view, "componentType",
                            ctype, "count", (json_int_t)count, "type", type_name(ncomp)),
                  NULL);
}

/* Sets the accessor's min and max to the per-component bounds of `count`
 * elements of `ncomp` (at most 4) floats. Returns 0 or -ENOMEM. */
static int put_bounds(json_t *acc, const float *data, size_t count, int ncomp)
{
    float lo[4], hi[4];

    memcpy(lo, data, ncomp * sizeof(float));
    memcpy(hi, data, ncomp * sizeof(float));
    for (size_t i = 1; i < count; i++) {
        for (int c = 0; c < ncomp; c++) {
            lo[c] = fminf(lo[c], data[i * ncomp + c]);
            hi[c] = fmaxf(hi[c], data[i * ncomp + c]);
        }
    }
    if (put_floats(acc, "min", lo, ncomp) || put_floats(acc, "max", hi, ncomp))
        return -ENOMEM;
    return 0;
}

/* add_accessor for floats, with min/max when `bounds` is set (glTF requires
 * them for POSITION, morph targets included). Returns 0 or -ENOMEM. */
static int add_floats(struct builder *b, const float *data, size_t count, int ncomp, int target,
                      int bounds, int *index)
{
    int err = add_accessor(b, data, count, CT_FLOAT, ncomp, target, index);

    if (!err && bounds)
        err = put_bounds(json_array_get(b->accessors, *index), data, count, ncomp);
    return err;
}

/* A float vertex attribute named `name` in the attributes object `attrs`
 * (of a primitive or a morph target). Returns 0 or -ENOMEM. */
static int add_attribute(struct builder *b, json_t *attrs, const char *name, const float *data,
                         uint32_t nverts, int ncomp, int bounds)
{
    int index;
    int err = add_floats(b, data, nverts, ncomp, TARGET_ARRAY, bounds, &index);

    if (err)
        return err;
    return attach(attrs, name, json_integer(index), NULL);
}

/* JOINTS_0 as the avatar has it, except that slots without weight name
 * joint 0: the glTF validator warns about anything else there. Returns 0 or
 * -ENOMEM. */
static int add_joints(struct builder *b, const struct mesh *m, json_t *attrs)
{
    size_t n = MESH_INFLUENCES * (size_t)m->nverts;
    uint8_t *joints = malloc(n);
    int index, err;

    if (!joints)
        return -ENOMEM;
    for (size_t i = 0; i < n; i++)
        joints[i] = m->weights[i] == 0 ? 0 : m->joints[i];
    err = add_accessor(b, joints, m->nverts, CT_UBYTE, MESH_INFLUENCES, TARGET_ARRAY, &index);
    if (!err)
        err = attach(attrs, "JOINTS_0", json_integer(index), NULL);
    free(joints);
    return err;
}

static int add_vertex_attributes(struct builder *b, const struct mesh *m, json_t *attrs)
{
    const struct {
        const char *name;
        const float *data;
        int ncomp;
        int bounds;
    } table[] = {
        {"POSITION", m->pos, 3, 1},
        {"NORMAL", m->nrm, 3, 0},
        {"TEXCOORD_0", m->uv, 2, 0},
        {"COLOR_0", m->color, 3, 0},
        {"WEIGHTS_0", m->weights, MESH_INFLUENCES, 0},
    };

    for (size_t i = 0; i < sizeof(table) / sizeof(table[0]); i++) {
        int err = add_attribute(b, attrs, table[i].name, table[i].data, m->nverts, table[i].ncomp,
                                table[i].bounds);

        if (err)
            return err;
    }
    return add_joints(b, m, attrs);
}

/* One POSITION target per morph, default weights 0, and the names in
 * mesh.extras.targetNames (the convention three.js and Blender read).
 * Returns 0 or -ENOMEM. */
static int add_morphs(struct builder *b, const struct mesh *m, json_t *mesh, json_t *prim)
{
    json_t *targets, *weights, *extras, *names, *target;
    size_t stride = 3 * (size_t)m->nverts;

    if (attach(prim, "targets", json_array(), &targets) ||
        attach(mesh, "weights", json_array(), &weights) ||
        attach(mesh, "extras", json_object(), &extras) ||
        attach(extras, "targetNames", json_array(), &names))
        return -ENOMEM;
    for (int i = 0; i < m->nmorphs; i++) {
        const char *name = m->morph_names[i];
        int err;

        if (attach(targets, NULL, json_object(), &target) ||
            attach(weights, NULL, json_real(0), NULL) ||
            attach(names, NULL, json_stringn(name, strnlen(name, MESH_MORPH_NAME_MAX)), NULL))
            return -ENOMEM;
        err = add_attribute(b, target, "POSITION", m->morph_pos + i * stride, m->nverts, 3, 1);
        if (err)
            return err;
    }
    return 0;
}

/* White, rough, not metallic: the vertex colours carry the look. */
static int add_material(json_t *root)
{
    return attach(root, "materials",
                  json_pack("[{s:s, s:{s:[f, f, f, f], s:f, s:f}, s:b}]", "name", "avatar",
                            "pbrMetallicRoughness", "baseColorFactor", 1.0, 1.0, 1.0, 1.0,
                            "metallicFactor", 0.0, "roughnessFactor", 0.8, "doubleSided", 0),
                  NULL);
}

static int add_mesh(const struct avatar *a, struct builder *b, json_t *root)
{
    const struct mesh *m = &a->mesh;
    json_t *meshes, *mesh, *prim;
    int indices, err;

    if (attach(root, "meshes", json_array(), &meshes) ||
        attach(meshes, NULL,
               json_pack("{s:s, s:[{s:{}, s:i, s:i}]}", "name", "avatar", "primitives",
                         "attributes", "mode", MODE_TRIANGLES, "material", 0),
               &mesh))
        return -ENOMEM;
    prim = json_array_get(json_object_get(mesh, "primitives"), 0);
    err = add_vertex_attributes(b, m, json_object_get(prim, "attributes"));
    if (err)
        return err;
    err = add_accessor(b, m->idx, 3 * (size_t)m->ntris, CT_UINT, 1, TARGET_ELEMENTS, &indices);
    if (err)
        return err;
    if (attach(prim, "indices", json_integer(indices), NULL))
        return -ENOMEM;
    if (m->nmorphs > 0) {
        err = add_morphs(b, m, mesh, prim);
        if (err)
            return err;
    }
    return add_material(root);
}

/* Joints in skeleton order. The inverse bind matrices undo each bone's rest
 * global transform (a pure translation in the T-pose, but inverted as a
 * rigid transform so any rest rotation would be right too). Returns 0 or a
 * negative errno. */
static int add_skin(const struct avatar *a, struct builder *b, json_t *root)
{
    mat4 ibm[SKEL_MAX_BONES];
    json_t *skins, *skin, *joints;
    int n = a->skel.n, index, err;

    err = skel_fk(&a->skel, NULL, ibm);
    if (err)
        return err;
    for (int i = 0; i < n; i++)
        glm_inv_tr(ibm[i]);
    /* cglm matrices are column-major, as glTF wants them. */
    err = add_floats(b, &ibm[0][0][0], n, 16, TARGET_NONE, 0, &index);
    if (err)
        return err;
    if (attach(root, "skins", json_array(), &skins) ||
        attach(skins, NULL,
               json_pack("{s:i, s:i, s:[]}", "inverseBindMatrices", index, "skeleton", 0, "joints"),
               &skin))
        return -ENOMEM;
    joints = json_object_get(skin, "joints");
    for (int i = 0; i < n; i++)
        if (attach(joints, NULL, json_integer(i), NULL))
            return -ENOMEM;
    return 0;
}

/* node.children: the bones whose parent is i (parents precede children, so
 * they all come after i). Omitted for a leaf. Returns 0 or -ENOMEM. */
static int put_children(json_t *node, const struct skel *s, int i)
{
    json_t *children = NULL;

    for (int j = i + 1; j < s->n; j++) {
        if (s->bones[j].parent != i)
            continue;
        if (!children && attach(node, "children", json_array(), &children))
            return -ENOMEM;
        if (attach(children, NULL, json_integer(j), NULL))
            return -ENOMEM;
    }
    return 0;
}

static int add_bone_node(const struct avatar *a, int i, json_t *nodes)
{
    const struct skel_bone *bone = &a->skel.bones[i];
    float radius = a->capsule_radius[i];
    json_t *node;

    if (attach(nodes, NULL, json_object(), &node) ||
        attach(node, "name", json_stringn(bone->name, strnlen(bone->name, SKEL_NAME_MAX)), NULL))
        return -ENOMEM;
    if (!glm_vec3_eq((float *)bone->offset, 0.0f) && put_floats(node, "translation", bone->offset, 3))
        return -ENOMEM;
    if (put_children(node, &a->skel, i))
        return -ENOMEM;
    if (radius > 0 && attach(node, "extras", json_pack("{s:f}", "capsuleRadius", (double)radius), NULL))
        return -ENOMEM;
    return 0;
}

/* Bones first, in skeleton order, then the mesh node. The mesh node is a
 * root without a transform: glTF ignores a skinned node's own transform. */
static int add_nodes(const struct avatar *a, json_t *root)
{
    json_t *nodes;
    int n = a->skel.n;

    if (attach(root, "scene", json_integer(0), NULL) ||
        attach(root, "scenes", json_pack("[{s:[i, i]}]", "nodes", 0, n), NULL) ||
        attach(root, "nodes", json_array(), &nodes))
        return -ENOMEM;
    for (int i = 0; i < n; i++) {
        int err = add_bone_node(a, i, nodes);

        if (err)
            return err;
    }
    return attach(nodes, NULL, json_pack("{s:s, s:i, s:i}", "name", "avatar", "mesh", 0, "skin", 0),
                  NULL);
}

static int add_asset(const struct avatar *a, json_t *root)
{
    return attach(root, "asset",
                  json_pack("{s:s, s:s, s:{s:s%, s:s%}}", "version", "2.0", "generator", "zhest",
                            "extras", "id", a->id, strnlen(a->id, AVATAR_ID_MAX), "name", a->name,
                            strnlen(a->name, AVATAR_NAME_MAX)),
                  NULL);
}

/* VRM 1.0 applications read the humanoid from VRMC_vrm; a skeleton without
 * VRM's required bones stays plain glTF. Returns 0 or -ENOMEM. */
static int add_vrm(const struct avatar *a, json_t *root)
{
    json_t *vrm;
    int err = vrm_extension(a, a->skel.n, &vrm);

    if (err == -ENOENT)
        return 0;
    if (err)
        return err;
    if (attach(root, "extensions", json_pack("{s:o}", "VRMC_vrm", vrm), NULL) ||
        attach(root, "extensionsUsed", json_pack("[s]", "VRMC_vrm"), NULL))
        return -ENOMEM;
    return 0;
}

/* The glTF document of a checked avatar, filling b with its binary data. On
 * success *out is a new reference owned by the caller. Returns 0 or a
 * negative errno. */
static int build_json(const struct avatar *a, struct builder *b, json_t **out)
{
    json_t *root = json_object();
    int err = root ? 0 : -ENOMEM;

    if (!err)
        err = add_asset(a, root);
    if (!err)
        err = add_nodes(a, root);
    if (!err)
        err = add_mesh(a, b, root);
    if (!err)
        err = add_skin(a, b, root);
    if (!err)
        err = add_vrm(a, root);
    if (!err && (attach(root, "accessors", json_incref(b->accessors), NULL) ||
                 attach(root, "bufferViews", json_incref(b->views), NULL) ||
                 attach(root, "buffers", json_pack("[{s:I}]", "byteLength", (json_int_t)b->len),
                        NULL)))
        err = -ENOMEM;
    if (err) {
        json_decref(root);
        return err;
    }
    *out = root;
    return 0;
}

static void put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

/* Writes a chunk header and n bytes of data padded with `fill` to `padded`
 * bytes; returns the end of the chunk. */
static uint8_t *put_chunk(uint8_t *p, uint32_t type, const void *data, size_t n, size_t padded,
                          uint8_t fill)
{
    put_u32(p, (uint32_t)padded);
    put_u32(p + 4, type);
    memcpy(p + GLB_CHUNK_HEADER, data, n);
    memset(p + GLB_CHUNK_HEADER + n, fill, padded - n);
    return p + GLB_CHUNK_HEADER + padded;
}

int glb_pack(const char *json, const uint8_t *bin, size_t binlen, uint8_t **out, size_t *len)
{
    size_t jlen = strlen(json);
    size_t total = GLB_HEADER + GLB_CHUNK_HEADER + pad4(jlen) + GLB_CHUNK_HEADER + pad4(binlen);
    uint8_t *glb, *p;

    if (total > UINT32_MAX)
        return -EINVAL;
    glb = malloc(total);
    if (!glb)
        return -ENOMEM;
    put_u32(glb, GLB_MAGIC);
    put_u32(glb + 4, GLB_VERSION);
    put_u32(glb + 8, (uint32_t)total);
    p = put_chunk(glb + GLB_HEADER, CHUNK_JSON, json, jlen, pad4(jlen), ' ');
    put_chunk(p, CHUNK_BIN, bin, binlen, pad4(binlen), 0);
    *out = glb;
    *len = total;
    return 0;
}

int glb_write(const struct avatar *a, uint8_t **out, size_t *len)
{
    struct builder b = {0};
    json_t *root = NULL;
    char *json = NULL;
    int err;

    if (!a || !out || !len)
        return -EINVAL;
    err = check_avatar(a);
    if (err)
        return err;
    b.views = json_array();
    b.accessors = json_array();
    err = b.views && b.accessors ? 0 : -ENOMEM;
    if (err)
        goto cleanup;
    err = build_json(a, &b, &root);
    if (err)
        goto cleanup;
    json = json_dumps(root, JSON_FLAGS);
    err = json ? glb_pack(json, b.bin, b.len, out, len) : -ENOMEM;
cleanup:
    free(json);
    json_decref(root);
    json_decref(b.views);
    json_decref(b.accessors);
    free(b.bin);
    return err;
}
