/* seed: fills a new database with the default avatar and the seed lexicon
 * (schema/seed/signs.json), with every sign's motion on every avatar. */
#ifndef ZHEST_SEED_H
#define ZHEST_SEED_H

#include <stddef.h>

#include "store/store.h"

/* Seeds what is missing: the built-in avatars (model/avatar.h) the store
 * lacks, the lexicon when there is no sign. All of it in one transaction, so a failed
 * seed leaves the database as it was. Returns 0 or a negative error code
 * with a message in err. */
int seed_load(struct store *st, const char *schema_dir, char *err, size_t errlen);

#endif
