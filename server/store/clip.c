#include "store/clip.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/transition.h"
#include "formats/bvh.h"
#include "formats/retarget.h"

#define CLIP_MAX_FRAMES 3600 /* two minutes at 30 fps */
/* The plausible range of koef at MOTION_FPS: a hand between signs moves at
 * 0.25 to 15 m/s, 120 to 2 frames per metre (the default is 8). Outside it
 * a clip is a mistake (a held pose, a wrong fps), and one such clip made a
 * one-sign sentence 3.5 s and 16 MB. */
#define KOEF_MIN 2.0f
#define KOEF_MAX 120.0f

/* Adds a bone name the avatar does not have to the refusal in err: a clip
 * is retargeted to the avatar already, so every name must be one of its
 * bones (a clip of someone else's names would import as the rest pose). */
static void unknown_name(char *err, size_t errlen, const char *name, size_t b)
{
    size_t n = strlen(err);

    if (n == 0)
        snprintf(err, errlen, "bones: not bones of the avatar: %s (bones[%zu])", name, b);
    else if (n + 1 < errlen)
        snprintf(err + n, errlen - n, ", %s (bones[%zu])", name, b);
}

/* Reads the clip's frames into m (avatar order, radians). */
static int read_frames(const struct avatar *a, const json_t *bones, const json_t *frames,
                       struct motion *m, char *err, size_t errlen)
{
    int map[SKEL_MAX_BONES * 2];
    size_t nb = json_array_size(bones), f;
    const json_t *row;

    if (nb == 0 || nb > SKEL_MAX_BONES * 2) {
        snprintf(err, errlen, "bones: an array of bone names");
        return -EINVAL;
    }
    for (size_t b = 0; b < nb; b++) {
        const char *name = json_string_value(json_array_get(bones, b));

        map[b] = name ? skel_find(&a->skel, name) : -1;
        if (map[b] < 0)
            unknown_name(err, errlen, name ? name : "(not a string)", b);
    }
    if (err[0])
        return -EINVAL;
    m->frames = calloc(sizeof(float) * 3 * (size_t)a->skel.n, (size_t)m->nframes);
    if (!m->frames)
        return -ENOMEM;
    json_array_foreach(frames, f, row) {
        if (json_array_size(row) != 3 * nb) {
            snprintf(err, errlen, "frames[%zu]: 3 angles per bone of \"bones\"", f);
            return -EINVAL;
        }
        for (size_t c = 0; c < 3 * nb; c++) {
            const json_t *v = json_array_get(row, c);

            if (!json_is_number(v) || !isfinite(json_number_value(v))) {
                snprintf(err, errlen, "frames[%zu][%zu]: a number of degrees", f, c);
                return -EINVAL;
            }
            if (map[c / 3] >= 0)
                m->frames[f * 3 * (size_t)a->skel.n + 3 * (size_t)map[c / 3] + c % 3] =
                    glm_rad((float)json_number_value(v));
        }
    }
    return 0;
}

/* Stores clip m of avatar a unless its koef is out of range (a clip that
 * moves less than a centimetre is kept: the estimate skips it). */
static int keep(struct store *st, const struct avatar *a, const char *name, const struct motion *m,
                char *err, size_t errlen)
{
    float k;
    int rc = 0;

    if (transition_estimate_koef(&a->skel, m, 1, &k) == 0 && !(k >= KOEF_MIN && k <= KOEF_MAX)) {
        snprintf(err, errlen, "frames: the clip moves at %.4g frames per metre; koef must be %g to %g",
                 (double)k, (double)KOEF_MIN, (double)KOEF_MAX);
        rc = -EINVAL;
    }
    if (rc == 0)
        rc = store_clip_put(st, name, a->id, m);
    if (rc < 0 && rc != -EINVAL)
        snprintf(err, errlen, "cannot store the clip");
    return rc;
}

int clip_import(struct store *st, const struct avatar *a, const char *name, const json_t *motion,
                char *err, size_t errlen)
{
    const json_t *fps = json_object_get(motion, "fps"), *frames = json_object_get(motion, "frames");
    struct motion m = {.nbones = a->skel.n};
    int rc;

    err[0] = '\0';
    if (!json_is_integer(fps) || json_integer_value(fps) < 1 || json_integer_value(fps) > 1000) {
        snprintf(err, errlen, "fps: frames per second, 1 to 1000");
        return -EINVAL;
    }
    if (!json_is_array(frames) || json_array_size(frames) < 2 ||
        json_array_size(frames) > CLIP_MAX_FRAMES) {
        snprintf(err, errlen, "frames: 2 to %d frames", CLIP_MAX_FRAMES);
        return -EINVAL;
    }
    m.fps = (int)json_integer_value(fps);
    m.nframes = (int)json_array_size(frames);
    rc = read_frames(a, json_object_get(motion, "bones"), frames, &m, err, errlen);
    if (rc == 0)
        rc = keep(st, a, name, &m, err, errlen);
    else if (rc != -EINVAL)
        snprintf(err, errlen, "cannot store the clip");
    free(m.frames);
    return rc;
}

int clip_import_bvh(struct store *st, const struct avatar *a, const char *name, const char *text,
                    size_t len, char *err, size_t errlen)
{
    struct bvh *b = calloc(1, sizeof(*b));
    struct motion m = {0};
    int driven[SKEL_MAX_BONES];
    char why[512];
    int rc = b ? 0 : -ENOMEM;

    err[0] = why[0] = '\0';
    if (rc == 0)
        rc = bvh_parse(text, len, b, why, sizeof(why));
    if (rc == 0)
        rc = retarget_bvh(b, &a->skel, &m, driven, why, sizeof(why));
    if (rc == 0 && (m.nframes < 2 || m.nframes > CLIP_MAX_FRAMES)) {
        snprintf(why, sizeof(why), "%d frames at %d fps; a clip is 2 to %d", m.nframes, MOTION_FPS,
                 CLIP_MAX_FRAMES);
        rc = -EINVAL;
    }
    if (rc == -EINVAL)
        snprintf(err, errlen, "bvh: %s", why);
    /* Retargeted, it is a clip like a Motion JSON one: same check, same row. */
    if (rc == 0)
        rc = keep(st, a, name, &m, err, errlen);
    else if (rc != -EINVAL)
        snprintf(err, errlen, "cannot read the clip");
    motion_free(&m);
    if (b)
        bvh_free(b);
    free(b);
    return rc;
}

int clip_koef(struct store *st, const struct avatar *a, float *koef, int *nclips)
{
    struct motion *clips = NULL;
    char buf[32];
    char *end;
    int n = 0, rc = store_clips_get(st, a->id, &clips, &n);

    if (rc < 0)
        return rc;
    *nclips = n;
    rc = n ? transition_estimate_koef(&a->skel, clips, n, koef) : -ENOENT;
    if (rc == 0 && !(*koef >= KOEF_MIN && *koef <= KOEF_MAX))
        rc = -ERANGE; /* clips stored before the range was checked: keep the setting */
    for (int i = 0; i < n; i++)
        motion_free(&clips[i]);
    free(clips);
    if (rc == 0) {
        snprintf(buf, sizeof(buf), "%.4g", (double)*koef);
        return store_setting_put(st, "koef", buf);
    }
    *nclips = 0;
    rc = store_setting_get(st, "koef", buf, sizeof(buf));
    if (rc == -ENOENT) {
        snprintf(buf, sizeof(buf), "%g", (double)TRANSITION_KOEF_DEFAULT);
        rc = store_setting_put(st, "koef", buf);
    }
    if (rc < 0)
        return rc;
    *koef = strtof(buf, &end);
    return *end || !(*koef >= KOEF_MIN && *koef <= KOEF_MAX) ? -EINVAL : 0;
}
