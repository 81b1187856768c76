/* motionbin: a motion as little-endian binary (see motionbin.h). */
#include "formats/motionbin.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static void le16(unsigned char *p, unsigned v)
{
    p[0] = (unsigned char)v;
    p[1] = (unsigned char)(v >> 8);
}

static void le32(unsigned char *p, uint32_t v)
{
    le16(p, v & 0xffff);
    le16(p + 2, v >> 16);
}

/* An angle in centidegrees, rounded as the JSON form rounds it and
 * brought into int16 by whole turns. */
static int16_t centidegrees(float rad)
{
    double v = (double)glm_deg(rad) * 100.0;
    double c = fabs(v) < 0x1p52 ? (double)motion_round(v) : round(v);

    if (!isfinite(c))
        return 0;
    if (c > INT16_MAX || c < INT16_MIN)
        c = remainder(c, 36000.0);
    return (int16_t)c;
}

/* The JSON header: a new reference, or NULL. */
static json_t *meta_json(const struct motion *m, const struct skel *s, const char *avatar_id,
                         const json_t *segments, const json_t *words)
{
    json_t *bones = json_array(), *morphs = json_array(), *o;

    for (int b = 0; bones && b < s->n; b++)
        json_array_append_new(bones, json_string(s->bones[b].name));
    for (int i = 0; morphs && i < m->nmorphs; i++)
        json_array_append_new(morphs, json_string(m->morph_names[i]));
    o = json_pack("{s:s, s:o*, s:o*, s:O*}", "avatar", avatar_id, "bones", bones, "morphs", morphs,
                  "segments", segments);
    if (o && !segments)
        json_object_set_new(o, "segments", json_array());
    if (o && words)
        json_object_set(o, "words", (json_t *)words);
    return o;
}

int motionbin_write(const struct motion *m, const struct skel *s, const char *avatar_id,
                    const json_t *segments, const json_t *words, unsigned char **out, size_t *len)
{
    json_t *meta;
    char *text = NULL;
    size_t mlen, pad, nang, total;
    unsigned char *p, *w;
    int rc = -EINVAL;

    if (m->nbones != s->n || m->nbones > 0xffff || m->nmorphs > 0xffff || m->fps > 0xffff ||
        m->fps < 0 || m->nframes < 0 || m->nmorphs < 0)
        return rc;
    rc = -ENOMEM;
    meta = meta_json(m, s, avatar_id, segments, words);
    text = meta ? json_dumps(meta, JSON_COMPACT | JSON_REAL_PRECISION(7)) : NULL;
    json_decref(meta);
    if (!text)
        return rc;
    mlen = strlen(text);
    pad = (MOTIONBIN_HEADER + mlen) & 1;
    nang = (size_t)m->nframes * (size_t)m->nbones * 3;
    total = MOTIONBIN_HEADER + mlen + pad + 2 * nang + 2 * (size_t)m->nframes * (size_t)m->nmorphs;
    p = mlen <= UINT32_MAX ? malloc(total) : NULL;
    if (!p)
        goto out;
    memcpy(p, "ZHM1", 4);
    le16(p + 4, 1);
    le16(p + 6, (unsigned)m->fps);
    le16(p + 8, (unsigned)m->nbones);
    le16(p + 10, (unsigned)m->nmorphs);
    le32(p + 12, (uint32_t)m->nframes);
    le32(p + 16, (uint32_t)mlen);
    memcpy(p + MOTIONBIN_HEADER, text, mlen);
    w = p + MOTIONBIN_HEADER + mlen;
    if (pad)
        *w++ = 0;
    for (size_t i = 0; i < nang; i++, w += 2)
        le16(w, (uint16_t)centidegrees(m->frames[i]));
    for (size_t i = 0; i < (size_t)m->nframes * (size_t)m->nmorphs; i++, w += 2) {
        double v = (double)m->morphs[i] * 1000.0;

        /* Outside 0..1 (or not a number): the nearest of 0 and 1000. */
        le16(w, v > 0.0 && v < 1000.0 ? (unsigned)motion_round(v) : v >= 1000.0 && isfinite(v) ? 1000u : 0u);
    }
    *out = p;
    *len = total;
    rc = 0;
out:
    free(text);
    return rc;
}
