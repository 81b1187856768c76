/* The procedural default avatar: a smooth stylised figure lofted along the
 * bones of skel_default, a sculpted head with eyes and eyelids, skin weights
 * blended across every joint, ARKit face morphs and per-bone capsules.
 *
 * Everything is computed from fixed tables with no randomness, so the same
 * bytes come out on every run. Limbs of the left side are described once;
 * the right side is the same code run through a mirroring mesh builder. */
#include "model/avatar.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/loft.h"

enum part { PART_BODY, PART_HEAD, PART_EYE, PART_LID_UP, PART_LID_LO };

enum colour { SKIN, SHIRT, TROUSERS, SHOE, HAIR, LIPS, MOUTH, SCLERA, IRIS, PUPIL, LASH, NAIL, HAND };

/* Linear RGB. A dark plain shirt against light skin makes the hands read;
 * the hands' skin is a little lighter and rosier than the face's so that a
 * hand held before the face stands apart from it. */
static const float palette[][3] = {
    [SKIN] = {0.73f, 0.42f, 0.28f},     [SHIRT] = {0.03f, 0.07f, 0.16f},
    [TROUSERS] = {0.04f, 0.04f, 0.05f}, [SHOE] = {0.025f, 0.015f, 0.01f},
    [HAIR] = {0.05f, 0.025f, 0.012f},   [LIPS] = {0.50f, 0.14f, 0.13f},
    [MOUTH] = {0.10f, 0.01f, 0.01f},    [SCLERA] = {0.82f, 0.80f, 0.76f},
    [IRIS] = {0.07f, 0.16f, 0.30f},     [PUPIL] = {0.004f, 0.004f, 0.004f},
    [LASH] = {0.02f, 0.012f, 0.008f},   [NAIL] = {0.95f, 0.62f, 0.55f},
    [HAND] = {0.88f, 0.50f, 0.37f},
};

#define CHAIN_MAX 6
#define DOME_RINGS 6

/* A chain of bones along a loft. Joint k (between bone k-1 and bone k) sits
 * at arc at[k]; skin blends from one bone to the next over [at-lo, at+hi],
 * a band about one limb radius wide, so bent joints stay round. */
struct chain {
    int n;
    int bone[CHAIN_MAX];
    float at[CHAIN_MAX], lo[CHAIN_MAX], hi[CHAIN_MAX];
};

/* A profile key: at arc s the ring has radii (ra, rb) and its centre is
 * offset by (ca, cb) along the ring axes. */
struct key {
    float s, ra, rb, ca, cb;
};

struct band {
    float until; /* arc where this colour ends */
    enum colour colour;
};

struct loft_ctx;

/* Shapes one ring point of a hand part: the station at arc s (its dome
 * factor r, 1 on the sides), angle th round it (0 on the back of the hand,
 * +pi/2 towards the ring's b axis). Writes the point's offsets along the
 * ring's axes a and b and may recolour it. */
typedef void (*relief_fn)(const struct loft_ctx *x, const struct loft_station *st, float s, float r, float th,
                          float *u, float *w, vec3 color);

/* A lofted part along a chain of bones. The loft's path runs through the
 * rest starts of bones 1..n-1 (and the last bone's tail if `to_tail`), so
 * the profile follows the skeleton; arc 0 is the start of bone 1. */
struct limb_def {
    const char *bones[CHAIN_MAX];
    float lo[CHAIN_MAX], hi[CHAIN_MAX];
    int to_tail;
    float up[3];
    const struct key *keys;
    int nkeys;
    const struct band *bands;
    int nbands;
    float step, expo, dome;
    int cols;
    relief_fn relief;           /* NULL: plain superellipse rings */
    float knuckle[CHAIN_MAX];   /* dorsal bump at the start of each bone (digits) */
    float roll;                 /* digits: the back turned from a towards b */
};

/* --- profiles (metres; arcs along each path) ------------------------------ */

static const struct key torso_keys[] = {
    {-0.185f, 0.060f, 0.080f, -0.004f, 0}, {-0.16f, 0.075f, 0.120f, -0.006f, 0},
    {-0.13f, 0.092f, 0.155f, -0.008f, 0}, {-0.08f, 0.104f, 0.165f, -0.010f, 0},
    {-0.03f, 0.098f, 0.157f, -0.006f, 0}, {0.02f, 0.090f, 0.140f, 0.000f, 0},
    {0.08f, 0.092f, 0.142f, 0.006f, 0},   {0.15f, 0.100f, 0.153f, 0.012f, 0},
    {0.23f, 0.104f, 0.162f, 0.014f, 0},   {0.30f, 0.098f, 0.168f, 0.008f, 0},
    {0.35f, 0.086f, 0.165f, 0.000f, 0},   {0.39f, 0.070f, 0.128f, -0.006f, 0},
    {0.42f, 0.056f, 0.070f, -0.010f, 0},  {0.45f, 0.049f, 0.050f, -0.010f, 0},
    {0.55f, 0.047f, 0.046f, -0.006f, 0},
};
static const struct band torso_bands[] = {{-0.06f, TROUSERS}, {0.395f, SHIRT}, {1, SKIN}};

static const struct key arm_keys[] = {
    {-0.10f, 0.050f, 0.050f, 0, 0}, {0.00f, 0.052f, 0.053f, 0, 0}, {0.07f, 0.045f, 0.046f, 0, 0},
    {0.15f, 0.040f, 0.042f, 0, 0},  {0.24f, 0.036f, 0.038f, 0, 0}, {0.28f, 0.035f, 0.037f, 0, 0},
    {0.34f, 0.036f, 0.040f, 0, 0},  {0.42f, 0.031f, 0.035f, 0, 0}, {0.50f, 0.024f, 0.030f, 0, 0},
    {0.53f, 0.021f, 0.028f, 0, 0},
};
static const struct band arm_bands[] = {{0.505f, SHIRT}, {1, HAND}};

/* The palm ends at the knuckles (the fingers' bases, arc 0.088) with a
 * short dome, so bent fingers leave no mitten behind; its relief adds the
 * ball of the thumb and the heel of the hand. */
static const struct key palm_keys[] = {
    {-0.01f, 0.020f, 0.028f, 0, 0.000f}, {0.02f, 0.018f, 0.036f, 0, 0.002f},
    {0.05f, 0.0155f, 0.042f, 0, 0.002f}, {0.072f, 0.0130f, 0.042f, 0, 0.001f},
    {0.080f, 0.0120f, 0.040f, 0, 0.001f},
};

/* The thumb narrows over each bone and swells a little at the knuckles
 * (its joints are at arcs 0.043 and 0.074, its tip at 0.100). */
static const struct key thumb_keys[] = {
    {-0.012f, 0.015f, 0.018f, 0, 0},  {0.015f, 0.0135f, 0.0145f, 0, 0}, {0.036f, 0.0098f, 0.0106f, 0, 0},
    {0.044f, 0.0100f, 0.0110f, 0, 0}, {0.062f, 0.0088f, 0.0097f, 0, 0}, {0.074f, 0.0090f, 0.0098f, 0, 0},
    {0.093f, 0.0080f, 0.0088f, 0, 0},
};

/* Fingers share one taper with arcs as fractions of the finger's length
 * (joints near 0.47 and 0.76; the dome closes the last 7%); each phalanx
 * narrows towards its tip and the next joint swells a little. ra is the
 * height (back to palm), rb the half width. */
static const struct key finger_keys[] = {
    {-0.13f, 0.0080f, 0.0092f, 0, 0}, {0.00f, 0.0083f, 0.0094f, 0, 0}, {0.30f, 0.0071f, 0.0082f, 0, 0},
    {0.47f, 0.0074f, 0.0085f, 0, 0},  {0.62f, 0.0065f, 0.0076f, 0, 0}, {0.76f, 0.0066f, 0.0077f, 0, 0},
    {0.86f, 0.0061f, 0.0071f, 0, 0},  {0.93f, 0.0056f, 0.0066f, 0, 0},
};

static const struct key leg_keys[] = {
    {-0.06f, 0.085f, 0.080f, 0.000f, 0}, {0.02f, 0.082f, 0.078f, 0.000f, 0},
    {0.17f, 0.070f, 0.066f, 0.003f, 0},  {0.34f, 0.055f, 0.052f, 0.003f, 0},
    {0.42f, 0.050f, 0.047f, 0.004f, 0},  {0.50f, 0.053f, 0.050f, -0.006f, 0},
    {0.62f, 0.045f, 0.042f, -0.004f, 0}, {0.77f, 0.034f, 0.032f, 0.000f, 0},
    {0.83f, 0.032f, 0.030f, 0.000f, 0},
};
static const struct band leg_bands[] = {{1, TROUSERS}};

static const struct key shoe_keys[] = {
    {-0.165f, 0.040f, 0.036f, 0.012f, 0}, {-0.12f, 0.045f, 0.042f, 0.015f, 0},
    {-0.05f, 0.040f, 0.046f, 0.010f, 0},  {0.00f, 0.032f, 0.048f, 0.002f, 0},
    {0.05f, 0.026f, 0.044f, -0.004f, 0},  {0.075f, 0.022f, 0.036f, -0.007f, 0},
};
static const struct band shoe_bands[] = {{1, SHOE}};
static const struct band hand_bands[] = {{1, HAND}};

#define N(a) ((int)(sizeof(a) / sizeof((a)[0])))

static const struct limb_def torso_def = {
    {"hips", "spine", "chest", "upperChest", "neck", "head"},
    {0, 0.05f, 0.05f, 0.05f, 0.03f, 0.03f}, {0, 0.05f, 0.05f, 0.05f, 0.03f, 0.03f}, 0,
    {0, 0, 1}, torso_keys, N(torso_keys), torso_bands, N(torso_bands), 0.01f, 2.3f, 0.3f, 48, NULL, {0}, 0};

static const struct limb_def arm_def = {
    {"Shoulder", "UpperArm", "LowerArm", "Hand"},
    {0, 0.06f, 0.035f, 0.07f}, {0, 0.04f, 0.035f, 0.015f}, 0,
    {0, 1, 0}, arm_keys, N(arm_keys), arm_bands, N(arm_bands), 0.008f, 2.0f, 0.6f, 32, NULL, {0}, 0};

static void palm_relief(const struct loft_ctx *x, const struct loft_station *st, float s, float r, float th,
                        float *u, float *w, vec3 color);
static void digit_relief(const struct loft_ctx *x, const struct loft_station *st, float s, float r, float th,
                         float *u, float *w, vec3 color);

static const struct limb_def palm_def = {
    {"LowerArm", "Hand"}, {0, 0.07f}, {0, 0.015f}, 1,
    {0, 1, 0}, palm_keys, N(palm_keys), hand_bands, 1, 0.004f, 3.0f, 0.3f, 32, palm_relief, {0}, 0};

static const struct limb_def thumb_def = {
    {"Hand", "ThumbMetacarpal", "ThumbProximal", "ThumbDistal"},
    {0, 0.012f, 0.006f, 0.005f}, {0, 0.006f, 0.006f, 0.005f}, 1,
    {0, 1, 0}, thumb_keys, N(thumb_keys), hand_bands, 1, 0.002f, 2.0f, 1.0f, 16, digit_relief,
    {0, 0, 0.0020f, 0.0010f}, 0.5f};

static const struct limb_def leg_def = {
    {"hips", "UpperLeg", "LowerLeg", "Foot"},
    {0, 0.05f, 0.045f, 0.03f}, {0, 0.04f, 0.045f, 0.03f}, 0,
    {0, 0, 1}, leg_keys, N(leg_keys), leg_bands, N(leg_bands), 0.018f, 2.0f, 0.6f, 32, NULL, {0}, 0};

static const struct limb_def shoe_def = {
    {"Foot", "Toes"}, {0, 0.02f}, {0, 0.02f}, 1,
    {0, 1, 0}, shoe_keys, N(shoe_keys), shoe_bands, N(shoe_bands), 0.008f, 3.0f, 0.7f, 32, NULL, {0}, 0};

/* The four fingers: name, thickness scale, length scale of the taper. */
static const struct finger {
    const char *name;
    float thick;
} fingers[] = {{"Index", 1.0f}, {"Middle", 1.02f}, {"Ring", 0.96f}, {"Little", 0.86f}};

/* --- small helpers -------------------------------------------------------- */

/* A compact smooth bump: 1 at (cx, cy), 0 outside the ellipse of radii
 * (sx, sy); compact so morphs leave the rest of the body exactly still. */
static float bump(float x, float y, float cx, float cy, float sx, float sy)
{
    float dx = (x - cx) / sx, dy = (y - cy) / sy, q = dx * dx + dy * dy;

    return q < 1 ? (1 - q) * (1 - q) : 0.0f;
}

/* The index of `side` + `name` ("left" + "Hand"); names starting in lower
 * case are shared bones and take no side. */
static int bone_index(const struct skel *s, const char *side, const char *name)
{
    char full[SKEL_NAME_MAX];

    if (name[0] >= 'a' && name[0] <= 'z')
        side = "";
    snprintf(full, sizeof(full), "%s%s", side, name);
    return skel_find(s, full);
}

/* The point at arc s of a polyline and its direction, extrapolating
 * straight past either end. */
static void path_eval(const vec3 *pts, int n, float s, vec3 pos, vec3 dir)
{
    int i = 0;
    float len;

    for (;;) {
        glm_vec3_sub((float *)pts[i + 1], (float *)pts[i], dir);
        len = glm_vec3_norm(dir);
        if (s <= len || i + 2 >= n)
            break;
        s -= len;
        i++;
    }
    glm_vec3_scale(dir, 1.0f / len, dir);
    glm_vec3_copy((float *)pts[i], pos);
    glm_vec3_muladds(dir, s, pos);
}

/* The arc of each polyline vertex, so joints sit where their bones start. */
static void path_arcs(const vec3 *pts, int n, float *arc)
{
    arc[0] = 0;
    for (int i = 1; i < n; i++)
        arc[i] = arc[i - 1] + glm_vec3_distance((float *)pts[i - 1], (float *)pts[i]);
}

/* Cubic Hermite through the keys (Catmull-Rom slopes): smooth profiles
 * without the creases linear interpolation leaves in the shading. */
static float profile_value(const struct key *k, int n, float s, size_t field)
{
    int i = 0;
    float t, h, p0, p1, m0, m1;

#define F(j) (*(const float *)((const char *)&k[(j)] + field))
    while (i + 2 < n && s > k[i + 1].s)
        i++;
    h = k[i + 1].s - k[i].s;
    t = glm_clamp((s - k[i].s) / h, 0, 1);
    p0 = F(i), p1 = F(i + 1);
    m0 = i > 0 ? (p1 - F(i - 1)) / (k[i + 1].s - k[i - 1].s) * h : p1 - p0;
    m1 = i + 2 < n ? (F(i + 2) - p0) / (k[i + 2].s - k[i].s) * h : p1 - p0;
#undef F
    return (2 * t * t * t - 3 * t * t + 1) * p0 + (t * t * t - 2 * t * t + t) * m0 +
           (-2 * t * t * t + 3 * t * t) * p1 + (t * t * t - t * t) * m1;
}

/* Skin of arc s along a chain: bone k takes over from bone k-1 across the
 * joint's band. Bands never overlap, so at most two bones share a ring. */
static void chain_skin(const struct chain *c, float s, int *joints, float *weights)
{
    float prev = 1;
    int n = 0;

    memset(weights, 0, MESH_INFLUENCES * sizeof(float));
    memset(joints, 0, MESH_INFLUENCES * sizeof(int));
    for (int k = 1; k <= c->n && n < MESH_INFLUENCES; k++) {
        float b = k < c->n ? glm_smoothstep(c->at[k] - c->lo[k], c->at[k] + c->hi[k], s) : 0;

        if (prev - b > 0) {
            joints[n] = c->bone[k - 1];
            weights[n++] = prev - b;
        }
        prev = b;
    }
}

static void set_colour(enum colour c, vec3 out)
{
    glm_vec3_copy((float *)palette[c], out);
}

static enum colour band_colour(const struct band *b, int n, float s)
{
    for (int i = 0; i < n - 1; i++)
        if (s < b[i].until)
            return b[i].colour;
    return b[n - 1].colour;
}

/* --- limbs ---------------------------------------------------------------- */

struct loft_ctx {
    const struct limb_def *d;
    struct chain chain;
    vec3 pts[CHAIN_MAX + 1];
    int npts;
    float end;    /* the path's length: a digit's tip */
    float thick;  /* radius scale (fingers) */
    float kscale; /* key arcs are in units of this (a finger's length) */
};

/* Resolves the bones of a limb and lays its path through their starts. */
static int loft_setup(const struct skel *s, const struct limb_def *d, const vec3 *rest, float thick,
                      struct loft_ctx *x)
{
    float arc[CHAIN_MAX + 1];
    int last = 0;

    memset(x, 0, sizeof(*x));
    x->d = d;
    x->thick = thick;
    x->kscale = 1;
    for (int i = 0; i < CHAIN_MAX && d->bones[i]; i++) {
        x->chain.bone[i] = bone_index(s, "left", d->bones[i]);
        if (x->chain.bone[i] < 0)
            return -EINVAL;
        x->chain.n = i + 1;
        if (i > 0)
            glm_vec3_copy((float *)rest[x->chain.bone[i]], x->pts[x->npts++]);
        last = x->chain.bone[i];
    }
    if (d->to_tail)
        glm_vec3_add((float *)rest[last], (float *)s->bones[last].tail, x->pts[x->npts++]);
    if (x->npts < 2)
        return -EINVAL;
    path_arcs(x->pts, x->npts, arc);
    x->end = arc[x->npts - 1];
    if (d->keys == finger_keys)
        x->kscale = arc[x->npts - 1];
    for (int k = 1; k < x->chain.n; k++) {
        x->chain.at[k] = arc[k - 1];
        x->chain.lo[k] = d->lo[k];
        x->chain.hi[k] = d->hi[k];
    }
    return 0;
}

/* The ring at arc s, scaled by `r` (dome rings shrink to 0) and pushed
 * `ext` further along the path (domes bulge past the ends). */
static void make_station(const struct loft_ctx *x, float s, float r, float ext, struct loft_station *st)
{
    const struct limb_def *d = x->d;
    float ks = glm_clamp(s / x->kscale, d->keys[0].s, d->keys[d->nkeys - 1].s);
    vec3 t;

    memset(st, 0, sizeof(*st));
    path_eval(x->pts, x->npts, s, st->c, t);
    glm_vec3_muladds(t, ext, st->c);
    /* a: the limb's up direction made perpendicular; b = t x a, so a x b = t. */
    glm_vec3_copy((float *)d->up, st->a);
    glm_vec3_muladds(t, -glm_vec3_dot(t, st->a), st->a);
    glm_vec3_normalize(st->a);
    glm_vec3_cross(t, st->a, st->b);
    st->ra = r * x->thick * profile_value(d->keys, d->nkeys, ks, offsetof(struct key, ra));
    st->rb = r * x->thick * profile_value(d->keys, d->nkeys, ks, offsetof(struct key, rb));
    glm_vec3_muladds(st->a, profile_value(d->keys, d->nkeys, ks, offsetof(struct key, ca)), st->c);
    glm_vec3_muladds(st->b, profile_value(d->keys, d->nkeys, ks, offsetof(struct key, cb)), st->c);
    st->expo = d->expo;
    st->v = glm_clamp((ks - d->keys[0].s) / (d->keys[d->nkeys - 1].s - d->keys[0].s), 0, 1);
    set_colour(band_colour(d->bands, d->nbands, s), st->color);
    chain_skin(&x->chain, s, st->joints, st->weights);
}

/* Where a station lies for a relief: its arc (past the ends on a dome) and
 * its dome factor (1 along the sides, falling to 0 at the pole). */
struct ring_at {
    float s, r;
};

/* Dome ring j of DOME_RINGS at one end (sign -1 start, +1 end): a quarter
 * ellipse so the cap meets the side smoothly. */
static void dome_station(const struct loft_ctx *x, float s_end, float sign, int j,
                         struct loft_station *st, struct ring_at *at)
{
    const struct key *k = sign < 0 ? &x->d->keys[0] : &x->d->keys[x->d->nkeys - 1];
    float a = 0.5f * GLM_PIf * (float)j / DOME_RINGS;
    float len = x->d->dome * 0.5f * (k->ra + k->rb) * x->thick;

    make_station(x, s_end, cosf(a), sign * len * sinf(a), st);
    at->s = s_end + sign * len * sinf(a);
    at->r = cosf(a);
    if (j == DOME_RINGS)
        st->ra = st->rb = 0;
}

/* --- hands: relief -------------------------------------------------------- */

/* A bell of half-width `w` around 0: the profile of bumps and creases. */
static float bell(float d, float w)
{
    return expf(-(d / w) * (d / w));
}

/* |c|^e with the sign of c: superellipse coordinates. */
static float spow(float c, float e)
{
    return copysignf(powf(fabsf(c), e), c);
}

/* How much of angle th lies within `width` of `centre` (1 there, 0 from
 * `width` on), for features that wrap partway round a ring. */
static float lobe(float th, float centre, float width)
{
    float d = remainderf(th - centre, 2 * GLM_PIf) / width;

    return d * d < 1 ? (1 - d * d) * (1 - d * d) : 0.0f;
}

/* The palm: a rounded box (superellipse 3) whose palm side carries the ball
 * of the thumb (thenar, on the thumb's side +b, near the wrist), the heel
 * of the hand on the little finger's side (hypothenar), the hollow between
 * them and the pads under the fingers' bases; the back stays smooth. */
static void palm_relief(const struct loft_ctx *x, const struct loft_station *st, float s, float r, float th,
                        float *u, float *w, vec3 color)
{
    float c = cosf(th), sn = sinf(th), e = 2.0f / x->d->expo, out;

    (void)color;
    out = 0.0045f * bell(s - 0.022f, 0.022f) * lobe(th, 0.74f * GLM_PIf, 0.38f * GLM_PIf) +
          0.0030f * bell(s - 0.035f, 0.030f) * lobe(th, -0.74f * GLM_PIf, 0.34f * GLM_PIf) -
          0.0015f * bell(s - 0.045f, 0.018f) * lobe(th, GLM_PIf, 0.25f * GLM_PIf) +
          0.0012f * bell(s - 0.074f, 0.008f) * lobe(th, GLM_PIf, 0.45f * GLM_PIf);
    *u = st->ra * spow(c, e) + r * out * c;
    *w = st->rb * spow(sn, e) + r * out * sn;
}

/* A finger or the thumb: flatter on the back (superellipse 2.8) than on the
 * palm side (an ellipse a little deeper), a knuckle bump on the back at
 * each joint, a pad under each phalanx (the fingertip's the fullest) with
 * creases between them, and a nail on the back of the last phalanx from a
 * little short of its middle to the tip, lighter and pinker than the skin. */
static void digit_relief(const struct loft_ctx *x, const struct loft_station *st, float s, float r, float th,
                         float *u, float *w, vec3 color)
{
    const struct limb_def *d = x->d;
    const struct chain *ch = &x->chain;
    float c = cosf(th - d->roll), sn = sinf(th - d->roll);
    float back = fmaxf(c, 0), front = fmaxf(-c, 0);
    float e = c >= 0 ? 2.0f / 2.8f : 1.0f, h = c >= 0 ? 0.88f : 1.08f;
    float bumps = 0, pads = 0, last = ch->at[ch->n - 1], nail0 = last + 0.45f * (x->end - last), nail;
    float pu, pw, out;

    for (int k = 1; k < ch->n; k++) {
        float from = ch->at[k], to = k + 1 < ch->n ? ch->at[k + 1] : x->end, len = to - from;

        bumps += d->knuckle[k] * bell(s - from, 0.0045f);
        pads += (k + 1 == ch->n ? 0.0013f : 0.0007f) * bell(s - from - 0.55f * len, 0.3f * len);
        if (k > 1)
            pads -= 0.0005f * bell(s - from, 0.0012f);
    }
    bumps -= 0.0004f * bell(s - nail0, 0.0009f) * glm_smoothstep(0.5f, 0.8f, c); /* the cuticle's groove */
    /* Ring point in the rolled frame, then turned back to a and b. */
    out = bumps * powf(back, 4) + pads * front * front;
    pu = h * st->ra * spow(c, e) + r * out * c;
    pw = st->rb * spow(sn, e) + r * out * sn;
    *u = pu * cosf(d->roll) - pw * sinf(d->roll);
    *w = pu * sinf(d->roll) + pw * cosf(d->roll);
    nail = glm_smoothstep(nail0, nail0 + 0.0015f, s) *
           (1 - glm_smoothstep(x->end - 0.001f, x->end + 0.002f, s)) * glm_smoothstep(0.55f, 0.75f, c);
    glm_vec3_lerp(color, (float *)palette[NAIL], nail, color);
}

/* The rings of a hand part placed and coloured by its relief; otherwise as
 * loft_rings (a pole closes each end). Returns 0, -ENOMEM or -EINVAL. */
static int relief_rings(struct loft *m, const struct loft_ctx *x, const struct loft_station *st,
                        const struct ring_at *at, int n)
{
    int cols = x->d->cols, rc = 0;
    uint32_t first = m->out.nverts, id;
    struct loft_vtx v;

    if (n < 3 || st[0].ra > 0 || st[n - 1].ra > 0)
        return -EINVAL;
    for (int i = 0; i < n && rc == 0; i++) {
        bool pole = i == 0 || i == n - 1;

        memset(&v, 0, sizeof(v));
        memcpy(v.joints, st[i].joints, sizeof(v.joints));
        memcpy(v.weights, st[i].weights, sizeof(v.weights));
        v.uv[1] = st[i].v;
        for (int c = 0; c <= (pole ? 0 : cols) && rc == 0; c++) {
            float u = 0, w = 0;

            glm_vec3_copy((float *)st[i].color, v.color);
            if (!pole)
                x->d->relief(x, &st[i], at[i].s, at[i].r, 2.0f * GLM_PIf * (float)(c % cols) / (float)cols, &u,
                             &w, v.color);
            glm_vec3_copy((float *)st[i].c, v.pos);
            glm_vec3_muladds((float *)st[i].a, u, v.pos);
            glm_vec3_muladds((float *)st[i].b, w, v.pos);
            v.uv[0] = pole ? 0.5f : (float)c / (float)cols;
            rc = loft_push(m, &v, &id);
        }
    }
    if (rc == 0)
        rc = loft_grid(m, first, n - 2, cols, true, true, true);
    return rc;
}

/* Builds one lofted limb: start dome, rings every `step`, end dome.
 * Returns 0, -ENOMEM or -EINVAL. */
static int build_limb(struct loft *m, const struct skel *s, const vec3 *rest, const struct limb_def *d,
                      float thick)
{
    struct loft_ctx x;
    struct loft_station *st = NULL;
    struct ring_at *at = NULL;
    float s0, s1;
    int rows, n = 0;
    int rc = loft_setup(s, d, rest, thick, &x);

    if (rc < 0)
        goto fail;
    s0 = d->keys[0].s * x.kscale;
    s1 = d->keys[d->nkeys - 1].s * x.kscale;
    rows = (int)ceilf((s1 - s0) / d->step);
    st = malloc(sizeof(*st) * (size_t)(rows + 1 + 2 * DOME_RINGS));
    at = malloc(sizeof(*at) * (size_t)(rows + 1 + 2 * DOME_RINGS));
    if (!st || !at) {
        rc = -ENOMEM;
        goto fail;
    }
    for (int j = DOME_RINGS; j > 0; j--)
        dome_station(&x, s0, -1, j, &st[n], &at[n]), n++;
    for (int i = 0; i <= rows; i++, n++) {
        at[n] = (struct ring_at){s0 + (s1 - s0) * (float)i / (float)rows, 1};
        make_station(&x, at[n].s, 1, 0, &st[n]);
    }
    for (int j = 1; j <= DOME_RINGS; j++)
        dome_station(&x, s1, 1, j, &st[n], &at[n]), n++;
    rc = d->relief ? relief_rings(m, &x, st, at, n) : loft_rings(m, st, n, d->cols);
fail:
    free(at);
    free(st);
    return rc;
}

/* Four fingers from one taper: the bones are named per finger and the
 * radius scaled by the finger's thickness. */
static int build_fingers(struct loft *m, const struct skel *s, const vec3 *rest)
{
    static const char *seg[] = {"Proximal", "Intermediate", "Distal"};
    char names[3][SKEL_NAME_MAX];
    struct limb_def d = {
        {"Hand", names[0], names[1], names[2]}, {0, 0.008f, 0.0045f, 0.004f},
        {0, 0.004f, 0.0045f, 0.004f}, 1, {0, 1, 0}, finger_keys, N(finger_keys), hand_bands, 1,
        0.0018f, 2.0f, 1.0f, 16, digit_relief, {0, 0.0035f, 0.0018f, 0.0009f}, 0};
    int rc = 0;

    for (int f = 0; f < N(fingers) && rc == 0; f++) {
        for (int j = 0; j < 3; j++)
            snprintf(names[j], sizeof(names[j]), "%s%s", fingers[f].name, seg[j]);
        rc = build_limb(m, s, rest, &d, fingers[f].thick);
    }
    return rc;
}

/* --- head ----------------------------------------------------------------- */

#define HEAD_ROWS 100
#define HEAD_COLS 96
#define EYE_RINGS 16
#define EYE_COLS 24
#define LID_ROWS 10
#define LID_COLS 20
#define LID_HALF_WIDTH glm_rad(72)
#define LID_EYE_HALF glm_rad(58) /* where the lids meet at the corners */
#define LID_CORNER glm_rad(-6)
#define LID_TOP glm_rad(88)
#define LID_UP_EDGE glm_rad(16)
#define LID_LO_EDGE glm_rad(-28)
#define LID_BOTTOM glm_rad(-88)

/* Where the face is, from the skeleton (the left eye; the right mirrors). */
struct face {
    vec3 centre, radii; /* the skull ellipsoid */
    vec3 eye;
    float eye_r;
    vec3 jaw_pivot;
    float mouth_y; /* the line between the lips */
    int head, jaw;
};

static int face_setup(const struct skel *s, const vec3 *rest, struct face *f)
{
    int eye = skel_find(s, "leftEye");

    f->head = skel_find(s, "head");
    f->jaw = skel_find(s, "jaw");
    if (eye < 0 || f->head < 0 || f->jaw < 0)
        return -EINVAL;
    glm_vec3_copy((float *)rest[eye], f->eye);
    f->eye_r = 0.0125f;
    /* The skull's centre sits just below the eyes and its crown (plus
     * hair) reaches the head bone's tail. */
    glm_vec3_copy((vec3){0, f->eye[1] - 0.005f, 0.005f}, f->centre);
    glm_vec3_copy((vec3){0.073f, rest[f->head][1] + s->bones[f->head].tail[1] - f->centre[1] - 0.007f, 0.098f},
                  f->radii);
    glm_vec3_copy((float *)rest[f->jaw], f->jaw_pivot);
    f->mouth_y = rest[f->jaw][1] - 0.025f;
    return 0;
}

/* The nose: a ridge from the bridge between the eyes to the tip, with the
 * underside turning back to the lip. */
static float nose_height(const struct face *f, float x, float y)
{
    float tip = f->mouth_y + 0.038f, base = f->mouth_y + 0.024f, bridge = f->eye[1] + 0.01f;
    float along = glm_smoothstep(tip, bridge, y);
    float h = 0.021f * glm_smoothstep(base, tip, y) * (1 - 0.8f * along) *
              (1 - glm_smoothstep(bridge, bridge + 0.012f, y));
    float w = glm_lerp(0.014f, 0.008f, along), q = x / w;

    if (fabsf(q) >= 1)
        return 0;
    return h * (1 - q * q) * (1 - q * q) + 0.006f * bump(fabsf(x), y, 0.012f, base + 0.005f, 0.008f, 0.008f);
}

/* Relief of the face along the skull normal: sockets, brows, cheekbones,
 * lips, chin. `ax` is |x| (the face is symmetric). */
static float face_relief(const struct face *f, float x, float y)
{
    float ax = fabsf(x), my = f->mouth_y, ey = f->eye[1];

    return nose_height(f, x, y) - 0.010f * bump(ax, y, f->eye[0], ey, 0.021f, 0.015f) +
           0.006f * bump(ax, y, f->eye[0] + 0.002f, ey + 0.022f, 0.030f, 0.010f) +
           0.005f * bump(ax, y, 0.047f, ey - 0.028f, 0.026f, 0.022f) +
           0.005f * bump(x, y, 0, my + 0.007f, 0.024f, 0.0075f) +
           0.006f * bump(x, y, 0, my - 0.008f, 0.021f, 0.0075f) -
           0.004f * bump(x, y, 0, my, 0.025f, 0.0028f) - 0.003f * bump(x, y, 0, my - 0.018f, 0.02f, 0.004f) +
           0.012f * bump(x, y, 0, my - 0.030f, 0.032f, 0.022f);
}

/* 1 where the lower jaw carries the skin: below the lips, in front. */
static float jaw_mask(const struct face *f, const vec3 p)
{
    float band = 0.002f + 0.6f * fmaxf(0, fabsf(p[0]) - 0.02f);

    return glm_smoothstep(f->mouth_y + band, f->mouth_y - band, p[1]) *
           glm_smoothstep(f->jaw_pivot[2] - 0.01f, f->jaw_pivot[2] + 0.03f, p[2]);
}

/* Hair covers the crown down to a hairline high on the forehead and low at
 * the nape. `n` is the direction from the skull centre. */
static float hair_line(const struct face *f, const vec3 n)
{
    float side = f->eye[1] + 0.025f;

    if (n[2] > 0)
        return glm_lerp(side, f->eye[1] + 0.062f, glm_smoothstep(0.0f, 0.7f, n[2]));
    return glm_lerp(side, f->mouth_y + 0.01f, glm_smoothstep(0.0f, -0.9f, n[2]));
}

/* `soft` widens the edge: the hair's thickness needs a gentler ramp than
 * its colour, or the grid shows as steps. */
static float hair_mask(const struct face *f, const vec3 p, const vec3 n, float soft)
{
    float line = hair_line(f, n);

    return glm_smoothstep(line - soft, line + soft, p[1]);
}

static void mix_colour(vec3 c, enum colour to, float t)
{
    glm_vec3_lerp(c, (float *)palette[to], glm_clamp(t, 0, 1), c);
}

static void head_colour(const struct face *f, const vec3 p, const vec3 n, float front, vec3 c)
{
    float x = p[0], y = p[1], ax = fabsf(x), my = f->mouth_y;
    float arch = (ax - f->eye[0] - 0.004f) / 0.02f;
    float brow = bump(ax, y, f->eye[0] + 0.002f, f->eye[1] + 0.025f + 0.003f * (1 - arch * arch), 0.021f,
                      0.0042f);
    float lips = fmaxf(bump(x, y, 0, my + 0.0065f, 0.022f, 0.0065f), bump(x, y, 0, my - 0.007f, 0.020f, 0.007f));

    set_colour(SKIN, c);
    mix_colour(c, LIPS, front * glm_smoothstep(0.05f, 0.35f, lips));
    mix_colour(c, MOUTH, front * glm_smoothstep(0.2f, 0.5f, bump(x, y, 0, my, 0.021f, 0.0022f)));
    mix_colour(c, HAIR, front * glm_smoothstep(0.1f, 0.4f, brow));
    mix_colour(c, HAIR, hair_mask(f, p, n, 0.003f));
}

/* Vertex (row r, column c) of the head: the skull ellipsoid, the lower face
 * narrowed to a jaw, then relief, ears and hair pushed along the normal. */
static void head_vertex(const struct face *f, int r, int c, struct loft_vtx *v)
{
    float ph = GLM_PIf * (float)r / HEAD_ROWS, th = -0.5f * GLM_PIf + 2 * GLM_PIf * (float)(c % HEAD_COLS) / HEAD_COLS;
    vec3 n = {sinf(ph) * cosf(th), cosf(ph), sinf(ph) * sinf(th)}, p;
    float front, ear, jaw;

    glm_vec3_mul(n, (float *)f->radii, p);
    p[0] *= 1 - 0.26f * glm_smoothstep(f->eye[1] - 0.02f, f->mouth_y - 0.03f, f->centre[1] + p[1]);
    glm_vec3_add(p, (float *)f->centre, p);
    front = glm_smoothstep(0.15f, 0.6f, n[2]);
    ear = glm_smoothstep(0.8f, 0.95f, fabsf(n[0])) *
          bump(p[2] - f->centre[2], p[1], -0.012f, f->eye[1] - 0.012f, 0.014f, 0.028f);
    glm_vec3_muladds(n, front * face_relief(f, p[0], p[1]) + 0.011f * ear + 0.008f * hair_mask(f, p, n, 0.02f), p);

    memset(v, 0, sizeof(*v));
    glm_vec3_copy(p, v->pos);
    v->uv[0] = (float)c / HEAD_COLS;
    v->uv[1] = (float)r / HEAD_ROWS;
    head_colour(f, p, n, front, v->color);
    jaw = jaw_mask(f, p);
    v->joints[0] = f->head, v->weights[0] = 1 - jaw;
    v->joints[1] = f->jaw, v->weights[1] = jaw;
}

/* The head as one grid from the crown pole to the pole under the chin
 * (hidden in the neck). Returns 0, -ENOMEM or -EINVAL. */
static int build_head(struct loft *m, const struct face *f)
{
    uint32_t first = m->out.nverts, id;
    struct loft_vtx v;
    int rc = 0;

    m->cur_part = PART_HEAD;
    head_vertex(f, 0, 0, &v);
    rc = loft_push(m, &v, &id);
    for (int r = 1; r < HEAD_ROWS && rc == 0; r++)
        for (int c = 0; c <= HEAD_COLS && rc == 0; c++) {
            head_vertex(f, r, c, &v);
            rc = loft_push(m, &v, &id);
        }
    if (rc == 0) {
        head_vertex(f, HEAD_ROWS, 0, &v);
        rc = loft_push(m, &v, &id);
    }
    if (rc == 0)
        rc = loft_grid(m, first, HEAD_ROWS - 1, HEAD_COLS, true, true, true);
    m->cur_part = PART_BODY;
    return rc;
}

/* An eyeball: rings from the back pole to the pupil at the front pole,
 * coloured sclera, iris, pupil; bound wholly to the eye bone. */
static int build_eye(struct loft *m, const struct face *f, int bone)
{
    struct loft_station st[EYE_RINGS + 1];

    for (int i = 0; i <= EYE_RINGS; i++) {
        float b = GLM_PIf * (float)i / EYE_RINGS, from_front = GLM_PIf - b;
        struct loft_station *s = &st[i];

        memset(s, 0, sizeof(*s));
        glm_vec3_copy((float *)f->eye, s->c);
        s->c[2] -= f->eye_r * cosf(b);
        glm_vec3_copy(GLM_XUP, s->a);
        glm_vec3_copy(GLM_YUP, s->b);
        s->ra = s->rb = i == 0 || i == EYE_RINGS ? 0 : f->eye_r * sinf(b);
        s->expo = 2;
        s->v = (float)i / EYE_RINGS;
        set_colour(from_front < glm_rad(11) ? PUPIL : from_front < glm_rad(26) ? IRIS : SCLERA, s->color);
        s->joints[0] = bone;
        s->weights[0] = 1;
    }
    m->cur_part = PART_EYE;
    int rc = loft_rings(m, st, EYE_RINGS + 1, EYE_COLS);
    m->cur_part = PART_BODY;
    return rc;
}

/* A point of an eyelid: a sphere patch around the eye at elevation v. */
static void lid_point(const struct face *f, float r, float u, float v, vec3 out)
{
    glm_vec3_copy((vec3){sinf(u) * cosf(v), sinf(v), cosf(u) * cosf(v)}, out);
    glm_vec3_scale(out, r, out);
    glm_vec3_add(out, (float *)f->eye, out);
}

/* How open the eye is at azimuth u: 1 in the middle, 0 at the corners;
 * an ellipse, so the opening is almond shaped. */
static float lid_open(float u)
{
    float t = u / LID_EYE_HALF;

    return sqrtf(fmaxf(0, 1 - t * t));
}

/* The elevation of a lid's edge at azimuth u. */
static float lid_edge(float u, bool upper)
{
    return glm_lerp(LID_CORNER, upper ? LID_UP_EDGE : LID_LO_EDGE, lid_open(u));
}

/* One eyelid, a shell just outside the eyeball from its edge (the lash
 * line, dark) to its rim hidden in the socket; the eye morphs slide the
 * edge over the eye. Rows run upwards so the shell faces out. */
static int build_lid(struct loft *m, const struct face *f, enum part part, float r)
{
    bool upper = part == PART_LID_UP;
    uint32_t first = m->out.nverts, id;
    int edge = upper ? 0 : LID_ROWS - 1, rc = 0;
    struct loft_vtx v;

    memset(&v, 0, sizeof(v));
    v.joints[0] = f->head;
    v.weights[0] = 1;
    m->cur_part = (uint8_t)part;
    for (int i = 0; i < LID_ROWS && rc == 0; i++)
        for (int j = 0; j <= LID_COLS && rc == 0; j++) {
            float u = LID_HALF_WIDTH * (2.0f * (float)j / LID_COLS - 1);
            float v0 = upper ? lid_edge(u, true) : LID_BOTTOM, v1 = upper ? LID_TOP : lid_edge(u, false);

            lid_point(f, r, u, glm_lerp(v0, v1, (float)i / (LID_ROWS - 1)), v.pos);
            set_colour(i == edge ? LASH : SKIN, v.color);
            v.uv[0] = (float)j / LID_COLS;
            v.uv[1] = (float)i / (LID_ROWS - 1);
            rc = loft_push(m, &v, &id);
        }
    if (rc == 0)
        rc = loft_grid(m, first, LID_ROWS, LID_COLS, false, false, false);
    m->cur_part = PART_BODY;
    return rc;
}

/* --- assembly ------------------------------------------------------------- */

/* Everything of one side, described for the left and mirrored for the
 * right. Returns 0, -ENOMEM or -EINVAL. */
static int build_side(struct loft *m, const struct skel *s, const vec3 *rest, const struct face *f, bool mirror)
{
    int eye = skel_find(s, "leftEye");
    int rc;

    m->mirror = mirror;
    rc = build_limb(m, s, rest, &arm_def, 1);
    if (rc == 0)
        rc = build_limb(m, s, rest, &palm_def, 1);
    if (rc == 0)
        rc = build_limb(m, s, rest, &thumb_def, 1);
    if (rc == 0)
        rc = build_fingers(m, s, rest);
    if (rc == 0)
        rc = build_limb(m, s, rest, &leg_def, 1);
    if (rc == 0)
        rc = build_limb(m, s, rest, &shoe_def, 1);
    if (rc == 0)
        rc = build_eye(m, f, eye);
    if (rc == 0)
        rc = build_lid(m, f, PART_LID_UP, 1.12f * f->eye_r);
    if (rc == 0)
        rc = build_lid(m, f, PART_LID_LO, 1.08f * f->eye_r);
    m->mirror = false;
    return rc;
}

/* Maps every left bone to its right twin for the mirroring builder. */
static void mirror_map(struct loft *m, const struct skel *s)
{
    char name[SKEL_NAME_MAX];

    for (int i = 0; i < s->n; i++) {
        if (strncmp(s->bones[i].name, "left", 4) != 0)
            continue;
        snprintf(name, sizeof(name), "right%s", s->bones[i].name + 4);
        int j = skel_find(s, name);

        if (j >= 0)
            m->bone_map[i] = (uint8_t)j;
    }
}

static int build_body(struct loft *m, const struct skel *s, const struct face *f, const vec3 *rest)
{
    int rc = build_limb(m, s, rest, &torso_def, 1);

    if (rc == 0)
        rc = build_head(m, f);
    if (rc == 0)
        rc = build_side(m, s, rest, f, false);
    if (rc == 0)
        rc = build_side(m, s, rest, f, true);
    return rc;
}

/* --- face morphs ---------------------------------------------------------- */

/* A morph's offset for a vertex at q, given in the left half of the face
 * (the caller mirrors); `part` says what the vertex belongs to. */
typedef void (*morph_fn)(const struct face *f, const vec3 q, enum part part, vec3 out);

/* An eyelid vertex re-placed with its lid's edge raised by `up` (upper
 * lid) or `lo` (lower lid) in the middle of the eye, less towards the
 * corners, which stay; the far rim stays too. */
static void lid_slide(const struct face *f, const vec3 q, enum part part, float up, float lo, vec3 out)
{
    bool upper = part == PART_LID_UP;
    float rim = upper ? LID_TOP : LID_BOTTOM, edge, to;
    vec3 rel, p;
    float r, u, v;

    glm_vec3_sub((float *)q, (float *)f->eye, rel);
    r = glm_vec3_norm(rel);
    u = atan2f(rel[0], rel[2]);
    v = asinf(glm_clamp(rel[1] / r, -1, 1));
    edge = lid_edge(u, upper);
    to = edge + lid_open(u) * (upper ? up : lo);
    lid_point(f, r, u, rim + (v - rim) * (to - rim) / (edge - rim), p);
    glm_vec3_sub(p, (float *)q, out);
}

/* The upper lid comes down just past the lower lid's edge (it is the
 * outer shell, so it closes in front). */
static void morph_eye_blink(const struct face *f, const vec3 q, enum part part, vec3 out)
{
    if (part == PART_LID_UP)
        lid_slide(f, q, part, LID_LO_EDGE - LID_UP_EDGE - glm_rad(3), 0, out);
}

static void morph_eye_wide(const struct face *f, const vec3 q, enum part part, vec3 out)
{
    if (part == PART_LID_UP || part == PART_LID_LO)
        lid_slide(f, q, part, glm_rad(18), glm_rad(-6), out);
}

static void morph_eye_squint(const struct face *f, const vec3 q, enum part part, vec3 out)
{
    if (part == PART_LID_UP || part == PART_LID_LO)
        lid_slide(f, q, part, glm_rad(-6), glm_rad(16), out);
    else if (part == PART_HEAD)
        glm_vec3_scale((vec3){0, 0.002f, 0.001f}, bump(q[0], q[1], f->eye[0], f->eye[1] - 0.016f, 0.02f, 0.01f),
                       out);
}

/* Brows move as a soft patch of skin; dy > 0 raises. */
static void brow_patch(const struct face *f, const vec3 q, float cx, vec3 dir, vec3 out)
{
    glm_vec3_scale(dir, bump(q[0], q[1], cx, f->eye[1] + 0.025f, 0.028f, 0.022f), out);
}

static void morph_brow_inner_up(const struct face *f, const vec3 q, enum part part, vec3 out)
{
    if (part == PART_HEAD)
        brow_patch(f, q, 0.012f, (vec3){0, 0.007f, 0.001f}, out);
}

static void morph_brow_down(const struct face *f, const vec3 q, enum part part, vec3 out)
{
    if (part == PART_HEAD)
        brow_patch(f, q, f->eye[0], (vec3){-0.002f, -0.006f, -0.001f}, out);
}

static void morph_brow_outer_up(const struct face *f, const vec3 q, enum part part, vec3 out)
{
    if (part == PART_HEAD)
        brow_patch(f, q, f->eye[0] + 0.02f, (vec3){0, 0.007f, 0}, out);
}

/* The lower face turns about the jaw hinge; the dark band between the
 * lips stretches into the open mouth. */
static void morph_jaw_open(const struct face *f, const vec3 q, enum part part, vec3 out)
{
    vec3 rel;

    if (part != PART_HEAD)
        return;
    glm_vec3_sub((float *)q, (float *)f->jaw_pivot, rel);
    glm_vec3_rotate(rel, glm_rad(13), GLM_XUP);
    glm_vec3_add(rel, (float *)f->jaw_pivot, rel);
    glm_vec3_sub(rel, (float *)q, out);
    glm_vec3_scale(out, jaw_mask(f, q), out);
}

/* The mouth corner patch for smiles and frowns. */
static void corner_patch(const struct face *f, const vec3 q, vec3 dir, vec3 out)
{
    glm_vec3_scale(dir, bump(q[0], q[1], 0.024f, f->mouth_y, 0.022f, 0.02f), out);
}

static void morph_mouth_smile(const struct face *f, const vec3 q, enum part part, vec3 out)
{
    if (part == PART_HEAD)
        corner_patch(f, q, (vec3){0.004f, 0.006f, -0.003f}, out);
}

static void morph_mouth_frown(const struct face *f, const vec3 q, enum part part, vec3 out)
{
    if (part == PART_HEAD)
        corner_patch(f, q, (vec3){0.001f, -0.006f, 0}, out);
}

/* Lips gather towards the centre by `gather`, push forward by `fwd` and
 * part by `open` (negative presses them together). */
static void lips_patch(const struct face *f, const vec3 q, float gather, float open, float fwd, vec3 out)
{
    float w = bump(q[0], q[1], 0, f->mouth_y, 0.036f, 0.024f);
    float sep = glm_clamp((q[1] - f->mouth_y) / 0.004f, -1, 1);

    glm_vec3_scale((vec3){-gather * q[0], open * sep, fwd}, w, out);
}

static void morph_mouth_funnel(const struct face *f, const vec3 q, enum part part, vec3 out)
{
    if (part == PART_HEAD)
        lips_patch(f, q, 0.25f, 0.003f, 0.007f, out);
}

static void morph_mouth_pucker(const struct face *f, const vec3 q, enum part part, vec3 out)
{
    if (part == PART_HEAD)
        lips_patch(f, q, 0.4f, -0.0015f, 0.011f, out);
}

static void morph_mouth_close(const struct face *f, const vec3 q, enum part part, vec3 out)
{
    if (part == PART_HEAD)
        lips_patch(f, q, 0, -0.003f, 0, out);
}

static void morph_cheek_puff(const struct face *f, const vec3 q, enum part part, vec3 out)
{
    vec3 n;

    if (part != PART_HEAD || q[2] < f->centre[2])
        return;
    glm_vec3_sub((float *)q, (float *)f->centre, n);
    n[1] = 0;
    glm_vec3_normalize(n);
    glm_vec3_scale(n, 0.012f * bump(q[0], q[1], 0.046f, f->mouth_y + 0.01f, 0.03f, 0.03f), out);
}

static void morph_cheek_squint(const struct face *f, const vec3 q, enum part part, vec3 out)
{
    if (part == PART_HEAD)
        glm_vec3_scale((vec3){0, 0.004f, 0.002f}, bump(q[0], q[1], 0.045f, f->eye[1] - 0.027f, 0.024f, 0.018f),
                       out);
}

/* side +1: the avatar's left (+x), -1: right, 0: both halves alike. */
static const struct morph {
    const char *name;
    morph_fn fn;
    float side;
} morphs[] = {
    {"browInnerUp", morph_brow_inner_up, 0},  {"browDownLeft", morph_brow_down, 1},
    {"browDownRight", morph_brow_down, -1},   {"browOuterUpLeft", morph_brow_outer_up, 1},
    {"browOuterUpRight", morph_brow_outer_up, -1}, {"eyeBlinkLeft", morph_eye_blink, 1},
    {"eyeBlinkRight", morph_eye_blink, -1},   {"eyeWideLeft", morph_eye_wide, 1},
    {"eyeWideRight", morph_eye_wide, -1},     {"eyeSquintLeft", morph_eye_squint, 1},
    {"eyeSquintRight", morph_eye_squint, -1}, {"jawOpen", morph_jaw_open, 0},
    {"mouthSmileLeft", morph_mouth_smile, 1}, {"mouthSmileRight", morph_mouth_smile, -1},
    {"mouthFrownLeft", morph_mouth_frown, 1}, {"mouthFrownRight", morph_mouth_frown, -1},
    {"mouthFunnel", morph_mouth_funnel, 0},   {"mouthPucker", morph_mouth_pucker, 0},
    {"mouthClose", morph_mouth_close, 0},     {"cheekPuff", morph_cheek_puff, 0},
    {"cheekSquintLeft", morph_cheek_squint, 1}, {"cheekSquintRight", morph_cheek_squint, -1},
};

/* One morph's offset for vertex p: evaluated in the left half-face and
 * mirrored back; one-sided morphs fade out across the midline. */
static void morph_delta(const struct morph *mo, const struct face *f, const float *p, enum part part, float *out)
{
    float sx = mo->side != 0 ? mo->side : (p[0] < 0 ? -1.0f : 1.0f);
    vec3 q = {p[0] * sx, p[1], p[2]}, d = {0, 0, 0};

    if (part == PART_BODY || part == PART_EYE)
        return;
    mo->fn(f, q, part, d);
    d[0] *= sx;
    /* Face patches are drawn in x and y; keep them off the back of the head. */
    if (part == PART_HEAD)
        glm_vec3_scale(d, glm_smoothstep(f->centre[2] - 0.01f, f->centre[2] + 0.03f, q[2]), d);
    if (mo->side != 0)
        glm_vec3_scale(d, glm_smoothstep(-0.003f, 0.003f, q[0]), d);
    glm_vec3_copy(d, out);
}

/* Fills the builder's morph arrays (owned by it until loft_release).
 * Returns 0 or -ENOMEM. */
static int build_morphs(struct loft *m, const struct face *f)
{
    struct mesh *o = &m->out;

    o->morph_names = calloc(N(morphs), sizeof(*o->morph_names));
    o->morph_pos = calloc((size_t)N(morphs) * 3 * o->nverts, sizeof(float));
    if (!o->morph_names || !o->morph_pos)
        return -ENOMEM;
    o->nmorphs = N(morphs);
    for (int k = 0; k < N(morphs); k++) {
        float *tm = &o->morph_pos[(size_t)k * 3 * o->nverts];

        snprintf(o->morph_names[k], MESH_MORPH_NAME_MAX, "%s", morphs[k].name);
        for (uint32_t i = 0; i < o->nverts; i++)
            morph_delta(&morphs[k], f, &o->pos[3 * i], (enum part)m->part[i], &tm[3 * i]);
    }
    return 0;
}

const char *avatar_morph_segment(const char *name)
{
    static const struct {
        const char *prefix, *segment;
    } seg[] = {{"brow", "brows"}, {"eye", "eyes"}, {"mouth", "mouth"}, {"jaw", "mouth"}, {"cheek", "cheeks"}};

    if (!name)
        return NULL;
    for (int i = 0; i < N(seg); i++)
        if (strncmp(name, seg[i].prefix, strlen(seg[i].prefix)) == 0)
            return seg[i].segment;
    return NULL;
}

/* --- capsules ------------------------------------------------------------- */

static int cmp_float(const void *a, const void *b)
{
    float x = *(const float *)a, y = *(const float *)b;

    return (x > y) - (x < y);
}

/* Distance from p to the segment a..b. */
static float segment_distance(const vec3 a, const vec3 b, const float *p)
{
    vec3 ab, ap;
    float len2, t;

    glm_vec3_sub((float *)b, (float *)a, ab);
    glm_vec3_sub((float *)p, (float *)a, ap);
    len2 = glm_vec3_norm2(ab);
    t = len2 > 0 ? glm_clamp(glm_vec3_dot(ap, ab) / len2, 0, 1) : 0;
    glm_vec3_muladds(ab, -t, ap);
    return glm_vec3_norm(ap);
}

int avatar_fit_capsules(struct avatar *a)
{
    const struct mesh *o = &a->mesh;
    float *d = malloc(sizeof(float) * (o->nverts ? o->nverts : 1));
    vec3 rest[SKEL_MAX_BONES];

    if (!d)
        return -ENOMEM;
    skel_rest_positions(&a->skel, rest);
    for (int b = 0; b < a->skel.n; b++) {
        uint32_t n = 0;
        vec3 end;

        glm_vec3_add((float *)rest[b], a->skel.bones[b].tail, end);
        for (uint32_t i = 0; i < o->nverts; i++)
            if (o->joints[4 * i] == b && o->weights[4 * i] >= 0.5f)
                d[n++] = segment_distance(rest[b], end, &o->pos[3 * i]);
        qsort(d, n, sizeof(float), cmp_float);
        a->capsule_radius[b] = n ? d[(n * 4) / 5] : 0.0f;
    }
    free(d);
    return 0;
}

/* --- public --------------------------------------------------------------- */

int avatar_generate(struct avatar *a)
{
    vec3 rest[SKEL_MAX_BONES];
    struct face f;
    struct loft m;
    int rc;

    memset(a, 0, sizeof(*a));
    loft_init(&m);
    snprintf(a->id, sizeof(a->id), "default");
    snprintf(a->name, sizeof(a->name), "Zhest default");
    rc = skel_default(&a->skel);
    if (rc < 0)
        goto fail;
    skel_rest_positions(&a->skel, rest);
    mirror_map(&m, &a->skel);
    rc = face_setup(&a->skel, rest, &f);
    if (rc == 0)
        rc = build_body(&m, &a->skel, &f, rest);
    if (rc < 0)
        goto fail;
    loft_normals(&m);
    rc = build_morphs(&m, &f);
    if (rc == 0)
        rc = loft_release(&m, &a->mesh);
    if (rc == 0)
        rc = avatar_fit_capsules(a);
    if (rc < 0)
        goto fail;
    return 0;
fail:
    loft_free(&m);
    avatar_free(a);
    return rc;
}

/* --- the built-in avatars -------------------------------------------------- */

/* How a built-in avatar differs from the default: the scale of the whole
 * figure, and on top of it of the arms (upper arm and forearm), the hands
 * (hand and fingers) and the head. */
static const struct builtin {
    const char *id, *name;
    float body, arm, hand, head;
} builtins[AVATAR_BUILTIN_N] = {
    {"default", "Zhest default", 1.0f, 1.0f, 1.0f, 1.0f},
    /* About 1.53 m, with short arms, small hands and a larger head for
     * its height: reach and contacts differ from the default's. */
    {"compact", "Zhest compact", 0.9f, 0.92f, 0.84f, 1.06f},
};

static float bone_scale(const struct builtin *p, const char *name)
{
    float k = p->body;

    if (strstr(name, "UpperArm") || strstr(name, "LowerArm"))
        k *= p->arm;
    else if (strstr(name, "Hand") || strstr(name, "Thumb") || strstr(name, "Index") ||
             strstr(name, "Middle") || strstr(name, "Ring") || strstr(name, "Little"))
        k *= p->hand;
    else if (strcmp(name, "head") == 0 || strcmp(name, "jaw") == 0 || strstr(name, "Eye"))
        k *= p->head;
    return k;
}

/* Gives avatar a the proportions p: each bone's part of the figure (its
 * tail, its children's offsets, the skin bound to it) scaled by its own
 * factor about its start, the start carried by its parent's. Skin blended
 * across a joint blends the two scalings, so the figure stays whole. */
static void reproportion(struct avatar *a, const struct builtin *p)
{
    struct mesh *m = &a->mesh;
    vec3 old[SKEL_MAX_BONES], now[SKEL_MAX_BONES];
    float k[SKEL_MAX_BONES];

    skel_rest_positions(&a->skel, old);
    for (int b = 0; b < a->skel.n; b++) {
        struct skel_bone *bone = &a->skel.bones[b];

        k[b] = bone_scale(p, bone->name);
        glm_vec3_scale(bone->offset, bone->parent >= 0 ? k[bone->parent] : k[b], bone->offset);
        glm_vec3_scale(bone->tail, k[b], bone->tail);
    }
    skel_rest_positions(&a->skel, now);
    for (uint32_t i = 0; i < m->nverts; i++) {
        vec3 v = {0, 0, 0}, off;
        float s = 0.0f;

        for (int j = 0; j < MESH_INFLUENCES; j++) {
            int b = m->joints[4 * i + j];
            float w = m->weights[4 * i + j];

            if (w <= 0.0f)
                continue;
            glm_vec3_sub(&m->pos[3 * i], old[b], off);
            glm_vec3_scale(off, k[b], off);
            glm_vec3_add(off, now[b], off);
            glm_vec3_muladds(off, w, v);
            s += w * k[b];
        }
        glm_vec3_copy(v, &m->pos[3 * i]);
        for (int t = 0; t < m->nmorphs; t++)
            glm_vec3_scale(&m->morph_pos[((size_t)t * m->nverts + i) * 3], s,
                           &m->morph_pos[((size_t)t * m->nverts + i) * 3]);
    }
}

const char *avatar_builtin_id(int i)
{
    return i >= 0 && i < AVATAR_BUILTIN_N ? builtins[i].id : NULL;
}

int avatar_builtin(int i, struct avatar *a)
{
    int rc;

    if (i < 0 || i >= AVATAR_BUILTIN_N)
        return -EINVAL;
    rc = avatar_generate(a);
    if (rc < 0 || i == 0)
        return rc;
    snprintf(a->id, sizeof(a->id), "%s", builtins[i].id);
    snprintf(a->name, sizeof(a->name), "%s", builtins[i].name);
    reproportion(a, &builtins[i]);
    rc = avatar_fit_capsules(a);
    if (rc < 0)
        avatar_free(a);
    return rc;
}

void avatar_free(struct avatar *a)
{
    mesh_free(&a->mesh);
    memset(a, 0, sizeof(*a));
}
