#include "formats/glb.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "formats/meshopt.h"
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

enum component {
    CT_BYTE = 5120,
    CT_UBYTE = 5121,
    CT_USHORT = 5123,
    CT_UINT = 5125,
    CT_FLOAT = 5126
};
enum view_target { TARGET_NONE = 0, TARGET_ARRAY = 34962, TARGET_ELEMENTS = 34963 };
enum { MODE_TRIANGLES = 4 };

/* Mantissa bits of the exponential filter: positions to about 0.1 mm (2 m
 * tall avatars, one exponent per vertex), morph offsets (a few mm) far
 * finer; octahedral normals to about a degree. */
#define POSITION_BITS 15
#define MORPH_BITS 10
#define NORMAL_BITS 8

/* The BIN chunk being filled and the bufferViews and accessors that
 * describe it, one view per accessor. When `meshopt` is set, vertex and
 * index data go into the BIN chunk compressed, and their views describe
 * the decoded bytes in the fallback buffer (buffer 1, `fallback` bytes long,
 * never sent), as EXT_meshopt_compression lays it out. */
struct builder {
    json_t *views;
    json_t *accessors;
    uint8_t *bin;
    size_t len;
    size_t cap;
    int meshopt;
    size_t fallback;
    uint32_t nverts;
    uint32_t *enc;   /* scratch of the compressed form: 3 words a vertex, */
    float *dec;      /* 3 floats a vertex, */
    uint8_t *joints; /* 4 bytes a vertex */
};

/* The elements of one accessor as its view stores them: `stride` bytes
 * apart (the element size in the plain form), decoded through `filter`.
 * Indices are uint32 in memory whatever the stride they are sent in. */
struct elems {
    const void *data;
    size_t count;
    int ctype;
    int ncomp;
    int normalized;
    size_t stride;
    int target;
    enum mopt_filter filter;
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

    for (int i = 0; i < m->nimages && m->images; i++)
        bytes += m->images[i].len;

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
    if (!err)
        err = mesh_check_parts(&a->mesh);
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
    return ctype == CT_UBYTE || ctype == CT_BYTE ? 1 : ctype == CT_USHORT ? 2 : 4;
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

/* The bufferView of e's bytes, plain: appended to the BIN data as they
 * are. Returns 0 or -ENOMEM. */
static int add_plain_view(struct builder *b, const struct elems *e, json_t **view)
{
    size_t bytes = e->count * e->stride;
    size_t offset;
    int err = bin_append(b, e->data, bytes, &offset);

    if (err)
        return err;
    return attach(b->views, NULL,
                  json_pack("{s:i, s:I, s:I}", "buffer", 0, "byteOffset", (json_int_t)offset,
                            "byteLength", (json_int_t)bytes),
                  view);
}

/* The bufferView of e's bytes, compressed: the codec's output appended to
 * the BIN data, the view itself in the fallback buffer. Vertex data say
 * their stride (elements may be padded to 4 bytes). Returns 0, -EINVAL or
 * -ENOMEM. */
static int add_meshopt_view(struct builder *b, const struct elems *e, json_t **view)
{
    size_t bytes = e->count * e->stride, offset, n;
    int indices = e->target == TARGET_ELEMENTS;
    const char *filter = mopt_filter_name(e->filter);
    uint8_t *packed = NULL;
    json_t *ext;
    int err;

    err = indices ? mopt_triangles(e->data, e->count, b->nverts, &packed, &n)
                  : mopt_attributes(e->data, e->count, e->stride, &packed, &n);
    if (!err)
        err = bin_append(b, packed, n, &offset);
    free(packed);
    if (err)
        return err;
    if (attach(b->views, NULL,
               json_pack("{s:i, s:I, s:I}", "buffer", 1, "byteOffset", (json_int_t)b->fallback,
                         "byteLength", (json_int_t)bytes),
               view) ||
        (e->target == TARGET_ARRAY &&
         attach(*view, "byteStride", json_integer((json_int_t)e->stride), NULL)) ||
        attach(*view, "extensions", json_object(), &ext) ||
        attach(ext, "EXT_meshopt_compression",
               json_pack("{s:i, s:I, s:I, s:I, s:I, s:s}", "buffer", 0, "byteOffset",
                         (json_int_t)offset, "byteLength", (json_int_t)n, "byteStride",
                         (json_int_t)e->stride, "count", (json_int_t)e->count, "mode",
                         indices ? "TRIANGLES" : "ATTRIBUTES"),
               &ext) ||
        (filter && attach(ext, "filter", json_string(filter), NULL)))
        return -ENOMEM;
    b->fallback += pad4(bytes);
    return 0;
}

/* Appends e to the BIN data, with a bufferView of its own (bound to its
 * target unless that is TARGET_NONE) and an accessor, whose index is
 * *index. Views of one accessor each need no byteStride unless their
 * elements are padded. Matrices stay plain in either form. Returns 0,
 * -EINVAL or -ENOMEM. */
static int add_elems(struct builder *b, const struct elems *e, int *index)
{
    size_t view = json_array_size(b->views);
    json_t *v, *acc;
    int err = b->meshopt && e->target != TARGET_NONE ? add_meshopt_view(b, e, &v)
                                                      : add_plain_view(b, e, &v);

    if (err)
        return err;
    if (e->target != TARGET_NONE && attach(v, "target", json_integer(e->target), NULL))
        return -ENOMEM;
    *index = (int)json_array_size(b->accessors);
    if (attach(b->accessors, NULL,
               json_pack("{s:I, s:i, s:I, s:s}", "bufferView", (json_int_t)view, "componentType",
                         e->ctype, "count", (json_int_t)e->count, "type", type_name(e->ncomp)),
               &acc))
        return -ENOMEM;
    return e->normalized ? attach(acc, "normalized", json_true(), NULL) : 0;
}

/* add_elems for tightly packed, unfiltered elements of `ncomp` components
 * of type `ctype`. Returns 0, -EINVAL or -ENOMEM. */
static int add_accessor(struct builder *b, const void *data, size_t count, int ctype, int ncomp,
                        int target, int *index)
{
    struct elems e = {data, count, ctype, ncomp, 0, (size_t)ncomp * component_size(ctype), target,
                      MOPT_FILTER_NONE};

    return add_elems(b, &e, index);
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

/* e as the vertex attribute `name` of `attrs` (of a primitive or a morph
 * target). Returns 0, -EINVAL or -ENOMEM. */
static int add_named(struct builder *b, json_t *attrs, const char *name, const struct elems *e)
{
    int index;
    int err = add_elems(b, e, &index);

    if (err)
        return err;
    return attach(attrs, name, json_integer(index), NULL);
}

/* A float vertex attribute of `ncomp` (at most 3) components, with min/max
 * when `bounds` is set. The compressed form sends it through the
 * exponential filter with `bits` of mantissa, and its bounds are those of
 * the values as decoded. Returns 0, -EINVAL or -ENOMEM. */
static int add_attribute(struct builder *b, json_t *attrs, const char *name, const float *data,
                         int ncomp, int bounds, int bits)
{
    struct elems e = {data,         b->nverts,    CT_FLOAT, ncomp, 0, (size_t)ncomp * sizeof(float),
                      TARGET_ARRAY, MOPT_FILTER_NONE};
    const float *exact = data;
    int err;

    if (b->meshopt) {
        mopt_exp(data, b->nverts, ncomp, bits, b->enc, b->dec);
        e.data = b->enc;
        e.filter = MOPT_FILTER_EXPONENTIAL;
        exact = b->dec;
    }
    err = add_named(b, attrs, name, &e);
    if (!err && bounds)
        err = put_bounds(json_array_get(b->accessors, json_array_size(b->accessors) - 1), exact,
                         b->nverts, ncomp);
    return err;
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

/* The plain form's attributes after POSITION: floats as the avatar has
 * them. */
static int add_float_attributes(struct builder *b, const struct mesh *m, json_t *attrs)
{
    const struct {
        const char *name;
        const float *data;
        int ncomp;
    } table[] = {
        {"NORMAL", m->nrm, 3},
        {"TEXCOORD_0", m->uv, 2},
        {"COLOR_0", m->color, 3},
        {"WEIGHTS_0", m->weights, MESH_INFLUENCES},
    };

    for (size_t i = 0; i < sizeof(table) / sizeof(table[0]); i++) {
        int index;
        int err = add_floats(b, table[i].data, m->nverts, table[i].ncomp, TARGET_ARRAY, 0, &index);

        if (!err)
            err = attach(attrs, table[i].name, json_integer(index), NULL);
        if (err)
            return err;
    }
    return add_joints(b, m, attrs);
}

static int all_unit(const float *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!(v[i] >= 0 && v[i] <= 1))
            return 0;
    return 1;
}

/* The compressed form's attributes after POSITION, as normalised integers
 * (each vertex padded to 4 bytes): octahedral normals, 16-bit texture
 * coordinates (filtered floats when they leave [0, 1]), 8-bit colours,
 * 16-bit weights that sum to exactly 1 and their joints. */
static int add_quantized_attributes(struct builder *b, const struct mesh *m, json_t *attrs)
{
    size_t nv = m->nverts;
    struct elems normal = {b->enc, nv, CT_BYTE, 3, 1, 4, TARGET_ARRAY, MOPT_FILTER_OCTAHEDRAL};
    struct elems uv = {b->enc, nv, CT_USHORT, 2, 1, 4, TARGET_ARRAY, MOPT_FILTER_NONE};
    struct elems color = {b->enc, nv, CT_UBYTE, 3, 1, 4, TARGET_ARRAY, MOPT_FILTER_NONE};
    struct elems weights = {b->enc, nv, CT_USHORT, 4, 1, 8, TARGET_ARRAY, MOPT_FILTER_NONE};
    struct elems joints = {b->joints, nv, CT_UBYTE, 4, 0, 4, TARGET_ARRAY, MOPT_FILTER_NONE};
    int err;

    mopt_oct8(m->nrm, nv, NORMAL_BITS, (int8_t *)b->enc);
    err = add_named(b, attrs, "NORMAL", &normal);
    if (err)
        return err;
    if (all_unit(m->uv, 2 * nv)) {
        mopt_unorm16(m->uv, 2 * nv, (uint16_t *)b->enc);
        err = add_named(b, attrs, "TEXCOORD_0", &uv);
    } else {
        err = add_attribute(b, attrs, "TEXCOORD_0", m->uv, 2, 0, POSITION_BITS);
    }
    if (err)
        return err;
    mopt_rgb8(m->color, nv, (uint8_t *)b->enc);
    err = add_named(b, attrs, "COLOR_0", &color);
    if (err)
        return err;
    mopt_weights16(m->weights, m->joints, nv, (uint16_t *)b->enc, b->joints);
    err = add_named(b, attrs, "WEIGHTS_0", &weights);
    return err ? err : add_named(b, attrs, "JOINTS_0", &joints);
}

static int add_vertex_attributes(struct builder *b, const struct mesh *m, json_t *attrs)
{
    int err = add_attribute(b, attrs, "POSITION", m->pos, 3, 1, POSITION_BITS);

    if (err)
        return err;
    return b->meshopt ? add_quantized_attributes(b, m, attrs) : add_float_attributes(b, m, attrs);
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
        err = add_attribute(b, target, "POSITION", m->morph_pos + i * stride, 3, 1, MORPH_BITS);
        if (err)
            return err;
    }
    return 0;
}

/* White, rough, not metallic: the vertex colours carry the look. Material
 * 1 + i is the same with image i as its base colour (the vertex colours
 * hold the file's baseColorFactor, by which glTF multiplies the image),
 * the image's bytes a bufferView of their own, as they were read. Returns
 * 0 or -ENOMEM. */
static int add_materials(const struct mesh *m, struct builder *b, json_t *root)
{
    json_t *mats, *images = NULL, *textures = NULL;

    if (attach(root, "materials", json_array(), &mats))
        return -ENOMEM;
    if (m->nimages > 0 && (attach(root, "images", json_array(), &images) ||
                           attach(root, "textures", json_array(), &textures)))
        return -ENOMEM;
    for (int i = -1; i < m->nimages; i++) {
        json_t *mat, *pbr;
        size_t offset;

        if (attach(mats, NULL,
                   json_pack("{s:s, s:{s:[f, f, f, f], s:f, s:f}, s:b}", "name", "avatar",
                             "pbrMetallicRoughness", "baseColorFactor", 1.0, 1.0, 1.0, 1.0,
                             "metallicFactor", 0.0, "roughnessFactor", 0.8, "doubleSided", 0),
                   &mat))
            return -ENOMEM;
        if (i < 0)
            continue;
        pbr = json_object_get(mat, "pbrMetallicRoughness");
        if (bin_append(b, m->images[i].data, m->images[i].len, &offset) ||
            attach(b->views, NULL,
                   json_pack("{s:i, s:I, s:I}", "buffer", 0, "byteOffset", (json_int_t)offset,
                             "byteLength", (json_int_t)m->images[i].len),
                   NULL) ||
            attach(images, NULL,
                   json_pack("{s:I, s:s}", "bufferView", (json_int_t)json_array_size(b->views) - 1,
                             "mimeType", m->images[i].mime),
                   NULL) ||
            attach(textures, NULL, json_pack("{s:i}", "source", i), NULL) ||
            attach(pbr, "baseColorTexture", json_pack("{s:i}", "index", i), NULL))
            return -ENOMEM;
    }
    return 0;
}

/* The indices of triangles first..first+ntris-1 as prim's. Returns 0,
 * -EINVAL or -ENOMEM. */
static int add_indices(struct builder *b, const struct mesh *m, uint32_t first, uint32_t ntris,
                       json_t *prim)
{
    /* 16-bit indices suffice for most meshes; the decoder widens nothing. */
    int narrow = b->meshopt && m->nverts <= UINT16_MAX + 1u;
    struct elems e = {m->idx + 3 * (size_t)first, 3 * (size_t)ntris, narrow ? CT_USHORT : CT_UINT, 1, 0,
                      narrow ? 2u : 4u, TARGET_ELEMENTS, MOPT_FILTER_NONE};
    int index, err = add_elems(b, &e, &index);

    if (err)
        return err;
    return attach(prim, "indices", json_integer(index), NULL);
}

/* One primitive more for each part after the first: the same attributes
 * and targets, the part's triangles and material (1 + its image, or 0).
 * Returns 0, -EINVAL or -ENOMEM. */
static int add_parts(struct builder *b, const struct mesh *m, json_t *prims)
{
    json_t *first = json_array_get(prims, 0);

    for (int i = 0; i < m->nparts; i++) {
        json_t *prim = first;
        int err;

        if (i > 0 && attach(prims, NULL, json_deep_copy(first), &prim))
            return -ENOMEM;
        if (i > 0 && (err = add_indices(b, m, m->parts[i].first_tri, m->parts[i].ntris, prim)))
            return err;
        if (attach(prim, "material", json_integer(m->parts[i].image + 1), NULL))
            return -ENOMEM;
    }
    return 0;
}

static int add_mesh(const struct avatar *a, struct builder *b, json_t *root)
{
    const struct mesh *m = &a->mesh;
    json_t *meshes, *mesh, *prim;
    int err;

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
    err = add_indices(b, m, 0, m->nparts > 0 ? m->parts[0].ntris : m->ntris, prim);
    if (err)
        return err;
    if (m->nmorphs > 0) {
        err = add_morphs(b, m, mesh, prim);
        if (err)
            return err;
    }
    err = add_parts(b, m, json_object_get(mesh, "primitives"));
    return err ? err : add_materials(m, b, root);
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

/* The compressed form needs both extensions to be read at all, and its
 * views' fallback buffer, which holds nothing and is never sent. Returns 0
 * or -ENOMEM. */
static int add_meshopt_use(const struct builder *b, json_t *root, json_t *buffers)
{
    json_t *used = json_object_get(root, "extensionsUsed");

    if (!used && attach(root, "extensionsUsed", json_array(), &used))
        return -ENOMEM;
    if (json_array_append_new(used, json_string("EXT_meshopt_compression")) ||
        json_array_append_new(used, json_string("KHR_mesh_quantization")) ||
        attach(root, "extensionsRequired",
               json_pack("[s, s]", "EXT_meshopt_compression", "KHR_mesh_quantization"), NULL) ||
        attach(buffers, NULL,
               json_pack("{s:I, s:{s:{s:b}}}", "byteLength", (json_int_t)b->fallback, "extensions",
                         "EXT_meshopt_compression", "fallback", 1),
               NULL))
        return -ENOMEM;
    return 0;
}

/* The glTF document of a checked avatar, filling b with its binary data. On
 * success *out is a new reference owned by the caller. Returns 0 or a
 * negative errno. */
static int build_json(const struct avatar *a, struct builder *b, json_t **out)
{
    json_t *root = json_object(), *buffers = NULL;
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
                        &buffers)))
        err = -ENOMEM;
    if (!err && b->meshopt)
        err = add_meshopt_use(b, root, buffers);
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

/* glb_write and glb_write_meshopt. */
static int write_form(const struct avatar *a, int meshopt, uint8_t **out, size_t *len)
{
    struct builder b = {.meshopt = meshopt};
    json_t *root = NULL;
    char *json = NULL;
    int err;

    if (!a || !out || !len)
        return -EINVAL;
    err = check_avatar(a);
    if (err)
        return err;
    b.nverts = a->mesh.nverts;
    b.views = json_array();
    b.accessors = json_array();
    err = b.views && b.accessors ? 0 : -ENOMEM;
    if (!err && meshopt) {
        b.enc = malloc(3 * sizeof(uint32_t) * b.nverts);
        b.dec = malloc(3 * sizeof(float) * b.nverts);
        b.joints = malloc(MESH_INFLUENCES * (size_t)b.nverts);
        err = b.enc && b.dec && b.joints ? 0 : -ENOMEM;
    }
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
    free(b.enc);
    free(b.dec);
    free(b.joints);
    return err;
}

int glb_write(const struct avatar *a, uint8_t **out, size_t *len)
{
    return write_form(a, 0, out, len);
}

int glb_write_meshopt(const struct avatar *a, uint8_t **out, size_t *len)
{
    return write_form(a, 1, out, len);
}
