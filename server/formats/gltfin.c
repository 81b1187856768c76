#include "formats/gltfin.h"

#include "formats/figure.h"
#include "formats/gltfimg.h"
#include "formats/moptdec.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

/* Components are read from the BIN chunk as little-endian. */
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "gltfin.c reads little-endian glTF data as host order"
#endif

#define GLB_MAGIC 0x46546C67u  /* "glTF" */
#define CHUNK_JSON 0x4E4F534Au /* "JSON" */
#define CHUNK_BIN 0x004E4942u  /* "BIN\0" */
#define MODE_TRIANGLES 4

/* The file being read: its JSON, its BIN chunk, its nodes' parents and
 * rest world matrices, and which of our bones each node is. */
struct doc {
    json_t *root;
    const uint8_t *bin;
    size_t binlen;
    int nnodes;
    int *parent;       /* nnodes */
    mat4 *world;       /* nnodes */
    int *bone_of_node; /* nnodes: our bone, -1 for none */
    int *image_of;     /* the file's images: ours, -1 for not read yet */
    size_t image_bytes;
    uint8_t **decoded;    /* per bufferView: its EXT_meshopt_compression bytes decoded, or NULL */
    size_t *decoded_len;
    size_t ndecoded;      /* the length of both */
    size_t decoded_bytes; /* all of them */
    struct gltf_fault *fault;
};

/* An accessor's contents as floats: count elements of ncomp. */
struct floats {
    float *v;
    size_t count;
    int ncomp;
};

static int fail(struct doc *d, int rc, const char *field, const char *fmt, ...)
{
    va_list ap;

    snprintf(d->fault->field, sizeof(d->fault->field), "%s", field);
    va_start(ap, fmt);
    vsnprintf(d->fault->message, sizeof(d->fault->message), fmt, ap);
    va_end(ap);
    return rc;
}

static uint32_t le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* A non-negative integer member no larger than max, or def when absent.
 * Returns 0 or -EINVAL. */
static int get_size(const json_t *obj, const char *key, size_t def, size_t max, size_t *out)
{
    const json_t *v = json_object_get(obj, key);
    json_int_t i;

    if (!v) {
        *out = def;
        return 0;
    }
    if (!json_is_integer(v) || (i = json_integer_value(v)) < 0 || (unsigned long long)i > max)
        return -EINVAL;
    *out = (size_t)i;
    return 0;
}

/* --- the container -------------------------------------------------------- */

static int parse_glb(struct doc *d, const uint8_t *data, size_t len)
{
    uint32_t total, jlen;
    json_error_t jerr;

    if (len > GLTFIN_MAX_BYTES)
        return fail(d, -EFBIG, "body", "the file is larger than %u MiB", GLTFIN_MAX_BYTES >> 20);
    if (len < 20 || le32(data) != GLB_MAGIC)
        return fail(d, -EINVAL, "body", "not a glTF binary (GLB): no glTF header");
    total = le32(data + 8);
    if (le32(data + 4) != 2)
        return fail(d, -EINVAL, "body", "glTF binary version %u; only version 2 is read", le32(data + 4));
    if (total < 20 || total > len)
        return fail(d, -EINVAL, "body", "the GLB header's length %u does not fit the %zu bytes sent", total, len);
    jlen = le32(data + 12);
    if (le32(data + 16) != CHUNK_JSON || jlen > total - 20)
        return fail(d, -EINVAL, "body", "the GLB's first chunk is not JSON within the file");
    if (jlen > GLTFIN_MAX_JSON)
        return fail(d, -EFBIG, "body", "the glTF JSON is larger than %u MiB", GLTFIN_MAX_JSON >> 20);
    d->root = json_loadb((const char *)data + 20, jlen, JSON_REJECT_DUPLICATES, &jerr);
    if (!d->root || !json_is_object(d->root))
        return fail(d, -EINVAL, "body", "the glTF JSON does not parse: %s", d->root ? "not an object" : jerr.text);
    /* The BIN chunk, when there is one, follows the JSON (4-byte aligned). */
    size_t at = 20 + (size_t)jlen;
    if (at + 8 <= total && le32(data + at + 4) == CHUNK_BIN) {
        uint32_t blen = le32(data + at);

        if (blen > total - at - 8)
            return fail(d, -EINVAL, "body", "the GLB's BIN chunk runs past the end of the file");
        d->bin = data + at + 8;
        d->binlen = blen;
    }
    return 0;
}

/* Refuses a file whose geometry is compressed in a way not read (Draco,
 * KHR_meshopt_compression's later codec); EXT_meshopt_compression views
 * are decoded (view_bytes). Other required extensions change how a figure
 * looks, not where its skin is, and are passed over. */
static int check_required(struct doc *d)
{
    static const char *const compressed[] = {"KHR_draco_mesh_compression", "KHR_meshopt_compression"};
    size_t i;
    json_t *e;

    json_array_foreach(json_object_get(d->root, "extensionsRequired"), i, e) {
        for (size_t k = 0; k < sizeof(compressed) / sizeof(compressed[0]); k++) {
            if (json_is_string(e) && strcmp(json_string_value(e), compressed[k]) == 0) {
                char field[48];

                snprintf(field, sizeof(field), "extensionsRequired[%zu]", i);
                return fail(d, -EINVAL, field, "%s: this compression is not read; send the plain GLB or "
                            "EXT_meshopt_compression", compressed[k]);
            }
        }
    }
    return 0;
}

/* --- accessors ------------------------------------------------------------ */

static int type_comps(const char *type)
{
    static const struct {
        const char *name;
        int n;
    } types[] = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}, {"MAT4", 16}};

    for (size_t i = 0; type && i < sizeof(types) / sizeof(types[0]); i++)
        if (strcmp(type, types[i].name) == 0)
            return types[i].n;
    return 0;
}

static size_t comp_size(int ct)
{
    switch (ct) {
    case 5120:
    case 5121:
        return 1;
    case 5122:
    case 5123:
        return 2;
    case 5125:
    case 5126:
        return 4;
    default:
        return 0;
    }
}

/* One component at p, normalised to 0..1 (or -1..1) when asked. */
static float read_comp(const uint8_t *p, int ct, int normalized)
{
    int8_t i8;
    int16_t i16;
    uint16_t u16;
    uint32_t u32;
    float f;

    switch (ct) {
    case 5120:
        memcpy(&i8, p, 1);
        return normalized ? fmaxf((float)i8 / 127.0f, -1.0f) : (float)i8;
    case 5121:
        return normalized ? (float)p[0] / 255.0f : (float)p[0];
    case 5122:
        memcpy(&i16, p, 2);
        return normalized ? fmaxf((float)i16 / 32767.0f, -1.0f) : (float)i16;
    case 5123:
        memcpy(&u16, p, 2);
        return normalized ? (float)u16 / 65535.0f : (float)u16;
    case 5125:
        memcpy(&u32, p, 4);
        return (float)u32;
    default:
        memcpy(&f, p, 4);
        return f;
    }
}

/* The decoded bytes of bufferView `view`, compressed as `ext` says:
 * decoded once, kept until the file is read, within GLTFIN_MAX_DECODED in
 * all. */
static int decoded_view(struct doc *d, size_t view, const json_t *ext, const uint8_t **out, size_t *len)
{
    const char *why = "";
    char field[96];
    int rc;

    snprintf(field, sizeof(field), "bufferViews[%zu].extensions.EXT_meshopt_compression", view);
    if (!d->decoded) {
        d->ndecoded = json_array_size(json_object_get(d->root, "bufferViews"));
        d->decoded = calloc(d->ndecoded ? d->ndecoded : 1, sizeof(*d->decoded));
        d->decoded_len = calloc(d->ndecoded ? d->ndecoded : 1, sizeof(*d->decoded_len));
        if (!d->decoded || !d->decoded_len)
            return -ENOMEM;
    }
    if (!d->decoded[view]) {
        rc = moptdec_view(ext, d->bin, d->binlen, &d->decoded[view], &d->decoded_len[view], &why);
        if (rc == -EINVAL || rc == -EFBIG)
            return fail(d, rc, field, "%s", why);
        if (rc < 0)
            return rc;
        d->decoded_bytes += d->decoded_len[view];
        if (d->decoded_bytes > GLTFIN_MAX_DECODED)
            return fail(d, -EFBIG, field, "the compressed views decode to more than %u MiB", GLTFIN_MAX_DECODED >> 20);
    }
    *out = d->decoded[view];
    *len = d->decoded_len[view];
    return 0;
}

/* The bytes of bufferView `view` with its stride (0: packed). */
static int view_bytes(struct doc *d, size_t view, const char *field, const uint8_t **out, size_t *len,
                      size_t *stride)
{
    const json_t *v = json_array_get(json_object_get(d->root, "bufferViews"), view);
    const json_t *ext = json_object_get(json_object_get(v, "extensions"), "EXT_meshopt_compression");
    size_t buffer, off, n;

    if (!json_is_object(v))
        return fail(d, -EINVAL, field, "names bufferView %zu, which the file does not have", view);
    if (ext) {
        if (get_size(v, "byteStride", 0, 252, stride) < 0)
            return fail(d, -EINVAL, field, "bufferView %zu has a bad byteStride", view);
        return decoded_view(d, view, ext, out, len);
    }
    if (get_size(v, "buffer", 0, 0, &buffer) < 0 || !d->bin)
        return fail(d, -EINVAL, field, "bufferView %zu is not in the GLB's own BIN chunk", view);
    if (get_size(v, "byteOffset", 0, d->binlen, &off) < 0 || get_size(v, "byteLength", 0, d->binlen, &n) < 0 ||
        n > d->binlen - off)
        return fail(d, -EINVAL, field, "bufferView %zu lies outside the BIN chunk", view);
    if (get_size(v, "byteStride", 0, 252, stride) < 0)
        return fail(d, -EINVAL, field, "bufferView %zu has a bad byteStride", view);
    *out = d->bin + off;
    *len = n;
    return 0;
}

/* Reads `count` elements of ncomp components of type ct (each `stride`
 * bytes apart from view byte `off`) into out, after checking they lie in
 * the view. */
static int read_elems(struct doc *d, size_t view, size_t off, size_t count, int ncomp, int ct,
                      int normalized, const char *field, float *out)
{
    const uint8_t *bytes = NULL;
    size_t len = 0, stride = 0, esize = comp_size(ct) * (size_t)ncomp;
    int rc = view_bytes(d, view, field, &bytes, &len, &stride);

    if (rc < 0)
        return rc;
    if (stride == 0)
        stride = esize;
    if (stride < esize)
        return fail(d, -EINVAL, field, "its bufferView's byteStride is shorter than an element");
    if (count > 0 && (off > len || esize > len - off || (count - 1) > (len - off - esize) / stride))
        return fail(d, -EINVAL, field, "its %zu elements run past the end of bufferView %zu", count, view);
    for (size_t i = 0; i < count; i++)
        for (int c = 0; c < ncomp; c++)
            out[i * (size_t)ncomp + (size_t)c] =
                read_comp(bytes + off + i * stride + (size_t)c * comp_size(ct), ct, normalized);
    return 0;
}

/* Applies an accessor's sparse substitutions to a->v. */
static int read_sparse(struct doc *d, const json_t *sp, struct floats *a, int ct, int normalized,
                       const char *field)
{
    const json_t *ix = json_object_get(sp, "indices"), *vals = json_object_get(sp, "values");
    size_t n, iview, ioff, vview, voff, ict;
    float *idx = NULL, *val = NULL;
    int rc;

    if (get_size(sp, "count", 0, a->count, &n) < 0 || n == 0 || get_size(ix, "bufferView", SIZE_MAX, SIZE_MAX, &iview) < 0 ||
        iview == SIZE_MAX || get_size(ix, "byteOffset", 0, SIZE_MAX, &ioff) < 0 ||
        get_size(ix, "componentType", 0, 5125, &ict) < 0 || (ict != 5121 && ict != 5123 && ict != 5125) ||
        get_size(vals, "bufferView", SIZE_MAX, SIZE_MAX, &vview) < 0 || vview == SIZE_MAX ||
        get_size(vals, "byteOffset", 0, SIZE_MAX, &voff) < 0)
        return fail(d, -EINVAL, field, "its sparse part is malformed");
    idx = malloc(sizeof(float) * n);
    val = malloc(sizeof(float) * n * (size_t)a->ncomp);
    rc = idx && val ? 0 : -ENOMEM;
    if (rc == 0)
        rc = read_elems(d, iview, ioff, n, 1, (int)ict, 0, field, idx);
    if (rc == 0)
        rc = read_elems(d, vview, voff, n, a->ncomp, ct, normalized, field, val);
    for (size_t i = 0; rc == 0 && i < n; i++) {
        size_t at = (size_t)idx[i];

        if (at >= a->count) {
            rc = fail(d, -EINVAL, field, "a sparse index %zu is past its %zu elements", at, a->count);
            break;
        }
        memcpy(&a->v[at * (size_t)a->ncomp], &val[i * (size_t)a->ncomp], sizeof(float) * (size_t)a->ncomp);
    }
    free(idx);
    free(val);
    return rc;
}

/* Reads accessor `index` (from JSON value jindex; named `field` in faults)
 * as floats, of `want` components per element (0: any). At most max
 * elements. On success a->v is malloc'd, owned by the caller. */
static int accessor(struct doc *d, const json_t *jindex, int want, size_t max, const char *field,
                    struct floats *a)
{
    const json_t *acc;
    size_t ct, count, view, off;
    int normalized, rc = 0;
    char f[160];

    memset(a, 0, sizeof(*a));
    if (!json_is_integer(jindex) ||
        !(acc = json_array_get(json_object_get(d->root, "accessors"), (size_t)json_integer_value(jindex))) ||
        json_integer_value(jindex) < 0)
        return fail(d, -EINVAL, field, "names no accessor of the file");
    snprintf(f, sizeof(f), "accessors[%lld]", (long long)json_integer_value(jindex));
    a->ncomp = type_comps(json_string_value(json_object_get(acc, "type")));
    if (get_size(acc, "componentType", 0, 5126, &ct) < 0 || comp_size((int)ct) == 0 || a->ncomp == 0 ||
        (want && a->ncomp != want))
        return fail(d, -EINVAL, f, "has a type or componentType this field cannot take");
    if (get_size(acc, "count", 0, max, &count) < 0)
        return fail(d, -EFBIG, f, "has a count past the limit of %zu", max);
    normalized = json_is_true(json_object_get(acc, "normalized"));
    a->count = count;
    a->v = calloc(count ? count * (size_t)a->ncomp : 1, sizeof(float));
    if (!a->v)
        return -ENOMEM;
    if (get_size(acc, "bufferView", SIZE_MAX, SIZE_MAX, &view) < 0 ||
        get_size(acc, "byteOffset", 0, SIZE_MAX, &off) < 0)
        rc = fail(d, -EINVAL, f, "has a bad bufferView or byteOffset");
    else if (view != SIZE_MAX)
        rc = read_elems(d, view, off, count, a->ncomp, (int)ct, normalized, f, a->v);
    if (rc == 0 && json_object_get(acc, "sparse"))
        rc = read_sparse(d, json_object_get(acc, "sparse"), a, (int)ct, normalized, f);
    for (size_t i = 0; rc == 0 && i < count * (size_t)a->ncomp; i++)
        if (!isfinite(a->v[i]))
            rc = fail(d, -EINVAL, f, "holds a number that is not finite");
    if (rc < 0) {
        free(a->v);
        a->v = NULL;
    }
    return rc;
}

/* --- nodes ---------------------------------------------------------------- */

static int read_numbers(const json_t *arr, float *out, size_t n)
{
    if (!json_is_array(arr) || json_array_size(arr) != n)
        return -EINVAL;
    for (size_t i = 0; i < n; i++) {
        const json_t *v = json_array_get(arr, i);

        if (!json_is_number(v) || !isfinite(json_number_value(v)))
            return -EINVAL;
        out[i] = (float)json_number_value(v);
    }
    return 0;
}

/* A node's local matrix: its matrix, or T * R * S. */
static int node_local(const json_t *node, mat4 out)
{
    float m[16], t[3] = {0, 0, 0}, r[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
    mat4 rot;

    if (json_object_get(node, "matrix")) {
        if (read_numbers(json_object_get(node, "matrix"), m, 16) < 0)
            return -EINVAL;
        memcpy(out, m, sizeof(m)); /* column-major, as cglm */
        return 0;
    }
    if ((json_object_get(node, "translation") && read_numbers(json_object_get(node, "translation"), t, 3) < 0) ||
        (json_object_get(node, "rotation") && read_numbers(json_object_get(node, "rotation"), r, 4) < 0) ||
        (json_object_get(node, "scale") && read_numbers(json_object_get(node, "scale"), s, 3) < 0))
        return -EINVAL;
    glm_quat_normalize(r);
    glm_translate_make(out, t);
    glm_quat_mat4(r, rot);
    glm_mat4_mul(out, rot, out);
    glm_scale(out, s);
    return 0;
}

/* Parents from the children lists (one parent each, no circles) and every
 * node's world matrix at rest. */
static int read_nodes(struct doc *d)
{
    const json_t *nodes = json_object_get(d->root, "nodes");
    mat4 *local;
    char field[64];
    int rc = 0;

    d->nnodes = (int)json_array_size(nodes);
    if (d->nnodes == 0)
        return fail(d, -EINVAL, "nodes", "the file has no nodes");
    if (d->nnodes > GLTFIN_MAX_NODES)
        return fail(d, -EFBIG, "nodes", "more than %d nodes", GLTFIN_MAX_NODES);
    d->parent = malloc(sizeof(int) * (size_t)d->nnodes);
    d->bone_of_node = malloc(sizeof(int) * (size_t)d->nnodes);
    d->world = malloc(sizeof(mat4) * (size_t)d->nnodes);
    local = malloc(sizeof(mat4) * (size_t)d->nnodes);
    if (!d->parent || !d->bone_of_node || !d->world || !local) {
        free(local);
        return -ENOMEM;
    }
    for (int i = 0; i < d->nnodes; i++)
        d->parent[i] = d->bone_of_node[i] = -1;
    for (int i = 0; i < d->nnodes && rc == 0; i++) {
        const json_t *node = json_array_get(nodes, (size_t)i), *kids = json_object_get(node, "children");
        size_t k;
        json_t *c;

        snprintf(field, sizeof(field), "nodes[%d]", i);
        if (!json_is_object(node) || node_local(node, local[i]) < 0) {
            rc = fail(d, -EINVAL, field, "is not a node with a valid matrix or translation, rotation and scale");
            break;
        }
        snprintf(field, sizeof(field), "nodes[%d].children", i);
        json_array_foreach(kids, k, c) {
            json_int_t j = json_is_integer(c) ? json_integer_value(c) : -1;

            if (j < 0 || j >= d->nnodes || j == i || d->parent[j] >= 0) {
                rc = fail(d, -EINVAL, field, "names a node that is not there, itself, or one with another parent");
                break;
            }
            d->parent[j] = i;
        }
    }
    /* Parents before children: walk up to the root (a circle never gets
     * there), then down. */
    for (int i = 0; i < d->nnodes && rc == 0; i++) {
        int chain = 0;

        for (int p = d->parent[i]; p >= 0 && rc == 0; p = d->parent[p])
            if (++chain > d->nnodes)
                rc = fail(d, -EINVAL, "nodes", "the nodes' children make a circle");
    }
    for (int i = 0; i < d->nnodes && rc == 0; i++) {
        int stack[64], n = 0;
        int at = i;

        /* World matrices are computed root first; `done` is marked by the
         * bone_of_node scratch value -2 until vrmin fills it. */
        while (at >= 0 && d->bone_of_node[at] != -2) {
            if (n == 64) {
                rc = fail(d, -EINVAL, "nodes", "the node tree is more than 64 deep");
                break;
            }
            stack[n++] = at;
            at = d->parent[at];
        }
        while (rc == 0 && n > 0) {
            int j = stack[--n];

            if (d->parent[j] >= 0)
                glm_mat4_mul(d->world[d->parent[j]], local[j], d->world[j]);
            else
                glm_mat4_copy(local[j], d->world[j]);
            d->bone_of_node[j] = -2;
        }
    }
    for (int i = 0; i < d->nnodes; i++)
        d->bone_of_node[i] = -1;
    free(local);
    return rc;
}

/* Our bone at or above node n, or the hips (0) when none is. */
static int bone_above(const struct doc *d, int n)
{
    for (int steps = 0; n >= 0 && steps <= d->nnodes; n = d->parent[n], steps++)
        if (d->bone_of_node[n] >= 0)
            return d->bone_of_node[n];
    return 0;
}

/* --- the humanoid --------------------------------------------------------- */

/* The bones the engine needs to sign (hand.c, collide.c, body.c, ik.c):
 * all of the default skeleton but these; a finger's Intermediate and
 * Distal are placed by figure.c when the file lacks them. */
static int optional_bone(const char *name)
{
    static const char *const opt[] = {"upperChest", "jaw", "leftEye", "rightEye", "leftToes", "rightToes"};

    if (strstr(name, "Intermediate") || strstr(name, "Distal"))
        return 1;
    for (size_t i = 0; i < sizeof(opt) / sizeof(opt[0]); i++)
        if (strcmp(name, opt[i]) == 0)
            return 1;
    return 0;
}

static int map_bones(struct doc *d, struct figure *fg, int *version)
{
    int node_of[SKEL_MAX_BONES];
    const char *root_field;
    int rc = vrmin_bones(d->root, &fg->def, d->nnodes, node_of, version, d->fault);

    if (rc < 0)
        return rc;
    root_field = *version == VRMIN_1 ? "extensions.VRMC_vrm.humanoid.humanBones"
                                     : "extensions.VRM.humanoid.humanBones";
    for (int b = 0; b < fg->def.n; b++) {
        if (node_of[b] < 0) {
            char field[128];

            if (optional_bone(fg->def.bones[b].name))
                continue;
            if (*version == VRMIN_NONE)
                return fail(d, -EINVAL, "nodes", "no node is named as the %s bone (its VRM or Mixamo "
                            "name), which signing needs", fg->def.bones[b].name);
            snprintf(field, sizeof(field), "%s.%s", root_field, fg->def.bones[b].name);
            return fail(d, -EINVAL, field, "the file has no %s bone, which signing needs",
                        fg->def.bones[b].name);
        }
        fg->present[b] = 1;
        d->bone_of_node[node_of[b]] = b;
        glm_vec3_copy(d->world[node_of[b]][3], fg->start[b]);
    }
    return 0;
}

/* --- the mesh ------------------------------------------------------------- */

/* Counts the vertices and triangles of every triangle primitive of every
 * mesh node, against the limits. */
static int count_mesh(struct doc *d, struct figure *fg)
{
    const json_t *nodes = json_object_get(d->root, "nodes"), *meshes = json_object_get(d->root, "meshes");
    const json_t *accs = json_object_get(d->root, "accessors");
    size_t nv = 0, nt = 0;

    for (int i = 0; i < d->nnodes; i++) {
        const json_t *mi = json_object_get(json_array_get(nodes, (size_t)i), "mesh");
        const json_t *mesh = json_is_integer(mi) ? json_array_get(meshes, (size_t)json_integer_value(mi)) : NULL;
        size_t p;
        json_t *prim;

        if (mi && (!mesh || json_integer_value(mi) < 0)) {
            char field[64];

            snprintf(field, sizeof(field), "nodes[%d].mesh", i);
            return fail(d, -EINVAL, field, "names a mesh the file does not have");
        }
        json_array_foreach(json_object_get(mesh, "primitives"), p, prim) {
            const json_t *pos = json_object_get(json_object_get(prim, "attributes"), "POSITION");
            const json_t *ix = json_object_get(prim, "indices");
            size_t vc = 0, ic = 0;

            if (json_is_integer(json_object_get(prim, "mode")) &&
                json_integer_value(json_object_get(prim, "mode")) != MODE_TRIANGLES)
                continue;
            char field[64];

            snprintf(field, sizeof(field), "accessors[%lld].count", (long long)json_integer_value(pos));
            if (get_size(json_array_get(accs, (size_t)json_integer_value(pos)), "count", 0, GLTFIN_MAX_VERTS, &vc) < 0)
                return fail(d, -EFBIG, field, "a primitive has more than %u vertices", GLTFIN_MAX_VERTS);
            ic = vc;
            snprintf(field, sizeof(field), "accessors[%lld].count", (long long)json_integer_value(ix));
            if (ix && get_size(json_array_get(accs, (size_t)json_integer_value(ix)), "count", 0,
                               3 * (size_t)GLTFIN_MAX_TRIS, &ic) < 0)
                return fail(d, -EFBIG, field, "a primitive has more than %u triangles", GLTFIN_MAX_TRIS);
            nv += vc;
            nt += ic / 3;
            if (nv > GLTFIN_MAX_VERTS || nt > GLTFIN_MAX_TRIS)
                return fail(d, -EFBIG, "meshes", "the meshes have more than %u vertices or %u triangles",
                            GLTFIN_MAX_VERTS, GLTFIN_MAX_TRIS);
        }
    }
    if (nv == 0 || nt == 0)
        return fail(d, -EINVAL, "meshes", "the file has no triangle mesh on its nodes");
    fg->cap_verts = (uint32_t)nv;
    fg->cap_tris = (uint32_t)nt;
    return 0;
}

static int alloc_mesh(struct figure *fg)
{
    struct mesh *m = &fg->m;
    size_t nv = fg->cap_verts;

    m->pos = calloc(3 * nv, sizeof(float));
    m->nrm = calloc(3 * nv, sizeof(float));
    m->uv = calloc(2 * nv, sizeof(float));
    m->color = calloc(3 * nv, sizeof(float));
    m->idx = calloc(3 * (size_t)fg->cap_tris, sizeof(uint32_t));
    m->joints = calloc(4 * nv, 1);
    m->weights = calloc(4 * nv, sizeof(float));
    m->nmorphs = fg->nmorphs;
    m->morph_names = calloc(fg->nmorphs ? (size_t)fg->nmorphs : 1, sizeof(*m->morph_names));
    m->morph_pos = calloc(fg->nmorphs ? (size_t)fg->nmorphs * 3 * nv : 1, sizeof(float));
    if (!m->pos || !m->nrm || !m->uv || !m->color || !m->idx || !m->joints || !m->weights ||
        !m->morph_names || !m->morph_pos)
        return -ENOMEM;
    for (int i = 0; i < fg->nmorphs; i++)
        snprintf(m->morph_names[i], MESH_MORPH_NAME_MAX, "%s", fg->morphs[i].name);
    return 0;
}

static int alloc_images(struct doc *d)
{
    size_t n = json_array_size(json_object_get(d->root, "images"));

    d->image_of = malloc(sizeof(int) * (n ? n : 1));
    if (!d->image_of)
        return -ENOMEM;
    for (size_t i = 0; i < n; i++)
        d->image_of[i] = -1;
    return 0;
}

/* Our bones and weights of one vertex from the file's (joints into the
 * skin's joint list), merged per bone, the 4 heaviest kept, summing to 1. */
static void vertex_weights(const struct doc *d, const int *skin_joints, size_t njoints, const float *j,
                           const float *w, int fallback, uint8_t *oj, float *ow)
{
    int bone[4];
    float wt[4], sum = 0.0f;
    int n = 0;

    for (int k = 0; k < 4 && j && w; k++) {
        size_t ji = (size_t)j[k];
        int b, s;

        if (!(w[k] > 0.0f) || ji >= njoints)
            continue;
        b = bone_above(d, skin_joints[ji]);
        for (s = 0; s < n && bone[s] != b; s++)
            ;
        if (s == n) {
            bone[n] = b;
            wt[n++] = 0.0f;
        }
        wt[s] += w[k];
    }
    if (n == 0) {
        bone[0] = fallback;
        wt[n++] = 1.0f;
    }
    for (int k = 0; k < n; k++)
        sum += wt[k];
    /* Heaviest first, as avatar.c and the capsule fit expect. */
    for (int a = 0; a < n; a++)
        for (int b = a + 1; b < n; b++)
            if (wt[b] > wt[a]) {
                float tw = wt[a];
                int tb = bone[a];

                wt[a] = wt[b], bone[a] = bone[b];
                wt[b] = tw, bone[b] = tb;
            }
    for (int k = 0; k < 4; k++) {
        oj[k] = (uint8_t)(k < n ? bone[k] : 0);
        ow[k] = k < n ? wt[k] / sum : 0.0f;
    }
}

/* The rest-pose matrix of a vertex of a skinned primitive: its weights'
 * blend of joint * inverse bind (glTF skinning), or the node's own. */
static void vertex_matrix(const struct doc *d, const mat4 *joint_mats, size_t njoints, const float *j,
                          const float *w, int node, mat4 out)
{
    float sum = 0.0f;

    glm_mat4_zero(out);
    for (int k = 0; k < 4 && j && w; k++) {
        size_t ji = (size_t)j[k];

        if (!(w[k] > 0.0f) || ji >= njoints)
            continue;
        for (int c = 0; c < 16; c++)
            out[c / 4][c % 4] += w[k] * joint_mats[ji][c / 4][c % 4];
        sum += w[k];
    }
    if (sum <= 0.0f)
        glm_mat4_copy((vec4 *)d->world[node], out);
    else if (fabsf(sum - 1.0f) > 1e-6f)
        glm_mat4_scale(out, 1.0f / sum);
}

/* A skin's joint nodes and their joint * inverse-bind matrices. */
struct skin_mats {
    int *joints;
    mat4 *mats;
    size_t n;
};

static int read_skin(struct doc *d, const json_t *jskin, struct skin_mats *sk)
{
    const json_t *skin = json_array_get(json_object_get(d->root, "skins"), (size_t)json_integer_value(jskin));
    const json_t *joints = json_object_get(skin, "joints");
    struct floats ibm = {0};
    char field[64];
    int rc = 0;

    snprintf(field, sizeof(field), "skins[%lld]", (long long)json_integer_value(jskin));
    sk->n = json_array_size(joints);
    if (!json_is_integer(jskin) || !skin || sk->n == 0 || sk->n > (size_t)d->nnodes)
        return fail(d, -EINVAL, field, "is not a skin with joints");
    sk->joints = malloc(sizeof(int) * sk->n);
    sk->mats = malloc(sizeof(mat4) * sk->n);
    if (!sk->joints || !sk->mats)
        return -ENOMEM;
    if (json_object_get(skin, "inverseBindMatrices")) {
        rc = accessor(d, json_object_get(skin, "inverseBindMatrices"), 16, sk->n,
                      "skins.inverseBindMatrices", &ibm);
        if (rc == 0 && ibm.count != sk->n)
            rc = fail(d, -EINVAL, field, "has %zu inverse bind matrices for %zu joints", ibm.count, sk->n);
    }
    for (size_t i = 0; rc == 0 && i < sk->n; i++) {
        const json_t *jn = json_array_get(joints, i);
        json_int_t n = json_is_integer(jn) ? json_integer_value(jn) : -1;
        mat4 inv;

        if (n < 0 || n >= d->nnodes) {
            rc = fail(d, -EINVAL, field, "names a joint node the file does not have");
            break;
        }
        sk->joints[i] = (int)n;
        if (ibm.v)
            memcpy(inv, &ibm.v[16 * i], sizeof(mat4));
        else
            glm_mat4_identity(inv);
        glm_mat4_mul(d->world[n], inv, sk->mats[i]);
    }
    free(ibm.v);
    return rc;
}

/* One primitive's attributes read from the file. */
struct prim_data {
    struct floats pos, nrm, uv, col, jnt, wgt, idx;
};

static void prim_free(struct prim_data *p)
{
    free(p->pos.v), free(p->nrm.v), free(p->uv.v), free(p->col.v);
    free(p->jnt.v), free(p->wgt.v), free(p->idx.v);
    memset(p, 0, sizeof(*p));
}

static int read_prim(struct doc *d, const json_t *prim, int skinned, const char *field, struct prim_data *p)
{
    const json_t *at = json_object_get(prim, "attributes");
    char f[160];
    int rc;

    snprintf(f, sizeof(f), "%s.attributes.POSITION", field);
    rc = accessor(d, json_object_get(at, "POSITION"), 3, GLTFIN_MAX_VERTS, f, &p->pos);
    if (rc == 0 && json_object_get(at, "NORMAL")) {
        snprintf(f, sizeof(f), "%s.attributes.NORMAL", field);
        rc = accessor(d, json_object_get(at, "NORMAL"), 3, p->pos.count, f, &p->nrm);
    }
    if (rc == 0 && json_object_get(at, "TEXCOORD_0")) {
        snprintf(f, sizeof(f), "%s.attributes.TEXCOORD_0", field);
        rc = accessor(d, json_object_get(at, "TEXCOORD_0"), 2, p->pos.count, f, &p->uv);
    }
    if (rc == 0 && json_object_get(at, "COLOR_0")) {
        snprintf(f, sizeof(f), "%s.attributes.COLOR_0", field);
        rc = accessor(d, json_object_get(at, "COLOR_0"), 0, p->pos.count, f, &p->col);
        if (rc == 0 && p->col.ncomp != 3 && p->col.ncomp != 4)
            rc = fail(d, -EINVAL, f, "is not a VEC3 or VEC4 colour");
    }
    if (rc == 0 && skinned) {
        snprintf(f, sizeof(f), "%s.attributes.JOINTS_0", field);
        rc = accessor(d, json_object_get(at, "JOINTS_0"), 4, p->pos.count, f, &p->jnt);
        if (rc == 0) {
            snprintf(f, sizeof(f), "%s.attributes.WEIGHTS_0", field);
            rc = accessor(d, json_object_get(at, "WEIGHTS_0"), 4, p->pos.count, f, &p->wgt);
        }
    }
    if (rc == 0 && json_object_get(prim, "indices")) {
        snprintf(f, sizeof(f), "%s.indices", field);
        rc = accessor(d, json_object_get(prim, "indices"), 1, 3 * (size_t)GLTFIN_MAX_TRIS, f, &p->idx);
    }
    /* Every attribute has the position's count (glTF's rule). */
    snprintf(f, sizeof(f), "%s.attributes", field);
    if (rc == 0 && ((p->nrm.v && p->nrm.count != p->pos.count) || (p->uv.v && p->uv.count != p->pos.count) ||
                    (p->col.v && p->col.count != p->pos.count) || (p->jnt.v && p->jnt.count != p->pos.count) ||
                    (p->wgt.v && p->wgt.count != p->pos.count)))
        rc = fail(d, -EINVAL, f, "its accessors' counts differ from POSITION's");
    return rc;
}

static void base_colour(const struct doc *d, const json_t *prim, vec3 out)
{
    const json_t *mat = json_array_get(json_object_get(d->root, "materials"),
                                       (size_t)json_integer_value(json_object_get(prim, "material")));
    float c[4] = {1, 1, 1, 1};

    if (json_object_get(prim, "material"))
        read_numbers(json_object_get(json_object_get(mat, "pbrMetallicRoughness"), "baseColorFactor"), c, 4);
    glm_vec3_copy(c, out);
}

/* Adds the morph deltas of primitive `prim` of mesh `mesh` (vertices from
 * v0, matrices per vertex) to the figure's morphs that bind its targets. */
static int add_targets(struct doc *d, struct figure *fg, const json_t *prim, int mesh, uint32_t v0,
                       size_t nv, const mat4 *vm, const char *field)
{
    const json_t *targets = json_object_get(prim, "targets");
    char f[160];

    for (int k = 0; k < fg->nmorphs; k++) {
        for (int b = 0; b < fg->morphs[k].nbinds; b++) {
            const struct vrmin_bind *bd = &fg->morphs[k].binds[b];
            const json_t *t = json_array_get(targets, (size_t)bd->target);
            float *out = &fg->m.morph_pos[(size_t)k * 3 * fg->cap_verts];
            struct floats dp;
            int rc;

            if (bd->mesh != mesh || !json_object_get(t, "POSITION"))
                continue;
            snprintf(f, sizeof(f), "%s.targets[%d].POSITION", field, bd->target);
            rc = accessor(d, json_object_get(t, "POSITION"), 3, nv, f, &dp);
            if (rc == 0 && dp.count != nv)
                rc = fail(d, -EINVAL, f, "has another count than the primitive's POSITION");
            for (size_t i = 0; rc == 0 && i < nv; i++) {
                vec3 delta;

                glm_mat4_mulv3((vec4 *)vm[i], &dp.v[3 * i], 0.0f, delta);
                glm_vec3_muladds(delta, bd->weight, &out[3 * (v0 + i)]);
            }
            free(dp.v);
            if (rc < 0)
                return rc;
        }
    }
    return 0;
}

/* Our image of primitive `prim` (-1: none), read from the file the first
 * time a primitive names it, within the limits on count and bytes. */
static int prim_image(struct doc *d, struct mesh *m, const json_t *prim, int *out)
{
    struct mesh_image img, *grown;
    const uint8_t *bytes = NULL;
    size_t len = 0, stride;
    long image, view;
    char field[64];
    int rc = gltfimg_source(d->root, prim, &image, &view, d->fault);

    *out = -1;
    if (rc < 0 || image < 0)
        return rc;
    if (d->image_of[image] >= 0) {
        *out = d->image_of[image];
        return 0;
    }
    snprintf(field, sizeof(field), "images[%ld]", image);
    if (m->nimages == GLTFIMG_MAX_IMAGES)
        return fail(d, -EFBIG, field, "the file has more than %d base-colour images", GLTFIMG_MAX_IMAGES);
    if (view >= 0 && (rc = view_bytes(d, (size_t)view, field, &bytes, &len, &stride)) < 0)
        return rc;
    rc = gltfimg_read(d->root, image, bytes, len, &img, d->fault);
    if (rc < 0)
        return rc;
    if (d->image_bytes + img.len > GLTFIMG_MAX_TOTAL) {
        free(img.data);
        return fail(d, -EFBIG, field, "the base-colour images take more than %u MiB", GLTFIMG_MAX_TOTAL >> 20);
    }
    grown = realloc(m->images, sizeof(*grown) * (size_t)(m->nimages + 1));
    if (!grown) {
        free(img.data);
        return -ENOMEM;
    }
    m->images = grown;
    m->images[m->nimages] = img;
    d->image_bytes += img.len;
    *out = d->image_of[image] = m->nimages++;
    return 0;
}

/* Adds ntris triangles drawn with `image` to the mesh's parts, joining
 * the last part when it has the same image. */
static int add_part(struct mesh *m, uint32_t first, uint32_t ntris, int image)
{
    struct mesh_part *grown;

    if (m->nparts > 0 && m->parts[m->nparts - 1].image == image) {
        m->parts[m->nparts - 1].ntris += ntris;
        return 0;
    }
    grown = realloc(m->parts, sizeof(*grown) * (size_t)(m->nparts + 1));
    if (!grown)
        return -ENOMEM;
    m->parts = grown;
    m->parts[m->nparts++] = (struct mesh_part){first, ntris, image};
    return 0;
}

/* Appends primitive `prim` of node `node` to the figure's mesh. */
static int add_prim(struct doc *d, struct figure *fg, int node, int mesh, const json_t *prim,
                    const struct skin_mats *sk, const char *field)
{
    struct mesh *m = &fg->m;
    struct prim_data p = {0};
    uint32_t v0 = m->nverts;
    size_t nidx;
    mat4 *vm = NULL; /* each vertex's rest matrix */
    vec3 colour;
    int image = -1, rc = read_prim(d, prim, sk != NULL, field, &p), fallback = bone_above(d, node);

    if (rc == 0)
        rc = prim_image(d, m, prim, &image);
    if (rc == 0 && image >= 0 && !p.uv.v) {
        char f[96];

        snprintf(f, sizeof(f), "%s.attributes.TEXCOORD_0", field);
        rc = fail(d, -EINVAL, f, "is missing, and the primitive's base colour is an image");
    }
    if (rc < 0)
        goto out;
    nidx = p.idx.v ? p.idx.count : p.pos.count;
    if (nidx % 3 != 0 || v0 + p.pos.count > fg->cap_verts || m->ntris + nidx / 3 > fg->cap_tris) {
        rc = fail(d, -EINVAL, field, "its indices are not whole triangles, or its counts changed");
        goto out;
    }
    vm = malloc(sizeof(mat4) * (p.pos.count ? p.pos.count : 1));
    if (!vm) {
        rc = -ENOMEM;
        goto out;
    }
    base_colour(d, prim, colour);
    for (size_t i = 0; i < p.pos.count; i++) {
        const float *j = p.jnt.v ? &p.jnt.v[4 * i] : NULL, *w = p.wgt.v ? &p.wgt.v[4 * i] : NULL;
        size_t v = v0 + i;

        if (sk)
            vertex_matrix(d, (const mat4 *)sk->mats, sk->n, j, w, node, vm[i]);
        else
            glm_mat4_copy(d->world[node], vm[i]);
        glm_mat4_mulv3(vm[i], &p.pos.v[3 * i], 1.0f, &m->pos[3 * v]);
        if (p.nrm.v) {
            glm_mat4_mulv3(vm[i], &p.nrm.v[3 * i], 0.0f, &m->nrm[3 * v]);
            glm_vec3_normalize(&m->nrm[3 * v]);
        }
        if (p.uv.v)
            memcpy(&m->uv[2 * v], &p.uv.v[2 * i], 2 * sizeof(float));
        for (int c = 0; c < 3; c++)
            m->color[3 * v + c] = colour[c] * (p.col.v ? p.col.v[(size_t)p.col.ncomp * i + (size_t)c] : 1.0f);
        vertex_weights(d, sk ? sk->joints : NULL, sk ? sk->n : 0, j, w, fallback, &m->joints[4 * v],
                       &m->weights[4 * v]);
    }
    for (size_t i = 0; i < nidx; i++) {
        size_t k = p.idx.v ? (size_t)p.idx.v[i] : i;

        if (k >= p.pos.count) {
            rc = fail(d, -EINVAL, field, "an index %zu is past its %zu vertices", k, p.pos.count);
            goto out;
        }
        m->idx[3 * (size_t)m->ntris + i] = v0 + (uint32_t)k;
    }
    rc = add_targets(d, fg, prim, mesh, v0, p.pos.count, (const mat4 *)vm, field);
    if (rc < 0)
        goto out;
    /* A primitive without normals gets them from its triangles. */
    for (size_t t = 0; !p.nrm.v && t < nidx / 3; t++) {
        const uint32_t *tri = &m->idx[3 * ((size_t)m->ntris + t)];
        vec3 e1, e2, n;

        glm_vec3_sub(&m->pos[3 * tri[1]], &m->pos[3 * tri[0]], e1);
        glm_vec3_sub(&m->pos[3 * tri[2]], &m->pos[3 * tri[0]], e2);
        glm_vec3_cross(e1, e2, n);
        for (int c = 0; c < 3; c++)
            glm_vec3_add(&m->nrm[3 * tri[c]], n, &m->nrm[3 * tri[c]]);
    }
    for (size_t i = 0; !p.nrm.v && i < p.pos.count; i++)
        glm_vec3_normalize(&m->nrm[3 * (v0 + i)]);
    rc = add_part(m, m->ntris, (uint32_t)(nidx / 3), image);
    if (rc < 0)
        goto out;
    m->nverts += (uint32_t)p.pos.count;
    m->ntris += (uint32_t)(nidx / 3);
out:
    free(vm);
    prim_free(&p);
    return rc;
}

static int read_mesh(struct doc *d, struct figure *fg)
{
    const json_t *nodes = json_object_get(d->root, "nodes"), *meshes = json_object_get(d->root, "meshes");
    int rc = 0;

    for (int i = 0; i < d->nnodes && rc == 0; i++) {
        const json_t *node = json_array_get(nodes, (size_t)i), *mi = json_object_get(node, "mesh");
        const json_t *mesh = json_array_get(meshes, (size_t)json_integer_value(mi));
        struct skin_mats sk = {0};
        size_t p;
        json_t *prim;

        if (!mi)
            continue;
        if (json_object_get(node, "skin"))
            rc = read_skin(d, json_object_get(node, "skin"), &sk);
        json_array_foreach(json_object_get(mesh, "primitives"), p, prim) {
            char field[64];

            if (rc < 0)
                break;
            if (json_is_integer(json_object_get(prim, "mode")) &&
                json_integer_value(json_object_get(prim, "mode")) != MODE_TRIANGLES)
                continue;
            snprintf(field, sizeof(field), "meshes[%lld].primitives[%zu]", (long long)json_integer_value(mi), p);
            rc = add_prim(d, fg, i, (int)json_integer_value(mi), prim, sk.mats ? &sk : NULL, field);
        }
        free(sk.joints);
        free(sk.mats);
    }
    return rc;
}

/* The morphs the file's expressions and target names bind. A mesh has as
 * many targets as its primitive with the most: glTF asks every primitive
 * for the same number, but some exporters leave them off a primitive that
 * no target moves, the first one included. */
static int read_morphs(struct doc *d, struct figure *fg, int version)
{
    const json_t *meshes = json_object_get(d->root, "meshes");
    size_t nm = json_array_size(meshes);
    int *targets = calloc(nm ? nm : 1, sizeof(int));

    if (!targets)
        return -ENOMEM;
    for (size_t i = 0; i < nm; i++) {
        const json_t *prims = json_object_get(json_array_get(meshes, i), "primitives");
        size_t p;
        json_t *prim;

        json_array_foreach(prims, p, prim) {
            size_t n = json_array_size(json_object_get(prim, "targets"));

            if (n > (size_t)targets[i])
                targets[i] = n > INT_MAX ? INT_MAX : (int)n;
        }
    }
    vrmin_morphs(d->root, version, targets, (int)nm, fg->morphs, &fg->nmorphs);
    free(targets);
    return 0;
}

/* --- public --------------------------------------------------------------- */

int gltfin_read(const uint8_t *data, size_t len, struct avatar *out, struct gltf_fault *fault)
{
    struct doc d = {.fault = fault};
    struct figure *fg = calloc(1, sizeof(*fg)); /* large: on the heap */
    int version, rc;

    memset(out, 0, sizeof(*out));
    memset(fault, 0, sizeof(*fault));
    if (!fg)
        return -ENOMEM;
    skel_default(&fg->def);
    rc = parse_glb(&d, data, len);
    if (rc == 0)
        rc = check_required(&d);
    if (rc == 0)
        rc = read_nodes(&d);
    if (rc == 0)
        rc = map_bones(&d, fg, &version);
    if (rc == 0)
        rc = count_mesh(&d, fg);
    if (rc == 0)
        rc = read_morphs(&d, fg, version);
    if (rc == 0)
        rc = alloc_mesh(fg);
    if (rc == 0)
        rc = alloc_images(&d);
    if (rc == 0)
        rc = read_mesh(&d, fg);
    if (rc < 0)
        goto out;
    if (fg->m.nimages == 0) { /* untextured: one run, as the built-in avatars */
        free(fg->m.parts);
        fg->m.parts = NULL;
        fg->m.nparts = 0;
    }
    /* morph_pos was laid out for the counted vertices; both passes read
     * the same primitives, so the counts agree. */
    if (fg->m.nverts != fg->cap_verts) {
        rc = fail(&d, -EINVAL, "meshes", "the meshes' vertex counts changed while read");
        goto out;
    }
    rc = figure_conform(fg, &out->skel, fault);
    if (rc < 0)
        goto out;
    out->mesh = fg->m;
    memset(&fg->m, 0, sizeof(fg->m));
    rc = avatar_fit_capsules(out);
out:
    if (rc < 0) {
        mesh_free(&fg->m);
        avatar_free(out);
        if (rc == -ENOMEM)
            fail(&d, rc, "body", "out of memory");
    }
    json_decref(d.root);
    free(d.parent);
    free(d.world);
    free(d.bone_of_node);
    free(d.image_of);
    for (size_t i = 0; i < d.ndecoded && d.decoded; i++)
        free(d.decoded[i]);
    free(d.decoded);
    free(d.decoded_len);
    free(fg);
    return rc;
}
