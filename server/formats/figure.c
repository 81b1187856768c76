#include "formats/figure.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* Half the width of the band down the face's middle over which a one-sided
 * morph fades from one half to the other. */
#define SIDE_FADE 0.01f

static void flip(float *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        v[3 * i] = -v[3 * i], v[3 * i + 2] = -v[3 * i + 2];
}

/* Turns a figure that faces -Z (VRM 0.x's convention: its left hand on
 * -X) half round about Y, to face +Z. */
static void face_forward(struct figure *fg)
{
    int l = skel_find(&fg->def, "leftUpperArm"), r = skel_find(&fg->def, "rightUpperArm");
    struct mesh *m = &fg->m;

    if (fg->start[l][0] >= fg->start[r][0])
        return;
    flip(&fg->start[0][0], (size_t)fg->def.n);
    flip(m->pos, m->nverts);
    flip(m->nrm, m->nverts);
    for (int k = 0; k < m->nmorphs; k++)
        flip(&m->morph_pos[(size_t)k * 3 * fg->cap_verts], m->nverts);
}

/* The nearest bone of the default hierarchy above b that the figure has. */
static int present_parent(const struct figure *fg, int b)
{
    int p = fg->def.bones[b].parent;

    while (p >= 0 && !fg->present[p])
        p = fg->def.bones[p].parent;
    return p;
}

/* The default skeleton's child of b that b's tail points at (its start
 * within a quarter of the tail's length of the tail's end), or -1. */
static int main_child(const struct skel *def, const vec3 *rest, int b)
{
    vec3 end;
    float best = 0.25f * glm_vec3_norm((float *)def->bones[b].tail);
    int found = -1;

    glm_vec3_add((float *)rest[b], (float *)def->bones[b].tail, end);
    for (int c = b + 1; c < def->n; c++) {
        float dist = glm_vec3_distance(end, (float *)rest[c]);

        if (def->bones[c].parent == b && dist < best) {
            best = dist;
            found = c;
        }
    }
    return found;
}

/* The first bone down b's main chain that the figure has, or -1. */
static int chain_child(const struct figure *fg, const vec3 *rest, int b)
{
    for (int c = main_child(&fg->def, rest, b); c >= 0; c = main_child(&fg->def, rest, c))
        if (fg->present[c])
            return c;
    return -1;
}

/* Whether bone b is one the T-pose straightens: the arm and the four
 * fingers (the thumb keeps its own rest direction, which differs from
 * figure to figure). */
static int straightened(const char *name)
{
    static const char *const parts[] = {"UpperArm", "LowerArm", "Hand", "Index", "Middle", "Ring", "Little"};
    const char *rest = strncmp(name, "left", 4) == 0 ? name + 4 : strncmp(name, "right", 5) == 0 ? name + 5 : NULL;

    for (size_t i = 0; rest && i < sizeof(parts) / sizeof(parts[0]); i++)
        if (strncmp(rest, parts[i], strlen(parts[i])) == 0)
            return 1;
    return 0;
}

/* The rotation about axis (unit) that turns a, seen across the axis, onto
 * b seen across it (identity when either lies along it). */
static void roll_onto(const vec3 axis, const vec3 a, const vec3 b, mat4 out)
{
    vec3 pa, pb, c;

    glm_vec3_copy((float *)a, pa);
    glm_vec3_copy((float *)b, pb);
    glm_vec3_muladds((float *)axis, -glm_vec3_dot(pa, (float *)axis), pa);
    glm_vec3_muladds((float *)axis, -glm_vec3_dot(pb, (float *)axis), pb);
    glm_mat4_identity(out);
    if (glm_vec3_norm(pa) < 1e-9f || glm_vec3_norm(pb) < 1e-9f)
        return;
    glm_vec3_cross(pa, pb, c);
    glm_rotate_make(out, atan2f(glm_vec3_dot(c, (float *)axis), glm_vec3_dot(pa, pb)), (float *)axis);
}

/* Re-poses the figure into the T-pose: each straightened bone turned
 * about its start so that it points to its next joint as the default
 * skeleton's does (along +-X), the hand also rolled so that the line across
 * its knuckles lies as the default's (palm down); its children and its skin
 * turn with it. corr[b] is bone b's world correction. */
static void t_pose(struct figure *fg, const vec3 *rest)
{
    mat4 corr[SKEL_MAX_BONES];
    struct mesh *m = &fg->m;
    vec3 moved[SKEL_MAX_BONES];

    for (int b = 0; b < fg->def.n; b++) {
        int p = present_parent(fg, b), c = chain_child(fg, rest, b);
        const char *name = fg->def.bones[b].name;
        vec3 pivot, dir, want;
        versor q;
        mat4 r;

        if (p >= 0)
            glm_mat4_copy(corr[p], corr[b]);
        else
            glm_mat4_identity(corr[b]);
        if (!fg->present[b])
            continue;
        glm_mat4_mulv3(corr[b], fg->start[b], 1.0f, pivot);
        glm_vec3_copy(pivot, moved[b]);
        if (!straightened(name) || c < 0)
            continue;
        glm_mat4_mulv3(corr[b], fg->start[c], 1.0f, dir);
        glm_vec3_sub(dir, pivot, dir);
        glm_vec3_sub((float *)rest[c], (float *)rest[b], want);
        if (glm_vec3_norm(dir) < 1e-6f)
            continue;
        glm_vec3_normalize(dir);
        glm_vec3_normalize(want);
        glm_quat_from_vecs(dir, want, q);
        glm_quat_mat4(q, r);
        if (strstr(name, "Hand")) {
            int ix = skel_find(&fg->def, name[0] == 'l' ? "leftIndexProximal" : "rightIndexProximal");
            int li = skel_find(&fg->def, name[0] == 'l' ? "leftLittleProximal" : "rightLittleProximal");
            vec3 a, da;
            mat4 roll;

            glm_vec3_sub(fg->start[ix], fg->start[li], a);
            glm_mat4_mulv3(corr[b], a, 0.0f, a);
            glm_mat4_mulv3(r, a, 0.0f, a);
            glm_vec3_sub((float *)rest[ix], (float *)rest[li], da);
            roll_onto(want, a, da, roll);
            glm_mat4_mul(roll, r, r);
        }
        {
            mat4 t, ti;

            glm_translate_make(t, pivot);
            glm_translate_make(ti, (vec3){-pivot[0], -pivot[1], -pivot[2]});
            glm_mat4_mul(t, r, t);
            glm_mat4_mul(t, ti, t);
            glm_mat4_mul(t, corr[b], corr[b]);
        }
    }
    for (int b = 0; b < fg->def.n; b++)
        if (fg->present[b])
            glm_vec3_copy(moved[b], fg->start[b]);
    for (uint32_t i = 0; i < m->nverts; i++) {
        vec3 p = {0, 0, 0}, n = {0, 0, 0}, q;

        for (int k = 0; k < 4; k++) {
            float w = m->weights[4 * i + k];

            if (w <= 0.0f)
                continue;
            glm_mat4_mulv3(corr[m->joints[4 * i + k]], &m->pos[3 * i], 1.0f, q);
            glm_vec3_muladds(q, w, p);
            glm_mat4_mulv3(corr[m->joints[4 * i + k]], &m->nrm[3 * i], 0.0f, q);
            glm_vec3_muladds(q, w, n);
        }
        glm_vec3_copy(p, &m->pos[3 * i]);
        glm_vec3_normalize_to(n, &m->nrm[3 * i]);
        for (int k = 0; k < m->nmorphs; k++) {
            float *dp = &m->morph_pos[(size_t)k * 3 * fg->cap_verts + 3 * i];
            vec3 sum = {0, 0, 0};

            for (int j = 0; j < 4; j++) {
                if (m->weights[4 * i + j] <= 0.0f)
                    continue;
                glm_mat4_mulv3(corr[m->joints[4 * i + j]], dp, 0.0f, q);
                glm_vec3_muladds(q, m->weights[4 * i + j], sum);
            }
            glm_vec3_copy(sum, dp);
        }
    }
}

/* --- the skeleton --------------------------------------------------------- */

/* Eyes the file lacks, placed on the head as the default skeleton has
 * them, scaled by the figure's height from hips to head. */
static void place_eyes(struct figure *fg, const vec3 *rest)
{
    int head = skel_find(&fg->def, "head"), hips = 0;
    float s = (fg->start[head][1] - fg->start[hips][1]) / (rest[head][1] - rest[hips][1]);

    for (int b = 0; b < fg->def.n; b++) {
        vec3 off;

        if (fg->present[b] || !strstr(fg->def.bones[b].name, "Eye"))
            continue;
        glm_vec3_sub((float *)rest[b], (float *)rest[head], off);
        glm_vec3_scale(off, s, off);
        glm_vec3_add(fg->start[head], off, fg->start[b]);
        fg->present[b] = 1;
    }
}

/* Finger joints the file lacks (VRM makes a finger's Intermediate and
 * Distal optional: a two- or one-jointed finger), placed down the finger
 * from the joint above, the default's segment scaled as that joint's own
 * is. They have no skin: the finger's stays on the joints the file has.
 * The default order puts a parent first, so an Intermediate is placed
 * before its Distal. */
static void place_finger_ends(struct figure *fg, const vec3 *rest)
{
    for (int b = 0; b < fg->def.n; b++) {
        const char *name = fg->def.bones[b].name;
        int p = fg->def.bones[b].parent, pp = p >= 0 ? fg->def.bones[p].parent : -1;
        float had, len;
        vec3 dir;

        if (fg->present[b] || (!strstr(name, "Intermediate") && !strstr(name, "Distal")) || pp < 0 ||
            !fg->present[p] || !fg->present[pp])
            continue;
        glm_vec3_sub(fg->start[p], fg->start[pp], dir);
        had = glm_vec3_norm(dir);
        len = glm_vec3_distance((float *)rest[b], (float *)rest[p]);
        if (had < 1e-6f)
            glm_vec3_sub((float *)rest[b], (float *)rest[p], dir);
        else
            glm_vec3_scale(dir, len / glm_vec3_distance((float *)rest[p], (float *)rest[pp]), dir);
        glm_vec3_add(fg->start[p], dir, fg->start[b]);
        fg->present[b] = 1;
    }
}

static int refuse(struct gltf_fault *f, const char *fmt, float x)
{
    snprintf(f->field, sizeof(f->field), "nodes");
    snprintf(f->message, sizeof(f->message), fmt, (double)x);
    return -EINVAL;
}

/* Puts the feet on Y = 0 and the hips over the origin; checks the figure
 * stands up and is a person's size in metres. */
static int ground(struct figure *fg, struct gltf_fault *f)
{
    struct mesh *m = &fg->m;
    float lo = INFINITY, hi = -INFINITY;
    int head = skel_find(&fg->def, "head");
    vec3 shift;

    for (uint32_t i = 0; i < m->nverts; i++) {
        lo = fminf(lo, m->pos[3 * i + 1]);
        hi = fmaxf(hi, m->pos[3 * i + 1]);
    }
    if (!(fg->start[head][1] > fg->start[0][1]))
        return refuse(f, "the figure's head is not above its hips: it does not stand up along +Y", 0);
    if (!(hi - lo >= 0.3f && hi - lo <= 3.0f))
        return refuse(f, "the figure is %.3g m tall; a humanoid in metres is 0.3 to 3 m", hi - lo);
    /* A figure already standing on the floor (its soles within a
     * centimetre of it) is left at its height. */
    shift[0] = -fg->start[0][0];
    shift[1] = fabsf(lo) > 0.01f ? -lo : 0.0f;
    shift[2] = -fg->start[0][2];
    for (int b = 0; b < fg->def.n; b++)
        glm_vec3_add(fg->start[b], shift, fg->start[b]);
    for (uint32_t i = 0; i < m->nverts; i++)
        glm_vec3_add(&m->pos[3 * i], shift, &m->pos[3 * i]);
    return 0;
}

/* A one-sided morph keeps its deltas on its own half of the face. */
static void split_sides(struct figure *fg)
{
    struct mesh *m = &fg->m;

    for (int k = 0; k < fg->nmorphs; k++) {
        float side = (float)fg->morphs[k].side;

        if (side == 0.0f)
            continue;
        for (uint32_t i = 0; i < m->nverts; i++) {
            float t = glm_clamp(0.5f + side * m->pos[3 * i] / (2.0f * SIDE_FADE), 0.0f, 1.0f);

            glm_vec3_scale(&m->morph_pos[(size_t)k * 3 * fg->cap_verts + 3 * i], t,
                           &m->morph_pos[(size_t)k * 3 * fg->cap_verts + 3 * i]);
        }
    }
}

/* The tail of a bone at the end of a chain: for the head and the
 * fingers' ends, along the default tail's direction as far as the skin
 * bound to the bone reaches (the crown, the fingertip), as body.c and
 * hand.c read them; else (or with no such skin) the default tail scaled.
 * The jaw's skin blends into the head's and a shoe passes the toes, so
 * theirs are not measured. */
static void leaf_tail(const struct figure *fg, int b, float scale, vec3 out)
{
    const struct mesh *m = &fg->m;
    const float *def = fg->def.bones[b].tail;
    float len = glm_vec3_norm((float *)def), reach = 0.0f;
    int measured = strcmp(fg->def.bones[b].name, "head") == 0;
    vec3 dir;

    glm_vec3_normalize_to((float *)def, dir);
    for (uint32_t i = 0; i < m->nverts && (measured || strstr(fg->def.bones[b].name, "Distal")); i++) {
        vec3 off;

        if (m->joints[4 * i] != b || m->weights[4 * i] < 0.5f)
            continue;
        glm_vec3_sub(&m->pos[3 * i], (float *)fg->start[b], off);
        reach = fmaxf(reach, glm_vec3_dot(off, dir));
    }
    if (reach < 0.2f * len * scale)
        reach = len * scale;
    glm_vec3_scale(dir, reach, out);
}

/* The skeleton of the present bones in the default order, and the mesh's
 * joints renumbered to it. */
static int build_skel(struct figure *fg, const vec3 *rest, struct skel *out)
{
    int index[SKEL_MAX_BONES], head = skel_find(&fg->def, "head");
    float scale = (fg->start[head][1] - fg->start[0][1]) / (rest[head][1] - rest[0][1]);
    struct mesh *m = &fg->m;

    memset(out, 0, sizeof(*out));
    for (int b = 0; b < fg->def.n; b++) {
        struct skel_bone *o = &out->bones[out->n];
        int p = present_parent(fg, b), c = chain_child(fg, rest, b);

        index[b] = -1;
        if (!fg->present[b])
            continue;
        *o = fg->def.bones[b];
        o->parent = p >= 0 ? index[p] : -1;
        if (p >= 0)
            glm_vec3_sub(fg->start[b], fg->start[p], o->offset);
        else
            glm_vec3_copy(fg->start[b], o->offset);
        if (c >= 0)
            glm_vec3_sub(fg->start[c], fg->start[b], o->tail);
        else
            leaf_tail(fg, b, scale, o->tail);
        index[b] = out->n++;
    }
    for (size_t i = 0; i < 4 * (size_t)m->nverts; i++)
        m->joints[i] = (uint8_t)(index[m->joints[i]] >= 0 ? index[m->joints[i]] : 0);
    return skel_validate(out);
}

int figure_conform(struct figure *fg, struct skel *out, struct gltf_fault *fault)
{
    vec3 rest[SKEL_MAX_BONES];
    int rc;

    skel_rest_positions(&fg->def, rest);
    face_forward(fg);
    place_eyes(fg, rest);
    place_finger_ends(fg, rest);
    t_pose(fg, rest);
    rc = ground(fg, fault);
    if (rc < 0)
        return rc;
    split_sides(fg);
    rc = build_skel(fg, rest, out);
    if (rc < 0) {
        snprintf(fault->field, sizeof(fault->field), "nodes");
        snprintf(fault->message, sizeof(fault->message), "the human bones do not make a skeleton");
    }
    return rc;
}
