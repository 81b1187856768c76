#include "model/motion.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The difference b - a of two angles the short way round, in (-pi, pi]. */
static float angle_delta(float a, float b)
{
    float d = fmodf(b - a, 2.0f * GLM_PIf);

    if (d > GLM_PIf)
        d -= 2.0f * GLM_PIf;
    else if (d <= -GLM_PIf)
        d += 2.0f * GLM_PIf;
    return d;
}

void motion_lerp(int n, const float *a, const float *b, float t, int angles, float *out)
{
    /* A frame that falls on a (a sentence at 30 fps and speed 1): a itself. */
    if (t == 0.0f) {
        memmove(out, a, sizeof(float) * (size_t)(n > 0 ? n : 0));
        return;
    }
    for (int i = 0; i < n; i++)
        out[i] = a[i] + t * (angles ? angle_delta(a[i], b[i]) : b[i] - a[i]);
}

int motion_render(struct motion *m)
{
    int last, nchan = m->nbones * 3;

    if (m->nkeys < 1 || m->nbones <= 0 || m->key_frames[0] != 0)
        return -EINVAL;
    for (int k = 1; k < m->nkeys; k++)
        if (m->key_frames[k] <= m->key_frames[k - 1])
            return -EINVAL;
    last = m->key_frames[m->nkeys - 1];
    free(m->frames);
    free(m->morphs);
    m->nframes = last + 1;
    m->frames = malloc(sizeof(float) * (size_t)m->nframes * (size_t)nchan);
    m->morphs = malloc(sizeof(float) * (size_t)m->nframes * (size_t)(m->nmorphs ? m->nmorphs : 1));
    if (!m->frames || !m->morphs)
        return -ENOMEM;
    for (int f = 0, k = 0; f < m->nframes; f++) {
        float t = 0.0f;

        while (k + 1 < m->nkeys - 1 && f > m->key_frames[k + 1])
            k++;
        if (m->nkeys > 1 && f > m->key_frames[k]) {
            float span = (float)(m->key_frames[k + 1] - m->key_frames[k]);

            t = 0.5f - 0.5f * cosf(GLM_PIf * (float)(f - m->key_frames[k]) / span);
        }
        {
            int next = m->nkeys > 1 ? k + 1 : k;

            motion_lerp(nchan, &m->key_states[(size_t)k * nchan], &m->key_states[(size_t)next * nchan],
                        t, 1, &m->frames[(size_t)f * nchan]);
            if (m->nmorphs)
                motion_lerp(m->nmorphs, &m->key_morphs[(size_t)k * m->nmorphs],
                            &m->key_morphs[(size_t)next * m->nmorphs], t, 0,
                          &m->morphs[(size_t)f * m->nmorphs]);
        }
    }
    return 0;
}

static int find_morph(int nmorphs, const char (*names)[MESH_MORPH_NAME_MAX], const char *name)
{
    for (int i = 0; i < nmorphs; i++)
        if (strcmp(names[i], name) == 0)
            return i;
    return -1;
}

/* Reads one key's pose into state (nbones * 3 radians, preset to the base). */
static int parse_pose(const json_t *pose, const struct skel *s, float *state, size_t k, char *err,
                      size_t errlen)
{
    const char *bone;
    json_t *v;

    if (pose && !json_is_object(pose)) {
        snprintf(err, errlen, "keys[%zu].pose: must be an object", k);
        return -EINVAL;
    }
    json_object_foreach((json_t *)pose, bone, v) {
        int b = skel_find(s, bone);

        if (b < 0 || !json_is_array(v) || json_array_size(v) != 3) {
            snprintf(err, errlen, "keys[%zu].pose.%s: %s", k, bone,
                     b < 0 ? "no such bone" : "must be [x, y, z] in degrees");
            return -EINVAL;
        }
        for (int c = 0; c < 3; c++) {
            json_t *a = json_array_get(v, (size_t)c);

            if (!json_is_number(a) || fabs(json_number_value(a)) > 360.0) {
                snprintf(err, errlen, "keys[%zu].pose.%s[%d]: a number of degrees in -360..360", k,
                         bone, c);
                return -EINVAL;
            }
            state[3 * b + c] = glm_rad((float)json_number_value(a));
        }
    }
    return 0;
}

static int parse_face(const json_t *face, const struct motion *m, float *weights, size_t k,
                      char *err, size_t errlen)
{
    const char *name;
    json_t *v;

    if (face && !json_is_object(face)) {
        snprintf(err, errlen, "keys[%zu].face: must be an object", k);
        return -EINVAL;
    }
    json_object_foreach((json_t *)face, name, v) {
        int i = find_morph(m->nmorphs, m->morph_names, name);
        double w = json_number_value(v);

        if (i < 0 || !json_is_number(v) || w < 0.0 || w > 1.0) {
            snprintf(err, errlen, "keys[%zu].face.%s: %s", k, name,
                     i < 0 ? "no such morph target" : "must be a weight in 0..1");
            return -EINVAL;
        }
        weights[i] = (float)w;
    }
    return 0;
}

static int alloc_keys(struct motion *m, int nkeys)
{
    size_t nchan = (size_t)m->nbones * 3;

    m->nkeys = nkeys;
    m->key_frames = calloc((size_t)nkeys, sizeof(int));
    m->key_states = calloc((size_t)nkeys * nchan, sizeof(float));
    m->key_morphs = calloc((size_t)nkeys * (size_t)(m->nmorphs ? m->nmorphs : 1), sizeof(float));
    m->morph_names = calloc((size_t)(m->nmorphs ? m->nmorphs : 1), sizeof(*m->morph_names));
    if (!m->key_frames || !m->key_states || !m->key_morphs || !m->morph_names)
        return -ENOMEM;
    return 0;
}

int motion_from_keys(const json_t *keys, const struct skel *s, const float *base, int nmorphs,
                     const char (*morph_names)[MESH_MORPH_NAME_MAX], struct motion *m, char *err,
                     size_t errlen)
{
    size_t nchan = (size_t)s->n * 3, k;
    const json_t *key;
    int rc;

    memset(m, 0, sizeof(*m));
    m->fps = MOTION_FPS;
    m->nbones = s->n;
    m->nmorphs = nmorphs;
    if (!json_is_array(keys) || json_array_size(keys) == 0 || json_array_size(keys) > 1000) {
        snprintf(err, errlen, "keys: must be an array of 1..1000 key states");
        return -EINVAL;
    }
    rc = alloc_keys(m, (int)json_array_size(keys));
    if (rc < 0)
        goto fail;
    if (nmorphs > 0)
        memcpy(m->morph_names, morph_names, sizeof(*m->morph_names) * (size_t)nmorphs);
    json_array_foreach(keys, k, key) {
        json_t *at = json_object_get(key, "at");
        float *state = &m->key_states[k * nchan];
        double sec = json_number_value(at);

        rc = -EINVAL;
        if (!json_is_number(at) || sec < 0.0 || sec > 60.0) {
            snprintf(err, errlen, "keys[%zu].at: seconds in 0..60", k);
            goto fail;
        }
        m->key_frames[k] = (int)lround(sec * m->fps);
        if ((k == 0 && m->key_frames[0] != 0) || (k > 0 && m->key_frames[k] <= m->key_frames[k - 1])) {
            snprintf(err, errlen, "keys[%zu].at: keys start at 0 and move forward by a frame or more", k);
            goto fail;
        }
        if (base)
            memcpy(state, base, sizeof(float) * nchan);
        rc = parse_pose(json_object_get(key, "pose"), s, state, k, err, errlen);
        if (rc == 0)
            rc = parse_face(json_object_get(key, "face"), m, &m->key_morphs[k * (size_t)nmorphs], k,
                            err, errlen);
        if (rc < 0)
            goto fail;
    }
    rc = motion_render(m);
    if (rc < 0)
        goto fail;
    return 0;
fail:
    motion_free(m);
    return rc;
}

static json_t *degrees_row(const float *rad, int n)
{
    json_t *row = json_array();

    for (int i = 0; row && i < n; i++) {
        /* Two decimals of a degree are far below what the eye can see. */
        double d = round(glm_deg(rad[i]) * 100.0) / 100.0;

        if (json_array_append_new(row, json_real(d == 0.0 ? 0.0 : d)) < 0) {
            json_decref(row);
            return NULL;
        }
    }
    return row;
}

static json_t *weights_row(const float *w, int n)
{
    json_t *row = json_array();

    for (int i = 0; row && i < n; i++) {
        if (json_array_append_new(row, json_real(round(w[i] * 1000.0) / 1000.0)) < 0) {
            json_decref(row);
            return NULL;
        }
    }
    return row;
}

int motion_to_json(const struct motion *m, const struct skel *s, const char *avatar_id,
                   json_t *segments, json_t **out)
{
    json_t *bones = json_array(), *frames = json_array(), *mnames = json_array(),
           *mframes = json_array(), *o;
    int nchan = m->nbones * 3;

    if (!segments)
        segments = json_array();
    for (int b = 0; bones && b < s->n; b++)
        json_array_append_new(bones, json_string(s->bones[b].name));
    for (int f = 0; frames && mframes && f < m->nframes; f++) {
        json_array_append_new(frames, degrees_row(&m->frames[(size_t)f * nchan], nchan));
        json_array_append_new(mframes, weights_row(&m->morphs[(size_t)f * m->nmorphs], m->nmorphs));
    }
    for (int i = 0; mnames && i < m->nmorphs; i++)
        json_array_append_new(mnames, json_string(m->morph_names[i]));
    /* json_pack steals the "o" references, on failure too. */
    o = json_pack("{s:i, s:s, s:o*, s:o*, s:{s:o*, s:o*}, s:o*}", "fps", m->fps, "avatar", avatar_id,
                  "bones", bones, "frames", frames, "morphs", "names", mnames, "frames", mframes,
                  "segments", segments);
    if (!o || json_array_size(bones) != (size_t)s->n ||
        json_array_size(frames) != (size_t)m->nframes ||
        json_array_size(mframes) != (size_t)m->nframes) {
        json_decref(o);
        return -ENOMEM;
    }
    *out = o;
    return 0;
}

json_t *motion_segment(const struct motion *m, const char *kind, long long sign,
                       const char *gloss, int start)
{
    json_t *keys = json_array();
    json_t *seg = json_pack("{s:s, s:i, s:i}", "kind", kind, "start", start, "end",
                            start + m->nframes - 1);
    int ok = keys && seg;

    for (int k = 0; ok && k < m->nkeys; k++)
        ok = json_array_append_new(keys, json_integer(start + m->key_frames[k])) == 0;
    if (ok && sign >= 0)
        ok = json_object_set_new(seg, "sign", json_integer(sign)) == 0;
    if (ok && gloss)
        ok = json_object_set_new(seg, "gloss", json_string(gloss)) == 0;
    if (ok)
        ok = json_object_set_new(seg, "keys", keys) == 0;
    else
        json_decref(keys);
    if (!ok) {
        json_decref(seg);
        return NULL;
    }
    return seg;
}

void motion_free(struct motion *m)
{
    free(m->frames);
    free(m->morphs);
    free(m->morph_names);
    free(m->key_frames);
    free(m->key_states);
    free(m->key_morphs);
    memset(m, 0, sizeof(*m));
}
