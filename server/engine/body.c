/* body: the locations of paper §4 on an avatar, and the distance to its body.
 *
 * Heights come from the skeleton (eyes, jaw, head tail, shoulder line,
 * chest, spine, legs) so they scale with the avatar, the eye line from the
 * eyelids' skin where the blink morph shows it; the surface comes from
 * the mesh: a site is where a ray aimed at the body from the front (from the
 * side for the ears, from above for above_head, from below for under_chin)
 * first meets a triangle of the body, with the normal interpolated from the
 * mesh normals there. "The body" is every vertex whose heaviest bone is a
 * torso, neck, head, clavicle or thigh bone: the arms, hands, eyeballs and
 * lower legs are left out. */
#include "engine/body.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <stdbool.h>
#include <string.h>

/* The bones whose skin is "the body". */
static const char *body_bones[] = {"hips", "spine", "chest", "upperChest", "neck", "head", "jaw",
                                   "leftShoulder", "rightShoulder", "leftUpperLeg", "rightUpperLeg"};

/* Where a ray for a site starts from. */
enum aim { AIM_FRONT, AIM_SIDE, AIM_ABOVE, AIM_BELOW };

/* Landmarks of the skeleton in the rest pose (metres, world space), and of
 * the face's skin where its morph targets show it. */
struct marks {
    float crown, eye_y, eye_x, head_z;
    float lid_y; /* the eyelids' height (the blink's skin), else eye_y */
    vec3 jaw, chin; /* the jaw bone's start and end */
    float shoulder_y, shoulder_x, shoulder_z, upper_chest, neck, chest, spine, hips;
    float thigh_y, thigh_x;
};

/* A ray aimed at the body, and where it is to come from. */
struct aim_ray {
    vec3 origin, dir;
    bool force_up; /* above_head: the site's normal is straight up */
};

#define FAR 2.0f /* metres: rays start this far outside the figure */

static void body_mask(const struct skel *s, bool *body)
{
    memset(body, 0, SKEL_MAX_BONES * sizeof(bool));
    for (size_t i = 0; i < sizeof(body_bones) / sizeof(body_bones[0]); i++) {
        int b = skel_find(s, body_bones[i]);

        if (b >= 0)
            body[b] = true;
    }
}

/* Whether vertex v is body skin: its heaviest bone is a body bone. */
static bool vertex_is_body(const struct mesh *m, const bool *body, uint32_t v)
{
    int best = 0;

    for (int k = 1; k < MESH_INFLUENCES; k++)
        if (m->weights[4 * v + k] > m->weights[4 * v + best])
            best = k;
    return m->joints[4 * v + best] < SKEL_MAX_BONES && body[m->joints[4 * v + best]];
}

static bool triangle_is_body(const struct mesh *m, const bool *body, const uint32_t *tri)
{
    return vertex_is_body(m, body, tri[0]) && vertex_is_body(m, body, tri[1]) &&
           vertex_is_body(m, body, tri[2]);
}

static int find_bones(const struct skel *s, const char **names, int n, int *out)
{
    for (int i = 0; i < n; i++) {
        out[i] = skel_find(s, names[i]);
        if (out[i] < 0)
            return -EINVAL;
    }
    return 0;
}

/* The jaw's start and the chin (its end) where a skeleton has no jaw bone
 * (VRM makes it optional; Mixamo rigs lack it): placed on the head as the
 * default avatar has them, scaled by the head's length. */
static void jaw_from_head(const vec3 head, float head_len, vec3 jaw, vec3 chin)
{
    glm_vec3_add((float *)head, (vec3){0, 0.194f * head_len, 0.167f * head_len}, jaw);
    glm_vec3_add(jaw, (vec3){0, -0.333f * head_len, 0.417f * head_len}, chin);
}

/* Reads the landmarks off the rest pose. The jaw and the upper chest are
 * optional (VRM 1.0 makes them so): without them the chin comes from the
 * head's length and the upper chest lies between chest and neck as on the
 * default avatar. Returns 0 or -EINVAL for a skeleton without the other
 * bones it needs. */
static int marks_read(const struct skel *s, struct marks *k)
{
    enum { HEAD, EYE, UPPER_ARM, NECK, CHEST, SPINE, HIPS, UPPER_LEG, NBONES };
    static const char *names[NBONES] = {"head",  "leftEye", "leftUpperArm", "neck",
                                        "chest", "spine",   "hips",         "leftUpperLeg"};
    vec3 rest[SKEL_MAX_BONES];
    int b[NBONES], jaw = skel_find(s, "jaw"), upper_chest = skel_find(s, "upperChest");

    if (find_bones(s, names, NBONES, b) < 0)
        return -EINVAL;
    skel_rest_positions(s, rest);
    k->crown = rest[b[HEAD]][1] + s->bones[b[HEAD]].tail[1];
    k->head_z = rest[b[HEAD]][2];
    k->eye_y = rest[b[EYE]][1];
    k->eye_x = fabsf(rest[b[EYE]][0]);
    if (jaw >= 0) {
        glm_vec3_copy(rest[jaw], k->jaw);
        glm_vec3_add(rest[jaw], (float *)s->bones[jaw].tail, k->chin);
    } else {
        jaw_from_head(rest[b[HEAD]], glm_vec3_norm((float *)s->bones[b[HEAD]].tail), k->jaw,
                      k->chin);
    }
    k->shoulder_y = rest[b[UPPER_ARM]][1];
    k->shoulder_x = fabsf(rest[b[UPPER_ARM]][0]);
    k->shoulder_z = rest[b[UPPER_ARM]][2];
    k->neck = rest[b[NECK]][1];
    k->chest = rest[b[CHEST]][1];
    k->upper_chest = upper_chest >= 0 ? rest[upper_chest][1] : glm_lerp(k->chest, k->neck, 0.46f);
    k->spine = rest[b[SPINE]][1];
    k->hips = rest[b[HIPS]][1];
    k->thigh_y = rest[b[UPPER_LEG]][1] + 0.12f * s->bones[b[UPPER_LEG]].tail[1];
    k->thigh_x = fabsf(rest[b[UPPER_LEG]][0]);
    return 0;
}

/* The middle of the skin that morph `name` moves on the signer's left
 * (+X): each vertex weighted by how far the morph moves it, those it moves
 * less than half its most left out (the skin the morph only drags along).
 * Returns 0, or -ENOENT for a mesh without the morph. */
static int morph_middle_left(const struct mesh *m, const char *name, vec3 out)
{
    const float *d = NULL;
    float most = 0, sum = 0;

    for (int t = 0; t < m->nmorphs && !d; t++)
        if (strcmp(m->morph_names[t], name) == 0)
            d = &m->morph_pos[(size_t)t * 3 * m->nverts];
    if (!d)
        return -ENOENT;
    for (uint32_t v = 0; v < m->nverts; v++)
        most = fmaxf(most, glm_vec3_norm((float *)&d[3 * v]));
    glm_vec3_zero(out);
    for (uint32_t v = 0; v < m->nverts; v++) {
        float w = glm_vec3_norm((float *)&d[3 * v]);

        if (w < 0.5f * most || m->pos[3 * v] <= 0.0f)
            continue;
        glm_vec3_muladds(&m->pos[3 * v], w, out);
        sum += w;
    }
    if (sum <= 0)
        return -ENOENT;
    glm_vec3_scale(out, 1.0f / sum, out);
    return 0;
}

/* The face's landmarks on its skin: the eye line at the eyelids' height
 * (the blink's skin, over the eyeball's middle). The eye bone's height for
 * an avatar without the morph, or whose blink moves skin further from the
 * eye than half the eyes' spacing (an imported figure's morph may move
 * anything). */
static void marks_skin(const struct mesh *m, struct marks *k)
{
    vec3 c;

    k->lid_y = k->eye_y;
    if (morph_middle_left(m, "eyeBlinkLeft", c) == 0 && fabsf(c[1] - k->eye_y) < 0.5f * k->eye_x)
        k->lid_y = c[1];
}

/* The height of a level and its lateral offset for the left and right
 * sides, as fractions between landmarks (the face by the eye, mouth and
 * chin; the torso by its spine bones). */
static void level_place(const struct marks *k, int level, bool centre, float *y, float *lateral)
{
    float mouth = glm_lerp(k->jaw[1], k->chin[1], 0.4f), chin = glm_lerp(k->jaw[1], k->chin[1], 0.6f);

    switch (level) {
    case LEVEL_ABOVE_HEAD: *y = k->crown, *lateral = 1.25f * k->eye_x; break;
    case LEVEL_FOREHEAD: *y = glm_lerp(k->eye_y, k->crown, 0.5f), *lateral = 1.25f * k->eye_x; break;
    case LEVEL_BROWS: *y = glm_lerp(k->eye_y, k->crown, 0.22f), *lateral = k->eye_x; break;
    case LEVEL_EYES_EARS: *y = k->lid_y, *lateral = 0; break;
    case LEVEL_CHEEKS: *y = glm_lerp(k->eye_y, mouth, 0.6f), *lateral = 1.4f * k->eye_x; break;
    case LEVEL_MOUTH: *y = mouth, *lateral = 0.7f * k->eye_x; break;
    /* the chin's sides are under the mouth's corners */
    case LEVEL_CHIN: *y = chin, *lateral = 0.9f * k->eye_x; break;
    /* the ray's start: below the jaw, in front of the throat */
    case LEVEL_UNDER_CHIN: *y = glm_lerp(k->shoulder_y, k->chin[1], 0.75f), *lateral = 0.25f * k->eye_x; break;
    /* the front of the shoulder, at its joint's height, where a palm can
     * reach it (the level is seen higher, at the shoulder's top: seen_y) */
    case LEVEL_NECK_SHOULDERS: *y = k->shoulder_y, *lateral = 0.72f * k->shoulder_x; break;
    /* the middle of the chest: 44% of the way from the shoulders to the waist */
    case LEVEL_CHEST: *y = glm_lerp(k->shoulder_y, glm_lerp(k->spine, k->chest, 0.25f), 0.44f), *lateral = 0.5f * k->shoulder_x; break;
    case LEVEL_WAIST: *y = glm_lerp(k->spine, k->chest, 0.25f), *lateral = 0.6f * k->shoulder_x; break;
    /* the sides are the thighs; between them, the lower belly */
    default: *y = centre ? glm_lerp(k->thigh_y, k->hips, 0.6f) : k->thigh_y, *lateral = k->thigh_x; break;
    }
}

/* The ray that finds site (level, side): sign is +1 for the signer's left
 * (+X), -1 for the right, 0 for the centre. */
static void site_ray(const struct marks *k, int level, float sign, struct aim_ray *r)
{
    float y, lateral;
    enum aim aim = AIM_FRONT;

    level_place(k, level, sign == 0, &y, &lateral);
    if (level == LEVEL_ABOVE_HEAD)
        aim = AIM_ABOVE;
    else if (level == LEVEL_UNDER_CHIN)
        aim = AIM_BELOW;
    else if (level == LEVEL_EYES_EARS && sign != 0)
        aim = AIM_SIDE;
    memset(r, 0, sizeof(*r));
    r->force_up = aim == AIM_ABOVE;
    switch (aim) {
    case AIM_FRONT:
        glm_vec3_copy((vec3){sign * lateral, y, FAR}, r->origin);
        glm_vec3_copy((vec3){0, 0, -1}, r->dir);
        break;
    case AIM_SIDE: /* the ear, level with the eyes, above the neck */
        glm_vec3_copy((vec3){sign * FAR, y, k->head_z}, r->origin);
        glm_vec3_copy((vec3){-sign, 0, 0}, r->dir);
        break;
    case AIM_ABOVE:
        glm_vec3_copy((vec3){sign * lateral, y + FAR, k->head_z}, r->origin);
        glm_vec3_copy((vec3){0, -1, 0}, r->dir);
        break;
    case AIM_BELOW: /* up from in front of the throat to the underside of the jaw */
        glm_vec3_copy((vec3){sign * lateral, y, glm_lerp(k->jaw[2], k->chin[2], 0.35f)}, r->origin);
        glm_vec3_copy((vec3){0, 1, 0}, r->dir);
        break;
    }
}

/* Möller-Trumbore: the ray parameter t and barycentrics (u, v) of the hit
 * with triangle (p0, p1, p2), or false for a miss or a hit behind. */
static bool ray_triangle(const struct aim_ray *r, const float *p0, const float *p1, const float *p2,
                         float *t, float *u, float *v)
{
    vec3 e1, e2, pv, tv, qv;
    float det, inv;

    glm_vec3_sub((float *)p1, (float *)p0, e1);
    glm_vec3_sub((float *)p2, (float *)p0, e2);
    glm_vec3_cross((float *)r->dir, e2, pv);
    det = glm_vec3_dot(e1, pv);
    if (fabsf(det) < 1e-12f)
        return false;
    inv = 1.0f / det;
    glm_vec3_sub((float *)r->origin, (float *)p0, tv);
    *u = glm_vec3_dot(tv, pv) * inv;
    if (*u < 0 || *u > 1)
        return false;
    glm_vec3_cross(tv, e1, qv);
    *v = glm_vec3_dot((float *)r->dir, qv) * inv;
    if (*v < 0 || *u + *v > 1)
        return false;
    *t = glm_vec3_dot(e2, qv) * inv;
    return *t > 0;
}

/* The first body triangle the ray meets: the point and the interpolated
 * unit normal. Returns 0, or -EINVAL when it meets none. */
static int ray_cast(const struct avatar *a, const bool *body, const struct aim_ray *r,
                    struct body_site *out)
{
    const struct mesh *m = &a->mesh;
    float best = FLT_MAX, bu = 0, bv = 0;
    const uint32_t *hit = NULL;

    for (uint32_t i = 0; i < m->ntris; i++) {
        const uint32_t *tri = &m->idx[3 * i];
        float t, u, v;

        if (ray_triangle(r, &m->pos[3 * tri[0]], &m->pos[3 * tri[1]], &m->pos[3 * tri[2]], &t, &u, &v) &&
            t < best && triangle_is_body(m, body, tri)) {
            best = t, bu = u, bv = v, hit = tri;
        }
    }
    if (!hit)
        return -EINVAL;
    glm_vec3_copy((float *)r->origin, out->point);
    glm_vec3_muladds((float *)r->dir, best, out->point);
    glm_vec3_scale(&m->nrm[3 * hit[0]], 1 - bu - bv, out->normal);
    glm_vec3_muladds(&m->nrm[3 * hit[1]], bu, out->normal);
    glm_vec3_muladds(&m->nrm[3 * hit[2]], bv, out->normal);
    glm_vec3_normalize(out->normal);
    return 0;
}

/* The top of the shoulder: where a ray down over the shoulder, as far out
 * as the site, meets the skin (the joint lies a few centimetres under it,
 * by the avatar's build; further out the skin is the arm's). Falls back to the joint's height when the ray meets nothing. */
static float shoulder_top(const struct avatar *a, const bool *body, const struct marks *k)
{
    struct aim_ray r = {.origin = {0.72f * k->shoulder_x, k->shoulder_y + FAR, k->shoulder_z},
                        .dir = {0, -1, 0}};
    struct body_site hit;

    return ray_cast(a, body, &r, &hit) == 0 ? hit.point[1] : k->shoulder_y;
}

int body_site(const struct avatar *a, int level, int side, struct body_site *out)
{
    static const float side_sign[SIDE_N] = {[SIDE_LEFT] = 1, [SIDE_CENTRE] = 0, [SIDE_RIGHT] = -1};
    bool body[SKEL_MAX_BONES];
    struct aim_ray ray;
    struct marks k;
    int rc;

    if (!a || !out || level < 0 || level >= LEVEL_N || side < 0 || side >= SIDE_N || !a->mesh.nverts)
        return -EINVAL;
    rc = marks_read(&a->skel, &k);
    if (rc < 0)
        return rc;
    body_mask(&a->skel, body);
    marks_skin(&a->mesh, &k);
    site_ray(&k, level, side_sign[side], &ray);
    rc = ray_cast(a, body, &ray, out);
    if (rc < 0 && k.lid_y != k.eye_y) { /* no skin at the lids' height: the eye bone's */
        k.lid_y = k.eye_y;
        site_ray(&k, level, side_sign[side], &ray);
        rc = ray_cast(a, body, &ray, out);
    }
    out->seen_y = level == LEVEL_NECK_SHOULDERS ? shoulder_top(a, body, &k) : out->point[1];
    if (rc == 0 && ray.force_up)
        glm_vec3_copy((vec3){0, 1, 0}, out->normal);
    return rc;
}

#define NEAR_SPAN 0.01f /* metres: about the mesh's vertex spacing */

/* The unsigned distance from p to the skin near vertex v (normal n): close
 * to v, or along its normal line, the distance to its tangent plane; seen
 * obliquely from further away, the distance to v itself. */
static float vertex_distance(const float *p, const float *v, const float *n)
{
    vec3 off;
    float e, pd;

    glm_vec3_sub((float *)p, (float *)v, off);
    e = glm_vec3_norm(off);
    pd = fabsf(glm_vec3_dot(off, (float *)n));
    return (e < NEAR_SPAN || pd >= 0.7f * e) ? pd : e;
}

/* The solid angle triangle (v0, v1, v2) subtends at p, signed by its
 * winding (van Oosterom and Strackee). */
static float solid_angle(const float *p, const float *v0, const float *v1, const float *v2)
{
    vec3 a, b, c, bc;
    float la, lb, lc;

    glm_vec3_sub((float *)v0, (float *)p, a);
    glm_vec3_sub((float *)v1, (float *)p, b);
    glm_vec3_sub((float *)v2, (float *)p, c);
    la = glm_vec3_norm(a), lb = glm_vec3_norm(b), lc = glm_vec3_norm(c);
    glm_vec3_cross(b, c, bc);
    return 2.0f * atan2f(glm_vec3_dot(a, bc), la * lb * lc + glm_vec3_dot(a, b) * lc +
                                                  glm_vec3_dot(a, c) * lb + glm_vec3_dot(b, c) * la);
}

/* Whether p is inside the body: the body's parts are closed surfaces that
 * overlap (the neck runs up into the head, the thighs into the hips), so
 * the generalised winding number counts the parts around p, and p is inside
 * when it is about one or more. Exact for any overlap, unlike the side of a
 * nearest vertex. */
static bool inside_body(const struct mesh *m, const bool *body, const float *p)
{
    float w = 0;

    for (uint32_t i = 0; i < m->ntris; i++) {
        const uint32_t *t = &m->idx[3 * i];

        if (triangle_is_body(m, body, t))
            w += solid_angle(p, &m->pos[3 * t[0]], &m->pos[3 * t[1]], &m->pos[3 * t[2]]);
    }
    return w > 2.0f * GLM_PIf; /* winding number > 1/2 */
}

/* Accuracy on the default avatar (vertices 2-9 mm apart on the face, up to
 * ~18 mm round the torso): within about 1 mm of the exact point-to-mesh
 * distance within a few centimetres of the skin, an overestimate of at most
 * the vertex spacing further out; inside, the depth is measured to the
 * nearest surface, which may be a part's hidden end (the neck inside the
 * head), so depths are underestimates. The sign is exact. Cost: one pass
 * over the mesh, about a millisecond; meant for checks, not inner loops. */
float body_distance(const struct avatar *a, const vec3 p)
{
    const struct mesh *m = &a->mesh;
    bool body[SKEL_MAX_BONES];
    float best = FLT_MAX, dist;
    uint32_t near = 0;

    body_mask(&a->skel, body);
    for (uint32_t i = 0; i < m->nverts; i++) {
        float d = glm_vec3_distance2((float *)p, &m->pos[3 * i]);

        if (d < best && vertex_is_body(m, body, i))
            best = d, near = i;
    }
    if (best == FLT_MAX)
        return FLT_MAX;
    dist = vertex_distance(p, &m->pos[3 * near], &m->nrm[3 * near]);
    return inside_body(m, body, p) ? -dist : dist;
}

/* --- the grid --- */

/* Cells as wide as the reach, so the 27 around p hold all skin within it,
 * over the body's bounding box (one padding cell each side): each cell's
 * vertices stored together (by a counting sort), positions copied
 * alongside, so a query reads a few short runs and a point far from the
 * body none. */
#define GRID_CELL BODY_GRID_REACH
#define GRID_CELLS_MAX (1 << 20)

struct body_grid {
    const struct mesh *m;
    vec3 lo;          /* the corner of cell (0, 0, 0) */
    int dim[3];       /* cells along x, y, z */
    uint32_t *start;  /* per cell: its first entry; one more at the end */
    uint32_t *vert;   /* per entry: the vertex */
    float *pos;       /* per entry: its position */
};

/* The cell of p along each axis (may be outside the grid). */
static void cell_of(const struct body_grid *g, const float *p, int c[3])
{
    for (int k = 0; k < 3; k++)
        c[k] = (int)floorf((p[k] - g->lo[k]) / GRID_CELL);
}

static int cell_index(const struct body_grid *g, const int c[3])
{
    for (int k = 0; k < 3; k++)
        if (c[k] < 0 || c[k] >= g->dim[k])
            return -1;
    return (c[2] * g->dim[1] + c[1]) * g->dim[0] + c[0];
}

/* The bounding box of the body's vertices, padded by a cell, into g's
 * lo and dim. Returns the number of cells, 0 for no body skin. */
static size_t grid_box(const struct mesh *m, const bool *body, struct body_grid *g)
{
    vec3 lo = {FLT_MAX, FLT_MAX, FLT_MAX}, hi = {-FLT_MAX, -FLT_MAX, -FLT_MAX};
    size_t n = 1;

    for (uint32_t v = 0; v < m->nverts; v++) {
        if (!vertex_is_body(m, body, v))
            continue;
        glm_vec3_minv(lo, &m->pos[3 * v], lo);
        glm_vec3_maxv(hi, &m->pos[3 * v], hi);
    }
    if (lo[0] > hi[0])
        return 0;
    for (int k = 0; k < 3; k++) {
        g->lo[k] = lo[k] - GRID_CELL;
        g->dim[k] = (int)floorf((hi[k] - g->lo[k]) / GRID_CELL) + 2;
        n *= (size_t)g->dim[k];
    }
    return n;
}

int body_grid_new(const struct avatar *a, struct body_grid **out)
{
    const struct mesh *m = &a->mesh;
    struct body_grid *g = calloc(1, sizeof(*g));
    bool body[SKEL_MAX_BONES];
    size_t ncells;

    if (!g)
        return -ENOMEM;
    g->m = m;
    body_mask(&a->skel, body);
    ncells = grid_box(m, body, g);
    if (ncells > GRID_CELLS_MAX) {
        free(g);
        return -EINVAL;
    }
    g->start = calloc(ncells + 1, sizeof(uint32_t));
    g->vert = malloc(sizeof(uint32_t) * (m->nverts ? m->nverts : 1));
    g->pos = malloc(sizeof(float) * 3 * (m->nverts ? m->nverts : 1));
    if (!g->start || !g->vert || !g->pos) {
        body_grid_free(g);
        return -ENOMEM;
    }
    /* count per cell, then each cell's start, then place */
    for (uint32_t v = 0; v < m->nverts; v++) {
        int c[3];

        if (!vertex_is_body(m, body, v))
            continue;
        cell_of(g, &m->pos[3 * v], c);
        g->start[cell_index(g, c) + 1]++;
    }
    for (size_t c = 1; c <= ncells; c++)
        g->start[c] += g->start[c - 1];
    for (uint32_t v = 0; v < m->nverts; v++) {
        int c[3];
        uint32_t e;

        if (!vertex_is_body(m, body, v))
            continue;
        cell_of(g, &m->pos[3 * v], c);
        /* start[cell] counts up as its entries are placed, then is put back */
        e = g->start[cell_index(g, c)]++;
        g->vert[e] = v;
        glm_vec3_copy(&m->pos[3 * v], &g->pos[3 * e]);
    }
    for (size_t c = ncells; c > 0; c--)
        g->start[c] = g->start[c - 1];
    g->start[0] = 0;
    *out = g;
    return 0;
}

void body_grid_free(struct body_grid *g)
{
    if (!g)
        return;
    free(g->start);
    free(g->vert);
    free(g->pos);
    free(g);
}

float body_grid_distance(const struct body_grid *g, const vec3 p)
{
    float best = BODY_GRID_REACH * BODY_GRID_REACH;
    uint32_t near = UINT32_MAX;
    int c[3];
    vec3 off;
    float d;

    cell_of(g, p, c);
    for (int dz = -1; dz <= 1; dz++)
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                int cell = cell_index(g, (int[3]){c[0] + dx, c[1] + dy, c[2] + dz});

                if (cell < 0)
                    continue;
                for (uint32_t e = g->start[cell]; e < g->start[cell + 1]; e++) {
                    float d2 = glm_vec3_distance2((float *)p, &g->pos[3 * e]);

                    if (d2 < best)
                        best = d2, near = g->vert[e];
                }
            }
    if (near == UINT32_MAX)
        return BODY_GRID_REACH;
    glm_vec3_sub((float *)p, &g->m->pos[3 * near], off);
    /* As vertex_distance: the tangent plane's distance near the vertex. */
    d = vertex_distance(p, &g->m->pos[3 * near], &g->m->nrm[3 * near]);
    return glm_vec3_dot(off, &g->m->nrm[3 * near]) < 0.0f ? -d : d;
}
