/* conns: request deadlines (see conns.h).
 *
 * Each connection's phase and the moment it began share one atomic word,
 * so the HTTP threads never take the lock on the way of a request; the
 * lock guards the list only, and is held while a late socket is shut
 * down, so that the socket cannot be closed and its number reused in
 * between (MHD tells us of the close before it closes). */
#include "net/conns.h"

#include <errno.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>

#include "net/logline.h"

#define TICK_MS 250
#define PHASE_BITS 2

struct conn_track {
    struct conn_track *prev, *next;
    int fd;
    int late; /* shut down already */
    uint64_t opened; /* ms */
    atomic_int logged; /* a request of it is in the access log */
    _Atomic uint64_t stamp; /* (ms << PHASE_BITS) | phase */
    char ip[48];
};

struct conns {
    struct conns_config cfg;
    pthread_mutex_t lock;
    pthread_cond_t wake;
    struct conn_track *head;
    unsigned count;
    int stopping;
    pthread_t tid;
    char late[256]; /* the whole 408 answer */
    size_t late_len;
};

#define LATE_BODY \
    "{\"error\":{\"code\":\"request_timeout\",\"message\":\"the request did not arrive in time\"}}"

static uint64_t now_ms(void)
{
    struct timespec ts;

    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000u + (uint64_t)ts.tv_nsec / 1000000u;
}

void conns_phase(struct conn_track *t, enum conn_phase ph)
{
    atomic_store(&t->stamp, now_ms() << PHASE_BITS | (uint64_t)ph);
}

/* Shuts down every connection past its deadline. Called with the lock. */
static void reap(struct conns *c)
{
    uint64_t now = now_ms();
    unsigned header_s = c->count * 4 > c->cfg.budget * 3 ? c->cfg.pressure_s : c->cfg.header_s;

    for (struct conn_track *t = c->head; t; t = t->next) {
        uint64_t stamp = atomic_load(&t->stamp), since = stamp >> PHASE_BITS;
        enum conn_phase ph = (enum conn_phase)(stamp & ((1u << PHASE_BITS) - 1));
        unsigned limit_s = ph == CONN_HEADERS ? header_s : ph == CONN_BODY ? c->cfg.body_s : 0;

        if (t->late || !limit_s || now - since < (uint64_t)limit_s * 1000u)
            continue;
        t->late = 1;
        /* After an answer the connection is closed without a 408: a client
         * reusing it may have sent its next request just now, and would
         * take the 408 for that request's answer. Nothing else writes while
         * a request is still arriving. */
        int idle = ph == CONN_HEADERS && atomic_load(&t->logged);
        if (!idle && send(t->fd, c->late, c->late_len, MSG_NOSIGNAL | MSG_DONTWAIT) < 0)
            (void)0; /* the client is gone: the shutdown below is all there is to do */
        shutdown(t->fd, SHUT_RDWR);
        logline("%s \"-\" %d 0 %.1fms (%s in %us)", t->ip, idle ? 0 : 408, (double)(now - since),
                idle ? "no next request after the answer" : ph == CONN_HEADERS ? "the request did not arrive"
                                                                            : "the body did not arrive",
                limit_s);
    }
}

static void *watch(void *arg)
{
    struct conns *c = arg;
    struct timespec until;

    pthread_mutex_lock(&c->lock);
    while (!c->stopping) {
        clock_gettime(CLOCK_REALTIME, &until);
        until.tv_nsec += TICK_MS * 1000000L;
        if (until.tv_nsec >= 1000000000L) {
            until.tv_sec++;
            until.tv_nsec -= 1000000000L;
        }
        pthread_cond_timedwait(&c->wake, &c->lock, &until);
        reap(c);
    }
    pthread_mutex_unlock(&c->lock);
    return NULL;
}

int conns_new(const struct conns_config *cfg, struct conns **out)
{
    struct conns *c = calloc(1, sizeof *c);
    int rc;

    if (!c)
        return -ENOMEM;
    c->cfg = *cfg;
    c->late_len = (size_t)snprintf(c->late, sizeof c->late,
                                   "HTTP/1.1 408 Request Timeout\r\n"
                                   "Content-Type: application/json; charset=utf-8\r\n"
                                   "Cache-Control: no-store\r\nConnection: close\r\n"
                                   "Content-Length: %zu\r\n\r\n%s",
                                   strlen(LATE_BODY), LATE_BODY);
    pthread_mutex_init(&c->lock, NULL);
    pthread_cond_init(&c->wake, NULL);
    rc = -pthread_create(&c->tid, NULL, watch, c);
    if (rc < 0) {
        pthread_cond_destroy(&c->wake);
        pthread_mutex_destroy(&c->lock);
        free(c);
        return rc;
    }
    *out = c;
    return 0;
}

int conns_add(struct conns *c, int fd, const char *ip, struct conn_track **out)
{
    struct conn_track *t = calloc(1, sizeof *t);

    if (!t)
        return -ENOMEM;
    t->fd = fd;
    t->opened = now_ms();
    snprintf(t->ip, sizeof t->ip, "%s", ip);
    conns_phase(t, CONN_HEADERS);
    pthread_mutex_lock(&c->lock);
    t->next = c->head;
    if (c->head)
        c->head->prev = t;
    c->head = t;
    c->count++;
    pthread_mutex_unlock(&c->lock);
    *out = t;
    return 0;
}

void conns_logged(struct conn_track *t)
{
    atomic_store(&t->logged, 1);
}

void conns_remove(struct conns *c, struct conn_track *t, unsigned status)
{
    if (!t->late && !atomic_load(&t->logged))
        logline("%s \"-\" %u 0 %.1fms (closed without a request that could be read%s)", t->ip,
                status, (double)(now_ms() - t->opened),
                status ? "; libmicrohttpd answered it" : "");
    pthread_mutex_lock(&c->lock);
    if (t->prev)
        t->prev->next = t->next;
    else
        c->head = t->next;
    if (t->next)
        t->next->prev = t->prev;
    c->count--;
    pthread_mutex_unlock(&c->lock);
    free(t);
}

unsigned conns_count(struct conns *c)
{
    pthread_mutex_lock(&c->lock);
    unsigned n = c->count;
    pthread_mutex_unlock(&c->lock);
    return n;
}

void conns_free(struct conns *c)
{
    if (!c)
        return;
    pthread_mutex_lock(&c->lock);
    c->stopping = 1;
    pthread_cond_signal(&c->wake);
    pthread_mutex_unlock(&c->lock);
    pthread_join(c->tid, NULL);
    pthread_cond_destroy(&c->wake);
    pthread_mutex_destroy(&c->lock);
    free(c);
}
