/* inv: the inventory document (schema/seed/inventory.json) in memory: every
 * set of paper §4 with its labels, checked against the ids of phon.c, and
 * the named handshapes resolved to hand_shape values for synthesis. */
#ifndef ZHEST_INV_H
#define ZHEST_INV_H

#include <stddef.h>

#include <jansson.h>

#include "notation/handshape.h"

#define INV_ID_MAX 32

struct inv_shape {
    char id[INV_ID_MAX];
    struct handshape shape;
};

struct inventory {
    json_t *doc; /* the whole document, as GET /api/v1/inventory serves it */
    int nshapes;
    struct inv_shape *shapes;
};

/* Checks doc and builds *inv from it, taking a reference to doc. Every set
 * of phon.c must be there with the same ids in the same order, each member
 * with non-empty "uk" and "en" labels; every handshape must use known ids
 * for all four fingers. On failure err says where. On success *inv owns its
 * memory (inv_free). Returns 0, -EINVAL or -ENOMEM. */
int inv_load(json_t *doc, struct inventory *inv, char *err, size_t errlen);

/* The handshape named id, or NULL. */
const struct handshape *inv_shape(const struct inventory *inv, const char *id);

/* Resolves an explicit shape {"fingers": {...}, "mutual", "thumb"} (fingers
 * left out are "pressed", mutual "together", thumb "side"). On failure err
 * names the field below `path`. Returns 0 or -EINVAL. */
int inv_explicit_shape(const json_t *j, const char *path, struct handshape *out, char *err,
                       size_t errlen);

void inv_free(struct inventory *inv);

#endif
