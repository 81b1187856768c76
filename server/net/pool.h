/* pool: a few threads for the costly requests (synthesis, sentences not in
 * the cache), so that the HTTP threads stay free for /health, static files
 * and cached answers. Bounded: at most `threads` jobs run and `queue` more
 * wait, and one client address holds at most `per_client` of those places;
 * past either bound a job is refused at once (the caller answers 503). */
#ifndef ZHEST_POOL_H
#define ZHEST_POOL_H

#include <stdint.h>

struct pool;

typedef void (*pool_fn)(void *job);

/* Starts the threads. On success *out is the caller's (pool_free).
 * Returns 0, -EINVAL for a zero bound, or a negative errno. */
int pool_new(unsigned threads, unsigned queue, unsigned per_client, struct pool **out);

/* Queues fn(job) on behalf of client (an IPv4 address). Returns 0 (fn will
 * run exactly once, on a pool thread), -EBUSY when the pool or this
 * client's share is full, -ESHUTDOWN once pool_free has begun. */
int pool_submit(struct pool *p, uint32_t client, pool_fn fn, void *job);

/* Jobs running or waiting now (for the tests and the log). */
unsigned pool_load(struct pool *p);

/* Runs every job already queued, stops the threads and frees p. NULL is
 * fine. */
void pool_free(struct pool *p);

#endif
