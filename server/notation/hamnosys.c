#include "notation/hamnosys.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static const struct {
    const char *name;
    uint32_t code;
    int cls;
} symbols[] = {
    {"hamspace", 0x0020, HC_SPACE},
    {"hamexclaim", 0x0021, HC_PUNCT},
    {"hamcomma", 0x002C, HC_PUNCT},
    {"hamfullstop", 0x002E, HC_PUNCT},
    {"hamquery", 0x003F, HC_PUNCT},
    {"hamaltbegin", 0x007B, HC_ALTBEGIN},
    {"hammetaalt", 0x007C, HC_METAALT},
    {"hamaltend", 0x007D, HC_ALTEND},
    {"hamfist", 0xE000, HC_SHAPE},
    {"hamflathand", 0xE001, HC_SHAPE},
    {"hamfinger2", 0xE002, HC_SHAPE},
    {"hamfinger23", 0xE003, HC_SHAPE},
    {"hamfinger23spread", 0xE004, HC_SHAPE},
    {"hamfinger2345", 0xE005, HC_SHAPE},
    {"hampinch12", 0xE006, HC_SHAPE},
    {"hampinchall", 0xE007, HC_SHAPE},
    {"hampinch12open", 0xE008, HC_SHAPE},
    {"hamcee12", 0xE009, HC_SHAPE},
    {"hamceeall", 0xE00A, HC_SHAPE},
    {"hamceeopen", 0xE00B, HC_SHAPE},
    {"hamthumboutmod", 0xE00C, HC_THUMBMOD},
    {"hamthumbacrossmod", 0xE00D, HC_THUMBMOD},
    {"hamthumbopenmod", 0xE00E, HC_THUMBMOD},
    {"hamfingerstraightmod", 0xE010, HC_BEND},
    {"hamfingerbendmod", 0xE011, HC_BEND},
    {"hamfingerhookmod", 0xE012, HC_BEND},
    {"hamdoublebent", 0xE013, HC_BEND},
    {"hamdoublehooked", 0xE014, HC_BEND},
    {"hamextfingeru", 0xE020, HC_EXTFINGER},
    {"hamextfingerur", 0xE021, HC_EXTFINGER},
    {"hamextfingerr", 0xE022, HC_EXTFINGER},
    {"hamextfingerdr", 0xE023, HC_EXTFINGER},
    {"hamextfingerd", 0xE024, HC_EXTFINGER},
    {"hamextfingerdl", 0xE025, HC_EXTFINGER},
    {"hamextfingerl", 0xE026, HC_EXTFINGER},
    {"hamextfingerul", 0xE027, HC_EXTFINGER},
    {"hamextfingerol", 0xE028, HC_EXTFINGER},
    {"hamextfingero", 0xE029, HC_EXTFINGER},
    {"hamextfingeror", 0xE02A, HC_EXTFINGER},
    {"hamextfingeril", 0xE02B, HC_EXTFINGER},
    {"hamextfingeri", 0xE02C, HC_EXTFINGER},
    {"hamextfingerir", 0xE02D, HC_EXTFINGER},
    {"hamextfingerui", 0xE02E, HC_EXTFINGER},
    {"hamextfingerdi", 0xE02F, HC_EXTFINGER},
    {"hamextfingerdo", 0xE030, HC_EXTFINGER},
    {"hamextfingeruo", 0xE031, HC_EXTFINGER},
    {"hampalmu", 0xE038, HC_PALM},
    {"hampalmur", 0xE039, HC_PALM},
    {"hampalmr", 0xE03A, HC_PALM},
    {"hampalmdr", 0xE03B, HC_PALM},
    {"hampalmd", 0xE03C, HC_PALM},
    {"hampalmdl", 0xE03D, HC_PALM},
    {"hampalml", 0xE03E, HC_PALM},
    {"hampalmul", 0xE03F, HC_PALM},
    {"hamhead", 0xE040, HC_BODY},
    {"hamheadtop", 0xE041, HC_BODY},
    {"hamforehead", 0xE042, HC_BODY},
    {"hameyebrows", 0xE043, HC_BODY},
    {"hameyes", 0xE044, HC_BODY},
    {"hamnose", 0xE045, HC_BODY},
    {"hamnostrils", 0xE046, HC_BODY},
    {"hamear", 0xE047, HC_BODY},
    {"hamearlobe", 0xE048, HC_BODY},
    {"hamcheek", 0xE049, HC_BODY},
    {"hamlips", 0xE04A, HC_BODY},
    {"hamtongue", 0xE04B, HC_BODY},
    {"hamteeth", 0xE04C, HC_BODY},
    {"hamchin", 0xE04D, HC_BODY},
    {"hamunderchin", 0xE04E, HC_BODY},
    {"hamneck", 0xE04F, HC_BODY},
    {"hamshouldertop", 0xE050, HC_BODY},
    {"hamshoulders", 0xE051, HC_BODY},
    {"hamchest", 0xE052, HC_BODY},
    {"hamstomach", 0xE053, HC_BODY},
    {"hambelowstomach", 0xE054, HC_BODY},
    {"hamlrbeside", 0xE058, HC_LR},
    {"hamlrat", 0xE059, HC_LR},
    {"hamcoreftag", 0xE05A, HC_COREF},
    {"hamcorefref", 0xE05B, HC_COREF},
    {"hamneutralspace", 0xE05F, HC_NEUTRAL},
    {"hamupperarm", 0xE060, HC_ARM},
    {"hamelbow", 0xE061, HC_ARM},
    {"hamelbowinside", 0xE062, HC_ARM},
    {"hamlowerarm", 0xE063, HC_ARM},
    {"hamwristback", 0xE064, HC_ARM},
    {"hamwristpulse", 0xE065, HC_ARM},
    {"hamthumbball", 0xE066, HC_HANDPART},
    {"hampalm", 0xE067, HC_HANDPART},
    {"hamhandback", 0xE068, HC_HANDPART},
    {"hamthumbside", 0xE069, HC_HANDPART},
    {"hampinkyside", 0xE06A, HC_HANDPART},
    {"hamthumb", 0xE070, HC_DIGIT},
    {"hamindexfinger", 0xE071, HC_DIGIT},
    {"hammiddlefinger", 0xE072, HC_DIGIT},
    {"hamringfinger", 0xE073, HC_DIGIT},
    {"hampinky", 0xE074, HC_DIGIT},
    {"hamfingertip", 0xE075, HC_FINGERPART},
    {"hamfingernail", 0xE076, HC_FINGERPART},
    {"hamfingerpad", 0xE077, HC_FINGERPART},
    {"hamfingermidjoint", 0xE078, HC_FINGERPART},
    {"hamfingerbase", 0xE079, HC_FINGERPART},
    {"hamfingerside", 0xE07A, HC_FINGERPART},
    {"hamwristtopulse", 0xE07C, HC_HANDPART},
    {"hamwristtoback", 0xE07D, HC_HANDPART},
    {"hamwristtothumb", 0xE07E, HC_HANDPART},
    {"hamwristtopinky", 0xE07F, HC_HANDPART},
    {"hammoveu", 0xE080, HC_STRAIGHT},
    {"hammoveur", 0xE081, HC_STRAIGHT},
    {"hammover", 0xE082, HC_STRAIGHT},
    {"hammovedr", 0xE083, HC_STRAIGHT},
    {"hammoved", 0xE084, HC_STRAIGHT},
    {"hammovedl", 0xE085, HC_STRAIGHT},
    {"hammovel", 0xE086, HC_STRAIGHT},
    {"hammoveul", 0xE087, HC_STRAIGHT},
    {"hammoveol", 0xE088, HC_STRAIGHT},
    {"hammoveo", 0xE089, HC_STRAIGHT},
    {"hammoveor", 0xE08A, HC_STRAIGHT},
    {"hammoveil", 0xE08B, HC_STRAIGHT},
    {"hammovei", 0xE08C, HC_STRAIGHT},
    {"hammoveir", 0xE08D, HC_STRAIGHT},
    {"hammoveui", 0xE08E, HC_STRAIGHT},
    {"hammovedi", 0xE08F, HC_STRAIGHT},
    {"hammovedo", 0xE090, HC_STRAIGHT},
    {"hammoveuo", 0xE091, HC_STRAIGHT},
    {"hamcircleo", 0xE092, HC_CIRCLE},
    {"hamcirclei", 0xE093, HC_CIRCLE},
    {"hamcircled", 0xE094, HC_CIRCLE},
    {"hamcircleu", 0xE095, HC_CIRCLE},
    {"hamcirclel", 0xE096, HC_CIRCLE},
    {"hamcircler", 0xE097, HC_CIRCLE},
    {"hamcircleul", 0xE098, HC_CIRCLE},
    {"hamcircledr", 0xE099, HC_CIRCLE},
    {"hamcircleur", 0xE09A, HC_CIRCLE},
    {"hamcircledl", 0xE09B, HC_CIRCLE},
    {"hamcircleol", 0xE09C, HC_CIRCLE},
    {"hamcircleir", 0xE09D, HC_CIRCLE},
    {"hamcircleor", 0xE09E, HC_CIRCLE},
    {"hamcircleil", 0xE09F, HC_CIRCLE},
    {"hamcircleui", 0xE0A0, HC_CIRCLE},
    {"hamcircledo", 0xE0A1, HC_CIRCLE},
    {"hamcircleuo", 0xE0A2, HC_CIRCLE},
    {"hamcircledi", 0xE0A3, HC_CIRCLE},
    {"hamfingerplay", 0xE0A4, HC_FINGERPLAY},
    {"hamnodding", 0xE0A5, HC_WRIST},
    {"hamswinging", 0xE0A6, HC_WRIST},
    {"hamtwisting", 0xE0A7, HC_WRIST},
    {"hamstircw", 0xE0A8, HC_WRIST},
    {"hamstirccw", 0xE0A9, HC_WRIST},
    {"hamreplace", 0xE0AA, HC_REPLACE},
    {"hammovecross", 0xE0AD, HC_MOVEOTHER},
    {"hammoveX", 0xE0AE, HC_MOVEOTHER},
    {"hamnomotion", 0xE0AF, HC_NOMOTION},
    {"hamclocku", 0xE0B0, HC_CLOCK},
    {"hamclockul", 0xE0B1, HC_CLOCK},
    {"hamclockl", 0xE0B2, HC_CLOCK},
    {"hamclockdl", 0xE0B3, HC_CLOCK},
    {"hamclockd", 0xE0B4, HC_CLOCK},
    {"hamclockdr", 0xE0B5, HC_CLOCK},
    {"hamclockr", 0xE0B6, HC_CLOCK},
    {"hamclockur", 0xE0B7, HC_CLOCK},
    {"hamclockfull", 0xE0B8, HC_CLOCK},
    {"hamarcl", 0xE0B9, HC_ARC},
    {"hamarcu", 0xE0BA, HC_ARC},
    {"hamarcr", 0xE0BB, HC_ARC},
    {"hamarcd", 0xE0BC, HC_ARC},
    {"hamwavy", 0xE0BD, HC_WAVE},
    {"hamzigzag", 0xE0BE, HC_WAVE},
    {"hamellipseh", 0xE0C0, HC_ELLIPSE},
    {"hamellipseur", 0xE0C1, HC_ELLIPSE},
    {"hamellipsev", 0xE0C2, HC_ELLIPSE},
    {"hamellipseul", 0xE0C3, HC_ELLIPSE},
    {"hamincreasing", 0xE0C4, HC_INCDEC},
    {"hamdecreasing", 0xE0C5, HC_INCDEC},
    {"hamsmallmod", 0xE0C6, HC_SIZE},
    {"hamlargemod", 0xE0C7, HC_SIZE},
    {"hamfast", 0xE0C8, HC_MANNER},
    {"hamslow", 0xE0C9, HC_MANNER},
    {"hamtense", 0xE0CA, HC_MANNER},
    {"hamrest", 0xE0CB, HC_MANNER},
    {"hamhalt", 0xE0CC, HC_MANNER},
    {"hamclose", 0xE0D0, HC_CONTACT},
    {"hamtouch", 0xE0D1, HC_CONTACT},
    {"haminterlock", 0xE0D2, HC_CONTACT},
    {"hamcross", 0xE0D3, HC_CONTACT},
    {"hamarmextended", 0xE0D4, HC_CONTACT},
    {"hambehind", 0xE0D5, HC_CONTACT},
    {"hambrushing", 0xE0D6, HC_CONTACT},
    {"hamrepeatfromstart", 0xE0D8, HC_REPEAT},
    {"hamrepeatfromstartseveral", 0xE0D9, HC_REPEAT},
    {"hamrepeatcontinue", 0xE0DA, HC_REPEAT},
    {"hamrepeatcontinueseveral", 0xE0DB, HC_REPEAT},
    {"hamrepeatreverse", 0xE0DC, HC_REPEAT},
    {"hamalternatingmotion", 0xE0DD, HC_REPEAT},
    {"hamseqbegin", 0xE0E0, HC_SEQBEGIN},
    {"hamseqend", 0xE0E1, HC_SEQEND},
    {"hamparbegin", 0xE0E2, HC_PARBEGIN},
    {"hamparend", 0xE0E3, HC_PAREND},
    {"hamfusionbegin", 0xE0E4, HC_FUSIONBEGIN},
    {"hamfusionend", 0xE0E5, HC_FUSIONEND},
    {"hambetween", 0xE0E6, HC_BETWEEN},
    {"hamplus", 0xE0E7, HC_PLUS},
    {"hamsymmpar", 0xE0E8, HC_SYMM},
    {"hamsymmlr", 0xE0E9, HC_SYMM},
    {"hamnondominant", 0xE0EA, HC_NONDOM},
    {"hamnonipsi", 0xE0EB, HC_LR},
    {"hametc", 0xE0EC, HC_ETC},
    {"hamorirelative", 0xE0ED, HC_ORIREL},
    {"hammime", 0xE0F0, HC_MIME},
    {"hamversion40", 0xE0F1, HC_VERSION},
};

#define NSYM ((int)(sizeof(symbols) / sizeof(symbols[0])))

int hns_nsymbols(void)
{
    return NSYM;
}

const char *hns_symbol_name(int sym)
{
    return sym >= 0 && sym < NSYM ? symbols[sym].name : "";
}

uint32_t hns_symbol_code(int sym)
{
    return sym >= 0 && sym < NSYM ? symbols[sym].code : 0;
}

int hns_symbol_class(int sym)
{
    return sym >= 0 && sym < NSYM ? symbols[sym].cls : -1;
}

int hns_symbol_find(const char *name)
{
    for (int i = 0; name && i < NSYM; i++)
        if (strcmp(symbols[i].name, name) == 0)
            return i;
    return -1;
}

int hns_symbol_of_code(uint32_t cp)
{
    /* Two symbols have a second, Latin-1 code point in the font. */
    if (cp == 0xEE)
        cp = 0xE054;
    else if (cp == 0xEF)
        cp = 0xE058;
    for (int i = 0; i < NSYM; i++)
        if (symbols[i].code == cp)
            return i;
    return -1;
}

int hns_append(char *buf, size_t len, int sym)
{
    size_t at = strlen(buf);
    uint32_t c = hns_symbol_code(sym);
    unsigned char u[4];
    size_t n;

    if (c < 0x80) {
        u[0] = (unsigned char)c;
        n = 1;
    } else { /* every other symbol is in U+E000..U+E0F1: three bytes */
        u[0] = (unsigned char)(0xE0 | (c >> 12));
        u[1] = (unsigned char)(0x80 | ((c >> 6) & 0x3F));
        u[2] = (unsigned char)(0x80 | (c & 0x3F));
        n = 3;
    }
    if (at + n >= len)
        return -ENOSPC;
    memcpy(buf + at, u, n);
    buf[at + n] = '\0';
    return 0;
}

/* --- the parser --- */

struct parser {
    const int *sym;   /* symbols, spaces left out */
    const int *pos;   /* their positions in code points */
    int n, i, depth;
    int end; /* the number of code points, spaces included */
    struct hns_ast *ast;
    struct hns_error *err;
};

static int fail(struct parser *p, int at, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* Fills the error for the symbol at index `at` (n: the end of the string). */
static int fail(struct parser *p, int at, const char *fmt, ...)
{
    va_list ap;

    p->err->pos = at < p->n ? p->pos[at] : p->end;
    snprintf(p->err->name, sizeof(p->err->name), "%s", at < p->n ? hns_symbol_name(p->sym[at]) : "");
    va_start(ap, fmt);
    vsnprintf(p->err->message, sizeof(p->err->message), fmt, ap);
    va_end(ap);
    return -EINVAL;
}

static int cls(const struct parser *p, int k)
{
    return p->i + k < p->n ? symbols[p->sym[p->i + k]].cls : -1;
}

static const char *cur_name(const struct parser *p)
{
    return p->i < p->n ? symbols[p->sym[p->i]].name : "the end";
}

/* Appends a node as the last child of parent (-1: none). Returns its index
 * or -1 when the tree is full (err says so). */
static int add(struct parser *p, int parent, int kind, int sym, int at)
{
    struct hns_ast *a = p->ast;
    struct hns_node *nd;

    if (a->n >= HNS_MAX_NODES) {
        fail(p, at, "the sign is too long for one description");
        return -1;
    }
    nd = &a->node[a->n];
    nd->kind = (int16_t)kind;
    nd->sym = (int16_t)sym;
    nd->pos = at < p->n ? p->pos[at] : 0;
    nd->first = nd->next = -1;
    if (parent >= 0) {
        int *link = &a->node[parent].first;

        while (*link >= 0)
            link = &a->node[*link].next;
        *link = a->n;
    }
    return a->n++;
}

/* Adds the current symbol as a node of `kind` and moves on. */
static int take(struct parser *p, int parent, int kind)
{
    int nd = add(p, parent, kind, p->sym[p->i], p->i);

    if (nd >= 0)
        p->i++;
    return nd;
}

static int is_site_start(int c)
{
    return c == HC_BODY || c == HC_ARM || c == HC_HANDPART || c == HC_DIGIT ||
           c == HC_FINGERPART || c == HC_LR || c == HC_NEUTRAL;
}

static int is_named(const struct parser *p, const char *name)
{
    return p->i < p->n && strcmp(symbols[p->sym[p->i]].name, name) == 0;
}

/* A run of digits (fingers) into an HN_FINGERS node, with the bending that
 * follows it when `bend`. */
static int parse_digits(struct parser *p, int parent, int bend)
{
    int f = add(p, parent, HN_FINGERS, -1, p->i);

    if (f < 0)
        return -EINVAL;
    while (cls(p, 0) == HC_DIGIT)
        if (take(p, f, HN_DIGIT) < 0)
            return -EINVAL;
    if (bend && cls(p, 0) == HC_BEND && take(p, f, HN_MOD) < 0)
        return -EINVAL;
    return 0;
}

/* Two fingers (or sets of them) in contact inside a handshape: digits, a
 * finger part or hamcross, digits ("the thumb's tip on the index"). */
static int parse_finger_contact(struct parser *p, int parent)
{
    int f = p->ast->n;

    if (parse_digits(p, parent, 0) < 0)
        return -EINVAL;
    if (cls(p, 0) != HC_FINGERPART && !is_named(p, "hamcross"))
        return 0;
    if (take(p, f, HN_MOD) < 0)
        return -EINVAL;
    if (cls(p, 0) != HC_DIGIT)
        return fail(p, p->i, "expected the finger touched, not %s", cur_name(p));
    return take(p, f, HN_DIGIT) < 0 ? -EINVAL : 0; /* one: digits after it select */
}

static int parse_shape(struct parser *p, int parent)
{
    int s = take(p, parent, HN_SHAPE), b;

    if (s < 0)
        return -EINVAL;
    for (;;) {
        int c = cls(p, 0);

        if (c == HC_THUMBMOD || c == HC_BEND) {
            if (take(p, s, HN_MOD) < 0)
                return -EINVAL;
        } else if (c == HC_DIGIT) {
            int k = 0;

            while (cls(p, k) == HC_DIGIT)
                k++;
            if (cls(p, k) == HC_FINGERPART ||
                (p->i + k < p->n && !strcmp(symbols[p->sym[p->i + k]].name, "hamcross"))) {
                if (parse_finger_contact(p, s) < 0)
                    return -EINVAL;
            } else if (parse_digits(p, s, 1) < 0) {
                return -EINVAL;
            }
        } else if (c == HC_BETWEEN) {
            if ((b = take(p, s, HN_BETWEEN)) < 0)
                return -EINVAL;
            if (cls(p, 0) != HC_SHAPE)
                return fail(p, p->i, "expected a second handshape after hambetween, not %s",
                            cur_name(p));
            return parse_shape(p, b);
        } else {
            return 0;
        }
    }
}

/* A symbol of class c with an optional hambetween alternative. */
static int parse_dir(struct parser *p, int parent, int c, int kind, const char *what)
{
    int nd, b;

    if (cls(p, 0) != c)
        return fail(p, p->i, "expected %s, not %s", what, cur_name(p));
    if ((nd = take(p, parent, kind)) < 0)
        return -EINVAL;
    if (kind == HN_EXTFINGER && cls(p, 0) == HC_EXTFINGER && take(p, nd, HN_EXTFINGER) < 0)
        return -EINVAL; /* a secondary direction */
    if (cls(p, 0) == HC_BETWEEN) {
        if ((b = take(p, nd, HN_BETWEEN)) < 0)
            return -EINVAL;
        if (cls(p, 0) != c)
            return fail(p, p->i, "expected %s after hambetween, not %s", what, cur_name(p));
        if (take(p, b, kind) < 0)
            return -EINVAL;
    }
    if (cls(p, 0) == HC_ORIREL && take(p, nd, HN_MOD) < 0)
        return -EINVAL;
    return 0;
}

/* Extended finger direction and palm orientation; `palm_only` for a
 * change of the palm alone after hamreplace. */
static int parse_ori(struct parser *p, int parent, int palm_only)
{
    int rel = cls(p, 0) == HC_ORIREL ? p->i++ : -1;

    if (!palm_only) {
        int ext = p->ast->n; /* the node parse_dir adds first */

        if (parse_dir(p, parent, HC_EXTFINGER, HN_EXTFINGER, "an extended finger direction") < 0)
            return -EINVAL;
        if (rel >= 0 && add(p, ext, HN_MOD, p->sym[rel], rel) < 0)
            return -EINVAL;
    }
    return parse_dir(p, parent, HC_PALM, HN_PALM, "a palm orientation");
}

static int parse_site(struct parser *p, int parent)
{
    int s = add(p, parent, HN_SITE, -1, p->i), c;

    if (s < 0)
        return -EINVAL;
    while (cls(p, 0) == HC_LR)
        if (take(p, s, HN_MOD) < 0)
            return -EINVAL;
    c = cls(p, 0);
    /* The site's own position, after any left/right marks before it: the
     * marks' side depends on which side of the site they stand. */
    p->ast->node[s].pos = p->i < p->n ? p->pos[p->i] : 0;
    if (c == HC_BODY || c == HC_ARM || c == HC_HANDPART || c == HC_NEUTRAL || c == HC_FINGERPART) {
        p->ast->node[s].sym = (int16_t)p->sym[p->i++];
    } else if (c == HC_DIGIT) {
        if (parse_digits(p, s, 0) < 0)
            return -EINVAL;
        if (cls(p, 0) == HC_FINGERPART)
            p->ast->node[s].sym = (int16_t)p->sym[p->i++];
    } else {
        return fail(p, p->i, "expected a location, not %s", cur_name(p));
    }
    while (cls(p, 0) == HC_LR || cls(p, 0) == HC_COREF) {
        int k = 0;

        while (cls(p, k) == HC_LR)
            k++;
        c = cls(p, k);
        if (k && (c == HC_BODY || c == HC_ARM || c == HC_HANDPART || c == HC_NEUTRAL ||
                  c == HC_FINGERPART || c == HC_DIGIT))
            break; /* the marks stand before the next site */
        if (take(p, s, HN_MOD) < 0)
            return -EINVAL;
    }
    return 0;
}

/* site [hambetween site] {contact}, then the same again when the first
 * site was the moving hand's part that touches the second. */
static int parse_loc(struct parser *p, int parent)
{
    int l = add(p, parent, HN_LOC, -1, p->i), b;

    if (l < 0)
        return -EINVAL;
    if (cls(p, 0) == HC_NONDOM && take(p, l, HN_MOD) < 0)
        return -EINVAL;
    for (int k = 0; k < 2; k++) {
        int site = p->ast->n, sc, contact = 0;

        if (parse_site(p, l) < 0)
            return -EINVAL;
        if (cls(p, 0) == HC_BETWEEN) {
            if ((b = take(p, l, HN_BETWEEN)) < 0 || parse_site(p, b) < 0)
                return -EINVAL;
        }
        while (cls(p, 0) == HC_CONTACT) {
            if (take(p, l, HN_CONTACT) < 0)
                return -EINVAL;
            contact = 1;
        }
        /* only a hand part in contact is followed by the site it touches */
        sc = hns_symbol_class(p->ast->node[site].sym);
        if (!contact || !is_site_start(cls(p, 0)) ||
            (sc != HC_HANDPART && sc != HC_FINGERPART && p->ast->node[site].sym >= 0))
            break;
    }
    return 0;
}

enum { HAS_SHAPE = 1, HAS_ORI = 2, HAS_LOC = 4, HAS_CONST = 8 };

/* One hand's items inside a split: [shape] [orientation] [location]. */
static int parse_hand(struct parser *p, int hand, int *has)
{
    *has = 0;
    if (cls(p, 0) == HC_SHAPE) {
        if (parse_shape(p, hand) < 0)
            return -EINVAL;
        *has |= HAS_SHAPE;
    }
    if (cls(p, 0) == HC_EXTFINGER || cls(p, 0) == HC_ORIREL) {
        if (parse_ori(p, hand, 0) < 0)
            return -EINVAL;
        *has |= HAS_ORI;
    } else if (cls(p, 0) == HC_PALM) {
        if (parse_ori(p, hand, 1) < 0)
            return -EINVAL;
        *has |= HAS_ORI;
    }
    if (is_site_start(cls(p, 0)) || cls(p, 0) == HC_NONDOM) {
        if (parse_loc(p, hand) < 0)
            return -EINVAL;
        *has |= HAS_LOC;
    }
    if (!*has)
        return fail(p, p->i, "expected a handshape, orientation or location in the bracket, not %s",
                    cur_name(p));
    return 0;
}

/* hamparbegin hand hamplus hand hamparend; or, with one location and no
 * hamplus, a hand constellation. */
static int parse_split(struct parser *p, int parent, int *has)
{
    int open = p->i, s = take(p, parent, HN_SPLIT), h, has2;

    if (s < 0 || (h = add(p, s, HN_HAND, -1, p->i)) < 0 || parse_hand(p, h, has) < 0)
        return -EINVAL;
    if (cls(p, 0) == HC_PAREND && *has == HAS_LOC) {
        p->ast->node[s].kind = HN_CONSTELLATION;
        p->i++;
        *has = HAS_CONST; /* the location of the pair may follow */
        return 0;
    }
    if (cls(p, 0) != HC_PLUS)
        return fail(p, p->i < p->n ? p->i : open, "expected hamplus between the two hands, not %s",
                    cur_name(p));
    p->i++;
    if ((h = add(p, s, HN_HAND, -1, p->i)) < 0 || parse_hand(p, h, &has2) < 0)
        return -EINVAL;
    *has |= has2;
    if (cls(p, 0) != HC_PAREND)
        return fail(p, p->i < p->n ? p->i : open, "hamparbegin is not closed: expected hamparend, not %s",
                    cur_name(p));
    p->i++;
    return 0;
}

static int parse_config(struct parser *p, int sign)
{
    int has = 0, got;

    for (;;) {
        int c = cls(p, 0), c1 = cls(p, 1);

        if (c == HC_SHAPE) {
            if (has & HAS_SHAPE)
                return fail(p, p->i, "a second handshape: a change of handshape is written with hamreplace");
            if (has & (HAS_ORI | HAS_LOC))
                return fail(p, p->i, "the handshape comes before the orientation and the location");
            if (parse_shape(p, sign) < 0)
                return -EINVAL;
            has |= HAS_SHAPE;
        } else if (c == HC_EXTFINGER || c == HC_ORIREL) {
            if (!(has & HAS_SHAPE))
                return fail(p, p->i, "expected a handshape before the orientation, not %s", cur_name(p));
            if (has & (HAS_ORI | HAS_LOC))
                return fail(p, p->i, "a second orientation: a change is written with hamreplace");
            if (parse_ori(p, sign, 0) < 0)
                return -EINVAL;
            has |= HAS_ORI;
        } else if (c == HC_PALM && !(has & HAS_ORI)) {
            return fail(p, p->i, "expected an extended finger direction before the palm orientation");
        } else if ((is_site_start(c) || c == HC_NONDOM) && !(has & HAS_LOC)) {
            if (!(has & HAS_ORI))
                return fail(p, p->i, "expected %s before the location",
                            has & HAS_SHAPE ? "the orientation" : "a handshape");
            if (parse_loc(p, sign) < 0)
                return -EINVAL;
            has |= HAS_LOC;
        } else if (c == HC_PARBEGIN && !(has & HAS_LOC) &&
                   (c1 == HC_SHAPE || c1 == HC_EXTFINGER || c1 == HC_ORIREL || c1 == HC_PALM ||
                    c1 == HC_NONDOM || is_site_start(c1))) {
            if (c1 == HC_SHAPE && (has & HAS_SHAPE))
                return fail(p, p->i + 1, "a second handshape: a change of handshape is written with hamreplace");
            if (parse_split(p, sign, &got) < 0)
                return -EINVAL;
            has |= got;
        } else {
            break;
        }
    }
    if (!(has & HAS_SHAPE))
        return fail(p, p->i, "expected a handshape, not %s", cur_name(p));
    if (!(has & HAS_ORI))
        return fail(p, p->i, "expected an extended finger direction, not %s", cur_name(p));
    return 0;
}

static int parse_action(struct parser *p, int parent);

static int is_end(int c)
{
    return c < 0 || c == HC_SEQEND || c == HC_PAREND || c == HC_FUSIONEND || c == HC_ALTEND ||
           c == HC_METAALT || c == HC_PLUS || c == HC_PUNCT || c == HC_ETC;
}

/* Actions until a closing bracket, a divider or the end. */
static int parse_actions(struct parser *p, int parent)
{
    while (!is_end(cls(p, 0)))
        if (parse_action(p, parent) < 0)
            return -EINVAL;
    return 0;
}

static const char *closer_name(int open_cls)
{
    switch (open_cls) {
    case HC_SEQBEGIN: return "hamseqend";
    case HC_PARBEGIN: return "hamparend";
    case HC_FUSIONBEGIN: return "hamfusionend";
    default: return "hamaltend";
    }
}

/* A bracketed group of actions, with its dividers. */
static int parse_group(struct parser *p, int parent)
{
    static const int kinds[] = {[HC_SEQBEGIN] = HN_SEQ, [HC_PARBEGIN] = HN_PAR,
                                [HC_FUSIONBEGIN] = HN_FUSION, [HC_ALTBEGIN] = HN_ALT};
    static const int closers[] = {[HC_SEQBEGIN] = HC_SEQEND, [HC_PARBEGIN] = HC_PAREND,
                                  [HC_FUSIONBEGIN] = HC_FUSIONEND, [HC_ALTBEGIN] = HC_ALTEND};
    int open = p->i, oc = cls(p, 0), g, divider;

    divider = oc == HC_PARBEGIN ? HC_PLUS : oc == HC_ALTBEGIN ? HC_METAALT : -2;
    if (++p->depth > HNS_MAX_DEPTH)
        return fail(p, p->i, "brackets nested deeper than %d", HNS_MAX_DEPTH);
    if ((g = take(p, parent, kinds[oc])) < 0)
        return -EINVAL;
    for (int part = 0;; part++) {
        int before = p->ast->n;

        if (parse_actions(p, g) < 0)
            return -EINVAL;
        if (p->ast->n == before)
            return fail(p, p->i, "an empty part of %s", hns_symbol_name(p->sym[open]));
        if (cls(p, 0) != divider || (divider == HC_PLUS && part > 0))
            break;
        if (take(p, g, HN_PLUSMARK) < 0)
            return -EINVAL;
    }
    if (cls(p, 0) != closers[oc]) {
        if (p->i >= p->n)
            return fail(p, open, "%s is not closed: %s is missing", hns_symbol_name(p->sym[open]),
                        closer_name(oc));
        return fail(p, p->i, "expected %s to close %s at %d, not %s", closer_name(oc),
                    hns_symbol_name(p->sym[open]), p->pos[open], cur_name(p));
    }
    p->i++;
    p->depth--;
    return 0;
}

static int parse_replace(struct parser *p, int parent)
{
    int r = take(p, parent, HN_REPLACE), got = 0;

    if (r < 0)
        return -EINVAL;
    if (cls(p, 0) == HC_PARBEGIN)
        return parse_split(p, r, &got);
    if (cls(p, 0) == HC_SHAPE) {
        if (parse_shape(p, r) < 0)
            return -EINVAL;
        got = 1;
    }
    if (cls(p, 0) == HC_EXTFINGER || cls(p, 0) == HC_ORIREL || cls(p, 0) == HC_PALM) {
        if (parse_ori(p, r, cls(p, 0) == HC_PALM) < 0)
            return -EINVAL;
        got = 1;
    }
    return got ? 0 : fail(p, p->i, "expected the handshape or orientation that hamreplace changes to, not %s",
                          cur_name(p));
}

/* What may follow an action: its manner, size, path shape, repetition. */
static int parse_action_mods(struct parser *p, int a)
{
    int akind = p->ast->node[a].kind, acls = hns_symbol_class(p->ast->node[a].sym), b;
    int has_target = 0;

    for (;;) {
        int c = cls(p, 0);

        if (c == HC_CLOCK || c == HC_ELLIPSE || c == HC_INCDEC) {
            if (acls != HC_CIRCLE)
                return fail(p, p->i, "%s belongs after a circular movement", cur_name(p));
            if (take(p, a, HN_MOD) < 0)
                return -EINVAL;
        } else if (c == HC_ARC || c == HC_WAVE) {
            if (acls != HC_STRAIGHT)
                return fail(p, p->i, "%s belongs after a straight movement", cur_name(p));
            if (take(p, a, HN_MOD) < 0)
                return -EINVAL;
        } else if (c == HC_SIZE || c == HC_MANNER) {
            if (take(p, a, HN_MOD) < 0)
                return -EINVAL;
        } else if (c == HC_CONTACT) {
            if (take(p, a, HN_CONTACT) < 0)
                return -EINVAL;
        } else if (c == HC_REPEAT) {
            if (take(p, a, HN_REPEAT) < 0)
                return -EINVAL;
        } else if (c == HC_BETWEEN && akind == HN_MOTION && (acls == HC_STRAIGHT || acls == HC_CIRCLE)) {
            if ((b = take(p, a, HN_BETWEEN)) < 0)
                return -EINVAL;
            if (cls(p, 0) != acls)
                return fail(p, p->i, "expected a second movement of the same kind after hambetween, not %s",
                            cur_name(p));
            if (take(p, b, HN_MOTION) < 0)
                return -EINVAL;
        } else if (is_site_start(c) && akind == HN_MOTION && acls == HC_STRAIGHT && !has_target) {
            if (parse_loc(p, a) < 0) /* where the movement ends */
                return -EINVAL;
            has_target = 1;
        } else {
            return 0;
        }
    }
}

static int parse_action(struct parser *p, int parent)
{
    int c = cls(p, 0), a;

    switch (c) {
    case HC_STRAIGHT: case HC_CIRCLE: case HC_WRIST: case HC_NOMOTION: case HC_MOVEOTHER:
        a = take(p, parent, HN_MOTION);
        break;
    case HC_FINGERPLAY:
        a = take(p, parent, HN_MOTION);
        if (a >= 0 && cls(p, 0) == HC_DIGIT && parse_digits(p, a, 0) < 0)
            return -EINVAL;
        break;
    case HC_REPLACE:
        a = p->ast->n;
        if (parse_replace(p, parent) < 0)
            return -EINVAL;
        break;
    case HC_SEQBEGIN: case HC_PARBEGIN: case HC_FUSIONBEGIN: case HC_ALTBEGIN:
        a = p->ast->n;
        if (parse_group(p, parent) < 0)
            return -EINVAL;
        break;
    case HC_CONTACT: /* a movement into contact at the place it was */
        a = add(p, parent, HN_MOTION, -1, p->i);
        if (a >= 0 && take(p, a, HN_CONTACT) < 0)
            return -EINVAL;
        break;
    case HC_NONDOM: case HC_BODY: case HC_ARM: case HC_HANDPART: case HC_DIGIT:
    case HC_FINGERPART: case HC_LR: case HC_NEUTRAL: /* a movement to a location */
        a = add(p, parent, HN_MOTION, -1, p->i);
        if (a >= 0 && parse_loc(p, a) < 0)
            return -EINVAL;
        break;
    case HC_SHAPE:
        return fail(p, p->i, "a handshape among the movements: a change is written with hamreplace");
    case HC_EXTFINGER: case HC_PALM: case HC_ORIREL:
        return fail(p, p->i, "an orientation among the movements: a change is written with hamreplace");
    case HC_SYMM:
        return fail(p, p->i, "the symmetry operator comes first, before the handshape");
    default:
        return fail(p, p->i, "%s cannot stand here (after the movements begin)", cur_name(p));
    }
    if (a < 0)
        return -EINVAL;
    return parse_action_mods(p, a);
}

static int parse_sign(struct parser *p)
{
    int sign = add(p, -1, HN_SIGN, -1, 0), sy;

    if (sign < 0)
        return -EINVAL;
    while (cls(p, 0) == HC_VERSION || cls(p, 0) == HC_MIME ||
           (cls(p, 0) == HC_NONDOM && cls(p, 1) != HC_SYMM))
        if (take(p, sign, HN_META) < 0)
            return -EINVAL;
    if (cls(p, 0) == HC_SYMM) {
        if ((sy = take(p, sign, HN_SYMM)) < 0)
            return -EINVAL;
        while (is_named(p, "hamfingerstraightmod") || is_named(p, "hamlargemod") ||
               is_named(p, "hamalternatingmotion") || is_named(p, "hamnondominant"))
            if (take(p, sy, HN_MOD) < 0)
                return -EINVAL;
    }
    if (p->i >= p->n)
        return fail(p, p->i, "empty: a sign starts with a handshape");
    if (parse_config(p, sign) < 0 || parse_actions(p, sign) < 0)
        return -EINVAL;
    while (cls(p, 0) == HC_PUNCT || cls(p, 0) == HC_ETC)
        if (take(p, sign, HN_META) < 0)
            return -EINVAL;
    if (p->i < p->n) {
        int c = cls(p, 0);

        if (c == HC_PLUS)
            return fail(p, p->i, "hamplus outside a bracket");
        if (c == HC_METAALT)
            return fail(p, p->i, "hammetaalt outside hamaltbegin ... hamaltend");
        if (c == HC_SEQEND || c == HC_PAREND || c == HC_FUSIONEND || c == HC_ALTEND)
            return fail(p, p->i, "%s without its opening bracket", cur_name(p));
        return fail(p, p->i, "%s cannot stand after the end of the sign", cur_name(p));
    }
    return 0;
}

int hns_parse_symbols(const int *syms, int n, struct hns_ast *ast, struct hns_error *err)
{
    int pos[HNS_MAX_SYMBOLS], kept[HNS_MAX_SYMBOLS];
    struct parser p = {.sym = kept, .pos = pos, .end = n, .ast = ast, .err = err};

    memset(err, 0, sizeof(*err));
    ast->n = 0;
    if (n > HNS_MAX_SYMBOLS) {
        err->pos = HNS_MAX_SYMBOLS;
        snprintf(err->message, sizeof(err->message), "longer than %d symbols", HNS_MAX_SYMBOLS);
        return -EINVAL;
    }
    for (int i = 0; i < n; i++) {
        if (hns_symbol_class(syms[i]) < 0) {
            err->pos = i;
            snprintf(err->message, sizeof(err->message), "not a HamNoSys symbol");
            return -EINVAL;
        }
        if (hns_symbol_class(syms[i]) == HC_SPACE)
            continue; /* spaces only separate */
        kept[p.n] = syms[i];
        pos[p.n++] = i;
    }
    return parse_sign(&p);
}

/* One code point from s at *at (advanced); -1 for bytes that are not
 * UTF-8 (overlong, surrogates, truncated). */
static long utf8_next(const unsigned char *s, size_t len, size_t *at)
{
    unsigned char c = s[(*at)++];
    int extra = c < 0x80 ? 0 : (c & 0xE0) == 0xC0 ? 1 : (c & 0xF0) == 0xE0 ? 2 : (c & 0xF8) == 0xF0 ? 3 : -1;
    static const long min[] = {0, 0x80, 0x800, 0x10000};
    long cp;

    if (extra < 0)
        return -1;
    cp = extra ? c & (0x3F >> extra) : c;
    for (int k = 0; k < extra; k++) {
        if (*at >= len || (s[*at] & 0xC0) != 0x80)
            return -1;
        cp = (cp << 6) | (s[(*at)++] & 0x3F);
    }
    if (cp < min[extra] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
        return -1;
    return cp;
}

int hns_tokenize(const char *s, size_t len, int *syms, int *n, struct hns_error *err)
{
    size_t at = 0;

    memset(err, 0, sizeof(*err));
    *n = 0;
    while (at < len) {
        long cp = utf8_next((const unsigned char *)s, len, &at);
        int sym;

        err->pos = *n;
        if (*n >= HNS_MAX_SYMBOLS) {
            snprintf(err->message, sizeof(err->message), "longer than %d symbols", HNS_MAX_SYMBOLS);
            return -EINVAL;
        }
        if (cp < 0) {
            snprintf(err->message, sizeof(err->message), "not UTF-8");
            return -EINVAL;
        }
        sym = hns_symbol_of_code((uint32_t)cp);
        if (sym < 0) {
            snprintf(err->name, sizeof(err->name), "U+%04lX", (unsigned long)cp);
            snprintf(err->message, sizeof(err->message), "U+%04lX is not a HamNoSys 4 symbol",
                     (unsigned long)cp);
            return -EINVAL;
        }
        syms[(*n)++] = sym;
    }
    err->pos = 0;
    return 0;
}

int hns_parse(const char *s, size_t len, struct hns_ast *ast, struct hns_error *err)
{
    int syms[HNS_MAX_SYMBOLS], n;

    ast->n = 0;
    if (hns_tokenize(s, len, syms, &n, err) < 0)
        return -EINVAL;
    return hns_parse_symbols(syms, n, ast, err);
}
