#include "engine/synth.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine/body.h"
#include "engine/hand.h"
#include "engine/collide.h"
#include "engine/ik.h"
#include "engine/movement.h"
#include "engine/rom.h"

#define HAND_SPEED 0.7f       /* m/s of the hand between two phases */
#define MIN_BETWEEN 5         /* frames between two phases, at least */
#define TURN_STEP 15.0f       /* degrees a bone turns in a frame between two phases, at most */
#define MOVE_TURN 18.0f       /* degrees a bone turns or an angle changes in a frame of a movement, at most */
#define STATIC_HOLD 0.5f      /* s a phase without movement or hold is shown */
#define END_HOLD 0.2f         /* s held at the end of a movement, at least */
#define CITATION_MIN 0.8f     /* s a sign alone lasts at least */
#define WRIST_SHARE 0.78f     /* of each wrist limit the arms' IK may use */
#define SHOULDER_OUT 0.05f    /* m from the front of the shoulder out to over its joint */
#define FACE_DISTANCE 0.07f   /* m in front of the face without contact */
#define TORSO_DISTANCE 0.25f  /* m in front of the torso without contact */
#define APART 0.09f           /* m between two hands that do not touch */
#define REACH_SLACK 0.02f     /* m a target may be missed before it is refused */
#define PULL_TRIES 3          /* times a target beyond reach is pulled towards the shoulder */
#define LEAN_STEPS 4          /* shares of the trunk's ranges a contact out of reach tries */
#define MAX_SECONDS 30.0f
#define WRIST_CYCLE 0.45f     /* s per cycle of a wrist movement */
#define PLAY_ROUNDS 2.0f      /* finger play: rounds of the four fingers per repetition */
#define PLAY_MCP 35.0f        /* ... each bends its knuckle this far (degrees) at most, */
#define PLAY_PIP 25.0f        /* ... its middle joint this far */
#define PLAY_EASE 0.15f       /* ... growing from the key state over this share of it, and back */

/* Which point of the hand makes the contact or is placed: the palm's skin,
 * the back, the index or little finger side, the heel of the hand, the
 * middle of the hand, the tip of the finger furthest out, or the tip of one
 * finger (TOUCH_TIP + enum phon_finger). */
enum touch {
    TOUCH_NEAREST,
    TOUCH_PALM,
    TOUCH_BACK,
    TOUCH_RADIAL,
    TOUCH_ULNAR,
    TOUCH_HEEL,
    TOUCH_CENTRE,
    TOUCH_TIPS,
    TOUCH_TIP,
    TOUCH_N = TOUCH_TIP + FINGER_N
};

#define PALM_SKIN 0.018f  /* m from the hand bone to the skin of palm and back */
#define EDGE_SKIN 0.012f  /* m from a knuckle to the skin of the hand's side */
#define TIP_SKIN 0.007f   /* m from a finger bone's end to the skin of its tip */

/* One hand of one phase, ready for IK. */
struct placed {
    int side;           /* enum hand_side */
    struct desc_hand h; /* after mirroring and relations */
    vec3 palm, fingers; /* world unit vectors */
    int touch;          /* enum touch */
    vec3 target;        /* world target of point */
    vec3 site;          /* the site on the skin that the hand is to be seen at */
    int settle;         /* 1: its place is measured on its skin and corrected */
    vec3 point;         /* in the hand bone's frame */
    vec3 normal;        /* the body's outward normal at the site */
    mat4 rot;
};

#define CLEAR_TRIES 6       /* push-outs of a contact whose hand sinks into the body */
#define CLEARANCE 0.01f     /* m between the body and a hand that does not touch it */
#define WRIST_ROOM 0.02f    /* m more for a hand that nods or wags its wrist */
#define SINK_ALLOWED 0.002f /* m a contact may press in or stay short of the skin */
#define ORIENT_OK 8.0f      /* degrees off the asked orientation a hand in the air may be */
#define MOVE_COST 40.0f     /* degrees of orientation worth a metre's move of its target */
#define PAIR_OUT 0.06f      /* m further out two hands that touch are moved at most: further
                             * out both arms stretch, and the way to them swings wide */
#define SIDE_MARGIN 0.06f   /* m from the midline a hand on one side stays at least */
#define SIDE_OUTER 0.30f    /* m from the midline a hand on one side stays at most */
#define CENTRE_BAND 0.08f   /* m from the midline a hand at the centre stays at most */
#define TILT_SINK 0.006f    /* m a contact's skin may sink before a tilt is sought */
#define SINK_COST 2000.0f   /* degrees of tilt worth a metre's sink past that */
#define TOUCH_BAND 0.005f   /* m past the nearest point that skin still touches */
#define SETTLE_TRIES 2      /* corrections of a hand's place as seen on its skin */
#define SETTLE_OK 0.01f     /* m a hand's place may be off as seen */
#define SETTLE_GAP 0.003f   /* m from the skin a settled contact still touches */
#define SETTLE_TURN 5.0f    /* degrees of orientation a settled place may lose */
#define FIT_SAMPLES 8       /* points of a movement tried for reach and room */
#define FIT_TRIES 3         /* moves of a key state that its movement does not fit */
#define FIT_MARGIN 0.01f    /* m more than a movement lacks: a stretched arm is not straight */

/* The skin of one hand: the vertices its bones carry most. */
struct hand_skin {
    uint32_t *verts;
    int n;
};

struct synth {
    const struct desc *d;
    const struct collide_body *cb;
    const struct avatar *a;
    const struct skel *s;
    struct desc_error *err;
    struct body_grid *grid;      /* made with the first key state */
    unsigned char wraps[SKEL_MAX_BONES * 3]; /* 1: the angle has no range, go the short way */
    struct hand_skin skin[2];    /* by enum hand_side */
    struct collide_solids solids; /* the body as the pose being solved stands */
    struct ik_body arm_body[2];   /* by enum hand_side: what each arm keeps out of, the solids */
    vec3 rest[SKEL_MAX_BONES];
    float face[4];               /* the face's front: half-width, lowest and highest, depth */
    float chin;                  /* the chin's height */
    int nchan;
    int nframes, cap;
    float *frames; /* cap * nchan */
    float *morphs; /* cap * nmorphs */
    int nmorphs;
};

/* --- frames --- */

static float *frame_add(struct synth *sy)
{
    if (sy->nframes == sy->cap) {
        int cap = sy->cap ? 2 * sy->cap : 64;
        float *f = realloc(sy->frames, sizeof(float) * (size_t)cap * (size_t)sy->nchan);
        float *w;

        if (!f)
            return NULL;
        sy->frames = f;
        w = realloc(sy->morphs, sizeof(float) * (size_t)cap * (size_t)(sy->nmorphs ? sy->nmorphs : 1));
        if (!w)
            return NULL;
        sy->morphs = w;
        sy->cap = cap;
    }
    return &sy->frames[(size_t)sy->nframes++ * (size_t)sy->nchan];
}

static int push(struct synth *sy, const float *pose, const float *face)
{
    float *f = frame_add(sy);

    if (!f)
        return -ENOMEM;
    memcpy(f, pose, sizeof(float) * (size_t)sy->nchan);
    memcpy(&sy->morphs[(size_t)(sy->nframes - 1) * (size_t)sy->nmorphs], face,
           sizeof(float) * (size_t)sy->nmorphs);
    return 0;
}

static float ease(float t)
{
    return 0.5f - 0.5f * cosf(GLM_PIf * t);
}

/* Eases from the last frame to (pose, face) over k frames, the last of
 * which is (pose, face). */
static int push_between(struct synth *sy, const float *pose, const float *face, int k, float *tmp,
                        float *tmpface)
{
    float last[SKEL_MAX_BONES * 3], flast[MOTION_MAX_MORPHS];

    memcpy(last, &sy->frames[(size_t)(sy->nframes - 1) * (size_t)sy->nchan],
           sizeof(float) * (size_t)sy->nchan);
    memcpy(flast, &sy->morphs[(size_t)(sy->nframes - 1) * (size_t)sy->nmorphs],
           sizeof(float) * (size_t)sy->nmorphs);
    for (int i = 1; i <= k; i++) {
        float t = ease((float)i / (float)k);
        int rc;

        /* A joint with a range goes straight between two angles inside it
         * (so it stays inside); one without goes the short way round. */
        for (int c = 0; c < sy->nchan; c++)
            motion_lerp(1, &last[c], &pose[c], t, sy->wraps[c], &tmp[c]);
        motion_lerp(sy->nmorphs, flast, face, t, 0, tmpface);
        rc = push(sy, tmp, tmpface);
        if (rc < 0)
            return rc;
    }
    return 0;
}

/* --- placing the hands --- */

static int mirror_side(int side)
{
    return side == SIDE_LEFT ? SIDE_RIGHT : side == SIDE_RIGHT ? SIDE_LEFT : side;
}

static int mirror_axis(int axis, int left, int right)
{
    return axis == left ? right : axis == right ? left : axis;
}

/* The other hand when the phase leaves it out: the dominant's mirror image. */
static void mirror_hand(const struct desc_hand *in, struct desc_hand *out)
{
    *out = *in;
    out->palm = mirror_axis(in->palm, PALM_LEFT, PALM_RIGHT);
    out->fingers = mirror_axis(in->fingers, DIR_LEFT, DIR_RIGHT);
    out->side = mirror_side(in->side);
}

/* A two-handed relation: both palms (or finger directions), whether the
 * hands touch, where, and whether they stack vertically. */
struct relation {
    int dom, other; /* enum phon_palm or phon_direction */
    int touching;
    int touch;      /* enum touch */
    int vertical;   /* 1: the dominant above the other; 0: side by side */
};

static const struct relation palm_relations[PREL_N] = {
    [PREL_FACING_HORIZONTAL] = {PALM_LEFT, PALM_RIGHT, 0, TOUCH_PALM, 0},
    [PREL_UP_DOWN_STACKED] = {PALM_DOWN, PALM_UP, 0, TOUCH_PALM, 1},
    [PREL_FACING_VERTICAL_PADS] = {PALM_LEFT, PALM_RIGHT, 1, TOUCH_TIPS, 0},
    [PREL_UP_BACKS_TOUCHING] = {PALM_UP, PALM_UP, 1, TOUCH_BACK, 1},
    [PREL_BOTH_SELF_APART] = {PALM_SELF, PALM_SELF, 0, TOUCH_CENTRE, 0},
    [PREL_FACING_TOUCHING] = {PALM_LEFT, PALM_RIGHT, 1, TOUCH_PALM, 0},
    [PREL_UP_DOWN_TOUCHING] = {PALM_DOWN, PALM_UP, 1, TOUCH_PALM, 1},
    [PREL_DOWN_INDEX_SIDES] = {PALM_DOWN, PALM_DOWN, 1, TOUCH_RADIAL, 0},
    [PREL_AWAY_INDEX_SIDES] = {PALM_AWAY, PALM_AWAY, 1, TOUCH_RADIAL, 0},
};

static const struct relation finger_relations[DREL_N] = {
    [DREL_TOWARDS_H_TOUCHING] = {DIR_LEFT, DIR_RIGHT, 1, TOUCH_TIPS, 0},
    [DREL_TOWARDS_H_APART] = {DIR_LEFT, DIR_RIGHT, 0, TOUCH_TIPS, 0},
    [DREL_TOWARDS_V_APART] = {DIR_DOWN, DIR_UP, 0, TOUCH_TIPS, 1},
    [DREL_TOWARDS_V_TOUCHING] = {DIR_DOWN, DIR_UP, 1, TOUCH_TIPS, 1},
    [DREL_OPPOSITE_H_TOUCHING] = {DIR_RIGHT, DIR_LEFT, 1, TOUCH_HEEL, 0},
    [DREL_OPPOSITE_H_APART] = {DIR_RIGHT, DIR_LEFT, 0, TOUCH_HEEL, 0},
};

/* The names of the finger bones that end at each fingertip. */
static const char *const tip_bone[FINGER_N] = {"ThumbDistal", "IndexDistal", "MiddleDistal",
                                               "RingDistal", "LittleDistal"};

/* The skin at the tip of finger f, in the hand bone's frame (inv). */
static void fingertip(const struct skel *s, const mat4 *g, const mat4 inv, const char *pre, int f,
                      vec3 out)
{
    char name[SKEL_NAME_MAX];
    vec3 a, e, dir;
    int b;

    snprintf(name, sizeof(name), "%s%s", pre, tip_bone[f]);
    b = skel_find(s, name);
    skel_bone_start(g, b, a);
    skel_bone_end(s, g, b, e);
    glm_vec3_sub(e, a, dir);
    glm_vec3_normalize(dir);
    glm_vec3_muladds(dir, TIP_SKIN, e);
    glm_mat4_mulv3((vec4 *)inv, e, 1.0f, out);
}

/* The start of bone `bone` of this hand, in the hand bone's frame. */
static void knuckle(const struct skel *s, const mat4 *g, const mat4 inv, const char *pre,
                    const char *bone, vec3 out)
{
    char name[SKEL_NAME_MAX];
    vec3 q;

    snprintf(name, sizeof(name), "%s%s", pre, bone);
    skel_bone_start(g, skel_find(s, name), q);
    glm_mat4_mulv3((vec4 *)inv, q, 1.0f, out);
}

/* The point `touch` of a posed hand, in the hand bone's frame. */
static void touch_point(const struct skel *s, const mat4 *g, int side, int touch, vec3 out)
{
    const char *pre = side == HAND_LEFT ? "left" : "right";
    float fx = side == HAND_LEFT ? 1.0f : -1.0f; /* the finger axis is +-X */
    char name[SKEL_NAME_MAX];
    mat4 inv;

    snprintf(name, sizeof(name), "%sHand", pre);
    glm_mat4_inv((vec4 *)g[skel_find(s, name)], inv);
    if (touch >= TOUCH_TIP) {
        fingertip(s, g, inv, pre, touch - TOUCH_TIP, out);
    } else if (touch == TOUCH_TIPS) {
        /* The fingertip furthest out along the hand's axis. */
        float best = -INFINITY;

        for (int f = FINGER_INDEX; f < FINGER_N; f++) {
            vec3 p;

            fingertip(s, g, inv, pre, f, p);
            if (fx * p[0] > best) {
                best = fx * p[0];
                glm_vec3_copy(p, out);
            }
        }
    } else if (touch == TOUCH_RADIAL || touch == TOUCH_ULNAR) {
        knuckle(s, g, inv, pre, touch == TOUCH_RADIAL ? "IndexProximal" : "LittleProximal", out);
        out[2] += touch == TOUCH_RADIAL ? EDGE_SKIN : -EDGE_SKIN;
    } else {
        /* Palm, back, heel and centre lie on the hand's axis. */
        out[0] = fx * (touch == TOUCH_HEEL ? 0.015f : 0.05f);
        out[1] = touch == TOUCH_PALM || touch == TOUCH_HEEL ? -PALM_SKIN
                 : touch == TOUCH_BACK                       ? PALM_SKIN
                                                             : 0.0f;
        out[2] = 0.0f;
    }
}

/* For contact with the body: of the hand's skin points, the one nearest
 * the body (furthest against the outward normal), so that the rest of the
 * hand stays out of it. */
static int nearest_touch(const struct skel *s, const mat4 *g, const struct placed *p,
                         const vec3 normal, int face)
{
    float best = INFINITY;
    int touch = TOUCH_PALM;
    vec3 n;

    /* The face is met from in front: the skin's slope under the lips and
     * the chin would make a fingertip pointing up the nearest point, and
     * the hand would hang below the face with the wrist in the chest. */
    glm_vec3_copy((float *)normal, n);
    if (face) {
        n[1] = 0.0f;
        if (glm_vec3_norm2(n) < 1e-6f)
            glm_vec3_copy((vec3){0, 0, 1}, n);
        glm_vec3_normalize(n);
    }

    for (int t = TOUCH_PALM; t < TOUCH_N; t++) {
        vec3 local, world;
        float d;

        if (t == TOUCH_CENTRE || t == TOUCH_TIPS)
            continue;
        touch_point(s, g, p->side, t, local);
        glm_mat4_mulv3((vec4 *)p->rot, local, 0.0f, world);
        d = glm_vec3_dot(world, n);
        if (d < best - 1e-4f) {
            best = d;
            touch = t;
        }
    }
    return touch;
}

static int is_face_level(int level)
{
    return level >= LEVEL_ABOVE_HEAD && level <= LEVEL_UNDER_CHIN;
}

/* The hands of phase p: mirrored or given, with the relations applied. */
static int hands_of(struct synth *sy, int pi, struct placed out[2], int *nhands)
{
    const struct desc_phase *ph = &sy->d->phase[pi];
    char field[DESC_FIELD_MAX];

    *nhands = sy->d->hands;
    memset(out, 0, sizeof(struct placed) * 2);
    out[0].side = HAND_RIGHT;
    out[0].h = ph->hand[0];
    out[1].side = HAND_LEFT;
    if (ph->other_given)
        out[1].h = ph->hand[1];
    else
        mirror_hand(&ph->hand[0], &out[1].h);
    for (int i = 0; i < 2; i++)
        out[i].touch = out[i].h.contact ? TOUCH_NEAREST : TOUCH_CENTRE;
    if (ph->relation >= 0) {
        const struct relation *r = &palm_relations[ph->relation];

        out[0].h.palm = r->dom;
        out[1].h.palm = r->other;
    }
    if (ph->finger_relation >= 0) {
        const struct relation *r = &finger_relations[ph->finger_relation];

        out[0].h.fingers = r->dom;
        out[1].h.fingers = r->other;
    }
    for (int i = 0; i < *nhands; i++) {
        phon_palm_axis(out[i].h.palm, out[i].palm);
        phon_direction_axis(out[i].h.fingers, out[i].fingers);
        if (hand_orientation(out[i].side, out[i].palm, out[i].fingers, out[i].rot) < 0) {
            snprintf(field, sizeof(field), "phases[%d].%s", pi,
                     ph->relation >= 0 ? "relation" : "finger_relation");
            return desc_fail(sy->err, field, "the palm would face the way the fingers point");
        }
    }
    return 0;
}

/* The way a hand in the air is held off its site: level, along the skin's
 * normal with its slope taken out: the skin faces down under the lips and
 * the chin and up over the collarbones and chest, but "in front of the
 * mouth" is at the mouth's height and "30 cm in front of the neck" at the
 * neck's. Above the head and under the chin the normal is kept (up,
 * down). */
static void away_from(const struct body_site *site, int level, vec3 out)
{
    glm_vec3_copy((float *)site->normal, out);
    if (level == LEVEL_ABOVE_HEAD || level == LEVEL_UNDER_CHIN)
        return;
    out[1] = 0.0f;
    if (glm_vec3_norm2(out) < 1e-6f)
        glm_vec3_copy((vec3){0.0f, 0.0f, 1.0f}, out);
    glm_vec3_normalize(out);
}

/* Where each hand goes: on or in front of its body site; two hands at one
 * site sit side by side (or one above the other), touching where a
 * relation says so. */
static int targets_of(struct synth *sy, int pi, struct placed hp[2], int nhands, const mat4 *g)
{
    const struct desc_phase *ph = &sy->d->phase[pi];
    const struct relation *r = ph->relation >= 0 ? &palm_relations[ph->relation]
                               : ph->finger_relation >= 0 ? &finger_relations[ph->finger_relation]
                                                          : NULL;
    struct body_site site[2];
    int shared = nhands == 2 && hp[0].h.level == hp[1].h.level && hp[0].h.side == hp[1].h.side;

    for (int i = 0; i < nhands; i++) {
        struct placed *p = &hp[i];
        float dist = p->h.distance > 0 ? p->h.distance
                     : is_face_level(p->h.level) ? FACE_DISTANCE : TORSO_DISTANCE;

        if (body_site(sy->a, p->h.level, p->h.side, &site[i]) < 0) {
            char field[DESC_FIELD_MAX];

            snprintf(field, sizeof(field), "phases[%d].%s.location", pi, i ? "other" : "dominant");
            return desc_fail(sy->err, field, "this avatar has no body surface there");
        }
        if (r && shared)
            p->touch = r->touch;
        else if (p->touch == TOUCH_NEAREST)
            p->touch = nearest_touch(sy->s, g, p, site[i].normal, is_face_level(p->h.level));
        touch_point(sy->s, g, p->side, p->touch, p->point);
        glm_vec3_copy(site[i].point, p->target);
        glm_vec3_copy(site[i].point, p->site);
        p->site[1] = site[i].seen_y;
        /* of two hands only the first is settled, and not at a site it
         * shares: the second arm keeps out of the first as it stands, and
         * two at one site are left where their relation puts them */
        p->settle = nhands == 1 || (i == 0 && !shared);
        glm_vec3_copy(site[i].normal, p->normal);
        if (!p->h.contact) {
            vec3 out;

            away_from(&site[i], p->h.level, out);
            glm_vec3_muladds(out, dist, p->target);
            /* the site is the front of the shoulder, where a contact
             * lands; a hand in the air is held at the shoulder's top, out
             * over its joint, beside the face (fingerspelling) rather than
             * before it */
            if (p->h.level == LEVEL_NECK_SHOULDERS) {
                p->target[1] += site[i].seen_y - site[i].point[1];
                p->target[0] += p->h.side == SIDE_LEFT ? SHOULDER_OUT
                                : p->h.side == SIDE_RIGHT ? -SHOULDER_OUT : 0.0f;
            }
        }
    }
    if (shared) {
        /* Side by side across the midline, or stacked; touching points meet. */
        float gap = r && r->touching ? 0.0f : APART;
        int axis = r && r->vertical ? 1 : 0;
        float sign = axis == 1 ? 1.0f : -1.0f; /* the dominant (right) hand goes to -X or up */

        hp[0].target[axis] += sign * gap / 2;
        hp[1].target[axis] -= sign * gap / 2;
        hp[0].site[axis] += sign * gap / 2;
        hp[1].site[axis] -= sign * gap / 2;
    }
    return 0;
}

/* Whether phase pi's two hands touch each other where targets_of put them
 * (a touching relation, both at one site): their targets then move
 * together or not at all. */
static int hands_touch(const struct synth *sy, int pi, const struct placed hp[2], int nhands)
{
    const struct desc_phase *ph = &sy->d->phase[pi];
    const struct relation *r = ph->relation >= 0 ? &palm_relations[ph->relation]
                               : ph->finger_relation >= 0 ? &finger_relations[ph->finger_relation]
                                                          : NULL;

    return nhands == 2 && r && r->touching && hp[0].h.level == hp[1].h.level && hp[0].h.side == hp[1].h.side;
}

/* The world position of the start of hand side's upper arm in pose. */
static void shoulder_of(const struct skel *s, int side, const float *pose, vec3 out)
{
    mat4 g[SKEL_MAX_BONES];

    skel_fk(s, pose, g);
    skel_bone_start(g, skel_find(s, side == HAND_LEFT ? "leftUpperArm" : "rightUpperArm"), out);
}

/* Brings hand p's point to t, the arm kept out of the solids. A hand in
 * the air whose target lies beyond the arm's reach stops short, towards
 * the shoulder, as a signer's stretched arm does. Returns ik_arm's code;
 * *miss the distance left. */
static int reach(struct synth *sy, const struct placed *p, const vec3 target, float *pose, float *miss)
{
    vec3 t, sh, in;
    int rc;

    glm_vec3_copy((float *)target, t);
    rc = ik_arm(sy->s, p->side, t, p->rot, p->point, &sy->arm_body[p->side], pose, miss);
    for (int k = 0; rc == -ERANGE && !p->h.contact && k < PULL_TRIES && *miss > REACH_SLACK; k++) {
        shoulder_of(sy->s, p->side, pose, sh);
        glm_vec3_sub(sh, t, in);
        /* a hand on one side keeps to it: the right hand at the left
         * thigh comes up and in, not across to the right */
        if (p->h.side != SIDE_CENTRE)
            in[0] = 0.0f;
        glm_vec3_scale_as(in, fminf(*miss + 0.01f, glm_vec3_norm(in) * 0.5f), in);
        glm_vec3_add(t, in, t);
        rc = ik_arm(sy->s, p->side, t, p->rot, p->point, &sy->arm_body[p->side], pose, miss);
    }
    return rc;
}

/* The trunk bones a lean turns, each by the same share of its range. */
static const char *const trunk_bones[] = {"spine", "chest", "upperChest"};

/* Sets the trunk of pose to share t of its ranges: bent forward and
 * turned (twist > 0: towards +y's limit); not sideways, which would swing
 * the other arm out. */
static void set_lean(const struct skel *s, float t, int twist, float *pose)
{
    for (size_t i = 0; i < sizeof(trunk_bones) / sizeof(trunk_bones[0]); i++) {
        int b = skel_find(s, trunk_bones[i]);
        vec3 lo, hi;

        if (b < 0)
            continue;
        rom_range(s, b, lo, hi);
        pose[3 * b + 0] = t * hi[0];
        pose[3 * b + 1] = t * (twist > 0 ? hi[1] : lo[1]);
    }
}

/* A contact beyond the arm's reach as the trunk stands (the right hand on
 * the left thigh) is reached as a signer does: leaning, in LEAN_STEPS
 * growing shares of the trunk's ranges, each time turned the way that
 * brings the shoulder nearer the target. Returns as reach;
 * the pose keeps the lean that reached, or the deepest tried. */
static int lean_to_reach(struct synth *sy, const struct placed *p, const vec3 target, float *pose,
                         float *miss)
{
    mat4 g[SKEL_MAX_BONES];
    int rc = -ERANGE;

    for (int k = 1; k <= LEAN_STEPS && rc == -ERANGE; k++) {
        float t = (float)k / LEAN_STEPS, far[2];

        for (int w = 0; w < 2; w++) {
            vec3 sh;

            set_lean(sy->s, t, w ? 1 : -1, pose);
            shoulder_of(sy->s, p->side, pose, sh);
            far[w] = glm_vec3_distance(sh, (float *)target);
        }
        set_lean(sy->s, t, far[1] < far[0] ? 1 : -1, pose);
        skel_fk(sy->s, pose, g);
        collide_solids_pose(sy->cb, g, &sy->solids);
        rc = reach(sy, p, target, pose, miss);
        if (rc == -ERANGE && *miss <= REACH_SLACK) /* near enough: lean no further */
            rc = 0;
    }
    return rc;
}

/* Brings each hand from `first` on to its target (plus disp), the arms
 * kept out of the body as it stands in pose (and the second out of the
 * first); a contact must be reached, the first hand's leaning the trunk
 * when it has to. */
static int solve_from(struct synth *sy, int pi, struct placed hp[2], int nhands, int first,
                      const vec3 disp[2], float *pose)
{
    mat4 g[SKEL_MAX_BONES];

    skel_fk(sy->s, pose, g);
    collide_solids_pose(sy->cb, g, &sy->solids);
    for (int i = first; i < nhands; i++) {
        vec3 t;
        float miss = 0;
        int rc;

        if (i > 0) {
            /* the second arm keeps out of the first as it now stands */
            skel_fk(sy->s, pose, g);
            collide_solids_add_hand(sy->cb, g, hp[0].side, &sy->solids); /* HAND_LEFT is 0 */
        }
        glm_vec3_add(hp[i].target, (float *)disp[i], t);
        /* a hand held still in the air before the torso takes the nearest
         * orientation its arm allows there. Not one close before the face,
         * whose fingers would turn into it; not one of two hands, which
         * their relation puts against each other and whose places are not
         * settled (settle_hands) to what a turned hand shifts; not a moving
         * one, whose frames turn to the asked orientation. A contact is
         * tilted to fit its site (tilt_contacts), but one hand on the face
         * above the mouth (the right hand on the left cheek or temple:
         * the forearm across, the wrist at its limits) takes the nearest
         * orientation too, which tilts no further than the arm needs; at
         * the mouth and below, a turned hand lays its palm over the mouth
         * and nose */
        sy->arm_body[hp[i].side].nearest = nhands == 1 &&
                                           (hp[i].h.contact ? hp[i].h.level <= LEVEL_CHEEKS
                                                            : !is_face_level(hp[i].h.level) &&
                                                                  !sy->d->phase[pi].has_movement);
        rc = reach(sy, &hp[i], t, pose, &miss);
        sy->arm_body[hp[i].side].nearest = 0;
        /* the second hand's lean would move the first one */
        if (rc == -ERANGE && miss > REACH_SLACK && hp[i].h.contact && i == 0)
            rc = lean_to_reach(sy, &hp[i], t, pose, &miss);
        if ((rc < 0 && rc != -ERANGE) || miss > REACH_SLACK) {
            char field[DESC_FIELD_MAX];

            snprintf(field, sizeof(field), "phases[%d].%s.location", pi, i ? "other" : "dominant");
            return desc_fail(sy->err, field, "out of this avatar's reach (%.0f mm short)",
                             miss * 1000.0f);
        }
    }
    return 0;
}

static int solve_hands(struct synth *sy, int pi, struct placed hp[2], int nhands,
                       const vec3 disp[2], float *pose)
{
    return solve_from(sy, pi, hp, nhands, 0, disp, pose);
}

/* Whether bone b belongs to hand `side`: the hand or one of its fingers. */
static int hand_bone(const struct skel *s, int b, int side)
{
    const char *n = s->bones[b].name, *pre = side == HAND_LEFT ? "left" : "right";
    size_t l = strlen(pre);

    return strncmp(n, pre, l) == 0 &&
           (strcmp(n + l, "Hand") == 0 || strstr(n, "Thumb") || strstr(n, "Index") ||
            strstr(n, "Middle") || strstr(n, "Ring") || strstr(n, "Little"));
}

/* The front of the face, where a hand or forearm hides it: within 80% of
 * the ears' half-width of the midline, from under the chin up to 2 cm
 * over the brows, in front of the chin's depth less 4 cm. */
static int face_box(const struct avatar *a, float box[4], float *chin_y)
{
    struct body_site chin, brows, ear;
    int rc = body_site(a, LEVEL_CHIN, SIDE_CENTRE, &chin);

    if (rc == 0)
        rc = body_site(a, LEVEL_BROWS, SIDE_CENTRE, &brows);
    if (rc == 0)
        rc = body_site(a, LEVEL_EYES_EARS, SIDE_LEFT, &ear);
    if (rc < 0)
        return rc;
    *chin_y = chin.point[1];
    box[0] = 0.8f * ear.point[0];
    box[1] = chin.point[1] - 0.015f; /* the chin's underside, below its front */
    box[2] = brows.point[1] + 0.02f;
    box[3] = chin.point[2] - 0.04f;
    return 0;
}

/* Whether arm `side` in pose hides the face: a point of its forearm or a
 * fingertip inside the face's front (as the head, turned or not, carries
 * it). */
static int hides_face(const struct synth *sy, int side, const float *pose)
{
    static const char *const tips[] = {"IndexDistal", "MiddleDistal", "RingDistal", "LittleDistal"};
    const char *pre = side == HAND_LEFT ? "left" : "right";
    char name[SKEL_NAME_MAX];
    mat4 g[SKEL_MAX_BONES], back;
    vec3 pts[9], el, wr;
    int head = skel_find(sy->s, "head"), n = 0;

    if (head < 0)
        return 0;
    skel_fk(sy->s, pose, g);
    snprintf(name, sizeof(name), "%sLowerArm", pre);
    skel_bone_start(g, skel_find(sy->s, name), el);
    snprintf(name, sizeof(name), "%sHand", pre);
    skel_bone_start(g, skel_find(sy->s, name), wr);
    for (int k = 0; k <= 4; k++)
        glm_vec3_lerp(el, wr, (float)k / 4.0f, pts[n++]);
    for (int f = 0; f < 4; f++) {
        snprintf(name, sizeof(name), "%s%s", pre, tips[f]);
        skel_bone_end(sy->s, g, skel_find(sy->s, name), pts[n++]);
    }
    glm_mat4_inv(g[head], back);
    for (int k = 0; k < n; k++) {
        vec3 q;

        glm_mat4_mulv3(back, pts[k], 1.0f, q);
        glm_vec3_add(q, (float *)sy->rest[head], q);
        if (fabsf(q[0]) < sy->face[0] && q[1] > sy->face[1] && q[1] < sy->face[2] && q[2] > sy->face[3])
            return 1;
    }
    return 0;
}

/* The grid of the body's skin and the hands' vertices, made once. */
static int contact_tools(struct synth *sy)
{
    const struct mesh *m = &sy->a->mesh;
    int rc;

    if (sy->grid)
        return 0;
    rc = body_grid_new(sy->a, &sy->grid);
    for (int side = 0; rc == 0 && side < 2; side++) {
        struct hand_skin *hs = &sy->skin[side];

        hs->verts = malloc(sizeof(uint32_t) * m->nverts);
        if (!hs->verts)
            return -ENOMEM;
        for (uint32_t v = 0; v < m->nverts; v++)
            if (m->weights[4 * v] >= 0.5f && hand_bone(sy->s, m->joints[4 * v], side))
                hs->verts[hs->n++] = v;
    }
    return rc;
}

/* Vertex v of the mesh skinned into the pose of g (linear blend, as the
 * page does). */
static void skin_vertex(const struct synth *sy, const mat4 *g, uint32_t v, vec3 out)
{
    const struct mesh *m = &sy->a->mesh;

    glm_vec3_zero(out);
    for (int j = 0; j < MESH_INFLUENCES; j++) {
        int b = m->joints[4 * v + j];
        vec3 local, t;

        glm_vec3_sub(&m->pos[3 * v], (float *)sy->rest[b], local);
        glm_mat4_mulv3((vec4 *)g[b], local, 1.0f, t);
        glm_vec3_muladds(t, m->weights[4 * v + j], out);
    }
}

/* How deep (negative) the posed hand's skin sinks into the body: its
 * vertices skinned against the body's. */
static float hand_sink(const struct synth *sy, const struct placed *p, const float *pose)
{
    const struct hand_skin *hs = &sy->skin[p->side];
    mat4 g[SKEL_MAX_BONES];
    float deepest = BODY_GRID_REACH;

    skel_fk(sy->s, pose, g);
    for (int i = 0; i < hs->n; i++) {
        vec3 world;

        skin_vertex(sy, g, hs->verts[i], world);
        deepest = fminf(deepest, body_grid_distance(sy->grid, world));
    }
    return deepest;
}

/* A contact made by one point of the hand can leave another inside a
 * curved body (fingers up at the chin go into the face), or the skin short
 * of it: move the hand along the body's normal until its skin just touches.
 * A hand in the air is moved out until it is clear of the body, with room
 * for a nod or wag of the wrist. The arm's IK may answer a small move with
 * a larger one (another elbow), so a step that overshoots halves the next,
 * and the best pose tried is kept. */
static int clear_hands(struct synth *sy, int pi, struct placed hp[2], int nhands, float *pose)
{
    const vec3 zero[2] = {{0, 0, 0}, {0, 0, 0}};
    float kept[SKEL_MAX_BONES * 3];
    int rc = contact_tools(sy);

    for (int i = 0; rc == 0 && i < nhands; i++) {
        float want = hp[i].h.contact ? 0.0f
                     : CLEARANCE + (sy->d->phase[pi].wrist >= 0 ? WRIST_ROOM : 0.0f);
        float step = 1.0f, last = 0.0f, best = INFINITY;
        vec3 best_target;

        glm_vec3_copy(hp[i].target, best_target);
        for (int k = 0; rc == 0 && k <= CLEAR_TRIES; k++) {
            float err = want - hand_sink(sy, &hp[i], pose);
            float off = hp[i].h.contact ? fabsf(err) - SINK_ALLOWED : err; /* > 0: not there */

            if (off < best) {
                best = off;
                glm_vec3_copy(hp[i].target, best_target);
                memcpy(kept, pose, sizeof(float) * (size_t)sy->nchan);
            }
            if (off <= 0.0f || k == CLEAR_TRIES)
                break;
            if (k > 0 && (err > 0.0f) != (last > 0.0f))
                step *= 0.5f;
            last = err;
            glm_vec3_muladds(hp[i].normal, step * err, hp[i].target);
            rc = solve_hands(sy, pi, hp, nhands, zero, pose);
        }
        glm_vec3_copy(best_target, hp[i].target);
        memcpy(pose, kept, sizeof(float) * (size_t)sy->nchan);
    }
    return rc;
}

/* What keep_out knows of each hand from the frames before: how far it was
 * moved back (the next frame starts there: the skin under a moving hand
 * changes little from frame to frame), and where it was last measured. */
struct kept_out {
    float lift[2];
    float clear[2]; /* the hand's skin this far from the body's... */
    vec3 at[2];     /* ...at this displacement; clear < 0: not measured */
};

/* A movement may carry the hand into the body (fingertips moving towards
 * the mouth, a hand sliding over a curved chest): the frame's displacement
 * is moved back along the site's normal until the skin is not pierced
 * (a contact may press SINK_ALLOWED in). The hand keeps its orientation,
 * so its skin moves as far as its displacement: no closer to the body than
 * it was by more than that, which spares measuring a hand well clear. */
static int keep_out(struct synth *sy, int pi, struct placed hp[2], int nhands, vec3 disp[2],
                    struct kept_out *ko, float *pose)
{
    int rc = 0;

    for (int i = 0; i < nhands; i++)
        glm_vec3_muladds(hp[i].normal, ko->lift[i], disp[i]);
    if (ko->lift[0] > 0.0f || ko->lift[1] > 0.0f)
        rc = solve_hands(sy, pi, hp, nhands, (const vec3 *)disp, pose);
    for (int i = 0; rc == 0 && i < nhands; i++) {
        float floor = hp[i].h.contact ? -SINK_ALLOWED : 0.0f;

        if (ko->clear[i] >= 0.0f && ko->clear[i] - glm_vec3_distance(disp[i], ko->at[i]) > floor)
            continue;
        for (int k = 0; rc == 0 && k < CLEAR_TRIES; k++) {
            float sink = hand_sink(sy, &hp[i], pose), push = floor + SINK_ALLOWED / 2 - sink;

            ko->clear[i] = sink;
            glm_vec3_copy(disp[i], ko->at[i]);
            if (sink >= floor)
                break;
            ko->lift[i] += push;
            glm_vec3_muladds(hp[i].normal, push, disp[i]);
            rc = solve_hands(sy, pi, hp, nhands, (const vec3 *)disp, pose);
        }
    }
    return rc;
}

/* How far (degrees) hand p's orientation in pose is from the one asked:
 * the larger of the palm normal's and the hand axis' angles. */
static float orient_error(const struct synth *sy, const struct placed *p, const float *pose)
{
    mat4 g[SKEL_MAX_BONES];
    int b = skel_find(sy->s, p->side == HAND_LEFT ? "leftHand" : "rightHand");
    vec3 palm, axis;

    skel_fk(sy->s, pose, g);
    glm_mat4_mulv3(g[b], (vec3){0, -1, 0}, 0.0f, palm);
    glm_mat4_mulv3(g[b], (vec3){p->side == HAND_LEFT ? 1.0f : -1.0f, 0, 0}, 0.0f, axis);
    return glm_deg(fmaxf(glm_vec3_angle(palm, (float *)p->palm), glm_vec3_angle(axis, (float *)p->fingers)));
}

/* Whether x (world) is on the signer's side `side` of the body: past the
 * midline's band, but not beyond the shoulder's outer edge. */
static int on_side(float x, int side)
{
    float out = side == SIDE_RIGHT ? -x : x;

    if (side == SIDE_CENTRE)
        return fabsf(x) <= CENTRE_BAND;
    return out >= SIDE_MARGIN && out <= SIDE_OUTER;
}

static int other_displacement(const struct synth *sy, const struct desc_movement *mv, float t,
                              vec3 out);

/* The orientation error of hands i..last (last > i: two hands that touch
 * each other and move together), in degrees, with the hands solved from
 * pose into trial at the phase's key state and, when the phase moves,
 * halfway and at the end of the movement (a target that the movement
 * carries into the body or past the arm's ranges is no better); the mean
 * over the three states and the hands. INFINITY when a solve fails. */
static float trial_error(struct synth *sy, int pi, struct placed hp[2], int nhands, int i, int last,
                         const float *pose, float *trial)
{
    static const float at[] = {0.0f, 0.5f, 1.0f};
    const struct desc_phase *ph = &sy->d->phase[pi];
    int n = ph->has_movement ? 3 : 1;
    float sum = 0.0f;

    for (int k = n - 1; k >= 0; k--) {
        vec3 disp[2] = {{0, 0, 0}, {0, 0, 0}};

        memcpy(trial, pose, sizeof(float) * (size_t)sy->nchan);
        if (k > 0 && (movement_at(&ph->movement, 1.0f, at[k], disp[0]) < 0 ||
                      (nhands == 2 && other_displacement(sy, &ph->movement, at[k], disp[1]) < 0)))
            return INFINITY;
        if (solve_from(sy, pi, hp, nhands, i, (const vec3 *)disp, trial) < 0) {
            memset(sy->err, 0, sizeof(*sy->err));
            return INFINITY;
        }
        for (int h = i; h <= last; h++) {
            /* a hand whose site is not at the face keeps out of its front */
            if (!is_face_level(hp[h].h.level) && hides_face(sy, hp[h].side, trial))
                return INFINITY;
            sum += orient_error(sy, &hp[h], trial);
        }
    }
    return sum / (float)(n * (last - i + 1));
}

/* Tries the targets of hands i..last at base + off (on their sides of the
 * body only): kept in best_target when their error and the move's cost
 * beat *best. */
static void try_target(struct synth *sy, int pi, struct placed hp[2], int nhands, int i, int last,
                       const float *start, float *trial, const vec3 base[2], const vec3 off,
                       float *best, vec3 best_target[2])
{
    float cost;

    for (int h = i; h <= last; h++)
        if (!on_side(base[h][0] + off[0], hp[h].h.side))
            return;
    for (int h = i; h <= last; h++)
        glm_vec3_add((float *)base[h], (float *)off, hp[h].target);
    cost = trial_error(sy, pi, hp, nhands, i, last, start, trial) + MOVE_COST * glm_vec3_norm((float *)off);
    for (int h = i; h <= last; h++) {
        if (cost < *best)
            glm_vec3_copy(hp[h].target, best_target[h]);
        glm_vec3_copy(best_target[h], hp[h].target);
    }
    if (cost < *best)
        *best = cost;
}

/* Whether hand p is to be moved from where it is: in the air with its
 * orientation lost, or hiding the face when its site is not there. */
static int misplaced(const struct synth *sy, const struct placed *p, const float *pose)
{
    return !p->h.contact && (orient_error(sy, p, pose) > ORIENT_OK ||
                             (!is_face_level(p->h.level) && hides_face(sy, p->side, pose)));
}

/* A hand in the air is placed by where it is (a level, a side, roughly a
 * distance), not on a point: when the arm cannot give it the asked
 * orientation there (the wrist and forearm at their limits: a finger
 * pointing to the side, down or back at oneself), the target moves within
 * that region, sideways and nearer or further, to where it can; a move
 * costs as much as a few degrees of orientation. So does a hand that hides
 * the face when its site is not there. Two hands that touch each other
 * are moved as one, by the same offset, so that they still meet. The
 * hands are solved again with the best targets. */
static int place_freely(struct synth *sy, int pi, struct placed hp[2], int nhands, float *pose)
{
    static const float dx[] = {0, -0.06f, 0.06f, -0.12f, 0.12f, -0.18f, 0.18f};
    static const float dz[] = {0, -0.06f, 0.06f, -0.12f, 0.12f};
    static const float dy[] = {-0.02f, 0.02f};
    float trial[SKEL_MAX_BONES * 3], start[SKEL_MAX_BONES * 3];
    /* two hands that touch each other move together or not at all */
    int pair = hands_touch(sy, pi, hp, nhands);

    memcpy(start, pose, sizeof(float) * (size_t)sy->nchan);
    for (int i = 0; i < nhands; i++) {
        int last = pair ? nhands - 1 : i, still;
        float best;
        vec3 base[2], best_target[2], found;

        if (pair && (hp[0].h.contact || hp[1].h.contact))
            break;
        still = !misplaced(sy, &hp[i], pose) && (last == i || !misplaced(sy, &hp[last], pose));
        if (still && (!sy->d->phase[pi].has_movement || hp[i].h.contact))
            continue;
        for (int h = i; h <= last; h++) {
            glm_vec3_copy(hp[h].target, base[h]);
            glm_vec3_copy(base[h], best_target[h]);
        }
        best = trial_error(sy, pi, hp, nhands, i, last, start, trial);
        /* a hand in the air placed well for its key state may still be
         * carried by its movement to where the arm cannot keep the
         * orientation (ВИ's index swept across the chest turns to the
         * left): then its key state moves too, but not further out, where
         * the movement would stretch the arm straight and its elbow flip */
        if (still && best <= ORIENT_OK)
            continue;
        /* across and along first, then up and down around the best */
        for (size_t a = 0; a < sizeof(dx) / sizeof(dx[0]); a++)
            for (size_t b = 0; b < sizeof(dz) / sizeof(dz[0]); b++)
                if ((a | b) && (last == i || dz[b] <= PAIR_OUT) && (!still || dz[b] <= 0.0f))
                    try_target(sy, pi, hp, nhands, i, last, start, trial, (const vec3 *)base,
                               (vec3){dx[a], 0, dz[b]}, &best, best_target);
        glm_vec3_sub(best_target[i], base[i], found);
        for (size_t c = 0; c < sizeof(dy) / sizeof(dy[0]); c++)
            try_target(sy, pi, hp, nhands, i, last, start, trial, (const vec3 *)base,
                       (vec3){found[0], dy[c], found[2]}, &best, best_target);
        for (int h = i; h <= last; h++)
            glm_vec3_copy(best_target[h], hp[h].target);
        if (pair)
            break;
    }
    memcpy(pose, start, sizeof(float) * (size_t)sy->nchan);
    return solve_hands(sy, pi, hp, nhands, (const vec3[2]){{0, 0, 0}, {0, 0, 0}}, pose);
}

/* A contact is placed on its site, but its orientation has the slack of
 * its description (a palm "towards self", fingers "up"): where the asked
 * orientation cannot be had at the site, the arm at its limits or the hand
 * inside the body there (fingertips up at the chin put the wrist in the
 * chest), the hand is tilted about the body's axes, a little at a time,
 * to the nearest orientation that fits. A tilt costs its angle; a hand
 * sunk deeper than a contact may be costs as much as a large tilt. */
/* Hand i turned from `wanted` by `fwd` degrees about the signer's
 * left-right axis, then `side` degrees about the forward axis, and the
 * hands solved from pose into trial: the orientation error, plus the cost
 * of sinking deeper than a contact may. p->rot keeps the turned rotation. */
static float tilt_cost(struct synth *sy, int pi, struct placed hp[2], int nhands, int i,
                       const mat4 wanted, float fwd, float side, const float *pose, float *trial)
{
    mat4 turn;
    float sink;

    glm_rotate_make(turn, glm_rad(fwd), (vec3){1, 0, 0});
    glm_rotate(turn, glm_rad(side), (vec3){0, 0, 1});
    glm_mat4_mul(turn, (vec4 *)wanted, hp[i].rot);
    memcpy(trial, pose, sizeof(float) * (size_t)sy->nchan);
    if (solve_from(sy, pi, hp, nhands, i, (const vec3[2]){{0, 0, 0}, {0, 0, 0}}, trial) < 0) {
        memset(sy->err, 0, sizeof(*sy->err));
        return INFINITY;
    }
    sink = hand_sink(sy, &hp[i], trial);
    return orient_error(sy, &hp[i], trial) +
           (sink < -TILT_SINK ? SINK_COST * (-TILT_SINK - sink) : 0.0f);
}

static int tilt_contacts(struct synth *sy, int pi, struct placed hp[2], int nhands, float *pose)
{
    static const float tilt[] = {12, -12, 24, -24};
    float trial[SKEL_MAX_BONES * 3];
    int rc = contact_tools(sy);

    for (int i = 0; rc == 0 && i < nhands; i++) {
        struct placed *p = &hp[i];
        float best, axis_best[2] = {INFINITY, INFINITY}, pick[2] = {0, 0};
        mat4 wanted;

        if (!p->h.contact)
            continue;
        glm_mat4_copy(p->rot, wanted);
        best = tilt_cost(sy, pi, hp, nhands, i, wanted, 0, 0, pose, trial);
        if (best <= ORIENT_OK)
            continue;
        /* each axis alone, then the best of both together */
        for (int ax = 0; ax < 2; ax++) {
            for (size_t k = 0; k < sizeof(tilt) / sizeof(tilt[0]); k++) {
                float c = tilt_cost(sy, pi, hp, nhands, i, wanted, ax ? 0 : tilt[k], ax ? tilt[k] : 0,
                                    pose, trial);

                if (c < axis_best[ax]) {
                    axis_best[ax] = c;
                    pick[ax] = tilt[k];
                }
            }
        }
        if (axis_best[0] < best && axis_best[1] < best &&
            tilt_cost(sy, pi, hp, nhands, i, wanted, pick[0], pick[1], pose, trial) <
                fminf(axis_best[0], axis_best[1])) {
            /* both: p->rot holds it */
        } else if (fminf(axis_best[0], axis_best[1]) < best) {
            int ax = axis_best[1] < axis_best[0];

            tilt_cost(sy, pi, hp, nhands, i, wanted, ax ? 0 : pick[0], ax ? pick[1] : 0, pose, trial);
        } else {
            glm_mat4_copy(wanted, p->rot);
        }
        rc = solve_from(sy, pi, hp, nhands, i, (const vec3[2]){{0, 0, 0}, {0, 0, 0}}, pose);
    }
    return rc;
}

/* The bone that carries a level's site when the trunk leans or the head
 * turns. */
static const char *site_bone(int level)
{
    return is_face_level(level) ? "head" : level <= LEVEL_CHEST ? "upperChest" : level == LEVEL_WAIST ? "spine" : "hips";
}

/* Where the posed hand is seen at its site (*site: the site as the pose
 * carries it): with contact the middle of its skin that touches the body
 * (within TOUCH_BAND of its nearest vertex: a flat palm counts where it
 * lies, not where it meets the nose tip first), in the air the point of
 * its skin nearest the site. Returns the hand's gap to the body (contact)
 * or to the site. */
static float seen_at(const struct synth *sy, const struct placed *p, const float *pose, vec3 site,
                     vec3 out)
{
    const struct hand_skin *hs = &sy->skin[p->side];
    mat4 g[SKEL_MAX_BONES];
    float nearest = INFINITY;
    int n = 0, b = skel_find(sy->s, site_bone(p->h.level));

    skel_fk(sy->s, pose, g);
    glm_vec3_copy((float *)p->site, site);
    if (b < 0)
        b = skel_find(sy->s, "head"); /* an avatar without the upper chest */
    if (b >= 0) {
        vec3 local;

        /* the rest pose's bones are unturned: the site is carried by the
         * bone's move from its rest position */
        glm_vec3_sub(site, (float *)sy->rest[b], local);
        glm_mat4_mulv3(g[b], local, 1.0f, site);
    }
    glm_vec3_copy(site, out);
    for (int i = 0; i < hs->n; i++) {
        vec3 w;
        float d;

        skin_vertex(sy, g, hs->verts[i], w);
        d = p->h.contact ? body_grid_distance(sy->grid, w) : glm_vec3_distance(w, site);
        if (d < nearest) {
            nearest = d;
            glm_vec3_copy(w, out);
        }
    }
    if (!p->h.contact)
        return nearest;
    glm_vec3_zero(out);
    for (int i = 0; i < hs->n; i++) {
        vec3 w;

        skin_vertex(sy, g, hs->verts[i], w);
        if (body_grid_distance(sy->grid, w) <= nearest + TOUCH_BAND) {
            glm_vec3_add(out, w, out);
            n++;
        }
    }
    glm_vec3_scale(out, 1.0f / (float)n, out);
    return nearest;
}

/* Whether arm `side` holds its elbow above its shoulder with the wrist
 * below the chin: a raised elbow that nothing asks for. */
static int elbow_high(const struct synth *sy, int side, const float *pose)
{
    const char *pre = side == HAND_LEFT ? "left" : "right";
    char name[SKEL_NAME_MAX];
    mat4 g[SKEL_MAX_BONES];
    vec3 sh, el, wr;

    skel_fk(sy->s, pose, g);
    snprintf(name, sizeof(name), "%sUpperArm", pre);
    skel_bone_start(g, skel_find(sy->s, name), sh);
    snprintf(name, sizeof(name), "%sLowerArm", pre);
    skel_bone_start(g, skel_find(sy->s, name), el);
    snprintf(name, sizeof(name), "%sHand", pre);
    skel_bone_start(g, skel_find(sy->s, name), wr);
    return wr[1] < sy->chin && el[1] > sh[1];
}

/* The IK places a point of the hand, but the hand is seen where its skin
 * is: a contact made by the palm's centre touches with the heel or the
 * fingers where the body curves, a hand in the air held by its centre has
 * its near edge lower or higher than its level. Each hand's place is
 * measured on its skin and its target moved by what it is off (a hand in
 * the air only in height: its distance and side are its region's), a few
 * times, the hands solved and cleared again after each move. A place is
 * kept only if the contact still touches, the orientation is not lost, the
 * elbow not raised and the face not hidden for it; else the best one
 * tried. */
static int settle_hands(struct synth *sy, int pi, struct placed hp[2], int nhands, float *pose)
{
    const vec3 zero[2] = {{0, 0, 0}, {0, 0, 0}};
    float kept[SKEL_MAX_BONES * 3];
    int rc = contact_tools(sy);

    for (int i = 0; rc == 0 && i < nhands; i++) {
        float best = INFINITY, orient0 = orient_error(sy, &hp[i], pose);
        int high0 = elbow_high(sy, hp[i].side, pose);
        int hides0 = is_face_level(hp[i].h.level) || hides_face(sy, hp[i].side, pose);
        vec3 best_target;

        glm_vec3_copy(hp[i].target, best_target);
        for (int k = 0; hp[i].settle && k <= SETTLE_TRIES; k++) {
            vec3 site, at, off;
            float gap = seen_at(sy, &hp[i], pose, site, at), score;

            glm_vec3_sub(site, at, off);
            if (!hp[i].h.contact)
                off[0] = off[2] = 0.0f;
            score = glm_vec3_norm(off);
            if (k > 0 && ((hp[i].h.contact && gap > SETTLE_GAP) ||
                          orient_error(sy, &hp[i], pose) > orient0 + SETTLE_TURN ||
                          (!high0 && elbow_high(sy, hp[i].side, pose)) ||
                          (!hides0 && hides_face(sy, hp[i].side, pose))))
                score = INFINITY;
            if (score < best) {
                best = score;
                glm_vec3_copy(hp[i].target, best_target);
                memcpy(kept, pose, sizeof(float) * (size_t)sy->nchan);
            }
            if (glm_vec3_norm(off) <= SETTLE_OK || k == SETTLE_TRIES)
                break;
            glm_vec3_add(hp[i].target, off, hp[i].target);
            /* a move that cannot be reached or cleared keeps the best place */
            if (solve_hands(sy, pi, hp, nhands, zero, pose) < 0 ||
                clear_hands(sy, pi, hp, nhands, pose) < 0) {
                memset(sy->err, 0, sizeof(*sy->err));
                break;
            }
        }
        if (best < INFINITY) {
            glm_vec3_copy(best_target, hp[i].target);
            memcpy(pose, kept, sizeof(float) * (size_t)sy->nchan);
        }
    }
    return rc;
}

/* The rotation share t of the way from a to b, the short way round (a
 * normalised lerp: glm_quat_slerp mishandles near-opposite quaternions). */
static void turn_between(const versor a, const versor b, float t, mat4 out)
{
    versor q, to;

    glm_quat_copy((float *)b, to);
    if (glm_quat_dot((float *)a, to) < 0.0f)
        glm_vec4_negate(to);
    glm_vec4_lerp((float *)a, to, t, q);
    glm_quat_normalize(q);
    glm_quat_mat4(q, out);
}

/* The hands of a moving phase: where they start, and the orientations they
 * turn from and to. */
struct moving {
    struct placed start[2];
    versor held[2], asked[2];
};

/* A movement starts from the hands as the key state `key` holds them: where
 * the arm could not give the asked orientation there (the solve went
 * position first) or reach the target (a hand in the air stops short,
 * towards the shoulder), asking for them again in the first frame would
 * start the arm from another pose than the key's and let the elbow jump
 * between branches. The hand turns towards the asked orientation as it
 * moves, which the arm may allow where the movement ends. */
static void moving_from_key(const struct synth *sy, const struct placed hp[2], int nhands, const float *key,
                            struct moving *mv)
{
    mat4 g[SKEL_MAX_BONES];

    skel_fk(sy->s, key, g);
    memcpy(mv->start, hp, sizeof(mv->start));
    for (int i = 0; i < nhands; i++) {
        struct placed *p = &mv->start[i];
        int b = skel_find(sy->s, p->side == HAND_LEFT ? "leftHand" : "rightHand");

        glm_mat4_quat(p->rot, mv->asked[i]);
        glm_mat4_mulv3(g[b], p->point, 1.0f, p->target);
        glm_mat4_copy(g[b], p->rot);
        glm_vec4_copy((vec4){0, 0, 0, 1}, p->rot[3]);
        glm_mat4_quat(p->rot, mv->held[i]);
    }
}

/* The hands at time t (0..1) of phase pi's movement into out: as they
 * started, turned share ease(t) of the way to the asked orientation, and
 * displaced by disp. Returns movement_at's code. */
static int moving_at(const struct synth *sy, int pi, const struct moving *mv, int nhands, float t,
                     struct placed out[2], vec3 disp[2])
{
    const struct desc_movement *m = &sy->d->phase[pi].movement;
    int rc = movement_at(m, 1.0f, t, disp[0]);

    if (rc == 0 && nhands == 2)
        rc = other_displacement(sy, m, t, disp[1]);
    memcpy(out, mv->start, sizeof(mv->start));
    for (int i = 0; i < nhands; i++)
        turn_between(mv->held[i], mv->asked[i], ease(t), out[i].rot);
    return rc;
}

/* A movement must fit where it is made: a hand in the air that it would
 * carry beyond the arm's reach (ЯК's hands pushed away from 30 cm in front)
 * stops short while the elbow gives way, and one it carries into the body
 * at its site (ЇСТИ's fingertips to the mouth) is held back by the skin and
 * slides off. So the key state moves back against the movement by what its
 * worst point lacks (FIT_SAMPLES points tried as the frames will ask for
 * them), and the movement is then made in full. Contacts stay on their
 * site. */
static int fit_movement(struct synth *sy, int pi, struct placed hp[2], int nhands, float *pose)
{
    const vec3 zero[2] = {{0, 0, 0}, {0, 0, 0}};
    float trial[SKEL_MAX_BONES * 3];
    int rc = sy->d->phase[pi].has_movement ? contact_tools(sy) : 0;

    for (int k = 0; rc == 0 && sy->d->phase[pi].has_movement && k < FIT_TRIES; k++) {
        struct moving mv;
        float lack[2] = {0, 0}, sink[2] = {0, 0};
        vec3 back[2] = {{0, 0, 0}, {0, 0, 0}};

        moving_from_key(sy, hp, nhands, pose, &mv);
        for (int n = 1; rc == 0 && n <= FIT_SAMPLES; n++) {
            struct placed at[2];
            vec3 disp[2] = {{0, 0, 0}, {0, 0, 0}};

            rc = moving_at(sy, pi, &mv, nhands, (float)n / FIT_SAMPLES, at, disp);
            for (int i = 0; rc == 0 && i < nhands; i++) {
                float miss = 0;
                vec3 target;

                if (at[i].h.contact || glm_vec3_norm(disp[i]) < 1e-4f)
                    continue;
                glm_vec3_add(at[i].target, disp[i], target);
                memcpy(trial, pose, sizeof(float) * (size_t)sy->nchan);
                rc = ik_arm(sy->s, at[i].side, target, at[i].rot, at[i].point, &sy->arm_body[at[i].side],
                            trial, &miss);
                if (rc == -ERANGE)
                    rc = 0;
                if (miss > lack[i]) {
                    lack[i] = miss;
                    glm_vec3_scale_as(disp[i], -(miss + FIT_MARGIN), back[i]);
                }
                sink[i] = fmaxf(sink[i], CLEARANCE - hand_sink(sy, &at[i], trial));
            }
        }
        if (rc < 0 || (lack[0] <= 0.0f && lack[1] <= 0.0f && sink[0] <= 0.0f && sink[1] <= 0.0f))
            break;
        if (hands_touch(sy, pi, hp, nhands)) { /* both by the larger move */
            int far = lack[1] > lack[0];

            glm_vec3_copy(back[far], back[!far]);
            sink[0] = sink[1] = fmaxf(sink[0], sink[1]);
        }
        for (int i = 0; i < nhands; i++) {
            glm_vec3_add(hp[i].target, back[i], hp[i].target);
            if (sink[i] > 0.0f) /* forward, into the signing space (+Z) */
                hp[i].target[2] += sink[i] + FIT_MARGIN;
        }
        rc = solve_hands(sy, pi, hp, nhands, zero, pose);
    }
    return rc;
}

/* The key state of phase pi: fingers, then orientation and place by IK. */
static int key_pose(struct synth *sy, int pi, const float *neutral, struct placed hp[2],
                    int *nhands, float *pose)
{
    mat4 g[SKEL_MAX_BONES];
    const vec3 zero[2] = {{0, 0, 0}, {0, 0, 0}};
    int rc = hands_of(sy, pi, hp, nhands);

    memcpy(pose, neutral, sizeof(float) * (size_t)sy->nchan);
    for (int i = 0; rc == 0 && i < *nhands; i++)
        rc = hand_pose(sy->s, hp[i].side, &hp[i].h.shape, pose);
    if (rc < 0)
        return rc;
    skel_fk(sy->s, pose, g);
    rc = targets_of(sy, pi, hp, *nhands, g);
    if (rc == 0)
        rc = solve_hands(sy, pi, hp, *nhands, zero, pose);
    if (rc == 0)
        rc = place_freely(sy, pi, hp, *nhands, pose);
    if (rc == 0)
        rc = tilt_contacts(sy, pi, hp, *nhands, pose);
    if (rc == 0)
        rc = clear_hands(sy, pi, hp, *nhands, pose);
    if (rc == 0)
        rc = settle_hands(sy, pi, hp, *nhands, pose);
    if (rc == 0)
        rc = fit_movement(sy, pi, hp, *nhands, pose);
    return rc;
}

/* --- movement, wrist, head, face --- */

static float speed_factor(int speed)
{
    return speed == SPEED_FAST ? 0.6f : speed == SPEED_SLOW ? 1.6f : 1.0f;
}

/* The other hand's displacement for the symmetry of the sign. */
static int other_displacement(const struct synth *sy, const struct desc_movement *mv, float t,
                              vec3 out)
{
    float lag = 0.5f / (float)mv->repeat;

    switch (sy->d->symmetry) {
    case SYM_PARALLEL:
        return movement_at(mv, 1.0f, t, out);
    case SYM_ALTERNATE:
        return movement_at(mv, -1.0f, glm_clamp(t - lag, 0.0f, 1.0f), out);
    default:
        return movement_at(mv, -1.0f, t, out);
    }
}

/* Adds bone `name` of hand side's angle `axis` by `deg`, clamped. */
static void nudge(const struct skel *s, float *pose, int side, const char *bone, int axis, float deg)
{
    char name[SKEL_NAME_MAX];
    int b;

    snprintf(name, sizeof(name), "%s%s", side == HAND_LEFT ? "left" : "right", bone);
    b = skel_find(s, name);
    if (b < 0)
        return;
    pose[3 * b + axis] += glm_rad(deg);
    rom_clamp(s, b, &pose[3 * b]);
}

/* Finger play: each finger bends and stretches once a round, the next a
 * quarter of a round later (index first), eased in from the key state and
 * out to it. Flexion is +Z on the right hand, -Z on the left. */
static void finger_play_at(const struct skel *s, int side, float cycles, float t, float *pose)
{
    static const char *const joints[4][2] = {{"IndexProximal", "IndexIntermediate"},
                                             {"MiddleProximal", "MiddleIntermediate"},
                                             {"RingProximal", "RingIntermediate"},
                                             {"LittleProximal", "LittleIntermediate"}};
    float mirror = side == HAND_LEFT ? -1.0f : 1.0f;
    float ease = glm_clamp(fminf(t, 1.0f - t) / PLAY_EASE, 0.0f, 1.0f);

    for (int f = 0; f < 4; f++) {
        float round = fmaxf(cycles * t - 0.25f * (float)f, 0.0f); /* each starts stretched, in turn */
        float bend = ease * 0.5f * (1.0f - cosf(2.0f * GLM_PIf * round));

        nudge(s, pose, side, joints[f][0], 2, mirror * PLAY_MCP * bend);
        nudge(s, pose, side, joints[f][1], 2, mirror * PLAY_PIP * bend);
    }
}

static void wrist_at(const struct skel *s, int wrist, int side, float cycles, float t, float *pose)
{
    float w = sinf(2.0f * GLM_PIf * cycles * t);
    float mirror = side == HAND_LEFT ? -1.0f : 1.0f;

    if (wrist == WRIST_FINGER_PLAY)
        finger_play_at(s, side, cycles, t, pose);
    else if (wrist == WRIST_TWIST)
        nudge(s, pose, side, "LowerArm", 0, 35.0f * w);
    else if (wrist == WRIST_NOD)
        nudge(s, pose, side, "Hand", 2, mirror * 25.0f * w);
    else if (wrist == WRIST_WAG)
        nudge(s, pose, side, "Hand", 1, mirror * 15.0f * w);
}

static void head_at(const struct skel *s, int head, float t, float *pose)
{
    int b = skel_find(s, "head");
    float w = sinf(2.0f * GLM_PIf * 2.0f * t), hold = sinf(GLM_PIf * t);

    if (b < 0 || head == HEAD_NONE)
        return;
    if (head == HEAD_NOD)
        pose[3 * b + 0] += glm_rad(10.0f) * fmaxf(w, 0.0f);
    else if (head == HEAD_SHAKE)
        pose[3 * b + 1] += glm_rad(14.0f) * w;
    else
        pose[3 * b + 2] += glm_rad(head == HEAD_TILT_LEFT ? -12.0f : 12.0f) * hold;
    rom_clamp(s, b, &pose[3 * b]);
}

/* One morph's weight in the face of a phase. */
struct face_morph {
    int set, member;
    const char *morph;
    float weight;
};

static const struct face_morph face_table[] = {
    {PHON_BROWS, BROWS_RAISED, "browInnerUp", 0.7f},
    {PHON_BROWS, BROWS_RAISED, "browOuterUpLeft", 0.6f},
    {PHON_BROWS, BROWS_RAISED, "browOuterUpRight", 0.6f},
    {PHON_BROWS, BROWS_FROWN, "browDownLeft", 0.7f},
    {PHON_BROWS, BROWS_FROWN, "browDownRight", 0.7f},
    {PHON_EYES, EYES_WIDE, "eyeWideLeft", 0.6f},
    {PHON_EYES, EYES_WIDE, "eyeWideRight", 0.6f},
    {PHON_EYES, EYES_SQUINT, "eyeSquintLeft", 0.6f},
    {PHON_EYES, EYES_SQUINT, "eyeSquintRight", 0.6f},
    {PHON_EYES, EYES_CLOSED, "eyeBlinkLeft", 1.0f},
    {PHON_EYES, EYES_CLOSED, "eyeBlinkRight", 1.0f},
    {PHON_MOUTH, MOUTH_SMILE, "mouthSmileLeft", 0.7f},
    {PHON_MOUTH, MOUTH_SMILE, "mouthSmileRight", 0.7f},
    {PHON_MOUTH, MOUTH_FROWN, "mouthFrownLeft", 0.6f},
    {PHON_MOUTH, MOUTH_FROWN, "mouthFrownRight", 0.6f},
    {PHON_MOUTH, MOUTH_OPEN, "jawOpen", 0.35f},
    {PHON_MOUTH, MOUTH_ROUND, "mouthFunnel", 0.6f},
    {PHON_MOUTH, MOUTH_ROUND, "jawOpen", 0.15f},
    {PHON_MOUTH, MOUTH_PUCKER, "mouthPucker", 0.7f},
    {PHON_MOUTH, MOUTH_PUFF, "cheekPuff", 0.8f},
};

static void face_of(const struct synth *sy, const struct desc_phase *ph, float *w)
{
    memset(w, 0, sizeof(float) * (size_t)sy->nmorphs);
    for (size_t i = 0; i < sizeof(face_table) / sizeof(face_table[0]); i++) {
        const struct face_morph *f = &face_table[i];
        int want = f->set == PHON_BROWS ? ph->brows : f->set == PHON_EYES ? ph->eyes : ph->mouth;

        if (want != f->member)
            continue;
        for (int m = 0; m < sy->nmorphs; m++)
            if (strcmp(sy->a->mesh.morph_names[m], f->morph) == 0)
                w[m] = f->weight;
    }
}

/* Copies each moving hand's arm (upper arm, forearm, hand) from the last
 * frame into pose: the arm's IK then keeps its elbow near where it was, so
 * a movement never flips it to another branch from one frame to the next. */
static void carry_arms(const struct synth *sy, const struct placed hp[2], int nhands, float *pose)
{
    static const char *const arm[] = {"UpperArm", "LowerArm", "Hand"};
    const float *last = &sy->frames[(size_t)(sy->nframes - 1) * (size_t)sy->nchan];
    char name[SKEL_NAME_MAX];

    for (int i = 0; i < nhands; i++) {
        for (int k = 0; k < 3; k++) {
            int b;

            snprintf(name, sizeof(name), "%s%s", hp[i].side == HAND_LEFT ? "left" : "right", arm[k]);
            b = skel_find(sy->s, name);
            if (b >= 0)
                memcpy(&pose[3 * b], &last[3 * b], sizeof(float) * 3);
        }
    }
}

/* How many frames phase ph makes after its key state: *nmove of movement
 * (or wrist or head movement; the wrist's *cycles), then *nhold held. */
static void phase_lengths(const struct desc_phase *ph, int *nmove, int *nhold, float *cycles)
{
    float seconds = 0.0f;

    *cycles = 0.0f;
    if (ph->has_movement)
        seconds = movement_duration(&ph->movement);
    else if (ph->wrist >= 0) {
        *cycles = (float)ph->movement.repeat * (ph->wrist == WRIST_FINGER_PLAY ? PLAY_ROUNDS : 1.0f);
        seconds = WRIST_CYCLE * *cycles * speed_factor(ph->movement.speed);
    } else if (ph->head != HEAD_NONE)
        seconds = 0.8f;
    *nmove = (int)lroundf(seconds * MOTION_FPS);
    *nhold = (int)lroundf((*nmove > 0 ? fmaxf(ph->hold, END_HOLD) : ph->hold > 0 ? ph->hold : STATIC_HOLD) *
                          MOTION_FPS);
}

/* The angle (radians) between the rotations of two world matrices. */
static float turn_angle(const mat4 a, const mat4 b)
{
    float tr = 0.0f;

    for (int i = 0; i < 3; i++)
        tr += glm_vec3_dot((float *)a[i], (float *)b[i]);
    return acosf(glm_clamp(0.5f * (tr - 1.0f), -1.0f, 1.0f));
}

/* Frames between two key states: the time the hand needs to travel, and
 * enough that no bone turns more than TURN_STEP in a frame at the eased
 * middle of the way (whose speed is pi/2 the mean). A bone turns at most by
 * its own joint's turn plus its parent's (parents come first): a hand that
 * closes into a fist as the arm turns adds up along each finger, past the
 * half turn that one world rotation can show. */
static int frames_between(const struct skel *s, const float *a, const float *b)
{
    mat4 ga[SKEL_MAX_BONES], gb[SKEL_MAX_BONES];
    float far = 0.0f, turn[SKEL_MAX_BONES], most = 0.0f;

    skel_fk(s, a, ga);
    skel_fk(s, b, gb);
    for (int i = 0; i < s->n; i++) {
        mat4 ra, rb;
        vec3 pa, pb;
        int up = s->bones[i].parent;

        skel_bone_end(s, ga, i, pa);
        skel_bone_end(s, gb, i, pb);
        far = fmaxf(far, glm_vec3_distance(pa, pb));
        skel_euler(s->bones[i].order, &a[3 * i], ra);
        skel_euler(s->bones[i].order, &b[3 * i], rb);
        turn[i] = turn_angle(ra, rb) + (up >= 0 ? turn[up] : 0.0f);
        most = fmaxf(most, turn[i]);
    }
    return (int)fmaxf((float)MIN_BETWEEN, fmaxf(ceilf(far / HAND_SPEED * MOTION_FPS),
                                                  ceilf(0.5f * GLM_PIf * most / glm_rad(TURN_STEP))));
}

/* A frame of a movement turns no bone and changes no angle more than
 * MOVE_TURN from the frame before: where the arm's solve answers a small
 * move of the hand with a large turn (a fist sliding down over the chin, an
 * elbow taking another swivel), the frame goes that share of the way there,
 * and the frames after catch up. */
static void limit_turn(const struct synth *sy, float *pose)
{
    const float *last = &sy->frames[(size_t)(sy->nframes - 1) * (size_t)sy->nchan];
    mat4 ga[SKEL_MAX_BONES], gb[SKEL_MAX_BONES];
    float most = 0.0f, t;

    skel_fk(sy->s, last, ga);
    skel_fk(sy->s, pose, gb);
    for (int i = 0; i < sy->s->n; i++)
        most = fmaxf(most, turn_angle(ga[i], gb[i]));
    for (int c = 0; c < sy->nchan; c++) {
        float d = fabsf(pose[c] - last[c]);

        most = fmaxf(most, sy->wraps[c] ? fminf(d, 2.0f * GLM_PIf - fmodf(d, 2.0f * GLM_PIf)) : d);
    }
    if (most <= glm_rad(MOVE_TURN))
        return;
    t = glm_rad(MOVE_TURN) / most;
    for (int c = 0; c < sy->nchan; c++)
        motion_lerp(1, &last[c], &pose[c], t, sy->wraps[c], &pose[c]);
}

/* The frames of phase pi after its key state: movement (or wrist
 * movement), head movement, and the hold. */
static int phase_frames(struct synth *sy, int pi, struct placed hp[2], int nhands,
                        const float *key, const float *face)
{
    const struct desc_phase *ph = &sy->d->phase[pi];
    float pose[SKEL_MAX_BONES * 3];
    struct kept_out ko = {.clear = {-1.0f, -1.0f}};
    struct moving mv;
    float cycles;
    int n, nhold, rc = 0;

    phase_lengths(ph, &n, &nhold, &cycles);
    if (ph->has_movement)
        moving_from_key(sy, hp, nhands, key, &mv);
    for (int f = 1; rc == 0 && f <= n; f++) {
        float t = (float)f / (float)n;
        vec3 disp[2] = {{0, 0, 0}, {0, 0, 0}};

        memcpy(pose, key, sizeof(pose[0]) * (size_t)sy->nchan);
        if (ph->has_movement) {
            rc = moving_at(sy, pi, &mv, nhands, t, hp, disp);
            carry_arms(sy, hp, nhands, pose);
            sy->arm_body[HAND_LEFT].keep_elbow = sy->arm_body[HAND_RIGHT].keep_elbow = 1;
            if (rc == 0)
                rc = solve_hands(sy, pi, hp, nhands, (const vec3 *)disp, pose);
            if (rc == 0)
                rc = keep_out(sy, pi, hp, nhands, disp, &ko, pose);
            sy->arm_body[HAND_LEFT].keep_elbow = sy->arm_body[HAND_RIGHT].keep_elbow = 0;
            limit_turn(sy, pose);
        }
        for (int i = 0; rc == 0 && ph->wrist >= 0 && i < nhands; i++)
            wrist_at(sy->s, ph->wrist, hp[i].side, cycles, t, pose);
        head_at(sy->s, ph->head, t, pose);
        if (rc == 0)
            rc = push(sy, pose, face);
    }
    memcpy(pose, &sy->frames[(size_t)(sy->nframes - 1) * (size_t)sy->nchan],
           sizeof(pose[0]) * (size_t)sy->nchan);
    for (int f = 0; rc == 0 && f < nhold; f++)
        rc = push(sy, pose, face);
    return rc;
}

/* --- the whole sign --- */

/* Copies the key states into m, whose frames and morphs are already set. */
static int store_keys(struct synth *sy, struct motion *m, const float *keys, const int *at)
{
    m->nkeys = sy->d->nphases;
    m->key_frames = malloc(sizeof(int) * (size_t)m->nkeys);
    m->key_states = malloc(sizeof(float) * (size_t)m->nkeys * (size_t)sy->nchan);
    m->key_morphs = calloc((size_t)m->nkeys * (size_t)(sy->nmorphs ? sy->nmorphs : 1), sizeof(float));
    if (!m->key_frames || !m->key_states || !m->key_morphs)
        return -ENOMEM;
    memcpy(m->key_frames, at, sizeof(int) * (size_t)m->nkeys);
    memcpy(m->key_states, keys, sizeof(float) * (size_t)m->nkeys * (size_t)sy->nchan);
    for (int k = 0; k < m->nkeys; k++)
        memcpy(&m->key_morphs[(size_t)k * (size_t)sy->nmorphs],
               &m->morphs[(size_t)at[k] * (size_t)sy->nmorphs], sizeof(float) * (size_t)sy->nmorphs);
    return 0;
}

/* Whether d's movements and holds alone pass MAX_SECONDS: then it is
 * refused before any pose is solved (the transitions between its phases
 * only add to that). */
static int too_long(const struct desc *d)
{
    long frames = 1;

    for (int pi = 0; pi < d->nphases; pi++) {
        int nmove, nhold;
        float cycles;

        phase_lengths(&d->phase[pi], &nmove, &nhold, &cycles);
        frames += nmove + nhold;
    }
    return frames > MAX_SECONDS * MOTION_FPS;
}

static int build(struct synth *sy, const float *neutral, float *keys, int *at)
{
    float face[MOTION_MAX_MORPHS], tmp[SKEL_MAX_BONES * 3], tmpface[MOTION_MAX_MORPHS];

    for (int pi = 0; pi < sy->d->nphases; pi++) {
        float *key = &keys[(size_t)pi * (size_t)sy->nchan];
        struct placed hp[2];
        int nhands, rc;

        rc = key_pose(sy, pi, neutral, hp, &nhands, key);
        if (rc < 0)
            return rc;
        face_of(sy, &sy->d->phase[pi], face);
        if (pi == 0)
            rc = push(sy, key, face);
        else
            rc = push_between(sy, key, face,
                              frames_between(sy->s, &sy->frames[(size_t)(sy->nframes - 1) * (size_t)sy->nchan], key),
                              tmp, tmpface);
        at[pi] = sy->nframes - 1;
        if (rc == 0)
            rc = phase_frames(sy, pi, hp, nhands, key, face);
        if (rc == 0 && sy->nframes > MAX_SECONDS * MOTION_FPS)
            rc = desc_fail(sy->err, "phases", "the sign lasts longer than %.0f s", MAX_SECONDS);
        if (rc < 0)
            return rc;
    }
    return 0;
}

/* A sign alone (looked up in the dictionary) lasts at least CITATION_MIN:
 * its last pose is held until then, long enough to be seen. */
static int hold_citation(struct synth *sy)
{
    float pose[SKEL_MAX_BONES * 3], face[MOTION_MAX_MORPHS];
    int rc = 0;

    memcpy(pose, &sy->frames[(size_t)(sy->nframes - 1) * (size_t)sy->nchan], sizeof(float) * (size_t)sy->nchan);
    memcpy(face, &sy->morphs[(size_t)(sy->nframes - 1) * (size_t)sy->nmorphs], sizeof(float) * (size_t)sy->nmorphs);
    while (rc == 0 && sy->nframes < (int)lroundf(CITATION_MIN * MOTION_FPS))
        rc = push(sy, pose, face);
    return rc;
}

int synth_sign(const struct desc *d, const struct collide_body *body, const float *neutral,
               const struct synth_opts *opts, struct motion *m, struct desc_error *err)
{
    const struct avatar *a = body->avatar;
    struct synth sy = {.d = d, .cb = body, .a = a, .s = &a->skel, .err = err, .nchan = a->skel.n * 3,
                       .nmorphs = a->mesh.nmorphs};
    float *keys = malloc(sizeof(float) * (size_t)d->nphases * (size_t)sy.nchan);
    int at[DESC_MAX_PHASES];
    int rc = -ENOMEM;

    memset(m, 0, sizeof(*m));
    memset(err, 0, sizeof(*err));
    if (!keys || sy.nmorphs > MOTION_MAX_MORPHS)
        goto fail;
    if (too_long(d)) {
        rc = desc_fail(err, "phases", "the sign lasts longer than %.0f s", MAX_SECONDS);
        goto fail;
    }
    if (collide_arm_body(body, &sy.solids, HAND_LEFT, &sy.arm_body[HAND_LEFT]) < 0 ||
        collide_arm_body(body, &sy.solids, HAND_RIGHT, &sy.arm_body[HAND_RIGHT]) < 0) {
        rc = desc_fail(err, "avatar", "has no upper arm or forearm");
        goto fail;
    }
    sy.arm_body[HAND_LEFT].wrist_share = sy.arm_body[HAND_RIGHT].wrist_share = WRIST_SHARE;
    if (face_box(a, sy.face, &sy.chin) < 0) {
        rc = desc_fail(err, "avatar", "has no face to place signs at");
        goto fail;
    }
    skel_rest_positions(&a->skel, sy.rest);
    for (int b = 0; b < a->skel.n; b++) {
        vec3 lo, hi;

        rom_range(&a->skel, b, lo, hi);
        for (int k = 0; k < 3; k++)
            sy.wraps[3 * b + k] = hi[k] - lo[k] >= 2.0f * GLM_PIf - 1e-3f;
    }
    rc = build(&sy, neutral, keys, at);
    if (rc == 0)
        rc = hold_citation(&sy);
    if (rc < 0)
        goto fail;
    m->fps = MOTION_FPS;
    m->nbones = a->skel.n;
    m->nframes = sy.nframes;
    m->frames = sy.frames;
    m->morphs = sy.morphs;
    sy.frames = sy.morphs = NULL;
    m->nmorphs = sy.nmorphs;
    m->morph_names = calloc((size_t)(sy.nmorphs ? sy.nmorphs : 1), sizeof(*m->morph_names));
    rc = m->morph_names ? store_keys(&sy, m, keys, at) : -ENOMEM;
    if (rc < 0)
        goto fail;
    memcpy(m->morph_names, a->mesh.morph_names, sizeof(*m->morph_names) * (size_t)sy.nmorphs);
    if (opts && opts->left_handed)
        synth_mirror(&a->skel, m);
    rc = 0;
    goto done;
fail:
    if (rc == -ENOMEM && !err->field[0])
        desc_fail(err, "description", "out of memory");
    free(sy.frames);
    free(sy.morphs);
    motion_free(m);
done:
    free(keys);
    body_grid_free(sy.grid);
    free(sy.skin[0].verts);
    free(sy.skin[1].verts);
    return rc;
}

/* --- mirroring --- */

/* The name of a bone's left/right twin (itself for a bone of the midline). */
static void twin_name(const char *name, char *out, size_t len)
{
    if (strncmp(name, "left", 4) == 0)
        snprintf(out, len, "right%s", name + 4);
    else if (strncmp(name, "right", 5) == 0)
        snprintf(out, len, "left%s", name + 5);
    else
        snprintf(out, len, "%s", name);
}

/* The same for morph targets, whose side ends the name. */
static void twin_morph(const char *name, char *out, size_t len)
{
    size_t n = strlen(name);

    if (n > 4 && strcmp(name + n - 4, "Left") == 0)
        snprintf(out, len, "%.*sRight", (int)(n - 4), name);
    else if (n > 5 && strcmp(name + n - 5, "Right") == 0)
        snprintf(out, len, "%.*sLeft", (int)(n - 5), name);
    else
        snprintf(out, len, "%s", name);
}

static void mirror_rows(const struct skel *s, float *rows, int nrows)
{
    float tmp[SKEL_MAX_BONES * 3];
    int nchan = s->n * 3;

    for (int r = 0; r < nrows; r++) {
        float *row = &rows[(size_t)r * (size_t)nchan];

        memcpy(tmp, row, sizeof(float) * (size_t)nchan);
        for (int b = 0; b < s->n; b++) {
            char twin[SKEL_NAME_MAX];
            int t;

            twin_name(s->bones[b].name, twin, sizeof(twin));
            t = skel_find(s, twin);
            t = t < 0 ? b : t;
            row[3 * b + 0] = tmp[3 * t + 0];
            row[3 * b + 1] = -tmp[3 * t + 1];
            row[3 * b + 2] = -tmp[3 * t + 2];
        }
    }
}

static void mirror_morph_rows(const struct motion *m, float *rows, int nrows)
{
    float tmp[MOTION_MAX_MORPHS];

    for (int r = 0; r < nrows && m->nmorphs <= MOTION_MAX_MORPHS; r++) {
        float *row = &rows[(size_t)r * (size_t)m->nmorphs];

        memcpy(tmp, row, sizeof(float) * (size_t)m->nmorphs);
        for (int i = 0; i < m->nmorphs; i++) {
            char twin[MESH_MORPH_NAME_MAX];

            twin_morph(m->morph_names[i], twin, sizeof(twin));
            for (int j = 0; j < m->nmorphs; j++)
                if (strcmp(m->morph_names[j], twin) == 0)
                    row[i] = tmp[j];
        }
    }
}

void synth_mirror(const struct skel *s, struct motion *m)
{
    mirror_rows(s, m->frames, m->nframes);
    mirror_rows(s, m->key_states, m->nkeys);
    mirror_morph_rows(m, m->morphs, m->nframes);
    mirror_morph_rows(m, m->key_morphs, m->nkeys);
}
