/* motionbin: a motion as binary, application/vnd.zhest.motion, for
 * clients that ask for it (the page): no number to format or parse but in
 * one small JSON header. Little-endian throughout (README "Binary
 * motions"):
 *
 *   offset  size  field
 *   0       4     magic "ZHM1"
 *   4       2     version, 1
 *   6       2     fps
 *   8       2     nbones (3 channels each, skeleton order)
 *   10      2     nmorphs
 *   12      4     nframes
 *   16      4     meta: bytes of the UTF-8 JSON that follows
 *   20      meta  {"avatar", "bones": [...], "morphs": [names],
 *                  "segments": [...], "words": [...] (when the answer has them)}
 *   then 0 or 1 zero byte, so that what follows starts at an even offset
 *   then    nframes * nbones * 3 int16: angles in centidegrees (x, y, z per
 *           bone); an angle beyond +-327.67 degrees is brought into range by
 *           whole turns, which is the same rotation
 *   then    nframes * nmorphs uint16: morph weights in thousandths (0..1000)
 *
 * The numbers are those of the JSON form (the same rounding). */
#ifndef ZHEST_MOTIONBIN_H
#define ZHEST_MOTIONBIN_H

#include <stddef.h>

#include <jansson.h>

#include "model/motion.h"
#include "model/skeleton.h"

#define MOTIONBIN_TYPE "application/vnd.zhest.motion"
#define MOTIONBIN_HEADER 20

/* Writes m as above; segments and words are borrowed (NULL: [] and none).
 * On success *out (malloc'd, the caller's) holds *len bytes. Returns 0,
 * -EINVAL (a motion that does not fit s, or above 65535 bones, morphs or
 * fps) or -ENOMEM. */
int motionbin_write(const struct motion *m, const struct skel *s, const char *avatar_id,
                    const json_t *segments, const json_t *words, unsigned char **out, size_t *len);

#endif
