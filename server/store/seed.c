#include "store/seed.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "notation/inv.h"
#include "store/sign.h"

#define NEUTRAL_KIND "posture"

/* Copies a sign entry of a seed file into *sign, which borrows the JSON's
 * strings (it must not outlive `entry`) except description and keys, which
 * it owns (store_sign_clear frees only those here: words are borrowed). */
static int parse_entry(json_t *entry, const char *file, size_t i, struct store_sign *sign,
                       char *err, size_t errlen)
{
    const char *gloss = NULL, *kind = NULL, *prov = NULL, *prov_uk = NULL;
    json_t *words = NULL, *w, *desc, *keys;
    size_t k;
    int verified = 0, demo = 0;

    memset(sign, 0, sizeof(*sign));
    if (json_unpack(entry, "{s:s, s:s, s:o, s:s, s?s, s?b, s?b}", "gloss", &gloss, "kind", &kind,
                    "words", &words, "provenance", &prov, "provenance_uk", &prov_uk, "verified",
                    &verified, "demo", &demo) < 0 ||
        !json_is_array(words) || json_array_size(words) > STORE_MAX_WORDS ||
        strlen(gloss) >= STORE_GLOSS_MAX || strlen(kind) >= STORE_KIND_MAX) {
        snprintf(err, errlen, "%s: signs[%zu]: needs gloss, kind, words and provenance", file, i);
        return -EINVAL;
    }
    strcpy(sign->gloss, gloss);
    strcpy(sign->kind, kind);
    sign->provenance = (char *)prov;
    sign->provenance_uk = (char *)prov_uk;
    sign->verified = verified;
    sign->demo = demo;
    json_array_foreach(words, k, w) {
        if (!json_is_string(w)) {
            snprintf(err, errlen, "%s: signs[%zu].words[%zu]: must be a string", file, i, k);
            return -EINVAL;
        }
        sign->words[sign->nwords++] = (char *)json_string_value(w);
    }
    desc = json_object_get(entry, "description");
    keys = json_object_get(entry, "keys");
    sign->description = desc ? json_dumps(desc, JSON_COMPACT) : NULL;
    sign->keys = keys ? json_dumps(keys, JSON_COMPACT) : NULL;
    return (desc && !sign->description) || (keys && !sign->keys) ? -ENOMEM : 0;
}

/* What every entry needs to be made: the avatar, the inventory and the
 * neutral posture the entries start from (NULL until it is made). */
struct seeding {
    struct store *st;
    const struct collide_body *body; /* the avatar and its solids */
    const struct inventory *inv;
    struct motion neutral;
    int have_neutral;
};

/* Inserts one entry with its motion on the avatar. The first entry of all
 * must be the neutral posture. */
static int seed_entry(struct seeding *sd, json_t *entry, const char *file, size_t i, char *err,
                      size_t errlen)
{
    struct store_sign sign;
    struct desc_error derr;
    struct motion m;
    int64_t id;
    int rc = parse_entry(entry, file, i, &sign, err, errlen);

    if (rc == 0 && !sd->have_neutral && strcmp(sign.kind, NEUTRAL_KIND) != 0) {
        snprintf(err, errlen, "%s: signs[%zu]: the neutral posture must come first", file, i);
        rc = -EINVAL;
    }
    if (rc == 0) {
        rc = sign_motion(&sign, sd->inv, sd->body, sd->have_neutral ? sd->neutral.frames : NULL, NULL,
                         &m, &derr);
        if (rc < 0)
            snprintf(err, errlen, "%s: signs[%zu] (%s).%s: %s", file, i, sign.gloss, derr.field,
                     derr.message);
    }
    if (rc == 0) {
        rc = store_sign_insert(sd->st, &sign, &id);
        if (rc == 0)
            rc = store_motion_put(sd->st, id, 1, sd->body->avatar->id, sd->body->avatar->revision, &m);
        if (rc < 0)
            snprintf(err, errlen, "%s: signs[%zu] (%s): cannot store it", file, i, sign.gloss);
        if (rc == 0 && !sd->have_neutral) {
            sd->neutral = m;
            sd->have_neutral = 1;
        } else {
            motion_free(&m);
        }
    }
    free(sign.description);
    free(sign.keys);
    return rc;
}

/* Loads schema_dir/seed/name as JSON; *out is a new reference. */
static int load_json(const char *schema_dir, const char *name, json_t **out, char *err,
                     size_t errlen)
{
    char path[4096];
    json_error_t jerr;

    snprintf(path, sizeof(path), "%s/seed/%s", schema_dir, name);
    *out = json_load_file(path, 0, &jerr);
    if (!*out) {
        snprintf(err, errlen, "%s:%d: %s", path, jerr.line, jerr.text);
        return -EINVAL;
    }
    return 0;
}

static int seed_file(struct seeding *sd, const char *schema_dir, const char *name, char *err,
                     size_t errlen)
{
    json_t *doc, *signs, *entry;
    size_t i;
    int rc = load_json(schema_dir, name, &doc, err, errlen);

    if (rc < 0)
        return rc;
    signs = json_object_get(doc, "signs");
    if (!json_is_array(signs)) {
        snprintf(err, errlen, "%s: needs a \"signs\" array", name);
        rc = -EINVAL;
    }
    json_array_foreach(signs, i, entry) {
        rc = seed_entry(sd, entry, name, i, err, errlen);
        if (rc < 0)
            break;
    }
    json_decref(doc);
    return rc;
}

static int seed_inventory(struct store *st, const char *schema_dir, char *err, size_t errlen)
{
    struct inventory inv;
    json_t *doc;
    int rc = load_json(schema_dir, "inventory.json", &doc, err, errlen);

    if (rc < 0)
        return rc;
    rc = inv_load(doc, &inv, err, errlen);
    if (rc == 0) {
        inv_free(&inv);
        rc = store_inventory_put(st, doc);
        if (rc < 0)
            snprintf(err, errlen, "inventory.json: cannot store it");
    }
    json_decref(doc);
    return rc;
}

static int seed_lexicon(struct store *st, const char *schema_dir, char *err, size_t errlen)
{
    struct seeding sd = {.st = st};
    struct avatar a;
    struct collide_body *body = NULL; /* large: on the heap */
    struct inventory inv = {0};
    json_t *doc = NULL;
    int rc = store_avatar_get(st, "default", &a);

    if (rc < 0)
        return rc;
    sd.inv = &inv;
    body = malloc(sizeof(*body));
    rc = body ? collide_init(&a, body) : -ENOMEM;
    sd.body = body;
    if (rc == 0)
        rc = store_inventory_get(st, &doc);
    if (rc == 0)
        rc = inv_load(doc, &inv, err, errlen);
    json_decref(doc);
    if (rc == 0)
        rc = seed_file(&sd, schema_dir, "signs.json", err, errlen);
    if (rc == 0)
        rc = seed_file(&sd, schema_dir, "lexicon.json", err, errlen);
    if (rc == 0)
        rc = seed_file(&sd, schema_dir, "phrases.json", err, errlen);
    if (sd.have_neutral)
        motion_free(&sd.neutral);
    inv_free(&inv);
    free(body);
    avatar_free(&a);
    return rc;
}

/* Which built-in avatars the store lacks: bit i of *missing for avatar i. */
static int builtins_missing(struct store *st, unsigned *missing)
{
    char ids[64][AVATAR_ID_MAX];
    int n, rc = store_avatar_ids(st, ids, 64, &n);

    *missing = 0;
    for (int i = 0; rc == 0 && i < AVATAR_BUILTIN_N; i++) {
        int found = 0;

        for (int j = 0; j < n; j++)
            found |= strcmp(ids[j], avatar_builtin_id(i)) == 0;
        if (!found)
            *missing |= 1u << i;
    }
    return rc;
}

int seed_load(struct store *st, const char *schema_dir, char *err, size_t errlen)
{
    struct avatar a = {0};
    json_t *inv = NULL;
    unsigned missing = 0;
    int nsigns = 0, rc;
    int have_inv;

    rc = builtins_missing(st, &missing);
    if (rc == 0)
        rc = store_count_signs(st, &nsigns);
    if (rc < 0)
        return rc;
    have_inv = store_inventory_get(st, &inv) == 0;
    json_decref(inv);
    if (!missing && nsigns > 0 && have_inv)
        return 0;
    rc = store_begin(st);
    if (rc < 0)
        return rc;
    /* The built-in avatars a store lacks are made (a store from before the
     * second one gets it on its next start); their signs are synthesised
     * when first asked for, the default's below with the lexicon. */
    for (int i = 0; i < AVATAR_BUILTIN_N; i++) {
        if (!(missing & (1u << i)))
            continue;
        rc = avatar_builtin(i, &a);
        if (rc == 0)
            rc = store_avatar_put(st, &a);
        avatar_free(&a);
        if (rc < 0) {
            snprintf(err, errlen, "cannot make the %s avatar: %s", avatar_builtin_id(i), strerror(-rc));
            goto fail;
        }
    }
    if (!have_inv && (rc = seed_inventory(st, schema_dir, err, errlen)) < 0)
        goto fail;
    if (nsigns == 0 && (rc = seed_lexicon(st, schema_dir, err, errlen)) < 0)
        goto fail;
    rc = store_commit(st);
    if (rc < 0)
        goto fail;
    return 0;
fail:
    store_rollback(st);
    return rc;
}
