#include "formats/vrmin.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "formats/retarget.h"
#include "model/avatar.h"

#define N(a) (sizeof(a) / sizeof((a)[0]))

static void fault_set(struct gltf_fault *f, const char *field, const char *message)
{
    snprintf(f->field, sizeof(f->field), "%s", field);
    snprintf(f->message, sizeof(f->message), "%s", message);
}

/* VRM 0.x names the thumb's joints one further out than VRM 1.0 (and we)
 * do: its Proximal, Intermediate and Distal are our Metacarpal, Proximal
 * and Distal. The other names are the same. */
static void name_from_vrm0(const char *in, char *out, size_t len)
{
    static const struct {
        const char *from, *to;
    } thumb[] = {{"ThumbProximal", "ThumbMetacarpal"},
                 {"ThumbIntermediate", "ThumbProximal"},
                 {"ThumbDistal", "ThumbDistal"}};
    const char *side = strncmp(in, "left", 4) == 0 ? "left" : strncmp(in, "right", 5) == 0 ? "right" : NULL;

    for (size_t i = 0; side && i < N(thumb); i++) {
        if (strcmp(in + strlen(side), thumb[i].from) == 0) {
            snprintf(out, len, "%s%s", side, thumb[i].to);
            return;
        }
    }
    snprintf(out, len, "%s", in);
}

/* Records that our bone `name` is node `node` (a JSON value). */
static int put_bone(const struct skel *def, int nnodes, const char *name, const json_t *node,
                    const char *field, int *node_of, struct gltf_fault *fault)
{
    int b = skel_find(def, name);
    json_int_t n = json_is_integer(node) ? json_integer_value(node) : -1;

    if (b < 0)
        return 0; /* a bone we have no use for (none in VRM 1.0's list) */
    if (n < 0 || n >= nnodes) {
        fault_set(fault, field, "a human bone names no node of the file");
        return -EINVAL;
    }
    for (int i = 0; i < def->n; i++) {
        if (node_of[i] == (int)n) {
            fault_set(fault, field, "two human bones name the same node");
            return -EINVAL;
        }
    }
    node_of[b] = (int)n;
    return 0;
}

/* A glTF humanoid without VRM: its nodes named as our bones or Mixamo's
 * (retarget_joint_bone), the first node of each name taken. Returns 0
 * when the hips are among them, -ENOENT when not. */
static int named_bones(const json_t *root, const struct skel *def, int *node_of)
{
    size_t i;
    json_t *node;

    json_array_foreach(json_object_get(root, "nodes"), i, node) {
        const char *name = json_string_value(json_object_get(node, "name"));
        int b = name ? retarget_joint_bone(def, name) : -1;

        if (b >= 0 && node_of[b] < 0 && !json_object_get(node, "mesh"))
            node_of[b] = (int)i;
    }
    return node_of[0] >= 0 ? 0 : -ENOENT;
}

int vrmin_bones(const json_t *root, const struct skel *def, int nnodes, int *node_of,
                int *version, struct gltf_fault *fault)
{
    const json_t *ext = json_object_get(root, "extensions");
    const json_t *v1 = json_object_get(ext, "VRMC_vrm"), *v0 = json_object_get(ext, "VRM");
    const json_t *bones = json_object_get(json_object_get(v1 ? v1 : v0, "humanoid"), "humanBones");
    char field[128], name[SKEL_NAME_MAX];
    int rc = 0;

    for (int i = 0; i < def->n; i++)
        node_of[i] = -1;
    *version = VRMIN_NONE;
    if (v1 && json_is_object(bones)) {
        const char *key;
        json_t *val;

        *version = VRMIN_1;
        json_object_foreach((json_t *)bones, key, val) {
            snprintf(field, sizeof(field), "extensions.VRMC_vrm.humanoid.humanBones.%s.node", key);
            if ((rc = put_bone(def, nnodes, key, json_object_get(val, "node"), field, node_of, fault)) < 0)
                return rc;
        }
        return 0;
    }
    if (!v1 && v0 && json_is_array(bones)) {
        size_t i;
        json_t *val;

        *version = VRMIN_0;
        json_array_foreach(bones, i, val) {
            const char *bone = json_string_value(json_object_get(val, "bone"));

            snprintf(field, sizeof(field), "extensions.VRM.humanoid.humanBones[%zu].node", i);
            if (!bone)
                continue;
            name_from_vrm0(bone, name, sizeof(name));
            if ((rc = put_bone(def, nnodes, name, json_object_get(val, "node"), field, node_of, fault)) < 0)
                return rc;
        }
        return 0;
    }
    if (!v1 && !v0 && named_bones(root, def, node_of) == 0)
        return 0;
    fault_set(fault, v1 ? "extensions.VRMC_vrm.humanoid.humanBones" : v0 ? "extensions.VRM.humanoid.humanBones" : "extensions.VRMC_vrm",
              "not a humanoid: the file has no VRM humanoid (VRMC_vrm or VRM) with its human bones, "
              "nor nodes named as a humanoid's (hips, Mixamo's Hips, LeftArm...)");
    return -EINVAL;
}

/* --- morphs --------------------------------------------------------------- */

/* A VRM preset as ARKit morphs: `both` names the Left morph of a preset
 * that moves both sides (its Right twin follows from the name). */
static const struct {
    const char *preset, *morph;
    int both;
} presets[] = {
    {"aa", "jawOpen", 0},           {"ou", "mouthPucker", 0},       {"oh", "mouthFunnel", 0},
    {"blinkLeft", "eyeBlinkLeft", 0}, {"blinkRight", "eyeBlinkRight", 0},
    {"blink", "eyeBlinkLeft", 1},   {"happy", "mouthSmileLeft", 1}, {"sad", "mouthFrownLeft", 1},
    {"angry", "browDownLeft", 1},   {"surprised", "eyeWideLeft", 1},
};

/* VRM 0.x preset names as VRM 1.0's. */
static const char *preset_from_vrm0(const char *p)
{
    static const struct {
        const char *from, *to;
    } map[] = {{"a", "aa"},         {"u", "ou"},           {"o", "oh"},
               {"blink", "blink"},  {"blink_l", "blinkLeft"}, {"blink_r", "blinkRight"},
               {"joy", "happy"},    {"sorrow", "sad"},     {"angry", "angry"}};

    for (size_t i = 0; p && i < N(map); i++)
        if (strcmp(p, map[i].from) == 0)
            return map[i].to;
    return NULL;
}

struct morphs {
    struct vrmin_morph *m;
    int n;
    const int *targets;
    int nmeshes;
};

static struct vrmin_morph *find(struct morphs *ms, const char *name, int side)
{
    for (int i = 0; i < ms->n; i++)
        if (strcmp(ms->m[i].name, name) == 0 && ms->m[i].side == side)
            return &ms->m[i];
    return NULL;
}

static int present(struct morphs *ms, const char *name)
{
    for (int i = 0; i < ms->n; i++)
        if (strcmp(ms->m[i].name, name) == 0)
            return 1;
    return 0;
}

/* Adds one bind to morph `name` (made when new, unless full). */
static void add_bind(struct morphs *ms, const char *name, int side, int mesh, int target, double weight)
{
    struct vrmin_morph *m = find(ms, name, side);

    if (mesh < 0 || mesh >= ms->nmeshes || target < 0 || target >= ms->targets[mesh] ||
        !(weight > 0.0 && weight <= 1.0))
        return;
    if (!m) {
        if (ms->n >= VRMIN_MAX_MORPHS)
            return;
        m = &ms->m[ms->n++];
        memset(m, 0, sizeof(*m));
        snprintf(m->name, sizeof(m->name), "%s", name);
        m->side = side;
    }
    if (m->nbinds < VRMIN_MAX_BINDS)
        m->binds[m->nbinds++] = (struct vrmin_bind){mesh, target, (float)weight};
}

static int is_arkit(const char *name)
{
    return name && strlen(name) < MESH_MORPH_NAME_MAX && avatar_morph_segment(name) != NULL;
}

/* Mesh targets named as ARKit blendshapes (extras.targetNames of the mesh
 * or of the first of its primitives that has them, as exporters write it). */
static void named_targets(const json_t *root, struct morphs *ms)
{
    const json_t *meshes = json_object_get(root, "meshes");

    for (int m = 0; m < ms->nmeshes; m++) {
        const json_t *mesh = json_array_get(meshes, (size_t)m);
        const json_t *names = json_object_get(json_object_get(mesh, "extras"), "targetNames");
        size_t t;
        json_t *v;

        json_array_foreach(json_object_get(mesh, "primitives"), t, v) {
            if (names)
                break;
            names = json_object_get(json_object_get(v, "extras"), "targetNames");
        }
        json_array_foreach(names, t, v) {
            const char *name = json_string_value(v);

            if (is_arkit(name))
                add_bind(ms, name, 0, m, (int)t, 1.0);
        }
    }
}

/* The morph or morphs of one expression: an ARKit name of its own, or a
 * preset's. binds_of adds its binds to the morph named with side. */
typedef void (*binds_fn)(struct morphs *ms, const json_t *root, const json_t *expr,
                         const char *name, int side);

static void expression(struct morphs *ms, const json_t *root, const json_t *expr, const char *name,
                       const char *preset, binds_fn binds_of)
{
    if (is_arkit(name) && !present(ms, name)) {
        binds_of(ms, root, expr, name, 0);
        return;
    }
    for (size_t p = 0; preset && p < N(presets); p++) {
        char right[MESH_MORPH_NAME_MAX];
        size_t n = strlen(presets[p].morph) - 4;

        if (strcmp(preset, presets[p].preset) != 0)
            continue;
        if (!presets[p].both) {
            if (!present(ms, presets[p].morph))
                binds_of(ms, root, expr, presets[p].morph, 0);
            continue;
        }
        snprintf(right, sizeof(right), "%.*sRight", (int)n, presets[p].morph);
        if (!present(ms, presets[p].morph))
            binds_of(ms, root, expr, presets[p].morph, 1);
        if (!present(ms, right))
            binds_of(ms, root, expr, right, -1);
    }
}

/* VRM 1.0: morphTargetBinds name a node, whose mesh it is. */
static void binds_v1(struct morphs *ms, const json_t *root, const json_t *expr, const char *name, int side)
{
    const json_t *nodes = json_object_get(root, "nodes");
    size_t i;
    json_t *b;

    json_array_foreach(json_object_get(expr, "morphTargetBinds"), i, b) {
        const json_t *node = json_array_get(nodes, (size_t)json_integer_value(json_object_get(b, "node")));
        const json_t *mesh = json_object_get(node, "mesh");

        if (json_is_integer(mesh))
            add_bind(ms, name, side, (int)json_integer_value(mesh),
                     (int)json_integer_value(json_object_get(b, "index")),
                     json_number_value(json_object_get(b, "weight")));
    }
}

/* VRM 0.x: binds name the mesh, with weights 0..100. */
static void binds_v0(struct morphs *ms, const json_t *root, const json_t *expr, const char *name, int side)
{
    size_t i;
    json_t *b;

    (void)root;
    json_array_foreach(json_object_get(expr, "binds"), i, b) {
        add_bind(ms, name, side, (int)json_integer_value(json_object_get(b, "mesh")),
                 (int)json_integer_value(json_object_get(b, "index")),
                 json_number_value(json_object_get(b, "weight")) / 100.0);
    }
}

int vrmin_morphs(const json_t *root, int version, const int *mesh_targets, int nmeshes,
                 struct vrmin_morph *out, int *n)
{
    const json_t *ext = json_object_get(root, "extensions");
    struct morphs ms = {out, 0, mesh_targets, nmeshes};
    const char *key;
    json_t *val;
    size_t i;

    named_targets(root, &ms);
    if (version == VRMIN_1) {
        const json_t *ex = json_object_get(json_object_get(ext, "VRMC_vrm"), "expressions");

        json_object_foreach(json_object_get(ex, "custom"), key, val)
            expression(&ms, root, val, key, NULL, binds_v1);
        /* Specific presets (blinkLeft) before the ones they split (blink). */
        for (size_t p = 0; p < N(presets); p++) {
            val = json_object_get(json_object_get(ex, "preset"), presets[p].preset);
            if (val)
                expression(&ms, root, val, NULL, presets[p].preset, binds_v1);
        }
    } else if (version == VRMIN_0) {
        const json_t *groups =
            json_object_get(json_object_get(json_object_get(ext, "VRM"), "blendShapeMaster"), "blendShapeGroups");

        json_array_foreach(groups, i, val)
            if (is_arkit(json_string_value(json_object_get(val, "name"))))
                expression(&ms, root, val, json_string_value(json_object_get(val, "name")), NULL, binds_v0);
        for (size_t p = 0; p < N(presets); p++) {
            json_array_foreach(groups, i, val) {
                const char *pn = preset_from_vrm0(json_string_value(json_object_get(val, "presetName")));

                if (pn && strcmp(pn, presets[p].preset) == 0)
                    expression(&ms, root, val, NULL, pn, binds_v0);
            }
        }
    }
    *n = ms.n;
    return 0;
}
