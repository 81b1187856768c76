#include "formats/vrm.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

/* VRM 1.0's humanoid bones (humanoid.md), the ones marked required first. */
static const char *const required[] = {
    "hips",         "spine",        "head",         "leftUpperLeg", "leftLowerLeg",
    "leftFoot",     "rightUpperLeg", "rightLowerLeg", "rightFoot",   "leftUpperArm",
    "leftLowerArm", "leftHand",     "rightUpperArm", "rightLowerArm", "rightHand",
};

static const char *const optional[] = {
    "chest", "upperChest", "neck", "leftEye", "rightEye", "jaw", "leftToes", "rightToes",
    "leftShoulder", "rightShoulder",
};

static const char *const fingers[] = {
    "ThumbMetacarpal",   "ThumbProximal",    "ThumbDistal",      "IndexProximal",
    "IndexIntermediate", "IndexDistal",      "MiddleProximal",   "MiddleIntermediate",
    "MiddleDistal",      "RingProximal",     "RingIntermediate", "RingDistal",
    "LittleProximal",    "LittleIntermediate", "LittleDistal",
};

#define N(a) (sizeof(a) / sizeof((a)[0]))

static int is_vrm_bone(const char *name)
{
    for (size_t i = 0; i < N(required); i++)
        if (strcmp(name, required[i]) == 0)
            return 1;
    for (size_t i = 0; i < N(optional); i++)
        if (strcmp(name, optional[i]) == 0)
            return 1;
    for (size_t i = 0; i < N(fingers); i++) {
        const char *f = fingers[i];

        if ((strncmp(name, "left", 4) == 0 && strcmp(name + 4, f) == 0) ||
            (strncmp(name, "right", 5) == 0 && strcmp(name + 5, f) == 0))
            return 1;
    }
    return 0;
}

/* A VRM preset expression as a blend of ARKit morph targets. ARKit's
 * "Left" is the face's own left, as VRM's blinkLeft is. Visemes: aa is the
 * open jaw, ou the pucker, oh the funnel with the jaw a little open, ih and
 * ee the spread lips (ARKit's mouthStretch is not on the avatar, so the
 * smile's corners stand in). */
struct bind {
    const char *morph;
    double weight;
};

static const struct preset {
    const char *name;
    struct bind binds[5];
} presets[] = {
    {"aa", {{"jawOpen", 1.0}}},
    {"ih", {{"jawOpen", 0.25}, {"mouthSmileLeft", 0.5}, {"mouthSmileRight", 0.5}}},
    {"ou", {{"mouthPucker", 1.0}}},
    {"ee", {{"jawOpen", 0.15}, {"mouthSmileLeft", 0.8}, {"mouthSmileRight", 0.8}}},
    {"oh", {{"mouthFunnel", 1.0}, {"jawOpen", 0.4}}},
    {"blink", {{"eyeBlinkLeft", 1.0}, {"eyeBlinkRight", 1.0}}},
    {"blinkLeft", {{"eyeBlinkLeft", 1.0}}},
    {"blinkRight", {{"eyeBlinkRight", 1.0}}},
    {"happy", {{"mouthSmileLeft", 1.0}, {"mouthSmileRight", 1.0}, {"cheekSquintLeft", 0.5},
               {"cheekSquintRight", 0.5}}},
    {"angry", {{"browDownLeft", 1.0}, {"browDownRight", 1.0}, {"mouthFrownLeft", 0.5},
               {"mouthFrownRight", 0.5}}},
    {"sad", {{"browInnerUp", 1.0}, {"mouthFrownLeft", 1.0}, {"mouthFrownRight", 1.0}}},
    {"relaxed", {{"eyeSquintLeft", 0.3}, {"eyeSquintRight", 0.3}, {"mouthSmileLeft", 0.3},
                 {"mouthSmileRight", 0.3}}},
    {"surprised", {{"browInnerUp", 1.0}, {"browOuterUpLeft", 1.0}, {"browOuterUpRight", 1.0},
                   {"eyeWideLeft", 1.0}, {"eyeWideRight", 1.0}}},
};

static int find_morph(const struct mesh *m, const char *name)
{
    for (int i = 0; i < m->nmorphs; i++)
        if (strncmp(m->morph_names[i], name, MESH_MORPH_NAME_MAX) == 0)
            return i;
    return -1;
}

/* One expression (binds on the mesh node's morph targets) under `name` in
 * `group`. The binds array must hold at least one bind. */
static int put_expression(json_t *group, const char *name, json_t *binds)
{
    json_t *e = json_pack("{s:o, s:b, s:s, s:s, s:s}", "morphTargetBinds", binds, "isBinary", 0,
                          "overrideBlink", "none", "overrideLookAt", "none", "overrideMouth",
                          "none");

    return e && json_object_set_new(group, name, e) == 0 ? 0 : -ENOMEM;
}

static json_t *bind_json(int node, int index, double weight)
{
    return json_pack("{s:i, s:i, s:f}", "node", node, "index", index, "weight", weight);
}

/* Presets whose morphs the avatar has (a preset with none is left out),
 * and one custom expression per morph. */
static json_t *expressions(const struct mesh *m, int mesh_node)
{
    json_t *preset = json_object(), *custom = json_object();
    int err = preset && custom ? 0 : -ENOMEM;

    for (size_t p = 0; !err && p < N(presets); p++) {
        json_t *binds = json_array();

        for (size_t b = 0; binds && b < N(presets[p].binds) && presets[p].binds[b].morph; b++) {
            int i = find_morph(m, presets[p].binds[b].morph);

            if (i >= 0)
                json_array_append_new(binds, bind_json(mesh_node, i, presets[p].binds[b].weight));
        }
        if (!binds)
            err = -ENOMEM;
        else if (json_array_size(binds) == 0)
            json_decref(binds);
        else
            err = put_expression(preset, presets[p].name, binds);
    }
    for (int i = 0; !err && i < m->nmorphs; i++) {
        char name[MESH_MORPH_NAME_MAX + 1];

        snprintf(name, sizeof(name), "%.*s", MESH_MORPH_NAME_MAX, m->morph_names[i]);
        err = put_expression(custom, name, json_pack("[o]", bind_json(mesh_node, i, 1.0)));
    }
    if (!err)
        return json_pack("{s:o, s:o}", "preset", preset, "custom", custom);
    json_decref(preset);
    json_decref(custom);
    return NULL;
}

/* The licence fields (VRM 1.0 meta): the generated avatar is the
 * project's own work, free to use, change and pass on. */
static json_t *meta(const struct avatar *a)
{
    return json_pack("{s:s%, s:s, s:[s], s:s, s:s, s:s, s:b, s:b, s:b, s:b, s:s, s:b, s:s}",
                     "name", a->name, strnlen(a->name, AVATAR_NAME_MAX), "version", ZHEST_VERSION,
                     "authors", "zhest", "licenseUrl", "https://vrm.dev/licenses/1.0/",
                     "avatarPermission", "everyone", "commercialUsage", "corporation",
                     "allowExcessivelyViolentUsage", 0, "allowExcessivelySexualUsage", 0,
                     "allowPoliticalOrReligiousUsage", 0, "allowAntisocialOrHateUsage", 0,
                     "creditNotation", "unnecessary", "allowRedistribution", 1, "modification",
                     "allowModificationRedistribution");
}

int vrm_human_bones(const struct skel *s, json_t **out)
{
    json_t *bones = json_object();

    if (!bones)
        return -ENOMEM;
    for (size_t i = 0; i < N(required); i++) {
        if (skel_find(s, required[i]) < 0) {
            json_decref(bones);
            return -ENOENT;
        }
    }
    for (int i = 0; i < s->n; i++) {
        const char *name = s->bones[i].name;

        if (is_vrm_bone(name) && json_object_set_new(bones, name, json_pack("{s:i}", "node", i))) {
            json_decref(bones);
            return -ENOMEM;
        }
    }
    *out = bones;
    return 0;
}

int vrm_extension(const struct avatar *a, int mesh_node, json_t **out)
{
    json_t *bones, *vrm;
    int rc = vrm_human_bones(&a->skel, &bones);

    if (rc < 0)
        return rc;
    vrm = json_pack("{s:s, s:o, s:{s:o}, s:o}", "specVersion", "1.0", "meta", meta(a), "humanoid",
                    "humanBones", bones, "expressions", expressions(&a->mesh, mesh_node));
    if (!vrm)
        return -ENOMEM;
    *out = vrm;
    return 0;
}
