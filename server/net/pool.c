/* pool: bounded worker threads with a per-client share (see pool.h).
 *
 * One mutex guards the queue and the per-client counts; a client's count
 * covers its jobs from pool_submit until they return, so a client cannot
 * hold more places by being slow. */
#include "net/pool.h"

#include <errno.h>
#include <pthread.h>
#include <stdlib.h>

struct job {
    struct job *next;
    pool_fn fn;
    void *arg;
    uint32_t client;
};

struct share {
    uint32_t client;
    unsigned jobs; /* 0: the slot is free */
};

struct pool {
    pthread_mutex_t lock;
    pthread_cond_t ready;
    struct job *head, *tail;
    unsigned threads, started, capacity, per_client, load;
    int stopping;
    struct share *shares; /* capacity slots: at most that many clients hold jobs */
    pthread_t tid[];
};

/* The share of client, or a free slot for it; NULL when none is left
 * (cannot happen while load < capacity). Called with the lock held. */
static struct share *share_of(struct pool *p, uint32_t client)
{
    struct share *free_slot = NULL;

    for (unsigned i = 0; i < p->capacity; i++) {
        if (p->shares[i].jobs && p->shares[i].client == client)
            return &p->shares[i];
        if (!p->shares[i].jobs && !free_slot)
            free_slot = &p->shares[i];
    }
    if (free_slot)
        free_slot->client = client;
    return free_slot;
}

static void *worker(void *arg)
{
    struct pool *p = arg;

    pthread_mutex_lock(&p->lock);
    for (;;) {
        while (!p->head && !p->stopping)
            pthread_cond_wait(&p->ready, &p->lock);
        struct job *j = p->head;
        if (!j)
            break; /* stopping and nothing left */
        p->head = j->next;
        if (!p->head)
            p->tail = NULL;
        pthread_mutex_unlock(&p->lock);
        j->fn(j->arg);
        pthread_mutex_lock(&p->lock);
        share_of(p, j->client)->jobs--;
        p->load--;
        free(j);
    }
    pthread_mutex_unlock(&p->lock);
    return NULL;
}

int pool_new(unsigned threads, unsigned queue, unsigned per_client, struct pool **out)
{
    struct pool *p;
    int rc = 0;

    if (threads == 0 || per_client == 0)
        return -EINVAL;
    p = calloc(1, sizeof *p + threads * sizeof(pthread_t));
    if (!p)
        return -ENOMEM;
    p->threads = threads;
    p->capacity = threads + queue;
    p->per_client = per_client;
    p->shares = calloc(p->capacity, sizeof *p->shares);
    pthread_mutex_init(&p->lock, NULL);
    pthread_cond_init(&p->ready, NULL);
    if (!p->shares)
        rc = -ENOMEM;
    for (; rc == 0 && p->started < threads; p->started++)
        rc = -pthread_create(&p->tid[p->started], NULL, worker, p);
    if (rc < 0) {
        pool_free(p);
        return rc;
    }
    *out = p;
    return 0;
}

int pool_submit(struct pool *p, uint32_t client, pool_fn fn, void *arg)
{
    struct job *j = malloc(sizeof *j);
    struct share *sh;
    int rc = 0;

    if (!j)
        return -ENOMEM;
    *j = (struct job){.fn = fn, .arg = arg, .client = client};
    pthread_mutex_lock(&p->lock);
    if (p->stopping)
        rc = -ESHUTDOWN;
    else if (p->load >= p->capacity || !(sh = share_of(p, client)) || sh->jobs >= p->per_client)
        rc = -EBUSY;
    if (rc == 0) {
        sh->jobs++;
        p->load++;
        if (p->tail)
            p->tail->next = j;
        else
            p->head = j;
        p->tail = j;
        pthread_cond_signal(&p->ready);
    }
    pthread_mutex_unlock(&p->lock);
    if (rc < 0)
        free(j);
    return rc;
}

unsigned pool_load(struct pool *p)
{
    pthread_mutex_lock(&p->lock);
    unsigned n = p->load;
    pthread_mutex_unlock(&p->lock);
    return n;
}

void pool_free(struct pool *p)
{
    if (!p)
        return;
    pthread_mutex_lock(&p->lock);
    p->stopping = 1;
    pthread_cond_broadcast(&p->ready);
    pthread_mutex_unlock(&p->lock);
    for (unsigned i = 0; i < p->started; i++)
        pthread_join(p->tid[i], NULL);
    pthread_cond_destroy(&p->ready);
    pthread_mutex_destroy(&p->lock);
    free(p->shares);
    free(p);
}
