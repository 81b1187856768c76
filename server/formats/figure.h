/* figure: a humanoid read from a file (formats/gltfin.h) brought to the
 * conventions: turned to face +Z, missing eyes placed on the head, the
 * arms, hands and fingers straightened into the T-pose with their skin
 * (linear blend skinning of a per-bone correction), the feet put on the
 * floor and the hips over the origin, one-sided morphs kept to their half
 * of the face, and the skeleton of the bones it has made, in the default
 * skeleton's order, with tails to the next joint or read off the skin. */
#ifndef ZHEST_FIGURE_H
#define ZHEST_FIGURE_H

#include <stdint.h>

#include "formats/vrmin.h"
#include "model/mesh.h"
#include "model/skeleton.h"

/* A figure as read: our bones' rest starts in world space (present[b]
 * says which the file has), its mesh (joints numbered as in def; morph k's
 * deltas at m.morph_pos + k * 3 * cap_verts) and its morphs' sides. */
struct figure {
    struct skel def;             /* the default skeleton: names, hierarchy, tails */
    int present[SKEL_MAX_BONES];
    vec3 start[SKEL_MAX_BONES];
    struct mesh m;
    uint32_t cap_verts, cap_tris;
    struct vrmin_morph morphs[VRMIN_MAX_MORPHS];
    int nmorphs;
};

/* Brings fg to the conventions in place and writes its skeleton to *out
 * (the mesh's joints renumbered to it). Returns 0, or -EINVAL with *fault
 * filled for a figure that does not stand up along +Y, is not 0.3 to 3 m
 * tall, or whose bones make no skeleton. */
int figure_conform(struct figure *fg, struct skel *out, struct gltf_fault *fault);

#endif
