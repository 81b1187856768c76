/* mesh: a skinned triangle mesh with face morph targets, as an avatar
 * keeps it and the glTF writer sends it. In the rest (bind) pose, in world
 * space (metres, +Y up, facing +Z). */
#ifndef ZHEST_MESH_H
#define ZHEST_MESH_H

#include <stdint.h>

#define MESH_MORPH_NAME_MAX 32
#define MESH_INFLUENCES 4
#define MESH_MIME_MAX 16

/* A base-colour image as the file carried it: PNG or JPEG bytes, kept as
 * they are (never decoded on the server). */
struct mesh_image {
    char mime[MESH_MIME_MAX]; /* "image/png" or "image/jpeg" */
    uint8_t *data;
    uint32_t len;
};

/* A run of triangles drawn with one base-colour image (-1: none; the
 * vertex colours alone), sampled at TEXCOORD_0. */
struct mesh_part {
    uint32_t first_tri;
    uint32_t ntris;
    int image;
};

struct mesh {
    uint32_t nverts;
    uint32_t ntris;
    float *pos;       /* 3 * nverts */
    float *nrm;       /* 3 * nverts, unit length */
    float *uv;        /* 2 * nverts */
    float *color;     /* 3 * nverts, linear RGB 0..1 (skin, hair, eyes, lips, clothes) */
    uint32_t *idx;    /* 3 * ntris, counter-clockwise seen from outside */
    uint8_t *joints;  /* 4 * nverts, bone indices */
    float *weights;   /* 4 * nverts, each group sums to 1 */
    int nmorphs;
    char (*morph_names)[MESH_MORPH_NAME_MAX]; /* nmorphs ARKit names */
    float *morph_pos; /* nmorphs * 3 * nverts position offsets (TM_m) */
    /* Textures: nparts runs covering the triangles in order, each naming
     * one of nimages images or none. nparts 0: one untextured run. The
     * vertex colours hold the material's baseColorFactor (times COLOR_0),
     * by which glTF multiplies the image. */
    int nparts;
    struct mesh_part *parts;
    int nimages;
    struct mesh_image *images;
};

/* Whether m's parts cover its triangles in order, each naming one of its
 * images (or none), and its images are non-empty PNG or JPEG bytes.
 * Returns 0 or -EINVAL. */
int mesh_check_parts(const struct mesh *m);

/* Frees a mesh's arrays (not the struct itself) and zeroes it. Safe on a
 * zeroed mesh. */
void mesh_free(struct mesh *m);

#endif
