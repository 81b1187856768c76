/* tmpdb: for the unit tests, a database in a fresh temporary folder (schema
 * applied, nothing seeded), signs added to it, and its removal. Include
 * after cmocka.h. */
#ifndef ZHEST_TMPDB_H
#define ZHEST_TMPDB_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "store/store.h"

struct tmpdb {
    char dir[64];
    char path[128];
};

/* Creates the folder and opens the database in it; 0 or -1. */
static inline int tmpdb_open(struct tmpdb *t, struct store **st)
{
    char err[256] = "";

    snprintf(t->dir, sizeof(t->dir), "/tmp/zhest-unit-XXXXXX");
    if (!mkdtemp(t->dir))
        return -1;
    snprintf(t->path, sizeof(t->path), "%s/t.db", t->dir);
    if (store_open(t->path, "schema", st, err, sizeof(err)) < 0) {
        fprintf(stderr, "store_open: %s\n", err);
        return -1;
    }
    return 0;
}

/* Removes the database (with its WAL files) and the folder. */
static inline void tmpdb_remove(struct tmpdb *t)
{
    char p[160];

    for (const char *suffix = "", *next[] = {"-wal", "-shm", NULL}, **s = next; ; suffix = *s++) {
        snprintf(p, sizeof(p), "%s%s", t->path, suffix);
        unlink(p);
        if (!*s)
            break;
    }
    rmdir(t->dir);
}

/* Inserts a sign with one word; returns its id. */
static inline int64_t tmpdb_add_sign(struct store *st, const char *gloss, const char *word,
                                     const char *kind)
{
    struct store_sign s = {.nwords = 1, .words = {(char *)word}, .provenance = "test"};
    int64_t id = 0;

    snprintf(s.gloss, sizeof(s.gloss), "%s", gloss);
    snprintf(s.kind, sizeof(s.kind), "%s", kind);
    assert_int_equal(store_sign_insert(st, &s, &id), 0);
    return id;
}

#endif
