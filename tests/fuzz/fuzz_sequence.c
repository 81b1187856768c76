/* libFuzzer harness: the sequence request as api.c reads it, through
 * api_handle over a seeded database, with this file standing in for the
 * HTTP server (net/http.c is not linked: the accessors of http.h are
 * defined here). The first byte picks GET or POST, the route (/sequence
 * and its exports) and Accept; the rest is the query string (GET) or the
 * body (POST). Everything up to the costly part runs: the options, the
 * limits, the cache key, the sentence's words and signs looked up (hunspell
 * included); http_defer here always says "defer", as the pool would take
 * over there, so synthesis itself is not run. An answer must be a valid
 * status with a body, and every error the JSON shape (else abort).
 *
 * The database is $ZHEST_FUZZ_DB (build/fuzz-corpus/sequence.db: make
 * copies build/seed.db there; a missing one is seeded on the first run). */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include <jansson.h>

#include "api.h"
#include "net/http.h"

#define MAX_ARGS 32

struct http_request {
    const char *method, *path, *accept;
    char *body;
    size_t len;
    int nargs;
    char *key[MAX_ARGS], *value[MAX_ARGS];
};

static struct api *api;

const char *http_method(const struct http_request *req)
{
    return req->method;
}

const char *http_path(const struct http_request *req)
{
    return req->path;
}

const char *http_query(const struct http_request *req, const char *key)
{
    for (int i = 0; i < req->nargs; i++)
        if (strcmp(req->key[i], key) == 0)
            return req->value[i];
    return NULL;
}

const char *http_header(const struct http_request *req, const char *name)
{
    if (strcasecmp(name, "Accept") == 0)
        return req->accept;
    if (strcasecmp(name, "Content-Type") == 0 && strcmp(req->method, "POST") == 0)
        return "application/json";
    return NULL;
}

const char *http_body(const struct http_request *req, size_t *len)
{
    *len = req->len;
    return req->body;
}

int http_accepts(const struct http_request *req, const char *type)
{
    return req->accept && strcasecmp(req->accept, type) == 0;
}

int http_defer(const struct http_request *req, struct http_reply *rep)
{
    (void)req;
    rep->deferred = 1;
    return 1;
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    const char *schema = getenv("ZHEST_SCHEMA") ? getenv("ZHEST_SCHEMA") : "schema";
    const char *db = getenv("ZHEST_FUZZ_DB") ? getenv("ZHEST_FUZZ_DB") : "build/fuzz-corpus/sequence.db";
    char err[256] = "";

    (void)argc;
    (void)argv;
    if (api_open(db, schema, "/usr/share/hunspell/uk_UA", &api, err, sizeof err) < 0) {
        fprintf(stderr, "fuzz_sequence: %s: %s\n", db, err);
        exit(1);
    }
    return 0;
}

/* Splits the query string q (modified) at & and = as MHD does (already
 * decoded: MHD decodes before the handler sees a value). */
static void split_query(struct http_request *req, char *q)
{
    char *save = NULL;

    for (char *kv = strtok_r(q, "&", &save); kv && req->nargs < MAX_ARGS; kv = strtok_r(NULL, "&", &save)) {
        char *eq = strchr(kv, '=');

        if (eq)
            *eq++ = '\0';
        req->key[req->nargs] = kv;
        req->value[req->nargs++] = eq ? eq : "";
    }
}

/* Whether a 4xx/5xx body is {"error":{"code":string,"message":string}}. */
static int error_shaped(const struct http_reply *rep)
{
    json_t *j = rep->body ? json_loadb(rep->body, rep->len, 0, NULL) : NULL;
    json_t *e = json_object_get(j, "error");
    int ok = json_is_string(json_object_get(e, "code")) && json_is_string(json_object_get(e, "message"));

    json_decref(j);
    return ok;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const paths[] = {"/api/v1/sequence", "/api/v1/sequence/motion.bvh",
                                        "/api/v1/sequence/animation.glb",
                                        "/api/v1/sequence/animation.vrma"};
    struct http_request req = {0};
    struct http_reply rep = {0};
    char *rest;

    if (size == 0)
        return 0;
    rest = malloc(size);
    if (!rest)
        return 0;
    memcpy(rest, data + 1, size - 1);
    rest[size - 1] = '\0';
    req.method = data[0] & 1 ? "POST" : "GET";
    req.path = paths[(data[0] >> 1) & 3];
    req.accept = data[0] & 8 ? "application/vnd.zhest.motion" : NULL;
    if (data[0] & 1) {
        req.body = rest;
        req.len = size - 1;
    } else {
        req.body = "";
        split_query(&req, rest);
    }
    api_handle(api, &req, &rep);
    if (!rep.deferred && (rep.status < 200 || rep.status > 599 || (!rep.body && !rep.blob))) {
        fprintf(stderr, "fuzz_sequence: no valid answer (status %d)\n", rep.status);
        abort();
    }
    if (!rep.deferred && rep.status >= 400 && !error_shaped(&rep)) {
        fprintf(stderr, "fuzz_sequence: a %d not in the error shape: %.*s\n", rep.status, (int)rep.len,
                rep.body ? rep.body : "");
        abort();
    }
    http_reply_clear(&rep);
    free(rest);
    return 0;
}
