/* vrmin: the VRM parts of a humanoid glTF read in (formats/gltfin.h uses
 * them): which node is each bone of the conventions, from VRM 1.0's
 * VRMC_vrm humanoid or VRM 0.x's VRM humanoid (whose thumb is named one
 * joint further out: its thumbProximal is our ThumbMetacarpal), and which
 * blends of the file's morph targets make each ARKit face morph of ours:
 * targets already named as ARKit blendshapes, VRM 1.0 expressions (custom
 * ones named as ARKit blendshapes, and the presets), VRM 0.x blend shape
 * groups (their presets). A preset that moves both sides (blink, happy)
 * becomes the Left and Right morphs of that name, each taking one half of
 * the face. */
#ifndef ZHEST_VRMIN_H
#define ZHEST_VRMIN_H

#include <jansson.h>

#include "model/mesh.h"
#include "model/skeleton.h"

/* What was wrong with a file read in: the JSON path of the offending field
 * ("extensions.VRMC_vrm.humanoid.humanBones.leftHand", "accessors[3]") and
 * a sentence for people. */
struct gltf_fault {
    char field[128];
    char message[256];
};

enum vrmin_version { VRMIN_NONE = 0, VRMIN_0 = 1, VRMIN_1 = 2 };

/* The node of each bone of skeleton def (the conventions' names), into
 * node_of[0..def->n-1] (-1 for a bone the file does not name), and which
 * VRM the file is (*version; VRMIN_NONE for a glTF humanoid without VRM,
 * whose nodes are named as our bones or Mixamo's). nnodes is the length
 * of the file's nodes. Returns 0, or -EINVAL with *fault filled: no
 * humanoid in it, a bone that names no node, or one node named twice. */
int vrmin_bones(const json_t *root, const struct skel *def, int nnodes, int *node_of,
                int *version, struct gltf_fault *fault);

#define VRMIN_MAX_BINDS 16

/* One morph target of one glTF mesh, and how much of it. */
struct vrmin_bind {
    int mesh, target;
    float weight;
};

/* An ARKit morph of ours: the sum of its binds, over the whole face
 * (side 0) or over the face's own left (+1: +x) or right (-1) half. */
struct vrmin_morph {
    char name[MESH_MORPH_NAME_MAX];
    int side, nbinds;
    struct vrmin_bind binds[VRMIN_MAX_BINDS];
};

#define VRMIN_MAX_MORPHS 64

/* The ARKit morphs this file can give, into out[0..*n-1] (at most
 * VRMIN_MAX_MORPHS). mesh_targets[m] is the number of morph targets of
 * glTF mesh m (of nmeshes); binds naming other meshes or targets are
 * dropped. Returns 0 (no morph at all is fine: the face stays still). */
int vrmin_morphs(const json_t *root, int version, const int *mesh_targets, int nmeshes,
                 struct vrmin_morph *out, int *n);

#endif
