/* mesh: a skinned triangle mesh with face morph targets, as an avatar
 * keeps it and the glTF writer sends it. In the rest (bind) pose, in world
 * space (metres, +Y up, facing +Z). */
#ifndef ZHEST_MESH_H
#define ZHEST_MESH_H

#include <stdint.h>

#define MESH_MORPH_NAME_MAX 32
#define MESH_INFLUENCES 4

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
};

/* Frees a mesh's arrays (not the struct itself) and zeroes it. Safe on a
 * zeroed mesh. */
void mesh_free(struct mesh *m);

#endif
