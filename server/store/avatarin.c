#include "store/avatarin.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include "engine/body.h"
#include "engine/collide.h"

static int fault(struct gltf_fault *f, int rc, const char *field, const char *message)
{
    snprintf(f->field, sizeof(f->field), "%s", field);
    snprintf(f->message, sizeof(f->message), "%s", message);
    return rc;
}

static int name_ok(const char *name)
{
    json_t *j = name ? json_string(name) : NULL; /* NULL for text that is not UTF-8 */
    int ok = j && name[0] != '\0' && strlen(name) < AVATAR_NAME_MAX;

    json_decref(j);
    return ok;
}

/* The id of a name: its ASCII letters (lower-cased) and digits, runs of
 * anything else as one '-', at most 24 characters; "avatar" when none. */
static void slug(const char *name, char *out)
{
    size_t n = 0;

    for (const char *p = name; *p && n < 24; p++) {
        char c = *p;

        if (c >= 'A' && c <= 'Z')
            c = (char)(c - 'A' + 'a');
        if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'))
            out[n++] = c;
        else if (n > 0 && out[n - 1] != '-')
            out[n++] = '-';
    }
    while (n > 0 && out[n - 1] == '-')
        n--;
    out[n] = '\0';
    if (n == 0)
        snprintf(out, AVATAR_ID_MAX, "avatar");
}

/* A free id for name among the stored ones: the slug, or slug-2, -3... */
static int free_id(struct store *st, const char *name, char *id, struct gltf_fault *f)
{
    char ids[AVATARIN_MAX][AVATAR_ID_MAX], base[AVATAR_ID_MAX];
    int n, rc = store_avatar_ids(st, ids, AVATARIN_MAX, &n);

    if (rc < 0)
        return rc;
    if (n >= AVATARIN_MAX)
        return fault(f, -ENOSPC, "body", "the service keeps at most 16 avatars, and has them");
    slug(name, base);
    for (int k = 1; k <= AVATARIN_MAX + 1; k++) {
        int taken = 0;

        if (k == 1)
            snprintf(id, AVATAR_ID_MAX, "%s", base);
        else
            snprintf(id, AVATAR_ID_MAX, "%.24s-%u", base, (unsigned)k % 100u);
        for (int i = 0; i < n; i++)
            taken |= strcmp(ids[i], id) == 0;
        if (!taken)
            return 0;
    }
    return -EIO; /* unreachable: fewer than AVATARIN_MAX are taken */
}

/* Whether the engine can sign on a: its collision shapes fit and every
 * site of the notation is on its body. */
static int signable(const struct avatar *a, struct gltf_fault *f)
{
    struct collide_body *cb = malloc(sizeof(*cb)); /* large: on the heap */
    int rc = cb ? collide_init(a, cb) : -ENOMEM;

    free(cb);
    if (rc == -EINVAL)
        return fault(f, rc, "meshes", "the skin does not cover the torso, neck and head bones, which the collision shapes are fitted to");
    for (int level = 0; rc == 0 && level < LEVEL_N; level++) {
        for (int side = 0; rc == 0 && side < SIDE_N; side++) {
            struct body_site site;

            char msg[160];

            snprintf(msg, sizeof(msg), "the place %s %s, which signs touch, is not on the figure's body skin",
                     phon_id(PHON_LEVEL, level), side == SIDE_LEFT ? "left" : side == SIDE_RIGHT ? "right" : "centre");
            if (body_site(a, level, side, &site) < 0)
                rc = fault(f, -EINVAL, "meshes", msg);
        }
    }
    return rc;
}

int avatarin_import(struct store *st, const uint8_t *data, size_t len, const char *name,
                    struct avatar *out, struct gltf_fault *f)
{
    int rc;

    memset(f, 0, sizeof(*f));
    memset(out, 0, sizeof(*out));
    if (!name_ok(name))
        return fault(f, -EINVAL, "name", "give the avatar a name of 1 to 63 bytes of UTF-8");
    rc = gltfin_read(data, len, out, f);
    if (rc < 0)
        return rc;
    snprintf(out->name, sizeof(out->name), "%s", name);
    out->revision = 1;
    rc = signable(out, f);
    if (rc == 0)
        rc = store_begin(st);
    if (rc < 0)
        goto fail;
    rc = free_id(st, name, out->id, f);
    if (rc == 0)
        rc = store_avatar_put(st, out);
    if (rc == 0)
        rc = store_commit(st);
    if (rc < 0) {
        store_rollback(st);
        goto fail;
    }
    return 0;
fail:
    if (!f->field[0])
        fault(f, rc, "body", rc == -ENOMEM ? "out of memory" : "the avatar could not be stored");
    avatar_free(out);
    return rc;
}
