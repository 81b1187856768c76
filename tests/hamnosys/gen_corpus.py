#!/usr/bin/env python3
"""Writes corpus.tsv: HamNoSys 4 strings built from every symbol family and
every construction of the grammar, and malformed ones with the position (in
code points) and symbol an error must name. Columns: the symbols by name
(U+XXXX for a code point that is no symbol), "ok" or "error POS NAME", and
what the line covers. Run: python3 tests/hamnosys/gen_corpus.py"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))
rows = []


def ok(what, *syms):
    rows.append((" ".join(syms), "ok", what))


def bad(what, pos, name, *syms):
    rows.append((" ".join(syms), "error %d %s" % (pos, name), what))


SHAPES = ["hamfist", "hamflathand", "hamfinger2", "hamfinger23", "hamfinger23spread",
          "hamfinger2345", "hampinch12", "hampinchall", "hampinch12open", "hamcee12", "hamceeall",
          "hamceeopen"]
THUMBS = ["hamthumboutmod", "hamthumbacrossmod", "hamthumbopenmod"]
BENDS = ["hamfingerstraightmod", "hamfingerbendmod", "hamfingerhookmod", "hamdoublebent",
         "hamdoublehooked"]
DIGITS = ["hamthumb", "hamindexfinger", "hammiddlefinger", "hamringfinger", "hampinky"]
DIRS = ["u", "ur", "r", "dr", "d", "dl", "l", "ul", "ol", "o", "or", "il", "i", "ir", "ui", "di",
        "do", "uo"]
PALMS = ["u", "ur", "r", "dr", "d", "dl", "l", "ul"]
HEAD = ["hamhead", "hamheadtop", "hamforehead", "hameyebrows", "hameyes", "hamnose", "hamnostrils",
        "hamear", "hamearlobe", "hamcheek", "hamlips", "hamtongue", "hamteeth", "hamchin",
        "hamunderchin", "hamneck", "hamshouldertop", "hamshoulders", "hamchest", "hamstomach",
        "hambelowstomach", "hamneutralspace"]
ARM = ["hamupperarm", "hamelbow", "hamelbowinside", "hamlowerarm", "hamwristback", "hamwristpulse"]
HANDPARTS = ["hamthumbball", "hampalm", "hamhandback", "hamthumbside", "hampinkyside",
             "hamwristtopulse", "hamwristtoback", "hamwristtothumb", "hamwristtopinky"]
FINGERPARTS = ["hamfingertip", "hamfingernail", "hamfingerpad", "hamfingermidjoint",
               "hamfingerbase", "hamfingerside"]
CONTACTS = ["hamclose", "hamtouch", "haminterlock", "hamcross", "hamarmextended", "hambehind",
            "hambrushing"]
CIRCLES = ["o", "i", "d", "u", "l", "r", "ul", "dr", "ur", "dl", "ol", "ir", "or", "il", "ui",
           "do", "uo", "di"]
CLOCKS = ["hamclocku", "hamclockul", "hamclockl", "hamclockdl", "hamclockd", "hamclockdr",
          "hamclockr", "hamclockur", "hamclockfull"]
REPEATS = ["hamrepeatfromstart", "hamrepeatfromstartseveral", "hamrepeatcontinue",
           "hamrepeatcontinueseveral", "hamrepeatreverse"]
MANNERS = ["hamfast", "hamslow", "hamtense", "hamrest", "hamhalt"]
WRISTS = ["hamnodding", "hamswinging", "hamtwisting", "hamstircw", "hamstirccw"]

CFG = ["hamflathand", "hamextfingero", "hampalmd", "hamchest"]  # a plain start

# handshapes: base forms with each thumb modifier, bendings, fingers
for s in SHAPES:
    ok("handshape " + s, s, "hamextfingeru", "hampalmd", "hamshoulders")
    for t in THUMBS:
        ok("thumb modifier", s, t, "hamextfingeru", "hampalmd", "hamshoulders")
for s in ["hamflathand", "hamfinger2", "hamfinger23spread", "hamfinger2345", "hamceeall", "hampinchall"]:
    for b in BENDS:
        ok("bending of the selected fingers", s, b, "hamextfingero", "hampalml", "hamchest")
for d in DIGITS[1:]:
    ok("finger selection", "hamfinger2", d, "hamextfingeru", "hampalmd", "hamchest")
    for b in BENDS[:3]:
        ok("one finger's bending", "hamflathand", d, b, "hamextfingeru", "hampalmd", "hamchest")
    ok("thumb tip on a finger", "hamfinger2345", "hamthumb", "hamfingertip", d, "hamextfingeru",
       "hampalmd", "hamchest")
ok("selection and a finger's bending", "hamfinger23", "hamindexfinger", "hampinky",
   "hammiddlefinger", "hamfingerhookmod", "hamextfingeru", "hampalmd", "hamchest")
ok("crossed fingers", "hamfinger23", "hamindexfinger", "hamcross", "hammiddlefinger",
   "hamextfingeru", "hampalmd", "hamchest")
ok("between handshapes", "hamflathand", "hambetween", "hamfinger2345", "hamextfingeru",
   "hampalmd", "hamchest")
ok("between handshapes with modifiers", "hampinch12", "hamthumbopenmod", "hambetween",
   "hamcee12", "hamextfingeru", "hampalml", "hamchest")

# orientation: every extended finger direction with every palm orientation
for d in DIRS:
    for p in PALMS:
        ok("orientation", "hamflathand", "hamextfinger" + d, "hampalm" + p, "hamchest")
ok("secondary finger direction", "hamfinger2", "hamextfingerui", "hamextfingerol", "hampalml",
   "hamchest")
ok("finger direction between two", "hamfinger2", "hamextfingeru", "hambetween", "hamextfingerur",
   "hampalml", "hamchest")
ok("palm between two", "hamflathand", "hamextfingero", "hampalmd", "hambetween", "hampalmdl",
   "hamchest")
ok("relative orientation", "hamflathand", "hamorirelative", "hamextfingero", "hampalmd",
   "hamchest")
ok("relative orientation after", "hamflathand", "hamextfingero", "hamorirelative", "hampalmd",
   "hamchest")

# locations
for site in HEAD + ARM + HANDPARTS:
    ok("location " + site, "hamfinger2", "hamextfingeru", "hampalml", site)
for fp in FINGERPARTS:
    ok("finger part as location", "hamfinger2", "hamextfingeru", "hampalml", "hamindexfinger", fp)
for lr in ["hamlrat", "hamlrbeside"]:
    ok("side before the site", "hamflathand", "hamextfingeru", "hampalml", lr, "hamshoulders")
    ok("side after the site", "hamflathand", "hamextfingeru", "hampalml", "hamshoulders", lr)
ok("non-ipsilateral side", "hamflathand", "hamextfingeru", "hampalml", "hamnonipsi", "hamchest")
for c in CONTACTS:
    ok("contact " + c, "hamflathand", "hamextfingeru", "hampalml", "hamchin", c)
ok("location between two", "hamfinger2", "hamextfingeru", "hampalml", "hamnose", "hambetween",
   "hamlips", "hamtouch")
ok("hand part touching a site", "hamfinger2", "hamextfingeru", "hampalml", "hamindexfinger",
   "hamfingertip", "hamtouch", "hamchin")
ok("coreference", "hamfinger2", "hamextfingero", "hampalml", "hamneutralspace", "hamcoreftag")
ok("on the non-dominant hand", "hamfinger2", "hamextfingero", "hampalml", "hamnondominant",
   "hampalm", "hamtouch")
ok("no location", "hamflathand", "hamextfingero", "hampalmd", "hammoved")

# movements
for d in DIRS:
    ok("straight movement", *CFG, "hammove" + d)
for d in CIRCLES:
    ok("circle", *CFG, "hamcircle" + d)
for c in CLOCKS:
    ok("circle from a clock position", *CFG, "hamcircleo", c)
ok("circle from one clock position to another", *CFG, "hamcirclei", "hamclocku", "hamclockd")
for e in ["hamellipseh", "hamellipseur", "hamellipsev", "hamellipseul"]:
    ok("ellipse", *CFG, "hamcircleo", e)
    for c in ["u", "l"]:
        ok("ellipse in another plane", *CFG, "hamcircle" + c, e)
ok("ellipse from a clock position", *CFG, "hamcirclei", "hamellipseh", "hamclockl")
for e in ["hamincreasing", "hamdecreasing"]:
    ok("spiral", *CFG, "hamcircleo", e)
for a in ["hamarcl", "hamarcu", "hamarcr", "hamarcd"]:
    for d in ["l", "r", "u", "o"]:
        ok("arc", *CFG, "hammove" + d, a)
for w in ["hamwavy", "hamzigzag"]:
    for d in ["l", "r", "o"]:
        ok("wave", *CFG, "hammove" + d, w)
# arcs and waves in any direction: the diagonals, up and down
for a in ["hamarcl", "hamarcu", "hamarcr", "hamarcd"]:
    for d in ["ur", "dl", "ol", "ir", "uo", "di", "d"]:
        ok("arc in any direction", *CFG, "hammove" + d, a)
for d in ["u", "d", "ul", "do", "i"]:
    ok("wave in any direction", *CFG, "hammove" + d, "hamwavy")
for size in ["hamsmallmod", "hamlargemod"]:
    ok("size of a straight movement", *CFG, "hammoveu", size)
    ok("size of a circle", *CFG, "hamcircleo", size)
for m in MANNERS:
    ok("manner", *CFG, "hammoved", m)
for r in REPEATS:
    ok("repetition", *CFG, "hammoveo", r)
for r in ["hamrepeatcontinue", "hamrepeatreverse", "hamrepeatcontinueseveral"]:
    ok("repetition of a circle", *CFG, "hamcirclei", r)
    ok("repetition of an arc", *CFG, "hammover", "hamarcu", r)
for e in ["hamincreasing", "hamdecreasing"]:
    ok("spiral in another plane", *CFG, "hamcircleu", e, "hamrepeatfromstart")
ok("repetition of a circle, small and fast", *CFG, "hamcircleo", "hamsmallmod", "hamfast",
   "hamrepeatfromstartseveral")
for w in WRISTS:
    ok("wrist movement", *CFG, w)
ok("finger play", *CFG, "hamfingerplay")
ok("finger play of some fingers", *CFG, "hamfingerplay", "hamindexfinger", "hammiddlefinger")
ok("no movement", *CFG, "hamnomotion")
ok("crossing movement", *CFG, "hammovecross")
ok("X movement", *CFG, "hammoveX")
ok("movement to a location", *CFG, "hammoveu", "hamchin", "hamtouch")
ok("movement to a location, no direction", *CFG, "hamforehead")
ok("movement into contact", *CFG, "hamtouch")
ok("brushing contact in a movement", *CFG, "hammovel", "hambrushing")
ok("movement between two directions", *CFG, "hammoveu", "hambetween", "hammoveur")
ok("change of handshape", *CFG, "hamreplace", "hamfist")
ok("change of handshape and orientation", *CFG, "hamreplace", "hamfinger2", "hamextfingeru",
   "hampalml")
ok("change of palm", *CFG, "hamreplace", "hampalmu")
ok("movement with a change of handshape", *CFG, "hamparbegin", "hammoved", "hamreplace",
   "hampinchall", "hamparend")
ok("sequence", *CFG, "hamseqbegin", "hammoveu", "hammover", "hamseqend")
ok("sequence repeated", *CFG, "hamseqbegin", "hammoveo", "hammovei", "hamseqend",
   "hamrepeatfromstart")
ok("simultaneous movements", *CFG, "hamparbegin", "hammoveo", "hamtwisting", "hamparend")
ok("fusion", *CFG, "hamfusionbegin", "hammoveu", "hamcircleo", "hamfusionend")
ok("alternatives", *CFG, "hamaltbegin", "hammoveu", "hammetaalt", "hammoved", "hamaltend")
ok("nested groups", *CFG, "hamseqbegin", "hamparbegin", "hammoveo", "hamnodding", "hamparend",
   "hammovei", "hamseqend")
ok("three movements", *CFG, "hammoveu", "hammover", "hammoved")
ok("the zhest paths: semicircle away", *CFG, "hamseqbegin", "hammoveol", "hammoveil", "hamseqend")
ok("the zhest paths: rhombus", *CFG, "hamseqbegin", "hammovedl", "hammovedr", "hammoveur",
   "hammoveul", "hamseqend")
ok("the zhest paths: stepped", *CFG, "hamseqbegin", "hammovel", "hammoved", "hamseqend",
   "hamrepeatcontinueseveral")

# two hands
for sym in ["hamsymmpar", "hamsymmlr"]:
    ok("symmetry", sym, *CFG, "hammoveu")
    ok("symmetry, alternating", sym, "hamalternatingmotion", *CFG, "hammoveu")
    ok("symmetry variant", sym, "hamfingerstraightmod", *CFG, "hammoveo")
    ok("symmetry variant, large", sym, "hamlargemod", *CFG, "hamcircleo")
ok("two handshapes", "hamparbegin", "hamflathand", "hamplus", "hamfist", "hamparend",
   "hamextfingero", "hampalmd", "hamchest")
ok("two orientations", "hamflathand", "hamparbegin", "hamextfingero", "hampalmd", "hamplus",
   "hamextfingero", "hampalmu", "hamparend", "hamchest")
ok("two hands' configurations", "hamparbegin", "hamfinger2", "hamextfingeru", "hampalml",
   "hamplus", "hamflathand", "hamextfingero", "hampalmu", "hamparend", "hamchest")
ok("two locations", "hamsymmlr", "hamflathand", "hamextfingero", "hampalmd", "hamparbegin",
   "hamlrat", "hamchest", "hamplus", "hamchest", "hamlrat", "hamparend")
for part, contact in [("hampalm", "hamtouch"), ("hamhandback", "hamtouch"), ("hamfingerpad", "hamtouch"),
                      ("hamthumbside", "hamtouch"), ("hampalm", "hamclose")]:
    ok("hand constellation", "hamsymmlr", "hamflathand", "hamextfingero", "hampalml", "hamparbegin",
       part, contact, part, "hamparend", "hamchest")
ok("hand constellation of two parts", "hamflathand", "hamextfingero", "hampalmd", "hamparbegin",
   "hamindexfinger", "hamfingertip", "hamtouch", "hampalm", "hamparend")
for a, b in [("l", "r"), ("r", "l"), ("u", "d"), ("d", "u")]:
    ok("two hands moving", "hamsymmlr", *CFG, "hamparbegin", "hammove" + a, "hamplus",
       "hammove" + b, "hamparend")
ok("two hands moving, alternating", "hamsymmlr", *CFG, "hamparbegin", "hammoveu", "hamplus",
   "hammoved", "hamparend", "hamalternatingmotion")
ok("one hand moving of two", "hamparbegin", "hamflathand", "hamplus", "hamfist", "hamparend",
   "hamextfingero", "hampalmd", "hamchest", "hamparbegin", "hammoveu", "hamplus", "hamnomotion",
   "hamparend")
ok("the non-dominant hand alone", "hamnondominant", *CFG, "hammoveu")

# meta symbols
ok("version mark", "hamversion40", *CFG, "hammoveu")
ok("mime", "hammime", *CFG)
ok("etc", *CFG, "hammoveu", "hamrepeatfromstart", "hametc")
for p in ["hamexclaim", "hamquery", "hamfullstop", "hamcomma"]:
    ok("punctuation " + p, *CFG, "hammoveu", p)
ok("spaces between symbols", "hamflathand", "hamspace", "hamextfingero", "hampalmd", "hamspace",
   "hamchest")
ok("belowstomach's second code point", "hamflathand", "hamextfingero", "hampalmd", "U+00EE")

# malformed: out of order
bad("palm before the finger direction", 1, "hampalmu", "hamflathand", "hampalmu", "hamextfingeru")
bad("no handshape", 0, "hamextfingeru", "hamextfingeru", "hampalmd", "hamchest")
bad("handshape after the orientation", 3, "hamfist", "hamflathand", "hamextfingeru", "hampalmd",
    "hamfist")
bad("location before the orientation", 1, "hamchest", "hamflathand", "hamchest", "hamextfingeru",
    "hampalmd")
bad("no palm", 2, "hamchest", "hamflathand", "hamextfingeru", "hamchest")
bad("symmetry after the handshape", 4, "hamsymmlr", *CFG, "hamsymmlr")
bad("clock position after a straight movement", 5, "hamclocku", *CFG, "hammoveu", "hamclocku")
bad("arc after a circle", 5, "hamarcu", *CFG, "hamcircleo", "hamarcu")
bad("ellipse after a straight movement", 5, "hamellipseh", *CFG, "hammoveo", "hamellipseh")
bad("ellipse without a movement", 4, "hamellipsev", *CFG, "hamellipsev")
bad("increasing after a straight movement", 5, "hamincreasing", *CFG, "hammoveu", "hamincreasing")
bad("wave after a circle", 5, "hamwavy", *CFG, "hamcircleo", "hamwavy")
bad("arc without a movement", 4, "hamarcl", *CFG, "hamarcl")
bad("arc before its movement", 4, "hamarcr", *CFG, "hamarcr", "hammoveu")
bad("orientation among the movements", 5, "hamextfingeru", *CFG, "hammoveu", "hamextfingeru")
bad("handshape among the movements", 5, "hamfist", *CFG, "hammoveu", "hamfist")
bad("a second handshape", 1, "hamfist", "hamflathand", "hamfist", "hamextfingeru", "hampalmd")
bad("thumb modifier without a handshape", 0, "hamthumboutmod", "hamthumboutmod", "hamflathand",
    "hamextfingeru", "hampalmd")
bad("replace with nothing to change to", 5, "hammoveu", *CFG, "hamreplace", "hammoveu")
bad("between without a second handshape", 2, "hamextfingeru", "hamflathand", "hambetween",
    "hamextfingeru", "hampalmd")
bad("between without a second palm", 4, "hamchest", "hamflathand", "hamextfingeru", "hampalmd",
    "hambetween", "hamchest")
bad("punctuation before the end", 5, "hammoveu", *CFG, "hamexclaim", "hammoveu")
bad("etc inside the sign", 5, "hammoveo", *CFG, "hametc", "hammoveo")
bad("empty string", 0, "", )
bad("only spaces", 2, "", "hamspace", "hamspace")
# malformed: unbalanced groups
bad("sequence not closed", 4, "hamseqbegin", *CFG, "hamseqbegin", "hammoveu", "hammoved")
bad("parallel group not closed", 4, "hamparbegin", *CFG, "hamparbegin", "hammoveu")
bad("fusion not closed", 4, "hamfusionbegin", *CFG, "hamfusionbegin", "hammoveu")
bad("alternatives not closed", 4, "hamaltbegin", *CFG, "hamaltbegin", "hammoveu", "hammetaalt",
    "hammoved")
bad("closing without opening", 5, "hamseqend", *CFG, "hammoveu", "hamseqend")
bad("hamparend without hamparbegin", 5, "hamparend", *CFG, "hammoveu", "hamparend")
bad("hamfusionend without its begin", 4, "hamfusionend", *CFG, "hamfusionend")
bad("hamaltend without its begin", 4, "hamaltend", *CFG, "hamaltend")
bad("the wrong closing bracket", 6, "hamparend", *CFG, "hamseqbegin", "hammoveu", "hamparend")
bad("hamplus outside a bracket", 5, "hamplus", *CFG, "hammoveu", "hamplus", "hammoved")
bad("hammetaalt outside alternatives", 5, "hammetaalt", *CFG, "hammoveu", "hammetaalt",
    "hammoved")
bad("empty sequence", 5, "hamseqend", *CFG, "hamseqbegin", "hamseqend")
bad("two handshapes without hamplus", 2, "hamfist", "hamparbegin", "hamflathand", "hamfist",
    "hamparend", "hamextfingero", "hampalmd")
bad("two handshapes not closed", 0, "hamparbegin", "hamparbegin", "hamflathand", "hamplus",
    "hamfist", "hamextfingero", "hampalmd")
bad("a second hamplus", 8, "hamplus", *CFG, "hamparbegin", "hammoveu", "hamplus", "hammoved",
    "hamplus", "hammovel", "hamparend")
bad("nested too deep", 4 + 16, "hamseqbegin", *CFG, *(["hamseqbegin"] * 17), "hammoveu",
    *(["hamseqend"] * 17))
# malformed: code points that are no HamNoSys 4 symbol
for cp, at in [("U+E0FF", 4), ("U+E015", 1), ("U+E0AB", 5), ("U+0041", 0), ("U+E057", 3),
               ("U+E0F2", 2), ("U+0410", 4)]:
    syms = list(CFG) + ["hammoveu"]
    syms.insert(at, cp)
    bad("unknown code point " + cp, at, cp, *syms)

with open(os.path.join(HERE, "corpus.tsv"), "w", encoding="utf-8") as f:
    f.write("# symbols (by name)\texpect\twhat; written by gen_corpus.py\n")
    for r in rows:
        f.write("\t".join(r) + "\n")
print(len(rows), "lines,", sum(1 for r in rows if r[1] == "ok"), "well-formed")
