/* motionjson: Motion JSON (DESIGN.md 5) written straight into one growing
 * buffer, the same document as motion_to_json gives once dumped: fps,
 * avatar, bones, frames in degrees to two decimals, morphs {names, frames}
 * as weights to three decimals, segments, and words when given. Numbers
 * are written as fixed-point decimals from integers, with no tree and no
 * allocation per value, for answers of hundreds of thousands of numbers. */
#ifndef ZHEST_MOTIONJSON_H
#define ZHEST_MOTIONJSON_H

#include <stddef.h>

#include <jansson.h>

#include "model/motion.h"
#include "model/skeleton.h"

/* Writes m on skeleton s for avatar avatar_id; segments (an array, NULL
 * for []) and words (NULL: no "words" member) are borrowed. On success
 * *out (malloc'd, NUL-terminated, the caller's) holds *len bytes. Returns
 * 0, -EINVAL (a motion that does not fit s) or -ENOMEM. */
int motionjson_write(const struct motion *m, const struct skel *s, const char *avatar_id,
                     const json_t *segments, const json_t *words, char **out, size_t *len);

#endif
