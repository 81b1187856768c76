#include "store/record.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "formats/bvh.h"
#include "formats/retarget.h"
#include "notation/text.h"

#define GLOSS_CHARS 64
#define WORD_CHARS 64
#define NOTE_BYTES 1000

static int bad(struct record_error *err, const char *field, const char *msg)
{
    snprintf(err->field, sizeof(err->field), "%s", field);
    snprintf(err->message, sizeof(err->message), "%s", msg);
    return -EINVAL;
}

static int check_input(const struct record_sign *in, struct record_error *err)
{
    if (!text_line(in->gloss, GLOSS_CHARS, STORE_GLOSS_MAX))
        return bad(err, "gloss", "a gloss of 1 to 64 characters");
    if (in->nwords < 1 || in->nwords > STORE_MAX_WORDS)
        return bad(err, "words", "1 to 32 words");
    for (int i = 0; i < in->nwords; i++) {
        if (!text_line(in->words[i], WORD_CHARS, 4 * WORD_CHARS)) {
            char field[24];

            snprintf(field, sizeof(field), "words[%d]", i);
            return bad(err, field, "a word of 1 to 64 characters");
        }
    }
    if (in->note && !text_line(in->note, NOTE_BYTES, NOTE_BYTES + 1))
        return bad(err, "provenance", "who recorded it, 1 to 1000 bytes of one line");
    return 0;
}

/* The key states of motion m: every frame a key, with the driven bones'
 * angles in degrees. A new reference, or NULL. */
static json_t *keys_json(const struct skel *s, const struct motion *m, const int *driven)
{
    json_t *keys = json_array();

    for (int f = 0; keys && f < m->nframes; f++) {
        json_t *pose = json_object();
        const float *a = &m->frames[(size_t)f * 3 * (size_t)s->n];

        for (int i = 0; pose && i < s->n; i++) {
            if (!driven[i])
                continue;
            /* A ten-thousandth of a degree: far below a millimetre at the
             * fingertips, and a third of the text of full precision. */
            if (json_object_set_new(pose, s->bones[i].name,
                                    json_pack("[f, f, f]", round(glm_deg(a[3 * i]) * 1e4) / 1e4,
                                              round(glm_deg(a[3 * i + 1]) * 1e4) / 1e4,
                                              round(glm_deg(a[3 * i + 2]) * 1e4) / 1e4)) < 0) {
                json_decref(pose);
                pose = NULL;
            }
        }
        if (!pose || json_array_append_new(keys, json_pack("{s:f, s:o}", "at",
                                                           (double)f / MOTION_FPS, "pose", pose))) {
            json_decref(keys);
            keys = NULL;
        }
    }
    return keys;
}

static char *provenance(const struct record_sign *in, const struct bvh *b, const struct motion *m,
                        const int *driven, int nbones)
{
    int n = 0;
    char *p;

    for (int i = 0; i < nbones; i++)
        n += driven[i];
    if (asprintf(&p, "recorded: motion capture %s (BVH, %d joints, %d frames at %.4g fps, "
                     "resampled to %d at %d fps); %d of %d bones from the recording, the rest "
                     "in the neutral posture; root translation dropped%s%s",
                 in->source, b->njoints, b->nframes, 1.0 / b->frame_time, m->nframes, MOTION_FPS,
                 n, nbones, in->note ? ". " : "", in->note ? in->note : "") < 0)
        return NULL;
    return p;
}

static int store_sign(struct store *st, const struct record_sign *in, char *keys, char *prov,
                      int64_t *id)
{
    struct store_sign sign = {.keys = keys, .provenance = prov, .nwords = in->nwords};
    int rc;

    snprintf(sign.gloss, sizeof(sign.gloss), "%s", in->gloss);
    snprintf(sign.kind, sizeof(sign.kind), "sign");
    for (int i = 0; i < in->nwords; i++)
        sign.words[i] = (char *)in->words[i];
    rc = store_begin(st);
    if (rc == 0)
        rc = store_sign_insert(st, &sign, id);
    if (rc == 0)
        rc = store_commit(st);
    if (rc < 0)
        store_rollback(st);
    return rc;
}

int record_import(struct store *st, const struct avatar *a, const char *text, size_t len,
                  const struct record_sign *in, int64_t *id, struct record_error *err)
{
    struct bvh *b = calloc(1, sizeof(*b));
    struct motion m = {0};
    int driven[SKEL_MAX_BONES];
    json_t *keys = NULL;
    char *ktext = NULL, *prov = NULL;
    char msg[128];
    int rc = b ? 0 : -ENOMEM;

    memset(err, 0, sizeof(*err));
    if (rc == 0)
        rc = check_input(in, err);
    if (rc == 0 && (rc = bvh_parse(text, len, b, err->message, sizeof(err->message))) == -EINVAL)
        snprintf(err->field, sizeof(err->field), "bvh");
    if (rc == 0 && (rc = retarget_bvh(b, &a->skel, &m, driven, err->message,
                                      sizeof(err->message))) == -EINVAL)
        snprintf(err->field, sizeof(err->field), "bvh");
    if (rc == 0 && m.nframes > RECORD_MAX_FRAMES) {
        snprintf(msg, sizeof(msg), "the recording is %.1f s long; a sign is at most %.1f s",
                 (m.nframes - 1) / (double)MOTION_FPS, (RECORD_MAX_FRAMES - 1) / (double)MOTION_FPS);
        rc = bad(err, "bvh", msg);
    }
    if (rc == 0) {
        keys = keys_json(&a->skel, &m, driven);
        ktext = keys ? json_dumps(keys, JSON_COMPACT | JSON_REAL_PRECISION(9)) : NULL;
        prov = provenance(in, b, &m, driven, a->skel.n);
        rc = ktext && prov ? 0 : -ENOMEM;
    }
    if (rc == 0)
        rc = store_sign(st, in, ktext, prov, id);
    json_decref(keys);
    free(ktext);
    free(prov);
    motion_free(&m);
    if (b)
        bvh_free(b);
    free(b);
    return rc;
}
