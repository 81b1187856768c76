/* conns: every open connection with the moment its current request began,
 * and a thread that closes those whose request does not arrive in time.
 * libmicrohttpd's own timeout only closes idle connections: a client that
 * sends a byte every few seconds would otherwise hold its place for ever.
 *
 * A connection waits for its headers (from its opening, or from the end of
 * its previous answer) at most header_s seconds, then for its body at most
 * body_s; while its answer is being made and sent there is no deadline.
 * When more than three quarters of the budget is open, the header deadline
 * drops to pressure_s, so that slow clients make room for fresh ones. A
 * late connection gets a 408 in the JSON error shape and is shut down; one
 * that had an answer already is shut down without it (see reap). */
#ifndef ZHEST_CONNS_H
#define ZHEST_CONNS_H

#include <stdint.h>

struct conns_config {
    unsigned header_s, body_s, pressure_s;
    unsigned budget; /* the connection limit the pressure is measured against */
};

enum conn_phase { CONN_HEADERS, CONN_BODY, CONN_BUSY };

struct conns;
struct conn_track;

/* Starts the watching thread. On success *out is the caller's (conns_free).
 * Returns 0 or a negative errno. */
int conns_new(const struct conns_config *cfg, struct conns **out);

/* Tracks the connection on socket fd from client ip (copied), in phase
 * CONN_HEADERS from now. On success *out belongs to c until conns_remove.
 * Returns 0 or -ENOMEM. */
int conns_add(struct conns *c, int fd, const char *ip, struct conn_track **out);

/* Notes that a request of t was written to the access log. */
void conns_logged(struct conn_track *t);

/* Forgets t; call before its socket is closed. A connection that closes
 * with nothing logged (a request line MHD could not parse, a version it
 * refused) gets an access-log line of its own here, with `status`, the
 * answer MHD sent by itself (0: none, or not known). */
void conns_remove(struct conns *c, struct conn_track *t, unsigned status);

/* Moves t to phase ph, starting its clock again. */
void conns_phase(struct conn_track *t, enum conn_phase ph);

/* Connections open now. */
unsigned conns_count(struct conns *c);

/* Stops the thread and frees c (every connection must be removed). */
void conns_free(struct conns *c);

#endif
