#include "api.h"

#include <errno.h>
#include <limits.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "store/auth.h"
#include "store/avatarin.h"
#include "store/lexicon.h"
#include "net/cache.h"
#include "net/param.h"
#include "store/clip.h"
#include "engine/collide.h"
#include "formats/anim.h"
#include "formats/bvh.h"
#include "formats/glb.h"
#include "formats/motionbin.h"
#include "formats/motionjson.h"
#include "notation/hamnosys_map.h"
#include "notation/inv.h"
#include "notation/morph.h"
#include "notation/sigml.h"
#include "store/record.h"
#include "store/seed.h"
#include "store/sentence.h"
#include "engine/sequence.h"
#include "store/sign.h"
#include "store/store.h"
#include "notation/text.h"

#define API_PREFIX "/api/v1/"
#define MAX_AVATARS AVATARIN_MAX
#define SEARCH_LIMIT_MAX 200
#define SEARCH_Q_CHARS 200
#define CACHE_AVATAR "public, max-age=300"
/* A content-addressed answer never changes: its URL is its bytes' digest. */
#define CACHE_IMMUTABLE "public, max-age=31536000, immutable"
#define ANSWERS API_PREFIX "answers/"
#define CACHE_BYTES (64u << 20) /* built motions and sequences kept in memory */
#define KEPT_BYTES (16u << 20)  /* planned transitions and sign motions kept, per avatar */
#define JSON_TYPE "application/json; charset=utf-8"

/* An avatar with its responses that never change while it does (the GLB
 * plain and compressed), and the transitions planned and the sign motions
 * read on it. */
struct api_avatar {
    struct avatar avatar;
    struct collide_body collide;
    struct blob *json;
    struct blob *glb;
    struct blob *glb_meshopt;
    struct cache *kept;
    struct seq_memo memo; /* the plans in kept */
};

struct api {
    char db_path[4096];
    pthread_key_t conn_key; /* each worker thread's own store connection */
    /* Avatars are only ever added (POST /api/v1/avatars), one at a time
     * under add_lock: a slot is filled before navatars counts it, and
     * readers read navatars once per pass. */
    atomic_int navatars;
    pthread_mutex_t add_lock;
    struct api_avatar avatars[MAX_AVATARS];
    struct inventory inv;
    struct blob *inventory; /* GET /api/v1/inventory */
    float koef;                  /* transition frames per metre (setting "koef") */
    int nclips;                  /* the recorded clips koef was estimated from */
    struct cache *cache;
    struct morph *morph;         /* NULL: no dictionary, no stemming */
    struct lexicon *lex;         /* the words and signs sentences met */
    atomic_uint generation;      /* bumped by every write to the dictionary */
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

/* A GLB form of the avatar (glb_write or glb_write_meshopt) as a blob. */
static int glb_blob(const struct avatar *av,
                    int (*write)(const struct avatar *, uint8_t **, size_t *), struct blob **out)
{
    uint8_t *glb = NULL;
    size_t len;
    int rc = write(av, &glb, &len);

    if (rc < 0)
        return rc;
    rc = blob_new("model/gltf-binary", glb, len, BLOB_GZIP_LASTING, out);
    if (rc < 0)
        free(glb);
    return rc;
}

/* Builds the cached responses of one avatar. */
static int avatar_blobs(struct api_avatar *aa)
{
    json_t *j = avatar_json(&aa->avatar);
    char *text = j ? json_dumps(j, JSON_COMPACT | JSON_REAL_PRECISION(7)) : NULL;
    int rc;

    json_decref(j);
    if (!text)
        return -ENOMEM;
    rc = blob_new(JSON_TYPE, text, strlen(text), BLOB_GZIP_LASTING, &aa->json);
    if (rc < 0) {
        free(text);
        return rc;
    }
    rc = glb_blob(&aa->avatar, glb_write, &aa->glb);
    return rc < 0 ? rc : glb_blob(&aa->avatar, glb_write_meshopt, &aa->glb_meshopt);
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
    rc = text ? blob_new(JSON_TYPE, text, strlen(text), BLOB_GZIP_LASTING, &a->inventory)
              : -ENOMEM;
    if (rc < 0)
        free(text);
    return rc;
}

/* The key of a transition plan: the two poses bit for bit, koef, mode
 * (the avatar is the cache's own). */
static int plan_key(const struct seq_plan_key *k, struct cache_key *out)
{
    struct cache_keyer w;

    cache_key_begin(&w);
    cache_key_bytes(&w, k->from, sizeof(float) * (size_t)k->nchan);
    cache_key_bytes(&w, k->to, sizeof(float) * (size_t)k->nchan);
    cache_key_bytes(&w, &k->koef, sizeof(k->koef));
    cache_key_int(&w, k->mode);
    return cache_key_end(&w, out);
}

/* A kept plan is a blob of two ints (via, frames) and the frames. */
static int plan_get(void *ctx, const struct seq_plan_key *k, float **frames, int *nframes, int *via)
{
    struct api_avatar *aa = ctx;
    struct cache_key key;
    struct blob *b = plan_key(k, &key) == 0 ? cache_get(aa->kept, &key) : NULL;
    const int *head;
    size_t len, bytes;
    int rc = -ENOENT;

    if (!b)
        return rc;
    head = blob_bytes(b, 0, &len);
    bytes = sizeof(float) * (size_t)head[1] * (size_t)k->nchan;
    *frames = malloc(bytes ? bytes : 1);
    if (*frames) {
        memcpy(*frames, head + 2, bytes);
        *via = head[0];
        *nframes = head[1];
        rc = 0;
    }
    blob_unref(b);
    return rc;
}

static void plan_put(void *ctx, const struct seq_plan_key *k, const float *frames, int nframes,
                     int via)
{
    struct api_avatar *aa = ctx;
    size_t bytes = sizeof(float) * (size_t)nframes * (size_t)k->nchan;
    int *data = malloc(2 * sizeof(int) + bytes);
    struct cache_key key;
    struct blob *b;

    if (!data || plan_key(k, &key) < 0) {
        free(data);
        return;
    }
    data[0] = via;
    data[1] = nframes;
    if (bytes)
        memcpy(data + 2, frames, bytes);
    if (blob_new("application/octet-stream", data, 2 * sizeof(int) + bytes, 0, &b) == 0) {
        cache_put(aa->kept, &key, b);
        blob_unref(b);
    }
}

static int make_motion(struct api *api, struct store *st, const struct store_sign *s,
                       const struct api_avatar *aa, struct motion *m);

/* Makes the neutral posture's motion on aa when the store has none (an
 * avatar new to it): every other sign starts from it (sign_neutral). */
static int posture_on(struct api *a, struct store *st, const struct api_avatar *aa)
{
    float neutral[SKEL_MAX_BONES * 3];
    struct store_sign p;
    struct motion m;
    int64_t id;
    int rc = sign_neutral(st, &aa->avatar, neutral);

    if (rc != -ENOENT)
        return rc;
    rc = store_posture_id(st, &id);
    if (rc == 0 && (rc = store_sign_get(st, id, &p)) == 0) {
        rc = make_motion(a, st, &p, aa, &m);
        if (rc == 0)
            motion_free(&m);
        store_sign_clear(&p);
    }
    return rc;
}

static void avatar_slot_free(struct api_avatar *aa)
{
    avatar_free(&aa->avatar);
    if (aa->json)
        blob_unref(aa->json);
    if (aa->glb)
        blob_unref(aa->glb);
    if (aa->glb_meshopt)
        blob_unref(aa->glb_meshopt);
    cache_free(aa->kept);
    memset(aa, 0, sizeof(*aa));
}

/* Makes *av (whose arrays it takes over, even on failure) the next avatar
 * served, with its responses, collision shapes and neutral posture. The
 * caller holds add_lock or is the only thread. */
static int add_avatar(struct api *a, struct store *st, struct avatar *av)
{
    int i = atomic_load(&a->navatars), rc;
    struct api_avatar *aa = &a->avatars[i];

    if (i >= MAX_AVATARS) {
        avatar_free(av);
        return -ENOSPC;
    }
    aa->avatar = *av;
    memset(av, 0, sizeof(*av));
    aa->memo = (struct seq_memo){.ctx = aa, .get = plan_get, .put = plan_put};
    rc = cache_new(KEPT_BYTES, &aa->kept);
    if (rc == 0)
        rc = avatar_blobs(aa);
    if (rc == 0)
        rc = collide_init(&aa->avatar, &aa->collide);
    if (rc == 0)
        rc = posture_on(a, st, aa);
    if (rc < 0) {
        avatar_slot_free(aa);
        return rc;
    }
    atomic_store(&a->navatars, i + 1);
    return 0;
}

static int load_avatars(struct api *a, struct store *st)
{
    char ids[MAX_AVATARS][AVATAR_ID_MAX], first[AVATAR_ID_MAX];
    int n, rc = store_avatar_ids(st, ids, MAX_AVATARS, &n);

    /* The default avatar is avatars[0], what a request naming none gets. */
    for (int i = 1; rc == 0 && i < n; i++) {
        if (strcmp(ids[i], "default") == 0) {
            memcpy(first, ids[0], sizeof(first));
            memcpy(ids[0], ids[i], sizeof(first));
            memcpy(ids[i], first, sizeof(first));
        }
    }
    for (int i = 0; rc == 0 && i < n; i++) {
        struct avatar av;

        rc = store_avatar_get(st, ids[i], &av);
        if (rc == 0)
            rc = add_avatar(a, st, &av);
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
    if (pthread_mutex_init(&a->add_lock, NULL) != 0)
        goto fail_early;
    if (pthread_key_create(&a->conn_key, close_conn) != 0) {
        pthread_mutex_destroy(&a->add_lock);
        goto fail_early;
    }
    if (cache_new(CACHE_BYTES, &a->cache) < 0) {
        pthread_key_delete(a->conn_key);
        pthread_mutex_destroy(&a->add_lock);
        goto fail_early;
    }
    rc = lexicon_new(&a->lex);
    if (rc == 0)
        rc = store_open(db_path, schema_dir, &st, err, errlen);
    else
        snprintf(err, errlen, "out of memory");
    if (rc == 0)
        rc = seed_load(st, schema_dir, err, errlen);
    /* The inventory first: an avatar new to the store gets its neutral
     * posture synthesised as it is loaded. */
    if (rc == 0)
        rc = load_inventory(a, st, err, errlen);
    if (rc == 0) {
        rc = load_avatars(a, st);
        if (rc < 0)
            snprintf(err, errlen, "cannot load the avatars: %s", strerror(-rc));
    }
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
    for (int i = 0; i < a->navatars; i++)
        avatar_slot_free(&a->avatars[i]);
    pthread_mutex_destroy(&a->add_lock);
    /* The calling thread's connection; the workers' closed as they ended. */
    st = pthread_getspecific(a->conn_key);
    store_close(st);
    pthread_key_delete(a->conn_key);
    cache_free(a->cache);
    lexicon_free(a->lex);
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

/* model.glb is compressed unless ?compress=none asks for the plain floats
 * (for tools without a meshopt decoder). */
static void get_avatar(struct route_args *r)
{
    const struct api_avatar *aa = find_avatar(r->api, r->seg[1]);
    const char *compress = http_query(r->req, "compress");

    if (!aa) {
        http_reply_error(r->rep, 404, "unknown_avatar", "no avatar has this id", "id");
        return;
    }
    if (r->nseg == 2)
        reply_blob(r->rep, aa->json, JSON_TYPE);
    else if (!compress || strcmp(compress, "meshopt") == 0)
        reply_blob(r->rep, aa->glb_meshopt, "model/gltf-binary");
    else if (strcmp(compress, "none") == 0)
        reply_blob(r->rep, aa->glb, "model/gltf-binary");
    else
        http_reply_error(r->rep, 400, "invalid", "compress is meshopt (the default) or none",
                         "compress");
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
    if ((q && text_chars(q) > SEARCH_Q_CHARS) || text_fold(q ? q : "", folded, sizeof(folded)) < 0) {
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

/* The HamNoSys of a description (NULL: none) into buf, with its face. */
static int sign_hamnosys(const struct api *api, const json_t *d, char *buf, size_t len,
                         struct hnsmap_face *face)
{
    return d ? hnsmap_write(d, &api->inv, buf, len, face, NULL) : -ENOENT;
}

/* A sign as GET /api/v1/signs/{id} answers it: with its description in
 * HamNoSys too (null for hand-keyed signs). */
static json_t *sign_detail(const struct api *api, const struct store_sign *s)
{
    json_t *o = sign_summary(s), *d = s->description ? json_loads(s->description, 0, NULL) : NULL;
    char hns[HNSMAP_MAX];

    if (o) {
        json_object_set_new(o, "provenance", json_string(s->provenance));
        json_object_set_new(o, "provenance_uk", s->provenance_uk && s->provenance_uk[0]
                                                    ? json_string(s->provenance_uk)
                                                    : json_null());
        json_object_set_new(o, "description", d ? json_incref(d) : json_null());
        json_object_set_new(o, "hamnosys", sign_hamnosys(api, d, hns, sizeof(hns), NULL) == 0
                                               ? json_string(hns) : json_null());
        json_object_set_new(o, "hand_keyed", json_boolean(s->keys != NULL));
    }
    json_decref(d);
    return o;
}

/* A reply that may carry HamNoSys: jansson 2.14 leaves out the code points
 * U+E000..U+F8FF when it writes them as UTF-8, so these are written as
 * ASCII with \u escapes. */
static void reply_json_escaped(struct route_args *r, int status, json_t *j)
{
    char *text = j ? json_dumps(j, JSON_COMPACT | JSON_ENSURE_ASCII | JSON_REAL_PRECISION(7)) : NULL;

    json_decref(j);
    if (!text) {
        http_reply_error(r->rep, 503, "unavailable", "out of memory", NULL);
        return;
    }
    r->rep->status = status;
    r->rep->content_type = JSON_TYPE;
    r->rep->len = strlen(text);
    r->rep->body = text;
}

/* GET /api/v1/signs/{id}.sigml: the sign in SiGML, for SiGML players. */
static void get_sign_sigml(struct route_args *r, struct store_sign *s)
{
    json_t *d = s->description ? json_loads(s->description, 0, NULL) : NULL;
    struct hnsmap_face face;
    char hns[HNSMAP_MAX], *xml = NULL;
    int rc = sign_hamnosys(r->api, d, hns, sizeof(hns), &face);

    if (rc == 0)
        rc = sigml_append_sign(&xml, s->gloss, hns, &face);
    if (rc == 0)
        rc = sigml_wrap(&xml);
    if (rc == -ENOENT) {
        http_reply_error(r->rep, 404, "no_notation", "a hand-keyed sign has no notation", "id");
    } else if (rc < 0) {
        http_reply_error(r->rep, 500, "internal", "the sign could not be written in SiGML", NULL);
    } else {
        r->rep->status = 200;
        r->rep->content_type = "application/xml; charset=utf-8";
        r->rep->len = strlen(xml);
        r->rep->body = xml;
        xml = NULL;
    }
    free(xml);
    json_decref(d);
}

static void get_sign(struct route_args *r)
{
    struct store *st = conn(r->api);
    struct store_sign s;
    char id[32];
    size_t n = strlen(r->seg[1]);
    int sigml = n > 6 && n < sizeof(id) && strcmp(r->seg[1] + n - 6, ".sigml") == 0;

    if (sigml) { /* {id}.sigml */
        snprintf(id, sizeof(id), "%.*s", (int)(n - 6), r->seg[1]);
        r->seg[1] = id;
    }
    if (load_sign(r, st, &s) < 0)
        return;
    if (sigml)
        get_sign_sigml(r, &s);
    else
        reply_json_escaped(r, 200, sign_detail(r->api, &s));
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
    else if (rc == -EKEYEXPIRED)
        http_reply_error(r->rep, 401, "token_expired",
                         "this token has expired (zhestd token create NAME makes a new one)",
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

/* Answers 400 for a HamNoSys string or SiGML sign that cannot be read. */
static int bad_notation(struct route_args *r, const char *field, int sign, const char *gloss,
                        const struct hns_error *e)
{
    char msg[512], where[SIGML_GLOSS_MAX + 32] = "";

    if (sign >= 0)
        snprintf(where, sizeof(where), "sign %d%s%s%s: ", sign + 1, gloss[0] ? " (" : "", gloss,
                 gloss[0] ? ")" : "");
    snprintf(msg, sizeof(msg), "%ssymbol %d%s%s%s: %s", where, e->pos, e->name[0] ? " (" : "",
             e->name, e->name[0] ? ")" : "", e->message);
    return bad_input(r, field, msg);
}

/* A body that gives the sign as "hamnosys" (a string) or "sigml" (a
 * document of one hns_sign) instead of "description": sets its
 * "description" (and "gloss" from the SiGML when it has none) and *notes
 * (new reference) to what was approximated; *notes NULL for a native
 * description. Answers 400 and returns -EINVAL on bad input. */
static int notation_input(struct route_args *r, json_t *body, json_t **notes)
{
    const json_t *h = json_object_get(body, "hamnosys"), *x = json_object_get(body, "sigml");
    struct sigml_doc doc;
    struct hns_error e;
    json_t *d = NULL;
    char err[256];
    int rc;

    *notes = NULL;
    if (!h && !x)
        return 0;
    if (!!h + !!x + !!json_object_get(body, "description") > 1)
        return bad_input(r, h ? "hamnosys" : "sigml", "give one of description, hamnosys and sigml");
    if (!json_is_string(h ? h : x))
        return bad_input(r, h ? "hamnosys" : "sigml", h ? "a HamNoSys 4 string" : "a SiGML document");
    *notes = json_array();
    if (h) {
        rc = hnsmap_read_string(json_string_value(h), json_string_length(h), NULL, &r->api->inv, &d,
                                *notes, &e);
        if (rc == -EINVAL)
            bad_notation(r, "hamnosys", -1, "", &e);
    } else {
        rc = sigml_parse(json_string_value(x), json_string_length(x), &doc, err, sizeof(err));
        if (rc == -EINVAL)
            bad_input(r, "sigml", err);
        else if (rc == 0 && doc.nsigns != 1)
            rc = bad_input(r, "sigml", "one <hns_sign> here");
        else if (rc == 0 && (rc = sigml_sign_description(&doc.signs[0], &r->api->inv, &d, *notes, &e)) == -EINVAL)
            bad_notation(r, "sigml", 0, doc.signs[0].gloss, &e);
        if (rc == 0 && !json_object_get(body, "gloss") && doc.signs[0].gloss[0])
            json_object_set_new(body, "gloss", json_string(doc.signs[0].gloss));
        sigml_free(&doc);
    }
    if (rc == -ENOMEM)
        http_reply_error(r->rep, 503, "unavailable", "out of memory", NULL);
    if (rc == 0)
        json_object_set_new(body, "description", d);
    else {
        json_decref(*notes);
        *notes = NULL;
    }
    return rc;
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
                                        "provenance_uk", "verified", "hamnosys", "sigml"};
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

/* Synthesises the input on the first n avatars (before anything is
 * written; one added meanwhile makes its motion when first asked). */
static int synth_all(struct route_args *r, struct store *st, const struct sign_input *in,
                     struct motion *m, int n)
{
    struct desc_error err;
    char field[DESC_FIELD_MAX + 16];

    for (int i = 0; i < n; i++) {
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

/* A POST's Idempotency-Key (key NULL without one) and its body's SHA-256. */
struct idem {
    const char *key;
    uint8_t sha[AUTH_HASH_LEN];
};

/* For a POST with an Idempotency-Key: answers a retry with what the first
 * request made (201, its Location and the sign as it is now) and returns
 * 1; returns 0 to go on with idem filled in (key NULL without one), or a
 * negative value after answering an error. */
static int idem_replay(struct route_args *r, struct store *st, const char *body, size_t len,
                       struct idem *idem)
{
    uint8_t first[AUTH_HASH_LEN];
    struct store_sign s;
    int64_t id;
    int rc;

    idem->key = r->nseg == 1 ? http_header(r->req, "Idempotency-Key") : NULL;
    if (!idem->key)
        return 0;
    if (!auth_idem_key_valid(idem->key))
        return bad_input(r, "Idempotency-Key", "1 to 64 letters, digits or - _ . :");
    rc = auth_digest(body, len, idem->sha);
    if (rc == 0 && (rc = store_idem_get(st, idem->key, &id, first)) == -ENOENT)
        return 0;
    if (rc == 0 && memcmp(first, idem->sha, AUTH_HASH_LEN) != 0) {
        http_reply_error(r->rep, 422, "idempotency_conflict",
                         "this Idempotency-Key was used with another body", "Idempotency-Key");
        return -1;
    }
    if (rc == 0 && (rc = store_sign_get(st, id, &s)) == -ENOENT) {
        http_reply_error(r->rep, 409, "conflict",
                         "the sign made under this Idempotency-Key was deleted since", "Idempotency-Key");
        return -1;
    }
    if (rc < 0) {
        http_reply_error(r->rep, 503, "unavailable", "the dictionary cannot be read", NULL);
        return -1;
    }
    snprintf(r->rep->location, sizeof(r->rep->location), API_PREFIX "signs/%lld", (long long)id);
    reply_json_escaped(r, 201, sign_detail(r->api, &s));
    store_sign_clear(&s);
    return 1;
}

/* Inserts (id 0) or updates the sign and stores its motions on the first
 * n avatars, all in one transaction, with the Idempotency-Key of a new one.
 * *id and *revision get what was written. */
static int write_sign(struct store *st, const struct store_sign *sign, const struct motion *m, int n,
                      const struct api *api, const struct idem *idem, int64_t *id, int *revision)
{
    int rc = store_begin(st);

    if (rc == 0 && *id == 0) {
        rc = store_sign_insert(st, sign, id);
        *revision = 1;
        if (rc == 0 && idem->key)
            rc = store_idem_put(st, idem->key, idem->sha, *id);
    } else if (rc == 0) {
        rc = store_sign_update(st, *id, sign, revision);
    }
    for (int i = 0; rc == 0 && i < n; i++)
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
    struct idem idem;
    json_error_t jerr;
    json_t *body = NULL, *notes = NULL, *detail;
    size_t len;
    const char *text = http_body(r->req, &len);
    int64_t id = 0;
    int revision = 0, rc, navatars = atomic_load(&r->api->navatars);

    if (authorised(r, st) < 0 || http_defer(r->req, r->rep) ||
        idem_replay(r, st, text ? text : "", len, &idem) != 0)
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
    if (notation_input(r, body, &notes) < 0 || parse_sign_input(r, body, &in) < 0 ||
        synth_all(r, st, &in, m, navatars) < 0) {
        json_decref(notes);
        json_decref(body);
        return;
    }
    in.sign.description = json_dumps(json_object_get(body, "description"), JSON_COMPACT);
    rc = in.sign.description ? write_sign(st, &in.sign, m, navatars, r->api, &idem, &id, &revision) : -ENOMEM;
    if (rc == 0)
        atomic_fetch_add(&r->api->generation, 1);
    for (int i = 0; i < navatars; i++)
        motion_free(&m[i]);
    free(in.sign.description);
    json_decref(body);
    if (rc < 0 || store_sign_get(st, id, &saved) < 0) {
        json_decref(notes);
        http_reply_error(r->rep, rc == -EBUSY ? 503 : 500, "unavailable",
                         "the sign could not be saved; nothing was written", NULL);
        return;
    }
    if (r->nseg == 1)
        snprintf(r->rep->location, sizeof(r->rep->location), API_PREFIX "signs/%lld", (long long)id);
    detail = sign_detail(r->api, &saved);
    if (detail && notes)
        json_object_set_new(detail, "approximations", notes);
    else
        json_decref(notes);
    reply_json_escaped(r, r->nseg == 1 ? 201 : 200, detail);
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
    if (rc == 0)
        atomic_fetch_add(&r->api->generation, 1);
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
    reply_json_escaped(r, 201, sign_detail(r->api, &saved));
    store_sign_clear(&saved);
}

/* POST /api/v1/avatars[?name=NAME] with a VRM or glTF humanoid (GLB) as
 * the body: a new avatar (store/avatarin.h), served from now on. */
static void post_avatar(struct route_args *r)
{
    struct store *st = conn(r->api);
    const char *name = http_query(r->req, "name");
    struct gltf_fault fault;
    struct avatar av;
    const char *body;
    size_t len = 0;
    char model[128];
    int rc;

    if (authorised(r, st) < 0 || http_defer(r->req, r->rep))
        return;
    body = http_body(r->req, &len);
    pthread_mutex_lock(&r->api->add_lock);
    rc = avatarin_import(st, (const uint8_t *)(body ? body : ""), len, name ? name : "avatar", &av, &fault);
    if (rc == 0) {
        snprintf(model, sizeof(model), API_PREFIX "avatars/%s/model.glb", av.id);
        snprintf(r->rep->location, sizeof(r->rep->location), API_PREFIX "avatars/%s", av.id);
        json_t *j = json_pack("{s:s, s:s, s:i, s:s}", "id", av.id, "name", av.name, "bones", av.skel.n,
                              "model", model);

        rc = add_avatar(r->api, st, &av);
        if (rc == 0)
            reply_json_escaped(r, 201, j);
        else
            json_decref(j);
    }
    pthread_mutex_unlock(&r->api->add_lock);
    if (rc == -EINVAL)
        bad_input(r, fault.field, fault.message);
    else if (rc == -EFBIG)
        http_reply_error(r->rep, 413, "body_too_large", fault.message, fault.field);
    else if (rc == -ENOSPC)
        http_reply_error(r->rep, 409, "conflict", fault.message, fault.field);
    else if (rc < 0)
        http_reply_error(r->rep, rc == -EBUSY ? 503 : 500, "unavailable",
                         "the avatar could not be stored or served", NULL);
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
        atomic_fetch_add(&r->api->generation, 1);
        r->rep->status = 204;
    }
    store_sign_clear(&s);
}

/* Starts the cache key of an answer with what every answer depends on:
 * the route, the avatar and its revision, and the dictionary's generation
 * (read before the dictionary is, so an answer is never kept under a
 * generation older than what it was built from). */
static void key_begin(struct cache_keyer *k, struct api *a, const char *route,
                      const struct api_avatar *aa)
{
    cache_key_begin(k);
    cache_key_str(k, route);
    cache_key_str(k, aa->avatar.id);
    cache_key_int(k, aa->avatar.revision);
    cache_key_int(k, atomic_load(&a->generation));
}

/* The key of the answer whose content address is name. */
static int answer_key(const char *name, struct cache_key *out)
{
    struct cache_keyer k;

    cache_key_begin(&k);
    cache_key_str(&k, "answer");
    cache_key_str(&k, name);
    return cache_key_end(&k, out);
}

/* Answers with blob b (the caller's reference, which the reply takes),
 * naming its immutable content-addressed URL. */
static void reply_answer(struct route_args *r, struct blob *b)
{
    r->rep->status = 200;
    r->rep->content_type = blob_type(b);
    r->rep->blob = b;
    snprintf(r->rep->content_location, sizeof(r->rep->content_location), ANSWERS "%s",
             blob_name(b));
}

/* Whether the client asked for the binary Motion form (motionbin.h). */
static int wants_binary(struct route_args *r)
{
    r->rep->negotiated = 1;
    return http_accepts(r->req, MOTIONBIN_TYPE);
}

/* Answers with blob b (the caller's reference, which the reply takes),
 * kept in the cache under key (NULL: not kept) and under its content
 * address, so the next identical request is served without building it
 * again. */
static void keep_answer(struct route_args *r, const struct cache_key *key, struct blob *b)
{
    struct cache_key named;

    if (key && cache_put(r->api->cache, key, b) == 0 && answer_key(blob_name(b), &named) == 0)
        cache_put(r->api->cache, &named, b);
    reply_answer(r, b);
}

/* Answers with motion m (segments and words borrowed) as Motion JSON or,
 * when binary, motionbin, kept as keep_answer says. */
static void reply_motion(struct route_args *r, const struct cache_key *key, const struct motion *m,
                         const struct api_avatar *aa, const json_t *segments, const json_t *words,
                         int binary)
{
    void *data = NULL;
    size_t len = 0;
    struct blob *b = NULL;
    int rc = binary ? motionbin_write(m, &aa->avatar.skel, aa->avatar.id, segments, words,
                                      (unsigned char **)&data, &len)
                    : motionjson_write(m, &aa->avatar.skel, aa->avatar.id, segments, words,
                                       (char **)&data, &len);

    if (rc == 0)
        rc = blob_new(binary ? MOTIONBIN_TYPE : JSON_TYPE, data, len, BLOB_GZIP_QUICK, &b);
    if (rc < 0) {
        http_reply_error(r->rep, 500, "internal", "cannot build the answer", NULL);
        return;
    }
    keep_answer(r, key, b);
}

/* GET /api/v1/answers/{name}: an answer by its content address, for as
 * long as the cache keeps it. */
static void get_answer(struct route_args *r)
{
    struct cache_key key;
    struct blob *b = answer_key(r->seg[1], &key) == 0 ? cache_get(r->api->cache, &key) : NULL;

    if (!b) {
        http_reply_error(r->rep, 404, "unknown_answer",
                         "no answer has this address now; ask its request again", "name");
        return;
    }
    reply_answer(r, b);
    r->rep->cache_control = CACHE_IMMUTABLE;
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

/* A sign's motion frozen into one blob: a struct motion whose frames,
 * morphs, morph names and key frames (not the key states) lie in the blob
 * after it, so that sentences borrow it while they hold a reference, with
 * no copy; beside it its fastest step on the avatar's skeleton s
 * (sequence_fastest), which every sentence with it would measure again. */
struct frozen {
    struct motion m; /* first: the blob's bytes are the motion's */
    float fastest;
};

static int motion_freeze(const struct motion *m, const struct skel *s, struct blob **out)
{
    size_t head = (sizeof(struct frozen) + 15) & ~(size_t)15;
    size_t fb = sizeof(float) * (size_t)m->nframes * (size_t)m->nbones * 3;
    size_t mb = sizeof(float) * (size_t)m->nframes * (size_t)m->nmorphs;
    size_t kb = sizeof(int) * (size_t)m->nkeys;
    size_t nb = sizeof(*m->morph_names) * (size_t)m->nmorphs;
    unsigned char *p = malloc(head + fb + mb + kb + nb);
    struct frozen *f = (struct frozen *)p;
    struct motion *v = &f->m;

    if (!p)
        return -ENOMEM;
    *v = (struct motion){.fps = m->fps, .nbones = m->nbones, .nframes = m->nframes,
                         .nmorphs = m->nmorphs, .nkeys = m->nkeys};
    v->frames = (float *)(p + head);
    v->morphs = (float *)(p + head + fb);
    v->key_frames = (int *)(p + head + fb + mb);
    v->morph_names = (void *)(p + head + fb + mb + kb);
    memcpy(v->frames, m->frames, fb);
    if (mb)
        memcpy(v->morphs, m->morphs, mb);
    if (kb)
        memcpy(v->key_frames, m->key_frames, kb);
    if (nb)
        memcpy(v->morph_names, m->morph_names, nb);
    f->fastest = m->nbones == s->n ? sequence_fastest(s, m) : 0.0f;
    return blob_new("application/octet-stream", p, head + fb + mb + kb + nb, 0, out);
}

/* The motion in a blob from motion_freeze, valid while the blob is. */
static const struct motion *motion_thawed(const struct blob *b)
{
    size_t len;

    return &((const struct frozen *)blob_bytes(b, 0, &len))->m;
}

/* The fastest step kept with the motion of a blob from motion_freeze. */
static float motion_fastest(const struct blob *b)
{
    size_t len;

    return ((const struct frozen *)blob_bytes(b, 0, &len))->fastest;
}

/* The motion of sign s (its names are enough: lexicon_sign) on avatar aa,
 * kept in memory after its first read (or synthesis, from the sign read
 * whole): *out is a new reference (the caller's) to a blob of
 * motion_freeze. Returns 0 or a negative errno (-ENOENT: none yet). */
static int kept_motion(struct api *api, struct store *st, const struct store_sign *s,
                       const struct api_avatar *aa, struct blob **out)
{
    struct cache_keyer k;
    struct cache_key key;
    struct motion m;
    int keyed, rc;

    cache_key_begin(&k);
    cache_key_str(&k, "motion");
    cache_key_int(&k, s->id);
    cache_key_int(&k, s->revision);
    keyed = cache_key_end(&k, &key) == 0;
    if (keyed && (*out = cache_get(aa->kept, &key)))
        return 0;
    rc = store_motion_get(st, s->id, aa->avatar.id, &m);
    if (rc == -ENOENT) {
        struct store_sign whole;

        rc = store_sign_get(st, s->id, &whole);
        if (rc == 0)
            rc = make_motion(api, st, &whole, aa, &m);
        store_sign_clear(&whole); /* empty when not read */
    }
    if (rc < 0)
        return rc;
    rc = motion_freeze(&m, &aa->avatar.skel, out);
    motion_free(&m);
    if (rc == 0 && keyed)
        cache_put(aa->kept, &key, *out);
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
 * under key (NULL: not kept) and under its content address. */
static void reply_export(struct route_args *r, const struct cache_key *key,
                         const struct api_avatar *aa, const struct motion *m,
                         enum motion_format fmt, const char *name)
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
    if (rc == 0)
        rc = blob_new(type, data, len, BLOB_GZIP_QUICK, &b);
    if (rc < 0) {
        http_reply_error(r->rep, 500, "internal", "cannot build the answer", NULL);
        return;
    }
    keep_answer(r, key, b);
}

/* Answers with the motion of one sign on one avatar in format fmt (Motion
 * JSON as motionbin when binary), kept under key. */
static void motion_answer(struct route_args *r, struct store *st, const struct store_sign *s,
                          const struct api_avatar *aa, const struct cache_key *key,
                          enum motion_format fmt, int binary)
{
    struct motion m;
    json_t *seg;
    int rc = store_motion_get(st, s->id, aa->avatar.id, &m);

    if (rc == -ENOENT)
        rc = make_motion(r->api, st, s, aa, &m);
    if (rc == -ENOENT) {
        http_reply_error(r->rep, 404, "no_motion", "this sign has no motion for this avatar yet",
                         "avatar");
        return;
    }
    if (rc < 0) {
        http_reply_error(r->rep, 503, "unavailable", "the motion cannot be read", NULL);
        return;
    }
    if (fmt != FORMAT_JSON) {
        reply_export(r, key, aa, &m, fmt, s->gloss);
        motion_free(&m);
        return;
    }
    seg = json_pack("[o]", motion_segment(&m, strcmp(s->kind, "posture") == 0 ? "posture" : "sign",
                                          s->id, s->gloss, 0));
    if (seg)
        reply_motion(r, key, &m, aa, seg, NULL, binary);
    else
        http_reply_error(r->rep, 500, "internal", "cannot build the answer", NULL);
    json_decref(seg);
    motion_free(&m);
}

/* GET /api/v1/signs/{id}/motion (JSON or motionbin), .../motion.bvh,
 * .../animation.glb, .../animation.vrma */
static void get_motion(struct route_args *r)
{
    const char *av_id = http_query(r->req, "avatar");
    const struct api_avatar *aa = find_avatar(r->api, av_id ? av_id : "default");
    enum motion_format fmt = route_format(r);
    struct store *st;
    struct store_sign s;
    struct cache_keyer k;
    struct cache_key key;
    struct blob *b;
    int keyed, binary = fmt == FORMAT_JSON && wants_binary(r);

    if (!aa) {
        http_reply_error(r->rep, 400, "unknown_avatar", "no avatar has this id", "avatar");
        return;
    }
    /* The cache first: a cached motion costs no database read. */
    key_begin(&k, r->api, "motion", aa);
    cache_key_str(&k, r->seg[1]);
    cache_key_int(&k, fmt);
    cache_key_int(&k, binary);
    keyed = cache_key_end(&k, &key) == 0;
    if (keyed && (b = cache_get(r->api->cache, &key))) {
        reply_answer(r, b);
        return;
    }
    st = conn(r->api);
    if (load_sign(r, st, &s) < 0)
        return;
    if (!http_defer(r->req, r->rep)) /* reading or making the motion: on the pool */
        motion_answer(r, st, &s, aa, keyed ? &key : NULL, fmt, binary);
    store_sign_clear(&s);
}

/* The first key of object body that is not one of the n known, or NULL. */
static const char *unknown_field(json_t *body, const char *const *known, size_t n)
{
    const char *key;
    json_t *v;

    json_object_foreach(body, key, v) {
        size_t k = 0;

        while (k < n && strcmp(known[k], key) != 0)
            k++;
        if (k == n)
            return key;
    }
    return NULL;
}

/* POST /api/v1/synthesize {"description": {...}, "avatar", "hand"}: the
 * motion of a description that is not stored, for editors to preview as
 * they write; the same validation as authoring. Writes nothing. */
static void post_synthesize(struct route_args *r)
{
    static const char *const synth_fields[] = {"description", "hamnosys", "sigml", "avatar", "hand"};
    const char *key;
    size_t len;
    const char *text = http_body(r->req, &len);
    json_error_t jerr;
    json_t *body = json_loadb(text ? text : "", len, JSON_REJECT_DUPLICATES, &jerr), *o = NULL, *seg;
    json_t *notes = NULL;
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
    if ((key = unknown_field(body, synth_fields, sizeof(synth_fields) / sizeof(synth_fields[0]))) ||
        http_defer(r->req, r->rep)) {
        if (key)
            bad_input(r, key, "unknown field");
        json_decref(body);
        return;
    }
    aa = find_avatar(r->api, av ? (json_string_value(av) ? json_string_value(av) : "") : "default");
    if (notation_input(r, body, &notes) < 0)
        rc = -EINVAL;
    else if (!aa)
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
        if (o && notes) { /* read from HamNoSys or SiGML: what it became */
            json_object_set(o, "description", json_object_get(body, "description"));
            json_object_set(o, "approximations", notes);
        }
        http_reply_json(r->rep, 200, o);
    }
    json_decref(notes);
    json_decref(body);
}

/* --- sequences --- */

#define SEQ_MAX_SIGNS 100
#define SEQ_MAX_TEXT 2000
#define SEQ_MAX_FRAMES 6000 /* of an answer: 200 s at 30 fps, about 5 to 7 MB of JSON */

/* A sentence being answered: its signs (resolved by sentence.h), their
 * parts and motions. */
struct seq_req {
    struct api *api;
    struct store *st;
    const struct api_avatar *aa;
    enum motion_format fmt;
    struct seq_opts opts;
    int binary;
    struct sentence sen;
    struct seq_part parts[SEQUENCE_MAX_PARTS];
    struct blob *motions[SEQUENCE_MAX_PARTS]; /* kept motions (motion_thawed) */
    int motion_of[SEQUENCE_MAX_PARTS]; /* index into motions of each part */
    int nmotions;
};

static void seq_free(struct seq_req *q)
{
    sentence_clear(&q->sen);
    for (int i = 0; i < q->nmotions; i++)
        blob_unref(q->motions[i]);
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
 * The motions are found later (see seq_motions). */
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
    }
}

/* The motion of sign i, which the request wrote itself (SiGML; id < 0):
 * made now, kept only within the answer. Answers 400 naming the sign when
 * it cannot be made. */
static int made_motion(struct route_args *r, struct seq_req *q, int i, struct blob **out)
{
    const struct store_sign *s = &q->sen.signs[i];
    float neutral[SKEL_MAX_BONES * 3];
    struct desc_error err;
    struct motion m;
    char msg[DESC_MESSAGE_MAX + DESC_FIELD_MAX + STORE_GLOSS_MAX + 32];
    int rc = sign_neutral(q->st, &q->aa->avatar, neutral);

    if (rc == 0)
        rc = sign_motion(s, &q->api->inv, &q->aa->collide, neutral, NULL, &m, &err);
    if (rc == -EINVAL || rc == -ERANGE) {
        snprintf(msg, sizeof(msg), "sign %d%s%s%s: %s: %s", i + 1, s->gloss[0] ? " (" : "", s->gloss,
                 s->gloss[0] ? ")" : "", err.field, err.message);
        bad_input(r, "sigml", msg);
        return rc;
    }
    if (rc == 0) {
        rc = motion_freeze(&m, &q->aa->avatar.skel, out);
        motion_free(&m);
    }
    return rc < 0 ? -EIO : 0; /* not the request's fault: 503 */
}

/* Finds (or reads, or makes) the motion of every distinct sign of the
 * sentence. */
static int seq_motions(struct route_args *r, struct seq_req *q)
{
    for (int i = 0, next = 0; i < q->sen.nsigns; i++) {
        int rc;

        if (q->motion_of[i] < next)
            continue; /* a sign met before */
        next++;
        rc = q->sen.signs[i].id < 0
                 ? made_motion(r, q, i, &q->motions[q->motion_of[i]])
                 : kept_motion(q->api, q->st, &q->sen.signs[i], q->aa, &q->motions[q->motion_of[i]]);
        if (rc < 0 && q->sen.signs[i].id < 0 && rc != -EIO)
            return rc; /* made_motion answered */
        if (rc < 0) {
            http_reply_error(r->rep, 503, "no_motion", "a sign of the sentence has no motion now",
                             NULL);
            return rc;
        }
    }
    return 0;
}

/* What a sentence request asks besides its signs, checked before the
 * dictionary is read. */
struct seq_ask {
    const struct api_avatar *aa;
    struct seq_opts opts;
    enum motion_format fmt;
    int binary; /* the answer as motionbin */
};

/* The options shared by GET (query string) and POST (body): fps, speed,
 * hand, transition, avatar, each as text or NULL, checked into q. */
static int seq_options(struct route_args *r, struct seq_ask *q, const char *fps, const char *speed,
                       const char *hand, const char *mode, const char *avatar)
{
    long long f = MOTION_FPS;
    double sp = 1.0;

    q->aa = find_avatar(r->api, avatar ? avatar : "default");
    if (!q->aa)
        return bad_input(r, "avatar", "no avatar has this id");
    if (fps && parse_int(fps, 10, 60, &f) < 0)
        return bad_input(r, "fps", "frames per second, 10 to 60");
    if ((speed && param_decimal(speed, &sp) < 0) || !(sp >= 0.25 && sp <= 4.0))
        return bad_input(r, "speed", "a speed from 0.25 to 4");
    if (hand && strcmp(hand, "right") != 0 && strcmp(hand, "left") != 0)
        return bad_input(r, "hand", "the dominant hand: right or left");
    if (mode && strcmp(mode, "linear") != 0 && strcmp(mode, "smooth") != 0)
        return bad_input(r, "transition", "linear (formula 4) or smooth (minimum jerk)");
    q->opts = (struct seq_opts){.memo = &q->aa->memo, .mode = mode && mode[0] == 's' ? TRANSITION_SMOOTH : TRANSITION_LINEAR,
                                .koef = r->api->koef, .fps = (int)f, .speed = (float)sp,
                                .left_handed = hand && hand[0] == 'l'};
    q->fmt = route_format(r);
    q->binary = q->fmt == FORMAT_JSON && wants_binary(r);
    return 0;
}

/* Gives each part its motion, and refuses (413) a sentence that would have
 * more than SEQ_MAX_FRAMES frames at its fps and speed, before it is built. */
static int seq_within_budget(struct route_args *r, struct seq_req *q)
{
    char msg[160];
    double n;

    for (int i = 0; i < q->sen.nsigns; i++) {
        q->parts[i].m = motion_thawed(q->motions[q->motion_of[i]]);
        q->parts[i].fastest = motion_fastest(q->motions[q->motion_of[i]]);
    }
    n = sequence_frames_min(q->parts, q->sen.nsigns, &q->opts);
    if (n <= SEQ_MAX_FRAMES)
        return 0;
    snprintf(msg, sizeof(msg), "the sentence would have at least %.0f frames at this fps and speed; "
             "at most %d (fewer signs, a lower fps or a higher speed)", n, SEQ_MAX_FRAMES);
    http_reply_error(r->rep, 413, "too_large", msg, "signs");
    return -E2BIG;
}

/* The cache key of a sentence: its checked options (so that "speed=1" and
 * no speed are one answer) and what it is made of, `kind` ("list" for
 * GET's signs, "array" for POST's, "text") and `value` as sent, whole. */
static int seq_key(struct route_args *r, const struct seq_ask *q, const char *kind,
                   const char *value, struct cache_key *out)
{
    struct cache_keyer k;

    key_begin(&k, r->api, "sequence", q->aa);
    cache_key_int(&k, q->opts.mode);
    cache_key_int(&k, q->opts.fps);
    cache_key_bytes(&k, &q->opts.speed, sizeof(q->opts.speed));
    cache_key_bytes(&k, &q->opts.koef, sizeof(q->opts.koef));
    cache_key_int(&k, q->opts.left_handed);
    cache_key_int(&k, q->fmt);
    cache_key_int(&k, q->binary);
    cache_key_str(&k, kind);
    cache_key_str(&k, value);
    return cache_key_end(&k, out);
}

/* Answers from the cache when it holds the sentence's answer. */
static int seq_cached(struct route_args *r, const struct cache_key *key)
{
    struct blob *b = cache_get(r->api->cache, key);

    if (b)
        reply_answer(r, b);
    return b != NULL;
}

/* Builds the answer for a resolved sentence and keeps it under key (NULL:
 * not kept). */
static void seq_answer(struct route_args *r, struct seq_req *q, const struct cache_key *key)
{
    struct store_sign posture;
    struct motion out;
    struct blob *pm = NULL;
    struct seq_part pp;
    json_t *segments = NULL;
    int rc;

    seq_parts(q);
    if (seq_motions(r, q) < 0 || seq_within_budget(r, q) < 0)
        return;
    rc = lexicon_posture(r->api->lex, q->st, q->sen.gen, &posture);
    if (rc < 0) {
        http_reply_error(r->rep, 503, "unavailable", "the neutral posture cannot be read", NULL);
        return;
    }
    rc = kept_motion(r->api, q->st, &posture, q->aa, &pm);
    pp = (struct seq_part){.sign = posture.id, .gloss = posture.gloss, .kind = "posture", .word = -1};
    if (rc == 0) {
        pp.m = motion_thawed(pm);
        rc = sequence_build(&q->aa->collide, &q->aa->avatar.skel, &pp, q->parts, q->sen.nsigns, &q->opts,
                            &out, &segments);
    }
    if (rc == 0 && q->fmt != FORMAT_JSON)
        reply_export(r, key, q->aa, &out, q->fmt, "sequence");
    else if (rc == 0)
        reply_motion(r, key, &out, q->aa, segments, q->sen.words, q->binary);
    if (rc == 0) {
        motion_free(&out);
        json_decref(segments);
    }
    blob_unref(pm);
    if (rc < 0)
        http_reply_error(r->rep, 500, "internal", "the sentence could not be built", NULL);
}

/* A sentence to resolve with what ask says (large: made only on a miss). */
static struct seq_req *seq_new(struct route_args *r, const struct seq_ask *ask)
{
    struct seq_req *q = calloc(1, sizeof(*q));

    if (!q) {
        http_reply_error(r->rep, 503, "unavailable", "out of memory", NULL);
        return NULL;
    }
    q->api = r->api;
    q->aa = ask->aa;
    q->opts = ask->opts;
    q->fmt = ask->fmt;
    q->binary = ask->binary;
    q->st = conn(r->api);
    if (!q->st) {
        free(q);
        http_reply_error(r->rep, 503, "unavailable", "the dictionary cannot be read", NULL);
        return NULL;
    }
    sentence_init(&q->sen, q->st, r->api->morph, r->api->lex, atomic_load(&r->api->generation));
    return q;
}

/* GET /api/v1/sequence?signs=12,ДЯКУЮ,34 (or text=...) &fps=&speed=&hand=
 * &transition=&avatar=: cacheable, and open to pages on any origin. */
static void get_sequence(struct route_args *r)
{
    const char *list = http_query(r->req, "signs"), *text = http_query(r->req, "text");
    struct seq_req *q;
    struct seq_ask ask;
    struct cache_key key;
    char buf[4096], *save = NULL;
    size_t i = 0;
    int rc, keyed;

    rc = seq_options(r, &ask, http_query(r->req, "fps"), http_query(r->req, "speed"),
                     http_query(r->req, "hand"), http_query(r->req, "transition"),
                     http_query(r->req, "avatar"));
    if (rc == 0 && !list == !text)
        rc = bad_input(r, "signs", "give either signs (ids, words or glosses, comma-separated) or text");
    else if (rc == 0 && text && strlen(text) > SEQ_MAX_TEXT) {
        http_reply_error(r->rep, 413, "too_large", "the text is longer than 2000 bytes", "text");
        rc = -E2BIG;
    } else if (rc == 0 && list && param_list_has_empty(list)) {
        rc = bad_input(r, "signs", "a comma-separated list of sign ids, words or glosses, none empty");
    } else if (rc == 0 && list && strlen(list) >= sizeof(buf)) {
        http_reply_error(r->rep, 413, "too_large", "the list of signs is too long", "signs");
        rc = -E2BIG;
    }
    if (rc < 0)
        return;
    keyed = seq_key(r, &ask, list ? "list" : "text", list ? list : text, &key) == 0;
    /* Not kept: all the rest is done once, on a worker. */
    if ((keyed && seq_cached(r, &key)) || http_defer(r->req, r->rep) || !(q = seq_new(r, &ask)))
        return;
    if (text)
        rc = seq_refused(r, q, sentence_text(&q->sen, text));
    else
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
        seq_answer(r, q, keyed ? &key : NULL);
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
    static const char *const known[] = {"signs", "text", "sigml", "fps", "speed", "hand", "transition",
                                        "avatar"};
    struct seq_req *q = NULL;
    struct seq_ask ask;
    struct cache_key key;
    size_t len, i;
    const char *text = http_body(r->req, &len), *name;
    json_error_t jerr;
    json_t *body = json_loadb(text ? text : "", len, JSON_REJECT_DUPLICATES, &jerr), *signs, *sigml, *v;
    struct sigml_doc doc = {0};
    char fps[16] = "", speed[32] = "", *array = NULL, err[256];
    int rc = 0, keyed;

    if (!json_is_object(body)) {
        json_decref(body);
        http_reply_error(r->rep, 400, "invalid_json", "the body must be a JSON object", NULL);
        return;
    }
    json_object_foreach(body, name, v) {
        size_t k = 0;

        while (k < sizeof(known) / sizeof(known[0]) && strcmp(known[k], name) != 0)
            k++;
        if (rc == 0 && k == sizeof(known) / sizeof(known[0]))
            rc = bad_input(r, name, "unknown field");
    }
    if ((v = json_object_get(body, "fps")) && json_is_integer(v))
        snprintf(fps, sizeof(fps), "%lld", (long long)json_integer_value(v));
    else if (v)
        snprintf(fps, sizeof(fps), "x");
    if ((v = json_object_get(body, "speed")) && json_is_number(v))
        snprintf(speed, sizeof(speed), "%.17g", json_number_value(v));
    else if (v)
        snprintf(speed, sizeof(speed), "x");
    if (rc == 0)
        rc = seq_options(r, &ask, fps[0] ? fps : NULL, speed[0] ? speed : NULL,
                         opt_string(body, "hand"), opt_string(body, "transition"),
                         opt_string(body, "avatar"));
    signs = json_object_get(body, "signs");
    sigml = json_object_get(body, "sigml");
    text = json_string_value(json_object_get(body, sigml ? "sigml" : "text"));
    if (rc == 0 && !!signs + !!json_object_get(body, "text") + !!sigml != 1)
        rc = bad_input(r, "signs", "give one of signs, text and sigml");
    else if (rc == 0 && sigml && !text)
        rc = bad_input(r, "sigml", "a SiGML document of <hns_sign>s, as a string");
    else if (rc == 0 && signs && (!json_is_array(signs) || json_array_size(signs) == 0))
        rc = bad_input(r, "signs", "a non-empty array of sign ids, words or glosses");
    else if (rc == 0 && signs && json_array_size(signs) > SEQ_MAX_SIGNS) {
        http_reply_error(r->rep, 413, "too_large", "at most 100 signs in a sequence", "signs");
        rc = -E2BIG;
    } else if (rc == 0 && !signs && !text) {
        rc = bad_input(r, "text", "a string of Ukrainian text");
    } else if (rc == 0 && !signs && !sigml && strlen(text) > SEQ_MAX_TEXT) {
        http_reply_error(r->rep, 413, "too_large", "the text is longer than 2000 bytes", "text");
        rc = -E2BIG;
    }
    /* The array compact and the SiGML as read, so that spacing in the body
     * (and in the XML: attribute order, comments) does not matter. */
    if (rc == 0 && signs && !(array = json_dumps(signs, JSON_COMPACT)))
        rc = -ENOMEM;
    if (rc == 0 && sigml && (rc = sigml_parse(text, json_string_length(sigml), &doc, err, sizeof(err))) == -EINVAL)
        bad_input(r, "sigml", err);
    else if (rc == 0 && sigml)
        rc = sigml_canonical(&doc, &array);
    if (rc == -ENOMEM)
        http_reply_error(r->rep, 503, "unavailable", "out of memory", NULL);
    keyed = rc == 0 && seq_key(r, &ask, signs ? "array" : sigml ? "sigml" : "text",
                               signs || sigml ? array : text, &key) == 0;
    free(array);
    if (rc < 0 || (keyed && seq_cached(r, &key)) || http_defer(r->req, r->rep) ||
        !(q = seq_new(r, &ask))) {
        sigml_free(&doc);
        json_decref(body);
        return;
    }
    json_array_foreach(signs, i, v) {
        if (rc < 0)
            break;
        rc = seq_refused(r, q, sentence_sign(&q->sen, v, i));
    }
    if (rc == 0 && sigml)
        rc = seq_refused(r, q, sentence_sigml(&q->sen, &doc, &r->api->inv));
    else if (rc == 0 && !signs)
        rc = seq_refused(r, q, sentence_text(&q->sen, text));
    if (rc == 0)
        seq_answer(r, q, keyed ? &key : NULL);
    seq_free(q);
    free(q);
    sigml_free(&doc);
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
    {"POST", 1, {"avatars"}, post_avatar},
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
    {"GET", 2, {"answers", "*"}, get_answer},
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
