#include "model/loft.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void loft_init(struct loft *m)
{
    memset(m, 0, sizeof(*m));
    for (int i = 0; i < SKEL_MAX_BONES; i++)
        m->bone_map[i] = (uint8_t)i;
}

void loft_free(struct loft *m)
{
    mesh_free(&m->out);
    free(m->part);
    free(m->weld);
    memset(m, 0, sizeof(*m));
}

/* Grows one array to `cap` elements of `size` bytes; on failure the old
 * block stays valid (and owned by the builder). */
static int grow(void **p, size_t cap, size_t size)
{
    void *q = realloc(*p, cap * size);

    if (!q)
        return -ENOMEM;
    *p = q;
    return 0;
}

static int reserve_verts(struct loft *m)
{
    struct mesh *o = &m->out;
    size_t cap;

    if (o->nverts < m->vcap)
        return 0;
    cap = m->vcap ? 2 * (size_t)m->vcap : 4096;
    if (grow((void **)&o->pos, cap, 3 * sizeof(float)) || grow((void **)&o->nrm, cap, 3 * sizeof(float)) ||
        grow((void **)&o->uv, cap, 2 * sizeof(float)) || grow((void **)&o->color, cap, 3 * sizeof(float)) ||
        grow((void **)&o->joints, cap, MESH_INFLUENCES) ||
        grow((void **)&o->weights, cap, MESH_INFLUENCES * sizeof(float)) || grow((void **)&m->part, cap, 1))
        return -ENOMEM;
    m->vcap = (uint32_t)cap;
    return 0;
}

/* Merges repeated bones, sorts by weight and normalises, so every stored
 * vertex has at most four distinct influences summing to 1 and zeroed
 * unused slots (glTF's rule). */
static int normalise_skin(const struct loft *m, const struct loft_vtx *v, uint8_t *joints, float *weights)
{
    int bone[MESH_INFLUENCES];
    float w[MESH_INFLUENCES];
    int n = 0;
    float sum = 0;

    for (int i = 0; i < MESH_INFLUENCES; i++) {
        int j;

        if (!(v->weights[i] > 0))
            continue;
        for (j = 0; j < n && bone[j] != v->joints[i]; j++)
            ;
        if (j == n) {
            bone[n] = v->joints[i];
            w[n++] = 0;
        }
        w[j] += v->weights[i];
        sum += v->weights[i];
    }
    if (n == 0 || !(sum > 0))
        return -EINVAL;
    for (int i = 1; i < n; i++) /* insertion sort, heaviest first */
        for (int j = i; j > 0 && w[j] > w[j - 1]; j--) {
            float tw = w[j];
            int tb = bone[j];

            w[j] = w[j - 1], bone[j] = bone[j - 1];
            w[j - 1] = tw, bone[j - 1] = tb;
        }
    for (int i = 0; i < MESH_INFLUENCES; i++) {
        joints[i] = i < n ? (m->mirror ? m->bone_map[bone[i]] : (uint8_t)bone[i]) : 0;
        weights[i] = i < n ? w[i] / sum : 0.0f;
    }
    return 0;
}

int loft_push(struct loft *m, const struct loft_vtx *v, uint32_t *out)
{
    struct mesh *o = &m->out;
    uint32_t i = o->nverts;
    int rc = reserve_verts(m);

    if (rc < 0)
        return rc;
    rc = normalise_skin(m, v, &o->joints[MESH_INFLUENCES * i], &o->weights[MESH_INFLUENCES * i]);
    if (rc < 0)
        return rc;
    glm_vec3_copy((float *)v->pos, &o->pos[3 * i]);
    if (m->mirror)
        o->pos[3 * i] = -o->pos[3 * i];
    glm_vec3_zero(&o->nrm[3 * i]);
    o->uv[2 * i] = v->uv[0];
    o->uv[2 * i + 1] = v->uv[1];
    glm_vec3_copy((float *)v->color, &o->color[3 * i]);
    m->part[i] = m->cur_part;
    o->nverts++;
    *out = i;
    return 0;
}

int loft_tri(struct loft *m, uint32_t a, uint32_t b, uint32_t c)
{
    struct mesh *o = &m->out;
    uint32_t *t;

    if (o->ntris >= m->tcap) {
        size_t cap = m->tcap ? 2 * (size_t)m->tcap : 8192;

        if (grow((void **)&o->idx, cap, 3 * sizeof(uint32_t)))
            return -ENOMEM;
        m->tcap = (uint32_t)cap;
    }
    t = &o->idx[3 * o->ntris++];
    /* A mirror image turns counter-clockwise into clockwise. */
    t[0] = a;
    t[1] = m->mirror ? c : b;
    t[2] = m->mirror ? b : c;
    return 0;
}

static int add_weld(struct loft *m, uint32_t a, uint32_t b)
{
    if (m->nweld >= m->wcap) {
        size_t cap = m->wcap ? 2 * (size_t)m->wcap : 1024;

        if (grow((void **)&m->weld, cap, sizeof(m->weld[0])))
            return -ENOMEM;
        m->wcap = (uint32_t)cap;
    }
    m->weld[m->nweld][0] = a;
    m->weld[m->nweld][1] = b;
    m->nweld++;
    return 0;
}

/* The two triangles of each quad between consecutive rows. */
static int grid_quads(struct loft *m, uint32_t row0, int rows, int cols)
{
    int rc = 0;

    for (int r = 0; r + 1 < rows && rc == 0; r++)
        for (int c = 0; c < cols && rc == 0; c++) {
            uint32_t p = row0 + (uint32_t)(r * (cols + 1) + c), q = p + (uint32_t)(cols + 1);

            rc = loft_tri(m, p, p + 1, q + 1);
            if (rc == 0)
                rc = loft_tri(m, p, q + 1, q);
        }
    return rc;
}

int loft_grid(struct loft *m, uint32_t first, int rows, int cols, bool start_pole,
                    bool end_pole, bool closed)
{
    uint32_t row0 = first + (start_pole ? 1 : 0);
    uint32_t last = row0 + (uint32_t)((rows - 1) * (cols + 1));
    int rc = grid_quads(m, row0, rows, cols);

    for (int c = 0; c < cols && rc == 0; c++) {
        uint32_t c0 = (uint32_t)c;

        if (start_pole)
            rc = loft_tri(m, first, row0 + c0 + 1, row0 + c0);
        if (rc == 0 && end_pole)
            rc = loft_tri(m, last + (uint32_t)(cols + 1), last + c0, last + c0 + 1);
    }
    for (int r = 0; r < rows && rc == 0 && closed; r++)
        rc = add_weld(m, row0 + (uint32_t)(r * (cols + 1)), row0 + (uint32_t)(r * (cols + 1) + cols));
    return rc;
}

static bool is_pole(const struct loft_station *s)
{
    return s->ra <= 0 && s->rb <= 0;
}

/* A ring point: the superellipse |u/ra|^e + |w/rb|^e = 1 at angle th. */
static void ring_point(const struct loft_station *s, float th, vec3 out)
{
    float c = cosf(th), sn = sinf(th);
    float e = 2.0f / s->expo;
    float u = copysignf(powf(fabsf(c), e), c) * s->ra;
    float w = copysignf(powf(fabsf(sn), e), sn) * s->rb;

    glm_vec3_copy((float *)s->c, out);
    glm_vec3_muladds((float *)s->a, u, out);
    glm_vec3_muladds((float *)s->b, w, out);
}

static void station_vtx(const struct loft_station *s, struct loft_vtx *v)
{
    memset(v, 0, sizeof(*v));
    glm_vec3_copy((float *)s->c, v->pos);
    glm_vec3_copy((float *)s->color, v->color);
    memcpy(v->joints, s->joints, sizeof(v->joints));
    memcpy(v->weights, s->weights, sizeof(v->weights));
    v->uv[0] = 0.5f;
    v->uv[1] = s->v;
}

/* One ring of cols + 1 vertices; the seam vertex copies the first exactly. */
static int push_ring(struct loft *m, const struct loft_station *s, int cols)
{
    struct loft_vtx v;
    uint32_t id;
    int rc = 0;

    station_vtx(s, &v);
    for (int c = 0; c <= cols && rc == 0; c++) {
        ring_point(s, 2.0f * GLM_PIf * (float)(c % cols) / (float)cols, v.pos);
        v.uv[0] = (float)c / (float)cols;
        rc = loft_push(m, &v, &id);
    }
    return rc;
}

int loft_rings(struct loft *m, const struct loft_station *st, int n, int cols)
{
    bool p0 = n > 0 && is_pole(&st[0]), p1 = n > 1 && is_pole(&st[n - 1]);
    uint32_t first = m->out.nverts, id;
    struct loft_vtx v;
    int rc = 0;

    if (n - p0 - p1 < 1 || cols < 3)
        return -EINVAL;
    for (int i = 0; i < n && rc == 0; i++) {
        if ((i == 0 && p0) || (i == n - 1 && p1)) {
            station_vtx(&st[i], &v);
            rc = loft_push(m, &v, &id);
        } else {
            rc = push_ring(m, &st[i], cols);
        }
    }
    if (rc == 0)
        rc = loft_grid(m, first, n - p0 - p1, cols, p0, p1, true);
    return rc;
}

void loft_normals(struct loft *m)
{
    struct mesh *o = &m->out;
    float *n = o->nrm;

    memset(n, 0, 3 * sizeof(float) * o->nverts);
    for (uint32_t t = 0; t < o->ntris; t++) {
        const uint32_t *k = &o->idx[3 * t];
        vec3 e1, e2, f;

        glm_vec3_sub(&o->pos[3 * k[1]], &o->pos[3 * k[0]], e1);
        glm_vec3_sub(&o->pos[3 * k[2]], &o->pos[3 * k[0]], e2);
        glm_vec3_cross(e1, e2, f); /* length = twice the area: area weighting */
        for (int j = 0; j < 3; j++)
            glm_vec3_add(&n[3 * k[j]], f, &n[3 * k[j]]);
    }
    for (uint32_t w = 0; w < m->nweld; w++) {
        float *a = &n[3 * m->weld[w][0]], *b = &n[3 * m->weld[w][1]];

        glm_vec3_add(a, b, a);
        glm_vec3_copy(a, b);
    }
    for (uint32_t i = 0; i < o->nverts; i++) {
        float *v = &n[3 * i];

        if (glm_vec3_norm(v) > 0)
            glm_vec3_normalize(v);
        else
            glm_vec3_copy(GLM_YUP, v); /* an isolated vertex: any unit vector */
    }
}

/* Shrinks an array to exactly `count` elements; keeps the old one if the
 * allocator declines (it is still large enough). */
static void fit(void **p, size_t count, size_t size)
{
    void *q = realloc(*p, count ? count * size : 1);

    if (q)
        *p = q;
}

int loft_release(struct loft *m, struct mesh *out)
{
    struct mesh *o = &m->out;

    if (o->nverts == 0 || o->ntris == 0)
        return -EINVAL;
    fit((void **)&o->pos, o->nverts, 3 * sizeof(float));
    fit((void **)&o->nrm, o->nverts, 3 * sizeof(float));
    fit((void **)&o->uv, o->nverts, 2 * sizeof(float));
    fit((void **)&o->color, o->nverts, 3 * sizeof(float));
    fit((void **)&o->joints, o->nverts, MESH_INFLUENCES);
    fit((void **)&o->weights, o->nverts, MESH_INFLUENCES * sizeof(float));
    fit((void **)&o->idx, o->ntris, 3 * sizeof(uint32_t));
    *out = *o;
    memset(o, 0, sizeof(*o));
    loft_free(m);
    return 0;
}
