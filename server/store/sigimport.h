/* sigimport: the signs of a SiGML document stored as dictionary entries
 * (zhestd sign import FILE.sigml): each <hns_sign> read into the notation
 * (notation/sigml.h), checked by synthesising it on an avatar, and all of
 * them inserted in one transaction, or none. An entry's word is its gloss
 * case-folded; its provenance says from which file and sign it came and
 * what was approximated. */
#ifndef ZHEST_SIGIMPORT_H
#define ZHEST_SIGIMPORT_H

#include <stddef.h>
#include <stdint.h>

#include "model/avatar.h"
#include "notation/sigml.h"
#include "store/store.h"

/* One imported sign: its new id, its gloss and how many of its symbols
 * were approximated. */
struct sigimport_sign {
    int64_t id;
    char gloss[SIGML_GLOSS_MAX];
    int napprox;
};

struct sigimport_result {
    int nsigns;
    struct sigimport_sign signs[SIGML_MAX_SIGNS];
};

/* Imports the SiGML text (len bytes) from file `source` with avatar a,
 * note (who and from what, or NULL) added to each provenance. On -EINVAL
 * err (errlen bytes) names the sign by number and gloss and what is wrong;
 * nothing is written then. Returns 0, -EINVAL, -ENOMEM or the store's
 * error. */
int sigimport_file(struct store *st, const struct avatar *a, const char *text, size_t len,
                   const char *source, const char *note, struct sigimport_result *res, char *err,
                   size_t errlen);

#endif
