#include "formats/anim.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "formats/glb.h"
#include "formats/vrm.h"

#define CT_FLOAT 5126

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* The JSON and BIN chunks of a GLB; -EINVAL unless it is one. */
static int split(const uint8_t *glb, size_t len, const uint8_t **json, size_t *jlen,
                 const uint8_t **bin, size_t *binlen)
{
    size_t j, b;

    if (len < 28 || get_u32(glb) != 0x46546C67u || get_u32(glb + 4) != 2 || get_u32(glb + 8) != len)
        return -EINVAL;
    j = get_u32(glb + 12);
    if (get_u32(glb + 16) != 0x4E4F534Au || j > len - 28)
        return -EINVAL;
    b = get_u32(glb + 20 + j);
    if (get_u32(glb + 24 + j) != 0x004E4942u || b > len - 28 - j)
        return -EINVAL;
    *json = glb + 20;
    *jlen = j;
    *bin = glb + 28 + j;
    *binlen = b;
    return 0;
}

/* Growing binary data: the GLB's BIN chunk and the animation's arrays. */
struct bin {
    uint8_t *data;
    size_t len, cap;
};

/* Appends n bytes at the next 4-byte boundary (the avatar's mesh is
 * megabytes: the buffer grows by doubling, not per array). */
static int bin_add(struct bin *b, const void *data, size_t n, size_t *offset)
{
    size_t at = (b->len + 3) & ~(size_t)3;

    if (at + n > b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 4096;
        uint8_t *d;

        while (cap < at + n)
            cap *= 2;
        d = realloc(b->data, cap);
        if (!d)
            return -ENOMEM;
        b->data = d;
        b->cap = cap;
    }
    memset(b->data + b->len, 0, at - b->len);
    memcpy(b->data + at, data, n);
    b->len = at + n;
    *offset = at;
    return 0;
}

/* An accessor of `count` float elements of type `type` over its own
 * bufferView; *index is the accessor's. */
static int add_floats(json_t *root, struct bin *b, const float *v, size_t count, int ncomp,
                      const char *type, int *index)
{
    json_t *views = json_object_get(root, "bufferViews"), *accs = json_object_get(root, "accessors");
    size_t offset;

    if (!json_is_array(views) || !json_is_array(accs))
        return -EINVAL;
    if (bin_add(b, v, sizeof(float) * count * (size_t)ncomp, &offset) < 0 ||
        json_array_append_new(views, json_pack("{s:i, s:I, s:I}", "buffer", 0, "byteOffset",
                                               (json_int_t)offset, "byteLength",
                                               (json_int_t)(sizeof(float) * count * ncomp))))
        return -ENOMEM;
    *index = (int)json_array_size(accs);
    return json_array_append_new(accs, json_pack("{s:I, s:i, s:I, s:s}", "bufferView",
                                                 (json_int_t)json_array_size(views) - 1,
                                                 "componentType", CT_FLOAT, "count",
                                                 (json_int_t)count, "type", type))
               ? -ENOMEM
               : 0;
}

static int add_channel(json_t *anim, int input, int output, int node, const char *path)
{
    json_t *samplers = json_object_get(anim, "samplers"), *channels = json_object_get(anim, "channels");

    if (json_array_append_new(channels, json_pack("{s:I, s:{s:i, s:s}}", "sampler",
                                                  (json_int_t)json_array_size(samplers), "target",
                                                  "node", node, "path", path)) ||
        json_array_append_new(samplers, json_pack("{s:i, s:s, s:i}", "input", input,
                                                  "interpolation", "LINEAR", "output", output)))
        return -ENOMEM;
    return 0;
}

/* The frame times, with the min and max glTF requires of an input. */
static int add_times(json_t *root, struct bin *b, const struct motion *m, int *index)
{
    float *t = malloc(sizeof(float) * (size_t)m->nframes);
    int rc = t ? 0 : -ENOMEM;

    for (int f = 0; t && f < m->nframes; f++)
        t[f] = (float)f / (float)m->fps;
    if (rc == 0)
        rc = add_floats(root, b, t, (size_t)m->nframes, 1, "SCALAR", index);
    if (rc == 0 && json_object_update(json_array_get(json_object_get(root, "accessors"), *index),
                                      json_pack("{s:[f], s:[f]}", "min", 0.0, "max",
                                                (double)t[m->nframes - 1])))
        rc = -ENOMEM;
    free(t);
    return rc;
}

/* One bone's rotations over the frames, each in the hemisphere of the
 * previous so that LINEAR interpolation takes the short way. */
static int add_rotations(json_t *root, json_t *anim, struct bin *b, const struct skel *s,
                         const struct motion *m, int i, int input)
{
    float *q = malloc(sizeof(float) * 4 * (size_t)m->nframes);
    int output, rc = q ? 0 : -ENOMEM;

    for (int f = 0; rc == 0 && f < m->nframes; f++) {
        mat4 r;

        rc = skel_euler(s->bones[i].order, &m->frames[((size_t)f * s->n + i) * 3], r);
        glm_mat4_quat(r, &q[4 * f]);
        if (f > 0 && glm_vec4_dot(&q[4 * f], &q[4 * (f - 1)]) < 0)
            glm_vec4_negate(&q[4 * f]);
    }
    if (rc == 0)
        rc = add_floats(root, b, q, (size_t)m->nframes, 4, "VEC4", &output);
    if (rc == 0)
        rc = add_channel(anim, input, output, i, "rotation");
    free(q);
    return rc;
}

/* The morph weights, frame by frame in the order of the mesh's targets. */
static int add_weights(json_t *root, json_t *anim, struct bin *b, const struct motion *m,
                       const json_t *names, int node, int input)
{
    size_t nt = json_array_size(names);
    float *w;
    int output, rc;

    if (nt == 0)
        return 0;
    w = calloc((size_t)m->nframes * nt, sizeof(float));
    if (!w)
        return -ENOMEM;
    for (size_t t = 0; t < nt; t++) {
        const char *name = json_string_value(json_array_get(names, t));

        for (int k = 0; name && k < m->nmorphs; k++) {
            if (strncmp(m->morph_names[k], name, MESH_MORPH_NAME_MAX) != 0)
                continue;
            for (int f = 0; f < m->nframes; f++)
                w[(size_t)f * nt + t] = m->morphs[(size_t)f * m->nmorphs + k];
        }
    }
    rc = add_floats(root, b, w, (size_t)m->nframes * nt, 1, "SCALAR", &output);
    if (rc == 0)
        rc = add_channel(anim, input, output, node, "weights");
    free(w);
    return rc;
}

/* Sets the buffer's length and packs root with the binary data as GLB. */
static int finish(json_t *root, const struct bin *b, uint8_t **out, size_t *outlen)
{
    char *text;
    int rc;

    if (json_object_set_new(json_array_get(json_object_get(root, "buffers"), 0), "byteLength",
                            json_integer((json_int_t)b->len)))
        return -ENOMEM;
    text = json_dumps(root, JSON_COMPACT | JSON_REAL_PRECISION(9));
    rc = text ? glb_pack(text, b->data, b->len, out, outlen) : -ENOMEM;
    free(text);
    return rc;
}

/* The skinned mesh node and its morph target names; -EINVAL when the
 * bones are not nodes 0..n-1 by name. */
static int find_nodes(const json_t *root, const struct skel *s, int *mesh_node, json_t **names)
{
    const json_t *nodes = json_object_get(root, "nodes"), *node;
    size_t i;

    *mesh_node = -1;
    for (int b = 0; b < s->n; b++) {
        const char *name = json_string_value(json_object_get(json_array_get(nodes, b), "name"));

        if (!name || strcmp(name, s->bones[b].name) != 0)
            return -EINVAL;
    }
    json_array_foreach(nodes, i, node) {
        const json_t *mesh = json_object_get(node, "mesh");

        if (json_is_integer(mesh) && json_object_get(node, "skin")) {
            json_t *m = json_array_get(json_object_get(root, "meshes"), json_integer_value(mesh));

            *mesh_node = (int)i;
            *names = json_object_get(json_object_get(m, "extras"), "targetNames");
            return 0;
        }
    }
    return -EINVAL;
}

int anim_glb(const uint8_t *glb, size_t len, const struct skel *s, const struct motion *m,
             const char *name, uint8_t **out, size_t *outlen)
{
    const uint8_t *jtext, *bdata;
    size_t jlen, blen;
    struct bin b = {0};
    json_t *root = NULL, *anim = NULL, *names = NULL;
    int node, input, rc;

    if (m->nbones != s->n || m->nframes < 1 || m->fps < 1)
        return -EINVAL;
    rc = split(glb, len, &jtext, &jlen, &bdata, &blen);
    if (rc == 0)
        rc = (root = json_loadb((const char *)jtext, jlen, 0, NULL)) ? 0 : -EINVAL;
    if (rc == 0)
        rc = find_nodes(root, s, &node, &names);
    if (rc == 0)
        rc = bin_add(&b, bdata, blen, &(size_t){0});
    if (rc < 0)
        goto cleanup;
    anim = json_pack("{s:s, s:[], s:[]}", "name", name, "samplers", "channels");
    rc = anim && json_object_set_new(root, "animations", json_pack("[O]", anim)) == 0 ? 0 : -ENOMEM;
    if (rc == 0)
        rc = add_times(root, &b, m, &input);
    for (int i = 0; rc == 0 && i < s->n; i++)
        rc = add_rotations(root, anim, &b, s, m, i, input);
    if (rc == 0)
        rc = add_weights(root, anim, &b, m, names, node, input);
    if (rc == 0)
        rc = finish(root, &b, out, outlen);
cleanup:
    free(b.data);
    json_decref(anim);
    json_decref(root);
    return rc;
}

/* The expression nodes of a VRM Animation, one per morph of the motion
 * (after the bones), each driven by translation.x = the weight; listed as
 * custom expressions of the morph's name, as the avatar's VRMC_vrm has
 * them. */
static int add_expressions(json_t *root, json_t *anim, struct bin *b, const struct skel *s,
                           const struct motion *m, int input, json_t *custom)
{
    json_t *nodes = json_object_get(root, "nodes");
    json_t *scene = json_object_get(json_array_get(json_object_get(root, "scenes"), 0), "nodes");
    float *t = calloc((size_t)m->nframes * 3, sizeof(float));
    int rc = t ? 0 : -ENOMEM;

    for (int k = 0; rc == 0 && k < m->nmorphs; k++) {
        char name[MESH_MORPH_NAME_MAX + 1];
        int node = s->n + k, output;

        snprintf(name, sizeof(name), "%.*s", MESH_MORPH_NAME_MAX, m->morph_names[k]);
        for (int f = 0; f < m->nframes; f++)
            t[3 * f] = m->morphs[(size_t)f * m->nmorphs + k];
        if (json_array_append_new(nodes, json_pack("{s:s}", "name", name)) ||
            json_array_append_new(scene, json_integer(node)) ||
            json_object_set_new(custom, name, json_pack("{s:i}", "node", node)))
            rc = -ENOMEM;
        if (rc == 0)
            rc = add_floats(root, b, t, (size_t)m->nframes, 3, "VEC3", &output);
        if (rc == 0)
            rc = add_channel(anim, input, output, node, "translation");
    }
    free(t);
    return rc;
}

/* The bones as nodes 0..n-1 in the rest pose (the T-pose VRM Animation
 * expects): name, offset as translation, children; roots in the scene. */
static int add_bone_nodes(json_t *root, const struct skel *s)
{
    json_t *nodes = json_object_get(root, "nodes");
    json_t *scene = json_object_get(json_array_get(json_object_get(root, "scenes"), 0), "nodes");

    for (int i = 0; i < s->n; i++) {
        const struct skel_bone *bone = &s->bones[i];
        json_t *node = json_pack("{s:s, s:[f, f, f]}", "name", bone->name, "translation",
                                 (double)bone->offset[0], (double)bone->offset[1],
                                 (double)bone->offset[2]);
        json_t *children = json_array();

        for (int j = i + 1; node && children && j < s->n; j++)
            if (s->bones[j].parent == i)
                json_array_append_new(children, json_integer(j));
        if (!node || !children || json_array_append_new(nodes, node) ||
            (json_array_size(children) && json_object_set(node, "children", children)) ||
            (bone->parent < 0 && json_array_append_new(scene, json_integer(i)))) {
            json_decref(children);
            return -ENOMEM;
        }
        json_decref(children);
    }
    return 0;
}

int anim_vrma(const struct skel *s, const struct motion *m, const char *name, uint8_t **out,
              size_t *outlen)
{
    struct bin b = {0};
    json_t *root, *anim = NULL, *bones = NULL, *custom = json_object();
    int input, rc;

    if (m->nbones != s->n || m->nframes < 1 || m->fps < 1 || !custom) {
        json_decref(custom);
        return custom ? -EINVAL : -ENOMEM;
    }
    root = json_pack("{s:{s:s, s:s}, s:[s], s:i, s:[{s:[]}], s:[], s:[], s:[], s:[{s:i}]}",
                     "asset", "version", "2.0", "generator", "zhest", "extensionsUsed",
                     "VRMC_vrm_animation", "scene", 0, "scenes", "nodes", "nodes", "accessors",
                     "bufferViews", "buffers", "byteLength", 0);
    rc = root ? vrm_human_bones(s, &bones) : -ENOMEM;
    if (rc == -ENOENT)
        rc = -EINVAL;
    if (rc == 0)
        rc = add_bone_nodes(root, s);
    anim = json_pack("{s:s, s:[], s:[]}", "name", name, "samplers", "channels");
    if (rc == 0 && (!anim || json_object_set_new(root, "animations", json_pack("[O]", anim))))
        rc = -ENOMEM;
    if (rc == 0)
        rc = add_times(root, &b, m, &input);
    for (int i = 0; rc == 0 && i < s->n; i++)
        rc = add_rotations(root, anim, &b, s, m, i, input);
    if (rc == 0)
        rc = add_expressions(root, anim, &b, s, m, input, custom);
    if (rc == 0 &&
        json_object_set_new(root, "extensions",
                            json_pack("{s:{s:s, s:{s:O}, s:{s:O}}}", "VRMC_vrm_animation",
                                      "specVersion", "1.0", "humanoid", "humanBones", bones,
                                      "expressions", "custom", custom)))
        rc = -ENOMEM;
    if (rc == 0)
        rc = finish(root, &b, out, outlen);
    free(b.data);
    json_decref(bones);
    json_decref(custom);
    json_decref(anim);
    json_decref(root);
    return rc;
}
