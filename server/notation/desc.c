#include "notation/desc.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define DEFAULT_SIZE 0.1f

int desc_fail(struct desc_error *err, const char *field, const char *fmt, ...)
{
    va_list ap;

    snprintf(err->field, sizeof(err->field), "%s", field);
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof(err->message), fmt, ap);
    va_end(ap);
    return -EINVAL;
}

/* Parsing state: the path of the object being read, for error fields. */
struct ctx {
    const struct inventory *inv;
    struct desc_error *err;
    char path[DESC_FIELD_MAX];
};

/* path.key into out; a path too long for out is cut (it is only a label). */
static void field_path(const struct ctx *c, const char *key, char *out, size_t len)
{
    int n = snprintf(out, len, "%s%s%s", c->path, c->path[0] ? "." : "", key);

    if (n < 0 || (size_t)n >= len)
        out[len - 1] = '\0';
}

static int fail_at(const struct ctx *c, const char *key, const char *msg)
{
    char f[DESC_FIELD_MAX];

    field_path(c, key, f, sizeof(f));
    return desc_fail(c->err, f, "%s", msg);
}

/* Only the listed keys may appear in object j. */
static int only_keys(const struct ctx *c, const json_t *j, const char *const *keys)
{
    const char *key;
    json_t *v;

    json_object_foreach((json_t *)j, key, v) {
        int known = 0;

        for (const char *const *k = keys; *k && !known; k++)
            known = strcmp(*k, key) == 0;
        if (!known)
            return fail_at(c, key, "unknown field");
    }
    return 0;
}

/* An id of `set` in j[key]; absent: dflt (or an error when dflt < -1). */
static int read_id(const struct ctx *c, const json_t *j, const char *key, int set, int dflt,
                   int *out)
{
    const json_t *v = json_object_get(j, key);
    char msg[DESC_MESSAGE_MAX];

    if (!v) {
        if (dflt < -1)
            return fail_at(c, key, "is required");
        *out = dflt;
        return 0;
    }
    if (!json_is_string(v))
        return fail_at(c, key, "must be a string id");
    *out = phon_find(set, json_string_value(v));
    if (*out < 0) {
        snprintf(msg, sizeof(msg), "unknown id \"%s\"; see %s in GET /api/v1/inventory",
                 json_string_value(v), phon_set_name(set));
        return fail_at(c, key, msg);
    }
    return 0;
}

static int read_number(const struct ctx *c, const json_t *j, const char *key, double min,
                       double max, double dflt, double *out)
{
    const json_t *v = json_object_get(j, key);
    char msg[DESC_MESSAGE_MAX];

    if (!v) {
        *out = dflt;
        return 0;
    }
    if (!json_is_number(v) || json_number_value(v) < min || json_number_value(v) > max ||
        !isfinite(json_number_value(v))) {
        snprintf(msg, sizeof(msg), "must be a number from %g to %g", min, max);
        return fail_at(c, key, msg);
    }
    *out = json_number_value(v);
    return 0;
}

/* Enters object j[key] (which must be an object when present). */
static int enter(struct ctx *c, const json_t *j, const char *key, const json_t **out, int required)
{
    const json_t *v = json_object_get(j, key);
    char p[DESC_FIELD_MAX];

    *out = v;
    if (!v)
        return required ? fail_at(c, key, "is required") : 0;
    if (!json_is_object(v))
        return fail_at(c, key, "must be an object");
    field_path(c, key, p, sizeof(p));
    snprintf(c->path, sizeof(c->path), "%s", p);
    return 0;
}

static void leave(struct ctx *c, const char *saved)
{
    snprintf(c->path, sizeof(c->path), "%s", saved);
}

static int read_handshape(struct ctx *c, const json_t *j, struct handshape *out)
{
    const json_t *v = json_object_get(j, "handshape");
    char p[DESC_FIELD_MAX], msg[DESC_MESSAGE_MAX];
    const struct handshape *named;

    if (!v)
        return fail_at(c, "handshape", "is required");
    if (json_is_string(v)) {
        named = inv_shape(c->inv, json_string_value(v));
        if (!named)
            return fail_at(c, "handshape", "unknown handshape id; see handshapes in GET /api/v1/inventory");
        *out = *named;
        return 0;
    }
    field_path(c, "handshape", p, sizeof(p));
    if (inv_explicit_shape(v, p, out, msg, sizeof(msg)) < 0) {
        /* msg starts with the field's path: split it off for err->field. */
        char *colon = strstr(msg, ": ");

        if (colon)
            *colon = '\0';
        return desc_fail(c->err, msg, "%s", colon ? colon + 2 : "invalid handshape");
    }
    return 0;
}

static int read_location(struct ctx *c, const json_t *j, struct desc_hand *h)
{
    static const char *const keys[] = {"level", "side", "contact", NULL};
    const json_t *loc, *contact;
    char saved[DESC_FIELD_MAX];
    int rc;

    snprintf(saved, sizeof(saved), "%s", c->path);
    rc = enter(c, j, "location", &loc, 1);
    if (rc < 0)
        return rc;
    rc = only_keys(c, loc, keys);
    if (rc == 0)
        rc = read_id(c, loc, "level", PHON_LEVEL, -2, &h->level);
    if (rc == 0)
        rc = read_id(c, loc, "side", PHON_SIDE, SIDE_CENTRE, &h->side);
    contact = json_object_get(loc, "contact");
    if (rc == 0 && contact && !json_is_boolean(contact))
        rc = fail_at(c, "contact", "must be true or false");
    h->contact = json_is_true(contact);
    leave(c, saved);
    return rc;
}

/* A hand. Its palm may be left out when a palm relation sets it, its
 * finger direction when a finger relation does (given: 1 for each). */
static int read_hand(struct ctx *c, const json_t *parent, const char *key, const int given[2],
                     struct desc_hand *h)
{
    static const char *const keys[] = {"handshape", "palm", "fingers", "location", "distance",
                                       NULL};
    const json_t *j;
    char saved[DESC_FIELD_MAX];
    vec3 palm, fingers;
    double dist = 0;
    int rc;

    snprintf(saved, sizeof(saved), "%s", c->path);
    rc = enter(c, parent, key, &j, 1);
    if (rc < 0)
        return rc;
    rc = only_keys(c, j, keys);
    if (rc == 0)
        rc = read_handshape(c, j, &h->shape);
    if (rc == 0)
        rc = read_id(c, j, "palm", PHON_PALM, given[0] ? PALM_AWAY : -2, &h->palm);
    if (rc == 0)
        rc = read_id(c, j, "fingers", PHON_DIRECTION, given[1] ? DIR_UP : -2, &h->fingers);
    if (rc == 0)
        rc = read_location(c, j, h);
    if (rc == 0)
        rc = read_number(c, j, "distance", 0.02, 0.6, 0.0, &dist);
    if (rc == 0 && json_object_get(j, "distance") && h->contact)
        rc = fail_at(c, "distance", "only without contact");
    h->distance = (float)dist;
    /* With a relation the palm or fingers change later; synthesis checks. */
    if (rc == 0 && !given[0] && !given[1]) {
        phon_palm_axis(h->palm, palm);
        phon_direction_axis(h->fingers, fingers);
        if (fabsf(glm_vec3_dot(palm, fingers)) > 0.5f)
            rc = fail_at(c, "fingers", "cannot point the way the palm faces");
    }
    leave(c, saved);
    return rc;
}

/* A circle's starting point (HamNoSys's clock positions): one of the eight
 * points of its plane, seen from its centre. */
static int read_start(struct ctx *c, const json_t *mv, struct desc_movement *m)
{
    static const struct {
        int path;
        const char *points[8];
    } planes[] = {
        {PATH_CIRCLE_CW, {"up", "up_left", "left", "down_left", "down", "down_right", "right", "up_right"}},
        {PATH_CIRCLE_CCW, {"up", "up_left", "left", "down_left", "down", "down_right", "right", "up_right"}},
        {PATH_CIRCLE_H_CW, {"away", "away_left", "left", "self_left", "self", "self_right", "right", "away_right"}},
        {PATH_CIRCLE_H_CCW, {"away", "away_left", "left", "self_left", "self", "self_right", "right", "away_right"}},
        {PATH_CIRCLE_FORWARD, {"up", "up_away", "away", "down_away", "down", "down_self", "self", "up_self"}},
        {PATH_CIRCLE_BACKWARD, {"up", "up_away", "away", "down_away", "down", "down_self", "self", "up_self"}},
    };
    const char *id = json_string_value(json_object_get(mv, "start"));

    m->start = 0;
    if (!json_object_get(mv, "start"))
        return 0;
    for (size_t i = 0; id && i < sizeof(planes) / sizeof(planes[0]); i++)
        for (int k = 0; planes[i].path == m->path && k < 8; k++)
            if (!strcmp(planes[i].points[k], id)) {
                m->start = 1 + phon_find(PHON_MOVE, id);
                return 0;
            }
    return fail_at(c, "start", "a circle's starting point: a direction in the circle's plane "
                   "(up, up_left, ... for circle_cw; away, away_left, ... horizontally; up, up_away, ... sagittally)");
}

/* One of the n names of a movement's field key (absent: 0) into *out. */
static int read_choice(struct ctx *c, const json_t *mv, const char *key, const char *const *names, int n,
                       const char *what, int *out)
{
    const char *id = json_string_value(json_object_get(mv, key));

    *out = 0;
    if (!json_object_get(mv, key))
        return 0;
    for (int i = 0; id && i < n; i++)
        if (!strcmp(names[i], id)) {
            *out = i;
            return 0;
        }
    return fail_at(c, key, what);
}

/* A circle drawn as an ellipse: its long axis, one of four lines of the
 * circle's plane (named by the direction of one end). */
static int read_ellipse(struct ctx *c, const json_t *mv, struct desc_movement *m)
{
    static const struct {
        int path[2];
        const char *axes[4];
    } planes[] = {
        {{PATH_CIRCLE_CW, PATH_CIRCLE_CCW}, {"left", "up", "up_left", "up_right"}},
        {{PATH_CIRCLE_H_CW, PATH_CIRCLE_H_CCW}, {"left", "away", "away_left", "away_right"}},
        {{PATH_CIRCLE_FORWARD, PATH_CIRCLE_BACKWARD}, {"away", "up", "up_away", "up_self"}},
    };
    const char *id = json_string_value(json_object_get(mv, "ellipse"));

    m->ellipse = 0;
    if (!json_object_get(mv, "ellipse"))
        return 0;
    for (size_t i = 0; id && i < sizeof(planes) / sizeof(planes[0]); i++)
        for (int k = 0; (planes[i].path[0] == m->path || planes[i].path[1] == m->path) && k < 4; k++)
            if (!strcmp(planes[i].axes[k], id)) {
                m->ellipse = 1 + phon_find(PHON_MOVE, id);
                return 0;
            }
    return fail_at(c, "ellipse", "a circle's long axis as an ellipse, in its plane: left, up, up_left or "
                   "up_right for circle_cw/ccw; left, away, away_left or away_right horizontally; away, up, "
                   "up_away or up_self sagittally");
}

/* The way an arc (semicircle_up/down/left/right) or a wave travels (its
 * own: to the signer's left; up for the arcs that bulge sideways): any
 * one-handed movement direction but the two along an arc's bulge. */
static int read_travel(struct ctx *c, const json_t *mv, struct desc_movement *m)
{
    static const struct {
        int path;
        const char *along[2]; /* the ways an arc cannot travel: along its bulge */
    } arcs[] = {
        {PATH_SEMICIRCLE_UP, {"up", "down"}},      {PATH_SEMICIRCLE_DOWN, {"up", "down"}},
        {PATH_SEMICIRCLE_LEFT, {"left", "right"}}, {PATH_SEMICIRCLE_RIGHT, {"left", "right"}},
        {PATH_WAVE_SHALLOW, {NULL, NULL}},         {PATH_WAVE_DEEP, {NULL, NULL}},
        {PATH_ZIGZAG, {NULL, NULL}},
    };
    static const char *const two_handed[] = {"together_horizontal", "apart_horizontal", "together_vertical",
                                             "apart_vertical", "alternate_up_down"};
    const char *id = json_string_value(json_object_get(mv, "travel"));
    int found = id ? phon_find(PHON_MOVE, id) : -1;

    m->travel = 0;
    if (!json_object_get(mv, "travel"))
        return 0;
    for (size_t i = 0; found >= 0 && i < sizeof(two_handed) / sizeof(two_handed[0]); i++)
        if (!strcmp(two_handed[i], id))
            found = -1;
    for (size_t i = 0; found >= 0 && i < sizeof(arcs) / sizeof(arcs[0]); i++)
        if (arcs[i].path == m->path && !(arcs[i].along[0] && (!strcmp(arcs[i].along[0], id) ||
                                                              !strcmp(arcs[i].along[1], id)))) {
            m->travel = 1 + found;
            return 0;
        }
    return fail_at(c, "travel", "the way a semicircle_up/down/left/right, a wave or a zigzag travels: a one-handed "
                   "movement direction (left, up, away_left, ...), not along the semicircle's bulge");
}

static int read_movement(struct ctx *c, const json_t *phase, struct desc_phase *p)
{
    static const char *const keys[] = {"direction", "path",       "size",      "repeat", "speed",
                                       "wrist",     "start",      "travel",    "ellipse", "repetition",
                                       "amplitude", "manner",     NULL};
    static const char *const repetitions[DESC_REPEAT_N] = {"from_start", "continue", "reverse"};
    static const char *const amplitudes[DESC_AMP_N] = {"steady", "increasing", "decreasing"};
    static const char *const manners[DESC_MANNER_N] = {"plain", "tense", "halt"};
    const json_t *j;
    char saved[DESC_FIELD_MAX];
    double size, repeat;
    int rc, has_dir, has_path, has_wrist;

    snprintf(saved, sizeof(saved), "%s", c->path);
    p->wrist = -1;
    rc = enter(c, phase, "movement", &j, 0);
    if (rc < 0 || !j)
        return rc;
    has_dir = json_object_get(j, "direction") != NULL;
    has_path = json_object_get(j, "path") != NULL;
    has_wrist = json_object_get(j, "wrist") != NULL;
    rc = only_keys(c, j, keys);
    if (rc == 0 && has_dir + has_path + has_wrist != 1)
        rc = fail_at(c, has_dir + has_path + has_wrist ? "path" : "direction",
                     "give exactly one of direction, path and wrist");
    if (rc == 0)
        rc = read_id(c, j, "direction", PHON_MOVE, -1, &p->movement.direction);
    if (rc == 0)
        rc = read_id(c, j, "path", PHON_PATH, -1, &p->movement.path);
    if (rc == 0)
        rc = read_id(c, j, "wrist", PHON_WRIST, -1, &p->wrist);
    if (rc == 0)
        rc = read_id(c, j, "speed", PHON_SPEED, SPEED_NORMAL, &p->movement.speed);
    if (rc == 0)
        rc = read_number(c, j, "size", 0.02, 0.5, DEFAULT_SIZE, &size);
    if (rc == 0)
        rc = read_number(c, j, "repeat", 1, 6, 1, &repeat);
    if (rc == 0 && repeat != floor(repeat))
        rc = fail_at(c, "repeat", "must be a whole number from 1 to 6");
    if (rc == 0)
        rc = read_start(c, j, &p->movement);
    if (rc == 0)
        rc = read_travel(c, j, &p->movement);
    if (rc == 0)
        rc = read_ellipse(c, j, &p->movement);
    if (rc == 0)
        rc = read_choice(c, j, "repetition", repetitions, DESC_REPEAT_N,
                         "how repetitions follow each other: from_start, continue or reverse",
                         &p->movement.repetition);
    if (rc == 0)
        rc = read_choice(c, j, "amplitude", amplitudes, DESC_AMP_N, "steady, increasing or decreasing",
                         &p->movement.amplitude);
    if (rc == 0)
        rc = read_choice(c, j, "manner", manners, DESC_MANNER_N, "plain, tense or halt", &p->movement.manner);
    p->movement.size = (float)size;
    p->movement.repeat = (int)repeat;
    p->has_movement = rc == 0 && !has_wrist;
    leave(c, saved);
    return rc;
}

static int read_face(struct ctx *c, const json_t *phase, struct desc_phase *p)
{
    static const char *const keys[] = {"brows", "eyes", "mouth", NULL};
    const json_t *j;
    char saved[DESC_FIELD_MAX];
    int rc;

    snprintf(saved, sizeof(saved), "%s", c->path);
    p->brows = p->eyes = p->mouth = -1;
    rc = enter(c, phase, "face", &j, 0);
    if (rc < 0 || !j)
        return rc;
    rc = only_keys(c, j, keys);
    if (rc == 0)
        rc = read_id(c, j, "brows", PHON_BROWS, -1, &p->brows);
    if (rc == 0)
        rc = read_id(c, j, "eyes", PHON_EYES, -1, &p->eyes);
    if (rc == 0)
        rc = read_id(c, j, "mouth", PHON_MOUTH, -1, &p->mouth);
    leave(c, saved);
    return rc;
}

/* Two-handed parts of a phase in a one-handed sign are contradictions. */
static int check_hands(struct ctx *c, const struct desc *d, const json_t *j, struct desc_phase *p)
{
    static const int two_handed_moves[] = {MOVE_TOGETHER_H, MOVE_APART_H, MOVE_TOGETHER_V,
                                           MOVE_APART_V, MOVE_ALTERNATE_UP_DOWN};

    if (d->hands == 2)
        return 0;
    if (json_object_get(j, "other"))
        return fail_at(c, "other", "a one-handed sign has no other hand; set \"hands\": 2");
    if (p->relation >= 0)
        return fail_at(c, "relation", "a two-handed relation in a one-handed sign");
    if (p->finger_relation >= 0)
        return fail_at(c, "finger_relation", "a two-handed relation in a one-handed sign");
    for (size_t i = 0; p->has_movement && i < sizeof(two_handed_moves) / sizeof(int); i++)
        if (p->movement.direction == two_handed_moves[i])
            return fail_at(c, "movement.direction", "a two-handed movement in a one-handed sign");
    return 0;
}

static int read_phase(struct ctx *c, struct desc *d, const json_t *j, struct desc_phase *p)
{
    static const char *const keys[] = {"dominant", "other", "relation", "finger_relation",
                                       "movement", "face", "head", "hold", NULL};
    double hold = 0;
    int given[2], rc;

    if (!json_is_object(j))
        return desc_fail(c->err, c->path, "must be an object");
    rc = only_keys(c, j, keys);
    if (rc == 0)
        rc = read_id(c, j, "relation", PHON_PALM_RELATION, -1, &p->relation);
    if (rc == 0)
        rc = read_id(c, j, "finger_relation", PHON_DIRECTION_RELATION, -1, &p->finger_relation);
    given[0] = p->relation >= 0;
    given[1] = p->finger_relation >= 0;
    if (rc == 0)
        rc = read_hand(c, j, "dominant", given, &p->hand[0]);
    p->other_given = json_object_get(j, "other") != NULL;
    if (rc == 0 && p->other_given)
        rc = read_hand(c, j, "other", given, &p->hand[1]);
    if (rc == 0)
        rc = read_movement(c, j, p);
    if (rc == 0)
        rc = read_face(c, j, p);
    if (rc == 0)
        rc = read_id(c, j, "head", PHON_HEAD, HEAD_NONE, &p->head);
    if (rc == 0)
        rc = read_number(c, j, "hold", 0, 2, 0, &hold);
    p->hold = (float)hold;
    if (rc == 0)
        rc = check_hands(c, d, j, p);
    return rc;
}

int desc_parse(const json_t *j, const struct inventory *inv, struct desc *d,
               struct desc_error *err)
{
    static const char *const keys[] = {"hands", "symmetry", "phases", NULL};
    struct ctx c = {.inv = inv, .err = err};
    const json_t *phases, *hands;
    int rc;

    memset(d, 0, sizeof(*d));
    memset(err, 0, sizeof(*err));
    if (!json_is_object(j))
        return desc_fail(err, "description", "must be an object");
    rc = only_keys(&c, j, keys);
    if (rc < 0)
        return rc;
    hands = json_object_get(j, "hands");
    if (hands && (!json_is_integer(hands) || json_integer_value(hands) < 1 ||
                  json_integer_value(hands) > 2))
        return desc_fail(err, "hands", "must be 1 or 2");
    d->hands = hands ? (int)json_integer_value(hands) : 1;
    rc = read_id(&c, j, "symmetry", PHON_SYMMETRY, SYM_MIRROR, &d->symmetry);
    if (rc < 0)
        return rc;
    if (json_object_get(j, "symmetry") && d->hands == 1)
        return desc_fail(err, "symmetry", "only for two-handed signs");
    phases = json_object_get(j, "phases");
    if (!json_is_array(phases) || json_array_size(phases) < 1 ||
        json_array_size(phases) > DESC_MAX_PHASES)
        return desc_fail(err, "phases", "must be an array of 1 to %d phases", DESC_MAX_PHASES);
    d->nphases = (int)json_array_size(phases);
    for (int i = 0; i < d->nphases; i++) {
        snprintf(c.path, sizeof(c.path), "phases[%d]", i);
        rc = read_phase(&c, d, json_array_get(phases, (size_t)i), &d->phase[i]);
        if (rc < 0)
            return rc;
    }
    return 0;
}
