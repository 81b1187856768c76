/* Unit tests of HamNoSys 4 and SiGML: the symbol table against the
 * reference list, the parser's tree and its refusals (positions and names),
 * readings checked against the symbols' meanings, the corpus of
 * tests/hamnosys/corpus.tsv (every line parsed or refused as it says, every
 * well-formed one synthesised with the joints in range), the seed lexicon
 * written in HamNoSys and read back, and SiGML documents. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/collide.h"
#include "engine/rom.h"
#include "engine/synth.h"
#include "notation/desc.h"
#include "notation/hamnosys.h"
#include "notation/hamnosys_map.h"
#include "notation/inv.h"
#include "notation/sigml.h"

#define RANGE_SLACK 0.0175f /* 1 degree, as test_synth */
#define LINE_MAX 4096

static struct avatar avatar;
static struct collide_body body;
static struct inventory inv;
static json_t *lexicon;
static float neutral[SKEL_MAX_BONES * 3];
static struct hns_ast ast;

static int setup(void **state)
{
    json_t *doc = json_load_file("schema/seed/inventory.json", 0, NULL);
    json_t *demo = json_load_file("schema/seed/signs.json", 0, NULL);
    struct motion m;
    char err[256];
    int rc = -1;

    (void)state;
    lexicon = json_load_file("schema/seed/lexicon.json", 0, NULL);
    if (doc && demo && lexicon && avatar_generate(&avatar) == 0 && collide_init(&avatar, &body) == 0 &&
        inv_load(doc, &inv, err, sizeof(err)) == 0 &&
        motion_from_keys(json_object_get(json_array_get(json_object_get(demo, "signs"), 0), "keys"),
                         &avatar.skel, NULL, 0, NULL, &m, err, sizeof(err)) == 0) {
        memcpy(neutral, m.frames, sizeof(float) * 3 * (size_t)avatar.skel.n);
        motion_free(&m);
        rc = 0;
    }
    json_decref(doc);
    json_decref(demo);
    return rc;
}

static int teardown(void **state)
{
    (void)state;
    inv_free(&inv);
    avatar_free(&avatar);
    json_decref(lexicon);
    return 0;
}

/* The UTF-8 of symbols named in the space-separated list; "U+XXXX" stands
 * for that code point itself. */
static void utf8_of(const char *names, char *out, size_t len)
{
    char one[64];

    out[0] = '\0';
    while (*names) {
        size_t n = strcspn(names, " ");

        snprintf(one, sizeof(one), "%.*s", (int)n, names);
        if (!strncmp(one, "U+", 2)) {
            unsigned long c = strtoul(one + 2, NULL, 16);
            size_t at = strlen(out);

            if (c < 0x80)
                out[at++] = (char)c;
            else if (c < 0x800) {
                out[at++] = (char)(0xC0 | (c >> 6));
                out[at++] = (char)(0x80 | (c & 0x3F));
            } else {
                out[at++] = (char)(0xE0 | (c >> 12));
                out[at++] = (char)(0x80 | ((c >> 6) & 0x3F));
                out[at++] = (char)(0x80 | (c & 0x3F));
            }
            out[at] = '\0';
        } else if (n) {
            int sym = hns_symbol_find(one);

            if (sym < 0)
                fail_msg("no symbol %s", one);
            assert_int_equal(hns_append(out, len, sym), 0);
        }
        names += n;
        names += *names == ' ';
    }
}

static int parse_names(const char *names, struct hns_error *err)
{
    char s[LINE_MAX];

    utf8_of(names, s, sizeof(s));
    return hns_parse(s, strlen(s), &ast, err);
}

/* Reads names into a description; notes gets the approximations. */
static json_t *read_names(const char *names, json_t *notes)
{
    char s[LINE_MAX];
    struct hns_error err;
    json_t *d = NULL;

    utf8_of(names, s, sizeof(s));
    if (hnsmap_read_string(s, strlen(s), NULL, &inv, &d, notes, &err) < 0)
        fail_msg("%s: symbol %d (%s): %s", names, err.pos, err.name, err.message);
    return d;
}

static const char *dom(const json_t *d, int phase, const char *key)
{
    const json_t *h = json_object_get(json_array_get(json_object_get(d, "phases"), (size_t)phase), "dominant");

    return json_string_value(json_object_get(h, key));
}

static const char *loc(const json_t *d, const char *key)
{
    const json_t *h = json_object_get(json_array_get(json_object_get(d, "phases"), 0), "dominant");

    return json_string_value(json_object_get(json_object_get(h, "location"), key));
}

static const char *mv(const json_t *d, const char *key)
{
    return json_string_value(
        json_object_get(json_object_get(json_array_get(json_object_get(d, "phases"), 0), "movement"), key));
}

/* --- the symbol table --- */

/* Every row of the reference list (tests/hamnosys/symbols.tsv, a copy of
 * the shared reference) is in the table with its code point. */
static void test_symbols_match_reference(void **state)
{
    FILE *f = fopen("tests/hamnosys/symbols.tsv", "r");
    char line[256], name[64], cp[32], also[64];
    int rows = 0;

    (void)state;
    assert_non_null(f);
    while (fgets(line, sizeof(line), f)) {
        int n;

        also[0] = '\0';
        if (line[0] == '#' || !strncmp(line, "name\t", 5))
            continue;
        n = sscanf(line, "%63[^\t]\tU+%31[0-9A-Fa-f]\t%63[^\n]", name, cp, also);
        assert_true(n >= 2);
        rows++;
        assert_true(hns_symbol_find(name) >= 0);
        assert_int_equal(hns_symbol_code(hns_symbol_find(name)), strtoul(cp, NULL, 16));
        assert_int_equal(hns_symbol_of_code((uint32_t)strtoul(cp, NULL, 16)), hns_symbol_find(name));
        if (!strncmp(also, "also U+", 7)) /* a second code point of the font */
            assert_int_equal(hns_symbol_of_code((uint32_t)strtoul(also + 7, NULL, 16)), hns_symbol_find(name));
    }
    fclose(f);
    assert_int_equal(rows, 209);
    assert_int_equal(hns_nsymbols(), 209);
}

/* --- the parser --- */

static int child(int nd, int k)
{
    int c = ast.node[nd].first;

    while (c >= 0 && k-- > 0)
        c = ast.node[c].next;
    return c;
}

static const char *sym_of(int nd)
{
    return hns_symbol_name(ast.node[nd].sym);
}

static void test_tree(void **state)
{
    struct hns_error err;
    int s, l, site, m;

    (void)state;
    assert_int_equal(parse_names("hamsymmlr hamflathand hamthumboutmod hamextfingeru hampalml hamlrat "
                                 "hamshoulders hamtouch hammoveo hamsmallmod hamrepeatfromstart", &err), 0);
    assert_int_equal(ast.node[child(0, 0)].kind, HN_SYMM);
    s = child(0, 1);
    assert_int_equal(ast.node[s].kind, HN_SHAPE);
    assert_string_equal(sym_of(s), "hamflathand");
    assert_string_equal(sym_of(child(s, 0)), "hamthumboutmod");
    assert_int_equal(ast.node[child(0, 2)].kind, HN_EXTFINGER);
    assert_int_equal(ast.node[child(0, 3)].kind, HN_PALM);
    l = child(0, 4);
    assert_int_equal(ast.node[l].kind, HN_LOC);
    site = child(l, 0);
    assert_string_equal(sym_of(site), "hamshoulders");
    assert_int_equal(ast.node[site].pos, 6);                /* the site itself */
    assert_int_equal(ast.node[child(site, 0)].pos, 5);      /* hamlrat before it */
    assert_string_equal(sym_of(child(l, 1)), "hamtouch");
    m = child(0, 5);
    assert_int_equal(ast.node[m].kind, HN_MOTION);
    assert_string_equal(sym_of(m), "hammoveo");
    assert_string_equal(sym_of(child(m, 0)), "hamsmallmod");
    assert_int_equal(ast.node[child(m, 1)].kind, HN_REPEAT);
    assert_int_equal(child(0, 6), -1);

    /* a split of two hands' handshapes, then a group with a divider */
    assert_int_equal(parse_names("hamparbegin hamflathand hamplus hamfist hamparend hamextfingero hampalmd "
                                 "hamchest hamparbegin hammoveu hamplus hammoved hamparend", &err), 0);
    assert_int_equal(ast.node[child(0, 0)].kind, HN_SPLIT);
    assert_int_equal(ast.node[child(child(0, 0), 1)].kind, HN_HAND);
    assert_string_equal(sym_of(child(child(child(0, 0), 1), 0)), "hamfist");
    assert_int_equal(ast.node[child(0, 4)].kind, HN_PAR);
    assert_int_equal(ast.node[child(child(0, 4), 1)].kind, HN_PLUSMARK);
}

static void test_refusals(void **state)
{
    struct hns_error err;

    (void)state;
    assert_int_equal(hns_parse("\xee\x80\x81\xff", 4, &ast, &err), -EINVAL); /* not UTF-8 */
    assert_int_equal(err.pos, 1);
    assert_int_equal(hns_parse("\xee\x80", 2, &ast, &err), -EINVAL);         /* cut short */
    assert_int_equal(err.pos, 0);
    assert_int_equal(hns_parse("\xe0\x80\x81", 3, &ast, &err), -EINVAL);     /* overlong */
    assert_int_equal(hns_parse("\xed\xa0\x80", 3, &ast, &err), -EINVAL);     /* a surrogate */
    assert_int_equal(parse_names("hamflathand hampalmu hamextfingeru", &err), -EINVAL);
    assert_int_equal(err.pos, 1);
    assert_string_equal(err.name, "hampalmu");
    assert_non_null(strstr(err.message, "extended finger direction"));
    assert_int_equal(parse_names("hamflathand hamextfingero hampalmd hamseqbegin hammoveu", &err), -EINVAL);
    assert_string_equal(err.name, "hamseqbegin");
    assert_non_null(strstr(err.message, "hamseqend"));
}

/* --- readings, against what the symbols mean --- */

static void assert_round_trip(const json_t *d);

static void test_meaning_hand(void **state)
{
    json_t *notes = json_array(), *d;

    (void)state;
    d = read_names("hamflathand hamextfingeru hampalml hamchest hamtouch", notes);
    assert_string_equal(dom(d, 0, "handshape"), "flat");
    assert_string_equal(dom(d, 0, "fingers"), "up");
    assert_string_equal(dom(d, 0, "palm"), "left");
    assert_string_equal(loc(d, "level"), "chest");
    assert_true(json_is_true(json_object_get(json_object_get(json_object_get(
        json_array_get(json_object_get(d, "phases"), 0), "dominant"), "location"), "contact")));
    json_decref(d);
    /* fingers away, palm down; at the shoulders, the mark left of the site: the signer's right */
    d = read_names("hamfinger2 hamextfingero hampalmd hamlrat hamshoulders", notes);
    assert_string_equal(dom(d, 0, "handshape"), "index");
    assert_string_equal(dom(d, 0, "fingers"), "away");
    assert_string_equal(dom(d, 0, "palm"), "down");
    assert_string_equal(loc(d, "level"), "neck_shoulders");
    assert_string_equal(loc(d, "side"), "right");
    json_decref(d);
    /* fingers up, the palm glyph seen from above: its top is away from the body */
    d = read_names("hamflathand hamextfingeru hampalmu hamchest", notes);
    assert_string_equal(dom(d, 0, "palm"), "away");
    json_decref(d);
    /* diacritics: C with the fingers bent at the knuckles only is the flat C;
     * the fist with the thumb out; four fingers spread, the index rounded to
     * the thumb's tip is the О of the alphabet */
    d = read_names("hamceeall hamfingerstraightmod hamextfingeru hampalml hamchest", notes);
    assert_string_equal(dom(d, 0, "handshape"), "flat_c");
    json_decref(d);
    d = read_names("hamfist hamthumboutmod hamextfingeru hampalml hamchest", notes);
    assert_string_equal(dom(d, 0, "handshape"), "thumb");
    json_decref(d);
    d = read_names("hamfinger2345 hamindexfinger hamfingerbendmod hamthumb hamfingertip hamindexfinger "
                   "hamextfingeru hampalml hamchest", notes);
    assert_string_equal(dom(d, 0, "handshape"), "letter_o");
    json_decref(d);
    /* the double bendings: of all selected fingers, or of one after its digit */
    {
        static const char *const cases[][3] = {
            {"hamflathand hamdoublebent", "index", "double_bent"},
            {"hamfinger2345 hamdoublehooked", "little", "double_hooked"},
            {"hamfinger23 hammiddlefinger hamdoublebent", "middle", "double_bent"},
        };
        char names[128];

        for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
            snprintf(names, sizeof(names), "%s hamextfingero hampalml hamchest", cases[i][0]);
            d = read_names(names, notes);
            assert_string_equal(json_string_value(json_object_get(json_object_get(json_object_get(
                                    json_object_get(json_array_get(json_object_get(d, "phases"), 0), "dominant"),
                                    "handshape"), "fingers"), cases[i][1])),
                                cases[i][2]);
            assert_round_trip(d);
            json_decref(d);
        }
    }
    assert_int_equal(json_array_size(notes), 0);
    json_decref(notes);
}

/* d written in HamNoSys reads back as itself, with no note either way. */
static void assert_round_trip(const json_t *d)
{
    char hns[HNSMAP_MAX];
    json_t *back, *wn = json_array();
    struct hns_error e;

    assert_int_equal(hnsmap_write(d, &inv, hns, sizeof(hns), NULL, wn), 0);
    assert_int_equal(hnsmap_read_string(hns, strlen(hns), NULL, &inv, &back, wn, &e), 0);
    assert_true(json_equal(d, back));
    assert_int_equal(json_array_size(wn), 0);
    json_decref(back);
    json_decref(wn);
}

static void test_meaning_movement(void **state)
{
    json_t *notes = json_array(), *d;

    (void)state;
    d = read_names("hamflathand hamextfingero hampalmd hamchest hamcirclei", notes);
    assert_string_equal(mv(d, "path"), "circle_cw");
    json_decref(d);
    d = read_names("hamflathand hamextfingero hampalmd hamchest hammovel hamarcu", notes);
    assert_string_equal(mv(d, "path"), "semicircle_up");
    json_decref(d);
    d = read_names("hamflathand hamextfingero hampalmd hamchest hammoveul hamfast hamrepeatfromstart", notes);
    assert_string_equal(mv(d, "direction"), "up_left");
    assert_string_equal(mv(d, "speed"), "fast");
    assert_int_equal(json_integer_value(json_object_get(json_object_get(json_array_get(
                         json_object_get(d, "phases"), 0), "movement"), "repeat")), 2);
    json_decref(d);
    d = read_names("hamsymmlr hamflathand hamextfingero hampalmd hamchest hamparbegin hammovel hamplus "
                   "hammover hamparend", notes);
    assert_int_equal(json_integer_value(json_object_get(d, "hands")), 2);
    assert_string_equal(json_string_value(json_object_get(d, "symmetry")), "mirror");
    assert_string_equal(mv(d, "direction"), "together_horizontal");
    json_decref(d);
    /* clock positions: where a circle starts, seen from the front (frontal
     * circles), from above (horizontal: the clock's up is away from the body)
     * and from the side (sagittal: its left is away); its top, for a frontal
     * circle, is the native start */
    {
        static const char *const clocks[][4] = {
            {"hamcircleo hamclockl", "circle_ccw", "left"},
            {"hamcirclei hamclockdr", "circle_cw", "down_right"},
            {"hamcircleu hamclocku", "circle_horizontal_ccw", "away"},
            {"hamcircled hamclockul", "circle_horizontal_cw", "away_left"},
            {"hamcirclel hamclockl", "circle_forward", "away"},
            {"hamcircler hamclockdr", "circle_backward", "down_self"},
            {"hamcirclei hamclocku", "circle_cw", NULL},
            {"hamcircleu hamclockd", "circle_horizontal_ccw", NULL},
            /* an ellipse's long axis, seen as the clock is: its h the clock's left, v its up */
            {"hamcircleo hamellipseh hamclockl", "circle_ccw", "left", "left"},
            {"hamcircleu hamellipsev", "circle_horizontal_ccw", NULL, "away"},
            {"hamcirclel hamellipseur", "circle_forward", NULL, "up_self"},
            {"hamcirclei hamellipseul", "circle_cw", NULL, "up_left"},
        };
        char names[128];

        for (size_t i = 0; i < sizeof(clocks) / sizeof(clocks[0]); i++) {
            snprintf(names, sizeof(names), "hamflathand hamextfingero hampalmd hamchest %s", clocks[i][0]);
            d = read_names(names, notes);
            assert_string_equal(mv(d, "path"), clocks[i][1]);
            if (clocks[i][2])
                assert_string_equal(mv(d, "start"), clocks[i][2]);
            else
                assert_null(mv(d, "start"));
            if (clocks[i][3])
                assert_string_equal(mv(d, "ellipse"), clocks[i][3]);
            else
                assert_null(mv(d, "ellipse"));
            /* and written back as the same clock position (and ellipse) */
            assert_round_trip(d);
            json_decref(d);
        }
    }
    /* arcs and waves in any direction: the modifier names the bulge (u, d, l, r, the signer's
     * own), the movement the way it travels; the way of the path's own is no "travel" */
    {
        static const char *const ways[][3] = {
            {"hammoveo hamarcl", "semicircle_left", "away"},
            {"hammoveu hamarcr", "semicircle_right", NULL},
            {"hammoved hamarcl", "semicircle_left", "down"},
            {"hammoveur hamarcu", "semicircle_up", "up_right"},
            {"hammovedi hamarcd", "semicircle_down", "down_self"},
            {"hammoveil hamarcr", "semicircle_right", "self_left"},
            {"hammovel hamarcd", "semicircle_down", NULL},
            {"hammoveu hamwavy", "wave_shallow", "up"},
            {"hammovedo hamwavy", "wave_shallow", "down_away"},
        };
        char names[128];

        for (size_t i = 0; i < sizeof(ways) / sizeof(ways[0]); i++) {
            snprintf(names, sizeof(names), "hamflathand hamextfingero hampalmd hamchest %s", ways[i][0]);
            d = read_names(names, notes);
            assert_string_equal(mv(d, "path"), ways[i][1]);
            if (ways[i][2])
                assert_string_equal(mv(d, "travel"), ways[i][2]);
            else
                assert_null(mv(d, "travel"));
            assert_round_trip(d);
            json_decref(d);
        }
        assert_int_equal(json_array_size(notes), 0);
        /* along its own bulge an arc cannot go: approximated, travelling its own way */
        d = read_names("hamflathand hamextfingero hampalmd hamchest hammoveu hamarcu", notes);
        assert_string_equal(mv(d, "path"), "semicircle_up");
        assert_null(mv(d, "travel"));
        assert_int_equal(json_array_size(notes), 1);
        assert_string_equal(json_string_value(json_object_get(json_array_get(notes, 0), "symbol")), "hammoveu");
        json_array_clear(notes);
        json_decref(d);
    }
    /* repetitions continuing or reversed, and circles that grow or shrink */
    {
        static const struct {
            const char *names, *repetition, *amplitude;
            int repeat;
        } manners[] = {
            {"hammoveo hamrepeatcontinue", "continue", NULL, 2},
            {"hammoveo hamrepeatcontinueseveral", "continue", NULL, 3},
            {"hammover hamarcu hamrepeatreverse", "reverse", NULL, 2},
            {"hamcirclei hamrepeatreverse", "reverse", NULL, 2},
            {"hamcircleo hamincreasing", NULL, "increasing", 0},
            {"hamcircleu hamdecreasing hamrepeatfromstart", NULL, "decreasing", 2},
        };
        char names[128];

        for (size_t i = 0; i < sizeof(manners) / sizeof(manners[0]); i++) {
            snprintf(names, sizeof(names), "hamflathand hamextfingero hampalmd hamchest %s", manners[i].names);
            d = read_names(names, notes);
            if (manners[i].repetition)
                assert_string_equal(mv(d, "repetition"), manners[i].repetition);
            else
                assert_null(mv(d, "repetition"));
            if (manners[i].amplitude)
                assert_string_equal(mv(d, "amplitude"), manners[i].amplitude);
            else
                assert_null(mv(d, "amplitude"));
            assert_int_equal(json_integer_value(json_object_get(json_object_get(json_array_get(
                                 json_object_get(d, "phases"), 0), "movement"), "repeat")), manners[i].repeat);
            assert_round_trip(d);
            json_decref(d);
        }
        assert_int_equal(json_array_size(notes), 0);
    }
    /* the manners HamNoSys writes after a movement: tense, halting; a
     * zigzag; finger play (a hand movement in place of a path) */
    {
        static const struct {
            const char *names, *key, *value;
        } manners[] = {
            {"hammovel hamtense", "manner", "tense"},
            {"hammoveu hamhalt", "manner", "halt"},
            {"hamcircleo hamtense hamrepeatfromstart", "manner", "tense"},
            {"hammovel hamzigzag", "path", "zigzag"},
            {"hammoveo hamzigzag", "travel", "away"},
            {"hamfingerplay", "wrist", "finger_play"},
            {"hamfingerplay hamrepeatfromstart", "wrist", "finger_play"},
            /* three halting strokes, each from the last: stop and start */
            {"hammovel hamhalt hamrepeatcontinueseveral", "speed", "intermittent"},
        };
        char names[128];

        for (size_t i = 0; i < sizeof(manners) / sizeof(manners[0]); i++) {
            snprintf(names, sizeof(names), "hamflathand hamextfingero hampalmd hamchest %s", manners[i].names);
            d = read_names(names, notes);
            assert_string_equal(mv(d, manners[i].key), manners[i].value);
            assert_round_trip(d);
            json_decref(d);
        }
        assert_int_equal(json_array_size(notes), 0);
        d = read_names("hamflathand hamextfingero hampalmd hamchest hammovel hamhalt hamrepeatcontinueseveral", notes);
        assert_null(mv(d, "manner"));
        assert_null(mv(d, "repetition"));
        json_decref(d);
    }
    /* a change of handshape is a second key state */
    d = read_names("hamflathand hamextfingero hampalmd hamchest hammoved hamreplace hamfist", notes);
    assert_int_equal(json_array_size(json_object_get(d, "phases")), 2);
    assert_string_equal(dom(d, 1, "handshape"), "fist");
    json_decref(d);
    assert_int_equal(json_array_size(notes), 0);

    /* what has no counterpart is listed by position and symbol */
    d = read_names("hamflathand hamextfingerur hampalmd hamnose hammoveuo", notes);
    assert_int_equal(json_array_size(notes), 2);
    assert_int_equal(json_integer_value(json_object_get(json_array_get(notes, 0), "position")), 1);
    assert_string_equal(json_string_value(json_object_get(json_array_get(notes, 0), "symbol")), "hamextfingerur");
    assert_string_equal(json_string_value(json_object_get(json_array_get(notes, 1), "symbol")), "hamnose");
    assert_string_equal(dom(d, 0, "fingers"), "up");
    /* the reply says the diagonal (up and to the signer's right) became one of the six */
    assert_non_null(strstr(json_string_value(json_object_get(json_array_get(notes, 0), "became")),
                           "fingers up_right approximated to the nearest of the 6 axes: up"));
    /* a straight movement up and away (HamNoSys "uo"): the native diagonal */
    assert_string_equal(mv(d, "direction"), "up_away");
    json_decref(d);
    json_array_clear(notes);
    /* a diagonal palm glyph (fingers away, seen from the front: down and to the signer's left) */
    d = read_names("hamflathand hamextfingero hampalmdl hamchest", notes);
    assert_int_equal(json_array_size(notes), 1);
    assert_string_equal(json_string_value(json_object_get(json_array_get(notes, 0), "symbol")), "hampalmdl");
    assert_non_null(strstr(json_string_value(json_object_get(json_array_get(notes, 0), "became")),
                           "approximated to the nearest of the 6 axes: down"));
    assert_string_equal(dom(d, 0, "palm"), "down");
    assert_string_equal(dom(d, 0, "fingers"), "away");
    json_decref(d);
    json_decref(notes);
}

/* --- the corpus --- */

static void assert_synthesises(const json_t *d, const char *what)
{
    struct desc de;
    struct desc_error err;
    struct motion m;
    int bone = -1, axis = -1;

    if (desc_parse(d, &inv, &de, &err) < 0)
        fail_msg("%s: %s: %s", what, err.field, err.message);
    if (synth_sign(&de, &body, neutral, NULL, &m, &err) < 0)
        fail_msg("%s: synthesis: %s: %s", what, err.field, err.message);
    for (int f = 0; f < m.nframes; f++)
        if (rom_check(&avatar.skel, &m.frames[(size_t)f * 3 * (size_t)m.nbones], RANGE_SLACK, &bone,
                      &axis) < 0)
            fail_msg("%s: frame %d: %s axis %d out of range", what, f, avatar.skel.bones[bone].name, axis);
    motion_free(&m);
}

static void test_corpus(void **state)
{
    FILE *f = fopen("tests/hamnosys/corpus.tsv", "r");
    static char line[LINE_MAX];
    int good = 0, bad = 0, exact = 0;

    (void)state;
    assert_non_null(f);
    while (fgets(line, sizeof(line), f)) {
        char *names = line, *expect = strchr(line, '\t'), *what, name[64] = "";
        struct hns_error err;
        int pos = -1, rc;

        if (line[0] == '#' || !expect)
            continue;
        *expect++ = '\0';
        what = strchr(expect, '\t');
        assert_non_null(what);
        *what++ = '\0';
        what[strcspn(what, "\n")] = '\0';
        rc = parse_names(names, &err);
        if (!strcmp(expect, "ok")) {
            json_t *notes = json_array(), *d = NULL;

            if (rc < 0)
                fail_msg("%s: %s: refused at %d (%s): %s", what, names, err.pos, err.name, err.message);
            if (hnsmap_read(&ast, NULL, &inv, &d, notes, &err) < 0)
                fail_msg("%s: %s: not mapped: %s", what, names, err.message);
            assert_synthesises(d, what);
            exact += json_array_size(notes) == 0;
            good++;
            json_decref(d);
            json_decref(notes);
        } else {
            assert_true(sscanf(expect, "error %d %63s", &pos, name) >= 1);
            if (rc != -EINVAL)
                fail_msg("%s: %s: read, but should be refused", what, names);
            if (err.pos != pos || strcmp(err.name, name))
                fail_msg("%s: refused at %d (%s), expected %d (%s): %s", what, err.pos, err.name, pos,
                         name, err.message);
            bad++;
        }
    }
    fclose(f);
    assert_true(good >= 300);
    assert_true(bad >= 30);
    print_message("corpus: %d well-formed (%d = %.0f%% map without approximation), %d refused\n", good,
                  exact, 100.0 * exact / good, bad);
}

/* --- the seed lexicon in HamNoSys and back --- */

/* Distances, sizes and holds in the classes HamNoSys has (close, default,
 * far; small, default, large; held or not). */
static int dist_class(const struct desc_hand *h)
{
    int torso = h->level >= LEVEL_NECK_SHOULDERS;
    float d = h->distance;

    return d <= 0 || (d > (torso ? 0.15f : 0.06f) && d < 0.45f) ? 0 : d >= 0.45f ? 2 : 1;
}

static int size_class(float s)
{
    return s < 0.075f ? 0 : s > 0.15f ? 2 : 1;
}

static void assert_hand_same(const struct desc_hand *a, const struct desc_hand *b, const char *what)
{
    if (memcmp(&a->shape, &b->shape, sizeof(a->shape)))
        fail_msg("%s: handshape", what);
    if (a->palm != b->palm || a->fingers != b->fingers || a->level != b->level || a->side != b->side ||
        a->contact != b->contact)
        fail_msg("%s: palm %d/%d fingers %d/%d level %d/%d side %d/%d contact %d/%d", what, a->palm,
                 b->palm, a->fingers, b->fingers, a->level, b->level, a->side, b->side, a->contact,
                 b->contact);
    if (!a->contact && dist_class(a) != dist_class(b))
        fail_msg("%s: distance %g, read back %g", what, a->distance, b->distance);
}

/* The other hand as synthesis takes it: given, or the dominant's mirror. */
static struct desc_hand other_hand(const struct desc_phase *p)
{
    struct desc_hand h = p->hand[0];

    if (p->other_given)
        return p->hand[1];
    h.palm = h.palm == PALM_LEFT ? PALM_RIGHT : h.palm == PALM_RIGHT ? PALM_LEFT : h.palm;
    h.fingers = h.fingers == DIR_LEFT ? DIR_RIGHT : h.fingers == DIR_RIGHT ? DIR_LEFT : h.fingers;
    h.side = h.side == SIDE_LEFT ? SIDE_RIGHT : h.side == SIDE_RIGHT ? SIDE_LEFT : h.side;
    return h;
}

static void assert_same(const struct desc *a, const struct desc *b, const char *gloss)
{
    if (a->hands != b->hands || a->symmetry != b->symmetry || a->nphases != b->nphases)
        fail_msg("%s: hands %d/%d symmetry %d/%d phases %d/%d", gloss, a->hands, b->hands, a->symmetry,
                 b->symmetry, a->nphases, b->nphases);
    for (int i = 0; i < a->nphases; i++) {
        const struct desc_phase *p = &a->phase[i], *q = &b->phase[i];
        struct desc_hand po = other_hand(p), qo = other_hand(q);

        assert_hand_same(&p->hand[0], &q->hand[0], gloss);
        if (a->hands == 2)
            assert_hand_same(&po, &qo, gloss);
        if (p->relation != q->relation || p->finger_relation != q->finger_relation ||
            p->has_movement != q->has_movement || p->wrist != q->wrist || (p->hold > 0) != (q->hold > 0))
            fail_msg("%s: phase %d: relation %d/%d movement %d/%d wrist %d/%d", gloss, i, p->relation,
                     q->relation, p->has_movement, q->has_movement, p->wrist, q->wrist);
        if ((p->has_movement || p->wrist >= 0) &&
            (p->movement.direction != q->movement.direction || p->movement.path != q->movement.path ||
             p->movement.repeat != q->movement.repeat || p->movement.speed != q->movement.speed ||
             p->movement.manner != q->movement.manner ||
             size_class(p->movement.size) != size_class(q->movement.size)))
            fail_msg("%s: phase %d: movement", gloss, i);
    }
}

/* A note of the writer on a handshape field: a shape HamNoSys cannot spell. */
static int unspelled(const json_t *notes)
{
    const json_t *n;
    size_t i;

    json_array_foreach(notes, i, n)
        if (strstr(json_string_value(json_object_get(n, "became")), "no spelling"))
            return 1;
    return 0;
}

static void test_seed_round_trip(void **state)
{
    const json_t *s;
    size_t i;
    int n = 0, shapes_lost = 0;

    (void)state;
    json_array_foreach(json_object_get(lexicon, "signs"), i, s) {
        const json_t *d0 = json_object_get(s, "description");
        const char *gloss = json_string_value(json_object_get(s, "gloss"));
        json_t *wn = json_array(), *rn = json_array(), *d1;
        struct hnsmap_face face;
        struct hns_error err;
        struct desc a, b;
        struct desc_error de;
        char hns[HNSMAP_MAX];

        assert_int_equal(hnsmap_write(d0, &inv, hns, sizeof(hns), &face, wn), 0);
        if (hnsmap_read_string(hns, strlen(hns), &face, &inv, &d1, rn, &err) < 0)
            fail_msg("%s: its HamNoSys is refused at %d (%s): %s", gloss, err.pos, err.name, err.message);
        assert_int_equal(desc_parse(d0, &inv, &a, &de), 0);
        if (desc_parse(d1, &inv, &b, &de) < 0)
            fail_msg("%s: read back: %s: %s", gloss, de.field, de.message);
        if (unspelled(wn)) { /* said so: the rest must still hold */
            shapes_lost++;
            for (int p = 0; p < a.nphases; p++)
                b.phase[p].hand[0].shape = a.phase[p].hand[0].shape;
        }
        assert_same(&a, &b, gloss);
        /* the face travels beside the symbols (SiGML's non-manual tier) */
        if (json_object_get(json_array_get(json_object_get(d0, "phases"), 0), "face"))
            assert_true(a.phase[0].brows == b.phase[0].brows && a.phase[0].eyes == b.phase[0].eyes &&
                        a.phase[0].mouth == b.phase[0].mouth && a.phase[0].head == b.phase[0].head);
        n++;
        json_decref(wn);
        json_decref(rn);
        json_decref(d1);
    }
    assert_true(n >= 100); /* the seed lexicon */
    print_message("seed: %d signs round-tripped, %d with a handshape HamNoSys cannot spell\n", n, shapes_lost);
}

/* --- SiGML --- */

static void test_sigml(void **state)
{
    static const char doc[] =
        "<?xml version=\"1.0\"?>\n<sigml>\n"
        "<hns_sign gloss=\"ONE\"><hamnosys_nonmanual><hnm_eyebrows tag=\"RB\"/><hnm_head tag=\"SH\"/>"
        "<hnm_mouthpicture picture=\"a\"/></hamnosys_nonmanual>"
        "<hamnosys_manual><hamflathand/><hamextfingeru/><hampalml/><hamchest/><hamtouch/></hamnosys_manual>"
        "</hns_sign>\n<hns_sign gloss=\"TWO\"><hamnosys_manual><hamfist/><hamextfingero/><hampalmd/>"
        "<hamcircleo/></hamnosys_manual></hns_sign>\n</sigml>\n";
    struct sigml_doc sd;
    struct hns_error err;
    json_t *notes = json_array(), *d;
    char msg[256], *xml = NULL;
    struct hnsmap_face face = {.brows = "frown", .mouth = "smile", .head = "nod"};

    (void)state;
    assert_int_equal(sigml_parse(doc, strlen(doc), &sd, msg, sizeof(msg)), 0);
    assert_int_equal(sd.nsigns, 2);
    assert_string_equal(sd.signs[1].gloss, "TWO");
    assert_int_equal(sd.signs[1].nsyms, 4);
    assert_int_equal(sigml_sign_description(&sd.signs[0], &inv, &d, notes, &err), 0);
    assert_string_equal(dom(d, 0, "handshape"), "flat");
    assert_string_equal(json_string_value(json_object_get(json_object_get(json_array_get(
                            json_object_get(d, "phases"), 0), "face"), "brows")), "raised");
    assert_string_equal(json_string_value(json_object_get(json_array_get(json_object_get(d, "phases"), 0),
                                                          "head")), "shake");
    /* the mouth picture has no counterpart: said so */
    assert_int_equal(json_array_size(notes), 1);
    assert_string_equal(json_string_value(json_object_get(json_array_get(notes, 0), "symbol")),
                        "hnm_mouthpicture");
    json_decref(d);
    sigml_free(&sd);

    /* written and read again */
    assert_int_equal(sigml_append_sign(&xml, "A&B", "\xee\x80\x81\xee\x80\xa0\xee\x80\xbe", &face), 0);
    assert_int_equal(sigml_wrap(&xml), 0);
    assert_non_null(strstr(xml, "gloss=\"A&amp;B\""));
    assert_int_equal(sigml_parse(xml, strlen(xml), &sd, msg, sizeof(msg)), 0);
    assert_string_equal(sd.signs[0].gloss, "A&B");
    assert_int_equal(sd.signs[0].nsyms, 3);
    assert_string_equal(hns_symbol_name(sd.signs[0].syms[2]), "hampalml");
    assert_string_equal(sd.signs[0].face.brows, "frown");
    assert_string_equal(sd.signs[0].face.mouth, "smile");
    assert_string_equal(sd.signs[0].face.head, "nod");
    sigml_free(&sd);
    free(xml);

    assert_int_equal(sigml_parse("<sigml><hns_sign>\n<hamnosys_manual><hamfoo/>", 44, &sd, msg, sizeof(msg)),
                     -EINVAL);
    assert_non_null(strstr(msg, "line 2"));
    assert_non_null(strstr(msg, "hamfoo"));
    assert_int_equal(sigml_parse("<sigml><hns_sign></sigml>", 25, &sd, msg, sizeof(msg)), -EINVAL);
    assert_int_equal(sigml_parse("<html/>", 7, &sd, msg, sizeof(msg)), -EINVAL);
    json_decref(notes);
}

/* The canonical text of a document (its parse), or fails the test. */
static char *canonical(const char *xml)
{
    struct sigml_doc sd;
    char msg[256], *out = NULL;

    assert_int_equal(sigml_parse(xml, strlen(xml), &sd, msg, sizeof(msg)), 0);
    assert_int_equal(sigml_canonical(&sd, &out), 0);
    sigml_free(&sd);
    return out;
}

/* Documents that a SiGML reader cannot tell apart key one answer; any
 * difference in what they say (gloss, a symbol, the order of symbols or
 * signs, a non-manual tag) keys another. */
static void test_sigml_canonical(void **state)
{
#define SIGN_ONE                                                                                   \
    "<hns_sign gloss=\"ONE\" timing=\"t\"><hamnosys_nonmanual><hnm_eyebrows tag=\"RB\"/>"                \
    "<hnm_mouthpicture picture=\"a\"/></hamnosys_nonmanual><hamnosys_manual><hamflathand/>"            \
    "<hamextfingeru/><hampalml/><hamchest/></hamnosys_manual></hns_sign>"
#define SIGN_TWO                                                                                   \
    "<hns_sign gloss=\"TWO\"><hamnosys_manual><hamfist/><hamextfingero/><hampalmd/><hamcircleo/>"    \
    "</hamnosys_manual></hns_sign>"
    static const char base[] = "<sigml>" SIGN_ONE SIGN_TWO "</sigml>";
    static const char *const same[] = {
        /* the XML declaration, spacing and line breaks, comments, attribute order, a character
         * reference in the gloss, an element written open and closed, a processing instruction */
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- a lexicon -->\n<sigml>\n  <hns_sign "
        "timing=\"t\"   gloss=\"&#x4F;NE\">\n    <hamnosys_nonmanual>\n      <hnm_eyebrows tag='RB' />\n"
        "      <hnm_mouthpicture picture=\"a\"/>\n    </hamnosys_nonmanual>\n    <hamnosys_manual>\n"
        "      <hamflathand></hamflathand> <!-- flat -->\n      <hamextfingeru/>\n      <hampalml/>\n"
        "      <hamchest/>\n    </hamnosys_manual>\n  </hns_sign>\n  <?editor keep?>\n  <hns_sign "
        "gloss=\"TWO\">\n    <hamnosys_manual>\n      <hamfist/><hamextfingero/><hampalmd/><hamcircleo/>\n"
        "    </hamnosys_manual>\n  </hns_sign>\n</sigml>\n",
        /* the manual tier before the non-manual one: the same sign */
        "<sigml><hns_sign gloss=\"ONE\"><hamnosys_manual><hamflathand/><hamextfingeru/><hampalml/>"
        "<hamchest/></hamnosys_manual><hamnosys_nonmanual><hnm_eyebrows tag=\"RB\"/><hnm_mouthpicture/>"
        "</hamnosys_nonmanual></hns_sign><hns_sign gloss=\"TWO\"><hamnosys_manual><hamfist/>"
        "<hamextfingero/><hampalmd/><hamcircleo/></hamnosys_manual></hns_sign></sigml>",
    };
    static const char *const other[][2] = {
        {"gloss=\"TWO\"", "gloss=\"TW0\""},          /* another gloss */
        {"<hamcircleo/>", "<hamcirclei/>"},          /* another symbol */
        {"<hampalml/><hamchest/>", "<hamchest/><hampalml/>"}, /* symbols in another order */
        {"tag=\"RB\"", "tag=\"FU\""},                 /* another brow */
        {"<hnm_mouthpicture picture=\"a\"/>", ""},   /* a left-out tag less */
    };
    char *want, *got, alt[1024];

    (void)state;
    want = canonical(base);
    for (size_t i = 0; i < sizeof(same) / sizeof(same[0]); i++) {
        got = canonical(same[i]);
        assert_string_equal(got, want);
        free(got);
    }
    for (size_t i = 0; i < sizeof(other) / sizeof(other[0]); i++) {
        const char *at = strstr(base, other[i][0]);

        assert_non_null(at);
        snprintf(alt, sizeof(alt), "%.*s%s%s", (int)(at - base), base, other[i][1],
                 at + strlen(other[i][0]));
        got = canonical(alt);
        assert_string_not_equal(got, want);
        free(got);
    }
    got = canonical("<sigml>" SIGN_TWO SIGN_ONE "</sigml>"); /* the signs in another order */
    assert_string_not_equal(got, want);
    free(got);
#undef SIGN_ONE
#undef SIGN_TWO
    free(want);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_symbols_match_reference),
        cmocka_unit_test(test_tree),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_meaning_hand),
        cmocka_unit_test(test_meaning_movement),
        cmocka_unit_test(test_sigml),
        cmocka_unit_test(test_sigml_canonical),
        cmocka_unit_test(test_seed_round_trip),
        cmocka_unit_test(test_corpus),
    };

    return cmocka_run_group_tests(tests, setup, teardown);
}
