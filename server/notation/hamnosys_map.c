#include "notation/hamnosys_map.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "notation/desc.h"
#include "notation/phon.h"

/* Sizes and distances: HamNoSys has classes, the native notation metres. */
#define SIZE_SMALL 0.05
#define SIZE_LARGE 0.2
#define DIST_CLOSE_FACE 0.05
#define DIST_CLOSE 0.1
#define DIST_NEUTRAL 0.3 /* signing space in front of the torso */
#define DIST_FAR 0.5
#define HOLD_REST 0.3

/* --- tables shared by reading and writing --- */

enum { S = FSTATE_STRAIGHT, SH = FSTATE_STRAIGHT_HORIZONTAL, B = FSTATE_BENT, HB = FSTATE_HALF_BENT,
       P = FSTATE_PRESSED, DB = FSTATE_DOUBLE_BENT, DH = FSTATE_DOUBLE_HOOKED };

/* The twelve base forms: the fingers they select (bit 0 the index), the
 * selected fingers' state and the others', mutual and thumb positions. */
static const struct base {
    const char *name;
    unsigned sel;
    int active, mutual, thumb, exact;
} bases[] = {
    {"hamfist", 0x0, S, MUTUAL_TOGETHER, THUMB_ACROSS, 1},
    {"hamflathand", 0xF, S, MUTUAL_TOGETHER, THUMB_SIDE, 1},
    {"hamfinger2", 0x1, S, MUTUAL_TOGETHER, THUMB_HOLDS, 1},
    {"hamfinger23", 0x3, S, MUTUAL_TOGETHER, THUMB_HOLDS, 1},
    {"hamfinger23spread", 0x3, S, MUTUAL_SPREAD, THUMB_HOLDS, 1},
    {"hamfinger2345", 0xF, S, MUTUAL_SPREAD, THUMB_ACROSS, 1},
    {"hampinch12", 0x1, HB, MUTUAL_TOGETHER, THUMB_TOUCH_INDEX, 1},
    {"hampinchall", 0xF, HB, MUTUAL_PADS, THUMB_TOUCH_MIDDLE, 1},
    {"hamcee12", 0x1, HB, MUTUAL_TOGETHER, THUMB_OPPOSED, 1},
    {"hamceeall", 0xF, HB, MUTUAL_TOGETHER, THUMB_OPPOSED, 1},
    {"hamceeopen", 0xF, HB, MUTUAL_SPREAD, THUMB_OPPOSED, 1},
    /* the index and thumb apart but not as wide as a C: no own shape */
    {"hampinch12open", 0x1, HB, MUTUAL_TOGETHER, THUMB_OPPOSED, 0},
};
#define NBASES ((int)(sizeof(bases) / sizeof(bases[0])))

static const char *const thumb_mods[] = {"hamthumboutmod", "hamthumbacrossmod", "hamthumbopenmod"};

/* Finger bendings and the finger state each becomes. */
static const struct bend {
    const char *name;
    int state;
} bends[] = {
    {"hamfingerstraightmod", SH}, /* bent at the knuckle only */
    {"hamfingerbendmod", HB},     /* rounded */
    {"hamfingerhookmod", B},      /* hooked */
    {"hamdoublehooked", DH},      /* the end joints bent tight */
    {"hamdoublebent", DB},        /* bent at the knuckle and the middle joint */
};
#define NBENDS ((int)(sizeof(bends) / sizeof(bends[0])))

static const char *const digits[] = {"hamthumb", "hamindexfinger", "hammiddlefinger",
                                     "hamringfinger", "hampinky"};

/* Body sites and the level each becomes. */
static const struct site {
    const char *name;
    int level, exact;
} sites[] = {
    {"hamheadtop", LEVEL_ABOVE_HEAD, 1},   {"hamforehead", LEVEL_FOREHEAD, 1},
    {"hameyebrows", LEVEL_BROWS, 1},       {"hameyes", LEVEL_EYES_EARS, 1},
    {"hamcheek", LEVEL_CHEEKS, 1},         {"hamlips", LEVEL_MOUTH, 1},
    {"hamchin", LEVEL_CHIN, 1},            {"hamunderchin", LEVEL_UNDER_CHIN, 1},
    {"hamshoulders", LEVEL_NECK_SHOULDERS, 1}, {"hamchest", LEVEL_CHEST, 1},
    {"hamstomach", LEVEL_WAIST, 1},        {"hambelowstomach", LEVEL_BELOW_WAIST, 1},
    {"hamneck", LEVEL_NECK_SHOULDERS, 1},  {"hamear", LEVEL_EYES_EARS, 1},
    {"hamneutralspace", LEVEL_CHEST, 1},
    {"hamhead", LEVEL_FOREHEAD, 0},        {"hamnose", LEVEL_CHEEKS, 0},
    {"hamnostrils", LEVEL_CHEEKS, 0},      {"hamearlobe", LEVEL_EYES_EARS, 0},
    {"hamtongue", LEVEL_MOUTH, 0},         {"hamteeth", LEVEL_MOUTH, 0},
    {"hamshouldertop", LEVEL_NECK_SHOULDERS, 0},
    {"hamupperarm", LEVEL_CHEST, 0},       {"hamelbow", LEVEL_WAIST, 0},
    {"hamelbowinside", LEVEL_WAIST, 0},    {"hamlowerarm", LEVEL_WAIST, 0},
    {"hamwristback", LEVEL_CHEST, 0},      {"hamwristpulse", LEVEL_CHEST, 0},
};
#define NSITES ((int)(sizeof(sites) / sizeof(sites[0])))

/* One-letter HamNoSys directions and the native axes (finger direction ids
 * and movement ids agree on these six). */
static const char dir_letters[] = "udlroi";
static const char *const dir_ids[] = {"up", "down", "left", "right", "away", "self"};

/* Palm orientation glyphs are seen along the finger direction: fingers up
 * or down, from above (the glyph's up is away from the body); fingers left
 * or right, from the side (its left is away); fingers away or towards the
 * body, from the front. Returns the native palm id of glyph letter g. */
static const char *palm_of_glyph(const char *fingers, char g)
{
    int vertical = !strcmp(fingers, "up") || !strcmp(fingers, "down");
    int side = !strcmp(fingers, "left") || !strcmp(fingers, "right");

    switch (g) {
    case 'u': return vertical ? "away" : "up";
    case 'd': return vertical ? "self" : "down";
    case 'l': return side ? "away" : "left";
    default: return side ? "self" : "right";
    }
}

static char glyph_of_palm(const char *fingers, const char *palm)
{
    static const char g[] = "udlr";

    for (int i = 0; i < 4; i++)
        if (!strcmp(palm_of_glyph(fingers, g[i]), palm))
            return g[i];
    return 0;
}

static const char *dir_id(char letter)
{
    const char *at = strchr(dir_letters, letter);

    return at && letter ? dir_ids[at - dir_letters] : NULL;
}

static char dir_letter(const char *id)
{
    for (int i = 0; i < 6; i++)
        if (!strcmp(dir_ids[i], id))
            return dir_letters[i];
    return 0;
}

/* The movement diagonals (all twelve that HamNoSys has) and their native
 * ids, for reading and writing. */
static const char *const move_diagonals[][2] = {
    {"ul", "up_left"},   {"ur", "up_right"},   {"dl", "down_left"}, {"dr", "down_right"},
    {"ol", "away_left"}, {"or", "away_right"}, {"il", "self_left"}, {"ir", "self_right"},
    {"uo", "up_away"},   {"ui", "up_self"},    {"do", "down_away"}, {"di", "down_self"},
};
#define NMOVE_DIAGONALS ((int)(sizeof(move_diagonals) / sizeof(move_diagonals[0])))

static const char *move_diagonal(const char *d)
{
    for (int i = 0; i < NMOVE_DIAGONALS; i++)
        if (!strcmp(move_diagonals[i][0], d))
            return move_diagonals[i][1];
    return NULL;
}

/* --- handshapes --- */

struct hs {
    int st[4]; /* index..little, enum phon_finger_state */
    int mutual, thumb;
};

/* A handshape as HamNoSys builds it: base, thumb modifier, the selected
 * fingers, a bending of them all, then single fingers' bendings. */
struct hs_spec {
    int base, thumb;  /* indexes into bases, thumb_mods; thumb -1: none */
    int sel;          /* -1: the base's selection, else a mask of digits */
    int bend;         /* bends index for all selected fingers, or -1 */
    int fbend[4];     /* bends index per finger, or -1 */
    int touch;        /* the finger (0: index) the thumb's tip touches, or -1 */
    int cross;        /* 1: the middle finger crossed over the index */
};

static void hs_eval(const struct hs_spec *sp, struct hs *h)
{
    const struct base *b = &bases[sp->base];
    unsigned sel = sp->sel >= 0 ? (unsigned)sp->sel : b->sel;

    h->mutual = b->mutual;
    h->thumb = b->thumb;
    for (int f = 0; f < 4; f++)
        h->st[f] = sel & (1u << f) ? b->active : P;
    if (sp->sel > 0 && b->thumb >= THUMB_TOUCH_INDEX && b->thumb <= THUMB_TOUCH_LITTLE)
        for (int f = 0; f < 4; f++)
            if (sel & (1u << f)) { /* the thumb touches the first finger selected */
                h->thumb = THUMB_TOUCH_INDEX + f;
                break;
            }
    if (sp->thumb == 0)
        h->thumb = THUMB_OUT;
    else if (sp->thumb == 1)
        h->thumb = THUMB_ACROSS;
    else if (sp->thumb == 2)
        h->thumb = b->thumb == THUMB_ACROSS ? THUMB_SIDE : THUMB_OPPOSED;
    for (int f = 0; f < 4; f++) {
        if (sp->bend >= 0 && (sel & (1u << f)))
            h->st[f] = bends[sp->bend].state;
        if (sp->fbend[f] >= 0)
            h->st[f] = bends[sp->fbend[f]].state;
    }
    if (sp->touch >= 0)
        h->thumb = THUMB_TOUCH_INDEX + sp->touch;
    if (sp->cross)
        h->mutual = MUTUAL_STACKED;
}

static int find_in(const char *const *names, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (!strcmp(names[i], name))
            return i;
    return -1;
}

static int find_base(const char *name)
{
    for (int i = 0; i < NBASES; i++)
        if (!strcmp(bases[i].name, name))
            return i;
    return -1;
}

static int find_bend(const char *name)
{
    for (int i = 0; i < NBENDS; i++)
        if (!strcmp(bends[i].name, name))
            return i;
    return -1;
}

/* The handshape of a native description: an inventory id or an explicit
 * shape. Returns 0 or -EINVAL. */
static int hs_of_json(const json_t *j, const struct inventory *inv, struct hs *h)
{
    static const char *const fnames[] = {"index", "middle", "ring", "little"};
    const json_t *def = NULL, *v;
    size_t i;

    if (json_is_string(j)) {
        json_array_foreach(json_object_get(inv->doc, "handshapes"), i, v)
            if (!strcmp(json_string_value(json_object_get(v, "id")), json_string_value(j)))
                def = v;
    } else if (json_is_object(j)) {
        def = j;
    }
    if (!def)
        return -EINVAL;
    for (int f = 0; f < 4; f++) {
        v = json_object_get(json_object_get(def, "fingers"), fnames[f]);
        h->st[f] = v ? phon_find(PHON_FINGER_STATE, json_string_value(v)) : P;
    }
    v = json_object_get(def, "mutual");
    h->mutual = v ? phon_find(PHON_MUTUAL, json_string_value(v)) : MUTUAL_TOGETHER;
    v = json_object_get(def, "thumb");
    h->thumb = v ? phon_find(PHON_THUMB, json_string_value(v)) : THUMB_SIDE;
    return h->mutual < 0 || h->thumb < 0 ? -EINVAL : 0;
}

static int hs_equal(const struct hs *a, const struct hs *b)
{
    return !memcmp(a->st, b->st, sizeof(a->st)) && a->mutual == b->mutual && a->thumb == b->thumb;
}

/* The native form of a handshape: the inventory's id when one has it. */
static json_t *hs_to_json(const struct hs *h, const struct inventory *inv)
{
    static const char *const fnames[] = {"index", "middle", "ring", "little"};
    const json_t *v;
    struct hs other;
    json_t *fingers;
    size_t i;

    json_array_foreach(json_object_get(inv->doc, "handshapes"), i, v) {
        json_t *id = json_object_get(v, "id");

        if (hs_of_json(id, inv, &other) == 0 && hs_equal(h, &other))
            return json_incref(id);
    }
    fingers = json_object();
    for (int f = 0; f < 4; f++)
        json_object_set_new(fingers, fnames[f], json_string(phon_id(PHON_FINGER_STATE, h->st[f])));
    return json_pack("{s:o, s:s, s:s}", "fingers", fingers, "mutual",
                     phon_id(PHON_MUTUAL, h->mutual), "thumb", phon_id(PHON_THUMB, h->thumb));
}

/* --- reading --- */

struct rhand {
    json_t *shape; /* owned */
    const char *palm, *fingers;
    int level, side, contact;
    double distance;
};

struct rphase {
    struct rhand h[2];
    int other_given;
    const char *relation;
    json_t *movement; /* owned, or NULL */
    int acted;        /* a movement, wrist movement or hamnomotion was read */
    double hold;
};

struct reader {
    const struct hns_ast *a;
    const struct inventory *inv;
    json_t *notes;
    struct hns_error *err;
    int hands, nph, fresh;
    const char *symmetry;
    struct rphase ph[DESC_MAX_PHASES];
};

static const struct hns_node *N(const struct reader *r, int i)
{
    return &r->a->node[i];
}

static const char *name_of(const struct reader *r, int i)
{
    return hns_symbol_name(r->a->node[i].sym);
}

static int cls_of(const struct reader *r, int i)
{
    return hns_symbol_class(r->a->node[i].sym);
}

static void note(struct reader *r, int nd, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Records that node nd's symbol was approximated (as fmt says). */
static void note(struct reader *r, int nd, const char *fmt, ...)
{
    char msg[256];
    va_list ap;

    va_start(ap, fmt);
    vsnprintf(msg, sizeof(msg), fmt, ap);
    va_end(ap);
    json_array_append_new(r->notes, json_pack("{s:i, s:s, s:s}", "position", N(r, nd)->pos,
                                              "symbol", nd >= 0 ? name_of(r, nd) : "", "became", msg));
}

static int rfail(struct reader *r, int nd, const char *msg)
{
    r->err->pos = N(r, nd)->pos;
    snprintf(r->err->name, sizeof(r->err->name), "%s", name_of(r, nd));
    snprintf(r->err->message, sizeof(r->err->message), "%s", msg);
    return -EINVAL;
}

/* Fingers in contact inside a handshape (digits, a finger part or
 * hamcross, a digit): the thumb's tip on a finger, or the middle finger
 * crossed over the index. Returns 0 when nd is not that construction. */
static int finger_contact(struct reader *r, int nd, struct hs_spec *sp)
{
    int lower = 0, upper = -1, part = -1;

    for (int d = N(r, nd)->first; d >= 0; d = N(r, d)->next) {
        int f = find_in(digits, 5, name_of(r, d));

        if (N(r, d)->kind == HN_MOD && (cls_of(r, d) == HC_FINGERPART || !strcmp(name_of(r, d), "hamcross")))
            part = d;
        else if (part < 0 && f >= 0)
            lower |= 1 << f;
        else if (f >= 0)
            upper = f;
    }
    if (part < 0)
        return 0;
    if (!strcmp(name_of(r, part), "hamcross") && ((lower == 1 << 1 && upper == 2) || (lower == 1 << 2 && upper == 1)))
        sp->cross = 1;
    else if (lower == 1 && upper > 0 && (!strcmp(name_of(r, part), "hamfingertip") ||
                                         !strcmp(name_of(r, part), "hamfingerpad")))
        sp->touch = upper - 1;
    else
        note(r, nd, "fingers in contact: left out");
    return 1;
}

static int read_shape(struct reader *r, int nd, struct rhand *h)
{
    struct hs_spec sp = {.base = find_base(name_of(r, nd)), .thumb = -1, .sel = -1, .bend = -1,
                         .fbend = {-1, -1, -1, -1}, .touch = -1};
    struct hs out;

    if (!bases[sp.base].exact)
        note(r, nd, "the open pinch (open_pinch): thumb and index apart");
    for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next) {
        const struct hns_node *k = N(r, c);

        if (k->kind == HN_MOD && cls_of(r, c) == HC_THUMBMOD) {
            if (sp.thumb >= 0)
                note(r, c, "a second thumb modifier: left out");
            else
                sp.thumb = find_in(thumb_mods, 3, name_of(r, c));
        } else if (k->kind == HN_MOD) {
            sp.bend = find_bend(name_of(r, c));
        } else if (k->kind == HN_FINGERS && finger_contact(r, c, &sp)) {
            continue;
        } else if (k->kind == HN_FINGERS) {
            /* digits select fingers; a bending after them bends the last */
            int mask = 0, last = -1, bend = -1;

            for (int d = k->first; d >= 0; d = N(r, d)->next) {
                int f = find_in(digits, 5, name_of(r, d));

                if (N(r, d)->kind == HN_MOD) {
                    bend = find_bend(name_of(r, d));
                } else if (f > 0) {
                    if (last >= 0)
                        mask |= 1 << last;
                    last = f - 1;
                } else {
                    note(r, d, "the thumb among the fingers: left out (the thumb modifiers place it)");
                }
            }
            if (bend >= 0 && last >= 0)
                sp.fbend[last] = bend;
            else if (last >= 0)
                mask |= 1 << last;
            if (mask)
                sp.sel = mask;
        } else if (k->kind == HN_BETWEEN) {
            note(r, c, "a handshape between two: the first");
        }
    }
    hs_eval(&sp, &out);
    json_decref(h->shape);
    h->shape = hs_to_json(&out, r->inv);
    return h->shape ? 0 : -ENOMEM;
}

/* The direction letters after a symbol's family prefix ("hammove" + "ul"). */
static const char *dir_suffix(const char *name, const char *prefix)
{
    return name + strlen(prefix);
}

static int read_ori(struct reader *r, int nd, struct rhand *h)
{
    const struct hns_node *k = N(r, nd);

    if (k->kind == HN_EXTFINGER) {
        const char *d = dir_suffix(name_of(r, nd), "hamextfinger");

        /* a diagonal lies 45 degrees from two axes; HamNoSys names the
         * leading one first (the native notation has no diagonal fingers:
         * the arm does not hold them yet, tests/meaning) */
        h->fingers = dir_id(d[0]);
        if (d[1])
            note(r, nd, "fingers %s approximated to the nearest of the 6 axes: %s (its first letter)",
                 move_diagonal(d) ? move_diagonal(d) : d, h->fingers);
    } else {
        const char *d = dir_suffix(name_of(r, nd), "hampalm");

        h->palm = palm_of_glyph(h->fingers ? h->fingers : "away", d[0]);
        if (d[1])
            note(r, nd, "palm glyph %s (a diagonal) approximated to the nearest of the 6 axes: %s (its first letter)",
                 d, h->palm);
    }
    for (int c = k->first; c >= 0; c = N(r, c)->next) {
        if (N(r, c)->kind == HN_EXTFINGER)
            note(r, c, "a secondary finger direction: left out");
        else if (N(r, c)->kind == HN_BETWEEN)
            note(r, c, "a direction between two: the first");
        else
            note(r, c, "relative orientation: read as absolute");
    }
    return 0;
}

static int site_level(const char *name, int *exact)
{
    for (int i = 0; i < NSITES; i++)
        if (!strcmp(sites[i].name, name)) {
            *exact = sites[i].exact;
            return sites[i].level;
        }
    *exact = 0;
    return LEVEL_CHEST; /* a part of the other hand: in front of the chest */
}

static void read_site(struct reader *r, int nd, struct rhand *h)
{
    const struct hns_node *k = N(r, nd);
    int exact;

    h->level = site_level(k->sym >= 0 ? name_of(r, nd) : "", &exact);
    h->side = SIDE_CENTRE;
    if (!exact)
        note(r, nd, "location: %s", phon_id(PHON_LEVEL, h->level));
    for (int c = k->first; c >= 0; c = N(r, c)->next) {
        const char *m = name_of(r, c);

        if (N(r, c)->kind != HN_MOD)
            continue; /* the fingers of a hand part: the note above covers them */
        if (!strcmp(m, "hamlrat") || !strcmp(m, "hamlrbeside")) {
            /* written left of the site (the viewer's left): the signer's right */
            h->side = N(r, c)->pos < k->pos ? SIDE_RIGHT : SIDE_LEFT;
            if (!strcmp(m, "hamlrbeside"))
                note(r, c, "side %s", phon_id(PHON_SIDE, h->side));
        } else {
            note(r, c, "left out");
        }
    }
}

static int read_loc(struct reader *r, int nd, struct rhand *h)
{
    int nsites = 0;

    h->contact = 0;
    h->distance = 0;
    for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next) {
        const struct hns_node *k = N(r, c);
        const char *m = name_of(r, c);

        if (k->kind == HN_SITE && nsites++ == 0) {
            read_site(r, c, h);
        } else if (k->kind == HN_SITE) {
            /* "hand part, contact, site": the part that touches is not modelled */
            note(r, c, "the location of the hand part before it");
            read_site(r, c, h);
        } else if (k->kind == HN_BETWEEN) {
            note(r, c, "a location between two: the first");
        } else if (k->kind == HN_CONTACT) {
            if (!strcmp(m, "hamtouch")) {
                h->contact = 1;
            } else if (!strcmp(m, "hamclose")) {
                h->distance = -1; /* close: how close depends on the level */
            } else if (!strcmp(m, "hamarmextended")) {
                h->distance = DIST_FAR;
            } else if (!strcmp(m, "hambehind")) {
                note(r, c, "in front, not behind");
            } else {
                h->contact = 1;
                note(r, c, "contact");
            }
        } else {
            note(r, c, "the non-dominant hand's location: the dominant's");
        }
    }
    if (h->contact)
        h->distance = 0;
    else if (h->distance < 0)
        h->distance = h->level >= LEVEL_NECK_SHOULDERS ? DIST_CLOSE : DIST_CLOSE_FACE;
    else if (h->distance == 0 && h->level >= LEVEL_NECK_SHOULDERS)
        h->distance = DIST_NEUTRAL;
    return 0;
}

static int read_hand_items(struct reader *r, int nd, struct rhand *h)
{
    for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next) {
        int k = N(r, c)->kind, rc = 0;

        if (k == HN_SHAPE)
            rc = read_shape(r, c, h);
        else if (k == HN_EXTFINGER || k == HN_PALM)
            rc = read_ori(r, c, h);
        else if (k == HN_LOC)
            rc = read_loc(r, c, h);
        if (rc < 0)
            return rc;
    }
    return 0;
}

/* The mirror image of a hand's directions, for the other hand. */
static const char *mirror(const char *id)
{
    if (!id)
        return id;
    return !strcmp(id, "left") ? "right" : !strcmp(id, "right") ? "left" : id;
}

static void copy_hand(struct rhand *to, const struct rhand *from)
{
    json_t *s = json_incref(from->shape);

    json_decref(to->shape);
    *to = *from;
    to->shape = s;
}

/* The other hand as the mirror image of the dominant. */
static void mirror_hand(struct rhand *other, const struct rhand *dom)
{
    copy_hand(other, dom);
    other->palm = mirror(dom->palm);
    other->fingers = mirror(dom->fingers);
    other->side = dom->side == SIDE_LEFT ? SIDE_RIGHT : dom->side == SIDE_RIGHT ? SIDE_LEFT : SIDE_CENTRE;
}

/* A split: each hand's items; what one hand leaves out it has as before. */
static int read_split(struct reader *r, int nd, struct rphase *ph)
{
    int hand = 0, rc = 0;

    if (!ph->other_given)
        mirror_hand(&ph->h[1], &ph->h[0]);
    for (int c = N(r, nd)->first; c >= 0 && rc == 0; c = N(r, c)->next)
        if (N(r, c)->kind == HN_HAND)
            rc = read_hand_items(r, c, &ph->h[hand++ ? 1 : 0]);
    ph->other_given = 1;
    r->hands = 2;
    return rc;
}

/* Palm relations written as a hand constellation: the palms of the two
 * hands, the parts that meet and the contact. */
static const struct relation {
    const char *id, *dom_palm, *other_palm, *part, *contact;
} relations[] = {
    {"facing_horizontal", "left", "right", "hampalm", "hamclose"},
    {"up_down_stacked", "down", "up", "hampalm", "hamclose"},
    {"facing_vertical_pads", "left", "right", "hamfingerpad", "hamtouch"},
    {"up_backs_touching", "up", "up", "hamhandback", "hamtouch"},
    {"both_self_apart", "self", "self", "hamhandback", "hamclose"},
    {"facing_touching", "left", "right", "hampalm", "hamtouch"},
    {"up_down_touching", "down", "up", "hampalm", "hamtouch"},
    {"down_index_sides", "down", "down", "hamthumbside", "hamtouch"},
    {"away_index_sides", "away", "away", "hamthumbside", "hamtouch"},
};
#define NRELATIONS ((int)(sizeof(relations) / sizeof(relations[0])))

/* The palm relation that a constellation's location node `loc` (hand
 * part, contact, hand part) and the dominant palm make. */
static void apply_relation(struct reader *r, int nd, int loc, struct rphase *ph)
{
    const char *part = NULL, *contact = NULL;

    for (int c = loc >= 0 ? N(r, loc)->first : -1; c >= 0; c = N(r, c)->next) {
        if (N(r, c)->kind == HN_SITE && !part && N(r, c)->sym >= 0)
            part = name_of(r, c);
        else if (N(r, c)->kind == HN_CONTACT)
            contact = name_of(r, c);
    }
    r->hands = 2;
    for (int i = 0; part && contact && i < NRELATIONS; i++)
        if (!strcmp(relations[i].part, part) && !strcmp(relations[i].contact, contact) &&
            ph->h[0].palm && !strcmp(relations[i].dom_palm, ph->h[0].palm)) {
            ph->relation = relations[i].id;
            return;
        }
    note(r, nd, "the hands' constellation: the mirror image, without contact");
}

static int read_constellation(struct reader *r, int nd, struct rphase *ph)
{
    int loc = -1;

    for (int h = N(r, nd)->first; h >= 0; h = N(r, h)->next)
        if (N(r, h)->kind == HN_HAND && N(r, N(r, h)->first)->kind == HN_LOC)
            loc = N(r, h)->first;
    apply_relation(r, nd, loc, ph);
    return 0;
}

/* A constellation among the movements: hamparbegin part contact part
 * hamparend, read as one movement to a location. Returns its location
 * node, or -1. */
static int constellation_action(const struct reader *r, int nd)
{
    int m = N(r, nd)->first, loc, parts = 0;

    if (m < 0 || N(r, m)->next >= 0 || N(r, m)->kind != HN_MOTION || N(r, m)->sym >= 0)
        return -1;
    loc = N(r, m)->first;
    if (loc < 0 || N(r, loc)->kind != HN_LOC)
        return -1;
    for (int c = N(r, loc)->first; c >= 0; c = N(r, c)->next)
        if (N(r, c)->kind == HN_SITE && N(r, c)->sym >= 0 &&
            (cls_of(r, c) == HC_HANDPART || cls_of(r, c) == HC_FINGERPART))
            parts++;
    return parts == 2 ? loc : -1;
}

static void phase_free(struct rphase *ph)
{
    json_decref(ph->h[0].shape);
    json_decref(ph->h[1].shape);
    json_decref(ph->movement);
    memset(ph, 0, sizeof(*ph));
}

/* Starts the next phase from the current one's hands. */
static int new_phase(struct reader *r, int nd)
{
    struct rphase *cur = &r->ph[r->nph - 1], *nx;

    if (r->nph >= DESC_MAX_PHASES)
        return rfail(r, nd, "more movements than the 8 phases of a description");
    nx = &r->ph[r->nph++];
    memset(nx, 0, sizeof(*nx));
    copy_hand(&nx->h[0], &cur->h[0]);
    copy_hand(&nx->h[1], &cur->h[1]);
    nx->other_given = cur->other_given;
    return 0; /* a relation holds for the phase that states it */
}

/* The movement object of the current phase, made when first needed. */
static json_t *movement(struct reader *r)
{
    struct rphase *ph = &r->ph[r->nph - 1];

    if (!ph->movement)
        ph->movement = json_object();
    return ph->movement;
}

static void read_repeat(struct reader *r, int c, json_t *mv)
{
    const char *m = name_of(r, c);
    int n = !strcmp(m, "hamrepeatfromstart") || !strcmp(m, "hamrepeatcontinue") ||
                    !strcmp(m, "hamrepeatreverse") ? 2 : 3;

    if (!strcmp(m, "hamalternatingmotion")) {
        if (r->hands == 2)
            r->symmetry = "alternate";
        else
            note(r, c, "left out: one hand");
        return;
    }
    if (!strncmp(m, "hamrepeatcontinue", strlen("hamrepeatcontinue")))
        json_object_set_new(mv, "repetition", json_string("continue"));
    else if (!strcmp(m, "hamrepeatreverse"))
        json_object_set_new(mv, "repetition", json_string("reverse"));
    json_object_set_new(mv, "repeat", json_integer(n));
}

/* A modifier of an action that applies to any movement: size, manner,
 * repetition, contact; the shape modifiers (arc, wave, clock) the callers
 * read. */
static void read_mod(struct reader *r, int c, json_t *mv)
{
    const char *m = name_of(r, c);
    int k = cls_of(r, c);

    if (N(r, c)->kind == HN_REPEAT)
        read_repeat(r, c, mv);
    else if (k == HC_SIZE)
        json_object_set_new(mv, "size", json_real(!strcmp(m, "hamsmallmod") ? SIZE_SMALL : SIZE_LARGE));
    else if (!strcmp(m, "hamfast") || !strcmp(m, "hamslow"))
        json_object_set_new(mv, "speed", json_string(m + 3));
    else if (!strcmp(m, "hamtense") || !strcmp(m, "hamhalt"))
        json_object_set_new(mv, "manner", json_string(m + 3));
    else if (!strcmp(m, "hamrest"))
        r->ph[r->nph - 1].hold = HOLD_REST;
    else if (k == HC_INCDEC) /* after a circle: a spiral */
        json_object_set_new(mv, "amplitude", json_string(m + 3));
    else if (k == HC_MANNER || N(r, c)->kind == HN_CONTACT || N(r, c)->kind == HN_BETWEEN)
        note(r, c, "left out");
}

static void read_common_mods(struct reader *r, int nd, json_t *mv)
{
    for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next)
        read_mod(r, c, mv);
}

/* The arcs and waves a straight movement's modifier makes: the path, the
 * way it travels of its own (HamNoSys letters) and the two ways it cannot
 * travel (along an arc's bulge). */
static const struct arc {
    const char *mod, *path, *own, *along[2];
} arcs[] = {
    {"hamarcu", "semicircle_up", "l", {"u", "d"}},   {"hamarcd", "semicircle_down", "l", {"u", "d"}},
    {"hamarcl", "semicircle_left", "u", {"l", "r"}}, {"hamarcr", "semicircle_right", "u", {"l", "r"}},
    {"hamwavy", "wave_shallow", "l", {"", ""}},      {"hamzigzag", "zigzag", "l", {"", ""}},
};
#define NARCS ((int)(sizeof(arcs) / sizeof(arcs[0])))

/* A straight movement with its arc or wave: a direction or a path. */
static void read_straight(struct reader *r, int nd, json_t *mv)
{
    const char *d = dir_suffix(name_of(r, nd), "hammove");
    const char *dir = d[1] ? move_diagonal(d) : dir_id(d[0]);
    const struct arc *a = NULL;

    for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next)
        for (int i = 0; i < NARCS; i++)
            if (!strcmp(name_of(r, c), arcs[i].mod))
                a = &arcs[i];
    if (a && !strcmp(a->mod, "hamarcd") && !strcmp(d, "ul")) {
        json_object_set_new(mv, "path", json_string("curve"));
        return;
    }
    if (a) {
        /* arcs and waves travel any way but along an arc's bulge (a native "travel") */
        int along = !strcmp(d, a->along[0]) || !strcmp(d, a->along[1]);

        if (dir && !along && strcmp(d, a->own))
            json_object_set_new(mv, "travel", json_string(dir));
        else if (strcmp(d, a->own))
            note(r, nd, "%s, travelling %s", a->path, dir_id(a->own[0]));
        json_object_set_new(mv, "path", json_string(a->path));
        return;
    }
    if (!dir) {
        dir = dir_id(d[0]);
        note(r, nd, "%s", dir);
    }
    json_object_set_new(mv, "direction", json_string(dir));
}

/* Circles by the axis HamNoSys names, turning by the right-hand rule: o
 * (away) anticlockwise as the viewer sees it, u anticlockwise seen from
 * above, l (the signer's left) with its top moving away. An oblique axis
 * takes the plane of its first letter. */
static const char *const circles[][2] = {
    {"o", "circle_ccw"}, {"i", "circle_cw"}, {"u", "circle_horizontal_ccw"},
    {"d", "circle_horizontal_cw"}, {"l", "circle_forward"}, {"r", "circle_backward"},
};

/* Clock positions, where a circle starts, are seen as palm glyphs are:
 * a frontal circle from the front (the clock's up is up, its left the
 * signer's left), a horizontal one from above (its up is away from the
 * body), a sagittal one from the side (its left is away). Per plane: the
 * point at the clock's up, down, left and right, and the native path's own
 * start. */
static const struct clock_plane {
    const char *paths[2];
    const char *u, *d, *l, *r, *own;
} clock_planes[] = {
    {{"circle_cw", "circle_ccw"}, "up", "down", "left", "right", "up"},
    {{"circle_horizontal_cw", "circle_horizontal_ccw"}, "away", "self", "left", "right", "self"},
    {{"circle_forward", "circle_backward"}, "up", "down", "away", "self", "up"},
};

static const struct clock_plane *clock_plane(const char *path)
{
    for (int i = 0; path && i < 3; i++)
        if (!strcmp(clock_planes[i].paths[0], path) || !strcmp(clock_planes[i].paths[1], path))
            return &clock_planes[i];
    return NULL;
}

/* The starting point (a movement direction id) of clock letters c ("ul")
 * in plane pl, into out; an ellipse's long axis likewise (h: the clock's
 * left, v: its up). */
static void clock_start(const struct clock_plane *pl, const char *c, char *out, size_t len)
{
    const char *v = NULL, *h = NULL;

    for (; *c; c++)
        if (*c == 'u' || *c == 'd' || *c == 'v')
            v = *c == 'd' ? pl->d : pl->u;
        else if (*c == 'l' || *c == 'r' || *c == 'h')
            h = *c == 'r' ? pl->r : pl->l;
    snprintf(out, len, "%s%s%s", v ? v : "", v && h ? "_" : "", h ? h : "");
}

static void read_circle(struct reader *r, int nd, json_t *mv)
{
    const char *d = dir_suffix(name_of(r, nd), "hamcircle");
    const struct clock_plane *pl;
    int clocks = 0;
    char start[32];

    for (int i = 0; i < 6; i++)
        if (d[0] == circles[i][0][0])
            json_object_set_new(mv, "path", json_string(circles[i][1]));
    if (d[1])
        note(r, nd, "%s", json_string_value(json_object_get(mv, "path")));
    pl = clock_plane(json_string_value(json_object_get(mv, "path")));
    for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next) {
        if (cls_of(r, c) == HC_ELLIPSE) { /* its long axis, seen as the clock is */
            clock_start(pl, dir_suffix(name_of(r, c), "hamellipse"), start, sizeof(start));
            json_object_set_new(mv, "ellipse", json_string(start));
        }
        if (cls_of(r, c) != HC_CLOCK)
            continue;
        if (clocks++ || !strcmp(name_of(r, c), "hamclockfull")) {
            note(r, c, "a whole circle from its starting point");
            continue;
        }
        clock_start(pl, dir_suffix(name_of(r, c), "hamclock"), start, sizeof(start));
        if (strcmp(start, pl->own))
            json_object_set_new(mv, "start", json_string(start));
    }
}

static int read_action(struct reader *r, int nd);

/* Three halting strokes, each from where the last ended, are the native
 * stop-and-start speed (intermittent: the writer spells it so). */
static void stop_and_start(json_t *mv)
{
    const char *manner = json_string_value(json_object_get(mv, "manner"));
    const char *how = json_string_value(json_object_get(mv, "repetition"));

    if (!manner || strcmp(manner, "halt") || !how || strcmp(how, "continue") ||
        json_integer_value(json_object_get(mv, "repeat")) != 3 || json_object_get(mv, "speed"))
        return;
    json_object_del(mv, "manner");
    json_object_del(mv, "repetition");
    json_object_del(mv, "repeat");
    json_object_set_new(mv, "speed", json_string("intermittent"));
}

static int new_phase_if_acted(struct reader *r, int nd)
{
    return r->ph[r->nph - 1].acted ? new_phase(r, nd) : 0;
}

/* Both hands to a location each (hamparbegin loc hamplus loc hamparend). */
static int read_two_locs(struct reader *r, int a, int b)
{
    struct rphase *ph;

    if (new_phase(r, a) < 0)
        return -EINVAL;
    ph = &r->ph[r->nph - 1];
    r->fresh = 1;
    ph->other_given = 1;
    r->hands = 2;
    return read_loc(r, N(r, a)->first, &ph->h[0]) < 0 ? -EINVAL : read_loc(r, N(r, b)->first, &ph->h[1]);
}

/* Two hands moving differently: the pairs the native notation names. */
static int read_two_moves(struct reader *r, int nd)
{
    static const char *const pairs[][3] = {
        {"hammovel", "hammover", "together_horizontal"}, {"hammover", "hammovel", "apart_horizontal"},
        {"hammoved", "hammoveu", "together_vertical"},   {"hammoveu", "hammoved", "apart_vertical"},
    };
    const char *a = NULL, *b = NULL;
    int seen_plus = 0, first = -1;

    int la = -1, lb = -1;
    const char *saved = r->symmetry;

    for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next) {
        const struct hns_node *k = N(r, c);
        int is_loc = k->kind == HN_MOTION && k->sym < 0 && N(r, k->first)->kind == HN_LOC;

        if (k->kind == HN_PLUSMARK)
            seen_plus = 1;
        else if (is_loc && !seen_plus && la < 0)
            la = c;
        else if (is_loc && seen_plus && lb < 0)
            lb = c;
        else if (k->kind == HN_MOTION && k->sym >= 0 && !seen_plus && !a)
            a = name_of(r, first = c);
        else if (k->kind == HN_MOTION && k->sym >= 0 && seen_plus && !b)
            b = name_of(r, c);
    }
    if (la >= 0 && lb >= 0 && !a && !b)
        return read_two_locs(r, la, lb);
    for (int i = 0; a && b && i < 4; i++)
        if (!strcmp(a, pairs[i][0]) && !strcmp(b, pairs[i][1])) {
            json_t *mv;

            if (new_phase_if_acted(r, nd) < 0)
                return -EINVAL;
            mv = movement(r);
            r->hands = 2;
            /* up and down in turn: apart vertically, alternating */
            json_object_set_new(mv, "direction", json_string(pairs[i][2]));
            read_common_mods(r, first, mv);
            read_common_mods(r, nd, mv);
            if (i == 3 && r->symmetry && !strcmp(r->symmetry, "alternate") &&
                !(saved && !strcmp(saved, "alternate"))) {
                json_object_set_new(mv, "direction", json_string("alternate_up_down"));
                r->symmetry = saved;
            }
            r->ph[r->nph - 1].acted = 1;
            r->fresh = 0;
            return 0;
        }
    note(r, nd, "the dominant hand's movement; the other hand moves as its image");
    for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next)
        if (N(r, c)->kind == HN_PLUSMARK)
            break;
        else if (read_action(r, c) < 0)
            return -EINVAL;
    return 0;
}

/* Sequences the native notation has as one path. */
static int read_seq_pattern(struct reader *r, int nd)
{
    static const char *const pats[][5] = {
        {"semicircle_away", "hammoveol", "hammoveil", NULL, NULL},
        {"semicircle_self", "hammoveil", "hammoveol", NULL, NULL},
        {"rhombus", "hammovedl", "hammovedr", "hammoveur", "hammoveul"},
        {"stepped", "hammovel", "hammoved", NULL, NULL},
    };
    const char *seq[5] = {0};
    int n = 0, first_repeat = -1;

    for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next) {
        const struct hns_node *k = N(r, c);

        if (k->kind == HN_REPEAT && first_repeat < 0)
            first_repeat = c;
        else if (k->kind == HN_MOTION && k->sym >= 0 && k->first < 0 && n < 5)
            seq[n++] = name_of(r, c);
        else if (k->kind != HN_REPEAT && k->kind != HN_MOD)
            return 0;
    }
    for (int i = 0; i < 4; i++) {
        int len = 0, stepped = i == 3;
        json_t *mv;

        while (len < 4 && pats[i][len + 1])
            len++;
        if (len != n)
            continue;
        for (int k = 0; k < n && len; k++)
            if (strcmp(seq[k], pats[i][k + 1]))
                len = 0;
        if (!len || (stepped && (first_repeat < 0 ||
                                 strcmp(name_of(r, first_repeat), "hamrepeatcontinueseveral"))))
            continue;
        if (new_phase_if_acted(r, nd) < 0)
            return -EINVAL;
        mv = movement(r);
        json_object_set_new(mv, "path", json_string(pats[i][0]));
        for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next)
            if (!(stepped && c == first_repeat) && N(r, c)->kind != HN_MOTION)
                read_mod(r, c, mv);
        r->ph[r->nph - 1].acted = 1;
        r->fresh = 0;
        return 1;
    }
    return 0;
}

static int read_replace(struct reader *r, int nd)
{
    struct rphase *ph;

    if (!r->fresh && new_phase(r, nd) < 0)
        return -EINVAL;
    r->fresh = 1;
    ph = &r->ph[r->nph - 1];
    for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next) {
        int k = N(r, c)->kind, rc = 0;

        if (k == HN_SHAPE)
            rc = read_shape(r, c, &ph->h[0]);
        else if (k == HN_EXTFINGER || k == HN_PALM)
            rc = read_ori(r, c, &ph->h[0]);
        else if (k == HN_SPLIT)
            rc = read_split(r, c, ph);
        if (rc < 0)
            return rc;
    }
    return 0;
}

static int read_motion(struct reader *r, int nd)
{
    const struct hns_node *k = N(r, nd);
    const char *m = name_of(r, nd);
    int c = cls_of(r, nd);
    json_t *mv;

    if (k->sym < 0 && N(r, k->first)->kind == HN_LOC) { /* to a location */
        if (new_phase(r, nd) < 0)
            return -EINVAL;
        r->fresh = 1;
        return read_loc(r, k->first, &r->ph[r->nph - 1].h[0]);
    }
    if (k->sym < 0) { /* into contact where the hand is */
        if (new_phase(r, nd) < 0)
            return -EINVAL;
        r->fresh = 1;
        r->ph[r->nph - 1].h[0].contact = 1;
        r->ph[r->nph - 1].h[0].distance = 0;
        if (strcmp(name_of(r, k->first), "hamtouch"))
            note(r, k->first, "a movement into contact");
        return 0;
    }
    if (c == HC_MOVEOTHER) {
        note(r, nd, "left out: no movement");
        return 0;
    }
    if (new_phase_if_acted(r, nd) < 0)
        return -EINVAL;
    r->ph[r->nph - 1].acted = 1;
    r->fresh = 0;
    if (c == HC_NOMOTION) {
        read_common_mods(r, nd, movement(r));
        if (json_object_size(r->ph[r->nph - 1].movement) == 0) {
            json_decref(r->ph[r->nph - 1].movement);
            r->ph[r->nph - 1].movement = NULL;
        } else {
            note(r, nd, "a movement's manner without a movement: left out");
            json_decref(r->ph[r->nph - 1].movement);
            r->ph[r->nph - 1].movement = NULL;
        }
        return 0;
    }
    mv = movement(r);
    if (c == HC_STRAIGHT)
        read_straight(r, nd, mv);
    else if (c == HC_CIRCLE)
        read_circle(r, nd, mv);
    else if (!strcmp(m, "hamtwisting"))
        json_object_set_new(mv, "wrist", json_string("twist"));
    else if (!strcmp(m, "hamnodding"))
        json_object_set_new(mv, "wrist", json_string("nod"));
    else if (!strcmp(m, "hamswinging"))
        json_object_set_new(mv, "wrist", json_string("wag"));
    else if (c == HC_FINGERPLAY)
        json_object_set_new(mv, "wrist", json_string("finger_play"));
    else { /* stirring: a small circle */
        json_object_set_new(mv, "path", json_string(!strcmp(m, "hamstircw") ? "circle_cw" : "circle_ccw"));
        note(r, nd, "a circle");
    }
    read_common_mods(r, nd, mv);
    stop_and_start(mv);
    for (int t = k->first; t >= 0; t = N(r, t)->next)
        if (N(r, t)->kind == HN_LOC) { /* where the movement ends: the next key state */
            if (new_phase(r, t) < 0)
                return -EINVAL;
            r->fresh = 1;
            read_loc(r, t, &r->ph[r->nph - 1].h[0]);
        }
    return 0;
}

/* Applies a group's own modifiers (after its closing bracket) to the
 * movement of the phase it ended in. */
static void group_mods(struct reader *r, int nd)
{
    json_t *mv = r->ph[r->nph - 1].movement;

    if (mv)
        read_common_mods(r, nd, mv);
    else
        for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next)
            if (N(r, c)->kind == HN_REPEAT || N(r, c)->kind == HN_MOD)
                note(r, c, "left out: no movement to repeat");
}

static int is_action(int kind)
{
    return kind == HN_MOTION || kind == HN_REPLACE || kind == HN_SEQ || kind == HN_PAR ||
           kind == HN_FUSION || kind == HN_ALT;
}

static int read_action(struct reader *r, int nd)
{
    int kind = N(r, nd)->kind, rc, seen = 0;

    switch (kind) {
    case HN_MOTION:
        return read_motion(r, nd);
    case HN_REPLACE:
        return read_replace(r, nd);
    case HN_SEQ:
        rc = read_seq_pattern(r, nd);
        if (rc != 0)
            return rc < 0 ? rc : 0;
        for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next)
            if (is_action(N(r, c)->kind) && read_action(r, c) < 0)
                return -EINVAL;
        group_mods(r, nd);
        return 0;
    case HN_PAR:
        if ((rc = constellation_action(r, nd)) >= 0) {
            if (!r->fresh && new_phase(r, nd) < 0)
                return -EINVAL;
            r->fresh = 1;
            apply_relation(r, nd, rc, &r->ph[r->nph - 1]);
            return 0;
        }
        for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next)
            if (N(r, c)->kind == HN_PLUSMARK)
                return read_two_moves(r, nd);
        __attribute__((fallthrough)); /* one hand doing two things at once */
    case HN_FUSION:
    case HN_ALT:
        for (int c = N(r, nd)->first; c >= 0; c = N(r, c)->next) {
            if (N(r, c)->kind == HN_PLUSMARK)
                break;
            if (!is_action(N(r, c)->kind))
                continue;
            if (seen++) {
                note(r, c, kind == HN_ALT ? "an alternative: the first is used"
                                          : "at the same time as the one before: left out");
                continue;
            }
            if (read_action(r, c) < 0)
                return -EINVAL;
        }
        group_mods(r, nd);
        return 0;
    default:
        return 0;
    }
}

static json_t *hand_json(const struct rhand *h)
{
    json_t *o = json_pack("{s:O, s:s, s:{s:s, s:s, s:b}}", "handshape", h->shape, "fingers",
                          h->fingers, "location", "level", phon_id(PHON_LEVEL, h->level), "side",
                          phon_id(PHON_SIDE, h->side), "contact", h->contact);

    if (o)
        json_object_set_new(o, "palm", json_string(h->palm));
    if (o && h->distance > 0)
        json_object_set_new(o, "distance", json_real(h->distance));
    return o;
}

static json_t *build(struct reader *r, const struct hnsmap_face *face)
{
    json_t *d = json_pack("{s:i}", "hands", r->hands), *phases = json_array();

    if (r->hands == 2 && r->symmetry)
        json_object_set_new(d, "symmetry", json_string(r->symmetry));
    for (int i = 0; i < r->nph; i++) {
        const struct rphase *ph = &r->ph[i];
        json_t *p = json_pack("{s:o}", "dominant", hand_json(&ph->h[0]));

        if (r->hands == 2 && ph->other_given)
            json_object_set_new(p, "other", hand_json(&ph->h[1]));
        if (r->hands == 2 && ph->relation)
            json_object_set_new(p, "relation", json_string(ph->relation));
        if (ph->movement && json_object_size(ph->movement))
            json_object_set(p, "movement", ph->movement);
        if (ph->hold > 0)
            json_object_set_new(p, "hold", json_real(ph->hold));
        if (i == 0 && face && (face->brows || face->eyes || face->mouth)) {
            json_t *f = json_object();

            if (face->brows)
                json_object_set_new(f, "brows", json_string(face->brows));
            if (face->eyes)
                json_object_set_new(f, "eyes", json_string(face->eyes));
            if (face->mouth)
                json_object_set_new(f, "mouth", json_string(face->mouth));
            json_object_set_new(p, "face", f);
        }
        if (i == 0 && face && face->head)
            json_object_set_new(p, "head", json_string(face->head));
        json_array_append_new(phases, p);
    }
    json_object_set_new(d, "phases", phases);
    return d;
}

int hnsmap_read(const struct hns_ast *ast, const struct hnsmap_face *face,
                const struct inventory *inv, json_t **desc, json_t *notes, struct hns_error *err)
{
    static const struct reader zero;
    struct reader *r = malloc(sizeof(*r));
    int rc = 0;

    *desc = NULL;
    if (!r)
        return -ENOMEM;
    *r = zero;
    r->a = ast;
    r->inv = inv;
    r->notes = notes;
    r->err = err;
    r->hands = 1;
    r->nph = 1;
    r->ph[0].h[0].level = LEVEL_CHEST; /* neutral space when no location is written */
    r->ph[0].h[0].side = SIDE_CENTRE;
    for (int c = ast->node[0].first; c >= 0 && rc == 0; c = ast->node[c].next) {
        const struct hns_node *k = &ast->node[c];
        const char *m = name_of(r, c);

        switch (k->kind) {
        case HN_META:
            if (!strcmp(m, "hamnondominant"))
                note(r, c, "signed with the dominant hand");
            else if (strcmp(m, "hamversion40"))
                note(r, c, "left out");
            break;
        case HN_SYMM:
            r->hands = 2;
            r->symmetry = !strcmp(m, "hamsymmpar") ? "parallel" : "mirror";
            for (int s = k->first; s >= 0; s = ast->node[s].next)
                if (!strcmp(name_of(r, s), "hamalternatingmotion"))
                    r->symmetry = "alternate";
                else
                    note(r, s, "a variant of the symmetry: left out");
            break;
        case HN_SHAPE:
            rc = read_shape(r, c, &r->ph[0].h[0]);
            break;
        case HN_EXTFINGER: case HN_PALM:
            rc = read_ori(r, c, &r->ph[0].h[0]);
            break;
        case HN_LOC:
            rc = read_loc(r, c, &r->ph[0].h[0]);
            break;
        case HN_SPLIT:
            rc = read_split(r, c, &r->ph[0]);
            break;
        case HN_CONSTELLATION:
            rc = read_constellation(r, c, &r->ph[0]);
            break;
        default:
            rc = read_action(r, c);
        }
    }
    if (rc == 0 && !(*desc = build(r, face)))
        rc = -ENOMEM;
    for (int i = 0; i < r->nph; i++)
        phase_free(&r->ph[i]);
    free(r);
    return rc;
}

int hnsmap_read_string(const char *s, size_t len, const struct hnsmap_face *face,
                       const struct inventory *inv, json_t **desc, json_t *notes,
                       struct hns_error *err)
{
    struct hns_ast *ast = malloc(sizeof(*ast));
    int rc;

    *desc = NULL;
    if (!ast)
        return -ENOMEM;
    rc = hns_parse(s, len, ast, err);
    if (rc == 0)
        rc = hnsmap_read(ast, face, inv, desc, notes, err);
    free(ast);
    return rc;
}

/* --- writing --- */

struct writer {
    char *buf;
    size_t len;
    int rc;
    json_t *notes;
    const struct inventory *inv;
};

/* Appends the symbols named in the space-separated list. */
static void put(struct writer *w, const char *names)
{
    char one[HNS_NAME_MAX];

    while (w->rc == 0 && *names) {
        size_t n = strcspn(names, " ");
        int sym;

        snprintf(one, sizeof(one), "%.*s", (int)n, names);
        sym = hns_symbol_find(one);
        w->rc = sym < 0 ? -EINVAL : hns_append(w->buf, w->len, sym);
        names += n;
        names += *names == ' ';
    }
}

static void wnote(struct writer *w, const char *field, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static void wnote(struct writer *w, const char *field, const char *fmt, ...)
{
    char msg[256];
    va_list ap;

    va_start(ap, fmt);
    vsnprintf(msg, sizeof(msg), fmt, ap);
    va_end(ap);
    if (w->notes)
        json_array_append_new(w->notes, json_pack("{s:s, s:s}", "field", field, "became", msg));
}

static int spec_len(const struct hs_spec *sp)
{
    int n = 1 + (sp->thumb >= 0) + (sp->bend >= 0) + 3 * (sp->touch >= 0) + 3 * sp->cross;

    for (int f = 0; f < 4; f++)
        n += (sp->sel >= 0 && (sp->sel & (1 << f))) + 2 * (sp->fbend[f] >= 0);
    return n;
}

/* The shortest spelling of a handshape: every base, thumb modifier,
 * selection and bending of the selected fingers, with single fingers'
 * bendings for what is left. Returns 0 or -ENOENT (no spelling). */
static int hs_spell(const struct hs *want, struct hs_spec *best)
{
    int found = 0;

    for (int i = 0; i < NBASES * 4 * 17 * (NBENDS + 1) * 5 * 2; i++) {
        /* i enumerates base, thumb, selection, bending, touch, cross */
        int k = i;
        struct hs_spec sp = {.fbend = {-1, -1, -1, -1}};
        struct hs got;

        sp.cross = k % 2, k /= 2;
        sp.touch = k % 5 - 1, k /= 5;
        sp.bend = k % (NBENDS + 1) - 1, k /= NBENDS + 1;
        sp.sel = k % 17 - 1, k /= 17;
        sp.thumb = k % 4 - 1, k /= 4;
        sp.base = k;
        if (!bases[sp.base].exact || sp.sel == 0)
            continue;
        hs_eval(&sp, &got);
        for (int f = 0; f < 4; f++)
            for (int j = 0; j < NBENDS && got.st[f] != want->st[f]; j++)
                if (bends[j].state == want->st[f]) {
                    sp.fbend[f] = j;
                    hs_eval(&sp, &got);
                }
        if (hs_equal(&got, want) && (!found || spec_len(&sp) < spec_len(best))) {
            *best = sp;
            found = 1;
        }
    }
    return found ? 0 : -ENOENT;
}

static void write_shape(struct writer *w, const json_t *shape, const char *field)
{
    struct hs want, got;
    struct hs_spec sp;

    if (hs_of_json(shape, w->inv, &want) < 0) {
        w->rc = -EINVAL;
        return;
    }
    if (hs_spell(&want, &sp) < 0) {
        /* the nearest: the base whose state differs in the fewest fingers */
        int best = -1, bestd = 99;

        for (int b = 0; b < NBASES; b++) {
            struct hs_spec t = {.base = b, .thumb = -1, .sel = -1, .bend = -1, .fbend = {-1, -1, -1, -1},
                                .touch = -1};
            int d = 0;

            hs_eval(&t, &got);
            for (int f = 0; f < 4; f++)
                d += got.st[f] != want.st[f];
            d += (got.mutual != want.mutual) + (got.thumb != want.thumb);
            if (bases[b].exact && d < bestd) {
                bestd = d;
                best = b;
            }
        }
        sp = (struct hs_spec){.base = best, .thumb = -1, .sel = -1, .bend = -1, .fbend = {-1, -1, -1, -1},
                              .touch = -1};
        wnote(w, field, "%s: HamNoSys has no spelling of this thumb with these fingers",
              bases[best].name);
    }
    /* the bending of all selected fingers before the selection: a bending
     * after digits belongs to the last digit */
    put(w, bases[sp.base].name);
    if (sp.thumb >= 0)
        put(w, thumb_mods[sp.thumb]);
    if (sp.bend >= 0)
        put(w, bends[sp.bend].name);
    if (sp.touch >= 0) { /* one digit after the part: digits after it select */
        put(w, "hamthumb hamfingertip");
        put(w, digits[sp.touch + 1]);
    }
    if (sp.cross)
        put(w, "hamindexfinger hamcross hammiddlefinger");
    for (int f = 0; sp.sel >= 0 && f < 4; f++)
        if (sp.sel & (1 << f))
            put(w, digits[f + 1]);
    for (int f = 0; f < 4; f++)
        if (sp.fbend[f] >= 0) {
            put(w, digits[f + 1]);
            put(w, bends[sp.fbend[f]].name);
        }
}

static const char *str(const json_t *o, const char *key, const char *dflt)
{
    const char *v = json_string_value(json_object_get(o, key));

    return v ? v : dflt;
}

static void write_ori(struct writer *w, const char *fingers, const char *palm)
{
    char name[HNS_NAME_MAX];
    char g = glyph_of_palm(fingers, palm);

    snprintf(name, sizeof(name), "hamextfinger%c", dir_letter(fingers));
    put(w, name);
    if (!g) {
        w->rc = -EINVAL;
        return;
    }
    snprintf(name, sizeof(name), "hampalm%c", g);
    put(w, name);
}

static const char *level_site(int level)
{
    for (int i = 0; i < NSITES; i++)
        if (sites[i].level == level && sites[i].exact)
            return sites[i].name;
    return "hamchest";
}

/* Distances in three classes: close, the default (0.3 m in front of the
 * torso, the notation's own at the face) and the arm extended. */
static void write_distance(struct writer *w, double d, int level, const char *field)
{
    int torso = level >= LEVEL_NECK_SHOULDERS;
    double close = torso ? DIST_CLOSE : DIST_CLOSE_FACE, dflt = torso ? DIST_NEUTRAL : 0;
    double got = dflt;

    if (d > 0 && d <= (torso ? 0.15 : 0.06)) {
        put(w, "hamclose");
        got = close;
    } else if (d >= 0.45) {
        put(w, "hamarmextended");
        got = DIST_FAR;
    }
    if (d > 0 && d != got)
        wnote(w, field, "distance %g m: %g m", d, got ? got : 0.07);
}

static void write_loc(struct writer *w, const json_t *hand, const char *field)
{
    const json_t *loc = json_object_get(hand, "location");
    const char *side = str(loc, "side", "centre");
    int level = phon_find(PHON_LEVEL, str(loc, "level", "chest"));
    const char *site = level_site(level);

    if (!strcmp(side, "right"))
        put(w, "hamlrat");
    put(w, site);
    if (!strcmp(side, "left"))
        put(w, "hamlrat");
    if (json_is_true(json_object_get(loc, "contact")))
        put(w, "hamtouch");
    else
        write_distance(w, json_number_value(json_object_get(hand, "distance")), level, field);
}

static const struct relation *relation_of(const char *id)
{
    for (int i = 0; id && i < NRELATIONS; i++)
        if (!strcmp(relations[i].id, id))
            return &relations[i];
    return NULL;
}

/* A hand's palm: its own, or the one its phase's relation gives it. */
static const char *palm_of(const json_t *hand, const struct relation *rel, int other)
{
    if (rel)
        return other ? rel->other_palm : rel->dom_palm;
    return str(hand, "palm", "away");
}

/* The HamNoSys letters of a one-handed movement direction id ("u", "ol"). */
static void move_letters(const char *id, char out[3])
{
    for (int i = 0; i < NMOVE_DIAGONALS; i++)
        if (!strcmp(move_diagonals[i][1], id)) {
            snprintf(out, 3, "%s", move_diagonals[i][0]);
            return;
        }
    out[0] = dir_letter(id);
    out[1] = '\0';
}

/* A circle's starting point as the clock position that names it. */
static void write_clock(struct writer *w, const struct clock_plane *pl, const char *start)
{
    static const char *const clock[] = {"u", "ul", "l", "dl", "d", "dr", "r", "ur"};
    char name[HNS_NAME_MAX], got[32];

    for (int i = 0; pl && start && i < 8; i++) {
        clock_start(pl, clock[i], got, sizeof(got));
        if (!strcmp(got, start)) {
            snprintf(name, sizeof(name), "hamclock%s", clock[i]);
            put(w, name);
            return;
        }
    }
}

/* A circle's ellipse as the symbol of its long axis. */
static void write_ellipse(struct writer *w, const struct clock_plane *pl, const char *axis)
{
    static const char *const axes[] = {"h", "v", "ul", "ur"};
    char name[HNS_NAME_MAX], got[32];

    for (int i = 0; pl && axis && i < 4; i++) {
        clock_start(pl, axes[i], got, sizeof(got));
        if (!strcmp(got, axis)) {
            snprintf(name, sizeof(name), "hamellipse%s", axes[i]);
            put(w, name);
            return;
        }
    }
}

/* A circle that grows or shrinks (a spiral); HamNoSys has it for circles only. */
static void write_amplitude(struct writer *w, const json_t *mv, const char *path, const char *field)
{
    const char *amp = str(mv, "amplitude", "steady");

    if (!strcmp(amp, "steady"))
        return;
    if (clock_plane(path))
        put(w, !strcmp(amp, "increasing") ? "hamincreasing" : "hamdecreasing");
    else
        wnote(w, field, "amplitude %s: left out (HamNoSys grows or shrinks circles only)", amp);
}

/* Repetitions: twice, or several times (3), from the start, continuing or
 * reversed (twice only). */
static void write_repeat(struct writer *w, json_int_t repeat, const char *how, const char *field)
{
    int several = repeat >= 3;

    if (repeat < 2)
        return;
    if (!strcmp(how, "reverse")) {
        put(w, "hamrepeatreverse");
        if (several)
            wnote(w, field, "reversed %d times: twice", (int)repeat);
        return;
    }
    put(w, !strcmp(how, "continue") ? (several ? "hamrepeatcontinueseveral" : "hamrepeatcontinue")
                                    : (several ? "hamrepeatfromstartseveral" : "hamrepeatfromstart"));
    if (repeat > 3)
        wnote(w, field, "repeated several times (3)");
}

static void write_movement(struct writer *w, const json_t *mv, const char *field)
{
    static const char *const paths[][2] = {
        {"circle_cw", "hamcirclei"},
        {"circle_ccw", "hamcircleo"},
        {"circle_horizontal_cw", "hamcircled"},
        {"circle_horizontal_ccw", "hamcircleu"},
        {"circle_forward", "hamcirclel"},
        {"circle_backward", "hamcircler"},
        {"semicircle_away", "hamseqbegin hammoveol hammoveil hamseqend"},
        {"semicircle_self", "hamseqbegin hammoveil hammoveol hamseqend"},
        {"rhombus", "hamseqbegin hammovedl hammovedr hammoveur hammoveul hamseqend"},
        {"curve", "hammoveul hamarcd"},
        {"stepped", "hamseqbegin hammovel hammoved hamseqend hamrepeatcontinueseveral"},
    };
    static const char *const moves[][2] = {
        {"together_horizontal", "hamparbegin hammovel hamplus hammover hamparend"},
        {"apart_horizontal", "hamparbegin hammover hamplus hammovel hamparend"},
        {"together_vertical", "hamparbegin hammoved hamplus hammoveu hamparend"},
        {"apart_vertical", "hamparbegin hammoveu hamplus hammoved hamparend"},
        {"alternate_up_down", "hamparbegin hammoveu hamplus hammoved hamparend hamalternatingmotion"},
    };
    static const char *const wrists[][2] = {
        {"twist", "hamtwisting"}, {"nod", "hamnodding"}, {"wag", "hamswinging"}, {"finger_play", "hamfingerplay"}};
    const char *dir = str(mv, "direction", NULL), *path = str(mv, "path", NULL);
    const char *wrist = str(mv, "wrist", NULL), *speed = str(mv, "speed", "normal");
    const char *manner = str(mv, "manner", "plain");
    const json_t *size = json_object_get(mv, "size");
    json_int_t repeat = json_integer_value(json_object_get(mv, "repeat"));
    char name[HNS_NAME_MAX];

    for (size_t i = 0; dir && i < sizeof(moves) / sizeof(moves[0]); i++)
        if (!strcmp(moves[i][0], dir)) {
            put(w, moves[i][1]);
            dir = NULL;
        }
    if (dir) {
        char letters[3];

        move_letters(dir, letters);
        snprintf(name, sizeof(name), "hammove%s", letters);
        put(w, name);
    }
    for (int i = 0; path && i < NARCS; i++) /* an arc or a wave: the way it travels, its modifier */
        if (!strcmp(arcs[i].path, path)) {
            char letters[3];

            if (str(mv, "travel", NULL))
                move_letters(str(mv, "travel", NULL), letters);
            snprintf(name, sizeof(name), "hammove%s", str(mv, "travel", NULL) ? letters : arcs[i].own);
            put(w, name);
            put(w, arcs[i].mod);
            path = NULL;
        }
    for (size_t i = 0; path && i < sizeof(paths) / sizeof(paths[0]); i++)
        if (!strcmp(paths[i][0], path))
            put(w, paths[i][1]);
    write_clock(w, clock_plane(path), str(mv, "start", NULL));
    write_ellipse(w, clock_plane(path), str(mv, "ellipse", NULL));
    for (size_t i = 0; wrist && i < sizeof(wrists) / sizeof(wrists[0]); i++)
        if (!strcmp(wrists[i][0], wrist))
            put(w, wrists[i][1]);
    if (size) {
        double s = json_number_value(size);

        if (s < 0.075)
            put(w, "hamsmallmod");
        else if (s > 0.15)
            put(w, "hamlargemod");
        if (s != SIZE_SMALL && s != SIZE_LARGE && s != 0.1)
            wnote(w, field, "size %g m: %s", s, s < 0.075 ? "small (0.05 m)" : s > 0.15 ? "large (0.2 m)"
                                                                                       : "the default (0.1 m)");
    }
    if (!strcmp(speed, "fast"))
        put(w, "hamfast");
    else if (!strcmp(speed, "slow"))
        put(w, "hamslow");
    if (!strcmp(speed, "intermittent") || !strcmp(manner, "halt"))
        put(w, "hamhalt");
    else if (!strcmp(manner, "tense"))
        put(w, "hamtense");
    write_amplitude(w, mv, path, field);
    if (!strcmp(speed, "intermittent")) { /* stop and start: three halting strokes, each from the last */
        if (repeat > 1)
            wnote(w, field, "repeat %d of an intermittent movement: left out", (int)repeat);
        write_repeat(w, 3, "continue", field);
    } else
        write_repeat(w, repeat, str(mv, "repetition", "from_start"), field);
}

static void write_hand_config(struct writer *w, const json_t *hand, const char *palm, const char *field)
{
    write_shape(w, json_object_get(hand, "handshape"), field);
    write_ori(w, str(hand, "fingers", "up"), palm);
}

static void write_relation(struct writer *w, const struct relation *rel)
{
    if (!rel)
        return;
    put(w, "hamparbegin");
    put(w, rel->part);
    put(w, rel->contact);
    put(w, rel->part);
    put(w, "hamparend");
}

/* The dominant hand's location, or both hands' (other not NULL). */
static void write_locs(struct writer *w, const json_t *dom, const json_t *other)
{
    if (other)
        put(w, "hamparbegin");
    write_loc(w, dom, "dominant.distance");
    if (!other)
        return;
    put(w, "hamplus");
    write_loc(w, other, "other.distance");
    put(w, "hamparend");
}

/* The other hand as the mirror image of the dominant (new reference). */
static json_t *mirror_json(const json_t *dom)
{
    json_t *o = json_deep_copy(dom), *loc = json_object_get(o, "location");

    json_object_set_new(o, "palm", json_string(mirror(str(dom, "palm", "away"))));
    json_object_set_new(o, "fingers", json_string(mirror(str(dom, "fingers", "up"))));
    json_object_set_new(loc, "side", json_string(mirror(str(loc, "side", "centre"))));
    return o;
}

/* Phase 0's configuration, or a later phase's changes from the one before. */
static void write_phase(struct writer *w, const json_t *ph, const json_t *prev, int two)
{
    const json_t *dom = json_object_get(ph, "dominant"), *other = json_object_get(ph, "other");
    json_t *mirrored = NULL;
    const struct relation *rel = relation_of(str(ph, "relation", NULL));
    const json_t *mv = json_object_get(ph, "movement");
    double hold = json_number_value(json_object_get(ph, "hold"));

    if (!prev) {
        if (two && other) {
            put(w, "hamparbegin");
            write_hand_config(w, dom, palm_of(dom, rel, 0), "dominant");
            put(w, "hamplus");
            write_hand_config(w, other, palm_of(other, rel, 1), "other");
            put(w, "hamparend");
        } else {
            write_hand_config(w, dom, palm_of(dom, rel, 0), "dominant");
        }
        write_relation(w, rel);
        write_locs(w, dom, two ? other : NULL);
    } else {
        const json_t *pdom = json_object_get(prev, "dominant"), *pother = json_object_get(prev, "other");

        /* the hands read on from the phase before: an other hand given there
         * stays given, so its mirror image is written out */
        if (two && !other && pother)
            other = mirrored = mirror_json(dom);
        const struct relation *prel = relation_of(str(prev, "relation", NULL));
        int dom_changed = !json_equal(json_object_get(dom, "handshape"), json_object_get(pdom, "handshape")) ||
                          strcmp(str(dom, "fingers", ""), str(pdom, "fingers", "")) ||
                          strcmp(palm_of(dom, rel, 0), palm_of(pdom, prel, 0));
        int other_changed = two && other &&
                            (!pother || !json_equal(json_object_get(other, "handshape"),
                                                    json_object_get(pother, "handshape")) ||
                             strcmp(str(other, "fingers", ""), str(pother, "fingers", "")) ||
                             strcmp(palm_of(other, rel, 1), palm_of(pother, prel, 1)));

        write_locs(w, dom, two ? other : NULL);
        if (other_changed) {
            put(w, "hamreplace hamparbegin");
            write_hand_config(w, dom, palm_of(dom, rel, 0), "dominant");
            put(w, "hamplus");
            write_hand_config(w, other, palm_of(other, rel, 1), "other");
            put(w, "hamparend");
        } else if (dom_changed) {
            put(w, "hamreplace");
            write_hand_config(w, dom, palm_of(dom, rel, 0), "dominant");
        }
        write_relation(w, rel);
    }
    if (json_object_get(ph, "finger_relation"))
        wnote(w, "finger_relation", "not written: the fingers of the dominant hand, the other its mirror");
    if (mv)
        write_movement(w, mv, "movement");
    if (hold > 0) {
        if (!mv)
            put(w, "hamnomotion");
        put(w, "hamrest");
        if (hold != HOLD_REST)
            wnote(w, "hold", "held (0.3 s)");
    }
    json_decref(mirrored);
}

int hnsmap_write(const json_t *desc, const struct inventory *inv, char *buf, size_t len,
                 struct hnsmap_face *face, json_t *notes)
{
    struct writer w = {.buf = buf, .len = len, .notes = notes, .inv = inv};
    const json_t *phases = json_object_get(desc, "phases"), *ph, *prev = NULL;
    int two = json_integer_value(json_object_get(desc, "hands")) == 2;
    const char *sym = str(desc, "symmetry", "mirror");
    size_t i;

    if (len)
        buf[0] = '\0';
    if (face)
        memset(face, 0, sizeof(*face));
    if (!json_is_array(phases) || !json_array_size(phases))
        return -EINVAL;
    if (two)
        put(&w, !strcmp(sym, "parallel") ? "hamsymmpar" : !strcmp(sym, "alternate")
                                                            ? "hamsymmlr hamalternatingmotion"
                                                            : "hamsymmlr");
    json_array_foreach(phases, i, ph) {
        const json_t *f = json_object_get(ph, "face");
        const char *head = str(ph, "head", NULL);

        write_phase(&w, ph, prev, two);
        if (face && (f || head)) {
            if (!face->brows && !face->eyes && !face->mouth && !face->head) {
                face->brows = str(f, "brows", NULL);
                face->eyes = str(f, "eyes", NULL);
                face->mouth = str(f, "mouth", NULL);
                face->head = head;
            } else {
                wnote(&w, "face", "the face and head of the first phase that has them");
            }
        }
        prev = ph;
    }
    return w.rc;
}
