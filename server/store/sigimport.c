#include "store/sigimport.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/collide.h"
#include "notation/inv.h"
#include "notation/text.h"
#include "store/sign.h"

#define PROVENANCE_MAX 2000 /* bytes, as the API takes it */

/* What the import works with, made once for the whole document. */
struct job {
    struct store *st;
    const struct avatar *a;
    struct inventory inv;
    struct collide_body *body; /* large: on the heap */
    float neutral[SKEL_MAX_BONES * 3];
    const char *source, *note;
    char *err;
    size_t errlen;
};

/* The approximations as "symbol (became), ..." after the file and sign. */
static char *provenance(const struct job *j, int i, int n, const json_t *notes)
{
    char *p = malloc(PROVENANCE_MAX + 1);
    const json_t *v;
    size_t k, at;

    if (!p)
        return NULL;
    at = (size_t)snprintf(p, PROVENANCE_MAX + 1, "imported from SiGML: %s, sign %d of %d (HamNoSys 4)%s",
                          j->source, i + 1, n, json_array_size(notes) ? "; approximated: " : "");
    json_array_foreach(notes, k, v) {
        if (at >= PROVENANCE_MAX)
            break;
        at += (size_t)snprintf(p + at, PROVENANCE_MAX + 1 - at, "%s%s (%s)", k ? ", " : "",
                               json_string_value(json_object_get(v, "symbol")),
                               json_string_value(json_object_get(v, "became")));
    }
    if (j->note && at < PROVENANCE_MAX)
        snprintf(p + at, PROVENANCE_MAX + 1 - at, ". %s", j->note);
    return p;
}

static int refuse(struct job *j, int i, const struct sigml_sign *g, const char *what)
{
    snprintf(j->err, j->errlen, "sign %d%s%s%s: %s", i + 1, g->gloss[0] ? " (" : "", g->gloss,
             g->gloss[0] ? ")" : "", what);
    return -EINVAL;
}

/* Sign i of the document as an entry in *e (its strings malloc'd: the
 * caller clears it), checked by synthesis. */
static int entry(struct job *j, const struct sigml_doc *doc, int i, struct store_sign *e, int *napprox)
{
    const struct sigml_sign *g = &doc->signs[i];
    json_t *notes = json_array(), *d = NULL;
    struct hns_error herr;
    struct desc_error derr;
    struct motion m;
    char folded[4 * SIGML_GLOSS_MAX], what[DESC_FIELD_MAX + DESC_MESSAGE_MAX + 64];
    int rc = notes ? 0 : -ENOMEM;

    memset(e, 0, sizeof(*e));
    if (rc == 0 && (!g->gloss[0] || text_fold(g->gloss, folded, sizeof(folded)) < 0 || !folded[0]))
        rc = refuse(j, i, g, "no gloss (the gloss attribute names the entry and is its word)");
    if (rc == 0 && store_word_sign(j->st, folded, 0, &e->id) == 0) {
        snprintf(what, sizeof(what), "the dictionary has a sign for \"%.128s\" already (id %lld)", folded,
                 (long long)e->id);
        rc = refuse(j, i, g, what);
    }
    if (rc == 0 && (rc = sigml_sign_description(g, &j->inv, &d, notes, &herr)) == -EINVAL) {
        snprintf(what, sizeof(what), "symbol %d%s%s%s: %s", herr.pos, herr.name[0] ? " (" : "", herr.name,
                 herr.name[0] ? ")" : "", herr.message);
        rc = refuse(j, i, g, what);
    }
    if (rc == 0) {
        e->id = 0;
        snprintf(e->gloss, sizeof(e->gloss), "%s", g->gloss);
        snprintf(e->kind, sizeof(e->kind), "sign");
        e->words[0] = strdup(folded);
        e->nwords = e->words[0] ? 1 : 0;
        e->description = json_dumps(d, JSON_COMPACT | JSON_REAL_PRECISION(7));
        e->provenance = provenance(j, i, doc->nsigns, notes);
        rc = e->nwords && e->description && e->provenance ? 0 : -ENOMEM;
    }
    if (rc == 0) {
        rc = sign_motion(e, &j->inv, j->body, j->neutral, NULL, &m, &derr);
        if (rc == 0)
            motion_free(&m);
        if (rc == -EINVAL || rc == -ERANGE) {
            snprintf(what, sizeof(what), "%s: %s", derr.field, derr.message);
            rc = refuse(j, i, g, what);
        }
    }
    *napprox = (int)json_array_size(notes);
    json_decref(d);
    json_decref(notes);
    return rc;
}

static int insert_all(struct job *j, struct store_sign *e, struct sigimport_result *res)
{
    int rc = store_begin(j->st);

    for (int i = 0; rc == 0 && i < res->nsigns; i++)
        rc = store_sign_insert(j->st, &e[i], &res->signs[i].id);
    if (rc == 0)
        rc = store_commit(j->st);
    if (rc < 0)
        store_rollback(j->st);
    return rc;
}

int sigimport_file(struct store *st, const struct avatar *a, const char *text, size_t len,
                   const char *source, const char *note, struct sigimport_result *res, char *err,
                   size_t errlen)
{
    struct job j = {.st = st, .a = a, .source = source, .note = note, .err = err, .errlen = errlen};
    struct sigml_doc doc = {0};
    struct store_sign *e = NULL;
    json_t *idoc = NULL;
    int rc, have_inv = 0;

    memset(res, 0, sizeof(*res));
    err[0] = '\0';
    rc = sigml_parse(text, len, &doc, err, errlen);
    if (rc == 0 && (rc = store_inventory_get(st, &idoc)) == 0 && (rc = inv_load(idoc, &j.inv, err, errlen)) == 0)
        have_inv = 1;
    if (rc == 0 && !(j.body = malloc(sizeof(*j.body))))
        rc = -ENOMEM;
    if (rc == 0)
        rc = collide_init(a, j.body);
    if (rc == 0 && (rc = sign_neutral(st, a, j.neutral)) < 0)
        snprintf(err, errlen, "no neutral posture on avatar %s (start zhestd once to make it)", a->id);
    if (rc == 0 && !(e = calloc((size_t)doc.nsigns, sizeof(*e))))
        rc = -ENOMEM;
    for (int i = 0; rc == 0 && i < doc.nsigns; i++) {
        rc = entry(&j, &doc, i, &e[i], &res->signs[i].napprox);
        for (int k = 0; rc == 0 && k < i; k++)
            if (!strcmp(e[k].words[0], e[i].words[0]))
                rc = refuse(&j, i, &doc.signs[i], "the same gloss as a sign before it");
        snprintf(res->signs[i].gloss, sizeof(res->signs[i].gloss), "%s", doc.signs[i].gloss);
        res->nsigns = i + 1;
    }
    if (rc == 0)
        rc = insert_all(&j, e, res);
    for (int i = 0; e && i < doc.nsigns; i++)
        store_sign_clear(&e[i]);
    if (rc < 0)
        res->nsigns = 0;
    free(e);
    free(j.body);
    if (have_inv)
        inv_free(&j.inv);
    json_decref(idoc);
    sigml_free(&doc);
    return rc;
}
