/* http: the libmicrohttpd glue (see http.h).
 *
 * Every answer, whether it comes from the api handler, a static file or an
 * error raised here, is turned into a blob and sent by one function,
 * send_reply(), so that ETag / 304, gzip, Cache-Control, CORS and the access
 * log are decided in a single place. Dynamic bodies become one-off blobs;
 * static files become cached blobs keyed by path and checked against the
 * file's identity on every request. */
#include "net/http.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <malloc.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <microhttpd.h>

#include "net/conns.h"
#include "net/logline.h"
#include "net/pool.h"

#define JSON_TYPE HTTP_REPLY_JSON_TYPE
#define STATIC_ALLOW "GET, HEAD, OPTIONS"
/* Revalidate every time: a 304 costs little and a deploy is seen at once
 * (modules of two versions never mix in one page). */
#define STATIC_CACHE_CONTROL "no-cache"
/* Dynamic bodies below this are sent as they are: gzip would not pay. */
#define GZIP_MIN 1024
/* Bytes read and thrown away past max_body so the client still gets its
 * 413; a body longer than this gets the connection cut instead. */
#define DRAIN_MAX (16u << 20)
/* Static files above this are refused rather than read into memory. */
#define STATIC_MAX (64 << 20)
#define STATIC_BUCKETS 64
/* Our own limits on the request target and the headers, below the buffer
 * past which MHD answers by itself in HTML (MHD_MEMORY), so that a request
 * over them still gets a JSON 414 or 431. */
#define URI_MAX (16u << 10)
#define HEADERS_MAX (32u << 10)
#define MHD_MEMORY (128u << 10)
/* What a client is told to wait when the pool is full. */
#define RETRY_AFTER_S 2
/* The header deadline when the connection budget runs short (conns.h). */
#define PRESSURE_S 2
/* Kinds of MHD message remembered for rate limiting (on_mhd_log). */
#define LOG_KINDS 8
/* Pages: scripts from this origin only (no inline script); styles may be
 * inline (the embed page's and the player's shadow root); the dictionary and
 * the editor are never framed, the embed page is made to be. */
#define CSP_PAGE \
    "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self' 'unsafe-inline'; " \
    "img-src 'self' data: blob:; connect-src 'self'; object-src 'none'; base-uri 'none'; " \
    "form-action 'self'"
#define EMBED_PAGE "/embed.html"

/* What identifies one version of a static file. */
struct file_id {
    dev_t dev;
    ino_t ino;
    off_t size;
    struct timespec mtime, ctime;
};

struct static_entry {
    struct static_entry *next;
    struct file_id id;
    struct blob *blob; /* one reference held by the cache */
    char path[];
};

struct static_cache {
    pthread_mutex_t lock;
    struct static_entry *buckets[STATIC_BUCKETS];
};

/* One kind of MHD message (its format string) and when it was last let
 * through. */
struct log_kind {
    const char *fmt;
    time_t second;
    unsigned dropped;
};

struct http_server {
    struct MHD_Daemon *daemon;
    struct pool *pool;
    struct conns *conns;
    pthread_mutex_t log_lock;
    struct log_kind log_kinds[LOG_KINDS];
    http_handler handler;
    void *ctx;
    size_t max_body;
    size_t max_upload; /* an avatar's GLB: POST /api/v1/avatars */
    int root_fd; /* O_PATH descriptor of the web root */
    uint16_t port;
    struct static_cache cache;
    struct MHD_Response *oom;       /* 500 for when building an answer fails */
    struct MHD_Response *preflight; /* 204 for every OPTIONS */
};

/* One request, from the URI log callback (which sees the raw target) to
 * MHD's completion callback. */
struct http_request {
    struct http_server *srv;
    struct MHD_Connection *conn;
    struct conn_track *track; /* NULL when it could not be tracked */
    char ip[INET6_ADDRSTRLEN];
    uint32_t client;     /* the IPv4 address, for the pool's shares */
    int in_pool;         /* the handler runs on the pool now */
    int pooled;          /* pool_rep holds the answer to send */
    struct http_reply pool_rep;
    int logged;
    char *raw_uri;       /* the request target as sent */
    const char *verb;    /* the method as sent, for the log */
    const char *method;  /* what handlers see: "GET" for HEAD */
    const char *path;    /* decoded by MHD, no query */
    int started;         /* the access handler has seen the headers */
    int too_large;       /* the body passed max_body */
    char *body;
    size_t len, cap;
    size_t dropped;      /* body bytes thrown away after too_large */
    struct timespec t0;
};

static const char empty_body[] = "";
static const char oom_json[] =
    "{\"error\":{\"code\":\"internal\",\"message\":\"the server could not build its answer\"}}";

/* MHD's free callback for a blob response: drops the response's reference. */
static void blob_release(void *cls)
{
    blob_unref(cls);
}

/* ---- request accessors ------------------------------------------------ */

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
    return MHD_lookup_connection_value(req->conn, MHD_GET_ARGUMENT_KIND, key);
}

const char *http_header(const struct http_request *req, const char *name)
{
    return MHD_lookup_connection_value(req->conn, MHD_HEADER_KIND, name);
}

const char *http_body(const struct http_request *req, size_t *len)
{
    *len = req->len;
    return req->body ? req->body : empty_body;
}

/* ---- header parsing --------------------------------------------------- */

/* Whether the parameters in [p, end) of one Accept or Accept-Encoding item
 * say q=0. */
static int quality_zero(const char *p, const char *end)
{
    for (; p < end; p++) {
        if ((*p == 'q' || *p == 'Q') && p + 1 < end && p[1] == '=')
            return strtod(p + 2, NULL) <= 0.0;
    }
    return 0;
}

/* Whether the first item of a comma-separated header value (Accept,
 * Accept-Encoding) that is `name`, or "*" when star, has q > 0. */
static int list_allows(const char *list, const char *name, int star)
{
    size_t nlen = strlen(name);

    while (list && *list) {
        list += strspn(list, " \t,");
        size_t n = strcspn(list, " \t;,");
        const char *end = list + strcspn(list, ",");
        int named = (n == nlen && strncasecmp(list, name, n) == 0) || (star && n == 1 && *list == '*');

        if (named)
            return !quality_zero(list + n, end);
        list = end;
    }
    return 0;
}

/* Whether an Accept-Encoding value allows gzip ("gzip" or "*", q > 0). */
static int accepts_gzip(const char *ae)
{
    return list_allows(ae, "gzip", 1);
}

int http_accepts(const struct http_request *req, const char *type)
{
    return list_allows(http_header(req, MHD_HTTP_HEADER_ACCEPT), type, 0);
}

/* Whether an If-None-Match value is "*" or lists etag; W/ is ignored, as
 * the weak comparison that RFC 9110 prescribes for this header asks. */
static int etag_listed(const char *inm, const char *etag)
{
    size_t elen = strlen(etag);

    while (inm && *inm) {
        inm += strspn(inm, " \t,");
        if (*inm == '*')
            return 1;
        if (strncmp(inm, "W/", 2) == 0)
            inm += 2;
        size_t n = strcspn(inm, ",");
        while (n > 0 && (inm[n - 1] == ' ' || inm[n - 1] == '\t'))
            n--;
        if (n == elen && memcmp(inm, etag, n) == 0)
            return 1;
        inm += strcspn(inm, ",");
    }
    return 0;
}

/* Whether the declared Content-Length is above max (a malformed one is
 * refused by MHD before we see it). */
static int declared_too_large(struct MHD_Connection *conn, size_t max)
{
    const char *cl = MHD_lookup_connection_value(conn, MHD_HEADER_KIND,
                                                 MHD_HTTP_HEADER_CONTENT_LENGTH);
    return cl && strtoull(cl, NULL, 10) > max;
}

/* Whether a content type is worth gzip: text, JSON, SVG, glTF, wasm. */
static int compressible(const char *type)
{
    static const char *const kinds[] = {"text/", "application/json", "image/svg+xml",
                                        "model/gltf", "application/wasm",
                                        "application/vnd.zhest."};

    for (size_t i = 0; i < sizeof kinds / sizeof *kinds; i++)
        if (strncmp(type, kinds[i], strlen(kinds[i])) == 0)
            return 1;
    return 0;
}

/* ---- sending ---------------------------------------------------------- */

/* Copies s into out (cap bytes), escaping what could forge a log line. */
static void log_escape(const char *s, char *out, size_t cap)
{
    size_t o = 0;

    for (; s && *s && o + 5 < cap; s++) {
        unsigned char c = (unsigned char)*s;

        if (c < 0x20 || c >= 0x7f || c == '"' || c == '\\')
            o += (size_t)snprintf(out + o, cap - o, "\\x%02x", c);
        else
            out[o++] = (char)c;
    }
    out[o] = '\0';
}

/* The client's IPv4 address as text into ip ("-" if not IPv4), and as a
 * number (0 if not). */
static uint32_t client_of(struct MHD_Connection *conn, char ip[INET6_ADDRSTRLEN])
{
    const union MHD_ConnectionInfo *ci =
        MHD_get_connection_info(conn, MHD_CONNECTION_INFO_CLIENT_ADDRESS);

    strcpy(ip, "-");
    if (!ci || !ci->client_addr || ci->client_addr->sa_family != AF_INET)
        return 0;
    const struct in_addr *a = &((const struct sockaddr_in *)ci->client_addr)->sin_addr;
    inet_ntop(AF_INET, a, ip, INET6_ADDRSTRLEN);
    return a->s_addr;
}

/* Writes the access-log line: client, request line, status (0: the
 * connection closed before any answer), body bytes sent, time since the
 * request line arrived, and why when MHD ended the request itself. */
static void log_request(struct http_request *req, int status, size_t sent, const char *why)
{
    char verb[32], uri[512];
    struct timespec now;

    req->logged = 1;
    if (req->track)
        conns_logged(req->track);
    log_escape(req->verb ? req->verb : "-", verb, sizeof verb);
    log_escape(req->raw_uri, uri, sizeof uri);
    clock_gettime(CLOCK_MONOTONIC, &now);
    double ms = (double)(now.tv_sec - req->t0.tv_sec) * 1e3 +
                (double)(now.tv_nsec - req->t0.tv_nsec) / 1e6;
    logline("%s \"%s %s\" %d %zu %.1fms%s%s", req->ip, verb, uri, status, sent, ms,
            why ? " " : "", why ? why : "");
}

/* Whether a finished reply can be sent as it is: a real status, and a body
 * unless the status is one that never has one. */
static int reply_valid(const struct http_reply *rep)
{
    if (rep->status < 200 || rep->status > 599)
        return 0;
    return rep->status == MHD_HTTP_NO_CONTENT || rep->blob || rep->body;
}

/* Turns rep's body into a blob (gzip kept when the client may use it), or
 * takes rep's blob. On success *out holds one reference and rep owns
 * nothing. Returns 0 or -ENOMEM. */
static int reply_blob(const struct http_request *req, struct http_reply *rep,
                      struct blob **out)
{
    const char *type = rep->content_type ? rep->content_type : JSON_TYPE;
    char *body;
    int gz;

    if (rep->blob) {
        *out = rep->blob;
        rep->blob = NULL;
        http_reply_clear(rep);
        return 0;
    }
    body = rep->body ? rep->body : strdup(""); /* a 204 */
    rep->body = NULL;
    if (!body)
        return -ENOMEM;
    gz = rep->len >= GZIP_MIN && compressible(type) &&
         accepts_gzip(http_header(req, MHD_HTTP_HEADER_ACCEPT_ENCODING));
    return blob_new(type, body, rep->len, gz ? BLOB_GZIP_QUICK : 0, out);
}

/* Adds every header the answer carries; cache validators are sent on
 * 304 too. Returns 0 or -ENOMEM if MHD refused one (e.g. CR/LF in it). */
static int add_headers(struct MHD_Response *r, const struct http_request *req,
                       const struct http_reply *rep, const struct blob *b, int gz)
{
    int ok = 1;
    int safe = strcmp(req->method, "GET") == 0;

    ok &= MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_TYPE, blob_type(b)) == MHD_YES;
    ok &= MHD_add_response_header(r, MHD_HTTP_HEADER_ETAG, blob_etag(b, gz)) == MHD_YES;
    ok &= MHD_add_response_header(r, MHD_HTTP_HEADER_CACHE_CONTROL,
                                  rep->cache_control ? rep->cache_control : "no-cache") == MHD_YES;
    ok &= MHD_add_response_header(r, "X-Content-Type-Options", "nosniff") == MHD_YES;
    ok &= MHD_add_response_header(r, "Referrer-Policy", "same-origin") == MHD_YES;
    if (strncmp(blob_type(b), "text/html", 9) == 0) {
        int embed = strcmp(req->path, EMBED_PAGE) == 0;

        ok &= MHD_add_response_header(r, "Content-Security-Policy",
                                      embed ? CSP_PAGE : CSP_PAGE "; frame-ancestors 'none'") ==
              MHD_YES;
        if (!embed)
            ok &= MHD_add_response_header(r, "X-Frame-Options", "DENY") == MHD_YES;
    }
    if (rep->retry_after) {
        char secs[16];

        snprintf(secs, sizeof secs, "%u", rep->retry_after);
        ok &= MHD_add_response_header(r, MHD_HTTP_HEADER_RETRY_AFTER, secs) == MHD_YES;
    }
    /* Any page may measure how long our answers took (Resource Timing). */
    ok &= MHD_add_response_header(r, "Timing-Allow-Origin", "*") == MHD_YES;
    if (compressible(blob_type(b)) || rep->negotiated)
        ok &= MHD_add_response_header(r, MHD_HTTP_HEADER_VARY,
                                      !rep->negotiated ? "Accept-Encoding"
                                      : compressible(blob_type(b)) ? "Accept, Accept-Encoding"
                                                                   : "Accept") == MHD_YES;
    if (gz)
        ok &= MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_ENCODING, "gzip") == MHD_YES;
    if (rep->cors && safe) /* writes carry no CORS grant */
        ok &= MHD_add_response_header(r, MHD_HTTP_HEADER_ACCESS_CONTROL_ALLOW_ORIGIN, "*") == MHD_YES;
    if (rep->location[0])
        ok &= MHD_add_response_header(r, MHD_HTTP_HEADER_LOCATION, rep->location) == MHD_YES;
    if (rep->content_location[0])
        ok &= MHD_add_response_header(r, MHD_HTTP_HEADER_CONTENT_LOCATION, rep->content_location) ==
              MHD_YES;
    if (rep->allow)
        ok &= MHD_add_response_header(r, MHD_HTTP_HEADER_ALLOW, rep->allow) == MHD_YES;
    return ok ? 0 : -ENOMEM;
}

/* Builds the MHD response for blob b: its gzip form when gz, no body when
 * not_modified. On success *out is owned by the caller and holds its own
 * reference to b. Returns 0 or -ENOMEM. */
static int build_response(const struct http_request *req, const struct http_reply *rep,
                          struct blob *b, int gz, int not_modified,
                          struct MHD_Response **out)
{
    struct MHD_Response *r;

    if (not_modified) {
        r = MHD_create_response_from_buffer(0, (void *)empty_body, MHD_RESPMEM_PERSISTENT);
    } else {
        size_t len;
        const void *data = blob_bytes(b, gz, &len);

        blob_ref(b);
        r = MHD_create_response_from_buffer_with_free_callback_cls(len, (void *)data,
                                                                    blob_release, b);
        if (!r)
            blob_unref(b);
    }
    if (!r)
        return -ENOMEM;
    if (add_headers(r, req, rep, b, gz) < 0) {
        MHD_destroy_response(r);
        return -ENOMEM;
    }
    *out = r;
    return 0;
}

/* Queues the prebuilt 500 for when an answer could not be built. */
static enum MHD_Result send_oom(struct http_request *req)
{
    log_request(req, MHD_HTTP_INTERNAL_SERVER_ERROR, sizeof oom_json - 1, NULL);
    return MHD_queue_response(req->conn, MHD_HTTP_INTERNAL_SERVER_ERROR, req->srv->oom);
}

/* Sends rep, consuming it: the one place where ETag/304, gzip, caching,
 * CORS and logging are decided. A reply without a valid status or body is
 * replaced by a 500. */
static enum MHD_Result send_reply(struct http_request *req, struct http_reply *rep)
{
    struct blob *b = NULL;
    struct MHD_Response *r = NULL;
    enum MHD_Result ret;
    int safe = strcmp(req->method, "GET") == 0;
    int gz, not_modified;

    if (!reply_valid(rep)) {
        http_reply_clear(rep);
        if (http_reply_error(rep, MHD_HTTP_INTERNAL_SERVER_ERROR, "internal",
                             "the handler gave no answer", NULL) < 0)
            return send_oom(req);
    }
    if (reply_blob(req, rep, &b) < 0)
        return send_oom(req);
    /* Asked first: the gzip form is made on its first use (blob.h). */
    gz = accepts_gzip(http_header(req, MHD_HTTP_HEADER_ACCEPT_ENCODING)) && blob_gzip_size(b);
    const char *inm = http_header(req, MHD_HTTP_HEADER_IF_NONE_MATCH);
    not_modified = safe && rep->status == MHD_HTTP_OK &&
                   (etag_listed(inm, blob_etag(b, 0)) || etag_listed(inm, blob_etag(b, 1)));
    if (build_response(req, rep, b, gz, not_modified, &r) < 0) {
        blob_unref(b);
        return send_oom(req);
    }
    int status = not_modified ? MHD_HTTP_NOT_MODIFIED : rep->status;
    int head = strcmp(req->verb, "HEAD") == 0;
    log_request(req, status, not_modified || head ? 0 : gz ? blob_gzip_size(b) : blob_size(b), NULL);
    ret = MHD_queue_response(req->conn, (unsigned)status, r);
    MHD_destroy_response(r);
    blob_unref(b);
    return ret;
}

/* Sends an error raised by http itself. */
static enum MHD_Result send_error(struct http_request *req, int status, const char *code,
                                  const char *message, const char *allow)
{
    struct http_reply rep = {.allow = allow, .cors = 1};

    http_reply_error(&rep, status, code, message, NULL);
    return send_reply(req, &rep);
}

/* ---- static files ----------------------------------------------------- */

/* The content type for a file name, from its extension. */
static const char *type_of(const char *name)
{
    static const struct {
        const char *ext, *type;
    } types[] = {
        {".html", "text/html; charset=utf-8"},  {".js", "text/javascript; charset=utf-8"},
        {".mjs", "text/javascript; charset=utf-8"}, {".css", "text/css; charset=utf-8"},
        {".json", JSON_TYPE},                   {".png", "image/png"},
        {".svg", "image/svg+xml"},              {".glb", "model/gltf-binary"},
        {".wasm", "application/wasm"},          {".ico", "image/x-icon"},
        {".txt", "text/plain; charset=utf-8"},
    };
    const char *dot = strrchr(name, '.');

    for (size_t i = 0; dot && i < sizeof types / sizeof *types; i++)
        if (strcasecmp(dot, types[i].ext) == 0)
            return types[i].type;
    return "application/octet-stream";
}

/* Turns a decoded request path into a path relative to the web root in rel
 * ("/" and "dir/" name their index.html). Returns 0; -EINVAL for anything
 * that could name a place outside the root (".", "..", empty segments,
 * backslashes, control bytes); -ENOENT for hidden files; -ENAMETOOLONG. */
static int static_relpath(const char *path, char *rel, size_t cap)
{
    const char *seg = path + 1;
    size_t n = strlen(seg);

    if (path[0] != '/' || n + sizeof "index.html" > cap)
        return path[0] != '/' ? -EINVAL : -ENAMETOOLONG;
    for (const char *p = seg; *p; p++)
        if ((unsigned char)*p < 0x20 || *p == 0x7f || *p == '\\')
            return -EINVAL;
    while (*seg) {
        size_t len = strcspn(seg, "/");

        if (len == 0 || (len == 1 && seg[0] == '.') || (len == 2 && seg[0] == '.' && seg[1] == '.'))
            return -EINVAL;
        if (seg[0] == '.')
            return -ENOENT;
        seg += len + (seg[len] == '/');
    }
    memcpy(rel, path + 1, n + 1);
    if (n == 0 || rel[n - 1] == '/')
        strcpy(rel + n, "index.html");
    return 0;
}

/* Opens rel beneath root_fd, one component at a time and never through a
 * symbolic link, so no name can lead outside the root. On success *fd
 * (owned by the caller) is the file opened for reading. Returns 0 or a
 * negative errno. */
static int open_beneath(int root_fd, char *rel, int *fd)
{
    int dir = root_fd;
    int rc = 0;
    char *seg = rel;
    char *slash;

    while ((slash = strchr(seg, '/')) != NULL) {
        *slash = '\0';
        int next = openat(dir, seg, O_PATH | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        *slash = '/';
        if (next < 0) {
            rc = -errno;
            goto out;
        }
        if (dir != root_fd)
            close(dir);
        dir = next;
        seg = slash + 1;
    }
    *fd = openat(dir, seg, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    rc = *fd < 0 ? -errno : 0;
out:
    if (dir != root_fd)
        close(dir);
    return rc;
}

/* Reads the len bytes of fd. On success *out (malloc'd, owned by the
 * caller) holds them. Returns 0 or a negative errno (-EIO if the file
 * shrank meanwhile). */
static int read_all(int fd, size_t len, void **out)
{
    char *buf = malloc(len ? len : 1);
    size_t got = 0;

    if (!buf)
        return -ENOMEM;
    while (got < len) {
        ssize_t n = pread(fd, buf + got, len - got, (off_t)got);

        if (n <= 0 && !(n < 0 && errno == EINTR)) {
            int rc = n < 0 ? -errno : -EIO;
            free(buf);
            return rc;
        }
        got += n > 0 ? (size_t)n : 0;
    }
    *out = buf;
    return 0;
}

static void file_id_of(const struct stat *st, struct file_id *id)
{
    *id = (struct file_id){.dev = st->st_dev, .ino = st->st_ino, .size = st->st_size,
                           .mtime = st->st_mtim, .ctime = st->st_ctim};
}

static int file_id_equal(const struct file_id *a, const struct file_id *b)
{
    return a->dev == b->dev && a->ino == b->ino && a->size == b->size &&
           a->mtime.tv_sec == b->mtime.tv_sec && a->mtime.tv_nsec == b->mtime.tv_nsec &&
           a->ctime.tv_sec == b->ctime.tv_sec && a->ctime.tv_nsec == b->ctime.tv_nsec;
}

static struct static_entry **cache_bucket(struct static_cache *c, const char *path)
{
    uint32_t h = 2166136261u; /* FNV-1a */

    for (; *path; path++)
        h = (h ^ (unsigned char)*path) * 16777619u;
    return &c->buckets[h % STATIC_BUCKETS];
}

/* Looks path up in the cache. When its entry matches id, *out gets a new
 * reference to the blob (the caller's) and 0 is returned; else -ENOENT. */
static int cache_get(struct static_cache *c, const char *path, const struct file_id *id,
                     struct blob **out)
{
    int rc = -ENOENT;

    pthread_mutex_lock(&c->lock);
    for (struct static_entry *e = *cache_bucket(c, path); e; e = e->next) {
        if (strcmp(e->path, path) == 0 && file_id_equal(&e->id, id)) {
            blob_ref(e->blob);
            *out = e->blob;
            rc = 0;
            break;
        }
    }
    pthread_mutex_unlock(&c->lock);
    return rc;
}

/* Stores a reference to blob for path, replacing an older version. Failing
 * to cache (out of memory) only costs a later re-read. */
static void cache_put(struct static_cache *c, const char *path, const struct file_id *id,
                      struct blob *blob)
{
    size_t plen = strlen(path) + 1;
    struct static_entry *fresh = malloc(sizeof *fresh + plen);

    if (!fresh)
        return;
    memcpy(fresh->path, path, plen);
    fresh->id = *id;
    fresh->blob = blob;
    blob_ref(blob);
    pthread_mutex_lock(&c->lock);
    struct static_entry **link = cache_bucket(c, path);
    for (struct static_entry **p = link; *p; p = &(*p)->next) {
        if (strcmp((*p)->path, path) == 0) {
            struct static_entry *old = *p;
            *p = old->next;
            blob_unref(old->blob);
            free(old);
            break;
        }
    }
    fresh->next = *link;
    *link = fresh;
    pthread_mutex_unlock(&c->lock);
}

static void cache_free(struct static_cache *c)
{
    for (size_t i = 0; i < STATIC_BUCKETS; i++) {
        while (c->buckets[i]) {
            struct static_entry *e = c->buckets[i];
            c->buckets[i] = e->next;
            blob_unref(e->blob);
            free(e);
        }
    }
    pthread_mutex_destroy(&c->lock);
}

/* Finds the blob for the regular file rel beneath the web root, reading it
 * when the cache has no current copy. On success *out holds a reference
 * (the caller's). Returns 0 or a negative errno. */
static int static_blob(struct http_server *s, char *rel, struct blob **out)
{
    struct stat st;
    struct file_id id;
    void *data = NULL;
    int fd = -1;
    int rc = open_beneath(s->root_fd, rel, &fd);

    if (rc < 0)
        return rc;
    rc = fstat(fd, &st) < 0 ? -errno : 0;
    if (rc == 0 && !S_ISREG(st.st_mode))
        rc = -ENOENT;
    if (rc == 0 && st.st_size > STATIC_MAX)
        rc = -EFBIG;
    if (rc < 0)
        goto out;
    file_id_of(&st, &id);
    if (cache_get(&s->cache, rel, &id, out) == 0)
        goto out;
    rc = read_all(fd, (size_t)st.st_size, &data);
    if (rc < 0)
        goto out;
    const char *type = type_of(rel);
    rc = blob_new(type, data, (size_t)st.st_size, compressible(type) ? BLOB_GZIP_LASTING : 0, out);
    if (rc == 0)
        cache_put(&s->cache, rel, &id, *out);
out:
    close(fd);
    return rc;
}

/* Answers a request outside /api/ from the web root. */
static enum MHD_Result serve_static(struct http_request *req)
{
    struct http_reply rep = {.status = MHD_HTTP_OK, .cache_control = STATIC_CACHE_CONTROL,
                             .cors = 1};
    char rel[PATH_MAX];
    int rc;

    if (strcmp(req->method, "GET") != 0)
        return send_error(req, MHD_HTTP_METHOD_NOT_ALLOWED, "method_not_allowed",
                          "static files answer GET and HEAD only", STATIC_ALLOW);
    rc = static_relpath(req->path, rel, sizeof rel);
    if (rc == -EINVAL)
        return send_error(req, MHD_HTTP_BAD_REQUEST, "bad_path", "the path is not allowed", NULL);
    if (rc == 0)
        rc = static_blob(req->srv, rel, &rep.blob);
    if (rc == -ENOMEM || rc == -EFBIG || rc == -EIO || rc == -EMFILE || rc == -ENFILE)
        return send_error(req, MHD_HTTP_INTERNAL_SERVER_ERROR, "internal",
                          "the file could not be read", NULL);
    if (rc < 0)
        return send_error(req, MHD_HTTP_NOT_FOUND, "not_found", "no such file", NULL);
    return send_reply(req, &rep);
}

/* ---- the request cycle ------------------------------------------------ */
/* What MHD says when it answers a request by itself (a request line or
 * headers beyond its buffer, an HTTP version it refuses), before any
 * callback of ours has the request. */
#define MHD_ANSWERED "Error processing request (HTTP response code is %u"

/* The status of MHD's last such answer on this thread, for the access-log
 * line of its connection (on_connection). MHD's callbacks give no
 * connection to the log, but each connection is read, answered and closed
 * by one thread; the slot is taken back when that connection closes. If
 * another connection of the thread closes first with nothing logged, it
 * takes the status instead: only lines of refused connections can swap. */
static _Thread_local unsigned mhd_answered;

/* Whether the raw target's path hides what decoding would turn into a
 * separator or a terminator (%2f, %00), which the decoded path can no
 * longer show. The query may have them. */
static int raw_path_suspicious(const char *raw)
{
    size_t n = strcspn(raw, "?");

    for (size_t i = 0; i + 2 < n; i++) {
        if (raw[i] == '%' && ((raw[i + 1] == '2' && (raw[i + 2] | 0x20) == 'f') ||
                              (raw[i + 1] == '0' && raw[i + 2] == '0')))
            return 1;
    }
    return 0;
}

/* MHD's URI log callback, called once per request before the headers are
 * parsed: creates the request (freed in on_completed) and keeps the raw
 * target. NULL when out of memory; on_request then drops the connection. */
static void *on_uri(void *cls, const char *uri, struct MHD_Connection *conn)
{
    struct http_request *req = calloc(1, sizeof *req);
    const union MHD_ConnectionInfo *ci;

    if (!req)
        return NULL;
    req->srv = cls;
    req->conn = conn;
    req->raw_uri = strdup(uri);
    req->client = client_of(conn, req->ip);
    ci = MHD_get_connection_info(conn, MHD_CONNECTION_INFO_SOCKET_CONTEXT);
    req->track = ci ? ci->socket_context : NULL;
    clock_gettime(CLOCK_MONOTONIC, &req->t0);
    if (!req->raw_uri) {
        free(req);
        return NULL;
    }
    return req;
}

/* MHD's completion callback. A request MHD ended by itself (a malformed
 * one it answered in its own words, a client gone, a timeout) has not been
 * logged yet: it is now, with the status MHD sent, if any. */
static void on_completed(void *cls, struct MHD_Connection *conn, void **con_cls,
                         enum MHD_RequestTerminationCode toe)
{
    static const char *const why[] = {
        [MHD_REQUEST_TERMINATED_COMPLETED_OK] = "(ended by the server)",
        [MHD_REQUEST_TERMINATED_WITH_ERROR] = "(ended on an error)",
        [MHD_REQUEST_TERMINATED_TIMEOUT_REACHED] = "(idle timeout)",
        [MHD_REQUEST_TERMINATED_DAEMON_SHUTDOWN] = "(shutdown)",
        [MHD_REQUEST_TERMINATED_READ_ERROR] = "(the client went away)",
        [MHD_REQUEST_TERMINATED_CLIENT_ABORT] = "(the client went away)",
    };
    struct http_request *req = *con_cls;

    (void)cls;
    if (!req)
        return;
    if (!req->logged) {
        const union MHD_ConnectionInfo *ci =
            MHD_get_connection_info(conn, MHD_CONNECTION_INFO_HTTP_STATUS);
        unsigned t = (unsigned)toe;

        log_request(req, ci ? (int)ci->http_status : 0, 0,
                    t < sizeof why / sizeof *why && why[t] ? why[t] : "(ended)");
    }
    mhd_answered = 0; /* an answer to this request, logged with it */
    if (req->track)
        conns_phase(req->track, CONN_HEADERS); /* the next request's clock */
    http_reply_clear(&req->pool_rep);
    free(req->body);
    free(req->raw_uri);
    free(req);
    *con_cls = NULL;
}

/* MHD's connection callback: every connection is tracked for its request
 * deadlines (conns.h) from its opening to its closing. */
static void on_connection(void *cls, struct MHD_Connection *conn, void **socket_context,
                          enum MHD_ConnectionNotificationCode code)
{
    struct http_server *s = cls;

    if (code == MHD_CONNECTION_NOTIFY_STARTED) {
        const union MHD_ConnectionInfo *fd =
            MHD_get_connection_info(conn, MHD_CONNECTION_INFO_CONNECTION_FD);
        char ip[INET6_ADDRSTRLEN];
        struct conn_track *t = NULL;

        client_of(conn, ip);
        /* Out of memory: the connection goes untracked, with MHD's idle
         * timeout only. */
        if (fd && conns_add(s->conns, fd->connect_fd, ip, &t) == 0)
            *socket_context = t;
    } else if (code == MHD_CONNECTION_NOTIFY_CLOSED && *socket_context) {
        conns_remove(s->conns, *socket_context, mhd_answered);
        *socket_context = NULL;
    }
    if (code == MHD_CONNECTION_NOTIFY_CLOSED)
        mhd_answered = 0;
}

/* The largest body this request may send: max_body, or max_upload for an
 * avatar's GLB, which is megabytes where JSON is kilobytes. */
static size_t body_limit(const struct http_request *req)
{
    return strcmp(req->path, "/api/v1/avatars") == 0 ? req->srv->max_upload : req->srv->max_body;
}

/* Appends upload data to the body, or counts it as dropped once the body
 * has passed max_body (nothing of it reaches the handler then). Returns 0,
 * or -EFBIG when so much was dropped that the connection should be cut. */
static int take_body(struct http_request *req, const char *data, size_t n)
{
    size_t max = body_limit(req);

    if (!req->too_large && n > max - req->len) {
        req->too_large = 1;
        free(req->body);
        req->body = NULL;
        req->len = req->cap = 0;
    }
    if (req->too_large) {
        req->dropped += n;
        return req->dropped > DRAIN_MAX ? -EFBIG : 0;
    }
    if (req->len + n + 1 > req->cap) {
        size_t cap = req->cap ? req->cap : 4096;
        while (cap < req->len + n + 1)
            cap *= 2;
        cap = cap > max + 1 ? max + 1 : cap;
        char *grown = realloc(req->body, cap);
        if (!grown)
            return -ENOMEM;
        req->body = grown;
        req->cap = cap;
    }
    memcpy(req->body + req->len, data, n);
    req->len += n;
    req->body[req->len] = '\0';
    return 0;
}

static enum MHD_Result send_too_large(struct http_request *req)
{
    return send_error(req, MHD_HTTP_CONTENT_TOO_LARGE, "body_too_large",
                      "the request body is too large", NULL);
}

/* Sends a 400 naming the field at fault. */
static enum MHD_Result send_bad(struct http_request *req, int status, const char *code,
                                const char *message, const char *field)
{
    struct http_reply rep = {.cors = 1};

    http_reply_error(&rep, status, code, message, field);
    return send_reply(req, &rep);
}

int http_defer(const struct http_request *req, struct http_reply *rep)
{
    if (req->in_pool)
        return 0;
    rep->deferred = 1;
    return 1;
}

/* Costly answers free megabytes of frames and JSON, which glibc keeps in
 * the threads' heaps (its mmap threshold grows with every large block
 * freed); given back, the peak RSS through 150 distinct heavy sentences is
 * 152 MiB rather than 202 (tests/stress/rss.mjs). A fixed threshold
 * (M_MMAP_THRESHOLD) did as well for memory but mapped every large block
 * anew: searches, whose SQLite and hunspell work allocates such blocks,
 * went from 600-1,500 to 80 a second. Trimming after every answer cost
 * as much: at hundreds of sentences a second, a fifth of the CPU went to
 * its madvise calls and their TLB flushes and two fifths of the rest to
 * faulting the same pages in again. So the heaps are trimmed at most every
 * TRIM_MS, by whichever job ends first after that: a heap holds at most
 * what the answers of that long freed, and is reused meanwhile. */
#define TRIM_MS 100

/* Between those trims, free() must not give memory back on its own: glibc
 * maps a block past its mmap threshold anew each time (and unmaps it on
 * free), and shrinks a thread's heap whenever its free top passes the trim
 * threshold, so every answer faulted its 400 KB of JSON and its frame
 * arrays in again. Both thresholds fixed high leave a heap's pages to be
 * reused until trim_heaps gives them back. */
#define HEAP_KEEP_BYTES (64u << 20)

static void keep_heaps(void)
{
    mallopt(M_MMAP_THRESHOLD, (int)HEAP_KEEP_BYTES);
    mallopt(M_TRIM_THRESHOLD, (int)HEAP_KEEP_BYTES);
}

static void trim_heaps(void)
{
    static _Atomic uint64_t last;
    struct timespec ts;
    uint64_t now, was;

    clock_gettime(CLOCK_MONOTONIC, &ts);
    now = (uint64_t)ts.tv_sec * 1000u + (uint64_t)ts.tv_nsec / 1000000u;
    was = atomic_load_explicit(&last, memory_order_relaxed);
    if (now - was >= TRIM_MS && atomic_compare_exchange_strong(&last, &was, now))
        malloc_trim(0);
}

/* The pool's job: runs the handler for a suspended request, keeps its
 * answer for on_request to send, and wakes the connection. */
static void run_pooled(void *arg)
{
    struct http_request *req = arg;

    req->srv->handler(req->srv->ctx, req, &req->pool_rep);
    trim_heaps();
    req->pool_rep.deferred = 0;
    req->pooled = 1;
    MHD_resume_connection(req->conn);
}

/* Hands a deferred request to the pool. The connection is suspended first
 * (the job may end before pool_submit returns); a refused job resumes it at
 * once with a 503 waiting in pool_rep. */
static enum MHD_Result to_pool(struct http_request *req)
{
    int rc;

    req->in_pool = 1;
    MHD_suspend_connection(req->conn);
    rc = pool_submit(req->srv->pool, req->client, run_pooled, req);
    if (rc < 0) {
        req->pool_rep = (struct http_reply){.retry_after = RETRY_AFTER_S};
        http_reply_error(&req->pool_rep, MHD_HTTP_SERVICE_UNAVAILABLE, "busy",
                         rc == -EBUSY ? "too many costly requests at once; retry later"
                                      : "the server is stopping",
                         NULL);
        req->pooled = 1;
        MHD_resume_connection(req->conn);
    }
    return MHD_YES;
}

/* Runs the api handler on the complete request and sends its reply, or
 * hands the request to the pool when the handler defers it. */
static enum MHD_Result serve_api(struct http_request *req)
{
    struct http_reply rep = {0};

    if (req->pooled)
        return send_reply(req, &req->pool_rep);
    req->srv->handler(req->srv->ctx, req, &rep);
    if (rep.deferred) {
        http_reply_clear(&rep);
        return to_pool(req);
    }
    return send_reply(req, &rep);
}

/* Answers a complete request. Answering only now, and not as soon as the
 * headers are in, keeps the connection alive for the next request. */
static enum MHD_Result route(struct http_request *req)
{
    if (req->track)
        conns_phase(req->track, CONN_BUSY);
    if (req->too_large)
        return send_too_large(req);
    if (req->path[0] != '/' || raw_path_suspicious(req->raw_uri))
        return send_error(req, MHD_HTTP_BAD_REQUEST, "bad_path", "the path is not allowed", NULL);
    if (strcmp(req->verb, "OPTIONS") == 0) {
        log_request(req, MHD_HTTP_NO_CONTENT, 0, NULL);
        return MHD_queue_response(req->conn, MHD_HTTP_NO_CONTENT, req->srv->preflight);
    }
    if (strncmp(req->path, "/api/", 5) == 0)
        return serve_api(req);
    return serve_static(req);
}

/* MHD_get_connection_values_n's iterator: stops at the first query value
 * with a NUL inside (decoded from %00), which C strings would cut short;
 * its name goes to *cls. */
static enum MHD_Result find_nul(void *cls, enum MHD_ValueKind kind, const char *key,
                                size_t key_size, const char *value, size_t value_size)
{
    (void)kind;
    if ((key && strlen(key) != key_size) || (value && strlen(value) != value_size)) {
        *(const char **)cls = key ? key : "";
        return MHD_NO;
    }
    return MHD_YES;
}

/* Whether an Origin header names the host the request was sent to. A
 * missing Origin (not a browser, or a same-origin GET) passes. */
static int same_origin(const char *origin, const char *host)
{
    const char *sep = origin ? strstr(origin, "://") : NULL;

    if (!origin)
        return 1;
    return sep && host && strcasecmp(sep + 3, host) == 0;
}

/* Whether a Content-Type names a type a write route reads: only JSON, which
 * a cross-origin page cannot send without asking first (a preflight, which
 * is refused), unlike text/plain or a form. */
static int body_type_ok(const char *type)
{
    static const char json[] = "application/json";
    size_t n = type ? strcspn(type, " \t;") : 0;

    return n == sizeof json - 1 && strncasecmp(type, json, n) == 0;
}

/* A write whose body is a file of its own format, not JSON: the BVH of a
 * recorded sign (POST /api/v1/signs.bvh), an avatar's GLB (POST
 * /api/v1/avatars). Their routes are token-guarded, so a cross-origin
 * simple request gets no further than a 401. */
static int is_upload(const char *path)
{
    size_t n = strlen(path);

    return (n > 4 && strcmp(path + n - 4, ".bvh") == 0 && strncmp(path, "/api/v1/signs", 13) == 0) ||
           strcmp(path, "/api/v1/avatars") == 0;
}

/* Checks what the headers alone show to be wrong: the target's and headers'
 * size, Host, NULs hidden in the query, the declared body's size and, for
 * writes, their body type and Origin. Answers and returns 1 when refused. */
static int refuse_early(struct http_request *req, const char *version, enum MHD_Result *ret)
{
    struct MHD_Connection *conn = req->conn;
    const union MHD_ConnectionInfo *hs =
        MHD_get_connection_info(conn, MHD_CONNECTION_INFO_REQUEST_HEADER_SIZE);
    const char *host = http_header(req, MHD_HTTP_HEADER_HOST), *nul = NULL;
    int write = strcmp(req->method, "GET") != 0 && strcmp(req->verb, "OPTIONS") != 0;

    if (strlen(req->raw_uri) > URI_MAX)
        *ret = send_bad(req, MHD_HTTP_URI_TOO_LONG, "uri_too_long",
                        "the request target is longer than 16 KiB", NULL);
    else if (hs && hs->header_size > HEADERS_MAX)
        *ret = send_bad(req, MHD_HTTP_REQUEST_HEADER_FIELDS_TOO_LARGE, "headers_too_large",
                        "the request headers are larger than 32 KiB", NULL);
    else if (!host && strcmp(version, MHD_HTTP_VERSION_1_1) == 0)
        *ret = send_bad(req, MHD_HTTP_BAD_REQUEST, "bad_request",
                        "an HTTP/1.1 request must have a Host header", "Host");
    else if (MHD_get_connection_values_n(conn, MHD_GET_ARGUMENT_KIND, find_nul, &nul) >= 0 && nul)
        *ret = send_bad(req, MHD_HTTP_BAD_REQUEST, "invalid", "a query value holds a NUL byte", nul);
    else if (http_header(req, MHD_HTTP_HEADER_TRANSFER_ENCODING))
        /* A chunked body's size is not known in advance, and MHD waits on a
         * chunk size of 2^64 - 1; every client of ours sends a length. */
        *ret = send_bad(req, MHD_HTTP_LENGTH_REQUIRED, "length_required",
                        "send the body with a Content-Length, not chunked", "Transfer-Encoding");
    else if (declared_too_large(conn, body_limit(req)))
        *ret = send_too_large(req); /* before a byte of the body is read; MHD then closes */
    else if (write && strncmp(req->path, "/api/", 5) == 0 &&
             !same_origin(http_header(req, "Origin"), host))
        *ret = send_bad(req, MHD_HTTP_FORBIDDEN, "cross_origin",
                        "writes are taken from this server's own pages only", "Origin");
    else if (write && strncmp(req->path, "/api/", 5) == 0 && strcmp(req->method, "DELETE") != 0 &&
             !body_type_ok(http_header(req, MHD_HTTP_HEADER_CONTENT_TYPE)) && !is_upload(req->path))
        *ret = send_bad(req, MHD_HTTP_UNSUPPORTED_MEDIA_TYPE, "unsupported_media_type",
                        "send the body as Content-Type: application/json", "Content-Type");
    else
        return 0;
    return 1;
}

/* MHD's access handler: called once with the headers, once per piece of
 * body, and once more when the request is complete (and again after the
 * pool has answered a suspended one). */
static enum MHD_Result on_request(void *cls, struct MHD_Connection *conn, const char *url,
                                  const char *method, const char *version,
                                  const char *upload, size_t *upload_size, void **con_cls)
{
    struct http_request *req = *con_cls;
    enum MHD_Result ret;

    (void)cls;
    (void)conn;
    if (!req)
        return MHD_NO; /* on_uri ran out of memory */
    if (!req->started) {
        req->started = 1;
        req->verb = method;
        req->method = strcmp(method, "HEAD") == 0 ? "GET" : method;
        req->path = url;
        if (req->track)
            conns_phase(req->track, CONN_BODY);
        return refuse_early(req, version, &ret) ? ret : MHD_YES;
    }
    if (*upload_size) {
        int rc = take_body(req, upload, *upload_size);
        *upload_size = 0;
        return rc < 0 ? MHD_NO : MHD_YES;
    }
    return route(req);
}

/* ---- the daemon ------------------------------------------------------- */

/* MHD's log: each kind of message at most once a second, with a count of
 * those held back (at the connection limit MHD says the same thing for
 * every connection it refuses), one whole line per message. */
static void on_mhd_log(void *cls, const char *fmt, va_list ap)
{
    struct http_server *s = cls;
    struct log_kind *k;
    time_t now = time(NULL);
    unsigned dropped;
    char msg[512], more[64] = "";
    int i, oldest = 0;

    if (strncmp(fmt, MHD_ANSWERED, sizeof MHD_ANSWERED - 1) == 0) {
        va_list status;

        va_copy(status, ap);
        mhd_answered = va_arg(status, unsigned);
        va_end(status);
    }
    pthread_mutex_lock(&s->log_lock);
    for (i = 0; i < LOG_KINDS && s->log_kinds[i].fmt != fmt; i++)
        if (s->log_kinds[i].second < s->log_kinds[oldest].second)
            oldest = i;
    k = &s->log_kinds[i < LOG_KINDS ? i : oldest]; /* a new kind replaces the least recent */
    if (k->fmt == fmt && k->second == now) {
        k->dropped++;
        pthread_mutex_unlock(&s->log_lock);
        return;
    }
    dropped = k->fmt == fmt ? k->dropped : 0;
    *k = (struct log_kind){.fmt = fmt, .second = now};
    pthread_mutex_unlock(&s->log_lock);
    vsnprintf(msg, sizeof msg, fmt, ap);
    msg[strcspn(msg, "\n")] = '\0';
    if (dropped)
        snprintf(more, sizeof more, " (and %u times more in the second before)", dropped);
    logline("zhestd: http: %s%s", msg, more);
}

/* Builds the responses that never change. Returns 0 or -ENOMEM. */
static int canned_responses(struct http_server *s)
{
    int ok;

    s->oom = MHD_create_response_from_buffer(sizeof oom_json - 1, (void *)oom_json,
                                             MHD_RESPMEM_PERSISTENT);
    s->preflight = MHD_create_response_from_buffer(0, (void *)empty_body, MHD_RESPMEM_PERSISTENT);
    if (!s->oom || !s->preflight)
        return -ENOMEM;
    ok = MHD_add_response_header(s->oom, MHD_HTTP_HEADER_CONTENT_TYPE, JSON_TYPE) == MHD_YES;
    ok &= MHD_add_response_header(s->oom, MHD_HTTP_HEADER_CACHE_CONTROL, "no-store") == MHD_YES;
    ok &= MHD_add_response_header(s->oom, "X-Content-Type-Options", "nosniff") == MHD_YES;
    /* Cross-origin pages may read (GET/HEAD) but never write. */
    ok &= MHD_add_response_header(s->preflight, MHD_HTTP_HEADER_ALLOW, STATIC_ALLOW) == MHD_YES;
    ok &= MHD_add_response_header(s->preflight, MHD_HTTP_HEADER_ACCESS_CONTROL_ALLOW_ORIGIN,
                                  "*") == MHD_YES;
    ok &= MHD_add_response_header(s->preflight, "Access-Control-Allow-Methods", "GET, HEAD") ==
          MHD_YES;
    ok &= MHD_add_response_header(s->preflight, "Access-Control-Allow-Headers",
                                  "If-None-Match") == MHD_YES;
    ok &= MHD_add_response_header(s->preflight, "Access-Control-Max-Age", "86400") == MHD_YES;
    return ok ? 0 : -ENOMEM;
}

/* Binds and listens on cfg's address with SO_REUSEADDR only (a restart
 * need not wait for old connections to time out). MHD's
 * MHD_OPTION_LISTENING_ADDRESS_REUSE would add SO_REUSEPORT, which lets a
 * second daemon bind the same port and the kernel split requests between
 * the two. On success *fd is the listening socket. Returns 0, -EINVAL for
 * a bad address, -EADDRINUSE, or another negative errno. */
static int listen_on(const struct http_config *cfg, int *fd)
{
    struct sockaddr_in addr = {.sin_family = AF_INET, .sin_port = htons(cfg->port)};
    int one = 1, rc;

    if (inet_pton(AF_INET, cfg->bind, &addr.sin_addr) != 1)
        return -EINVAL;
    *fd = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (*fd < 0)
        return -errno;
    if (setsockopt(*fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) < 0 ||
        bind(*fd, (struct sockaddr *)&addr, sizeof addr) < 0 || listen(*fd, SOMAXCONN) < 0) {
        rc = -errno;
        close(*fd);
        *fd = -1;
        return rc;
    }
    return 0;
}

/* Starts MHD on cfg's address. Returns 0 or a negative errno. */
static int start_daemon(struct http_server *s, const struct http_config *cfg)
{
    unsigned flags = MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_EPOLL | MHD_USE_ERROR_LOG |
                     MHD_ALLOW_SUSPEND_RESUME;
    struct sockaddr_in bound;
    socklen_t blen = sizeof bound;
    int fd, rc = listen_on(cfg, &fd);

    if (rc < 0)
        return rc;
    s->port = getsockname(fd, (struct sockaddr *)&bound, &blen) == 0 ? ntohs(bound.sin_port)
                                                                     : cfg->port;
    s->daemon = MHD_start_daemon(
        flags, 0, NULL, NULL, on_request, s,
        MHD_OPTION_EXTERNAL_LOGGER, on_mhd_log, s,
        MHD_OPTION_LISTEN_SOCKET, fd,
        MHD_OPTION_THREAD_POOL_SIZE, cfg->threads > 1 ? cfg->threads : 0u,
        MHD_OPTION_CONNECTION_TIMEOUT, cfg->timeout_s,
        MHD_OPTION_CONNECTION_LIMIT, cfg->conn_limit,
        MHD_OPTION_PER_IP_CONNECTION_LIMIT, cfg->per_ip_limit,
        MHD_OPTION_CONNECTION_MEMORY_LIMIT, (size_t)MHD_MEMORY,
        MHD_OPTION_URI_LOG_CALLBACK, on_uri, s,
        MHD_OPTION_NOTIFY_COMPLETED, on_completed, s,
        MHD_OPTION_NOTIFY_CONNECTION, on_connection, s,
        MHD_OPTION_END);
    if (!s->daemon) {
        close(fd);
        return -EIO;
    }
    return 0;
}

int http_start(const struct http_config *cfg, http_handler handler, void *ctx,
               struct http_server **out)
{
    struct http_server *s = calloc(1, sizeof *s);
    struct conns_config cc = {.header_s = cfg->header_s, .body_s = cfg->body_s,
                              .pressure_s = PRESSURE_S, .budget = cfg->conn_limit};
    int rc = -ENOMEM;

    if (!s)
        return rc;
    s->handler = handler;
    s->ctx = ctx;
    s->max_body = cfg->max_body;
    s->max_upload = cfg->max_upload ? cfg->max_upload : cfg->max_body;
    s->root_fd = -1;
    pthread_mutex_init(&s->cache.lock, NULL);
    pthread_mutex_init(&s->log_lock, NULL);
    s->root_fd = open(cfg->web_root, O_PATH | O_DIRECTORY | O_CLOEXEC);
    if (s->root_fd < 0) {
        rc = -errno;
        goto fail;
    }
    keep_heaps();
    rc = canned_responses(s);
    if (rc == 0)
        rc = pool_new(cfg->workers, cfg->queue, cfg->per_ip_jobs, &s->pool);
    if (rc == 0)
        rc = conns_new(&cc, &s->conns);
    if (rc == 0)
        rc = start_daemon(s, cfg);
    if (rc < 0)
        goto fail;
    *out = s;
    return 0;
fail:
    http_stop(s);
    return rc;
}

uint16_t http_port(const struct http_server *s)
{
    return s->port;
}

void http_stop(struct http_server *s)
{
    if (!s)
        return;
    /* The pool first: its jobs resume their suspended connections, which
     * MHD must have back before it stops. */
    pool_free(s->pool);
    if (s->daemon)
        MHD_stop_daemon(s->daemon);
    conns_free(s->conns);
    if (s->oom)
        MHD_destroy_response(s->oom);
    if (s->preflight)
        MHD_destroy_response(s->preflight);
    cache_free(&s->cache);
    pthread_mutex_destroy(&s->log_lock);
    if (s->root_fd >= 0)
        close(s->root_fd);
    free(s);
}
