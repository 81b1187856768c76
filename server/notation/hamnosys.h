/* hamnosys: HamNoSys 4 strings (UTF-8 of the font's code points U+E000..
 * U+E0F1 and a few ASCII ones) read into a tree that follows the notation's
 * grammar: symmetry operator, handshape with its diacritics, extended
 * finger direction and palm orientation, location, and the actions. */
#ifndef ZHEST_HAMNOSYS_H
#define ZHEST_HAMNOSYS_H

#include <stddef.h>
#include <stdint.h>

#define HNS_MAX_SYMBOLS 512 /* code points in one sign */
#define HNS_MAX_NODES 640
#define HNS_MAX_DEPTH 16    /* nested brackets */
#define HNS_NAME_MAX 32
#define HNS_MESSAGE_MAX 160

/* What a symbol is, for the grammar. */
enum hns_class {
    HC_SPACE, HC_PUNCT, HC_ALTBEGIN, HC_METAALT, HC_ALTEND,
    HC_SHAPE, HC_THUMBMOD, HC_BEND, HC_EXTFINGER, HC_PALM,
    HC_BODY, HC_ARM, HC_HANDPART, HC_DIGIT, HC_FINGERPART, HC_LR, HC_COREF, HC_NEUTRAL,
    HC_STRAIGHT, HC_CIRCLE, HC_WRIST, HC_FINGERPLAY, HC_REPLACE, HC_MOVEOTHER, HC_NOMOTION,
    HC_CLOCK, HC_ARC, HC_WAVE, HC_ELLIPSE, HC_INCDEC, HC_SIZE, HC_MANNER, HC_CONTACT,
    HC_REPEAT, HC_SEQBEGIN, HC_SEQEND, HC_PARBEGIN, HC_PAREND, HC_FUSIONBEGIN, HC_FUSIONEND,
    HC_BETWEEN, HC_PLUS, HC_SYMM, HC_NONDOM, HC_ETC, HC_ORIREL, HC_MIME, HC_VERSION
};

/* A node of the tree. `sym` is the symbol that makes it (an index into the
 * symbol table, -1 for a node no symbol makes, e.g. one hand of a split);
 * `pos` the index in code points of its first symbol. */
enum hns_kind {
    HN_SIGN,     /* the root */
    HN_META,     /* hamversion40, hammime, hamnondominant at the start, punctuation, hametc */
    HN_SYMM,     /* symmetry operator; children: HN_MOD */
    HN_SPLIT,    /* hamparbegin X hamplus X hamparend: two HN_HAND (dominant first) */
    HN_HAND,     /* one hand's part of the initial configuration */
    HN_SHAPE,    /* a base form; children: HN_MOD (thumb, bending), HN_FINGERS, HN_BETWEEN */
    HN_FINGERS,  /* digits; children: HN_DIGIT, then an optional HN_MOD (the last one's
                  * bending); or digits, HN_MOD (a finger part or hamcross), digits:
                  * fingers in contact */
    HN_DIGIT,
    HN_MOD,      /* a modifier: of a shape, a movement, a symmetry operator */
    HN_EXTFINGER,/* children: a second HN_EXTFINGER (secondary), HN_BETWEEN, HN_MOD (relative) */
    HN_PALM,     /* children: HN_BETWEEN, HN_MOD (relative) */
    HN_LOC,      /* a location; children: HN_SITE (one or two), HN_BETWEEN, HN_CONTACT, HN_MOD */
    HN_SITE,     /* a body, arm or hand site; children: HN_MOD (left/right), HN_FINGERS, HN_MOD (finger part) */
    HN_CONTACT,
    HN_BETWEEN,  /* hambetween; child: the second alternative */
    HN_CONSTELLATION, /* hamparbegin site contact site hamparend: how the hands touch */
    HN_MOTION,   /* a simple movement; children: HN_MOD, HN_REPEAT, HN_LOC (target), HN_BETWEEN */
    HN_REPLACE,  /* hamreplace; children: HN_SHAPE, HN_EXTFINGER, HN_PALM or an HN_SPLIT */
    HN_SEQ,      /* hamseqbegin ... hamseqend */
    HN_PAR,      /* hamparbegin ... [hamplus ...] hamparend in the movement: simultaneous */
    HN_FUSION,   /* hamfusionbegin ... hamfusionend */
    HN_ALT,      /* hamaltbegin ... hammetaalt ... hamaltend */
    HN_PLUSMARK, /* where hamplus divided an HN_PAR: the dominant's part is before it */
    HN_REPEAT
};

struct hns_node {
    int16_t kind;
    int16_t sym;
    int32_t pos;
    int32_t first; /* first child, or -1 */
    int32_t next;  /* next sibling, or -1 */
};

struct hns_ast {
    int n;
    struct hns_node node[HNS_MAX_NODES]; /* node[0] is HN_SIGN */
};

struct hns_error {
    int pos;                    /* index in code points, -1 when not a symbol's */
    char name[HNS_NAME_MAX];    /* the symbol's name, or "U+XXXX", or "" */
    char message[HNS_MESSAGE_MAX];
};

/* The symbol table: 209 HamNoSys 4 symbols. */
int hns_nsymbols(void);
const char *hns_symbol_name(int sym);
uint32_t hns_symbol_code(int sym);
int hns_symbol_class(int sym);
/* The symbol named `name` (SiGML's element names), or -1. */
int hns_symbol_find(const char *name);
/* The symbol of code point cp, or -1. */
int hns_symbol_of_code(uint32_t cp);

/* Reads the HamNoSys string s (len bytes of UTF-8; NUL not needed) into
 * *ast, which the caller owns (it is large: keep it off small stacks). On
 * failure err gives the position in code points, the symbol's name and what
 * was expected. Returns 0, or -EINVAL. Safe on any bytes (a fuzz entry). */
int hns_parse(const char *s, size_t len, struct hns_ast *ast, struct hns_error *err);

/* The symbols of s (len bytes of UTF-8) into syms (HNS_MAX_SYMBOLS of
 * them), *n their number. Returns 0, or -EINVAL with err at the code point
 * that is not UTF-8 or not a symbol. */
int hns_tokenize(const char *s, size_t len, int *syms, int *n, struct hns_error *err);

/* The same for a sequence of symbol indices (SiGML gives names). */
int hns_parse_symbols(const int *syms, int n, struct hns_ast *ast, struct hns_error *err);

/* Appends the UTF-8 of symbol sym to buf (len bytes, NUL-terminated);
 * returns 0 or -ENOSPC. */
int hns_append(char *buf, size_t len, int sym);

#endif
