/* hamnosys_map: HamNoSys 4 to zhest's notation (schema/NOTATION.md) and
 * back. Reading maps what has a counterpart and lists what it had to
 * approximate; writing gives the HamNoSys of a native description. */
#ifndef ZHEST_HAMNOSYS_MAP_H
#define ZHEST_HAMNOSYS_MAP_H

#include <stddef.h>

#include <jansson.h>

#include "notation/hamnosys.h"
#include "notation/inv.h"

#define HNSMAP_MAX 2048 /* bytes of one sign's HamNoSys, UTF-8 */

/* Non-manual parts of a sign that SiGML carries beside the symbols
 * (hamnosys_nonmanual): face segment ids and a head movement, or NULL. */
struct hnsmap_face {
    const char *brows, *eyes, *mouth, *head;
};

/* Maps the parsed sign to a native description (*desc, new reference, the
 * caller's) and appends to `notes` one {"position", "symbol", "became"} per
 * approximated symbol. face may be NULL. On failure err says where.
 * Returns 0, -EINVAL or -ENOMEM. */
int hnsmap_read(const struct hns_ast *ast, const struct hnsmap_face *face,
                const struct inventory *inv, json_t **desc, json_t *notes, struct hns_error *err);

/* Parses and maps a HamNoSys string in one step (hns_parse, then
 * hnsmap_read). */
int hnsmap_read_string(const char *s, size_t len, const struct hnsmap_face *face,
                       const struct inventory *inv, json_t **desc, json_t *notes,
                       struct hns_error *err);

/* Writes the HamNoSys of description desc (valid for desc_parse) into buf
 * (len bytes, NUL-terminated) and its face and head (of the first phase
 * that has them) into *face (pointers into desc; may be NULL). Appends to
 * notes one {"field", "became"} per field HamNoSys cannot carry exactly.
 * Returns 0, -EINVAL (not a description this writer knows) or -ENOSPC. */
int hnsmap_write(const json_t *desc, const struct inventory *inv, char *buf, size_t len,
                 struct hnsmap_face *face, json_t *notes);

#endif
