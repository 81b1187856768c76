#include "api.h"

#include <errno.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "store/auth.h"
#include "net/cache.h"
#include "store/clip.h"
#include "engine/collide.h"
#include "formats/anim.h"
#include "formats/bvh.h"
#include "formats/glb.h"
#include "notation/inv.h"
#include "notation/morph.h"
#include "store/record.h"
#include "store/seed.h"
#include "store/sentence.h"
#include "engine/sequence.h"
#include "store/sign.h"
#include "store/store.h"
#include "notation/text.h"

#define API_PREFIX "/api/v1/"
#define MAX_AVATARS 16
#define SEARCH_LIMIT_MAX 200
#define CACHE_AVATAR "public, max-age=300"
#define CACHE_BYTES (64u << 20) /* built motions and sequences kept in memory */
#define JSON_TYPE "application/json; charset=utf-8"

/* An avatar with its two responses that never change while it does. */
struct api_avatar {
    struct avatar avatar;
    struct collide_body collide;
    struct blob *json;
    struct blob *glb;
};

struct api {
    char db_path[4096];
    pthread_key_t conn_key; /* each worker thread's own store connection */
    int navatars;
    struct api_avatar avatars[MAX_AVATARS];
    struct inventory inv;
    struct blob *inventory; /* GET /api/v1/inventory */
    float koef;                  /* transition frames per metre (setting "koef") */
    int nclips;                  /* the recorded clips koef was estimated from */
    struct cache *cache;
    struct morph *morph;         /* NULL: no dictionary, no stemming */
};

static void close_conn(void *st)
{
    store_close(st);
}

/* This thread's connection, opened on first use. NULL if it cannot open. */
static struct store *conn(struct api *a)
{
    struct store *st = pthread_getspecific(a->conn_key);

    if (!st && store_connect(a->db_path, &st) == 0 && pthread_setspecific(a->conn_key, st) != 0) {
        store_close(st);
        st = NULL;
    }
    return st;
}

static json_t *vec3_json(const vec3 v)
{
    return json_pack("[f,f,f]", v[0], v[1], v[2]);
}

static json_t *avatar_json(const struct avatar *av)
{
    json_t *bones = json_array(), *morphs = json_array(), *caps = json_array(),
           *segs = json_object();
    char model[128];

    for (int i = 0; bones && i < av->skel.n; i++) {
        const struct skel_bone *b = &av->skel.bones[i];

        json_array_append_new(bones, json_pack("{s:s, s:i, s:o, s:o, s:s}", "name", b->name,
                                               "parent", b->parent, "offset", vec3_json(b->offset),
                                               "tail", vec3_json(b->tail), "order",
                                               skel_order_name(b->order)));
        if (caps && av->capsule_radius[i] > 0.0f)
            json_array_append_new(caps, json_pack("{s:s, s:f}", "bone", b->name, "radius",
                                                  av->capsule_radius[i]));
    }
    /* "morphs" is the list of names (DESIGN.md 5); their face segments
     * (paper 3) go beside it, so each segment can be animated on its own. */
    for (int i = 0; morphs && segs && i < av->mesh.nmorphs; i++) {
        const char *name = av->mesh.morph_names[i], *seg = avatar_morph_segment(name);

        json_array_append_new(morphs, json_string(name));
        if (seg && !json_object_get(segs, seg))
            json_object_set_new(segs, seg, json_array());
        if (seg)
            json_array_append_new(json_object_get(segs, seg), json_string(name));
    }
    snprintf(model, sizeof(model), API_PREFIX "avatars/%s/model.glb", av->id);
    return json_pack("{s:s, s:s, s:i, s:{s:o*}, s:o*, s:o*, s:o*, s:s, s:{s:i, s:i}}", "id",
                     av->id, "name", av->name, "revision", av->revision, "skeleton", "bones",
                     bones, "morphs", morphs, "morph_segments", segs, "capsules", caps, "model",
                     model, "mesh", "vertices", (int)av->mesh.nverts, "triangles",
                     (int)av->mesh.ntris);
}

/* Builds the cached responses of one avatar. */
static int avatar_blobs(struct api_avatar *aa)
{
    json_t *j = avatar_json(&aa->avatar);
    char *text = j ? json_dumps(j, JSON_COMPACT | JSON_REAL_PRECISION(7)) : NULL;
    uint8_t *glb = NULL;
    size_t len;
    int rc;

    json_decref(j);
    if (!text)
        return -ENOMEM;
    rc = blob_new(JSON_TYPE, text, strlen(text), BLOB_GZIP_BEST, &aa->json);
    if (rc < 0) {
        free(text);
        return rc;
    }
    rc = glb_write(&aa->avatar, &glb, &len);
    if (rc < 0)
        return rc;
    rc = blob_new("model/gltf-binary", glb, len, BLOB_GZIP_BEST, &aa->glb);
    if (rc < 0)
        free(glb);
    return rc;
}

static int load_inventory(struct api *a, struct store *st, char *err, size_t errlen)
{
    json_t *doc = NULL;
    char *text;
    int rc = store_inventory_get(st, &doc);

    if (rc == 0)
        rc = inv_load(doc, &a->inv, err, errlen);
    text = rc == 0 ? json_dumps(doc, JSON_COMPACT | JSON_REAL_PRECISION(7)) : NULL;
    json_decref(doc);
    if (rc < 0)
        return rc;
    rc = text ? blob_new(JSON_TYPE, text, strlen(text), BLOB_GZIP_BEST, &a->inventory)
              : -ENOMEM;
    if (rc < 0)
        free(text);
    return rc;
}

static int load_avatars(struct api *a, struct store *st)
{
    char ids[MAX_AVATARS][AVATAR_ID_MAX];
    int n, rc = store_avatar_ids(st, ids, MAX_AVATARS, &n);

    for (int i = 0; rc == 0 && i < n; i++) {
        rc = store_avatar_get(st, ids[i], &a->avatars[i].avatar);
        if (rc < 0)
            break;
        a->navatars++;
        rc = avatar_blobs(&a->avatars[i]);
        if (rc == 0)
            rc = collide_init(&a->avatars[i].avatar, &a->avatars[i].collide);
    }
    return rc;
}

/* Loads the dictionary of inflected forms; without it zhestd still runs. */
static void load_morph(struct api *a, const char *dict)
{
    int rc = morph_open(dict, &a->morph);

    if (rc < 0)
        fprintf(stderr, "zhestd: %s.aff, .dic: %s; inflected words are not looked up by their lemma\n",
                dict, rc == -ENOTSUP ? "not a UTF-8 dictionary" : strerror(-rc));
}

int api_open(const char *db_path, const char *schema_dir, const char *dict, struct api **out,
             char *err, size_t errlen)
{
    struct api *a = calloc(1, sizeof(*a));
    struct store *st = NULL;
    int rc = -ENOMEM;

    if (!a)
        goto fail_early;
    snprintf(a->db_path, sizeof(a->db_path), "%s", db_path);
    if (pthread_key_create(&a->conn_key, close_conn) != 0)
        goto fail_early;
    if (cache_new(CACHE_BYTES, &a->cache) < 0) {
        pthread_key_delete(a->conn_key);
        goto fail_early;
    }
    rc = store_open(db_path, schema_dir, &st, err, errlen);
    if (rc == 0)
        rc = seed_load(st, schema_dir, err, errlen);
    if (rc == 0) {
        rc = load_avatars(a, st);
        if (rc < 0)
            snprintf(err, errlen, "cannot load the avatars: %s", strerror(-rc));
    }
    if (rc == 0)
        rc = load_inventory(a, st, err, errlen);
    if (rc == 0 && (rc = clip_koef(st, &a->avatars[0].avatar, &a->koef, &a->nclips)) < 0)
        snprintf(err, errlen, "the setting koef is not a positive number of frames per metre");
    store_close(st);
    if (rc < 0)
        goto fail;
    load_morph(a, dict);
    *out = a;
    return 0;
fail:
    api_free(a);
    return rc;
fail_early:
    free(a);
    snprintf(err, errlen, "out of memory");
    return rc;
}

void api_free(struct api *a)
{
    struct store *st;

    if (!a)
        return;
    for (int i = 0; i < a->navatars; i++) {
        avatar_free(&a->avatars[i].avatar);
        if (a->avatars[i].json)
            blob_unref(a->avatars[i].json);
        if (a->avatars[i].glb)
            blob_unref(a->avatars[i].glb);
    }
    /* The calling thread's connection; the workers' closed as they ended. */
    st = pthread_getspecific(a->conn_key);
    store_close(st);
    pthread_key_delete(a->conn_key);
    cache_free(a->cache);
    morph_free(a->morph);
    inv_free(&a->inv);
    if (a->inventory)
        blob_unref(a->inventory);
    free(a);
}

/* --- routing --- */

#define MAX_SEGS 6

struct route_args {
    struct api *api;
    const struct http_request *req;
    struct http_reply *rep;
    int nseg;
    const char *seg[MAX_SEGS];
};

static const struct api_avatar *find_avatar(const struct api *a, const char *id)
{
    for (int i = 0; i < a->navatars; i++)
        if (strcmp(a->avatars[i].avatar.id, id) == 0)
            return &a->avatars[i];
    return NULL;
}

static void reply_blob(struct http_reply *rep, struct blob *b, const char *type)
{
    blob_ref(b);
    rep->status = 200;
    rep->blob = b;
    rep->content_type = type;
    rep->cache_control = CACHE_AVATAR;
}

static void get_health(struct route_args *r)
{
    struct store *st = conn(r->api);
    int n = 0;

    if (!st || store_count_signs(st, &n) < 0) {
        http_reply_error(r->rep, 503, "unavailable", "the database cannot be read", NULL);
        return;
    }
    http_reply_json(r->rep, 200, json_pack("{s:s, s:s, s:i, s:i, s:f, s:i, s:b}", "status", "ok",
                                           "version", ZHEST_VERSION, "signs", n, "avatars",
                                           r->api->navatars, "koef", (double)r->api->koef,
                                           "clips", r->api->nclips, "stemming",
                                           r->api->morph != NULL));
}

static void get_avatars(struct route_args *r)
{
    json_t *list = json_array();

    for (int i = 0; list && i < r->api->navatars; i++) {
        const struct avatar *av = &r->api->avatars[i].avatar;
        char model[128];

        snprintf(model, sizeof(model), API_PREFIX "avatars/%s/model.glb", av->id);
        json_array_append_new(list, json_pack("{s:s, s:s, s:s}", "id", av->id, "name", av->name,
                                              "model", model));
    }
    http_reply_json(r->rep, 200, json_pack("{s:o*}", "avatars", list));
}

static void get_avatar(struct route_args *r)
{
    const struct api_avatar *aa = find_avatar(r->api, r->seg[1]);

    if (!aa) {
        http_reply_error(r->rep, 404, "unknown_avatar", "no avatar has this id", "id");
        return;
    }
    if (r->nseg == 2)
        reply_blob(r->rep, aa->json, JSON_TYPE);
    else
        reply_blob(r->rep, aa->glb, "model/gltf-binary");
}

static void get_inventory(struct route_args *r)
{
    reply_blob(r->rep, r->api->inventory, JSON_TYPE);
}

/* Parses a decimal integer in [min, max]; 0 or -EINVAL. */
static int parse_int(const char *s, long long min, long long max, long long *out)
{
    char *end;
    long long v;

    if (!s || !*s || *s == '+' || *s == ' ')
        return -EINVAL;
    errno = 0;
    v = strtoll(s, &end, 10);
    if (errno || *end || v < min || v > max)
        return -EINVAL;
    *out = v;
    return 0;
}

static json_t *words_json(const struct store_sign *s)
{
    json_t *w = json_array();

    for (int i = 0; w && i < s->nwords; i++)
        json_array_append_new(w, json_string(s->words[i]));
    return w;
}

static json_t *sign_summary(const struct store_sign *s)
{
    return json_pack("{s:I, s:s, s:o*, s:s, s:b, s:b, s:i}", "id", (json_int_t)s->id, "gloss",
                     s->gloss, "words", words_json(s), "kind", s->kind, "verified", s->verified,
                     "demo", s->demo, "revision", s->revision);
}

static int add_summary(void *ctx, const struct store_sign *s)
{
    return json_array_append_new(ctx, sign_summary(s)) == 0 ? 0 : -ENOMEM;
}

static void get_signs(struct route_args *r)
{
    const char *q = http_query(r->req, "q"), *ls = http_query(r->req, "limit"),
               *os = http_query(r->req, "offset");
    long long limit = 50, offset = 0;
    char folded[512], lemmas[MORPH_LEMMAS_MAX][MORPH_WORD_MAX];
    const char *exact[MORPH_LEMMAS_MAX];
    struct store *st = conn(r->api);
    json_t *list;
    int total = 0, nlemmas = 0;

    if (ls && parse_int(ls, 1, SEARCH_LIMIT_MAX, &limit) < 0) {
        http_reply_error(r->rep, 400, "invalid", "limit must be an integer from 1 to 200", "limit");
        return;
    }
    if (os && parse_int(os, 0, INT_MAX, &offset) < 0) {
        http_reply_error(r->rep, 400, "invalid", "offset must be a non-negative integer", "offset");
        return;
    }
    if (text_fold(q ? q : "", folded, sizeof(folded)) < 0) {
        http_reply_error(r->rep, 400, "invalid", "q must be UTF-8 text of at most 200 characters",
                         "q");
        return;
    }
    /* An inflected form (маму) finds its lemma's sign (МАМА) too. */
    morph_lemmas(r->api->morph, q ? q : "", lemmas, &nlemmas);
    for (int i = 0; i < nlemmas; i++)
        exact[i] = lemmas[i];
    list = json_array();
    if (!st || !list ||
        store_sign_search(st, folded, exact, nlemmas, (int)limit, (int)offset, &total, add_summary,
                          list) < 0) {
        json_decref(list);
        http_reply_error(r->rep, 503, "unavailable", "the dictionary cannot be read", NULL);
        return;
    }
    http_reply_json(r->rep, 200, json_pack("{s:i, s:I, s:I, s:o}", "total", total, "limit",
                                           (json_int_t)limit, "offset", (json_int_t)offset,
                                           "signs", list));
}

/* Loads the sign named by r->seg[1]; on failure answers and returns < 0. */
static int load_sign(struct route_args *r, struct store *st, struct store_sign *s)
{
    long long id;
    int rc;

    if (parse_int(r->seg[1], 1, INT64_MAX, &id) < 0) {
        http_reply_error(r->rep, 404, "unknown_sign", "sign ids are positive integers", "id");
        return -EINVAL;
    }
    rc = st ? store_sign_get(st, id, s) : -EIO;
    if (rc == -ENOENT)
        http_reply_error(r->rep, 404, "unknown_sign", "no sign has this id", "id");
    else if (rc < 0)
        http_reply_error(r->rep, 503, "unavailable", "the dictionary cannot be read", NULL);
    return rc;
}

/* A sign as GET /api/v1/signs/{id} answers it. */
static json_t *sign_detail(const struct store_sign *s)
{
    json_t *o = sign_summary(s);

    if (o) {
        json_object_set_new(o, "provenance", json_string(s->provenance));
        json_object_set_new(o, "provenance_uk", s->provenance_uk && s->provenance_uk[0]
                                                    ? json_string(s->provenance_uk)
                                                    : json_null());
        json_object_set_new(o, "description",
                            s->description ? json_loads(s->description, 0, NULL) : json_null());
        json_object_set_new(o, "hand_keyed", json_boolean(s->keys != NULL));
    }
    return o;
}

static void get_sign(struct route_args *r)
{
    struct store *st = conn(r->api);
    struct store_sign s;

    if (load_sign(r, st, &s) < 0)
        return;
    http_reply_json(r->rep, 200, sign_detail(&s));
    store_sign_clear(&s);
}

/* --- authoring --- */

#define GLOSS_CHARS 64
#define WORD_CHARS 64
#define PROVENANCE_BYTES 2000

/* Answers 401 or 403 unless the request carries a known token. */
static int authorised(struct route_args *r, struct store *st)
{
    int rc = st ? auth_check(st, http_header(r->req, "Authorization")) : -EIO;

    if (rc == -EACCES)
        http_reply_error(r->rep, 401, "unauthorized",
                         "send Authorization: Bearer <token> (zhestd token create NAME)",
                         "Authorization");
    else if (rc == -EPERM)
        http_reply_error(r->rep, 403, "forbidden", "this token is not known", "Authorization");
    else if (rc < 0)
        http_reply_error(r->rep, 503, "unavailable", "the tokens cannot be read", NULL);
    return rc;
}

/* A one-line text field of 1..max_chars characters (UTF-8, no control
 * characters) that fits in max_bytes. */
static int text_field(const json_t *v, int max_chars, size_t max_bytes)
{
    return text_line(json_string_value(v), max_chars, max_bytes);
}

/* What an authoring request body says, checked; strings borrow from body. */
struct sign_input {
    struct store_sign sign;
    struct desc desc;
};

static int bad_input(struct route_args *r, const char *field, const char *msg)
{
    http_reply_error(r->rep, 400, "invalid", msg, field);
    return -EINVAL;
}

static int parse_words(struct route_args *r, const json_t *words, struct store_sign *sign)
{
    const json_t *w;
    size_t i;
    char field[32];

    if (!json_is_array(words) || json_array_size(words) < 1 ||
        json_array_size(words) > STORE_MAX_WORDS)
        return bad_input(r, "words", "an array of 1 to 32 words");
    json_array_foreach(words, i, w) {
        if (!text_field(w, WORD_CHARS, 4 * WORD_CHARS)) {
            snprintf(field, sizeof(field), "words[%zu]", i);
            return bad_input(r, field, "a word of 1 to 64 characters");
        }
        sign->words[sign->nwords++] = (char *)json_string_value(w);
    }
    return 0;
}

static int parse_sign_input(struct route_args *r, const json_t *body, struct sign_input *in)
{
    static const char *const known[] = {"gloss", "words", "kind", "description", "provenance",
                                        "provenance_uk", "verified"};
    const json_t *prov_uk = json_object_get(body, "provenance_uk");
    const json_t *kind = json_object_get(body, "kind"), *verified = json_object_get(body, "verified");
    const char *key;
    json_t *v;
    struct desc_error err;
    char field[DESC_FIELD_MAX + 16];

    memset(in, 0, sizeof(*in));
    if (!json_is_object(body))
        return bad_input(r, NULL, "the body must be a JSON object");
    json_object_foreach((json_t *)body, key, v) {
        size_t k = 0;

        while (k < sizeof(known) / sizeof(known[0]) && strcmp(known[k], key) != 0)
            k++;
        if (k == sizeof(known) / sizeof(known[0]))
            return bad_input(r, key, "unknown field");
    }
    if (!text_field(json_object_get(body, "gloss"), GLOSS_CHARS, STORE_GLOSS_MAX))
        return bad_input(r, "gloss", "a gloss of 1 to 64 characters");
    snprintf(in->sign.gloss, sizeof(in->sign.gloss), "%s",
             json_string_value(json_object_get(body, "gloss")));
    if (parse_words(r, json_object_get(body, "words"), &in->sign) < 0)
        return -EINVAL;
    if (kind && (!json_is_string(kind) || (strcmp(json_string_value(kind), "sign") != 0 &&
                                           strcmp(json_string_value(kind), "letter") != 0)))
        return bad_input(r, "kind", "\"sign\" or \"letter\"");
    snprintf(in->sign.kind, sizeof(in->sign.kind), "%s", kind ? json_string_value(kind) : "sign");
    if (!text_field(json_object_get(body, "provenance"), PROVENANCE_BYTES, PROVENANCE_BYTES + 1))
        return bad_input(r, "provenance", "who made this entry and from what sources (1 to 2000 bytes)");
    in->sign.provenance = (char *)json_string_value(json_object_get(body, "provenance"));
    if (prov_uk && !text_field(prov_uk, PROVENANCE_BYTES, PROVENANCE_BYTES + 1))
        return bad_input(r, "provenance_uk", "the provenance in Ukrainian (1 to 2000 bytes)");
    in->sign.provenance_uk = (char *)json_string_value(prov_uk);
    if (verified && !json_is_boolean(verified))
        return bad_input(r, "verified", "true or false");
    in->sign.verified = json_is_true(verified);
    if (!json_object_get(body, "description"))
        return bad_input(r, "description", "the sign in the notation is required");
    if (desc_parse(json_object_get(body, "description"), &r->api->inv, &in->desc, &err) < 0) {
        snprintf(field, sizeof(field), "description%s%s",
                 strcmp(err.field, "description") == 0 ? "" : ".",
                 strcmp(err.field, "description") == 0 ? "" : err.field);
        return bad_input(r, field, err.message);
    }
    return 0;
}

/* Synthesises the input on every avatar (before anything is written). */
static int synth_all(struct route_args *r, struct store *st, const struct sign_input *in,
                     struct motion *m)
{
    struct desc_error err;
    char field[DESC_FIELD_MAX + 16];

    for (int i = 0; i < r->api->navatars; i++) {
        const struct api_avatar *aa = &r->api->avatars[i];
        float neutral[SKEL_MAX_BONES * 3];
        int rc = sign_neutral(st, &aa->avatar, neutral);

        if (rc == 0)
            rc = synth_sign(&in->desc, &aa->collide, neutral, NULL, &m[i], &err);
        if (rc == -EINVAL || rc == -ERANGE) {
            snprintf(field, sizeof(field), "description.%s", err.field);
            bad_input(r, field, err.message);
        } else if (rc < 0) {
            http_reply_error(r->rep, 503, "unavailable", "the sign cannot be made now", NULL);
        }
        if (rc < 0) {
            while (i-- > 0)
                motion_free(&m[i]);
            return rc;
        }
    }
    return 0;
}

/* Inserts (id 0) or updates the sign and stores its motions, all in one
 * transaction. *id and *revision get what was written. */
static int write_sign(struct store *st, const struct store_sign *sign, const struct motion *m,
                      const struct api *api, int64_t *id, int *revision)
{
    int rc = store_begin(st);

    if (rc == 0 && *id == 0) {
        rc = store_sign_insert(st, sign, id);
        *revision = 1;
    } else if (rc == 0) {
        rc = store_sign_update(st, *id, sign, revision);
    }
    for (int i = 0; rc == 0 && i < api->navatars; i++)
        rc = store_motion_put(st, *id, *revision, api->avatars[i].avatar.id,
                              api->avatars[i].avatar.revision, &m[i]);
    if (rc == 0)
        rc = store_commit(st);
    if (rc < 0)
        store_rollback(st);
    return rc;
}

/* POST /api/v1/signs (r->nseg == 1) and PUT /api/v1/signs/{id}. */
static void put_sign(struct route_args *r)
{
    struct store *st = conn(r->api);
    struct motion m[MAX_AVATARS];
    struct sign_input in;
    struct store_sign old, saved;
    json_error_t jerr;
    json_t *body = NULL;
    size_t len;
    const char *text = http_body(r->req, &len);
    int64_t id = 0;
    int revision = 0, rc;

    if (authorised(r, st) < 0)
        return;
    if (r->nseg == 2) {
        if (load_sign(r, st, &old) < 0)
            return;
        id = old.id;
        rc = strcmp(old.kind, "posture") == 0;
        store_sign_clear(&old);
        if (rc) {
            http_reply_error(r->rep, 409, "conflict", "the neutral posture cannot be changed", "id");
            return;
        }
    }
    body = json_loadb(text ? text : "", len, JSON_REJECT_DUPLICATES, &jerr);
    if (!body) {
        char msg[256];

        snprintf(msg, sizeof(msg), "not JSON: %s (line %d, column %d)", jerr.text, jerr.line,
                 jerr.column);
        http_reply_error(r->rep, 400, "invalid_json", msg, NULL);
        return;
    }
    if (parse_sign_input(r, body, &in) < 0 || synth_all(r, st, &in, m) < 0) {
        json_decref(body);
        return;
    }
    in.sign.description = json_dumps(json_object_get(body, "description"), JSON_COMPACT);
    rc = in.sign.description ? write_sign(st, &in.sign, m, r->api, &id, &revision) : -ENOMEM;
    for (int i = 0; i < r->api->navatars; i++)
        motion_free(&m[i]);
    free(in.sign.description);
    json_decref(body);
    if (rc < 0 || store_sign_get(st, id, &saved) < 0) {
        http_reply_error(r->rep, rc == -EBUSY ? 503 : 500, "unavailable",
                         "the sign could not be saved; nothing was written", NULL);
        return;
    }
    if (r->nseg == 1)
        snprintf(r->rep->location, sizeof(r->rep->location), API_PREFIX "signs/%lld", (long long)id);
    http_reply_json(r->rep, r->nseg == 1 ? 201 : 200, sign_detail(&saved));
    store_sign_clear(&saved);
}

/* POST /api/v1/signs.bvh?gloss=G&words=a,b[&provenance=P][&avatar=ID]
 * with a BVH motion capture as the body: a recorded sign, retargeted to
 * the avatar's skeleton (store/record.h). */
static void post_recorded(struct route_args *r)
{
    struct store *st = conn(r->api);
    const char *list = http_query(r->req, "words"), *av = http_query(r->req, "avatar");
    const struct api_avatar *aa = find_avatar(r->api, av ? av : "default");
    const char *words[STORE_MAX_WORDS];
    char buf[4096], *save = NULL;
    struct record_error err;
    struct store_sign saved;
    struct record_sign in;
    int64_t id = 0;
    size_t len = 0;
    const char *body;
    int nwords = 0, rc;

    if (authorised(r, st) < 0)
        return;
    if (!aa) {
        bad_input(r, "avatar", "no avatar has this id");
        return;
    }
    if (!list || strlen(list) >= sizeof(buf)) {
        bad_input(r, "words", "the words the sign stands for, comma-separated");
        return;
    }
    snprintf(buf, sizeof(buf), "%s", list);
    for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        if (nwords == STORE_MAX_WORDS) {
            bad_input(r, "words", "at most 32 words");
            return;
        }
        words[nwords++] = t;
    }
    body = http_body(r->req, &len);
    in = (struct record_sign){.gloss = http_query(r->req, "gloss"), .words = words,
                              .nwords = nwords, .source = "uploaded to POST /api/v1/signs.bvh",
                              .note = http_query(r->req, "provenance")};
    rc = record_import(st, &aa->avatar, body ? body : "", len, &in, &id, &err);
    if (rc == -EINVAL) {
        bad_input(r, err.field, err.message);
        return;
    }
    if (rc < 0 || store_sign_get(st, id, &saved) < 0) {
        http_reply_error(r->rep, rc == -EBUSY ? 503 : 500, "unavailable",
                         "the sign could not be saved; nothing was written", NULL);
        return;
    }
    snprintf(r->rep->location, sizeof(r->rep->location), API_PREFIX "signs/%lld", (long long)id);
    http_reply_json(r->rep, 201, sign_detail(&saved));
    store_sign_clear(&saved);
}

static void delete_sign(struct route_args *r)
{
    struct store *st = conn(r->api);
    struct store_sign s;
    int rc;

    if (authorised(r, st) < 0 || load_sign(r, st, &s) < 0)
        return;
    if (strcmp(s.kind, "posture") == 0) {
        store_sign_clear(&s);
        http_reply_error(r->rep, 409, "conflict", "every sign starts from the neutral posture; it stays", "id");
        return;
    }
    rc = store_begin(st);
    if (rc == 0)
        rc = store_sign_delete(st, s.id);
    if (rc == 0)
        rc = store_commit(st);
    if (rc < 0) {
        store_rollback(st);
        http_reply_error(r->rep, 503, "unavailable", "the sign could not be deleted", NULL);
    } else {
        r->rep->status = 204;
    }
    store_sign_clear(&s);
}

/* Answers with json (stolen) as a blob kept in the cache under key, so the
 * next identical request is served without building it again. */
static void reply_cached_json(struct route_args *r, const char *key, json_t *json)
{
    char *text = json ? json_dumps(json, JSON_COMPACT | JSON_REAL_PRECISION(7)) : NULL;
    struct blob *b = NULL;

    json_decref(json);
    if (!text || blob_new(JSON_TYPE, text, strlen(text), BLOB_GZIP_QUICK, &b) < 0) {
        free(text);
        http_reply_error(r->rep, 500, "internal", "cannot build the answer", NULL);
        return;
    }
    cache_put(r->api->cache, key, b);
    r->rep->status = 200;
    r->rep->content_type = JSON_TYPE;
    r->rep->blob = b;
}

/* Makes and stores the motion of sign s on avatar aa, for a sign or an
 * avatar that changed since its motion was stored. */
static int make_motion(struct api *api, struct store *st, const struct store_sign *s,
                       const struct api_avatar *aa, struct motion *m)
{
    float neutral[SKEL_MAX_BONES * 3];
    struct desc_error err;
    int posture = strcmp(s->kind, "posture") == 0;
    int rc = posture ? 0 : sign_neutral(st, &aa->avatar, neutral);

    if (rc == 0)
        rc = sign_motion(s, &api->inv, &aa->collide, posture ? NULL : neutral, NULL, m, &err);
    if (rc < 0)
        return rc;
    rc = store_begin(st);
    if (rc == 0)
        rc = store_motion_put(st, s->id, s->revision, aa->avatar.id, aa->avatar.revision, m);
    if (rc == 0)
        rc = store_commit(st);
    if (rc < 0) {
        store_rollback(st);
        motion_free(m);
    }
    return rc;
}

/* The stored (or newly made) motion of one sign on one avatar; on failure
 * *status is the HTTP status to answer. */
static int sign_motion_of(struct api *api, struct store *st, const struct store_sign *s,
                          const struct api_avatar *aa, struct motion *m, int *status)
{
    int rc = store_motion_get(st, s->id, aa->avatar.id, m);

    if (rc == -ENOENT)
        rc = make_motion(api, st, s, aa, m);
    if (rc < 0)
        *status = rc == -ENOENT ? 404 : 503;
    return rc;
}

/* What a motion route answers in: Motion JSON, BVH, an animated GLB or a
 * VRM Animation, from the route's last segment. */
enum motion_format { FORMAT_JSON, FORMAT_BVH, FORMAT_GLB, FORMAT_VRMA };

static enum motion_format route_format(const struct route_args *r)
{
    const char *last = r->seg[r->nseg - 1];

    return strcmp(last, "motion.bvh") == 0       ? FORMAT_BVH
           : strcmp(last, "animation.glb") == 0  ? FORMAT_GLB
           : strcmp(last, "animation.vrma") == 0 ? FORMAT_VRMA
                                                 : FORMAT_JSON;
}

/* Answers with motion m of avatar aa as BVH, as the avatar's GLB with the
 * motion as the animation `name`, or as a VRM Animation, kept in the cache
 * under key. */
static void reply_export(struct route_args *r, const char *key, const struct api_avatar *aa,
                         const struct motion *m, enum motion_format fmt, const char *name)
{
    const char *type = fmt == FORMAT_BVH ? "text/plain; charset=utf-8" : "model/gltf-binary";
    struct blob *b = NULL;
    uint8_t *data = NULL;
    size_t len = 0, glen;
    int rc;

    if (fmt == FORMAT_BVH) {
        rc = bvh_write(&aa->avatar.skel, m, (char **)&data, &len);
    } else if (fmt == FORMAT_VRMA) {
        rc = anim_vrma(&aa->avatar.skel, m, name, &data, &len);
    } else {
        const uint8_t *glb = blob_bytes(aa->glb, 0, &glen);

        rc = anim_glb(glb, glen, &aa->avatar.skel, m, name, &data, &len);
    }
    if (rc == 0 && (rc = blob_new(type, data, len, BLOB_GZIP_QUICK, &b)) < 0)
        free(data);
    if (rc < 0) {
        http_reply_error(r->rep, 500, "internal", "cannot build the answer", NULL);
        return;
    }
    cache_put(r->api->cache, key, b);
    r->rep->status = 200;
    r->rep->content_type = blob_type(b);
    r->rep->blob = b;
}

/* GET /api/v1/signs/{id}/motion (JSON), .../motion.bvh, .../animation.glb,
 * .../animation.vrma */
static void get_motion(struct route_args *r)
{
    const char *av_id = http_query(r->req, "avatar");
    const struct api_avatar *aa = find_avatar(r->api, av_id ? av_id : "default");
    enum motion_format fmt = route_format(r);
    struct store *st = conn(r->api);
    struct store_sign s;
    struct motion m;
    char key[128];
    json_t *o = NULL, *seg;
    int status = 500;

    if (!aa) {
        http_reply_error(r->rep, 400, "unknown_avatar", "no avatar has this id", "avatar");
        return;
    }
    if (load_sign(r, st, &s) < 0)
        return;
    snprintf(key, sizeof(key), "motion/%lld/%d/%s/%d/%d", (long long)s.id, s.revision,
             aa->avatar.id, aa->avatar.revision, fmt);
    r->rep->blob = cache_get(r->api->cache, key);
    if (r->rep->blob) {
        r->rep->status = 200;
        r->rep->content_type = blob_type(r->rep->blob);
    } else if (sign_motion_of(r->api, st, &s, aa, &m, &status) == 0) {
        if (fmt != FORMAT_JSON) {
            reply_export(r, key, aa, &m, fmt, s.gloss);
        } else {
            seg = json_pack("[o]", motion_segment(&m, strcmp(s.kind, "posture") == 0 ? "posture"
                                                                                  : "sign",
                                                  s.id, s.gloss, 0));
            if (!seg || motion_to_json(&m, &aa->avatar.skel, aa->avatar.id, seg, &o) < 0)
                o = NULL;
            reply_cached_json(r, key, o);
        }
        motion_free(&m);
    } else if (status == 404) {
        http_reply_error(r->rep, 404, "no_motion", "this sign has no motion for this avatar yet",
                         "avatar");
    } else {
        http_reply_error(r->rep, status, "unavailable", "the motion cannot be read", NULL);
    }
    store_sign_clear(&s);
}

/* POST /api/v1/synthesize {"description": {...}, "avatar", "hand"}: the
 * motion of a description that is not stored, for editors to preview as
 * they write; the same validation as authoring. Writes nothing. */
static void post_synthesize(struct route_args *r)
{
    size_t len;
    const char *text = http_body(r->req, &len);
    json_error_t jerr;
    json_t *body = json_loadb(text ? text : "", len, JSON_REJECT_DUPLICATES, &jerr), *o = NULL, *seg;
    const json_t *av = json_object_get(body, "avatar"), *hand = json_object_get(body, "hand");
    const struct api_avatar *aa;
    struct store *st = conn(r->api);
    struct desc d;
    struct synth_opts opts = {0};
    struct motion m;
    float neutral[SKEL_MAX_BONES * 3];
    struct desc_error err;
    char field[DESC_FIELD_MAX + 16];
    int rc;

    if (!json_is_object(body)) {
        json_decref(body);
        http_reply_error(r->rep, 400, "invalid_json", "the body must be a JSON object", NULL);
        return;
    }
    aa = find_avatar(r->api, av ? (json_string_value(av) ? json_string_value(av) : "") : "default");
    if (!aa)
        rc = bad_input(r, "avatar", "no avatar has this id");
    else if (hand && (!json_is_string(hand) || (strcmp(json_string_value(hand), "left") != 0 &&
                                                strcmp(json_string_value(hand), "right") != 0)))
        rc = bad_input(r, "hand", "the dominant hand: right or left");
    else if (desc_parse(json_object_get(body, "description"), &r->api->inv, &d, &err) < 0) {
        snprintf(field, sizeof(field), "description%s%s", strcmp(err.field, "description") ? "." : "",
                 strcmp(err.field, "description") ? err.field : "");
        rc = bad_input(r, field, err.message);
    } else {
        rc = st ? sign_neutral(st, &aa->avatar, neutral) : -EIO;
        opts.left_handed = hand && strcmp(json_string_value(hand), "left") == 0;
        if (rc == 0 && (rc = synth_sign(&d, &aa->collide, neutral, &opts, &m, &err)) < 0) {
            snprintf(field, sizeof(field), "description.%s", err.field);
            bad_input(r, field, err.message);
        } else if (rc < 0) {
            http_reply_error(r->rep, 503, "unavailable", "the neutral posture cannot be read", NULL);
        }
    }
    if (rc == 0) {
        seg = json_pack("[o]", motion_segment(&m, "sign", -1, NULL, 0));
        if (!seg || motion_to_json(&m, &aa->avatar.skel, aa->avatar.id, seg, &o) < 0)
            o = NULL;
        motion_free(&m);
        http_reply_json(r->rep, 200, o);
    }
    json_decref(body);
}

/* --- sequences --- */

#define SEQ_MAX_SIGNS 100
#define SEQ_MAX_TEXT 2000

/* A sentence being answered: its signs (resolved by sentence.h), their
 * parts and motions. */
struct seq_req {
    struct api *api;
    struct store *st;
    const struct api_avatar *aa;
    enum motion_format fmt;
    struct seq_opts opts;
    struct sentence sen;
    struct seq_part parts[SEQUENCE_MAX_PARTS];
    struct motion motions[SEQUENCE_MAX_PARTS];
    int motion_of[SEQUENCE_MAX_PARTS]; /* index into motions of each part */
    int nmotions;
    char key[4096];                    /* the cache key: what the answer depends on */
    size_t keylen;
};

static void seq_free(struct seq_req *q)
{
    sentence_clear(&q->sen);
    for (int i = 0; i < q->nmotions; i++)
        motion_free(&q->motions[i]);
}

static void key_add(struct seq_req *q, const char *fmt, long long a, int b)
{
    int n = snprintf(q->key + q->keylen, sizeof(q->key) - q->keylen, fmt, a, b);

    if (n > 0 && q->keylen + (size_t)n < sizeof(q->key))
        q->keylen += (size_t)n;
}

/* Answers the error the sentence was refused with; returns rc. */
static int seq_refused(struct route_args *r, struct seq_req *q, int rc)
{
    if (rc < 0)
        http_reply_error(r->rep, q->sen.err.status, q->sen.err.code, q->sen.err.message,
                         q->sen.err.field);
    return rc;
}

/* The resolved signs as parts, each sign's motion shared by its repeats.
 * The motions are loaded later, and only when the answer is not in the
 * cache (see seq_motions). */
static void seq_parts(struct seq_req *q)
{
    for (int i = 0; i < q->sen.nsigns; i++) {
        const struct store_sign *s = &q->sen.signs[i];
        int m;

        for (m = 0; m < i && q->sen.signs[m].id != s->id; m++)
            ;
        q->motion_of[i] = m < i ? q->motion_of[m] : q->nmotions++;
        q->parts[i] = (struct seq_part){.sign = s->id, .gloss = s->gloss, .word = q->sen.word[i],
                                        .kind = q->sen.letter[i] ? "letter" : s->kind};
        key_add(q, "%lld:%d,", (long long)s->id, s->revision);
    }
}

/* Loads (or makes) the motion of every distinct sign of the sentence. */
static int seq_motions(struct route_args *r, struct seq_req *q)
{
    for (int i = 0, next = 0; i < q->sen.nsigns; i++) {
        struct motion *mo = &q->motions[q->motion_of[i]];
        int rc;

        if (q->motion_of[i] < next)
            continue; /* a sign met before */
        next++;
        rc = store_motion_get(q->st, q->sen.signs[i].id, q->aa->avatar.id, mo);
        if (rc == -ENOENT)
            rc = make_motion(q->api, q->st, &q->sen.signs[i], q->aa, mo);
        if (rc < 0) {
            http_reply_error(r->rep, 503, "no_motion", "a sign of the sentence has no motion now",
                             NULL);
            return rc;
        }
    }
    return 0;
}

/* The options shared by GET (query string) and POST (body): fps, speed,
 * hand, transition, avatar. get(name) returns the value as text or NULL. */
static int seq_options(struct route_args *r, struct seq_req *q, const char *fps, const char *speed,
                       const char *hand, const char *mode, const char *avatar)
{
    long long f = MOTION_FPS;
    char *end = NULL;
    double sp = speed ? strtod(speed, &end) : 1.0;

    q->aa = find_avatar(r->api, avatar ? avatar : "default");
    if (!q->aa)
        return bad_input(r, "avatar", "no avatar has this id");
    if (fps && parse_int(fps, 10, 60, &f) < 0)
        return bad_input(r, "fps", "frames per second, 10 to 60");
    if ((speed && (*end || !*speed)) || !(sp >= 0.25 && sp <= 4.0))
        return bad_input(r, "speed", "a speed from 0.25 to 4");
    if (hand && strcmp(hand, "right") != 0 && strcmp(hand, "left") != 0)
        return bad_input(r, "hand", "the dominant hand: right or left");
    if (mode && strcmp(mode, "linear") != 0 && strcmp(mode, "smooth") != 0)
        return bad_input(r, "transition", "linear (formula 4) or smooth (minimum jerk)");
    q->opts = (struct seq_opts){.mode = mode && mode[0] == 's' ? TRANSITION_SMOOTH : TRANSITION_LINEAR,
                                .koef = r->api->koef, .fps = (int)f, .speed = (float)sp,
                                .left_handed = hand && hand[0] == 'l'};
    q->keylen = (size_t)snprintf(q->key, sizeof(q->key), "seq%d/%s:%d/%d/%d/%g/%d/%g/", q->fmt,
                                 q->aa->avatar.id, q->aa->avatar.revision, q->opts.mode, q->opts.fps,
                                 (double)q->opts.speed, q->opts.left_handed, (double)q->opts.koef);
    return 0;
}

/* Builds (or finds in the cache) the answer for a resolved sentence. */
static void seq_answer(struct route_args *r, struct seq_req *q)
{
    struct store_sign posture;
    struct motion pm, out;
    struct seq_part pp;
    json_t *segments = NULL, *o = NULL;
    int64_t pid;
    int rc;

    seq_parts(q);
    if (q->sen.words) {
        char *w = json_dumps(q->sen.words, JSON_COMPACT);

        snprintf(q->key + q->keylen, sizeof(q->key) - q->keylen, "%s", w ? w : "");
        free(w);
    }
    r->rep->blob = cache_get(r->api->cache, q->key);
    if (r->rep->blob) {
        r->rep->status = 200;
        r->rep->content_type = blob_type(r->rep->blob);
        return;
    }
    if (seq_motions(r, q) < 0)
        return;
    rc = store_posture_id(q->st, &pid);
    if (rc == 0)
        rc = store_sign_get(q->st, pid, &posture);
    if (rc < 0) {
        http_reply_error(r->rep, 503, "unavailable", "the neutral posture cannot be read", NULL);
        return;
    }
    rc = store_motion_get(q->st, pid, q->aa->avatar.id, &pm);
    if (rc == -ENOENT)
        rc = make_motion(r->api, q->st, &posture, q->aa, &pm);
    for (int i = 0; i < q->sen.nsigns; i++)
        q->parts[i].m = &q->motions[q->motion_of[i]];
    pp = (struct seq_part){.m = &pm, .sign = pid, .gloss = posture.gloss, .kind = "posture", .word = -1};
    if (rc == 0)
        rc = sequence_build(&q->aa->collide, &q->aa->avatar.skel, &pp, q->parts, q->sen.nsigns, &q->opts,
                            &out, &segments);
    if (rc == 0 && q->fmt != FORMAT_JSON) {
        json_decref(segments);
        reply_export(r, q->key, q->aa, &out, q->fmt, "sequence");
        motion_free(&out);
    } else if (rc == 0) {
        rc = motion_to_json(&out, &q->aa->avatar.skel, q->aa->avatar.id, segments, &o);
        motion_free(&out);
    }
    if (rc == 0 && q->sen.words && o)
        json_object_set(o, "words", q->sen.words);
    if (pm.frames)
        motion_free(&pm);
    store_sign_clear(&posture);
    if (rc < 0)
        http_reply_error(r->rep, 500, "internal", "the sentence could not be built", NULL);
    else if (q->fmt == FORMAT_JSON)
        reply_cached_json(r, q->key, o);
}

static struct seq_req *seq_new(struct route_args *r)
{
    struct seq_req *q = calloc(1, sizeof(*q));

    if (!q) {
        http_reply_error(r->rep, 503, "unavailable", "out of memory", NULL);
        return NULL;
    }
    q->api = r->api;
    q->fmt = route_format(r);
    q->st = conn(r->api);
    if (!q->st) {
        free(q);
        http_reply_error(r->rep, 503, "unavailable", "the dictionary cannot be read", NULL);
        return NULL;
    }
    sentence_init(&q->sen, q->st, r->api->morph);
    return q;
}

/* GET /api/v1/sequence?signs=12,ДЯКУЮ,34 (or text=...) &fps=&speed=&hand=
 * &transition=&avatar=: cacheable, and open to pages on any origin. */
static void get_sequence(struct route_args *r)
{
    const char *list = http_query(r->req, "signs"), *text = http_query(r->req, "text");
    struct seq_req *q = seq_new(r);
    char buf[4096], *save = NULL;
    size_t i = 0;
    int rc;

    if (!q)
        return;
    rc = seq_options(r, q, http_query(r->req, "fps"), http_query(r->req, "speed"),
                     http_query(r->req, "hand"), http_query(r->req, "transition"),
                     http_query(r->req, "avatar"));
    if (rc == 0 && !list == !text)
        rc = bad_input(r, "signs", "give either signs (ids, words or glosses, comma-separated) or text");
    else if (rc == 0 && text && strlen(text) > SEQ_MAX_TEXT) {
        http_reply_error(r->rep, 413, "too_large", "the text is longer than 2000 bytes", "text");
        rc = -E2BIG;
    } else if (rc == 0 && text) {
        rc = seq_refused(r, q, sentence_text(&q->sen, text));
        list = NULL;
    } else if (rc == 0 && !*list) {
        rc = bad_input(r, "signs", "a comma-separated list of sign ids, words or glosses");
    }
    if (rc == 0 && list && strlen(list) >= sizeof(buf)) {
        http_reply_error(r->rep, 413, "too_large", "the list of signs is too long", "signs");
        rc = -E2BIG;
    }
    if (rc == 0 && list)
        snprintf(buf, sizeof(buf), "%s", list);
    for (char *t = rc == 0 && list ? strtok_r(buf, ",", &save) : NULL; t && rc == 0;
         t = strtok_r(NULL, ",", &save), i++) {
        long long id;
        json_t *v;

        if (i == SEQ_MAX_SIGNS) {
            http_reply_error(r->rep, 413, "too_large", "at most 100 signs in a sequence", "signs");
            rc = -E2BIG;
            break;
        }
        v = parse_int(t, 1, INT64_MAX, &id) == 0 ? json_integer(id) : json_string(t);
        rc = v ? seq_refused(r, q, sentence_sign(&q->sen, v, i)) : bad_input(r, "signs", "not UTF-8");
        json_decref(v);
    }
    if (rc == 0)
        seq_answer(r, q);
    seq_free(q);
    free(q);
}

/* Body field key as an option string: NULL when absent, "?" (refused by
 * seq_options) when it is not a string. */
static const char *opt_string(const json_t *body, const char *key)
{
    const json_t *v = json_object_get(body, key);

    return !v ? NULL : json_is_string(v) ? json_string_value(v) : "?";
}

/* POST /api/v1/sequence {"signs": [...]} or {"text": "..."}, with options. */
static void post_sequence(struct route_args *r)
{
    static const char *const known[] = {"signs", "text", "fps", "speed", "hand", "transition", "avatar"};
    struct seq_req *q;
    size_t len, i;
    const char *text = http_body(r->req, &len), *key;
    json_error_t jerr;
    json_t *body = json_loadb(text ? text : "", len, JSON_REJECT_DUPLICATES, &jerr), *signs, *v;
    char fps[16] = "", speed[32] = "";
    int rc = 0;

    if (!json_is_object(body)) {
        json_decref(body);
        http_reply_error(r->rep, 400, "invalid_json", "the body must be a JSON object", NULL);
        return;
    }
    q = seq_new(r);
    json_object_foreach(body, key, v) {
        size_t k = 0;

        while (k < sizeof(known) / sizeof(known[0]) && strcmp(known[k], key) != 0)
            k++;
        if (rc == 0 && k == sizeof(known) / sizeof(known[0]))
            rc = bad_input(r, key, "unknown field");
    }
    if ((v = json_object_get(body, "fps")) && json_is_integer(v))
        snprintf(fps, sizeof(fps), "%lld", (long long)json_integer_value(v));
    else if (v)
        snprintf(fps, sizeof(fps), "x");
    if ((v = json_object_get(body, "speed")) && json_is_number(v))
        snprintf(speed, sizeof(speed), "%.17g", json_number_value(v));
    else if (v)
        snprintf(speed, sizeof(speed), "x");
    if (rc == 0 && q)
        rc = seq_options(r, q, fps[0] ? fps : NULL, speed[0] ? speed : NULL,
                         opt_string(body, "hand"), opt_string(body, "transition"),
                         opt_string(body, "avatar"));
    signs = json_object_get(body, "signs");
    text = json_string_value(json_object_get(body, "text"));
    if (rc == 0 && q && !!signs == !!json_object_get(body, "text"))
        rc = bad_input(r, "signs", "give either signs or text");
    else if (rc == 0 && q && signs && (!json_is_array(signs) || json_array_size(signs) == 0))
        rc = bad_input(r, "signs", "a non-empty array of sign ids, words or glosses");
    else if (rc == 0 && q && signs && json_array_size(signs) > SEQ_MAX_SIGNS) {
        http_reply_error(r->rep, 413, "too_large", "at most 100 signs in a sequence", "signs");
        rc = -E2BIG;
    } else if (rc == 0 && q && !signs && !text) {
        rc = bad_input(r, "text", "a string of Ukrainian text");
    } else if (rc == 0 && q && !signs && strlen(text) > SEQ_MAX_TEXT) {
        http_reply_error(r->rep, 413, "too_large", "the text is longer than 2000 bytes", "text");
        rc = -E2BIG;
    }
    json_array_foreach(signs, i, v) {
        if (rc < 0 || !q)
            break;
        rc = seq_refused(r, q, sentence_sign(&q->sen, v, i));
    }
    if (rc == 0 && q && !signs)
        rc = seq_refused(r, q, sentence_text(&q->sen, text));
    if (rc == 0 && q)
        seq_answer(r, q);
    if (q) {
        seq_free(q);
        free(q);
    }
    json_decref(body);
}

/* One route: the pattern's segments ("*" matches one segment), the method
 * and its handler. */
struct route {
    const char *method;
    int nseg;
    const char *pattern[MAX_SEGS];
    void (*fn)(struct route_args *r);
};

static const struct route routes[] = {
    {"GET", 1, {"health"}, get_health},
    {"GET", 1, {"avatars"}, get_avatars},
    {"GET", 2, {"avatars", "*"}, get_avatar},
    {"GET", 3, {"avatars", "*", "model.glb"}, get_avatar},
    {"GET", 1, {"inventory"}, get_inventory},
    {"GET", 1, {"signs"}, get_signs},
    {"POST", 1, {"signs"}, put_sign},
    {"POST", 1, {"signs.bvh"}, post_recorded},
    {"GET", 2, {"signs", "*"}, get_sign},
    {"PUT", 2, {"signs", "*"}, put_sign},
    {"DELETE", 2, {"signs", "*"}, delete_sign},
    {"GET", 3, {"signs", "*", "motion"}, get_motion},
    {"GET", 3, {"signs", "*", "motion.bvh"}, get_motion},
    {"GET", 3, {"signs", "*", "animation.glb"}, get_motion},
    {"GET", 3, {"signs", "*", "animation.vrma"}, get_motion},
    {"POST", 1, {"synthesize"}, post_synthesize},
    {"GET", 1, {"sequence"}, get_sequence},
    {"POST", 1, {"sequence"}, post_sequence},
    {"GET", 2, {"sequence", "motion.bvh"}, get_sequence},
    {"POST", 2, {"sequence", "motion.bvh"}, post_sequence},
    {"GET", 2, {"sequence", "animation.glb"}, get_sequence},
    {"POST", 2, {"sequence", "animation.glb"}, post_sequence},
    {"GET", 2, {"sequence", "animation.vrma"}, get_sequence},
    {"POST", 2, {"sequence", "animation.vrma"}, post_sequence},
};

static int matches(const struct route *rt, const struct route_args *r)
{
    if (rt->nseg != r->nseg)
        return 0;
    for (int i = 0; i < rt->nseg; i++)
        if (strcmp(rt->pattern[i], "*") != 0 && strcmp(rt->pattern[i], r->seg[i]) != 0)
            return 0;
    return 1;
}

/* The Allow header for a path: its routes' methods. */
static const char *allowed(const struct route_args *r)
{
    int get = 0, post = 0, put = 0, del = 0;

    for (size_t i = 0; i < sizeof(routes) / sizeof(routes[0]); i++) {
        if (!matches(&routes[i], r))
            continue;
        get |= strcmp(routes[i].method, "GET") == 0;
        post |= strcmp(routes[i].method, "POST") == 0;
        put |= strcmp(routes[i].method, "PUT") == 0;
        del |= strcmp(routes[i].method, "DELETE") == 0;
    }
    if (post)
        return "GET, HEAD, POST";
    if (put || del)
        return "GET, HEAD, PUT, DELETE";
    return get ? "GET, HEAD" : "";
}

/* Splits the path after /api/v1/ into segments, in place in buf. */
static int split(const char *path, char *buf, size_t len, struct route_args *r)
{
    char *p, *save = NULL;

    if (strncmp(path, API_PREFIX, strlen(API_PREFIX)) != 0 ||
        strlen(path) - strlen(API_PREFIX) >= len)
        return -EINVAL;
    strcpy(buf, path + strlen(API_PREFIX));
    r->nseg = 0;
    for (p = strtok_r(buf, "/", &save); p; p = strtok_r(NULL, "/", &save)) {
        if (r->nseg == MAX_SEGS)
            return -EINVAL;
        r->seg[r->nseg++] = p;
    }
    return r->nseg > 0 ? 0 : -EINVAL;
}

void api_handle(void *ctx, const struct http_request *req, struct http_reply *rep)
{
    struct route_args r = {.api = ctx, .req = req, .rep = rep};
    const char *method = http_method(req);
    char buf[1024];
    int path_known = 0;

    if (split(http_path(req), buf, sizeof(buf), &r) < 0) {
        http_reply_error(rep, 404, "not_found", "no such API route", NULL);
        return;
    }
    for (size_t i = 0; i < sizeof(routes) / sizeof(routes[0]); i++) {
        if (!matches(&routes[i], &r))
            continue;
        path_known = 1;
        if (strcmp(routes[i].method, method) == 0 ||
            (strcmp(method, "HEAD") == 0 && strcmp(routes[i].method, "GET") == 0)) {
            rep->cors = strcmp(routes[i].method, "GET") == 0;
            routes[i].fn(&r);
            return;
        }
    }
    if (path_known) {
        rep->allow = allowed(&r);
        http_reply_error(rep, 405, "method_not_allowed", "this route does not take this method",
                         NULL);
    } else {
        http_reply_error(rep, 404, "not_found", "no such API route", NULL);
    }
}
