/* store: the SQLite database. One `struct store` is one connection, used by
 * one thread at a time; every worker thread opens its own. Statements are
 * prepared once per connection and reused. Writes go through
 * store_begin / store_commit (BEGIN IMMEDIATE) so that nothing is ever half
 * written. */
#ifndef ZHEST_STORE_H
#define ZHEST_STORE_H

#include <stddef.h>
#include <stdint.h>

#include <jansson.h>

#include "model/avatar.h"
#include "model/motion.h"

#define STORE_GLOSS_MAX 257 /* 64 characters of up to 4 bytes */
#define STORE_KIND_MAX 16
#define STORE_MAX_WORDS 32

struct store;

/* A dictionary entry. Strings are owned by the struct (store_sign_clear). */
struct store_sign {
    int64_t id;
    char gloss[STORE_GLOSS_MAX];
    char kind[STORE_KIND_MAX]; /* letter, sign or posture */
    int nwords;
    char *words[STORE_MAX_WORDS];
    char *description; /* formal notation, JSON text, or NULL */
    char *keys;        /* hand-keyed key states, JSON text, or NULL */
    char *provenance;    /* in English */
    char *provenance_uk; /* in Ukrainian, "" when there is none */
    int verified;
    int demo;
    int revision;
};

/* Opens the database at path, creating it when missing, and brings the
 * schema up to date from the numbered NNN_*.sql files in schema_dir
 * (PRAGMA user_version counts the ones applied). WAL, synchronous=FULL,
 * foreign keys on. On success *out is owned by the caller (store_close).
 * Returns 0 or a negative error code with a message in err. */
int store_open(const char *path, const char *schema_dir, struct store **out, char *err,
               size_t errlen);

/* Opens another connection to a database store_open already prepared. */
int store_connect(const char *path, struct store **out);

void store_close(struct store *st);

int store_begin(struct store *st);    /* BEGIN IMMEDIATE */
int store_commit(struct store *st);
void store_rollback(struct store *st);

/* The schema version (PRAGMA user_version) and row counts. */
int store_version(struct store *st, int *version);
int store_count_signs(struct store *st, int *n);
int store_count_avatars(struct store *st, int *n);

/* Inserts or replaces an avatar. */
int store_avatar_put(struct store *st, const struct avatar *a);

/* Loads avatar `id` into *a, which then owns its arrays (avatar_free).
 * Returns 0, -ENOENT or a negative error code. */
int store_avatar_get(struct store *st, const char *id, struct avatar *a);

/* The ids of all avatars, in id order, at most max. */
int store_avatar_ids(struct store *st, char (*ids)[AVATAR_ID_MAX], int max, int *n);

/* Inserts sign (ignoring sign->id) with its words; *id gets the new id. */
int store_sign_insert(struct store *st, const struct store_sign *sign, int64_t *id);

/* Loads sign `id` into *sign (store_sign_clear). Returns 0, -ENOENT or < 0. */
int store_sign_get(struct store *st, int64_t id, struct store_sign *sign);

void store_sign_clear(struct store_sign *sign);

/* The id of the neutral posture: the first sign of kind "posture". */
int store_posture_id(struct store *st, int64_t *id);

/* The sign for a case-folded word or phrase (letter: only a letter of the
 * fingerspelling alphabet). Returns 0, -ENOENT or < 0. */
int store_word_sign(struct store *st, const char *folded, int letter, int64_t *id);

/* A sign (not the posture) for a phrase whose first word is the
 * case-folded `word`, so that a text need not try the phrases of a word
 * that begins none. Returns 0, -ENOENT or < 0. */
int store_phrase_head(struct store *st, const char *word, int64_t *id);

/* Dictionary search: the signs one of whose words or whose gloss starts
 * with the already case-folded `prefix` ("" for all) or is one of the
 * case-folded exact[0..nexact) (the query's lemmas), in gloss order. Calls
 * fn for each of at most `limit` results after `offset`; *total gets the
 * number of matches. fn's sign is valid during the call only. */
typedef int (*store_sign_fn)(void *ctx, const struct store_sign *sign);
int store_sign_search(struct store *st, const char *prefix, const char *const *exact, int nexact,
                      int limit, int offset, int *total, store_sign_fn fn, void *ctx);

/* Stores the motion (key states and frames) of a sign on an avatar, at the
 * revisions it was made from. */
int store_motion_put(struct store *st, int64_t sign_id, int sign_revision, const char *avatar_id,
                     int avatar_revision, const struct motion *m);

/* Loads the stored motion of a sign on an avatar into *m (motion_free).
 * Returns 0 or -ENOENT when there is none for the current revisions. */
int store_motion_get(struct store *st, int64_t sign_id, const char *avatar_id, struct motion *m);

/* A setting's value, copied into buf. Returns 0 or -ENOENT. */
int store_setting_get(struct store *st, const char *key, char *buf, size_t len);
int store_setting_put(struct store *st, const char *key, const char *value);

/* Stores a token's name and SHA-256 hash (AUTH_HASH_LEN bytes), valid
 * until `expires` (ISO 8601 UTC, "YYYY-MM-DDTHH:MM:SSZ"; NULL: never). */
int store_token_put(struct store *st, const char *name, const uint8_t *hash, const char *expires);

/* Calls fn with the id and hash of every token, and whether it has expired. */
typedef int (*store_hash_fn)(void *ctx, int64_t id, const uint8_t *hash, int expired);
int store_token_each(struct store *st, store_hash_fn fn, void *ctx);

/* Records that token id was used now. */
int store_token_used(struct store *st, int64_t id);

/* A token as `zhestd token list` shows it (times ISO 8601 UTC, "" when
 * none). */
struct store_token {
    int64_t id;
    char name[260];
    char created[32], expires[32], last_used[32];
};
typedef int (*store_token_fn)(void *ctx, const struct store_token *t);

/* Calls fn with every token, expired ones too, by id. */
int store_token_list(struct store *st, store_token_fn fn, void *ctx);

/* Deletes token id. Returns 0, -ENOENT or -EIO. */
int store_token_revoke(struct store *st, int64_t id);

/* The sign created under an Idempotency-Key, and the SHA-256 of the body
 * that created it. Returns 0, -ENOENT or -EIO. */
int store_idem_get(struct store *st, const char *key, int64_t *sign_id, uint8_t body_sha[32]);

/* Keeps key -> sign_id (in the transaction that creates the sign). */
int store_idem_put(struct store *st, const char *key, const uint8_t body_sha[32], int64_t sign_id);

/* Replaces sign id's fields and words (sign->id is ignored) and moves its
 * revision on; *revision gets the new one. Returns 0, -ENOENT or < 0. */
int store_sign_update(struct store *st, int64_t id, const struct store_sign *sign, int *revision);

/* Deletes sign id with its words and motions. Returns 0, -ENOENT or < 0. */
int store_sign_delete(struct store *st, int64_t id);

/* Stores a recorded clip (m->fps, nbones, nframes, frames) for an avatar. */
int store_clip_put(struct store *st, const char *name, const char *avatar_id,
                   const struct motion *m);

/* Every recorded clip of an avatar: *out (malloc'd, owned by the caller:
 * motion_free each, then free) holds *n clips with fps, nbones, nframes and
 * frames. Returns 0 or < 0. */
int store_clips_get(struct store *st, const char *avatar_id, struct motion **out, int *n);

/* Stores the inventory document ({"sets": {name: [members]}, "handshapes":
 * [...]}) member by member, replacing what was there. */
int store_inventory_put(struct store *st, json_t *doc);

/* Rebuilds the inventory document; *out is a new reference owned by the
 * caller. Returns 0, -ENOENT when there is none, or < 0. */
int store_inventory_get(struct store *st, json_t **out);

#endif
