#include "formats/bvh.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define BVH_MAX_FRAMES 100000
#define TOKEN_MAX 128

static const char *const channel_names[] = {"Xposition", "Yposition", "Zposition",
                                            "Xrotation", "Yrotation", "Zrotation"};

/* --- writing --- */

static void write_indent(FILE *f, int depth)
{
    for (int i = 0; i < depth; i++)
        fputc('\t', f);
}

/* "OFFSET x y z" in metres; -0 (a mirrored zero) prints as 0. */
static void write_offset(FILE *f, const float *v)
{
    fprintf(f, "OFFSET %.6f %.6f %.6f\n", v[0] + 0.0, v[1] + 0.0, v[2] + 0.0);
}

static int has_children(const struct skel *s, int i)
{
    for (int j = i + 1; j < s->n; j++)
        if (s->bones[j].parent == i)
            return 1;
    return 0;
}

/* Bone i and its subtree; appends the bones to `order` as written, which
 * is the order of the values in every frame. */
static void write_joint(FILE *f, const struct skel *s, int i, int depth, int *order, int *n)
{
    const struct skel_bone *b = &s->bones[i];
    const char *axes = skel_order_name(b->order);

    order[(*n)++] = i;
    write_indent(f, depth);
    fprintf(f, "%s %s\n", b->parent < 0 ? "ROOT" : "JOINT", b->name);
    write_indent(f, depth);
    fputs("{\n", f);
    write_indent(f, depth + 1);
    write_offset(f, b->parent < 0 ? (const float[3]){0, 0, 0} : b->offset);
    write_indent(f, depth + 1);
    fprintf(f, "CHANNELS %d%s", b->parent < 0 ? 6 : 3,
            b->parent < 0 ? " Xposition Yposition Zposition" : "");
    for (int k = 0; k < 3; k++)
        fprintf(f, " %crotation", axes[k]);
    fputc('\n', f);
    for (int j = i + 1; j < s->n; j++)
        if (s->bones[j].parent == i)
            write_joint(f, s, j, depth + 1, order, n);
    if (!has_children(s, i)) {
        write_indent(f, depth + 1);
        fputs("End Site\n", f);
        write_indent(f, depth + 1);
        fputs("{\n", f);
        write_indent(f, depth + 2);
        write_offset(f, b->tail);
        write_indent(f, depth + 1);
        fputs("}\n", f);
    }
    write_indent(f, depth);
    fputs("}\n", f);
}

static void write_frame(FILE *f, const struct skel *s, const float *angles, const int *order)
{
    const float *root = s->bones[0].offset;

    fprintf(f, "%.6f %.6f %.6f", root[0] + 0.0, root[1] + 0.0, root[2] + 0.0);
    for (int k = 0; k < s->n; k++) {
        int i = order[k];
        const char *axes = skel_order_name(s->bones[i].order);

        for (int c = 0; c < 3; c++) {
            double deg = glm_deg(angles[3 * i + axes[c] - 'X']);

            fprintf(f, " %.4f", fabs(deg) < 5e-5 ? 0.0 : deg);
        }
    }
    fputc('\n', f);
}

int bvh_write(const struct skel *s, const struct motion *m, char **out, size_t *len)
{
    int order[SKEL_MAX_BONES], n = 0;
    char *buf = NULL;
    size_t size = 0;
    FILE *f;

    if (skel_validate(s) < 0 || m->nbones != s->n || m->nframes < 1 || m->fps < 1)
        return -EINVAL;
    f = open_memstream(&buf, &size);
    if (!f)
        return -ENOMEM;
    fputs("HIERARCHY\n", f);
    write_joint(f, s, 0, 0, order, &n);
    fprintf(f, "MOTION\nFrames: %d\nFrame Time: %.9f\n", m->nframes, 1.0 / m->fps);
    for (int fr = 0; fr < m->nframes; fr++)
        write_frame(f, s, &m->frames[(size_t)fr * 3 * (size_t)s->n], order);
    if (fclose(f) != 0 || n != s->n) {
        free(buf);
        return n != s->n ? -EINVAL : -ENOMEM;
    }
    *out = buf;
    *len = size;
    return 0;
}

/* --- reading --- */

struct lexer {
    const char *p, *end;
    int line;
    char tok[TOKEN_MAX];
    char *err;
    size_t errlen;
};

static int fail(struct lexer *lx, const char *fmt, ...)
{
    char msg[256];
    va_list ap;

    va_start(ap, fmt);
    vsnprintf(msg, sizeof(msg), fmt, ap);
    va_end(ap);
    snprintf(lx->err, lx->errlen, "line %d: %s", lx->line, msg);
    return -EINVAL;
}

/* The next whitespace-separated token into lx->tok; 0, -ENODATA at the
 * end of the text, or -EINVAL for a token too long to be BVH. */
static int next(struct lexer *lx)
{
    size_t n = 0;

    while (lx->p < lx->end && isspace((unsigned char)*lx->p)) {
        if (*lx->p == '\n')
            lx->line++;
        lx->p++;
    }
    if (lx->p == lx->end) {
        fail(lx, "the file ends early");
        return -ENODATA;
    }
    while (lx->p < lx->end && !isspace((unsigned char)*lx->p)) {
        if (n + 1 == TOKEN_MAX)
            return fail(lx, "a word of more than %d characters", TOKEN_MAX - 1);
        lx->tok[n++] = *lx->p++;
    }
    lx->tok[n] = '\0';
    return 0;
}

static int expect(struct lexer *lx, const char *word)
{
    if (next(lx) < 0)
        return -EINVAL;
    return strcmp(lx->tok, word) == 0 ? 0 : fail(lx, "expected %s, found \"%s\"", word, lx->tok);
}

static int number(struct lexer *lx, double *out)
{
    char *end;
    int rc = next(lx);

    if (rc < 0)
        return rc;
    *out = strtod(lx->tok, &end);
    if (*end || end == lx->tok || !isfinite(*out))
        return fail(lx, "expected a number, found \"%s\"", lx->tok);
    return 0;
}

static int vector(struct lexer *lx, vec3 v)
{
    double d;

    for (int k = 0; k < 3; k++) {
        if (number(lx, &d) < 0)
            return -EINVAL;
        v[k] = (float)d;
    }
    return 0;
}

static int channels(struct lexer *lx, struct bvh *b, struct bvh_joint *j)
{
    double n;

    if (number(lx, &n) < 0)
        return -EINVAL;
    if (n != floor(n) || n < 0 || n > 6)
        return fail(lx, "CHANNELS: 0 to 6 channels");
    j->nchannels = (int)n;
    j->first = b->nchannels;
    b->nchannels += j->nchannels;
    for (int c = 0; c < j->nchannels; c++) {
        int k = 0;

        if (next(lx) < 0)
            return -EINVAL;
        while (k < 6 && strcasecmp(lx->tok, channel_names[k]) != 0)
            k++;
        if (k == 6)
            return fail(lx, "unknown channel \"%s\"", lx->tok);
        for (int d = 0; d < c; d++)
            if (j->channels[d] == k)
                return fail(lx, "channel %s twice", channel_names[k]);
        j->channels[c] = k;
    }
    return 0;
}

/* A joint's name and the "{" after it. */
static int joint_name(struct lexer *lx, struct bvh_joint *j)
{
    if (next(lx) < 0)
        return -EINVAL;
    if (strlen(lx->tok) >= BVH_NAME_MAX || strcmp(lx->tok, "{") == 0)
        return fail(lx, "a joint name of 1 to %d characters", BVH_NAME_MAX - 1);
    memcpy(j->name, lx->tok, strlen(lx->tok) + 1);
    for (int i = 0; j->name[i]; i++)
        if ((unsigned char)j->name[i] < 0x20 || (unsigned char)j->name[i] >= 0x80)
            return fail(lx, "joint names are ASCII");
    return expect(lx, "{");
}

/* The body of a joint after its "{": OFFSET, CHANNELS, child joints and
 * an End Site, up to its "}". Nesting is walked with the parent links, not
 * recursion, so a deep file cannot exhaust the stack. */
static int hierarchy(struct lexer *lx, struct bvh *b)
{
    int cur = 0, in_end = 0;

    while (cur >= 0) {
        struct bvh_joint *j = &b->joints[cur];

        if (next(lx) < 0)
            return -EINVAL;
        if (strcmp(lx->tok, "OFFSET") == 0) {
            if (vector(lx, in_end ? j->end : j->offset) < 0)
                return -EINVAL;
        } else if (strcmp(lx->tok, "CHANNELS") == 0 && !in_end) {
            if (channels(lx, b, j) < 0)
                return -EINVAL;
        } else if (strcmp(lx->tok, "JOINT") == 0 && !in_end) {
            struct bvh_joint *c;

            if (b->njoints == BVH_MAX_JOINTS)
                return fail(lx, "more than %d joints", BVH_MAX_JOINTS);
            c = &b->joints[b->njoints];
            memset(c, 0, sizeof(*c));
            if (joint_name(lx, c) < 0)
                return -EINVAL;
            c->parent = cur;
            cur = b->njoints++;
        } else if (strcmp(lx->tok, "End") == 0 && !in_end) {
            if (expect(lx, "Site") < 0 || expect(lx, "{") < 0)
                return -EINVAL;
            if (j->has_end)
                return fail(lx, "joint %s has two End Sites", j->name);
            j->has_end = in_end = 1;
        } else if (strcmp(lx->tok, "}") == 0) {
            if (in_end)
                in_end = 0;
            else
                cur = j->parent;
        } else {
            return fail(lx, "unexpected \"%s\" in joint %s", lx->tok, j->name);
        }
    }
    return 0;
}

static int motion(struct lexer *lx, struct bvh *b, size_t len)
{
    double n, t;

    if (expect(lx, "MOTION") < 0 || expect(lx, "Frames:") < 0 || number(lx, &n) < 0)
        return -EINVAL;
    if (n != floor(n) || n < 1 || n > BVH_MAX_FRAMES)
        return fail(lx, "Frames: 1 to %d", BVH_MAX_FRAMES);
    b->nframes = (int)n;
    if (expect(lx, "Frame") < 0 || expect(lx, "Time:") < 0 || number(lx, &t) < 0)
        return -EINVAL;
    if (!(t >= 1e-4 && t <= 1.0))
        return fail(lx, "Frame Time: 0.0001 to 1 seconds");
    b->frame_time = t;
    /* Every value takes at least two bytes of the file: a count the text
     * cannot hold is refused before anything is allocated for it. */
    if ((size_t)b->nframes * (size_t)b->nchannels > len / 2 + 1)
        return fail(lx, "Frames: %d frames of %d channels do not fit in the file", b->nframes,
                    b->nchannels);
    b->values = malloc(sizeof(float) * ((size_t)b->nframes * (size_t)b->nchannels + 1));
    if (!b->values)
        return -ENOMEM;
    for (size_t i = 0; i < (size_t)b->nframes * (size_t)b->nchannels; i++) {
        double v;

        int rc = number(lx, &v);

        if (rc == -ENODATA)
            return fail(lx, "frame %zu: %d values expected", i / (size_t)b->nchannels,
                        b->nchannels);
        if (rc < 0)
            return rc;
        b->values[i] = (float)v;
    }
    while (lx->p < lx->end && isspace((unsigned char)*lx->p))
        lx->p++;
    return lx->p == lx->end ? 0 : fail(lx, "more values than Frames says");
}

int bvh_parse(const char *text, size_t len, struct bvh *b, char *err, size_t errlen)
{
    struct lexer lx = {.p = text, .end = text + len, .line = 1, .err = err, .errlen = errlen};
    int rc;

    memset(b, 0, sizeof(*b));
    rc = expect(&lx, "HIERARCHY");
    if (rc == 0)
        rc = expect(&lx, "ROOT");
    if (rc == 0) {
        b->joints[0].parent = -1;
        b->njoints = 1;
        rc = joint_name(&lx, &b->joints[0]);
    }
    if (rc == 0)
        rc = hierarchy(&lx, b);
    if (rc == 0)
        rc = motion(&lx, b, len);
    if (rc < 0)
        bvh_free(b);
    return rc == -ENODATA ? -EINVAL : rc;
}

void bvh_free(struct bvh *b)
{
    free(b->values);
    b->values = NULL;
    b->nframes = 0;
}

void bvh_fk(const struct bvh *b, int f, mat4 *global)
{
    for (int i = 0; i < b->njoints; i++) {
        const struct bvh_joint *j = &b->joints[i];
        const float *v = f >= 0 ? &b->values[(size_t)f * (size_t)b->nchannels + (size_t)j->first] : NULL;
        vec3 t;
        mat4 local;

        glm_vec3_copy((float *)j->offset, t);
        for (int c = 0; v && c < j->nchannels; c++)
            if (j->channels[c] <= BVH_ZPOS)
                t[j->channels[c]] = v[c];
        glm_translate_make(local, t);
        for (int c = 0; v && c < j->nchannels; c++) {
            vec3 axis = {0, 0, 0};

            if (j->channels[c] < BVH_XROT)
                continue;
            axis[j->channels[c] - BVH_XROT] = 1.0f;
            glm_rotate(local, glm_rad(v[c]), axis);
        }
        if (j->parent < 0)
            glm_mat4_copy(local, global[i]);
        else
            glm_mat4_mul(global[j->parent], local, global[i]);
    }
}
