/* loft: a small builder for skinned triangle meshes made of lofted rings.
 *
 * Parts are emitted as grids of vertices (rows of cols+1 vertices, the last
 * column repeating the first for the UV seam) with optional pole vertices,
 * then triangulated counter-clockwise seen from outside. Normals come from
 * the finished triangles, so every part is smooth without hand-made normals.
 * A builder in "mirror" mode negates x, reverses winding and remaps bones,
 * which is how the right side is made from the code of the left side. */
#ifndef ZHEST_LOFT_H
#define ZHEST_LOFT_H

#include <stdbool.h>
#include <stdint.h>

#include "model/mesh.h"
#include "model/skeleton.h"

/* One vertex as a part generator describes it. Joint slots may repeat a
 * bone or hold zero weights; loft_push merges and normalises them. */
struct loft_vtx {
    vec3 pos;
    vec2 uv;
    vec3 color;
    int joints[MESH_INFLUENCES];
    float weights[MESH_INFLUENCES];
};

/* One ring of a loft: centre c, axes a and b (a x b points along the loft),
 * radii along a and b, superellipse exponent (2 = ellipse), texture v, and
 * the colour and skin shared by the ring. Radii 0 at either end make a
 * single pole vertex that closes the loft. */
struct loft_station {
    vec3 c, a, b;
    float ra, rb;
    float expo;
    float v;
    vec3 color;
    int joints[MESH_INFLUENCES];
    float weights[MESH_INFLUENCES];
};

struct loft {
    struct mesh out; /* the arrays being built; nverts/ntris used */
    uint32_t vcap, tcap;
    uint8_t *part; /* part tag per vertex, for morphs and tests */
    uint32_t (*weld)[2]; /* seam pairs whose normals are shared */
    uint32_t nweld, wcap;
    uint8_t cur_part;
    bool mirror;
    uint8_t bone_map[SKEL_MAX_BONES]; /* left bone -> right bone when mirroring */
};

/* Starts an empty builder. Always succeeds. */
void loft_init(struct loft *m);

/* Frees whatever the builder still owns and zeroes it. */
void loft_free(struct loft *m);

/* Appends a vertex (mirrored if the builder mirrors) and writes its index to
 * *out. Returns 0, -ENOMEM, or -EINVAL for a vertex with no weight. */
int loft_push(struct loft *m, const struct loft_vtx *v, uint32_t *out);

/* Appends triangle (a, b, c), counter-clockwise seen from outside in the
 * unmirrored frame. Returns 0 or -ENOMEM. */
int loft_tri(struct loft *m, uint32_t a, uint32_t b, uint32_t c);

/* Triangulates vertices laid out from `first` as [start pole] rows x
 * (cols + 1) [end pole]. Rows advance along the surface's "length" and
 * columns around it so that (column step) x (row step) points outwards.
 * `closed` joins the seam columns' normals. Returns 0 or -ENOMEM. */
int loft_grid(struct loft *m, uint32_t first, int rows, int cols, bool start_pole,
                    bool end_pole, bool closed);

/* Emits the rings of `n` stations with `cols` columns and triangulates them.
 * Returns 0, -ENOMEM or -EINVAL. */
int loft_rings(struct loft *m, const struct loft_station *st, int n, int cols);

/* Computes smooth unit normals from the triangles (area weighted, seams
 * shared). Always succeeds. */
void loft_normals(struct loft *m);

/* Moves the built arrays (and any morphs placed in m->out) into *out, which
 * then owns them (free with avatar_free), and frees the rest of the
 * builder. Returns 0, or -EINVAL for an empty mesh (the builder is kept). */
int loft_release(struct loft *m, struct mesh *out);

#endif
