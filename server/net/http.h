/* http: the libmicrohttpd glue. A thread pool, connection limits and
 * timeouts, request deadlines (conns), request bodies gathered by hand under
 * a cap, static files from beneath the web root only, a bounded pool for
 * costly requests (pool, see http_defer), and for every answer: ETag / 304,
 * Cache-Control, gzip when accepted, CORS for public GETs, security headers
 * for pages, one access-log line on stderr. Requests under /api/ go to one
 * handler (api_handle); the rest are static files. */
#ifndef ZHEST_HTTP_H
#define ZHEST_HTTP_H

#include <stddef.h>
#include <stdint.h>

#include "net/http_reply.h"

struct http_config {
    const char *bind;      /* IPv4 address to listen on, "127.0.0.1" */
    uint16_t port;         /* 0: let the kernel choose (see http_port) */
    const char *web_root;  /* folder of static files, "web" */
    unsigned threads;      /* worker threads in the pool */
    size_t max_body;       /* request bodies above this get 413 */
    size_t max_upload;     /* the same for an avatar's GLB (POST /api/v1/avatars); 0: max_body */
    unsigned timeout_s;    /* idle connection timeout */
    unsigned header_s;     /* the headers must arrive within this (see conns.h) */
    unsigned body_s;       /* and then the body within this */
    unsigned conn_limit;   /* total connections */
    unsigned per_ip_limit; /* connections from one address */
    unsigned workers;      /* threads of the pool for costly requests */
    unsigned queue;        /* costly requests that may wait for them */
    unsigned per_ip_jobs;  /* costly requests of one address, running or waiting */
};

struct http_request;  /* opaque, valid during the handler call only */
struct http_server;

typedef void (*http_handler)(void *ctx, const struct http_request *req, struct http_reply *rep);

/* Accessors; strings are owned by the request. */
const char *http_method(const struct http_request *req); /* "GET" for HEAD too: http drops the body */
const char *http_path(const struct http_request *req);   /* decoded path, no query */
const char *http_query(const struct http_request *req, const char *key); /* NULL if absent */
const char *http_header(const struct http_request *req, const char *name);
const char *http_body(const struct http_request *req, size_t *len); /* NUL-terminated */
/* Whether the request's Accept header names media type `type` (exactly,
 * case-insensitive, q > 0); wildcards do not count. */
int http_accepts(const struct http_request *req, const char *type);

/* Whether the handler must stop here because what follows is costly: then
 * it returns at once leaving rep otherwise untouched, and http runs it
 * again for the same request on the pool (or answers 503 with Retry-After
 * when the pool or this client's share of it is full). Returns 1 to stop,
 * 0 when already running on the pool. */
int http_defer(const struct http_request *req, struct http_reply *rep);

/* Starts listening. On success *out is the running server (stop with
 * http_stop). Returns 0 or a negative errno. */
int http_start(const struct http_config *cfg, http_handler handler, void *ctx,
               struct http_server **out);
uint16_t http_port(const struct http_server *s);
/* Stops accepting, finishes in-flight requests and frees the server. */
void http_stop(struct http_server *s);

#endif
