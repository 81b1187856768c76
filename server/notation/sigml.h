/* sigml: SiGML documents of HamNoSys signs (<sigml><hns_sign gloss=..>
 * with <hamnosys_manual> symbols by name and <hamnosys_nonmanual> tiers),
 * read into symbol sequences and the face, and written back. */
#ifndef ZHEST_SIGML_H
#define ZHEST_SIGML_H

#include <stddef.h>

#include <jansson.h>

#include "notation/hamnosys.h"
#include "notation/hamnosys_map.h"

#define SIGML_MAX_SIGNS 100
#define SIGML_GLOSS_MAX 128

struct sigml_sign {
    char gloss[SIGML_GLOSS_MAX];
    int nsyms;
    int syms[HNS_MAX_SYMBOLS];
    struct hnsmap_face face; /* static ids (phon.c's), or NULL */
    json_t *notes;           /* non-manual tags left out: {"position": -1, "symbol", "became"} */
};

struct sigml_doc {
    int nsigns;
    struct sigml_sign *signs;
};

/* Reads the SiGML text xml (len bytes). On failure err says what and on
 * which line. On success *doc owns its memory (sigml_free). Returns 0,
 * -EINVAL or -ENOMEM. */
int sigml_parse(const char *xml, size_t len, struct sigml_doc *doc, char *err, size_t errlen);

void sigml_free(struct sigml_doc *doc);

/* What doc says, as one text (malloc'd into *out, the caller frees): each
 * sign's gloss, symbols, face and left-out non-manual tags. Two documents
 * that differ only in what a reader ignores (spacing, attribute order,
 * comments, the XML declaration, character references, unknown
 * attributes) give the same text, so that answers are keyed on it.
 * Returns 0 or -ENOMEM. */
int sigml_canonical(const struct sigml_doc *doc, char **out);

/* Parses and maps sign s to a native description (*desc, the caller's),
 * appending its non-manual notes and the approximations to notes. Returns
 * 0, -EINVAL (err says where) or -ENOMEM. */
int sigml_sign_description(const struct sigml_sign *s, const struct inventory *inv, json_t **desc,
                           json_t *notes, struct hns_error *err);

/* Appends one <hns_sign> of gloss with the HamNoSys string hns (UTF-8) and
 * the face to the string *out (malloc'd; *out may be NULL to start). The
 * caller adds <sigml> around the signs (sigml_wrap). Returns 0, -EINVAL or
 * -ENOMEM. */
int sigml_append_sign(char **out, const char *gloss, const char *hns, const struct hnsmap_face *face);

/* Wraps the signs written so far in <sigml> ... </sigml>. */
int sigml_wrap(char **out);

#endif
