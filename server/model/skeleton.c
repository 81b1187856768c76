#include "model/skeleton.h"

#include <errno.h>
#include <math.h>
#include <string.h>

static const char *order_names[] = {NULL, "XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

int skel_order_parse(const char *s, int *order)
{
    if (!s)
        return -EINVAL;
    for (int i = SKEL_XYZ; i <= SKEL_ZYX; i++) {
        if (strcmp(s, order_names[i]) == 0) {
            *order = i;
            return 0;
        }
    }
    return -EINVAL;
}

const char *skel_order_name(int order)
{
    if (order < SKEL_XYZ || order > SKEL_ZYX)
        return NULL;
    return order_names[order];
}

int skel_euler(int order, const vec3 angles, mat4 out)
{
    static const glm_euler_seq seq[] = {0, GLM_EULER_XYZ, GLM_EULER_XZY, GLM_EULER_YXZ,
                                        GLM_EULER_YZX, GLM_EULER_ZXY, GLM_EULER_ZYX};
    vec3 a;

    if (order < SKEL_XYZ || order > SKEL_ZYX)
        return -EINVAL;
    glm_vec3_copy((float *)angles, a);
    glm_euler_by_order(a, seq[order], out);
    return 0;
}

/* The axes of each order: R = R_axis[0] * R_axis[1] * R_axis[2]. */
static const int order_axes[7][3] = {{0, 0, 0}, {0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                     {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

int skel_euler_decompose(int order, const mat4 m, vec3 angles)
{
    int i, j, k;
    float s, sb;
    vec3 out;

    if (order < SKEL_XYZ || order > SKEL_ZYX)
        return -EINVAL;
    i = order_axes[order][0];
    j = order_axes[order][1];
    k = order_axes[order][2];
    /* +1 for an even permutation of (x, y, z), -1 for an odd one. */
    s = ((j - i + 3) % 3 == 1) ? 1.0f : -1.0f;
#define R(r, c) (m[c][r]) /* cglm is column-major */
    sb = glm_clamp(s * R(i, k), -1.0f, 1.0f);
    out[j] = asinf(sb);
    if (fabsf(sb) < 0.99999f) {
        out[i] = atan2f(-s * R(j, k), R(k, k));
        out[k] = atan2f(-s * R(i, j), R(i, i));
    } else {
        out[i] = atan2f(s * R(k, j), R(j, j));
        out[k] = 0.0f;
    }
#undef R
    glm_vec3_copy(out, angles);
    return 0;
}

/* One row of the default skeleton: the bone's start in world space at rest
 * (metres), its parent's name and its tail. Offsets follow from the starts,
 * so the proportions are written once, in the frame a person measures in. */
struct bone_def {
    const char *name;
    const char *parent;
    float start[3];
    float tail[3];
};

/* Left side only; the right side mirrors x. Adult, about 1.70 m. */
static const struct bone_def body[] = {
    {"hips", NULL, {0, 0.95f, 0}, {0, 0.10f, 0}},
    {"spine", "hips", {0, 1.05f, 0}, {0, 0.12f, 0}},
    {"chest", "spine", {0, 1.17f, 0}, {0, 0.12f, 0}},
    {"upperChest", "chest", {0, 1.29f, 0}, {0, 0.14f, 0}},
    {"neck", "upperChest", {0, 1.43f, 0.0f}, {0, 0.09f, 0}},
    {"head", "neck", {0, 1.52f, 0.0f}, {0, 0.18f, 0}},
    {"jaw", "head", {0, 1.555f, 0.03f}, {0, -0.06f, 0.075f}},
};

static const struct bone_def side[] = {
    {"Eye", "head", {0.032f, 1.605f, 0.08f}, {0, 0, 0.02f}},
    {"Shoulder", "upperChest", {0.025f, 1.405f, 0}, {0.155f, 0.015f, 0}},
    {"UpperArm", "Shoulder", {0.18f, 1.42f, 0}, {0.28f, 0, 0}},
    {"LowerArm", "UpperArm", {0.46f, 1.42f, 0}, {0.25f, 0, 0}},
    {"Hand", "LowerArm", {0.71f, 1.42f, 0}, {0.09f, 0, 0}},
    {"ThumbMetacarpal", "Hand", {0.725f, 1.41f, 0.022f}, {0.032f, -0.008f, 0.028f}},
    {"ThumbProximal", "ThumbMetacarpal", {0.757f, 1.402f, 0.05f}, {0.024f, -0.004f, 0.018f}},
    {"ThumbDistal", "ThumbProximal", {0.781f, 1.398f, 0.068f}, {0.022f, -0.002f, 0.014f}},
    {"IndexProximal", "Hand", {0.798f, 1.42f, 0.03f}, {0.042f, 0, 0}},
    {"IndexIntermediate", "IndexProximal", {0.84f, 1.42f, 0.03f}, {0.025f, 0, 0}},
    {"IndexDistal", "IndexIntermediate", {0.865f, 1.42f, 0.03f}, {0.021f, 0, 0}},
    {"MiddleProximal", "Hand", {0.802f, 1.42f, 0.01f}, {0.046f, 0, 0}},
    {"MiddleIntermediate", "MiddleProximal", {0.848f, 1.42f, 0.01f}, {0.029f, 0, 0}},
    {"MiddleDistal", "MiddleIntermediate", {0.877f, 1.42f, 0.01f}, {0.023f, 0, 0}},
    {"RingProximal", "Hand", {0.797f, 1.42f, -0.01f}, {0.043f, 0, 0}},
    {"RingIntermediate", "RingProximal", {0.84f, 1.42f, -0.01f}, {0.027f, 0, 0}},
    {"RingDistal", "RingIntermediate", {0.867f, 1.42f, -0.01f}, {0.022f, 0, 0}},
    {"LittleProximal", "Hand", {0.789f, 1.42f, -0.028f}, {0.033f, 0, 0}},
    {"LittleIntermediate", "LittleProximal", {0.822f, 1.42f, -0.028f}, {0.02f, 0, 0}},
    {"LittleDistal", "LittleIntermediate", {0.842f, 1.42f, -0.028f}, {0.019f, 0, 0}},
    {"UpperLeg", "hips", {0.09f, 0.92f, 0}, {0, -0.42f, 0}},
    {"LowerLeg", "UpperLeg", {0.09f, 0.50f, 0}, {0, -0.42f, 0}},
    {"Foot", "LowerLeg", {0.09f, 0.08f, 0}, {0, -0.05f, 0.12f}},
    {"Toes", "Foot", {0.09f, 0.03f, 0.12f}, {0, 0, 0.06f}},
};

static void side_name(char *out, const char *prefix, const char *name)
{
    size_t n = strlen(prefix);

    memcpy(out, prefix, n);
    strncpy(out + n, name, SKEL_NAME_MAX - n - 1);
    out[SKEL_NAME_MAX - 1] = '\0';
}

/* Appends one bone whose rest start is `start` in world space. */
static void add_bone(struct skel *s, const char *name, const char *parent, const float *start,
                     const float *tail, vec3 *starts)
{
    struct skel_bone *b = &s->bones[s->n];

    strncpy(b->name, name, SKEL_NAME_MAX - 1);
    b->name[SKEL_NAME_MAX - 1] = '\0';
    b->parent = parent ? skel_find(s, parent) : -1;
    glm_vec3_copy((float *)start, starts[s->n]);
    if (b->parent < 0)
        glm_vec3_copy((float *)start, b->offset);
    else
        glm_vec3_sub((float *)start, starts[b->parent], b->offset);
    glm_vec3_copy((float *)tail, b->tail);
    b->order = strstr(name, "LowerArm") ? SKEL_FOREARM_ORDER : SKEL_DEFAULT_ORDER;
    s->n++;
}

static void add_side(struct skel *s, const char *prefix, float sign, vec3 *starts)
{
    char name[SKEL_NAME_MAX], parent[SKEL_NAME_MAX];

    for (size_t i = 0; i < sizeof(side) / sizeof(side[0]); i++) {
        const struct bone_def *d = &side[i];
        float start[3] = {sign * d->start[0], d->start[1], d->start[2]};
        float tail[3] = {sign * d->tail[0], d->tail[1], d->tail[2]};
        const char *p = d->parent;

        side_name(name, prefix, d->name);
        /* Parents named in lower case are shared bones, not per-side ones. */
        if (p[0] >= 'A' && p[0] <= 'Z') {
            side_name(parent, prefix, p);
            p = parent;
        }
        add_bone(s, name, p, start, tail, starts);
    }
}

int skel_default(struct skel *s)
{
    vec3 starts[SKEL_MAX_BONES];

    memset(s, 0, sizeof(*s));
    for (size_t i = 0; i < sizeof(body) / sizeof(body[0]); i++)
        add_bone(s, body[i].name, body[i].parent, body[i].start, body[i].tail, starts);
    add_side(s, "left", 1.0f, starts);
    add_side(s, "right", -1.0f, starts);
    return 0;
}

int skel_find(const struct skel *s, const char *name)
{
    for (int i = 0; i < s->n; i++)
        if (strcmp(s->bones[i].name, name) == 0)
            return i;
    return -1;
}

int skel_validate(const struct skel *s)
{
    if (s->n <= 0 || s->n > SKEL_MAX_BONES)
        return -EINVAL;
    for (int i = 0; i < s->n; i++) {
        const struct skel_bone *b = &s->bones[i];

        if (b->parent >= i || (b->parent < 0 && i != 0) || b->parent < -1)
            return -EINVAL;
        if (!skel_order_name(b->order) || b->name[0] == '\0')
            return -EINVAL;
        for (int j = 0; j < i; j++)
            if (strcmp(s->bones[j].name, b->name) == 0)
                return -EINVAL;
    }
    return 0;
}

int skel_fk(const struct skel *s, const float *angles, mat4 *global)
{
    for (int i = 0; i < s->n; i++) {
        const struct skel_bone *b = &s->bones[i];
        mat4 local, rot;

        glm_translate_make(local, (float *)b->offset);
        if (angles) {
            if (skel_euler(b->order, &angles[3 * i], rot) < 0)
                return -EINVAL;
            glm_mat4_mul(local, rot, local);
        }
        if (b->parent < 0)
            glm_mat4_copy(local, global[i]);
        else
            glm_mat4_mul(global[b->parent], local, global[i]);
    }
    return 0;
}

void skel_bone_start(const mat4 *global, int i, vec3 out)
{
    glm_vec3_copy((float *)global[i][3], out);
}

void skel_bone_end(const struct skel *s, const mat4 *global, int i, vec3 out)
{
    glm_mat4_mulv3((vec4 *)global[i], (float *)s->bones[i].tail, 1.0f, out);
}

void skel_rest_positions(const struct skel *s, vec3 *out)
{
    for (int i = 0; i < s->n; i++) {
        const struct skel_bone *b = &s->bones[i];

        if (b->parent < 0)
            glm_vec3_copy((float *)b->offset, out[i]);
        else
            glm_vec3_add(out[b->parent], (float *)b->offset, out[i]);
    }
}
