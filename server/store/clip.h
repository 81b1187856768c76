/* clip: recorded clips (transitions recorded from a signer, retargeted to
 * an avatar's skeleton) and the koef of formula (4) they give: stored as
 * the setting "koef", re-estimated whenever clips exist (paper §5). */
#ifndef ZHEST_CLIP_H
#define ZHEST_CLIP_H

#include <stddef.h>

#include <jansson.h>

#include "model/avatar.h"
#include "store/store.h"

/* Imports a recorded clip given as Motion JSON ({"fps", "bones": [names],
 * "frames": [[x,y,z degrees per bone], ...]}) onto avatar a, mapping bones
 * by name (bones the clip lacks keep 0). A clip whose own koef is outside
 * 2..120 frames per metre is refused. Returns 0, or -EINVAL with a message
 * in err naming the field. */
int clip_import(struct store *st, const struct avatar *a, const char *name, const json_t *motion,
                char *err, size_t errlen);

/* The same for a clip recorded as BVH (text, len bytes): read and
 * retargeted to avatar a as `sign import` does (formats/retarget.h: rest
 * pose corrected, resampled to MOTION_FPS, root translation dropped), then
 * checked and stored as above. Returns 0, or -EINVAL with "bvh: why" in
 * err (not BVH; joints that do not map, named; too long) or the koef
 * refusal, or -ENOMEM, or the store's error. */
int clip_import_bvh(struct store *st, const struct avatar *a, const char *name, const char *text,
                    size_t len, char *err, size_t errlen);

/* koef for avatar a: estimated from its recorded clips when there are any
 * and the estimate is within 2..120 (and stored), else the stored setting, else TRANSITION_KOEF_DEFAULT
 * (stored). *nclips gets how many clips it came from. Returns 0 or < 0. */
int clip_koef(struct store *st, const struct avatar *a, float *koef, int *nclips);

#endif
