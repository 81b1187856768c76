/* zhestd: the daemon's entry point. `zhestd [serve] [options]` runs the
 * HTTP service; further subcommands join the table in main(). */
#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/stat.h>
#include <unistd.h>

#include "api.h"
#include "store/auth.h"
#include "store/avatarin.h"
#include "store/clip.h"
#include "store/record.h"
#include "store/sigimport.h"
#include "net/http.h"
#include "notation/morph.h"
#include "store/store.h"

#define EXIT_USAGE 2

struct serve_options {
    struct http_config http;
    const char *db;
    const char *schema;
    const char *dict;
};

struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
};

static const char serve_usage[] =
    "usage: zhestd [serve] [options]\n"
    "  --port N            TCP port, 0 for any free one (8080)\n"
    "  --bind ADDR         IPv4 address to listen on (127.0.0.1)\n"
    "  --db PATH           SQLite database, created if missing (var/zhest.db)\n"
    "  --web DIR           static files (web)\n"
    "  --schema DIR        SQL schema and seed data (schema)\n"
    "  --dict PATH         hunspell dictionary, PATH.aff and PATH.dic, for inflected\n"
    "                      words (" MORPH_DICT_DEFAULT ")\n"
    "  --threads N         worker threads (the number of CPUs, at least 4)\n"
    "  --max-body BYTES    largest request body, K or M suffix allowed (1M)\n"
    "  --timeout SECONDS   idle connection timeout (15)\n"
    "  --header-timeout SECONDS  a request's headers must arrive within this (10)\n"
    "  --body-timeout SECONDS    and its body within this after them (30)\n"
    "  --max-conns N       connections at once (512)\n"
    "  --max-conns-per-ip N  connections from one address (32; raise it behind a\n"
    "                      reverse proxy, whose connections all come from one address)\n"
    "  --workers N         threads for synthesis and uncached sentences (the number of\n"
    "                      CPUs, at least 2)\n"
    "  --queue N           such requests that may wait for a thread (16)\n"
    "  --max-jobs-per-ip N   such requests of one address, running or waiting (2)\n"
    "  --help, --version\n";

/* Parses a decimal number in [min, max] with an optional K or M (binary)
 * suffix when allow_suffix. Returns 0, or -EINVAL / -ERANGE. */
static int parse_number(const char *s, unsigned long long min, unsigned long long max,
                        int allow_suffix, unsigned long long *out)
{
    char *end;
    unsigned long long v;

    if (*s < '0' || *s > '9')
        return -EINVAL;
    errno = 0;
    v = strtoull(s, &end, 10);
    if (errno)
        return -ERANGE;
    if (allow_suffix && (*end == 'K' || *end == 'k' || *end == 'M' || *end == 'm')) {
        unsigned shift = (*end == 'K' || *end == 'k') ? 10 : 20;
        if (v > (ULLONG_MAX >> shift))
            return -ERANGE;
        v <<= shift;
        end++;
    }
    if (*end != '\0')
        return -EINVAL;
    if (v < min || v > max)
        return -ERANGE;
    *out = v;
    return 0;
}

/* Parses the value of option `name` into *out, printing why it is wrong
 * otherwise. Returns 0 or -EINVAL. */
static int option_number(const char *name, const char *s, unsigned long long min,
                         unsigned long long max, int allow_suffix, unsigned long long *out)
{
    int rc = parse_number(s, min, max, allow_suffix, out);

    if (rc == -ERANGE)
        fprintf(stderr, "zhestd: --%s %s: out of range (%llu..%llu)\n", name, s, min, max);
    else if (rc < 0)
        fprintf(stderr, "zhestd: --%s %s: not a number\n", name, s);
    return rc < 0 ? -EINVAL : 0;
}

static unsigned default_threads(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);

    return n > 4 ? (unsigned)(n > 256 ? 256 : n) : 4;
}

/* Synthesis is CPU-bound: one thread per CPU, and two at least so that
 * one long request does not hold every other one back. */
static unsigned default_workers(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);

    return n > 2 ? (unsigned)(n > 64 ? 64 : n) : 2;
}

/* Fills o from the command line. Returns 0, 1 when --help or --version
 * was answered, or -EINVAL after printing what was wrong. */
static int parse_serve_options(int argc, char **argv, struct serve_options *o)
{
    enum { O_PORT = 256, O_BIND, O_DB, O_WEB, O_SCHEMA, O_DICT, O_MAX_BODY, O_HELP, O_VERSION,
           O_COUNT /* + an index into counts */ };
    enum { C_THREADS, C_TIMEOUT, C_HEADER, C_BODY, C_WORKERS, C_QUEUE, C_JOBS_IP, C_CONNS,
           C_CONNS_IP, C_N };
    /* The options that set one unsigned field of struct http_config. */
    static const struct {
        const char *name;
        unsigned long long min, max;
        size_t offset;
    } counts[C_N] = {
        [C_THREADS] = {"threads", 1, 256, offsetof(struct http_config, threads)},
        [C_TIMEOUT] = {"timeout", 1, 3600, offsetof(struct http_config, timeout_s)},
        [C_HEADER] = {"header-timeout", 1, 3600, offsetof(struct http_config, header_s)},
        [C_BODY] = {"body-timeout", 1, 3600, offsetof(struct http_config, body_s)},
        [C_WORKERS] = {"workers", 1, 256, offsetof(struct http_config, workers)},
        [C_QUEUE] = {"queue", 0, 4096, offsetof(struct http_config, queue)},
        [C_JOBS_IP] = {"max-jobs-per-ip", 1, 4096, offsetof(struct http_config, per_ip_jobs)},
        [C_CONNS] = {"max-conns", 1, 65536, offsetof(struct http_config, conn_limit)},
        [C_CONNS_IP] = {"max-conns-per-ip", 1, 65536, offsetof(struct http_config, per_ip_limit)},
    };
    static const struct option longopts[] = {
        {"port", required_argument, NULL, O_PORT},
        {"bind", required_argument, NULL, O_BIND},
        {"db", required_argument, NULL, O_DB},
        {"web", required_argument, NULL, O_WEB},
        {"schema", required_argument, NULL, O_SCHEMA},
        {"dict", required_argument, NULL, O_DICT},
        {"max-body", required_argument, NULL, O_MAX_BODY},
        {"threads", required_argument, NULL, O_COUNT + C_THREADS},
        {"timeout", required_argument, NULL, O_COUNT + C_TIMEOUT},
        {"header-timeout", required_argument, NULL, O_COUNT + C_HEADER},
        {"body-timeout", required_argument, NULL, O_COUNT + C_BODY},
        {"workers", required_argument, NULL, O_COUNT + C_WORKERS},
        {"queue", required_argument, NULL, O_COUNT + C_QUEUE},
        {"max-jobs-per-ip", required_argument, NULL, O_COUNT + C_JOBS_IP},
        {"max-conns", required_argument, NULL, O_COUNT + C_CONNS},
        {"max-conns-per-ip", required_argument, NULL, O_COUNT + C_CONNS_IP},
        {"help", no_argument, NULL, O_HELP},
        {"version", no_argument, NULL, O_VERSION},
        {NULL, 0, NULL, 0},
    };
    unsigned long long v = 0;
    int c, rc = 0;

    *o = (struct serve_options){
        .http = {.bind = "127.0.0.1", .port = 8080, .web_root = "web",
                 .threads = default_threads(), .max_body = 1 << 20,
                 .max_upload = GLTFIN_MAX_BYTES, .timeout_s = 15,
                 .header_s = 10, .body_s = 30, .conn_limit = 512, .per_ip_limit = 32,
                 .workers = default_workers(), .queue = 16, .per_ip_jobs = 2},
        .db = "var/zhest.db",
        .schema = "schema",
        .dict = MORPH_DICT_DEFAULT,
    };
    optind = 1;
    opterr = 0;
    while (rc == 0 && (c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
        if (c >= O_COUNT && c < O_COUNT + C_N) {
            int i = c - O_COUNT;

            rc = option_number(counts[i].name, optarg, counts[i].min, counts[i].max, 0, &v);
            *(unsigned *)((char *)&o->http + counts[i].offset) = (unsigned)v;
            continue;
        }
        switch (c) {
        case O_PORT:
            rc = option_number("port", optarg, 0, 65535, 0, &v);
            o->http.port = (uint16_t)v;
            break;
        case O_BIND:
            o->http.bind = optarg;
            break;
        case O_DB:
            o->db = optarg;
            break;
        case O_WEB:
            o->http.web_root = optarg;
            break;
        case O_SCHEMA:
            o->schema = optarg;
            break;
        case O_DICT:
            o->dict = optarg;
            break;
        case O_MAX_BODY:
            rc = option_number("max-body", optarg, 1, 1ull << 30, 1, &v);
            o->http.max_body = (size_t)v;
            break;
        case O_HELP:
            fputs(serve_usage, stdout);
            return 1;
        case O_VERSION:
            puts("zhestd " ZHEST_VERSION);
            return 1;
        default:
            fprintf(stderr, "zhestd: %s: unknown option or missing value\n%s",
                    argv[optind - 1], serve_usage);
            return -EINVAL;
        }
    }
    if (rc == 0 && optind < argc) {
        fprintf(stderr, "zhestd: unexpected argument %s\n%s", argv[optind], serve_usage);
        rc = -EINVAL;
    }
    return rc;
}

/* Creates every missing folder above the file at path (mkdir -p of its
 * dirname). Returns 0 or a negative errno. */
static int make_parent_dirs(const char *path)
{
    char buf[PATH_MAX];
    size_t n = strlen(path);

    if (n >= sizeof buf)
        return -ENAMETOOLONG;
    memcpy(buf, path, n + 1);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = '\0';
        if (mkdir(buf, 0755) < 0 && errno != EEXIST)
            return -errno;
        *p = '/';
    }
    return 0;
}

/* Blocks the signals that stop the daemon, so that every thread started
 * from here on inherits the mask and only sigwait() sees them. */
static void block_stop_signals(sigset_t *set)
{
    sigemptyset(set);
    sigaddset(set, SIGINT);
    sigaddset(set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, set, NULL);
    signal(SIGPIPE, SIG_IGN);
}

static int cmd_serve(int argc, char **argv)
{
    struct serve_options o;
    struct api *api = NULL;
    struct http_server *srv = NULL;
    char err[256] = "";
    sigset_t stop;
    int sig, rc;

    rc = parse_serve_options(argc, argv, &o);
    if (rc != 0)
        return rc > 0 ? EXIT_SUCCESS : EXIT_USAGE;
    block_stop_signals(&stop);
    rc = make_parent_dirs(o.db);
    if (rc < 0) {
        fprintf(stderr, "zhestd: %s: cannot create its folder: %s\n", o.db, strerror(-rc));
        return EXIT_FAILURE;
    }
    rc = api_open(o.db, o.schema, o.dict, &api, err, sizeof err);
    if (rc < 0) {
        fprintf(stderr, "zhestd: %s: %s\n", o.db, err[0] ? err : strerror(-rc));
        return EXIT_FAILURE;
    }
    rc = http_start(&o.http, api_handle, api, &srv);
    if (rc == -EADDRINUSE) {
        fprintf(stderr, "zhestd: cannot serve on %s:%u: the port is already in use (another "
                "zhestd?); stop it or choose another --port\n", o.http.bind, (unsigned)o.http.port);
        api_free(api);
        return EXIT_FAILURE;
    }
    if (rc < 0) {
        fprintf(stderr, "zhestd: cannot serve on %s:%u (web root %s): %s\n", o.http.bind,
                (unsigned)o.http.port, o.http.web_root, strerror(-rc));
        api_free(api);
        return EXIT_FAILURE;
    }
    fprintf(stderr, "zhestd: listening on http://%s:%u\n", o.http.bind, (unsigned)http_port(srv));
    while (sigwait(&stop, &sig) != 0)
        ;
    fprintf(stderr, "zhestd: %s, stopping\n", strsignal(sig));
    http_stop(srv);
    api_free(api);
    return EXIT_SUCCESS;
}

static const char token_usage[] =
    "usage: zhestd token create NAME [--expires DAYS|YYYY-MM-DDTHH:MM:SSZ] [--db PATH] [--schema DIR]\n"
    "       zhestd token list [--db PATH]\n"
    "       zhestd token revoke ID [--db PATH]\n"
    "  create makes an API token for authoring (POST/PUT/DELETE /api/v1/signs),\n"
    "  valid for DAYS days or until the moment (UTC) if given, and prints it once\n"
    "  (only its hash is kept);\n"
    "  list shows every token's id, name, creation, expiry and last use;\n"
    "  revoke deletes one\n";

static const char clip_usage[] =
    "usage: zhestd clip import FILE.json|FILE.bvh [--name NAME] [--avatar ID] [--db PATH]\n"
    "                          [--schema DIR]\n"
    "  stores a recorded transition (Motion JSON: fps, bones, frames in degrees; or a\n"
    "  BVH motion capture, retargeted to the avatar's skeleton as by sign import)\n"
    "  and re-estimates koef, the frames per metre of formula (4), from all clips\n";

static const char sign_usage[] =
    "usage: zhestd sign import FILE.bvh --gloss G --word W [--word W2 ...] [--provenance TEXT]\n"
    "                          [--avatar ID] [--db PATH] [--schema DIR]\n"
    "       zhestd sign import FILE.sigml [--provenance TEXT] [--avatar ID] [--db PATH] [--schema DIR]\n"
    "  stores a motion capture (BVH) as a recorded sign: retargeted to the avatar's\n"
    "  skeleton, resampled to 30 fps, root translation dropped; prints the sign's id\n"
    "  or stores every <hns_sign> of a SiGML document (HamNoSys 4), its gloss as its word,\n"
    "  all or none; prints each sign's id, gloss and how many symbols were approximated\n";

static const char avatar_usage[] =
    "usage: zhestd avatar import FILE.vrm|FILE.glb [--name NAME] [--db PATH] [--schema DIR]\n"
    "  stores a VRM 1.0 or VRM 0.x humanoid (or a model.glb of zhestd) as a new avatar,\n"
    "  brought to the T-pose with its skin, and prints its id; every sign is then\n"
    "  synthesised on it from its own proportions (NAME: the file's name)\n";

#define ADMIN_MAX_WORDS 32

/* The options of the commands that work on the database, not the service. */
struct admin_options {
    const char *db, *schema, *name, *avatar, *expires, *gloss, *provenance;
    const char *words[ADMIN_MAX_WORDS];
    int nwords;
    char *const *args; /* the words after the options */
    int nargs;
};

/* Parses admin options; returns 0, 1 after --help, or -EINVAL. */
static int parse_admin_options(int argc, char **argv, const char *usage, struct admin_options *o)
{
    static const struct option longopts[] = {
        {"db", required_argument, NULL, 'd'},     {"schema", required_argument, NULL, 's'},
        {"name", required_argument, NULL, 'n'},   {"avatar", required_argument, NULL, 'a'},
        {"expires", required_argument, NULL, 'e'},
        {"gloss", required_argument, NULL, 'g'},  {"word", required_argument, NULL, 'w'},
        {"provenance", required_argument, NULL, 'p'},
        {"help", no_argument, NULL, 'h'},         {NULL, 0, NULL, 0},
    };
    int c;

    *o = (struct admin_options){.db = "var/zhest.db", .schema = "schema", .avatar = "default"};
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "", longopts, NULL)) != -1) {
        if (c == 'd')
            o->db = optarg;
        else if (c == 's')
            o->schema = optarg;
        else if (c == 'n')
            o->name = optarg;
        else if (c == 'a')
            o->avatar = optarg;
        else if (c == 'e')
            o->expires = optarg;
        else if (c == 'g')
            o->gloss = optarg;
        else if (c == 'p')
            o->provenance = optarg;
        else if (c == 'w' && o->nwords < ADMIN_MAX_WORDS)
            o->words[o->nwords++] = optarg;
        else {
            fputs(usage, c == 'h' ? stdout : stderr);
            return c == 'h' ? 1 : -EINVAL;
        }
    }
    o->args = argv + optind;
    o->nargs = argc - optind;
    return 0;
}

/* Opens (creating and migrating) the database of o. */
static int open_admin_store(const struct admin_options *o, struct store **st, char *err, size_t len)
{
    int rc = make_parent_dirs(o->db);

    return rc < 0 ? rc : store_open(o->db, o->schema, st, err, len);
}

static int print_token(void *ctx, const struct store_token *t)
{
    (void)ctx;
    printf("%lld\t%s\tcreated %s\texpires %s\tlast used %s\n", (long long)t->id, t->name,
           t->created, t->expires[0] ? t->expires : "never", t->last_used[0] ? t->last_used : "never");
    return 0;
}

/* --expires as a moment (ISO 8601 UTC, written as store compares it) into
 * out: DAYS from now, or the moment given (which may be past: the token is
 * refused from the start). Returns 0 or -EINVAL with the reason printed. */
static int expiry_option(const char *s, char out[AUTH_MOMENT_LEN])
{
    unsigned long long days;
    struct tm tm = {0};
    const char *end;

    if (!strchr(s, 'T')) {
        if (option_number("expires", s, 1, 36500, 0, &days) < 0)
            return -EINVAL;
        auth_moment((long long)days * 86400, out);
        return 0;
    }
    end = strptime(s, "%Y-%m-%dT%H:%M:%SZ", &tm);
    if (!end || *end || strftime(out, AUTH_MOMENT_LEN, "%Y-%m-%dT%H:%M:%SZ", &tm) == 0 ||
        strcmp(out, s) != 0) {
        fprintf(stderr, "zhestd: --expires %s: DAYS or a moment YYYY-MM-DDTHH:MM:SSZ (UTC)\n", s);
        return -EINVAL;
    }
    return 0;
}

/* zhestd token create NAME: the token goes to stdout, nothing else does.
 * token list, token revoke ID. */
static int cmd_token(int argc, char **argv)
{
    struct admin_options o;
    char token[AUTH_TOKEN_MAX], err[256] = "", expires[AUTH_MOMENT_LEN];
    struct store *st = NULL;
    unsigned long long n = 0;
    const char *verb;
    int rc = parse_admin_options(argc, argv, token_usage, &o);

    if (rc != 0)
        return rc > 0 ? EXIT_SUCCESS : EXIT_USAGE;
    verb = o.nargs > 0 ? o.args[0] : "";
    if (!((strcmp(verb, "create") == 0 && o.nargs == 2) || (strcmp(verb, "list") == 0 && o.nargs == 1) ||
          (strcmp(verb, "revoke") == 0 && o.nargs == 2))) {
        fputs(token_usage, stderr);
        return EXIT_USAGE;
    }
    if ((o.expires && expiry_option(o.expires, expires) < 0) ||
        (verb[0] == 'r' && option_number("revoke", o.args[1], 1, INT64_MAX, 0, &n) < 0))
        return EXIT_USAGE;
    rc = open_admin_store(&o, &st, err, sizeof err);
    if (rc == 0 && verb[0] == 'c')
        rc = auth_token_create(st, o.args[1], o.expires ? expires : NULL, token);
    else if (rc == 0 && verb[0] == 'l')
        rc = store_token_list(st, print_token, NULL);
    else if (rc == 0)
        rc = store_token_revoke(st, (int64_t)n);
    store_close(st);
    if (rc < 0) {
        fprintf(stderr, "zhestd: token: %s\n",
                rc == -EINVAL   ? "the name must be 1 to 64 characters of text"
                : rc == -ENOENT ? "no token has this id (zhestd token list shows them)"
                : err[0]        ? err
                                : strerror(-rc));
        return rc == -EINVAL || rc == -ENOENT ? EXIT_USAGE : EXIT_FAILURE;
    }
    if (verb[0] == 'c')
        printf("%s\n", token);
    return EXIT_SUCCESS;
}

/* Reads a whole file of at most max bytes; *out is malloc'd (free). */
static int read_file(const char *path, size_t max, char **out, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf = malloc(max + 1);
    size_t n = 0;
    int rc = 0;

    if (!f || !buf) {
        rc = !f ? -errno : -ENOMEM;
        goto done;
    }
    n = fread(buf, 1, max + 1, f);
    if (ferror(f))
        rc = -EIO;
    else if (n > max)
        rc = -EFBIG;
done:
    if (f)
        fclose(f);
    if (rc < 0) {
        free(buf);
        return rc;
    }
    *out = buf;
    *len = n;
    return 0;
}

/* zhestd clip import FILE (.json or .bvh): stores the clip and prints the new koef. */
static int cmd_clip(int argc, char **argv)
{
    struct admin_options o;
    struct store *st = NULL;
    struct avatar a = {0};
    json_error_t jerr;
    json_t *motion = NULL;
    char err[640] = "", *text = NULL;
    size_t len = 0;
    float koef = 0;
    int bvh, nclips = 0, rc = parse_admin_options(argc, argv, clip_usage, &o);

    if (rc != 0)
        return rc > 0 ? EXIT_SUCCESS : EXIT_USAGE;
    if (o.nargs != 2 || strcmp(o.args[0], "import") != 0) {
        fputs(clip_usage, stderr);
        return EXIT_USAGE;
    }
    bvh = strlen(o.args[1]) > 4 && strcmp(o.args[1] + strlen(o.args[1]) - 4, ".bvh") == 0;
    if (bvh && (rc = read_file(o.args[1], 64u << 20, &text, &len)) < 0) {
        fprintf(stderr, "zhestd: clip: %s: %s\n", o.args[1], strerror(-rc));
        return EXIT_USAGE;
    }
    if (!bvh && !(motion = json_load_file(o.args[1], 0, &jerr))) {
        fprintf(stderr, "zhestd: clip: %s:%d: %s\n", o.args[1], jerr.line, jerr.text);
        return EXIT_USAGE;
    }
    rc = open_admin_store(&o, &st, err, sizeof err);
    if (rc == 0 && (rc = store_avatar_get(st, o.avatar, &a)) < 0)
        snprintf(err, sizeof err, "no avatar %s (start zhestd once to make the default)", o.avatar);
    if (rc == 0)
        rc = bvh ? clip_import_bvh(st, &a, o.name ? o.name : o.args[1], text, len, err, sizeof err)
                 : clip_import(st, &a, o.name ? o.name : o.args[1], motion, err, sizeof err);
    if (rc == 0)
        rc = clip_koef(st, &a, &koef, &nclips);
    avatar_free(&a);
    store_close(st);
    json_decref(motion);
    free(text);
    if (rc < 0) {
        fprintf(stderr, "zhestd: clip: %s\n", err[0] ? err : strerror(-rc));
        return rc == -EINVAL ? EXIT_USAGE : EXIT_FAILURE;
    }
    printf("koef %.4g frames per metre, from %d recorded clip%s\n", (double)koef, nclips,
           nclips == 1 ? "" : "s");
    return EXIT_SUCCESS;
}

/* zhestd sign import FILE.sigml: prints each new sign's id and gloss. */
static int import_sigml(const struct admin_options *o, struct store *st, const struct avatar *a,
                        const char *text, size_t len)
{
    struct sigimport_result *res = malloc(sizeof(*res));
    char err[512] = "";
    int rc = res ? sigimport_file(st, a, text, len, o->args[1], o->provenance, res, err, sizeof err)
                 : -ENOMEM;

    if (rc < 0)
        fprintf(stderr, "zhestd: sign: %s: %s\n", o->args[1], err[0] ? err : strerror(-rc));
    for (int i = 0; rc == 0 && i < res->nsigns; i++)
        printf("%lld\t%s\t%d approximated\n", (long long)res->signs[i].id, res->signs[i].gloss,
               res->signs[i].napprox);
    free(res);
    return rc;
}

/* zhestd sign import FILE.bvh: prints the new sign's id. */
static int cmd_sign(int argc, char **argv)
{
    struct admin_options o;
    struct store *st = NULL;
    struct avatar a = {0};
    struct record_error rerr = {0};
    char err[256] = "", *text = NULL;
    size_t len = 0;
    int64_t id = 0;
    int sigml, rc = parse_admin_options(argc, argv, sign_usage, &o);

    if (rc != 0)
        return rc > 0 ? EXIT_SUCCESS : EXIT_USAGE;
    if (o.nargs != 2 || strcmp(o.args[0], "import") != 0) {
        fputs(sign_usage, stderr);
        return EXIT_USAGE;
    }
    rc = read_file(o.args[1], 64u << 20, &text, &len);
    if (rc < 0) {
        fprintf(stderr, "zhestd: sign: %s: %s\n", o.args[1], strerror(-rc));
        return EXIT_USAGE;
    }
    sigml = strlen(o.args[1]) > 6 && strcmp(o.args[1] + strlen(o.args[1]) - 6, ".sigml") == 0;
    if (sigml && (o.gloss || o.nwords)) {
        fputs("zhestd: sign: a SiGML file names its signs: no --gloss or --word\n", stderr);
        free(text);
        return EXIT_USAGE;
    }
    rc = open_admin_store(&o, &st, err, sizeof err);
    if (rc == 0 && (rc = store_avatar_get(st, o.avatar, &a)) < 0)
        snprintf(err, sizeof err, "no avatar %s (start zhestd once to make the default)", o.avatar);
    if (rc == 0 && sigml) {
        rc = import_sigml(&o, st, &a, text, len);
        avatar_free(&a);
        store_close(st);
        free(text);
        return rc == 0 ? EXIT_SUCCESS : rc == -EINVAL ? EXIT_USAGE : EXIT_FAILURE;
    }
    if (rc == 0) {
        struct record_sign in = {.gloss = o.gloss, .words = o.words, .nwords = o.nwords,
                                 .source = o.args[1], .note = o.provenance};

        rc = record_import(st, &a, text, len, &in, &id, &rerr);
        if (rc == -EINVAL)
            snprintf(err, sizeof err, "%s: %.200s", rerr.field, rerr.message);
    }
    avatar_free(&a);
    store_close(st);
    free(text);
    if (rc < 0) {
        fprintf(stderr, "zhestd: sign: %s\n", err[0] ? err : strerror(-rc));
        return rc == -EINVAL ? EXIT_USAGE : EXIT_FAILURE;
    }
    printf("%lld\n", (long long)id);
    return EXIT_SUCCESS;
}

/* The name of a file without its folder and extension, into out. */
static void file_stem(const char *path, char *out, size_t len)
{
    const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    const char *dot = strrchr(base, '.');

    snprintf(out, len, "%.*s", (int)(dot && dot > base ? (size_t)(dot - base) : strlen(base)), base);
}

/* zhestd avatar import FILE: prints the new avatar's id. */
static int cmd_avatar(int argc, char **argv)
{
    struct admin_options o;
    struct store *st = NULL;
    struct avatar a = {0};
    struct gltf_fault f = {0};
    char err[256] = "", stem[AVATAR_NAME_MAX], *data = NULL;
    size_t len = 0;
    int rc = parse_admin_options(argc, argv, avatar_usage, &o);

    if (rc != 0)
        return rc > 0 ? EXIT_SUCCESS : EXIT_USAGE;
    if (o.nargs != 2 || strcmp(o.args[0], "import") != 0) {
        fputs(avatar_usage, stderr);
        return EXIT_USAGE;
    }
    rc = read_file(o.args[1], GLTFIN_MAX_BYTES, &data, &len);
    if (rc < 0) {
        fprintf(stderr, "zhestd: avatar: %s: %s\n", o.args[1],
                rc == -EFBIG ? "larger than 64 MiB" : strerror(-rc));
        return EXIT_USAGE;
    }
    file_stem(o.args[1], stem, sizeof(stem));
    rc = open_admin_store(&o, &st, err, sizeof err);
    if (rc == 0)
        rc = avatarin_import(st, (const uint8_t *)data, len, o.name ? o.name : stem, &a, &f);
    store_close(st);
    free(data);
    if (rc < 0) {
        if (f.field[0])
            fprintf(stderr, "zhestd: avatar: %s: %s: %s\n", o.args[1], f.field, f.message);
        else
            fprintf(stderr, "zhestd: avatar: %s\n", err[0] ? err : strerror(-rc));
        return rc == -EINVAL || rc == -EFBIG || rc == -ENOSPC ? EXIT_USAGE : EXIT_FAILURE;
    }
    printf("%s\n", a.id);
    avatar_free(&a);
    return EXIT_SUCCESS;
}

int main(int argc, char **argv)
{
    static const struct command commands[] = {
        {"serve", cmd_serve, "run the HTTP service (the default)"},
        {"token", cmd_token, "create, list or revoke API tokens for authoring"},
        {"clip", cmd_clip, "import a recorded transition; re-estimates koef"},
        {"sign", cmd_sign, "import a recorded sign (BVH) or the signs of a SiGML document"},
        {"avatar", cmd_avatar, "import a VRM or glTF humanoid as an avatar"},
    };

    /* The first word names a subcommand unless it is an option. */
    if (argc > 1 && argv[1][0] != '-') {
        for (size_t i = 0; i < sizeof commands / sizeof *commands; i++)
            if (strcmp(argv[1], commands[i].name) == 0)
                return commands[i].run(argc - 1, argv + 1);
        fprintf(stderr, "zhestd: unknown command %s; commands:\n", argv[1]);
        for (size_t i = 0; i < sizeof commands / sizeof *commands; i++)
            fprintf(stderr, "  %-8s %s\n", commands[i].name, commands[i].summary);
        return EXIT_USAGE;
    }
    return cmd_serve(argc, argv);
}
