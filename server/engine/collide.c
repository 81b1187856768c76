/* collide: capsule-capsule penetration of the part pairs a transition can
 * get wrong, with the body's parts fitted to its skin (collide.h). */
#include "engine/collide.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The hand group of one side: the bones that can be driven into the body
 * or the other hand by a straight interpolation of joint angles. */
static const char *const hand_group[] = {
    "LowerArm",          "Hand",
    "ThumbMetacarpal",   "ThumbProximal",     "ThumbDistal",
    "IndexProximal",     "IndexIntermediate", "IndexDistal",
    "MiddleProximal",    "MiddleIntermediate", "MiddleDistal",
    "RingProximal",      "RingIntermediate",  "RingDistal",
    "LittleProximal",    "LittleIntermediate", "LittleDistal",
};
#define HAND_GROUP_N ((int)(sizeof(hand_group) / sizeof(hand_group[0])))

/* What the hands must not pass through, and how each bone's skin is
 * fitted: `flat` parts are cylinders spanning the bone from end to end (the
 * torso and neck stack into one body), round ones capsules over the skin's
 * own along range (the head); `twin` lets a wide and shallow (or narrow and
 * deep) skin have two cores side by side; the jaw is its own bone's
 * segment, so its round end is the chin. */
static const struct {
    const char *name;
    int flat, twin, along_skin, optional; /* optional: VRM's, a skeleton may lack it */
} body_bones[] = {{"hips", 1, 1, 0, 0}, {"spine", 1, 1, 0, 0}, {"chest", 1, 1, 0, 0},
                  {"upperChest", 1, 1, 0, 1}, {"neck", 1, 0, 0, 0}, {"head", 0, 1, 1, 0},
                  {"jaw", 0, 0, 0, 1}};
#define BODY_N ((int)(sizeof(body_bones) / sizeof(body_bones[0])))

/* The skin's extent is read between these quantiles of its vertices (a
 * nose, an ear or a shoulder seam does not widen a part). */
#define FIT_LO 0.02f
#define FIT_HI 0.98f
/* A bone whose skin is this much wider than deep (or deeper than wide)
 * gets two cores side by side: a torso's cross-section is a stadium, not a
 * circle. */
#define TWIN_MIN 0.01f

/* --- fitting the body to the skin ----------------------------------------- */

/* A bone's rest frame: its start, u along it, v across (side to side for
 * an upright bone), w deep (front to back). */
struct frame {
    vec3 start, u, v, w;
};

/* The skin of one bone in its frame: along (t), across (x) and deep (z)
 * per vertex, and a scratch array, each n long (owned by the caller). */
struct skin {
    float *t, *x, *z, *scratch;
    int n;
};

/* What was fitted to one bone's skin: the along range, the core's centre
 * across and deep, the twin cores' offsets from it across (hx) or deep
 * (hz; both 0 for one core) and the radius. */
struct fit {
    float tlo, thi, xc, zc, hx, hz, r;
};

static void bone_frame(const struct skel *s, const vec3 *rest, int b, struct frame *f)
{
    vec3 fwd = {0.0f, 0.0f, 1.0f};

    glm_vec3_copy((float *)rest[b], f->start);
    glm_vec3_normalize_to((float *)s->bones[b].tail, f->u);
    glm_vec3_crossn(f->u, fwd, f->v);
    glm_vec3_cross(f->v, f->u, f->w);
}

/* Reads the vertices bound mostly to bone b (as avatar.c's capsules) into
 * sk in the frame f. */
static void skin_of(const struct mesh *m, int b, const struct frame *f, struct skin *sk)
{
    sk->n = 0;
    for (uint32_t i = 0; i < m->nverts; i++) {
        vec3 off;

        if (m->joints[4 * i] != b || m->weights[4 * i] < 0.5f)
            continue;
        glm_vec3_sub(&m->pos[3 * i], (float *)f->start, off);
        sk->t[sk->n] = glm_vec3_dot(off, (float *)f->u);
        sk->x[sk->n] = glm_vec3_dot(off, (float *)f->v);
        sk->z[sk->n] = glm_vec3_dot(off, (float *)f->w);
        sk->n++;
    }
}

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;

    return (x > y) - (x < y);
}

/* The q-quantile of vals[0..n-1], sorted in the skin's scratch array. */
static float quantile(struct skin *sk, const float *vals, float q)
{
    memcpy(sk->scratch, vals, sizeof(float) * (size_t)sk->n);
    qsort(sk->scratch, (size_t)sk->n, sizeof(float), cmp_float);
    return sk->scratch[(int)(q * (float)(sk->n - 1))];
}

/* The stadium (or circle, when !twin) cross-section and along range of a
 * skin: the largest stadium inside the box of its extents, so that it
 * reaches the skin front, back and at the sides (an inscribed circle's
 * radius is the smaller half-extent). */
static void fit_skin(struct skin *sk, int twin, struct fit *f)
{
    float xlo = quantile(sk, sk->x, FIT_LO), xhi = quantile(sk, sk->x, FIT_HI);
    float zlo = quantile(sk, sk->z, FIT_LO), zhi = quantile(sk, sk->z, FIT_HI);
    float w = 0.5f * (xhi - xlo), d = 0.5f * (zhi - zlo);

    f->tlo = quantile(sk, sk->t, FIT_LO);
    f->thi = quantile(sk, sk->t, FIT_HI);
    f->xc = 0.5f * (xlo + xhi);
    f->zc = 0.5f * (zlo + zhi);
    f->r = fminf(w, d);
    f->hx = twin && w - d > TWIN_MIN ? w - d : 0.0f;
    f->hz = twin && d - w > TWIN_MIN ? d - w : 0.0f;
}

/* The point (t, x, z) of frame fr as an offset from the bone's start. */
static void frame_offset(const struct frame *fr, float t, float x, float z, vec3 out)
{
    glm_vec3_scale((float *)fr->u, t, out);
    glm_vec3_muladds((float *)fr->v, x, out);
    glm_vec3_muladds((float *)fr->w, z, out);
}

static void add_part(struct collide_body *cb, int bone, int flat, int group, int solid,
                     const vec3 p0, const vec3 p1, float radius)
{
    struct collide_part *p = &cb->parts[cb->nparts++];

    *p = (struct collide_part){
        .bone = bone, .flat = flat, .group = group, .solid = solid, .radius = radius};
    glm_vec3_copy((float *)p0, p->p0);
    glm_vec3_copy((float *)p1, p->p1);
}

/* The parts of body bone j fitted to its skin (body_bones[j] says how).
 * Returns 0 (none for a missing optional bone, or one without skin of its
 * own: the chest's or the head's then covers it) or -EINVAL when a bone
 * that is not optional is missing or has no skin. */
static int add_body_parts(struct collide_body *cb, const vec3 *rest, int j, struct skin *sk)
{
    const struct skel *s = &cb->avatar->skel;
    int b = skel_find(s, body_bones[j].name), twins;
    struct frame fr;
    struct fit f;
    float t0, t1;

    if (b < 0)
        return body_bones[j].optional ? 0 : -EINVAL;
    bone_frame(s, rest, b, &fr);
    skin_of(&cb->avatar->mesh, b, &fr, sk);
    if (sk->n == 0)
        return body_bones[j].optional ? 0 : -EINVAL;
    fit_skin(sk, body_bones[j].twin, &f);
    t0 = body_bones[j].along_skin ? f.tlo + f.r : 0.0f;
    t1 = body_bones[j].along_skin ? f.thi - f.r : glm_vec3_norm((float *)s->bones[b].tail);
    if (t0 > t1)
        t0 = t1 = 0.5f * (t0 + t1);
    twins = f.hx > 0.0f || f.hz > 0.0f;
    for (int k = twins ? -1 : 1; k <= 1; k += 2) {
        float x = f.xc + (float)k * f.hx, z = f.zc + (float)k * f.hz;
        vec3 p0, p1;

        frame_offset(&fr, t0, x, z, p0);
        frame_offset(&fr, t1, x, z, p1);
        add_part(cb, b, body_bones[j].flat, cb->ngroups++,
                 body_bones[j].flat ? COLLIDE_SOLID_TORSO : -1, p0, p1, f.r);
    }
    return 0;
}

/* The hand-group parts of one side (0 "left", 1 "right"): each bone's own
 * capsule. Returns 0 or -EINVAL for a missing bone. */
static int add_hand_parts(struct collide_body *cb, int side)
{
    const struct avatar *a = cb->avatar;
    vec3 zero = {0.0f, 0.0f, 0.0f};

    for (int i = 0; i < HAND_GROUP_N; i++) {
        char name[SKEL_NAME_MAX];
        int b;

        snprintf(name, sizeof(name), "%s%s", side == 0 ? "left" : "right", hand_group[i]);
        if ((b = skel_find(&a->skel, name)) < 0)
            return -EINVAL;
        /* The forearm is no part of the hand's solid: a finger in the
         * other palm does not slide up its wrist. */
        add_part(cb, b, 0, side, i == 0 ? -1 : side, zero, a->skel.bones[b].tail,
                 a->capsule_radius[b]);
    }
    return 0;
}

/* Every body bone's parts. Returns 0, -EINVAL for a missing bone or one
 * with no skin, or -ENOMEM. */
static int add_body(struct collide_body *cb)
{
    const struct avatar *a = cb->avatar;
    size_t n = a->mesh.nverts ? a->mesh.nverts : 1;
    float *buf = malloc(sizeof(float) * 4 * n); /* owned here: the skins' arrays */
    struct skin sk = {buf, buf + n, buf + 2 * n, buf + 3 * n, 0};
    vec3 rest[SKEL_MAX_BONES];
    int rc = buf ? 0 : -ENOMEM;

    skel_rest_positions(&a->skel, rest);
    for (int j = 0; j < BODY_N && rc == 0; j++)
        rc = add_body_parts(cb, rest, j, &sk);
    free(buf);
    return rc;
}

/* --- pairs ---------------------------------------------------------------- */

static int neighbours(const struct skel *s, int a, int b)
{
    return s->bones[a].parent == b || s->bones[b].parent == a;
}

/* Appends the pair of parts (a, b) unless their bones are neighbours. */
static void add_pair(struct collide_body *cb, int a, int b)
{
    if (neighbours(&cb->avatar->skel, cb->parts[a].bone, cb->parts[b].bone) ||
        cb->npairs >= COLLIDE_MAX_PAIRS)
        return;
    cb->pairs[cb->npairs++] = (struct collide_pair){a, b};
}

int collide_init(const struct avatar *a, struct collide_body *out)
{
    int rc;

    memset(out, 0, sizeof(*out));
    out->avatar = a;
    out->ngroups = 2; /* the hand groups */
    if ((rc = add_hand_parts(out, 0)) < 0 || (rc = add_hand_parts(out, 1)) < 0 ||
        (rc = add_body(out)) < 0)
        return rc;
    for (int i = 0; i < 2 * HAND_GROUP_N; i++) {
        for (int j = 2 * HAND_GROUP_N; j < out->nparts; j++)
            add_pair(out, i, j);
        for (int j = HAND_GROUP_N; i < HAND_GROUP_N && j < 2 * HAND_GROUP_N; j++)
            add_pair(out, i, j);
    }
    return 0;
}

/* --- depths --------------------------------------------------------------- */

/* Every part's segment in a pose, and a bounding sphere (centre, radius)
 * of each group: two groups whose spheres are apart have no pair in
 * contact, which rules out most pairs of a pose at once. */
struct posed {
    vec3 p0[COLLIDE_MAX_PARTS], p1[COLLIDE_MAX_PARTS];
    vec4 sphere[COLLIDE_MAX_PARTS];
};

static void pose_parts(const struct collide_body *cb, const mat4 *global, struct posed *ps)
{
    vec3 sum[COLLIDE_MAX_PARTS] = {{0}};
    int count[COLLIDE_MAX_PARTS] = {0};

    for (int i = 0; i < cb->nparts; i++) {
        const struct collide_part *p = &cb->parts[i];

        glm_mat4_mulv3((vec4 *)global[p->bone], (float *)p->p0, 1.0f, ps->p0[i]);
        glm_mat4_mulv3((vec4 *)global[p->bone], (float *)p->p1, 1.0f, ps->p1[i]);
        glm_vec3_add(sum[p->group], ps->p0[i], sum[p->group]);
        glm_vec3_add(sum[p->group], ps->p1[i], sum[p->group]);
        count[p->group] += 2;
    }
    for (int g = 0; g < cb->ngroups; g++) {
        glm_vec3_scale(sum[g], 1.0f / (float)count[g], ps->sphere[g]);
        ps->sphere[g][3] = 0.0f;
    }
    for (int i = 0; i < cb->nparts; i++) {
        float *s = ps->sphere[cb->parts[i].group];
        float r = fmaxf(glm_vec3_distance(s, ps->p0[i]), glm_vec3_distance(s, ps->p1[i]));

        s[3] = fmaxf(s[3], r + cb->parts[i].radius);
    }
}

/* The squared distance between segments p0..p1 and q0..q1, and their
 * closest points cp and cq (by clamped parameters, Ericson, Real-Time
 * Collision Detection 5.1.9). */
static float segment_closest(const vec3 p0, const vec3 p1, const vec3 q0, const vec3 q1,
                             vec3 cp, vec3 cq)
{
    vec3 d1, d2, r;
    float a, e, f, s = 0.0f, t = 0.0f;

    glm_vec3_sub((float *)p1, (float *)p0, d1);
    glm_vec3_sub((float *)q1, (float *)q0, d2);
    glm_vec3_sub((float *)p0, (float *)q0, r);
    a = glm_vec3_dot(d1, d1);
    e = glm_vec3_dot(d2, d2);
    f = glm_vec3_dot(d2, r);
    if (a <= 1e-12f && e > 1e-12f) {
        t = glm_clamp(f / e, 0.0f, 1.0f);
    } else if (a > 1e-12f) {
        float c = glm_vec3_dot(d1, r);

        if (e <= 1e-12f) {
            s = glm_clamp(-c / a, 0.0f, 1.0f);
        } else {
            float b = glm_vec3_dot(d1, d2), den = a * e - b * b;

            s = den > 1e-12f ? glm_clamp((b * f - c * e) / den, 0.0f, 1.0f) : 0.0f;
            t = (b * s + f) / e;
            if (t < 0.0f) {
                t = 0.0f;
                s = glm_clamp(-c / a, 0.0f, 1.0f);
            } else if (t > 1.0f) {
                t = 1.0f;
                s = glm_clamp((b - c) / a, 0.0f, 1.0f);
            }
        }
    }
    glm_vec3_copy((float *)p0, cp);
    glm_vec3_muladds(d1, s, cp);
    glm_vec3_copy((float *)q0, cq);
    glm_vec3_muladds(d2, t, cq);
    return glm_vec3_distance2(cp, cq);
}

/* Clips segment p0..p1 to the slab between the planes through q0 and q1
 * normal to q0..q1 (into c0..c1). Returns 0, or -1 when nothing is left. */
static int clip_to_slab(const vec3 p0, const vec3 p1, const vec3 q0, const vec3 q1, vec3 c0,
                        vec3 c1)
{
    vec3 axis, r0, r1;
    float len2, u0, u1, lo, hi;

    glm_vec3_sub((float *)q1, (float *)q0, axis);
    glm_vec3_sub((float *)p0, (float *)q0, r0);
    glm_vec3_sub((float *)p1, (float *)q0, r1);
    len2 = glm_vec3_norm2(axis);
    u0 = glm_vec3_dot(r0, axis) / len2;
    u1 = glm_vec3_dot(r1, axis) / len2;
    if (fabsf(u1 - u0) < 1e-9f) {
        lo = 0.0f;
        hi = u0 >= 0.0f && u0 <= 1.0f ? 1.0f : -1.0f;
    } else {
        float t0 = (0.0f - u0) / (u1 - u0), t1 = (1.0f - u0) / (u1 - u0);

        lo = fmaxf(0.0f, fminf(t0, t1));
        hi = fminf(1.0f, fmaxf(t0, t1));
    }
    if (lo > hi)
        return -1;
    glm_vec3_lerp((float *)p0, (float *)p1, lo, c0);
    glm_vec3_lerp((float *)p0, (float *)p1, hi, c1);
    return 0;
}

/* Penetration of segment a0..a1 into segment b0..b1 when their radii sum
 * to r: r minus their distance, 0 when apart, and the closest points (ca
 * on a, cb_ on b). Against a flat b only the part of a between its end
 * planes counts. The square root is taken only for capsules that overlap. */
static float capsule_contact(const vec3 a0, const vec3 a1, const vec3 b0, const vec3 b1, int flat,
                             float r, vec3 ca, vec3 cb_)
{
    vec3 c0, c1;
    float d2;

    if (!flat) {
        glm_vec3_copy((float *)a0, c0);
        glm_vec3_copy((float *)a1, c1);
    } else if (clip_to_slab(a0, a1, b0, b1, c0, c1) < 0) {
        return 0.0f;
    }
    d2 = segment_closest(c0, c1, b0, b1, ca, cb_);
    return d2 >= r * r ? 0.0f : r - sqrtf(d2);
}

static int spheres_apart(const struct posed *ps, int g, int h)
{
    float r = ps->sphere[g][3] + ps->sphere[h][3];

    return glm_vec3_distance2((float *)ps->sphere[g], (float *)ps->sphere[h]) >= r * r;
}

/* Penetration of pair p with both capsules grown by `margin`, and the
 * closest points (ca on a's segment, cb_ on b's). */
static float pair_contact(const struct collide_body *cb, const struct posed *ps, int p,
                          float margin, vec3 ca, vec3 cb_)
{
    int a = cb->pairs[p].a, b = cb->pairs[p].b;
    const struct collide_part *pa = &cb->parts[a], *pb = &cb->parts[b];

    if (spheres_apart(ps, pa->group, pb->group))
        return 0.0f;
    return capsule_contact(ps->p0[a], ps->p1[a], ps->p0[b], ps->p1[b], pb->flat,
                           pa->radius + pb->radius + margin, ca, cb_);
}

static float pair_depth(const struct collide_body *cb, const struct posed *ps, int p)
{
    vec3 ca, cb_;

    return pair_contact(cb, ps, p, 0.0f, ca, cb_);
}

void collide_pair_depths(const struct collide_body *cb, const mat4 *global, float *depth)
{
    struct posed ps;

    pose_parts(cb, global, &ps);
    for (int p = 0; p < cb->npairs; p++)
        depth[p] = pair_depth(cb, &ps, p);
}

void collide_allowance(const struct collide_body *cb, const float *da, const float *db,
                       float *allow)
{
    /* The deepest each part goes into each solid: row[a] for a pair's
     * part a, col[b] for its part b when that is a hand's (the pairs list
     * left against right only). */
    float row[COLLIDE_MAX_PARTS][COLLIDE_SOLIDS] = {{0}};
    float col[COLLIDE_MAX_PARTS][COLLIDE_SOLIDS] = {{0}};

    for (int p = 0; p < cb->npairs; p++) {
        int a = cb->pairs[p].a, b = cb->pairs[p].b, sa = cb->parts[a].solid;
        int sb = cb->parts[b].solid;

        allow[p] = fmaxf(da[p], db[p]);
        if (sb >= 0)
            row[a][sb] = fmaxf(row[a][sb], allow[p]);
        if (sa >= 0 && cb->parts[b].group < 2)
            col[b][sa] = fmaxf(col[b][sa], allow[p]);
    }
    for (int p = 0; p < cb->npairs; p++) {
        int a = cb->pairs[p].a, b = cb->pairs[p].b, sa = cb->parts[a].solid;
        int sb = cb->parts[b].solid;

        if (sb >= 0)
            allow[p] = fmaxf(allow[p], row[a][sb]);
        if (sa >= 0 && cb->parts[b].group < 2)
            allow[p] = fmaxf(allow[p], col[b][sa]);
    }
}

float collide_excess(const struct collide_body *cb, const mat4 *global, const float *allow,
                     int *pair)
{
    struct posed ps;
    float worst = 0.0f;
    int which = -1;

    pose_parts(cb, global, &ps);
    for (int p = 0; p < cb->npairs; p++) {
        float x = pair_depth(cb, &ps, p) - (allow ? allow[p] : 0.0f);

        if (x > worst) {
            worst = x;
            which = p;
        }
    }
    if (pair)
        *pair = which;
    return worst;
}

float collide_escape(const struct collide_body *cb, const mat4 *global, int side, float margin,
                     vec3 out)
{
    struct posed ps;
    float nearest = 0.0f;

    pose_parts(cb, global, &ps);
    glm_vec3_zero(out);
    for (int p = 0; p < cb->npairs; p++) {
        int ga = cb->parts[cb->pairs[p].a].group, gb = cb->parts[cb->pairs[p].b].group;
        vec3 ca, cb_, n;
        float d;

        if (ga != side && gb != side)
            continue;
        if ((d = pair_contact(cb, &ps, p, margin, ca, cb_)) <= 0.0f)
            continue;
        /* From the other part towards this side's: the way out. */
        if (ga == side)
            glm_vec3_sub(ca, cb_, n);
        else
            glm_vec3_sub(cb_, ca, n);
        glm_vec3_normalize(n);
        glm_vec3_muladds(n, d, out);
        nearest = fmaxf(nearest, d);
    }
    glm_vec3_normalize(out);
    return nearest;
}

float collide_depth(const struct collide_body *cb, const float *pose, int *pair_a, int *pair_b)
{
    mat4 g[SKEL_MAX_BONES];
    int p;
    float d;

    skel_fk(&cb->avatar->skel, pose, g);
    d = collide_excess(cb, g, NULL, &p);
    if (pair_a)
        *pair_a = p < 0 ? -1 : cb->parts[cb->pairs[p].a].bone;
    if (pair_b)
        *pair_b = p < 0 ? -1 : cb->parts[cb->pairs[p].b].bone;
    return d;
}

/* Appends parts [from, to) posed by global to the solids. */
static void solids_add(const struct collide_body *cb, const mat4 *global, int from, int to,
                       struct collide_solids *out)
{
    for (int i = from; i < to && out->n < COLLIDE_MAX_PARTS; i++) {
        const struct collide_part *p = &cb->parts[i];

        glm_mat4_mulv3((vec4 *)global[p->bone], (float *)p->p0, 1.0f, out->p0[out->n]);
        glm_mat4_mulv3((vec4 *)global[p->bone], (float *)p->p1, 1.0f, out->p1[out->n]);
        out->radius[out->n] = p->radius;
        out->flat[out->n++] = p->flat;
    }
}

void collide_solids_pose(const struct collide_body *cb, const mat4 *global, struct collide_solids *out)
{
    out->n = 0;
    solids_add(cb, global, 2 * HAND_GROUP_N, cb->nparts, out);
}

void collide_solids_add_hand(const struct collide_body *cb, const mat4 *global, int side,
                             struct collide_solids *out)
{
    solids_add(cb, global, side * HAND_GROUP_N, (side + 1) * HAND_GROUP_N, out);
}

float collide_capsule_depth(const struct collide_solids *bs, const vec3 a, const vec3 b, float radius)
{
    float deepest = 0.0f;

    for (int i = 0; i < bs->n; i++) {
        vec3 ca, cb_;

        deepest = fmaxf(deepest, capsule_contact(a, b, bs->p0[i], bs->p1[i], bs->flat[i],
                                                 radius + bs->radius[i], ca, cb_));
    }
    return deepest;
}

static float solids_depth(const void *ctx, const vec3 a, const vec3 b, float radius)
{
    return collide_capsule_depth(ctx, a, b, radius);
}

int collide_arm_body(const struct collide_body *cb, const struct collide_solids *solids, int side,
                     struct ik_body *out)
{
    const struct avatar *a = cb->avatar;
    const char *pre = side == 0 ? "left" : "right";
    char name[SKEL_NAME_MAX];
    int upper, fore;

    snprintf(name, sizeof(name), "%sUpperArm", pre);
    upper = skel_find(&a->skel, name);
    snprintf(name, sizeof(name), "%sLowerArm", pre);
    fore = skel_find(&a->skel, name);
    if (upper < 0 || fore < 0)
        return -EINVAL;
    *out = (struct ik_body){solids_depth, solids, a->capsule_radius[upper], a->capsule_radius[fore], 0, 0, 0};
    return 0;
}
