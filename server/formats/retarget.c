#include "formats/retarget.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Side bones: the recording's name after "Left"/"Right", and ours after
 * "left"/"right". "Shoulder" is listed apart: it is the upper arm in rigs
 * that have an elbow joint, the collarbone elsewhere. */
static const char *const side_names[][2] = {
    {"Collar", "Shoulder"},
    {"Arm", "UpperArm"},       {"UpArm", "UpperArm"},     {"ForeArm", "LowerArm"},
    {"LowArm", "LowerArm"},    {"Elbow", "LowerArm"},     {"Hand", "Hand"},
    {"Wrist", "Hand"},         {"UpLeg", "UpperLeg"},     {"Hip", "UpperLeg"},
    {"Thigh", "UpperLeg"},     {"Leg", "LowerLeg"},       {"LowLeg", "LowerLeg"},
    {"Knee", "LowerLeg"},      {"Foot", "Foot"},          {"Ankle", "Foot"},
    {"ToeBase", "Toes"},       {"Toe", "Toes"},           {"Eye", "Eye"},
    {"HandThumb1", "ThumbMetacarpal"},    {"HandThumb2", "ThumbProximal"},
    {"HandThumb3", "ThumbDistal"},        {"HandIndex1", "IndexProximal"},
    {"HandIndex2", "IndexIntermediate"},  {"HandIndex3", "IndexDistal"},
    {"HandMiddle1", "MiddleProximal"},    {"HandMiddle2", "MiddleIntermediate"},
    {"HandMiddle3", "MiddleDistal"},      {"HandRing1", "RingProximal"},
    {"HandRing2", "RingIntermediate"},    {"HandRing3", "RingDistal"},
    {"HandPinky1", "LittleProximal"},     {"HandPinky2", "LittleIntermediate"},
    {"HandPinky3", "LittleDistal"},
};

static const char *const centre_names[][2] = {
    {"Hips", "hips"},   {"Spine", "spine"},          {"Spine1", "chest"},
    {"Chest", "chest"}, {"Spine2", "upperChest"},    {"Chest2", "upperChest"},
    {"Neck", "neck"},   {"Head", "head"},            {"Jaw", "jaw"},
};

/* What signing cannot do without. */
static const char *const needed[] = {"hips",         "leftUpperArm",  "leftLowerArm", "leftHand",
                                     "rightUpperArm", "rightLowerArm", "rightHand"};

#define N(a) (sizeof(a) / sizeof((a)[0]))

/* The name without a namespace ("mixamorig:Hips") or Mixamo's prefix. */
static const char *base_name(const char *name)
{
    const char *colon = strrchr(name, ':');

    if (colon)
        return colon + 1;
    if (strncasecmp(name, "mixamorig", 9) == 0)
        return name + 9 + (name[9] == '_');
    return name;
}

static int side_of(const char *name, const char **rest)
{
    if (strncasecmp(name, "Left", 4) == 0) {
        *rest = name + 4;
        return 1;
    }
    if (strncasecmp(name, "Right", 5) == 0) {
        *rest = name + 5;
        return -1;
    }
    return 0;
}

/* Our bone for recording joint `name`, or -1. */
static int map_name(const struct skel *s, const char *name, int elbow_rig)
{
    const char *base = base_name(name), *rest;
    char ours[SKEL_NAME_MAX];
    int side;

    side = side_of(base, &rest);
    /* Before our own names: "LeftShoulder" is one of them. */
    if (side && strcasecmp(rest, "Shoulder") == 0) {
        snprintf(ours, sizeof(ours), "%s%s", side > 0 ? "left" : "right",
                 elbow_rig ? "UpperArm" : "Shoulder");
        return skel_find(s, ours);
    }
    for (int i = 0; i < s->n; i++)
        if (strcasecmp(s->bones[i].name, base) == 0)
            return i;
    for (size_t k = 0; k < N(centre_names); k++)
        if (strcasecmp(base, centre_names[k][0]) == 0)
            return skel_find(s, centre_names[k][1]);
    if (!side)
        return -1;
    for (size_t k = 0; k < N(side_names); k++) {
        if (strcasecmp(rest, side_names[k][0]) == 0) {
            snprintf(ours, sizeof(ours), "%s%s", side > 0 ? "left" : "right", side_names[k][1]);
            return skel_find(s, ours);
        }
    }
    return -1;
}

int retarget_joint_bone(const struct skel *s, const char *name)
{
    return map_name(s, name, 0);
}

static int is_elbow_rig(const struct bvh *b)
{
    for (int j = 0; j < b->njoints; j++) {
        const char *rest;

        if (side_of(base_name(b->joints[j].name), &rest) && strcasecmp(rest, "Elbow") == 0)
            return 1;
    }
    return 0;
}

static void append(char *buf, size_t len, const char *sep, const char *word)
{
    size_t n = strlen(buf);

    if (n + 1 < len)
        snprintf(buf + n, len - n, "%s%s", n && sep ? sep : "", word);
}

/* src[i]: the recording's joint for our bone i, or -1; each joint maps to
 * one bone at most and the first joint of a name wins. */
static int map_joints(const struct bvh *b, const struct skel *s, int *src, char *err, size_t errlen)
{
    char missing[256] = "", unmapped[512] = "";
    int elbow = is_elbow_rig(b);

    for (int i = 0; i < s->n; i++)
        src[i] = -1;
    for (int j = 0; j < b->njoints; j++) {
        int i = map_name(s, b->joints[j].name, elbow);

        if (i >= 0 && src[i] < 0)
            src[i] = j;
        else
            append(unmapped, sizeof(unmapped), ", ", b->joints[j].name);
    }
    for (size_t k = 0; k < N(needed); k++) {
        int i = skel_find(s, needed[k]);

        if (i < 0 || src[i] < 0)
            append(missing, sizeof(missing), ", ", needed[k]);
    }
    if (!missing[0])
        return 0;
    snprintf(err, errlen, "the recording's joints do not map to the bones signing needs (%s); "
             "joints that match no bone: %s", missing, unmapped[0] ? unmapped : "none");
    return -EINVAL;
}

static int descends(const struct bvh *b, int j, int ancestor)
{
    while (j >= 0 && j != ancestor)
        j = b->joints[j].parent;
    return j == ancestor;
}

/* Adds to sums the rest positions of the nearest mapped bones below our
 * bone i (and of their joints in the recording) that hang below joint j. */
static void mapped_below(const struct bvh *b, const struct skel *s, const int *src, int i, int j,
                         const vec3 *ours, mat4 *theirs, vec3 sum_ours, vec3 sum_theirs, int *count)
{
    for (int c = i + 1; c < s->n; c++) {
        if (s->bones[c].parent != i)
            continue;
        if (src[c] < 0) {
            mapped_below(b, s, src, c, j, ours, theirs, sum_ours, sum_theirs, count);
        } else if (descends(b, src[c], j)) {
            glm_vec3_add(sum_ours, (float *)ours[c], sum_ours);
            glm_vec3_add(sum_theirs, theirs[src[c]][3], sum_theirs);
            (*count)++;
        }
    }
}

/* The shortest rotation taking direction a onto direction b. */
static void rotation_between(const vec3 a, const vec3 b, versor q)
{
    vec3 u, v, axis;
    float d;

    glm_vec3_normalize_to((float *)a, u);
    glm_vec3_normalize_to((float *)b, v);
    d = glm_vec3_dot(u, v);
    if (d < -0.999999f) {
        /* Opposite: half a turn about any axis across a. */
        glm_vec3_cross(u, fabsf(u[0]) < 0.9f ? (vec3){1, 0, 0} : (vec3){0, 1, 0}, axis);
        glm_quatv(q, GLM_PIf, axis);
        return;
    }
    glm_vec3_cross(u, v, axis);
    glm_quat_init(q, axis[0], axis[1], axis[2], 1.0f + d);
    glm_quat_normalize(q);
}

/* The rest-pose correction of our bone i: the rotation taking its T-pose
 * direction onto the direction of its joint in the recording's rest pose,
 * both measured to the bones below it that the recording also has (their
 * centroid), or else to the bone's tail and the joint's End Site or only
 * child. The root is left as it is: both face +Z. */
static void correction(const struct bvh *b, const struct skel *s, const int *src, int i,
                       const vec3 *ours, mat4 *theirs, versor q)
{
    const struct bvh_joint *j = &b->joints[src[i]];
    vec3 d_ours = {0, 0, 0}, d_theirs = {0, 0, 0};
    int count = 0, children = 0, child = -1;

    glm_quat_identity(q);
    if (s->bones[i].parent < 0)
        return;
    mapped_below(b, s, src, i, src[i], ours, theirs, d_ours, d_theirs, &count);
    if (count > 0) {
        glm_vec3_scale(d_ours, 1.0f / (float)count, d_ours);
        glm_vec3_scale(d_theirs, 1.0f / (float)count, d_theirs);
        glm_vec3_sub(d_ours, (float *)ours[i], d_ours);
        glm_vec3_sub(d_theirs, theirs[src[i]][3], d_theirs);
    } else {
        for (int k = src[i] + 1; k < b->njoints; k++)
            if (b->joints[k].parent == src[i]) {
                children++;
                child = k;
            }
        glm_vec3_copy((float *)s->bones[i].tail, d_ours);
        if (j->has_end && children == 0)
            glm_vec3_copy((float *)j->end, d_theirs);
        else if (children == 1)
            glm_vec3_copy((float *)b->joints[child].offset, d_theirs);
    }
    if (glm_vec3_norm(d_ours) > 1e-6f && glm_vec3_norm(d_theirs) > 1e-6f)
        rotation_between(d_ours, d_theirs, q);
}

struct frame_cache {
    int frame;
    versor *local; /* s->n local rotations of our bones */
};

/* Our bones' local rotations at the recording's frame f: a mapped bone
 * turns in the world as its joint does from the recording's rest (after
 * the rest correction); an unmapped one keeps its parent's orientation. */
static void source_frame(const struct bvh *b, const struct skel *s, const int *src,
                         const versor *corr, int f, mat4 *theirs, versor *local)
{
    mat4 world[SKEL_MAX_BONES];

    bvh_fk(b, f, theirs);
    for (int i = 0; i < s->n; i++) {
        int p = s->bones[i].parent;
        mat4 rot, inv, l;

        if (src[i] >= 0) {
            glm_mat4_copy(theirs[src[i]], rot);
            glm_vec4_copy((vec4){0, 0, 0, 1}, rot[3]);
            glm_quat_rotate(rot, (float *)corr[i], world[i]);
        } else {
            glm_mat4_copy(world[p], world[i]);
        }
        if (p < 0) {
            glm_mat4_copy(world[i], l);
        } else {
            glm_mat4_transpose_to(world[p], inv);
            glm_mat4_mul(inv, world[i], l);
        }
        glm_mat4_quat(l, local[i]);
    }
}

/* Frame f from the two-frame cache, computed into the slot that does not
 * hold frame `keep` when it is not there. */
static const versor *cached_frame(const struct bvh *b, const struct skel *s, const int *src,
                                  const versor *corr, int f, int keep, mat4 *theirs,
                                  struct frame_cache *c)
{
    int k;

    for (k = 0; k < 2; k++)
        if (c[k].frame == f)
            return (const versor *)c[k].local;
    k = c[0].frame == keep ? 1 : 0;
    source_frame(b, s, src, corr, f, theirs, c[k].local);
    c[k].frame = f;
    return (const versor *)c[k].local;
}

/* Angles in the bone's order, each brought within half a turn of the
 * previous frame's so that the clip has no 360-degree jumps. */
static void to_angles(const struct skel *s, int i, const versor q, const float *prev, float *out)
{
    mat4 m;

    glm_quat_mat4((float *)q, m);
    skel_euler_decompose(s->bones[i].order, m, out);
    for (int c = 0; prev && c < 3; c++) {
        while (out[c] - prev[c] > GLM_PIf)
            out[c] -= 2.0f * GLM_PIf;
        while (out[c] - prev[c] < -GLM_PIf)
            out[c] += 2.0f * GLM_PIf;
    }
}

static int resample(const struct bvh *b, const struct skel *s, const int *src, const versor *corr,
                    mat4 *theirs, struct motion *m)
{
    struct frame_cache cache[2] = {{-2, NULL}, {-2, NULL}};
    double duration = (b->nframes - 1) * b->frame_time;
    int nchan = 3 * s->n, rc = 0;

    m->fps = MOTION_FPS;
    m->nbones = s->n;
    /* Frame Time is written rounded (0.0333333): a count a thousandth of
     * a frame short of a whole one is the whole one. */
    m->nframes = (int)floor(duration * MOTION_FPS + 1e-3) + 1;
    m->frames = malloc(sizeof(float) * (size_t)m->nframes * (size_t)nchan);
    m->morphs = calloc(1, sizeof(float));
    cache[0].local = malloc(sizeof(versor) * (size_t)s->n);
    cache[1].local = malloc(sizeof(versor) * (size_t)s->n);
    if (!m->frames || !m->morphs || !cache[0].local || !cache[1].local) {
        rc = -ENOMEM;
        goto cleanup;
    }
    for (int k = 0; k < m->nframes; k++) {
        double u = k / (MOTION_FPS * b->frame_time);
        int f0 = (int)floor(u);
        float a = (float)(u - f0);
        const versor *q0, *q1;

        if (f0 >= b->nframes - 1) {
            f0 = b->nframes - 1;
            a = 0.0f;
        }
        q0 = cached_frame(b, s, src, corr, f0, -1, theirs, cache);
        q1 = a > 0.0f ? cached_frame(b, s, src, corr, f0 + 1, f0, theirs, cache) : q0;
        for (int i = 0; i < s->n; i++) {
            versor q, q1i;
            float *out = &m->frames[(size_t)k * nchan + 3 * i];

            /* Neighbouring frames are close: a normalised lerp in the
             * same hemisphere is the slerp to well within a frame. */
            glm_quat_copy((float *)q1[i], q1i);
            if (glm_quat_dot((float *)q0[i], q1i) < 0)
                glm_vec4_negate(q1i);
            glm_vec4_lerp((float *)q0[i], q1i, a, q);
            glm_quat_normalize(q);
            to_angles(s, i, q, k > 0 ? out - nchan : NULL, out);
        }
    }
cleanup:
    free(cache[0].local);
    free(cache[1].local);
    if (rc < 0)
        motion_free(m);
    return rc;
}

int retarget_bvh(const struct bvh *b, const struct skel *s, struct motion *m, int *driven,
                 char *err, size_t errlen)
{
    int src[SKEL_MAX_BONES];
    vec3 ours[SKEL_MAX_BONES];
    versor corr[SKEL_MAX_BONES];
    mat4 *theirs;
    int rc;

    memset(m, 0, sizeof(*m));
    if (b->njoints < 1 || b->nframes < 1 || skel_validate(s) < 0) {
        snprintf(err, errlen, "an empty recording or skeleton");
        return -EINVAL;
    }
    rc = map_joints(b, s, src, err, errlen);
    if (rc < 0)
        return rc;
    theirs = malloc(sizeof(mat4) * (size_t)b->njoints);
    if (!theirs)
        return -ENOMEM;
    skel_rest_positions(s, ours);
    bvh_fk(b, -1, theirs);
    for (int i = 0; i < s->n; i++) {
        if (src[i] >= 0)
            correction(b, s, src, i, ours, theirs, corr[i]);
        driven[i] = src[i] >= 0;
    }
    for (int i = s->n - 1; i > 0; i--)
        if (driven[i])
            driven[s->bones[i].parent] = 1;
    rc = resample(b, s, src, corr, theirs, m);
    free(theirs);
    return rc;
}
