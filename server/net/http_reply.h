/* http_reply: what a handler answers (status, body or blob, the headers
 * it decides), and the JSON answers and errors every route builds. Apart
 * from the HTTP server (http.h), so that code answering requests can be
 * run without one (tests/fuzz/fuzz_sequence.c). */
#ifndef ZHEST_HTTP_REPLY_H
#define ZHEST_HTTP_REPLY_H

#include <jansson.h>

#include "net/blob.h"

/* The type of every JSON answer. */
#define HTTP_REPLY_JSON_TYPE "application/json; charset=utf-8"

/* What a handler answers. Set either body (malloc'd, http frees it) or blob
 * (http takes over the reference the handler puts there). */
struct http_reply {
    int status;
    const char *content_type;  /* static string; default application/json */
    char *body;
    size_t len;
    struct blob *blob;
    const char *cache_control; /* static string; NULL: "no-cache" */
    char location[256];        /* Location header when not empty */
    char content_location[64]; /* Content-Location header when not empty */
    const char *allow;         /* Allow header for 405 */
    int cors;                  /* 1: Access-Control-Allow-Origin: * */
    int negotiated;            /* 1: the form depends on Accept (Vary) */
    unsigned retry_after;      /* Retry-After seconds when not 0 */
    int deferred;              /* set by http_defer only */
};

/* Empties rep of any body or blob it held. */
void http_reply_clear(struct http_reply *rep);

/* Fills rep with `json` dumped compactly (JSON_REAL_PRECISION(7)) and status.
 * Steals the reference to json. Returns 0 or -ENOMEM. */
int http_reply_json(struct http_reply *rep, int status, json_t *json);

/* Fills rep with {"error":{"code","message","field"}}; field may be NULL. */
int http_reply_error(struct http_reply *rep, int status, const char *code, const char *message,
                     const char *field);

#endif
