#include "store/sign.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

int sign_motion(const struct store_sign *s, const struct inventory *inv, const struct collide_body *body,
                const float *neutral, const struct synth_opts *opts, struct motion *m,
                struct desc_error *err)
{
    const struct avatar *a = body->avatar;
    json_error_t jerr;
    json_t *j;
    struct desc d;
    int rc;

    memset(err, 0, sizeof(*err));
    if (!s->description && !s->keys)
        return desc_fail(err, "description", "is required");
    j = json_loads(s->description ? s->description : s->keys, 0, &jerr);
    if (!j)
        return desc_fail(err, s->description ? "description" : "keys", "is not JSON: %s", jerr.text);
    if (s->description) {
        rc = desc_parse(j, inv, &d, err);
        if (rc == 0)
            rc = synth_sign(&d, body, neutral, opts, m, err);
    } else {
        rc = motion_from_keys(j, &a->skel, neutral, a->mesh.nmorphs,
                              (const char(*)[MESH_MORPH_NAME_MAX])a->mesh.morph_names, m,
                              err->message, sizeof(err->message));
        if (rc < 0)
            snprintf(err->field, sizeof(err->field), "keys");
        else if (opts && opts->left_handed)
            synth_mirror(&a->skel, m);
    }
    json_decref(j);
    return rc;
}

int sign_neutral(struct store *st, const struct avatar *a, float *out)
{
    struct motion m;
    int64_t id;
    int rc = store_posture_id(st, &id);

    if (rc == 0)
        rc = store_motion_get(st, id, a->id, &m);
    if (rc < 0)
        return rc;
    if (m.nbones != a->skel.n || m.nframes < 1) {
        motion_free(&m);
        return -EIO;
    }
    memcpy(out, m.frames, sizeof(float) * 3 * (size_t)a->skel.n);
    motion_free(&m);
    return 0;
}
