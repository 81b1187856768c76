#include "notation/sigml.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <expat.h>

#include "notation/phon.h"

/* SiGML's non-manual tags with a native counterpart. zhest's mouth
 * segments have no SiGML tag: they travel as hnm_extra "zhest_mouth_<id>". */
static const struct tag {
    const char *element, *tag;
    int set, member;
} tags[] = {
    {"hnm_eyebrows", "RB", PHON_BROWS, BROWS_RAISED},
    {"hnm_eyebrows", "FU", PHON_BROWS, BROWS_FROWN},
    {"hnm_eyelids", "WB", PHON_EYES, EYES_WIDE},
    {"hnm_eyelids", "SB", PHON_EYES, EYES_SQUINT},
    {"hnm_eyelids", "CB", PHON_EYES, EYES_CLOSED},
    {"hnm_head", "NO", PHON_HEAD, HEAD_NOD},
    {"hnm_head", "SH", PHON_HEAD, HEAD_SHAKE},
    {"hnm_head", "TL", PHON_HEAD, HEAD_TILT_LEFT},
    {"hnm_head", "TR", PHON_HEAD, HEAD_TILT_RIGHT},
};
#define NTAGS ((int)(sizeof(tags) / sizeof(tags[0])))
#define MOUTH_PREFIX "zhest_mouth_"

enum { IN_NONE, IN_MANUAL, IN_NONMANUAL };

struct reader {
    XML_Parser xp;
    struct sigml_doc *doc;
    struct sigml_sign *sign; /* the hns_sign being read, or NULL */
    int depth, in, failed;
    char *err;
    size_t errlen;
};

static void rfail(struct reader *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void rfail(struct reader *r, const char *fmt, ...)
{
    va_list ap;
    int n;

    if (r->failed)
        return;
    r->failed = 1;
    /* the sign by number and gloss, for documents of many signs */
    if (r->sign)
        n = snprintf(r->err, r->errlen, "line %lu, sign %d%s%s%s: ",
                     (unsigned long)XML_GetCurrentLineNumber(r->xp), r->doc->nsigns,
                     r->sign->gloss[0] ? " (" : "", r->sign->gloss, r->sign->gloss[0] ? ")" : "");
    else
        n = snprintf(r->err, r->errlen, "line %lu: ", (unsigned long)XML_GetCurrentLineNumber(r->xp));
    va_start(ap, fmt);
    if (n > 0 && (size_t)n < r->errlen)
        vsnprintf(r->err + n, r->errlen - (size_t)n, fmt, ap);
    va_end(ap);
    XML_StopParser(r->xp, XML_FALSE);
}

static const char *attr(const XML_Char **a, const char *name)
{
    for (; a && a[0]; a += 2)
        if (!strcmp(a[0], name))
            return a[1];
    return NULL;
}

static void nonmanual(struct reader *r, const char *el, const char *tag)
{
    struct hnsmap_face *f = &r->sign->face;

    if (tag && !strcmp(el, "hnm_extra") && !strncmp(tag, MOUTH_PREFIX, strlen(MOUTH_PREFIX)) &&
        phon_find(PHON_MOUTH, tag + strlen(MOUTH_PREFIX)) >= 0) {
        f->mouth = phon_id(PHON_MOUTH, phon_find(PHON_MOUTH, tag + strlen(MOUTH_PREFIX)));
        return;
    }
    for (int i = 0; tag && i < NTAGS; i++)
        if (!strcmp(tags[i].element, el) && !strcmp(tags[i].tag, tag)) {
            const char *id = phon_id(tags[i].set, tags[i].member);

            if (tags[i].set == PHON_BROWS)
                f->brows = id;
            else if (tags[i].set == PHON_EYES)
                f->eyes = id;
            else
                f->head = id;
            return;
        }
    json_array_append_new(r->sign->notes,
                          json_pack("{s:i, s:s++, s:s}", "position", -1, "symbol", el, tag ? " " : "",
                                    tag ? tag : "", "became", "left out: no counterpart"));
}

static void XMLCALL on_start(void *ud, const XML_Char *el, const XML_Char **a)
{
    struct reader *r = ud;
    struct sigml_doc *d = r->doc;

    if (r->failed)
        return;
    r->depth++;
    if (r->depth == 1) {
        if (strcmp(el, "sigml"))
            rfail(r, "the document's element is <%s>, not <sigml>", el);
    } else if (r->depth == 2) {
        const char *gloss = attr(a, "gloss");

        if (strcmp(el, "hns_sign")) {
            rfail(r, "sign %d: <%s> in <sigml>: only <hns_sign> signs are read%s", d->nsigns + 1, el,
                  strcmp(el, "hamgestural_sign") ? "" : " (gestural SiGML is not; write the sign's HamNoSys)");
            return;
        }
        if (d->nsigns == SIGML_MAX_SIGNS) {
            rfail(r, "more than %d signs", SIGML_MAX_SIGNS);
            return;
        }
        r->sign = &d->signs[d->nsigns++];
        memset(r->sign, 0, sizeof(*r->sign));
        r->sign->notes = json_array();
        snprintf(r->sign->gloss, sizeof(r->sign->gloss), "%s", gloss ? gloss : "");
    } else if (r->depth == 3) {
        r->in = !strcmp(el, "hamnosys_manual") ? IN_MANUAL : !strcmp(el, "hamnosys_nonmanual") ? IN_NONMANUAL
                                                                                               : IN_NONE;
        if (r->in == IN_NONE)
            rfail(r, "<%s> in <hns_sign>: expected <hamnosys_manual> or <hamnosys_nonmanual>", el);
    } else if (r->depth == 4 && r->in == IN_MANUAL) {
        int sym = hns_symbol_find(el);

        if (sym < 0) {
            rfail(r, "<%s> (symbol %d of the sign) is not a HamNoSys 4 symbol", el, r->sign->nsyms);
            return;
        }
        if (r->sign->nsyms == HNS_MAX_SYMBOLS) {
            rfail(r, "a sign of more than %d symbols", HNS_MAX_SYMBOLS);
            return;
        }
        r->sign->syms[r->sign->nsyms++] = sym;
    } else if (r->depth == 4) {
        nonmanual(r, el, attr(a, "tag"));
    } else {
        rfail(r, "<%s> nested too deep", el);
    }
}

static void XMLCALL on_end(void *ud, const XML_Char *el)
{
    struct reader *r = ud;

    (void)el;
    if (r->depth == 3)
        r->in = IN_NONE;
    else if (r->depth == 2)
        r->sign = NULL;
    r->depth--;
}

int sigml_parse(const char *xml, size_t len, struct sigml_doc *doc, char *err, size_t errlen)
{
    struct reader r = {.doc = doc, .err = err, .errlen = errlen};
    int rc = 0;

    memset(doc, 0, sizeof(*doc));
    if (errlen)
        err[0] = '\0';
    doc->signs = malloc(sizeof(*doc->signs) * SIGML_MAX_SIGNS);
    r.xp = XML_ParserCreate("UTF-8");
    if (!doc->signs || !r.xp) {
        rc = -ENOMEM;
        goto out;
    }
    XML_SetUserData(r.xp, &r);
    XML_SetElementHandler(r.xp, on_start, on_end);
    if (XML_Parse(r.xp, xml, (int)len, XML_TRUE) == XML_STATUS_ERROR && !r.failed)
        snprintf(err, errlen, "line %lu: %s", (unsigned long)XML_GetCurrentLineNumber(r.xp),
                 XML_ErrorString(XML_GetErrorCode(r.xp)));
    if (r.failed || err[0])
        rc = -EINVAL;
    else if (doc->nsigns == 0) {
        snprintf(err, errlen, "no <hns_sign> in the document");
        rc = -EINVAL;
    }
out:
    if (r.xp)
        XML_ParserFree(r.xp);
    if (rc < 0)
        sigml_free(doc);
    return rc;
}

void sigml_free(struct sigml_doc *doc)
{
    for (int i = 0; doc->signs && i < doc->nsigns; i++)
        json_decref(doc->signs[i].notes);
    free(doc->signs);
    memset(doc, 0, sizeof(*doc));
}

int sigml_canonical(const struct sigml_doc *doc, char **out)
{
    json_t *all = json_array();
    int rc = all ? 0 : -ENOMEM;

    *out = NULL;
    for (int i = 0; rc == 0 && i < doc->nsigns; i++) {
        const struct sigml_sign *s = &doc->signs[i];
        json_t *syms = json_array();

        for (int k = 0; syms && k < s->nsyms; k++)
            if (json_array_append_new(syms, json_integer(s->syms[k])) < 0)
                rc = -ENOMEM;
        /* "o" takes syms (even on failure); "O" keeps notes the sign's */
        if (json_array_append_new(all, json_pack("[s,o,s?,s?,s?,s?,O]", s->gloss, syms, s->face.brows,
                                                 s->face.eyes, s->face.mouth, s->face.head, s->notes)) < 0)
            rc = -ENOMEM;
    }
    if (rc == 0 && !(*out = json_dumps(all, JSON_COMPACT)))
        rc = -ENOMEM;
    json_decref(all);
    return rc;
}

int sigml_sign_description(const struct sigml_sign *s, const struct inventory *inv, json_t **desc,
                           json_t *notes, struct hns_error *err)
{
    struct hns_ast *ast = malloc(sizeof(*ast));
    int rc = ast ? hns_parse_symbols(s->syms, s->nsyms, ast, err) : -ENOMEM;

    *desc = NULL;
    if (rc == 0)
        rc = hnsmap_read(ast, &s->face, inv, desc, notes, err);
    if (rc == 0)
        json_array_extend(notes, s->notes);
    free(ast);
    return rc;
}

/* Appends printf output to *out. */
static int cat(char **out, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static int cat(char **out, const char *fmt, ...)
{
    size_t have = *out ? strlen(*out) : 0;
    va_list ap;
    int n;
    char *p;

    va_start(ap, fmt);
    n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0 || !(p = realloc(*out, have + (size_t)n + 1)))
        return -ENOMEM;
    va_start(ap, fmt);
    vsnprintf(p + have, (size_t)n + 1, fmt, ap);
    va_end(ap);
    *out = p;
    return 0;
}

/* s with &, <, > and " escaped, into buf. */
static const char *escape(const char *s, char *buf, size_t len)
{
    size_t o = 0;

    for (; *s && o + 7 < len; s++) {
        const char *e = *s == '&' ? "&amp;" : *s == '<' ? "&lt;" : *s == '>' ? "&gt;" : *s == '"' ? "&quot;" : NULL;

        if (e) {
            memcpy(buf + o, e, strlen(e));
            o += strlen(e);
        } else {
            buf[o++] = *s;
        }
    }
    buf[o] = '\0';
    return buf;
}

static int tag_of(int set, const char *id, const char **el, const char **tag)
{
    for (int i = 0; id && i < NTAGS; i++)
        if (tags[i].set == set && !strcmp(phon_id(set, tags[i].member), id)) {
            *el = tags[i].element;
            *tag = tags[i].tag;
            return 0;
        }
    return -ENOENT;
}

int sigml_append_sign(char **out, const char *gloss, const char *hns, const struct hnsmap_face *face)
{
    static const int sets[] = {PHON_BROWS, PHON_EYES, PHON_HEAD};
    int syms[HNS_MAX_SYMBOLS], n;
    struct hns_error err;
    char g[4 * SIGML_GLOSS_MAX];
    int rc = hns_tokenize(hns, strlen(hns), syms, &n, &err);

    if (rc == 0)
        rc = cat(out, "  <hns_sign gloss=\"%s\">\n", escape(gloss, g, sizeof(g)));
    if (rc == 0 && face && (face->brows || face->eyes || face->mouth || face->head)) {
        const char *ids[] = {face->brows, face->eyes, face->head}, *el, *tag;

        rc = cat(out, "    <hamnosys_nonmanual>\n");
        for (int i = 0; rc == 0 && i < 3; i++)
            if (tag_of(sets[i], ids[i], &el, &tag) == 0)
                rc = cat(out, "      <%s tag=\"%s\"/>\n", el, tag);
        if (rc == 0 && face->mouth)
            rc = cat(out, "      <hnm_extra tag=\"" MOUTH_PREFIX "%s\"/>\n", face->mouth);
        if (rc == 0)
            rc = cat(out, "    </hamnosys_nonmanual>\n");
    }
    if (rc == 0)
        rc = cat(out, "    <hamnosys_manual>\n");
    for (int i = 0; rc == 0 && i < n; i++)
        rc = cat(out, "      <%s/>\n", hns_symbol_name(syms[i]));
    if (rc == 0)
        rc = cat(out, "    </hamnosys_manual>\n  </hns_sign>\n");
    return rc;
}

int sigml_wrap(char **out)
{
    char *body = *out, *w = NULL;
    int rc = cat(&w, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<sigml>\n%s</sigml>\n", body ? body : "");

    if (rc == 0) {
        free(body);
        *out = w;
    }
    return rc;
}
