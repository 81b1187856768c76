/* record: recorded signs. A BVH motion capture is retargeted to an
 * avatar's skeleton (formats/retarget.h) and stored as a dictionary entry
 * whose hand-keyed states are its frames, one key per frame at 30 fps, so
 * that it plays, mirrors for left-handers and joins sentences as every
 * entry does. Bones the recording does not move (fingers a rig lacks) are
 * left out of the keys and keep the neutral posture. The provenance starts
 * with "recorded:" and says from what. */
#ifndef ZHEST_RECORD_H
#define ZHEST_RECORD_H

#include <stddef.h>
#include <stdint.h>

#include "model/avatar.h"
#include "store/store.h"

/* A sign is at most this many frames long (the key states one entry takes). */
#define RECORD_MAX_FRAMES 1000

struct record_sign {
    const char *gloss;
    const char *const *words;
    int nwords;
    const char *source; /* where the recording came from (a file name) */
    const char *note;   /* who recorded it, or NULL */
};

/* What was wrong: the field ("gloss", "words[1]", "provenance", "bvh")
 * and why. */
struct record_error {
    char field[32];
    char message[640];
};

/* Parses BVH text (len bytes), retargets it to avatar a's skeleton and
 * stores it as a new sign of kind "sign"; *id gets its id. One
 * transaction: nothing is written on failure. Returns 0, -EINVAL with
 * *err filled (bad fields, not BVH, joints that do not map, longer than
 * RECORD_MAX_FRAMES), -ENOMEM, or the store's error. */
int record_import(struct store *st, const struct avatar *a, const char *text, size_t len,
                  const struct record_sign *in, int64_t *id, struct record_error *err);

#endif
