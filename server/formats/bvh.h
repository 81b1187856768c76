/* bvh: Biovision Hierarchy motion files, written from a skeleton and a
 * motion, and read into joints and channel values.
 *
 * A joint's local transform is T(translation) * R, with R the product of
 * its rotation channels in the order they are listed (CHANNELS 3 Zrotation
 * Xrotation Yrotation is R = Rz * Rx * Ry, the conventions' order "ZXY"),
 * angles in degrees. The translation is the OFFSET, except that position
 * channels, where a joint has them, give that coordinate absolutely (as
 * Blender and three.js read them). Rest is every rotation zero. */
#ifndef ZHEST_BVH_H
#define ZHEST_BVH_H

#include <stddef.h>

#include <cglm/cglm.h>

#include "model/motion.h"
#include "model/skeleton.h"

#define BVH_MAX_JOINTS 256
#define BVH_NAME_MAX 64

enum bvh_channel { BVH_XPOS, BVH_YPOS, BVH_ZPOS, BVH_XROT, BVH_YROT, BVH_ZROT };

struct bvh_joint {
    char name[BVH_NAME_MAX];
    int parent; /* -1 for the root; parents precede children */
    vec3 offset;
    int nchannels;
    int channels[6]; /* enum bvh_channel, in file order */
    int first;       /* where its channels start in a frame */
    int has_end;
    vec3 end; /* the End Site's offset, when has_end */
};

struct bvh {
    int njoints;
    struct bvh_joint joints[BVH_MAX_JOINTS];
    int nchannels; /* values per frame */
    int nframes;
    double frame_time; /* seconds */
    float *values;     /* nframes * nchannels, as in the file */
};

/* Writes motion m of skeleton s as BVH text: the bones as joints in
 * skeleton order (depth first), OFFSETs in metres, an End Site at the tail
 * of every bone without children, CHANNELS in each bone's own rotation
 * order, and for the root also its position (the root's rest offset every
 * frame, the conventions having no root translation; its OFFSET is 0).
 * On success *out is malloc'd, owned by the caller, NUL-terminated, and
 * *len its length. Returns 0, -EINVAL or -ENOMEM. */
int bvh_write(const struct skel *s, const struct motion *m, char **out, size_t *len);

/* Parses BVH text (len bytes, need not be NUL-terminated): one ROOT,
 * JOINTs and End Sites nested in braces, CHANNELS in any order, MOTION
 * with Frames and Frame Time. On success *b owns its values (bvh_free).
 * Returns 0, or -EINVAL with the reason and its line in err, or -ENOMEM. */
int bvh_parse(const char *text, size_t len, struct bvh *b, char *err, size_t errlen);

void bvh_free(struct bvh *b);

/* Forward kinematics of frame f (or the rest pose for f < 0): every
 * joint's global matrix into global[0..njoints-1] (caller-owned). */
void bvh_fk(const struct bvh *b, int f, mat4 *global);

#endif
