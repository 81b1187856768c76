#include "notation/inv.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "notation/text.h"

static int check_member(const json_t *m, int set, int i, char *err, size_t errlen)
{
    const char *id = json_string_value(json_object_get(m, "id"));
    const char *uk = json_string_value(json_object_get(m, "uk"));
    const char *en = json_string_value(json_object_get(m, "en"));
    const char *want = phon_id(set, i);

    if (!id || strcmp(id, want) != 0) {
        snprintf(err, errlen, "sets.%s[%d].id: expected \"%s\"", phon_set_name(set), i, want);
        return -EINVAL;
    }
    if (!uk || !*uk || !en || !*en || !text_valid(uk)) {
        snprintf(err, errlen, "sets.%s[%d]: needs uk and en labels", phon_set_name(set), i);
        return -EINVAL;
    }
    return 0;
}

static int check_sets(const json_t *sets, char *err, size_t errlen)
{
    for (int set = 0; set < PHON_NSETS; set++) {
        const json_t *arr = json_object_get(sets, phon_set_name(set));

        if (!json_is_array(arr) || json_array_size(arr) != (size_t)phon_count(set)) {
            snprintf(err, errlen, "sets.%s: expected %d members", phon_set_name(set),
                     phon_count(set));
            return -EINVAL;
        }
        for (int i = 0; i < phon_count(set); i++) {
            int rc = check_member(json_array_get(arr, (size_t)i), set, i, err, errlen);

            if (rc < 0)
                return rc;
        }
    }
    return 0;
}

/* Reads one id of `set` from j's member `key`; absent keys give `dflt`. */
static int id_field(const json_t *j, const char *key, int set, int dflt, const char *path,
                    int *out, char *err, size_t errlen)
{
    const json_t *v = json_object_get(j, key);

    if (!v) {
        *out = dflt;
        return 0;
    }
    *out = phon_find(set, json_string_value(v));
    if (*out < 0) {
        snprintf(err, errlen, "%s.%s: not a known %s id", path, key, phon_set_name(set));
        return -EINVAL;
    }
    return 0;
}

int inv_explicit_shape(const json_t *j, const char *path, struct handshape *out, char *err,
                       size_t errlen)
{
    const json_t *fingers = json_object_get(j, "fingers");
    int state[FINGER_N], mutual, thumb, rc;
    const char *key;
    json_t *v;
    char fpath[160];

    if (!json_is_object(j) || (fingers && !json_is_object(fingers))) {
        snprintf(err, errlen, "%s: a handshape id or {\"fingers\", \"mutual\", \"thumb\"}", path);
        return -EINVAL;
    }
    json_object_foreach((json_t *)j, key, v) {
        if (strcmp(key, "fingers") && strcmp(key, "mutual") && strcmp(key, "thumb")) {
            snprintf(err, errlen, "%s.%s: unknown field", path, key);
            return -EINVAL;
        }
    }
    snprintf(fpath, sizeof(fpath), "%s.fingers", path);
    for (int f = 0; f < FINGER_N; f++) {
        rc = id_field(fingers, phon_id(PHON_FINGER, f), PHON_FINGER_STATE, FSTATE_PRESSED, fpath,
                      &state[f], err, errlen);
        if (rc < 0)
            return rc;
    }
    json_object_foreach((json_t *)fingers, key, v) {
        if (phon_find(PHON_FINGER, key) < 0) {
            snprintf(err, errlen, "%s.%s: not a finger (thumb, index, middle, ring, little)", fpath,
                     key);
            return -EINVAL;
        }
    }
    rc = id_field(j, "mutual", PHON_MUTUAL, MUTUAL_TOGETHER, path, &mutual, err, errlen);
    if (rc == 0)
        rc = id_field(j, "thumb", PHON_THUMB, THUMB_SIDE, path, &thumb, err, errlen);
    if (rc == 0)
        handshape_make(state, mutual, thumb, out);
    return rc;
}

static int load_shapes(const json_t *arr, struct inventory *inv, char *err, size_t errlen)
{
    const json_t *h;
    size_t i;

    if (!json_is_array(arr) || json_array_size(arr) == 0) {
        snprintf(err, errlen, "handshapes: must be a non-empty array");
        return -EINVAL;
    }
    inv->shapes = calloc(json_array_size(arr), sizeof(*inv->shapes));
    if (!inv->shapes)
        return -ENOMEM;
    json_array_foreach(arr, i, h) {
        const char *id = json_string_value(json_object_get(h, "id"));
        json_t *spec = json_pack("{s:O*, s:O*, s:O*}", "fingers", json_object_get(h, "fingers"),
                                 "mutual", json_object_get(h, "mutual"), "thumb",
                                 json_object_get(h, "thumb"));
        char path[64];
        int rc;

        snprintf(path, sizeof(path), "handshapes[%zu]", i);
        if (!id || strlen(id) >= INV_ID_MAX || inv_shape(inv, id)) {
            json_decref(spec);
            snprintf(err, errlen, "%s.id: missing, too long or repeated", path);
            return -EINVAL;
        }
        rc = spec ? inv_explicit_shape(spec, path, &inv->shapes[i].shape, err, errlen) : -ENOMEM;
        json_decref(spec);
        if (rc < 0)
            return rc;
        strcpy(inv->shapes[i].id, id);
        inv->nshapes++;
    }
    return 0;
}

int inv_load(json_t *doc, struct inventory *inv, char *err, size_t errlen)
{
    int rc;

    memset(inv, 0, sizeof(*inv));
    rc = check_sets(json_object_get(doc, "sets"), err, errlen);
    if (rc == 0)
        rc = load_shapes(json_object_get(doc, "handshapes"), inv, err, errlen);
    if (rc < 0) {
        inv_free(inv);
        return rc;
    }
    inv->doc = json_incref(doc);
    return 0;
}

const struct handshape *inv_shape(const struct inventory *inv, const char *id)
{
    for (int i = 0; i < inv->nshapes; i++)
        if (strcmp(inv->shapes[i].id, id) == 0)
            return &inv->shapes[i].shape;
    return NULL;
}

void inv_free(struct inventory *inv)
{
    json_decref(inv->doc);
    free(inv->shapes);
    memset(inv, 0, sizeof(*inv));
}
