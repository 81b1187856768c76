#include "store/store.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>
#include <sqlite3.h>

#include "notation/text.h"

/* Every statement the store runs, prepared once per connection. */
enum {
    Q_BEGIN,
    Q_COMMIT,
    Q_ROLLBACK,
    Q_VERSION,
    Q_COUNT_SIGNS,
    Q_COUNT_AVATARS,
    Q_AVATAR_PUT,
    Q_AVATAR_GET,
    Q_AVATAR_IDS,
    Q_IMAGES_DELETE,
    Q_IMAGE_PUT,
    Q_IMAGES_GET,
    Q_SIGN_INSERT,
    Q_WORD_INSERT,
    Q_SIGN_GET,
    Q_WORDS_GET,
    Q_SEARCH_COUNT,
    Q_SEARCH,
    Q_MOTION_PUT,
    Q_MOTION_GET,
    Q_SETTING_GET,
    Q_SETTING_PUT,
    Q_INV_PUT,
    Q_INV_GET,
    Q_POSTURE,
    Q_WORD_SIGN,
    Q_WORD_LETTER,
    Q_PHRASE_HEAD,
    Q_TOKEN_PUT,
    Q_TOKEN_ALL,
    Q_TOKEN_USED,
    Q_TOKEN_LIST,
    Q_TOKEN_REVOKE,
    Q_IDEM_GET,
    Q_IDEM_PUT,
    Q_CLIP_PUT,
    Q_CLIPS,
    Q_SIGN_UPDATE,
    Q_WORDS_DELETE,
    Q_SIGN_DELETE,
    Q_COUNT
};

static const char *const sql[Q_COUNT] = {
    [Q_BEGIN] = "BEGIN IMMEDIATE",
    [Q_COMMIT] = "COMMIT",
    [Q_ROLLBACK] = "ROLLBACK",
    [Q_VERSION] = "PRAGMA user_version",
    [Q_COUNT_SIGNS] = "SELECT count(*) FROM signs",
    [Q_COUNT_AVATARS] = "SELECT count(*) FROM avatars",
    [Q_AVATAR_PUT] = "INSERT INTO avatars (id, name, skeleton, nverts, ntris, pos, nrm, uv, color,"
                     " idx, joints, weights, morph_names, morph_pos, capsules, parts, revision)"
                     " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, 1)"
                     " ON CONFLICT (id) DO UPDATE SET name = ?2, skeleton = ?3, nverts = ?4,"
                     " ntris = ?5, pos = ?6, nrm = ?7, uv = ?8, color = ?9, idx = ?10,"
                     " joints = ?11, weights = ?12, morph_names = ?13, morph_pos = ?14,"
                     " capsules = ?15, parts = ?16, revision = revision + 1",
    [Q_AVATAR_GET] = "SELECT name, skeleton, nverts, ntris, pos, nrm, uv, color, idx, joints,"
                     " weights, morph_names, morph_pos, capsules, revision, parts FROM avatars WHERE id = ?1",
    [Q_IMAGES_DELETE] = "DELETE FROM avatar_images WHERE avatar_id = ?1",
    [Q_IMAGE_PUT] = "INSERT INTO avatar_images (avatar_id, n, mime, data) VALUES (?1, ?2, ?3, ?4)",
    [Q_IMAGES_GET] = "SELECT n, mime, data FROM avatar_images WHERE avatar_id = ?1 ORDER BY n",
    [Q_AVATAR_IDS] = "SELECT id FROM avatars ORDER BY id",
    [Q_SIGN_INSERT] = "INSERT INTO signs (gloss, kind, description, keys, provenance, verified, demo,"
                      " provenance_uk) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
    [Q_WORD_INSERT] = "INSERT INTO sign_words (sign_id, pos, word, folded) VALUES (?1, ?2, ?3, ?4)",
    [Q_SIGN_GET] = "SELECT id, gloss, kind, description, keys, provenance, verified, demo, revision,"
                   " provenance_uk"
                   " FROM signs WHERE id = ?1",
    [Q_WORDS_GET] = "SELECT word FROM sign_words WHERE sign_id = ?1 AND pos >= 0 ORDER BY pos",
    /* Prefix match by range, so the index on folded serves it; or one of
     * the words of the JSON array ?4 exactly (the lemmas of the query). */
    [Q_SEARCH_COUNT] = "SELECT count(DISTINCT sign_id) FROM sign_words"
                       " WHERE folded >= ?1 AND folded < ?1 || x'F48FBFBF'"
                       " OR folded IN (SELECT value FROM json_each(?4))",
    [Q_SEARCH] = "SELECT s.id FROM signs s WHERE s.id IN (SELECT sign_id FROM sign_words"
                 " WHERE folded >= ?1 AND folded < ?1 || x'F48FBFBF'"
                 " OR folded IN (SELECT value FROM json_each(?4)))"
                 " ORDER BY s.kind = 'posture' DESC, s.kind, s.gloss COLLATE uk, s.id LIMIT ?2 OFFSET ?3",
    [Q_MOTION_PUT] = "INSERT OR REPLACE INTO motions (sign_id, avatar_id, sign_revision,"
                     " avatar_revision, fps, nbones, nkeys, key_frames, key_states, nframes, frames,"
                     " morph_names, morph_frames)"
                     " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)",
    [Q_MOTION_GET] = "SELECT m.fps, m.nbones, m.nkeys, m.key_frames, m.key_states, m.nframes,"
                     " m.frames, m.morph_names, m.morph_frames FROM motions m"
                     " JOIN signs s ON s.id = m.sign_id AND s.revision = m.sign_revision"
                     " JOIN avatars a ON a.id = m.avatar_id AND a.revision = m.avatar_revision"
                     " WHERE m.sign_id = ?1 AND m.avatar_id = ?2",
    [Q_SETTING_GET] = "SELECT value FROM settings WHERE key = ?1",
    [Q_SETTING_PUT] = "INSERT OR REPLACE INTO settings (key, value) VALUES (?1, ?2)",
    [Q_INV_PUT] = "INSERT OR REPLACE INTO inventory (set_name, pos, id, uk, en, data)"
                  " VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
    /* A word's sign: proper signs before letters, synthesised before the
     * hand-keyed demonstrations, the oldest first. */
    [Q_WORD_SIGN] = "SELECT s.id FROM sign_words w JOIN signs s ON s.id = w.sign_id"
                    " WHERE w.folded = ?1 AND s.kind != 'posture'"
                    " ORDER BY s.kind = 'sign' DESC, s.demo, s.id LIMIT 1",
    /* "head " up to "head!": what folds to a phrase that begins so. */
    [Q_PHRASE_HEAD] = "SELECT s.id FROM sign_words w JOIN signs s ON s.id = w.sign_id"
                      " WHERE w.folded >= ?1 || ' ' AND w.folded < ?1 || '!'"
                      " AND s.kind != 'posture' LIMIT 1",
    [Q_WORD_LETTER] = "SELECT s.id FROM sign_words w JOIN signs s ON s.id = w.sign_id"
                      " WHERE w.folded = ?1 AND s.kind = 'letter' ORDER BY s.id LIMIT 1",
    [Q_TOKEN_PUT] = "INSERT INTO tokens (name, hash, expires) VALUES (?1, ?2, ?3)",
    [Q_CLIP_PUT] = "INSERT INTO clips (name, avatar_id, fps, nbones, nframes, frames)"
                   " VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
    [Q_CLIPS] = "SELECT fps, nbones, nframes, frames FROM clips WHERE avatar_id = ?1 ORDER BY id",
    [Q_TOKEN_ALL] = "SELECT id, hash, expires IS NOT NULL AND expires <= strftime('%Y-%m-%dT%H:%M:%SZ', 'now')"
                    " FROM tokens",
    [Q_TOKEN_USED] = "UPDATE tokens SET last_used = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE id = ?1",
    [Q_TOKEN_LIST] = "SELECT id, name, created, expires, last_used FROM tokens ORDER BY id",
    [Q_TOKEN_REVOKE] = "DELETE FROM tokens WHERE id = ?1",
    [Q_IDEM_GET] = "SELECT sign_id, body_sha FROM idempotency WHERE key = ?1",
    [Q_IDEM_PUT] = "INSERT INTO idempotency (key, body_sha, sign_id) VALUES (?1, ?2, ?3)",
    [Q_SIGN_UPDATE] = "UPDATE signs SET gloss = ?2, kind = ?3, description = ?4, keys = ?5,"
                      " provenance = ?6, verified = ?7, demo = ?8, provenance_uk = ?9,"
                      " revision = revision + 1,"
                      " updated = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE id = ?1"
                      " RETURNING revision",
    [Q_WORDS_DELETE] = "DELETE FROM sign_words WHERE sign_id = ?1",
    [Q_SIGN_DELETE] = "DELETE FROM signs WHERE id = ?1",
    [Q_POSTURE] = "SELECT id FROM signs WHERE kind = 'posture' ORDER BY id LIMIT 1",
    [Q_INV_GET] = "SELECT set_name, id, uk, en, data FROM inventory ORDER BY set_name, pos",
};

struct store {
    sqlite3 *db;
    sqlite3_stmt *stmt[Q_COUNT];
};

/* The statement q, prepared on first use and reset for binding. */
static sqlite3_stmt *stmt(struct store *st, int q)
{
    if (!st->stmt[q] &&
        sqlite3_prepare_v3(st->db, sql[q], -1, SQLITE_PREPARE_PERSISTENT, &st->stmt[q], NULL) != SQLITE_OK)
        return NULL;
    sqlite3_reset(st->stmt[q]);
    sqlite3_clear_bindings(st->stmt[q]);
    return st->stmt[q];
}

static int rc_of(int sqlite_rc)
{
    switch (sqlite_rc) {
    case SQLITE_OK:
    case SQLITE_DONE:
    case SQLITE_ROW:
        return 0;
    case SQLITE_NOMEM:
        return -ENOMEM;
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
        return -EBUSY;
    case SQLITE_CONSTRAINT:
        return -EEXIST;
    default:
        return -EIO;
    }
}

/* Runs a statement that returns no rows (or whose rows are not wanted). */
static int exec(struct store *st, int q)
{
    sqlite3_stmt *s = stmt(st, q);
    int rc;

    if (!s)
        return -EIO;
    rc = sqlite3_step(s);
    sqlite3_reset(s);
    return rc_of(rc);
}

static int step_done(sqlite3_stmt *s)
{
    int rc = sqlite3_step(s);

    sqlite3_reset(s);
    return rc == SQLITE_DONE ? 0 : rc_of(rc) < 0 ? rc_of(rc) : -EIO;
}

static int count_of(struct store *st, int q, int *n)
{
    sqlite3_stmt *s = stmt(st, q);
    int rc;

    if (!s)
        return -EIO;
    rc = sqlite3_step(s);
    if (rc == SQLITE_ROW)
        *n = sqlite3_column_int(s, 0);
    sqlite3_reset(s);
    return rc == SQLITE_ROW ? 0 : -EIO;
}

static int collate_uk(void *ctx, int alen, const void *a, int blen, const void *b)
{
    (void)ctx;
    return text_collate(a, alen, b, blen);
}

static int configure(sqlite3 *db)
{
    static const char pragmas[] = "PRAGMA journal_mode = WAL;"
                                  "PRAGMA synchronous = FULL;"
                                  "PRAGMA foreign_keys = ON;";

    sqlite3_busy_timeout(db, 5000);
    /* Dictionary order is the Ukrainian alphabet's, not the code points'. */
    if (sqlite3_create_collation(db, "uk", SQLITE_UTF8, NULL, collate_uk) != SQLITE_OK)
        return -EIO;
    return sqlite3_exec(db, pragmas, NULL, NULL, NULL) == SQLITE_OK ? 0 : -EIO;
}

int store_connect(const char *path, struct store **out)
{
    struct store *st = calloc(1, sizeof(*st));
    int rc = -ENOMEM;

    if (!st)
        return -ENOMEM;
    /* A new database is the owner's only (tokens' hashes, unpublished
     * signs); SQLite gives its -wal and -shm files the same mode. */
    int fd = path[0] && path[0] != ':' && strncmp(path, "file:", 5) != 0
                 ? open(path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600)
                 : -1; /* ":memory:" and URIs name no file of ours */
    if (fd >= 0)
        close(fd);
    if (sqlite3_open_v2(path, &st->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                        NULL) != SQLITE_OK) {
        rc = -EIO;
        goto fail;
    }
    rc = configure(st->db);
    if (rc < 0)
        goto fail;
    *out = st;
    return 0;
fail:
    store_close(st);
    return rc;
}

void store_close(struct store *st)
{
    if (!st)
        return;
    for (int q = 0; q < Q_COUNT; q++)
        sqlite3_finalize(st->stmt[q]);
    sqlite3_close(st->db);
    free(st);
}

int store_begin(struct store *st)
{
    return exec(st, Q_BEGIN);
}

int store_commit(struct store *st)
{
    return exec(st, Q_COMMIT);
}

void store_rollback(struct store *st)
{
    if (!sqlite3_get_autocommit(st->db))
        exec(st, Q_ROLLBACK);
}

int store_version(struct store *st, int *version)
{
    return count_of(st, Q_VERSION, version);
}

int store_count_signs(struct store *st, int *n)
{
    return count_of(st, Q_COUNT_SIGNS, n);
}

int store_count_avatars(struct store *st, int *n)
{
    return count_of(st, Q_COUNT_AVATARS, n);
}

/* Reads a whole file into a NUL-terminated buffer owned by the caller. */
static int read_file(const char *path, char **out)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    long len;
    int rc = -EIO;

    if (!f)
        return -errno;
    if (fseek(f, 0, SEEK_END) < 0 || (len = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) < 0)
        goto out;
    buf = malloc((size_t)len + 1);
    if (!buf) {
        rc = -ENOMEM;
        goto out;
    }
    if (fread(buf, 1, (size_t)len, f) != (size_t)len)
        goto out;
    buf[len] = '\0';
    *out = buf;
    buf = NULL;
    rc = 0;
out:
    free(buf);
    fclose(f);
    return rc;
}

/* Applies migration file `name` (version v) in one transaction with the
 * user_version bump, so a failed migration leaves the previous version. */
static int migrate_one(struct store *st, const char *dir, const char *name, int v, char *err,
                       size_t errlen)
{
    char path[4096], bump[64];
    char *text = NULL;
    int rc;

    snprintf(path, sizeof(path), "%s/%s", dir, name);
    rc = read_file(path, &text);
    if (rc < 0) {
        snprintf(err, errlen, "%s: %s", path, strerror(-rc));
        return rc;
    }
    snprintf(bump, sizeof(bump), "PRAGMA user_version = %d;", v);
    rc = -EIO;
    if (sqlite3_exec(st->db, "BEGIN IMMEDIATE", NULL, NULL, NULL) != SQLITE_OK)
        goto out;
    if (sqlite3_exec(st->db, text, NULL, NULL, NULL) != SQLITE_OK ||
        sqlite3_exec(st->db, bump, NULL, NULL, NULL) != SQLITE_OK) {
        snprintf(err, errlen, "%s: %s", path, sqlite3_errmsg(st->db));
        sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL);
        goto out;
    }
    if (sqlite3_exec(st->db, "COMMIT", NULL, NULL, NULL) != SQLITE_OK)
        goto out;
    rc = 0;
out:
    free(text);
    return rc;
}

/* The migration numbered v in dir ("001_init.sql" is 1), or -ENOENT. */
static int find_migration(const char *dir, int v, char *name, size_t len)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int rc = -ENOENT;

    /* A missing folder is not "no more migrations". */
    if (!d)
        return errno == ENOENT ? -ENOTDIR : -errno;
    while ((e = readdir(d))) {
        char *end;
        long n = strtol(e->d_name, &end, 10);
        size_t l = strlen(e->d_name);

        if (end != e->d_name && *end == '_' && n == v && l > 4 && strcmp(e->d_name + l - 4, ".sql") == 0) {
            snprintf(name, len, "%s", e->d_name);
            rc = 0;
            break;
        }
    }
    closedir(d);
    return rc;
}

static int migrate(struct store *st, const char *dir, char *err, size_t errlen)
{
    char name[256];
    int v, rc;

    rc = store_version(st, &v);
    if (rc < 0) {
        snprintf(err, errlen, "cannot read the schema version: %s", sqlite3_errmsg(st->db));
        return rc;
    }
    while ((rc = find_migration(dir, v + 1, name, sizeof(name))) == 0) {
        rc = migrate_one(st, dir, name, v + 1, err, errlen);
        if (rc < 0)
            return rc;
        v++;
    }
    if (rc != -ENOENT) {
        snprintf(err, errlen, "%s: %s", dir, strerror(-rc));
        return rc;
    }
    if (v == 0) {
        snprintf(err, errlen, "%s: no migrations found", dir);
        return -ENOENT;
    }
    return 0;
}

int store_open(const char *path, const char *schema_dir, struct store **out, char *err,
               size_t errlen)
{
    struct store *st = NULL;
    int rc = store_connect(path, &st);

    if (rc < 0) {
        snprintf(err, errlen, "%s: cannot open the database", path);
        return rc;
    }
    rc = migrate(st, schema_dir, err, errlen);
    if (rc < 0) {
        store_close(st);
        return rc;
    }
    *out = st;
    return 0;
}

/* --- avatars --- */

static int bind_blob(sqlite3_stmt *s, int col, const void *p, size_t n)
{
    return sqlite3_bind_blob64(s, col, p, n, SQLITE_STATIC) == SQLITE_OK ? 0 : -EIO;
}

/* The skeleton as the JSON the API and the avatars table share. Owned by
 * the caller (free()). */
static char *skeleton_json(const struct skel *sk)
{
    json_t *bones = json_array();
    char *text;

    for (int i = 0; bones && i < sk->n; i++) {
        const struct skel_bone *b = &sk->bones[i];

        json_array_append_new(bones, json_pack("{s:s, s:i, s:[f,f,f], s:[f,f,f], s:s}", "name",
                                               b->name, "parent", b->parent, "offset", b->offset[0],
                                               b->offset[1], b->offset[2], "tail", b->tail[0],
                                               b->tail[1], b->tail[2], "order",
                                               skel_order_name(b->order)));
    }
    if (!bones || json_array_size(bones) != (size_t)sk->n) {
        json_decref(bones);
        return NULL;
    }
    text = json_dumps(bones, JSON_COMPACT | JSON_REAL_PRECISION(7));
    json_decref(bones);
    return text;
}

static int skeleton_parse(const char *text, struct skel *sk)
{
    json_t *bones = json_loads(text, 0, NULL), *b;
    size_t i;
    int rc = -EINVAL;

    memset(sk, 0, sizeof(*sk));
    if (!json_is_array(bones) || json_array_size(bones) > SKEL_MAX_BONES)
        goto out;
    json_array_foreach(bones, i, b) {
        struct skel_bone *sb = &sk->bones[i];
        const char *name = NULL, *order = NULL;
        json_t *off, *tail;

        if (json_unpack(b, "{s:s, s:i, s:o, s:o, s:s}", "name", &name, "parent", &sb->parent,
                        "offset", &off, "tail", &tail, "order", &order) < 0 ||
            strlen(name) >= SKEL_NAME_MAX || skel_order_parse(order, &sb->order) < 0)
            goto out;
        strcpy(sb->name, name);
        for (int k = 0; k < 3; k++) {
            sb->offset[k] = (float)json_number_value(json_array_get(off, (size_t)k));
            sb->tail[k] = (float)json_number_value(json_array_get(tail, (size_t)k));
        }
        sk->n++;
    }
    rc = skel_validate(sk);
out:
    json_decref(bones);
    return rc;
}

static char *names_json(int n, const char (*names)[MESH_MORPH_NAME_MAX])
{
    json_t *arr = json_array();
    char *text;

    for (int i = 0; arr && i < n; i++)
        json_array_append_new(arr, json_string(names[i]));
    if (!arr || json_array_size(arr) != (size_t)n) {
        json_decref(arr);
        return NULL;
    }
    text = json_dumps(arr, JSON_COMPACT);
    json_decref(arr);
    return text;
}

/* Parses a JSON array of names into a new array owned by the caller. */
static int names_parse(const char *text, int *n, char (**names)[MESH_MORPH_NAME_MAX])
{
    json_t *arr = json_loads(text, 0, NULL), *v;
    size_t i;
    int rc = -EINVAL;

    *names = NULL;
    if (!json_is_array(arr) || json_array_size(arr) > MOTION_MAX_MORPHS)
        goto out;
    *names = calloc(json_array_size(arr) + 1, sizeof(**names));
    if (!*names) {
        rc = -ENOMEM;
        goto out;
    }
    json_array_foreach(arr, i, v) {
        if (!json_is_string(v) || json_string_length(v) >= MESH_MORPH_NAME_MAX)
            goto out;
        strcpy((*names)[i], json_string_value(v));
    }
    *n = (int)json_array_size(arr);
    rc = 0;
out:
    if (rc < 0) {
        free(*names);
        *names = NULL;
    }
    json_decref(arr);
    return rc;
}

/* Copies column col, which must hold exactly n bytes, into a new buffer. */
static int column_copy(sqlite3_stmt *s, int col, size_t n, void **out)
{
    const void *p = sqlite3_column_blob(s, col);

    if ((size_t)sqlite3_column_bytes(s, col) != n || (n > 0 && !p))
        return -EIO;
    *out = malloc(n ? n : 1);
    if (!*out)
        return -ENOMEM;
    memcpy(*out, p, n);
    return 0;
}

/* The mesh's parts as the avatars table keeps them, NULL for none (and
 * for want of memory, told by *rc). Owned by the caller (free()). */
static char *parts_json(const struct mesh *m, int *rc)
{
    json_t *arr = m->nparts > 0 ? json_array() : NULL;
    char *text = NULL;

    *rc = 0;
    for (int i = 0; arr && i < m->nparts; i++)
        json_array_append_new(arr, json_pack("[I, I, i]", (json_int_t)m->parts[i].first_tri,
                                             (json_int_t)m->parts[i].ntris, m->parts[i].image));
    if (arr && json_array_size(arr) == (size_t)m->nparts)
        text = json_dumps(arr, JSON_COMPACT);
    if (m->nparts > 0 && !text)
        *rc = -ENOMEM;
    json_decref(arr);
    return text;
}

static int parts_parse(const char *text, struct mesh *m)
{
    json_t *arr = text ? json_loads(text, 0, NULL) : NULL, *p;
    size_t i;
    int rc = text ? -EIO : 0;

    if (!text)
        return 0;
    if (!json_is_array(arr) || json_array_size(arr) == 0 || json_array_size(arr) > m->ntris)
        goto out;
    m->parts = calloc(json_array_size(arr), sizeof(*m->parts));
    rc = m->parts ? -EIO : -ENOMEM;
    json_array_foreach(arr, i, p) {
        json_int_t first, n;
        int image;

        if (!m->parts || json_unpack(p, "[I, I, i]", &first, &n, &image) < 0 || first < 0 || n < 0 ||
            first > UINT32_MAX || n > UINT32_MAX)
            goto out;
        m->parts[i] = (struct mesh_part){(uint32_t)first, (uint32_t)n, image};
        m->nparts++;
    }
    rc = 0;
out:
    json_decref(arr);
    return rc;
}

/* Replaces the stored images of avatar a with its mesh's. */
static int images_put(struct store *st, const struct avatar *a)
{
    sqlite3_stmt *s = stmt(st, Q_IMAGES_DELETE);
    int rc;

    if (!s)
        return -EIO;
    sqlite3_bind_text(s, 1, a->id, -1, SQLITE_STATIC);
    rc = step_done(s);
    for (int i = 0; rc == 0 && i < a->mesh.nimages; i++) {
        const struct mesh_image *img = &a->mesh.images[i];

        s = stmt(st, Q_IMAGE_PUT);
        if (!s)
            return -EIO;
        sqlite3_bind_text(s, 1, a->id, -1, SQLITE_STATIC);
        sqlite3_bind_int(s, 2, i);
        sqlite3_bind_text(s, 3, img->mime, -1, SQLITE_STATIC);
        rc = bind_blob(s, 4, img->data, img->len);
        if (rc == 0)
            rc = step_done(s);
        sqlite3_clear_bindings(s);
    }
    return rc;
}

/* Loads the stored images of avatar id into m, numbered 0, 1, ... */
static int images_get(struct store *st, const char *id, struct mesh *m)
{
    sqlite3_stmt *s = stmt(st, Q_IMAGES_GET);
    int rc;

    if (!s)
        return -EIO;
    sqlite3_bind_text(s, 1, id, -1, SQLITE_STATIC);
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        struct mesh_image *grown, *img;
        const char *mime = (const char *)sqlite3_column_text(s, 1);
        size_t len = (size_t)sqlite3_column_bytes(s, 2);

        if (sqlite3_column_int(s, 0) != m->nimages || !mime || strlen(mime) >= MESH_MIME_MAX ||
            len == 0 || len > UINT32_MAX) {
            rc = -EIO;
            break;
        }
        grown = realloc(m->images, sizeof(*grown) * (size_t)(m->nimages + 1));
        if (!grown) {
            rc = -ENOMEM;
            break;
        }
        m->images = grown;
        img = &m->images[m->nimages];
        memset(img, 0, sizeof(*img));
        rc = column_copy(s, 2, len, (void **)&img->data);
        if (rc < 0)
            break;
        snprintf(img->mime, sizeof(img->mime), "%s", mime);
        img->len = (uint32_t)len;
        m->nimages++;
    }
    sqlite3_reset(s);
    if (rc == SQLITE_DONE)
        rc = 0;
    else if (rc > 0)
        rc = -EIO;
    return rc == 0 ? (mesh_check_parts(m) < 0 ? -EIO : 0) : rc;
}

int store_avatar_put(struct store *st, const struct avatar *a)
{
    const struct mesh *m = &a->mesh;
    size_t nv = m->nverts, f = sizeof(float);
    sqlite3_stmt *s = stmt(st, Q_AVATAR_PUT);
    char *skel = skeleton_json(&a->skel), *names = names_json(m->nmorphs, m->morph_names), *parts;
    int rc;

    parts = parts_json(m, &rc);
    if (rc == 0 && mesh_check_parts(m) < 0)
        rc = -EINVAL;
    if (rc == 0 && (!skel || !names))
        rc = -ENOMEM;
    if (rc < 0)
        goto out;
    rc = -EIO;
    if (!s)
        goto out;
    sqlite3_bind_text(s, 1, a->id, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 2, a->name, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 3, skel, -1, SQLITE_STATIC);
    sqlite3_bind_int64(s, 4, m->nverts);
    sqlite3_bind_int64(s, 5, m->ntris);
    if (bind_blob(s, 6, m->pos, 3 * nv * f) < 0 || bind_blob(s, 7, m->nrm, 3 * nv * f) < 0 ||
        bind_blob(s, 8, m->uv, 2 * nv * f) < 0 || bind_blob(s, 9, m->color, 3 * nv * f) < 0 ||
        bind_blob(s, 10, m->idx, 3 * (size_t)m->ntris * sizeof(uint32_t)) < 0 ||
        bind_blob(s, 11, m->joints, 4 * nv) < 0 || bind_blob(s, 12, m->weights, 4 * nv * f) < 0 ||
        bind_blob(s, 14, m->morph_pos, (size_t)m->nmorphs * 3 * nv * f) < 0 ||
        bind_blob(s, 15, a->capsule_radius, (size_t)a->skel.n * f) < 0)
        goto out;
    sqlite3_bind_text(s, 13, names, -1, SQLITE_STATIC);
    if (parts)
        sqlite3_bind_text(s, 16, parts, -1, SQLITE_STATIC);
    rc = step_done(s);
    if (rc == 0)
        rc = images_put(st, a);
out:
    if (s)
        sqlite3_clear_bindings(s);
    free(skel);
    free(names);
    free(parts);
    return rc;
}

static int read_mesh(sqlite3_stmt *s, struct avatar *a)
{
    struct mesh *m = &a->mesh;
    size_t nv, f = sizeof(float);
    int rc;

    m->nverts = (uint32_t)sqlite3_column_int64(s, 2);
    m->ntris = (uint32_t)sqlite3_column_int64(s, 3);
    nv = m->nverts;
    rc = names_parse((const char *)sqlite3_column_text(s, 11), &m->nmorphs, &m->morph_names);
    if (rc == 0)
        rc = column_copy(s, 4, 3 * nv * f, (void **)&m->pos);
    if (rc == 0)
        rc = column_copy(s, 5, 3 * nv * f, (void **)&m->nrm);
    if (rc == 0)
        rc = column_copy(s, 6, 2 * nv * f, (void **)&m->uv);
    if (rc == 0)
        rc = column_copy(s, 7, 3 * nv * f, (void **)&m->color);
    if (rc == 0)
        rc = column_copy(s, 8, 3 * (size_t)m->ntris * sizeof(uint32_t), (void **)&m->idx);
    if (rc == 0)
        rc = column_copy(s, 9, 4 * nv, (void **)&m->joints);
    if (rc == 0)
        rc = column_copy(s, 10, 4 * nv * f, (void **)&m->weights);
    if (rc == 0)
        rc = column_copy(s, 12, (size_t)m->nmorphs * 3 * nv * f, (void **)&m->morph_pos);
    if (rc == 0)
        rc = parts_parse((const char *)sqlite3_column_text(s, 15), m);
    return rc;
}

int store_avatar_get(struct store *st, const char *id, struct avatar *a)
{
    sqlite3_stmt *s = stmt(st, Q_AVATAR_GET);
    int rc;

    memset(a, 0, sizeof(*a));
    if (!s)
        return -EIO;
    sqlite3_bind_text(s, 1, id, -1, SQLITE_STATIC);
    rc = sqlite3_step(s);
    if (rc != SQLITE_ROW) {
        rc = rc == SQLITE_DONE ? -ENOENT : -EIO;
        goto out;
    }
    snprintf(a->id, sizeof(a->id), "%s", id);
    snprintf(a->name, sizeof(a->name), "%s", (const char *)sqlite3_column_text(s, 0));
    a->revision = sqlite3_column_int(s, 14);
    rc = skeleton_parse((const char *)sqlite3_column_text(s, 1), &a->skel);
    if (rc == 0)
        rc = read_mesh(s, a);
    if (rc == 0 && (size_t)sqlite3_column_bytes(s, 13) == sizeof(float) * (size_t)a->skel.n)
        memcpy(a->capsule_radius, sqlite3_column_blob(s, 13), sizeof(float) * (size_t)a->skel.n);
    else if (rc == 0)
        rc = -EIO;
out:
    sqlite3_reset(s);
    if (rc == 0)
        rc = images_get(st, id, &a->mesh);
    if (rc < 0)
        avatar_free(a);
    return rc;
}

int store_avatar_ids(struct store *st, char (*ids)[AVATAR_ID_MAX], int max, int *n)
{
    sqlite3_stmt *s = stmt(st, Q_AVATAR_IDS);
    int rc;

    *n = 0;
    if (!s)
        return -EIO;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW && *n < max)
        snprintf(ids[(*n)++], AVATAR_ID_MAX, "%s", (const char *)sqlite3_column_text(s, 0));
    sqlite3_reset(s);
    return rc == SQLITE_ROW || rc == SQLITE_DONE ? 0 : -EIO;
}

/* --- signs --- */

/* The gloss goes in at position -1, so that search finds it too. */
static int insert_words(struct store *st, int64_t id, const struct store_sign *sign)
{
    char folded[512];

    for (int i = -1; i < sign->nwords; i++) {
        sqlite3_stmt *s = stmt(st, Q_WORD_INSERT);
        const char *word = i < 0 ? sign->gloss : sign->words[i];
        int rc;

        if (!s)
            return -EIO;
        if (text_fold(word, folded, sizeof(folded)) < 0)
            return -EINVAL;
        sqlite3_bind_int64(s, 1, id);
        sqlite3_bind_int(s, 2, i);
        sqlite3_bind_text(s, 3, word, -1, SQLITE_STATIC);
        sqlite3_bind_text(s, 4, folded, -1, SQLITE_STATIC);
        rc = step_done(s);
        if (rc < 0)
            return rc;
    }
    return 0;
}

/* Binds a sign's eight columns (gloss .. demo, provenance_uk) from
 * parameter `first` on. */
static void bind_sign(sqlite3_stmt *s, int first, const struct store_sign *sign)
{
    sqlite3_bind_text(s, first, sign->gloss, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, first + 1, sign->kind, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, first + 2, sign->description, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, first + 3, sign->keys, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, first + 4, sign->provenance ? sign->provenance : "", -1, SQLITE_STATIC);
    sqlite3_bind_int(s, first + 5, sign->verified ? 1 : 0);
    sqlite3_bind_int(s, first + 6, sign->demo ? 1 : 0);
    sqlite3_bind_text(s, first + 7, sign->provenance_uk ? sign->provenance_uk : "", -1,
                      SQLITE_STATIC);
}

int store_sign_insert(struct store *st, const struct store_sign *sign, int64_t *id)
{
    sqlite3_stmt *s = stmt(st, Q_SIGN_INSERT);
    int rc;

    if (!s)
        return -EIO;
    bind_sign(s, 1, sign);
    rc = step_done(s);
    if (rc < 0)
        return rc;
    *id = sqlite3_last_insert_rowid(st->db);
    return insert_words(st, *id, sign);
}

int store_sign_update(struct store *st, int64_t id, const struct store_sign *sign, int *revision)
{
    sqlite3_stmt *s = stmt(st, Q_SIGN_UPDATE);
    int rc;

    if (!s)
        return -EIO;
    sqlite3_bind_int64(s, 1, id);
    bind_sign(s, 2, sign);
    rc = sqlite3_step(s);
    if (rc == SQLITE_ROW)
        *revision = sqlite3_column_int(s, 0);
    sqlite3_reset(s);
    if (rc != SQLITE_ROW)
        return rc == SQLITE_DONE ? -ENOENT : rc_of(rc) < 0 ? rc_of(rc) : -EIO;
    s = stmt(st, Q_WORDS_DELETE);
    if (!s)
        return -EIO;
    sqlite3_bind_int64(s, 1, id);
    rc = step_done(s);
    return rc < 0 ? rc : insert_words(st, id, sign);
}

int store_sign_delete(struct store *st, int64_t id)
{
    sqlite3_stmt *s = stmt(st, Q_SIGN_DELETE);
    int rc;

    if (!s)
        return -EIO;
    sqlite3_bind_int64(s, 1, id);
    rc = step_done(s);
    if (rc == 0 && sqlite3_changes(st->db) == 0)
        rc = -ENOENT;
    return rc;
}

static char *column_strdup(sqlite3_stmt *s, int col)
{
    const unsigned char *t = sqlite3_column_text(s, col);

    return t ? strdup((const char *)t) : NULL;
}

static int read_words(struct store *st, struct store_sign *sign)
{
    sqlite3_stmt *s = stmt(st, Q_WORDS_GET);
    int rc;

    if (!s)
        return -EIO;
    sqlite3_bind_int64(s, 1, sign->id);
    while ((rc = sqlite3_step(s)) == SQLITE_ROW && sign->nwords < STORE_MAX_WORDS) {
        sign->words[sign->nwords] = column_strdup(s, 0);
        if (!sign->words[sign->nwords]) {
            sqlite3_reset(s);
            return -ENOMEM;
        }
        sign->nwords++;
    }
    sqlite3_reset(s);
    return rc == SQLITE_ROW || rc == SQLITE_DONE ? 0 : -EIO;
}

int store_sign_get(struct store *st, int64_t id, struct store_sign *sign)
{
    sqlite3_stmt *s = stmt(st, Q_SIGN_GET);
    int rc;

    memset(sign, 0, sizeof(*sign));
    if (!s)
        return -EIO;
    sqlite3_bind_int64(s, 1, id);
    rc = sqlite3_step(s);
    if (rc != SQLITE_ROW) {
        sqlite3_reset(s);
        return rc == SQLITE_DONE ? -ENOENT : -EIO;
    }
    sign->id = sqlite3_column_int64(s, 0);
    snprintf(sign->gloss, sizeof(sign->gloss), "%s", (const char *)sqlite3_column_text(s, 1));
    snprintf(sign->kind, sizeof(sign->kind), "%s", (const char *)sqlite3_column_text(s, 2));
    sign->description = column_strdup(s, 3);
    sign->keys = column_strdup(s, 4);
    sign->provenance = column_strdup(s, 5);
    sign->verified = sqlite3_column_int(s, 6);
    sign->demo = sqlite3_column_int(s, 7);
    sign->revision = sqlite3_column_int(s, 8);
    sign->provenance_uk = column_strdup(s, 9);
    sqlite3_reset(s);
    rc = sign->provenance && sign->provenance_uk ? read_words(st, sign) : -ENOMEM;
    if (rc < 0)
        store_sign_clear(sign);
    return rc;
}

void store_sign_clear(struct store_sign *sign)
{
    for (int i = 0; i < sign->nwords; i++)
        free(sign->words[i]);
    free(sign->description);
    free(sign->keys);
    free(sign->provenance);
    free(sign->provenance_uk);
    memset(sign, 0, sizeof(*sign));
}

/* words[0..n) as the text of a JSON array; NULL when out of memory. The
 * caller frees it. */
static char *words_json(const char *const *words, int n)
{
    json_t *a = json_array();
    char *text;

    for (int i = 0; a && i < n; i++)
        json_array_append_new(a, json_string(words[i]));
    text = a ? json_dumps(a, JSON_COMPACT) : NULL;
    json_decref(a);
    return text;
}

int store_sign_search(struct store *st, const char *prefix, const char *const *exact, int nexact,
                      int limit, int offset, int *total, store_sign_fn fn, void *ctx)
{
    sqlite3_stmt *s = stmt(st, Q_SEARCH_COUNT);
    char *also = words_json(exact, nexact);
    int64_t ids[256];
    int n = 0, rc = -EIO;

    if (!also)
        return -ENOMEM;
    if (!s)
        goto out;
    sqlite3_bind_text(s, 1, prefix, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 4, also, -1, SQLITE_STATIC);
    rc = sqlite3_step(s);
    *total = rc == SQLITE_ROW ? sqlite3_column_int(s, 0) : 0;
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
    rc = rc == SQLITE_ROW ? 0 : -EIO;
    /* Collect the page's ids first: fn loads each sign with other
     * statements of this connection. */
    s = rc == 0 ? stmt(st, Q_SEARCH) : NULL;
    if (!s)
        goto out;
    sqlite3_bind_text(s, 1, prefix, -1, SQLITE_STATIC);
    sqlite3_bind_int(s, 2, limit < 256 ? limit : 256);
    sqlite3_bind_int(s, 3, offset);
    sqlite3_bind_text(s, 4, also, -1, SQLITE_STATIC);
    while ((rc = sqlite3_step(s)) == SQLITE_ROW)
        ids[n++] = sqlite3_column_int64(s, 0);
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
    rc = rc == SQLITE_DONE ? 0 : -EIO;
out:
    free(also);
    if (rc < 0)
        return rc;
    for (int i = 0; i < n; i++) {
        struct store_sign sign;

        rc = store_sign_get(st, ids[i], &sign);
        if (rc == 0)
            rc = fn(ctx, &sign);
        store_sign_clear(&sign);
        if (rc < 0)
            return rc;
    }
    return 0;
}

/* The first id a one-column query gives, with ?1 bound to text if any. */
static int first_id(struct store *st, int q, const char *text, int64_t *id)
{
    sqlite3_stmt *s = stmt(st, q);
    int rc;

    if (!s)
        return -EIO;
    if (text)
        sqlite3_bind_text(s, 1, text, -1, SQLITE_STATIC);
    rc = sqlite3_step(s);
    if (rc == SQLITE_ROW)
        *id = sqlite3_column_int64(s, 0);
    sqlite3_reset(s);
    return rc == SQLITE_ROW ? 0 : rc == SQLITE_DONE ? -ENOENT : -EIO;
}

int store_posture_id(struct store *st, int64_t *id)
{
    return first_id(st, Q_POSTURE, NULL, id);
}

int store_word_sign(struct store *st, const char *folded, int letter, int64_t *id)
{
    return first_id(st, letter ? Q_WORD_LETTER : Q_WORD_SIGN, folded, id);
}

int store_phrase_head(struct store *st, const char *word, int64_t *id)
{
    return first_id(st, Q_PHRASE_HEAD, word, id);
}

/* --- motions --- */

int store_motion_put(struct store *st, int64_t sign_id, int sign_revision, const char *avatar_id,
                     int avatar_revision, const struct motion *m)
{
    sqlite3_stmt *s = stmt(st, Q_MOTION_PUT);
    size_t nchan = (size_t)m->nbones * 3, f = sizeof(float);
    char *names = names_json(m->nmorphs, m->morph_names);
    int rc = -ENOMEM;

    if (!names)
        goto out;
    rc = -EIO;
    if (!s)
        goto out;
    sqlite3_bind_int64(s, 1, sign_id);
    sqlite3_bind_text(s, 2, avatar_id, -1, SQLITE_STATIC);
    sqlite3_bind_int(s, 3, sign_revision);
    sqlite3_bind_int(s, 4, avatar_revision);
    sqlite3_bind_int(s, 5, m->fps);
    sqlite3_bind_int(s, 6, m->nbones);
    sqlite3_bind_int(s, 7, m->nkeys);
    sqlite3_bind_int(s, 10, m->nframes);
    sqlite3_bind_text(s, 12, names, -1, SQLITE_STATIC);
    if (bind_blob(s, 8, m->key_frames, (size_t)m->nkeys * sizeof(int)) < 0 ||
        bind_blob(s, 9, m->key_states, (size_t)m->nkeys * nchan * f) < 0 ||
        bind_blob(s, 11, m->frames, (size_t)m->nframes * nchan * f) < 0 ||
        bind_blob(s, 13, m->morphs, (size_t)m->nframes * (size_t)m->nmorphs * f) < 0)
        goto out;
    rc = step_done(s);
out:
    if (s)
        sqlite3_clear_bindings(s);
    free(names);
    return rc;
}

int store_motion_get(struct store *st, int64_t sign_id, const char *avatar_id, struct motion *m)
{
    sqlite3_stmt *s = stmt(st, Q_MOTION_GET);
    size_t nchan, f = sizeof(float);
    int rc;

    memset(m, 0, sizeof(*m));
    if (!s)
        return -EIO;
    sqlite3_bind_int64(s, 1, sign_id);
    sqlite3_bind_text(s, 2, avatar_id, -1, SQLITE_STATIC);
    rc = sqlite3_step(s);
    if (rc != SQLITE_ROW) {
        rc = rc == SQLITE_DONE ? -ENOENT : -EIO;
        goto out;
    }
    m->fps = sqlite3_column_int(s, 0);
    m->nbones = sqlite3_column_int(s, 1);
    m->nkeys = sqlite3_column_int(s, 2);
    m->nframes = sqlite3_column_int(s, 5);
    nchan = (size_t)m->nbones * 3;
    rc = names_parse((const char *)sqlite3_column_text(s, 7), &m->nmorphs, &m->morph_names);
    if (rc == 0)
        rc = column_copy(s, 3, (size_t)m->nkeys * sizeof(int), (void **)&m->key_frames);
    if (rc == 0)
        rc = column_copy(s, 4, (size_t)m->nkeys * nchan * f, (void **)&m->key_states);
    if (rc == 0)
        rc = column_copy(s, 6, (size_t)m->nframes * nchan * f, (void **)&m->frames);
    if (rc == 0)
        rc = column_copy(s, 8, (size_t)m->nframes * (size_t)m->nmorphs * f, (void **)&m->morphs);
out:
    sqlite3_reset(s);
    if (rc < 0)
        motion_free(m);
    return rc;
}

/* --- settings --- */

int store_setting_get(struct store *st, const char *key, char *buf, size_t len)
{
    sqlite3_stmt *s = stmt(st, Q_SETTING_GET);
    int rc;

    if (!s)
        return -EIO;
    sqlite3_bind_text(s, 1, key, -1, SQLITE_STATIC);
    rc = sqlite3_step(s);
    if (rc == SQLITE_ROW)
        snprintf(buf, len, "%s", (const char *)sqlite3_column_text(s, 0));
    sqlite3_reset(s);
    return rc == SQLITE_ROW ? 0 : rc == SQLITE_DONE ? -ENOENT : -EIO;
}

int store_setting_put(struct store *st, const char *key, const char *value)
{
    sqlite3_stmt *s = stmt(st, Q_SETTING_PUT);

    if (!s)
        return -EIO;
    sqlite3_bind_text(s, 1, key, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 2, value, -1, SQLITE_STATIC);
    return step_done(s);
}

/* --- inventory --- */

/* Stores one member: id and labels in columns, the rest as JSON data. */
static int put_member(struct store *st, const char *set, int pos, json_t *m)
{
    sqlite3_stmt *s = stmt(st, Q_INV_PUT);
    json_t *data = json_deep_copy(m);
    char *text;
    int rc = -ENOMEM;

    if (!s)
        return -EIO;
    if (!json_is_string(json_object_get(m, "id")) || !json_is_string(json_object_get(m, "uk")) ||
        !json_is_string(json_object_get(m, "en"))) {
        json_decref(data);
        return -EINVAL;
    }
    json_object_del(data, "id");
    json_object_del(data, "uk");
    json_object_del(data, "en");
    text = json_dumps(data, JSON_COMPACT | JSON_SORT_KEYS);
    if (text) {
        sqlite3_bind_text(s, 1, set, -1, SQLITE_STATIC);
        sqlite3_bind_int(s, 2, pos);
        sqlite3_bind_text(s, 3, json_string_value(json_object_get(m, "id")), -1, SQLITE_STATIC);
        sqlite3_bind_text(s, 4, json_string_value(json_object_get(m, "uk")), -1, SQLITE_STATIC);
        sqlite3_bind_text(s, 5, json_string_value(json_object_get(m, "en")), -1, SQLITE_STATIC);
        sqlite3_bind_text(s, 6, text, -1, SQLITE_STATIC);
        rc = step_done(s);
        sqlite3_clear_bindings(s);
    }
    free(text);
    json_decref(data);
    return rc;
}

static int put_set(struct store *st, const char *set, json_t *arr)
{
    json_t *m;
    size_t i;

    if (!json_is_array(arr))
        return -EINVAL;
    json_array_foreach(arr, i, m) {
        int rc = put_member(st, set, (int)i, m);

        if (rc < 0)
            return rc;
    }
    return 0;
}

int store_inventory_put(struct store *st, json_t *doc)
{
    json_t *sets = json_object_get(doc, "sets"), *arr;
    const char *set;
    int rc = put_set(st, "handshapes", json_object_get(doc, "handshapes"));

    if (!json_is_object(sets))
        return -EINVAL;
    json_object_foreach(sets, set, arr) {
        if (rc < 0)
            break;
        rc = put_set(st, set, arr);
    }
    return rc;
}

/* One row back into a member object: {id, uk, en, ...data}. */
static json_t *member_of(sqlite3_stmt *s)
{
    json_t *m = json_loads((const char *)sqlite3_column_text(s, 4), 0, NULL);

    if (!json_is_object(m)) {
        json_decref(m);
        return NULL;
    }
    json_object_set_new(m, "id", json_string((const char *)sqlite3_column_text(s, 1)));
    json_object_set_new(m, "uk", json_string((const char *)sqlite3_column_text(s, 2)));
    json_object_set_new(m, "en", json_string((const char *)sqlite3_column_text(s, 3)));
    return m;
}

int store_inventory_get(struct store *st, json_t **out)
{
    sqlite3_stmt *s = stmt(st, Q_INV_GET);
    json_t *doc = json_pack("{s:{}, s:[]}", "sets", "handshapes"), *sets, *shapes;
    int rc, n = 0;

    if (!s || !doc) {
        json_decref(doc);
        return s ? -ENOMEM : -EIO;
    }
    sets = json_object_get(doc, "sets");
    shapes = json_object_get(doc, "handshapes");
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        const char *set = (const char *)sqlite3_column_text(s, 0);
        json_t *m = member_of(s), *arr;

        if (strcmp(set, "handshapes") == 0) {
            arr = shapes;
        } else {
            arr = json_object_get(sets, set);
            if (!arr) {
                arr = json_array();
                json_object_set_new(sets, set, arr);
            }
        }
        if (!m || json_array_append_new(arr, m) < 0)
            break;
        n++;
    }
    sqlite3_reset(s);
    if (rc != SQLITE_DONE || n == 0) {
        json_decref(doc);
        return n == 0 && rc == SQLITE_DONE ? -ENOENT : -EIO;
    }
    *out = doc;
    return 0;
}

/* --- tokens --- */

int store_token_put(struct store *st, const char *name, const uint8_t *hash, const char *expires)
{
    sqlite3_stmt *s = stmt(st, Q_TOKEN_PUT);

    if (!s)
        return -EIO;
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    sqlite3_bind_blob(s, 2, hash, 32, SQLITE_STATIC);
    if (expires)
        sqlite3_bind_text(s, 3, expires, -1, SQLITE_STATIC);
    else
        sqlite3_bind_null(s, 3);
    return step_done(s);
}

int store_token_each(struct store *st, store_hash_fn fn, void *ctx)
{
    sqlite3_stmt *s = stmt(st, Q_TOKEN_ALL);
    int rc;

    if (!s)
        return -EIO;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (sqlite3_column_bytes(s, 1) == 32 &&
            fn(ctx, sqlite3_column_int64(s, 0), sqlite3_column_blob(s, 1), sqlite3_column_int(s, 2)) < 0)
            break;
    }
    sqlite3_reset(s);
    return rc == SQLITE_DONE ? 0 : -EIO;
}

int store_token_used(struct store *st, int64_t id)
{
    sqlite3_stmt *s = stmt(st, Q_TOKEN_USED);

    if (!s)
        return -EIO;
    sqlite3_bind_int64(s, 1, id);
    return step_done(s);
}

static const char *text_or_empty(sqlite3_stmt *s, int col)
{
    const unsigned char *t = sqlite3_column_text(s, col);

    return t ? (const char *)t : "";
}

int store_token_list(struct store *st, store_token_fn fn, void *ctx)
{
    sqlite3_stmt *s = stmt(st, Q_TOKEN_LIST);
    int rc;

    if (!s)
        return -EIO;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        struct store_token t = {.id = sqlite3_column_int64(s, 0)};

        snprintf(t.name, sizeof(t.name), "%s", text_or_empty(s, 1));
        snprintf(t.created, sizeof(t.created), "%s", text_or_empty(s, 2));
        snprintf(t.expires, sizeof(t.expires), "%s", text_or_empty(s, 3));
        snprintf(t.last_used, sizeof(t.last_used), "%s", text_or_empty(s, 4));
        if (fn(ctx, &t) < 0)
            break;
    }
    sqlite3_reset(s);
    return rc == SQLITE_DONE || rc == SQLITE_ROW ? 0 : -EIO;
}

int store_token_revoke(struct store *st, int64_t id)
{
    sqlite3_stmt *s = stmt(st, Q_TOKEN_REVOKE);
    int rc;

    if (!s)
        return -EIO;
    sqlite3_bind_int64(s, 1, id);
    rc = step_done(s);
    return rc == 0 && sqlite3_changes(st->db) == 0 ? -ENOENT : rc;
}

int store_idem_get(struct store *st, const char *key, int64_t *sign_id, uint8_t body_sha[32])
{
    sqlite3_stmt *s = stmt(st, Q_IDEM_GET);
    int rc;

    if (!s)
        return -EIO;
    sqlite3_bind_text(s, 1, key, -1, SQLITE_STATIC);
    rc = sqlite3_step(s);
    if (rc == SQLITE_ROW && sqlite3_column_bytes(s, 1) == 32) {
        *sign_id = sqlite3_column_int64(s, 0);
        memcpy(body_sha, sqlite3_column_blob(s, 1), 32);
        rc = 0;
    } else {
        rc = rc == SQLITE_DONE ? -ENOENT : -EIO;
    }
    sqlite3_reset(s);
    return rc;
}

int store_idem_put(struct store *st, const char *key, const uint8_t body_sha[32], int64_t sign_id)
{
    sqlite3_stmt *s = stmt(st, Q_IDEM_PUT);

    if (!s)
        return -EIO;
    sqlite3_bind_text(s, 1, key, -1, SQLITE_STATIC);
    sqlite3_bind_blob(s, 2, body_sha, 32, SQLITE_STATIC);
    sqlite3_bind_int64(s, 3, sign_id);
    return step_done(s);
}

/* --- recorded clips --- */

int store_clip_put(struct store *st, const char *name, const char *avatar_id,
                   const struct motion *m)
{
    sqlite3_stmt *s = stmt(st, Q_CLIP_PUT);
    int rc;

    if (!s)
        return -EIO;
    sqlite3_bind_text(s, 1, name, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 2, avatar_id, -1, SQLITE_STATIC);
    sqlite3_bind_int(s, 3, m->fps);
    sqlite3_bind_int(s, 4, m->nbones);
    sqlite3_bind_int(s, 5, m->nframes);
    rc = bind_blob(s, 6, m->frames, sizeof(float) * 3 * (size_t)m->nbones * (size_t)m->nframes);
    if (rc == 0)
        rc = step_done(s);
    sqlite3_clear_bindings(s);
    return rc;
}

int store_clips_get(struct store *st, const char *avatar_id, struct motion **out, int *n)
{
    sqlite3_stmt *s = stmt(st, Q_CLIPS);
    struct motion *clips = NULL;
    int rc, count = 0, cap = 0;

    *out = NULL;
    *n = 0;
    if (!s)
        return -EIO;
    sqlite3_bind_text(s, 1, avatar_id, -1, SQLITE_STATIC);
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        struct motion *m;

        if (count == cap) {
            struct motion *more = realloc(clips, sizeof(*clips) * (size_t)(cap = cap ? 2 * cap : 8));

            if (!more) {
                rc = SQLITE_NOMEM;
                break;
            }
            clips = more;
        }
        m = memset(&clips[count], 0, sizeof(*m));
        m->fps = sqlite3_column_int(s, 0);
        m->nbones = sqlite3_column_int(s, 1);
        m->nframes = sqlite3_column_int(s, 2);
        if (column_copy(s, 3, sizeof(float) * 3 * (size_t)m->nbones * (size_t)m->nframes,
                        (void **)&m->frames) < 0) {
            rc = SQLITE_NOMEM;
            break;
        }
        count++;
    }
    sqlite3_reset(s);
    if (rc != SQLITE_DONE) {
        while (count-- > 0)
            motion_free(&clips[count]);
        free(clips);
        return -EIO;
    }
    *out = clips;
    *n = count;
    return 0;
}
