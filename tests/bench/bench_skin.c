/* Forward kinematics and C linear blend skinning (positions and normals)
 * of the default avatar, per frame. Prints figures; asserts nothing. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "model/avatar.h"

static double now_us(void)
{
    struct timespec t;

    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e6 + (double)t.tv_nsec / 1e3;
}

/* A moving pose: every angle a different slow sine, so no frame repeats. */
static void pose(const struct skel *s, int frame, float *angles)
{
    for (int i = 0; i < 3 * s->n; i++)
        angles[i] = 0.4f * sinf(0.05f * (float)frame + 0.7f * (float)i);
}

/* v' = sum w G_i (v - rest_i), n' = sum w R_i n: the paper's formula with
 * translation-only bind matrices. */
static void skin(const struct mesh *m, const mat4 *g, const vec3 *rest, float *pos, float *nrm)
{
    for (uint32_t i = 0; i < m->nverts; i++) {
        vec3 p = {0, 0, 0}, n = {0, 0, 0};

        for (int j = 0; j < MESH_INFLUENCES; j++) {
            float w = m->weights[4 * i + j];
            int b = m->joints[4 * i + j];
            vec3 local, t;

            if (w == 0)
                break; /* slots are sorted, heaviest first */
            glm_vec3_sub(&m->pos[3 * i], (float *)rest[b], local);
            glm_mat4_mulv3((vec4 *)g[b], local, 1, t);
            glm_vec3_muladds(t, w, p);
            glm_mat4_mulv3((vec4 *)g[b], &m->nrm[3 * i], 0, t);
            glm_vec3_muladds(t, w, n);
        }
        glm_vec3_normalize(n);
        glm_vec3_copy(p, &pos[3 * i]);
        glm_vec3_copy(n, &nrm[3 * i]);
    }
}

int main(void)
{
    struct avatar a;
    float angles[3 * SKEL_MAX_BONES];
    mat4 g[SKEL_MAX_BONES];
    vec3 rest[SKEL_MAX_BONES];
    float *pos = NULL, *nrm = NULL, sink = 0;
    const int fk_frames = 200000, skin_frames = 200;
    double t0, gen_us;
    int rc = 1;

    t0 = now_us();
    if (avatar_generate(&a) < 0)
        return 1;
    gen_us = now_us() - t0;
    pos = malloc(3 * sizeof(float) * a.mesh.nverts);
    nrm = malloc(3 * sizeof(float) * a.mesh.nverts);
    if (!pos || !nrm)
        goto fail;
    skel_rest_positions(&a.skel, rest);

    t0 = now_us();
    for (int f = 0; f < fk_frames; f++) {
        pose(&a.skel, f, angles);
        skel_fk(&a.skel, angles, g);
        sink += g[a.skel.n - 1][3][0];
    }
    printf("fk_per_frame_us %.3f\n", (now_us() - t0) / fk_frames);

    t0 = now_us();
    for (int f = 0; f < skin_frames; f++) {
        pose(&a.skel, f, angles);
        skel_fk(&a.skel, angles, g);
        skin(&a.mesh, g, rest, pos, nrm);
        sink += pos[0];
    }
    printf("skin_per_frame_us %.1f\n", (now_us() - t0) / skin_frames);
    printf("avatar_generate_ms %.1f\n", gen_us / 1e3);
    printf("avatar_vertices %u\navatar_triangles %u\navatar_morphs %d\n", a.mesh.nverts, a.mesh.ntris,
           a.mesh.nmorphs);
    if (!isfinite(sink))
        printf("sink %f\n", sink); /* keeps the loops from being optimised away */
    rc = 0;
fail:
    free(pos);
    free(nrm);
    avatar_free(&a);
    return rc;
}
