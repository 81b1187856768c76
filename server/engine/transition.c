/* transition: formula (4) between two signs, its frame count from L_max,
 * and the collision-free plan through via states (transition.h). */
#include "engine/transition.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine/hand.h"
#include "engine/ik.h"
#include "engine/rom.h"

#define NCHAN_MAX (SKEL_MAX_BONES * 3)
#define MAX_WAYPOINTS (TRANSITION_MAX_VIA + 2)
/* Three levels of via search: one via, one more on each of its legs and
 * on theirs; plan.room keeps the total within TRANSITION_MAX_VIA. */
#define MAX_DEPTH 3

/* --- formula (4) ---------------------------------------------------------- */

/* The share of the way covered at t in [0, 1]. Minimum jerk starts and
 * stops with zero velocity and acceleration. */
static float weight(int mode, float t)
{
    if (mode == TRANSITION_SMOOTH)
        return t * t * t * (10.0f + t * (-15.0f + 6.0f * t));
    return t;
}

/* Frame i of k between a and b (formula 4) into out (nchan floats). */
static void frame_at(int nchan, const float *a, const float *b, int k, int i, int mode,
                     float *out)
{
    motion_lerp(nchan, a, b, weight(mode, (float)i / (float)k), 1, out);
}

void transition_fill(int nchan, const float *a, const float *b, int k, int mode, float *out)
{
    for (int i = 1; i < k; i++)
        frame_at(nchan, a, b, k, i, mode, &out[(size_t)(i - 1) * (size_t)nchan]);
}

int transition_frames(float koef, float lmax)
{
    /* Float noise in L_max (1e-4 frames) must not add a whole frame. */
    int k = (int)ceilf(koef * lmax - 1e-4f);

    return k < TRANSITION_MIN_FRAMES ? TRANSITION_MIN_FRAMES : k;
}

/* --- steps ----------------------------------------------------------------- */

/* The angle (degrees) between two unit quaternions' rotations. */
static float quat_angle(const versor a, const versor b)
{
    return glm_deg(2.0f * acosf(fminf(1.0f, fabsf(glm_quat_dot((float *)a, (float *)b)))));
}

/* The angle (degrees) between the rotations of two rigid matrices. */
static float rotation_between(const mat4 a, const mat4 b)
{
    versor qa, qb;

    glm_mat4_quat((vec4 *)a, qa);
    glm_mat4_quat((vec4 *)b, qb);
    return quat_angle(qa, qb);
}

/* Which bones are fingers: descendants of a hand. Their world rotation
 * adds up the hand's and every joint's of the finger (a finger from
 * curled to straight turns its tip 250 deg); each of their joints counts
 * as a channel instead. */
static void find_fingers(const struct skel *s, int *finger)
{
    int hand[2] = {skel_find(s, "leftHand"), skel_find(s, "rightHand")};

    for (int i = 0; i < s->n; i++) {
        int up = s->bones[i].parent;

        finger[i] = up >= 0 && (up == hand[0] || up == hand[1] || finger[up]);
    }
}

/* transition_step of poses a and b whose world matrices are ga and gb. */
static float step_of(const struct skel *s, const int *finger, const float *a, const mat4 *ga,
                     const float *b, const mat4 *gb)
{
    float most = 0.0f;

    for (int c = 0; c < 3 * s->n; c++)
        most = fmaxf(most, fabsf(glm_deg(remainderf(b[c] - a[c], 2.0f * GLM_PIf))));
    for (int i = 0; i < s->n; i++)
        if (!finger[i])
            most = fmaxf(most, rotation_between(ga[i], gb[i]));
    return most;
}

float transition_step(const struct skel *s, const float *a, const float *b)
{
    mat4 ga[SKEL_MAX_BONES], gb[SKEL_MAX_BONES];
    int finger[SKEL_MAX_BONES];

    find_fingers(s, finger);
    skel_fk(s, a, ga);
    skel_fk(s, b, gb);
    return step_of(s, finger, a, ga, b, gb);
}

/* The world rotations of pose's bones but the fingers (as quaternions). */
static void pose_turns(const struct skel *s, const int *finger, const float *pose, versor *q)
{
    mat4 g[SKEL_MAX_BONES];

    skel_fk(s, pose, g);
    for (int i = 0; i < s->n; i++)
        if (!finger[i])
            glm_mat4_quat(g[i], q[i]);
}

/* The largest step between consecutive frames of the k-frame leg a..b
 * (a and b included), as transition_step counts it. */
static float leg_step(const struct skel *s, const int *finger, const float *a, const float *b,
                      int k, int mode)
{
    float f[NCHAN_MAX], most = 0.0f;
    versor q[2][SKEL_MAX_BONES];
    int nchan = 3 * s->n;

    /* The channels go in equal steps (or minimum jerk's), the largest at
     * w's steepest; only the world rotations need the frames. */
    for (int c = 0; c < nchan; c++)
        most = fmaxf(most, fabsf(glm_deg(remainderf(b[c] - a[c], 2.0f * GLM_PIf))));
    most *= mode == TRANSITION_SMOOTH ? weight(mode, 0.5f + 0.5f / (float)k) -
                                            weight(mode, 0.5f - 0.5f / (float)k)
                                      : 1.0f / (float)k;
    pose_turns(s, finger, a, q[0]);
    for (int i = 1; i <= k; i++) {
        int cur = i & 1;

        if (i < k)
            frame_at(nchan, a, b, k, i, mode, f);
        pose_turns(s, finger, i < k ? f : b, q[cur]);
        for (int j = 0; j < s->n; j++)
            if (!finger[j])
                most = fmaxf(most, quat_angle(q[0][j], q[1][j]));
    }
    return most;
}

/* The fastest a leg's frames turn against their mean (the peak of w's
 * slope): minimum jerk's is 15/8 at its middle. */
static float peak_slope(int mode)
{
    return mode == TRANSITION_SMOOTH ? 1.875f : 1.0f;
}

/* The frames formula (4) gives a..b, or those that spread the end poses'
 * turn (as w spreads it) in TRANSITION_STEPs if more: nearly the frames
 * the leg needs, without looking at them. */
static int frames_guess(const struct skel *s, const float *a, const float *b, float koef,
                        int mode, int least)
{
    int k = (int)ceilf(koef * transition_lmax(s, a, b) - 1e-4f);
    float est = peak_slope(mode) * transition_step(s, a, b) / TRANSITION_STEP;

    if (est > (float)k)
        k = (int)ceilf(est - 1e-4f);
    return k < least ? least : k;
}

int transition_leg_frames(const struct skel *s, const float *a, const float *b, float koef,
                          int mode, int least)
{
    int finger[SKEL_MAX_BONES];
    int k = frames_guess(s, a, b, koef, mode, least);

    /* A bone's world rotation may turn faster on the way than its ends
     * show: the frames are checked and k raised (a round or two reach it). */
    find_fingers(s, finger);
    for (int round = 0; round < 4; round++) {
        float worst = leg_step(s, finger, a, b, k, mode);

        if (worst <= TRANSITION_STEP)
            break;
        k = (int)ceilf((float)k * worst / TRANSITION_STEP);
    }
    return k;
}

/* --- L_max ---------------------------------------------------------------- */

/* Every bone end of a pose in the frame of the root bone (bone 0: parents
 * precede children). */
static void root_ends(const struct skel *s, const float *pose, vec3 *ends)
{
    mat4 g[SKEL_MAX_BONES], inv;

    skel_fk(s, pose, g);
    /* The root's matrix is rigid: its exact inverse is the transpose. */
    glm_mat4_copy(g[0], inv);
    glm_inv_tr(inv);
    for (int i = 0; i < s->n; i++) {
        vec3 e;

        skel_bone_end(s, g, i, e);
        glm_mat4_mulv3(inv, e, 1.0f, ends[i]);
    }
}

static float ends_lmax(int n, const vec3 *ea, const vec3 *eb)
{
    float m = 0.0f;

    for (int i = 0; i < n; i++)
        m = fmaxf(m, glm_vec3_distance((float *)ea[i], (float *)eb[i]));
    return m;
}

float transition_lmax(const struct skel *s, const float *a, const float *b)
{
    vec3 ea[SKEL_MAX_BONES], eb[SKEL_MAX_BONES];

    root_ends(s, a, ea);
    root_ends(s, b, eb);
    return ends_lmax(s->n, ea, eb);
}

/* --- koef from recordings ------------------------------------------------- */

int transition_estimate_koef(const struct skel *s, const struct motion *clips, int nclips,
                             float *koef)
{
    double frames = 0.0, metres = 0.0;

    for (int c = 0; c < nclips; c++) {
        const struct motion *m = &clips[c];
        float l;

        if (m->nframes < 2 || m->nbones != s->n || m->fps <= 0)
            continue;
        l = transition_lmax(s, m->frames, &m->frames[(size_t)(m->nframes - 1) * 3 * (size_t)s->n]);
        if (l < 0.01f)
            continue;
        frames += (double)(m->nframes - 1) * MOTION_FPS / m->fps;
        metres += l;
    }
    if (metres <= 0.0)
        return -ENOENT;
    *koef = (float)(frames / metres);
    return 0;
}

/* --- the collision-free plan ---------------------------------------------- */

/* What one transition_plan call works with. */
struct plan {
    const struct collide_body *cb;
    const struct skel *s;
    float koef;
    int mode, nchan;
    float allow[COLLIDE_MAX_PAIRS]; /* per pair: the end poses' depth + slack */
    int upper[2], lower[2], hand[2]; /* upperArm, lowerArm, hand of left [0] and right [1] */
    int side[SKEL_MAX_BONES];       /* 0 left arm, 1 right arm, -1 neither */
    int nway, room; /* waypoints so far; via states still free */
    float way[MAX_WAYPOINTS][NCHAN_MAX]; /* a, the via states, b */
};

/* A via candidate in the left arm's terms (radians): upperArm y (negative
 * swings the arm forward) and z (positive lifts it away from the side),
 * lowerArm y (negative bends the elbow, lifting the hand). The right arm
 * takes the mirror image (x, -y, -z). */
struct nudge {
    float up_y, up_z, low_y;
};

static const struct nudge nudges[] = {
    {-0.44f, 0.0f, 0.0f},   /* forward 25 deg */
    {0.0f, 0.44f, 0.0f},    /* apart 25 deg */
    {-0.44f, 0.35f, 0.0f},  /* forward and apart */
    {0.0f, 0.0f, -0.52f},   /* hand lifted: elbow 30 deg more bent */
    {-0.87f, 0.0f, 0.0f},   /* forward 50 deg */
    {-0.61f, 0.52f, -0.35f}, /* well forward, apart and lifted */
    {0.0f, 0.87f, 0.0f},    /* apart 50 deg */
};
#define NNUDGES ((int)(sizeof(nudges) / sizeof(nudges[0])))

/* Which candidate arms a nudge moves: both, left only, right only. Each
 * nudge is also made to both arms of each end pose as it stands ("open"):
 * forearms crossed on the chest move forward and apart, clear of it and
 * of each other, before they go anywhere else. */
static const int nudge_arms[][2] = {{1, 1}, {1, 0}, {0, 1}};
/* Candidates that move one arm to its end state before the other (for
 * hands that would pass through each other): left first, right first. */
#define NARM_FIRST 2
/* Candidates with the wrist brought this far (metres) in front of the
 * middle of its two end places, its orientation halfway: a hand going
 * from the mouth to the forehead or down past the chin goes round the
 * front of the face instead of through it. Each for the arms of
 * nudge_arms. */
static const float forward[] = {0.12f, 0.22f};
#define NFORWARD ((int)(sizeof(forward) / sizeof(forward[0])) * 3)
/* A hand leaving or reaching a contact stands off this far (metres) from
 * it, moving at most DETACH_MAX. */
#define DETACH_CLEAR 0.04f
#define DETACH_MAX 0.08f
#define NOPEN (NNUDGES * 2)
/* And the halfway pose itself, last. */
#define NCANDIDATES (NNUDGES * 3 + NOPEN + NARM_FIRST + NFORWARD + 1)

/* Marks which arm each bone belongs to: the descendants of each
 * shoulder. */
static void find_arms(struct plan *p)
{
    static const char *const shoulder[2] = {"leftShoulder", "rightShoulder"};
    static const char *const upper[2] = {"leftUpperArm", "rightUpperArm"};
    static const char *const lower[2] = {"leftLowerArm", "rightLowerArm"};
    static const char *const hand[2] = {"leftHand", "rightHand"};

    for (int i = 0; i < p->s->n; i++)
        p->side[i] = -1;
    for (int k = 0; k < 2; k++) {
        int root = skel_find(p->s, shoulder[k]);

        p->upper[k] = skel_find(p->s, upper[k]);
        p->lower[k] = skel_find(p->s, lower[k]);
        p->hand[k] = skel_find(p->s, hand[k]);
        for (int i = 0; i < p->s->n && root >= 0; i++) {
            int par = p->s->bones[i].parent;

            if (i == root || (par >= 0 && p->side[par] == k))
                p->side[i] = k;
        }
    }
}

/* Adds a mirrored nudge to one bone of arm k, kept in its range. */
static void nudge_bone(const struct plan *p, float *pose, int bone, int k, float dy, float dz)
{
    float m = k == 0 ? 1.0f : -1.0f;

    if (bone < 0)
        return;
    pose[3 * bone + 1] += m * dy;
    pose[3 * bone + 2] += m * dz;
    rom_clamp(p->s, bone, &pose[3 * bone]);
}

/* The plain average of a and b: every angle stays between its end values,
 * so inside any joint range both are in, and neither leg from it wraps. */
static void midpoint(int nchan, const float *a, const float *b, float *v)
{
    for (int c = 0; c < nchan; c++)
        v[c] = 0.5f * (a[c] + b[c]);
}

/* Nudge candidate c (nudges[c / 3] for the arms of nudge_arms[c % 3])
 * from pose base into v. */
static void nudge_candidate(const struct plan *p, const float *base, int c, float *v)
{
    const struct nudge *n = &nudges[c / 3];

    memcpy(v, base, sizeof(float) * (size_t)p->nchan);
    for (int k = 0; k < 2; k++) {
        if (!nudge_arms[c % 3][k])
            continue;
        nudge_bone(p, v, p->upper[k], k, n->up_y, n->up_z);
        nudge_bone(p, v, p->lower[k], k, n->low_y, 0.0f);
    }
}

/* Brings the wrist of arm k of pose v to target by IK, the hand keeping the
 * world orientation it has in hand_global and the arm out of the body and
 * the other arm as v has them. Out of reach is no failure: ik_arm leaves
 * the closest pose, as good a candidate; v is checked like any other. */
static void place_wrist(const struct plan *p, int k, const mat4 hand_global, const vec3 target,
                        float *v)
{
    struct collide_solids solids;
    struct ik_body body;
    vec3 zero = {0.0f, 0.0f, 0.0f};
    mat4 rot, g[SKEL_MAX_BONES];
    float miss;

    skel_fk(p->s, v, g);
    collide_solids_pose(p->cb, g, &solids);
    collide_solids_add_hand(p->cb, g, 1 - k, &solids);
    if (collide_arm_body(p->cb, &solids, k, &body) < 0)
        return;
    glm_mat4_copy((vec4 *)hand_global, rot);
    glm_vec4_copy((vec4){0.0f, 0.0f, 0.0f, 1.0f}, rot[3]);
    (void)ik_arm(p->s, k == 0 ? HAND_LEFT : HAND_RIGHT, target, rot, zero, &body, v, &miss);
}

/* Forward candidate c (forward[c / 3] for the arms of nudge_arms[c % 3])
 * into v: the halfway pose with each arm solved by IK for its wrist in
 * front of the middle of its end places, "in front" being the root's +z. */
static void forward_candidate(const struct plan *p, const float *a, const float *b, int c,
                              float *v)
{
    mat4 ga[SKEL_MAX_BONES], gb[SKEL_MAX_BONES], gv[SKEL_MAX_BONES];

    midpoint(p->nchan, a, b, v);
    if (p->hand[0] < 0 || p->hand[1] < 0)
        return;
    skel_fk(p->s, a, ga);
    skel_fk(p->s, b, gb);
    skel_fk(p->s, v, gv);
    for (int k = 0; k < 2; k++) {
        int h = p->hand[k];
        vec3 target;

        if (!nudge_arms[c % 3][k])
            continue;
        glm_vec3_lerp(ga[h][3], gb[h][3], 0.5f, target);
        glm_vec3_muladds(gv[0][2], forward[c / 3], target);
        place_wrist(p, k, gv[h], target, v);
    }
}

/* Whether some angle goes the short way round past +-180 deg: outside
 * every joint's range (rom.c), where the limb swings the long way about
 * the body. Returns how far past (radians), 0 when none does. */
static float leg_wrap(const struct plan *p, const float *a, const float *b)
{
    float worst = 0.0f;

    for (int c = 0; c < p->nchan; c++)
        worst = fmaxf(worst, fabsf(b[c] - a[c]) - GLM_PIf);
    return worst;
}

/* Takes back arm k's angles in v to e's when the IK solution is one
 * that the way from e to v would wrap round (another Euler branch: the
 * arm would swing about the body). Returns whether v keeps its arm. */
static int keep_unwrapped(const struct plan *p, int k, const float *e, float *v)
{
    if (leg_wrap(p, e, v) <= 0.0f)
        return 1;
    for (int i = 0; i < p->s->n; i++)
        if (p->side[i] == k)
            memcpy(&v[3 * i], &e[3 * i], sizeof(float) * 3);
    return 0;
}

/* End pose e with each hand that touches something (the body, the other
 * hand) or comes within DETACH_CLEAR of it moved away, along the contact's
 * normal and forward, until it is DETACH_CLEAR clear, into v: a transition
 * leaves a contact and arrives at one that way, not sliding along the
 * skin, round the head or through the other hand. Returns whether any
 * hand moved. */
static int detached(const struct plan *p, const float *e, float *v)
{
    mat4 g[SKEL_MAX_BONES];
    int moved = 0;

    memcpy(v, e, sizeof(float) * (size_t)p->nchan);
    if (p->hand[0] < 0 || p->hand[1] < 0)
        return 0;
    skel_fk(p->s, e, g);
    for (int k = 0; k < 2; k++) {
        int h = p->hand[k];
        vec3 dir, target;
        float d = collide_escape(p->cb, g, k, DETACH_CLEAR, dir);

        if (d <= 0.0f)
            continue;
        /* Out and forward: in front of the body there is room to turn. */
        glm_vec3_add(dir, g[0][2], dir);
        glm_vec3_normalize(dir);
        glm_vec3_copy(g[h][3], target);
        glm_vec3_muladds(dir, fminf(d, DETACH_MAX), target);
        place_wrist(p, k, g[h], target, v);
        moved |= keep_unwrapped(p, k, e, v);
    }
    return moved;
}

/* The candidate that moves arm `first` to its end state while the other
 * is still at its start, into v. */
static void arm_first_candidate(const struct plan *p, const float *a, const float *b,
                                int first, float *v)
{
    for (int i = 0; i < p->s->n; i++)
        memcpy(&v[3 * i], p->side[i] == first ? &b[3 * i] : &a[3 * i], sizeof(float) * 3);
}

/* Candidate c between a and b into v: the nudges of the halfway pose,
 * the end poses opened (a, b, a, ...: nudges[c / 2] to both arms), one
 * arm first, the forward candidates, then the halfway pose itself. */
static void candidate(const struct plan *p, const float *a, const float *b, int c, float *v)
{
    float mid[NCHAN_MAX];

    midpoint(p->nchan, a, b, mid);
    if (c < NNUDGES * 3)
        nudge_candidate(p, mid, c, v);
    else if ((c -= NNUDGES * 3) < NOPEN)
        nudge_candidate(p, c % 2 ? b : a, 3 * (c / 2), v);
    else if ((c -= NOPEN) < NARM_FIRST)
        arm_first_candidate(p, a, b, c, v);
    else if ((c -= NARM_FIRST) < NFORWARD)
        forward_candidate(p, a, b, c, v);
    else
        midpoint(p->nchan, a, b, v);
}

/* How far a pose goes deeper than allowed (> 0: too deep). */
static float pose_excess(const struct plan *p, const float *pose)
{
    mat4 g[SKEL_MAX_BONES];

    skel_fk(p->s, pose, g);
    return collide_excess(p->cb, g, p->allow, NULL);
}

static int leg_frames(const struct plan *p, const float *a, const float *b)
{
    return transition_frames(p->koef, transition_lmax(p->s, a, b));
}

/* The worst excess over the in-between frames of the leg a..b; stops
 * looking once it is above `stop`. A leg that wraps round counts as
 * colliding (1 m per radian past 180 deg). */
static float leg_excess(const struct plan *p, const float *a, const float *b, float stop)
{
    float f[NCHAN_MAX], worst = leg_wrap(p, a, b);
    int k = leg_frames(p, a, b);

    for (int i = 1; i < k && worst <= stop; i++) {
        frame_at(p->nchan, a, b, k, i, p->mode, f);
        worst = fmaxf(worst, pose_excess(p, f));
    }
    return worst;
}

/* The worst excess of going a -> v -> b, v included; stops above `stop`. */
static float via_excess(const struct plan *p, const float *a, const float *v, const float *b,
                        float stop)
{
    float e = pose_excess(p, v);

    if (e <= stop)
        e = fmaxf(e, leg_excess(p, a, v, stop));
    if (e <= stop)
        e = fmaxf(e, leg_excess(p, v, b, stop));
    return e;
}

static void add_way(struct plan *p, const float *pose)
{
    memcpy(p->way[p->nway++], pose, sizeof(float) * (size_t)p->nchan);
}

/* Every candidate between a and b into v[], and the candidate indices into
 * order[], shortest detour (fewest frames a -> v -> b) first. */
static void rank_candidates(const struct plan *p, const float *a, const float *b,
                            float (*v)[NCHAN_MAX], int *order)
{
    int frames[NCANDIDATES];

    for (int c = 0; c < NCANDIDATES; c++) {
        int j = c;

        candidate(p, a, b, c, v[c]);
        frames[c] = leg_frames(p, a, v[c]) + leg_frames(p, v[c], b);
        for (; j > 0 && frames[order[j - 1]] > frames[c]; j--)
            order[j] = order[j - 1];
        order[j] = c;
    }
}

/* Appends the via states a -> b needs to p->way and returns the worst
 * excess of the plan (0 when it clears). The first candidate (in order of
 * detour) that clears wins; when none does, the one with the shallowest
 * excess is taken (if it beats going straight) and each of its legs is
 * routed in turn. One pass does both: a candidate is followed only while
 * it can still beat the best so far, and one that clears always can. */
static float route(struct plan *p, const float *a, const float *b, int depth)
{
    float v[NCANDIDATES][NCHAN_MAX], best = INFINITY, straight;
    int order[NCANDIDATES], pick = -1;

    if (leg_excess(p, a, b, 0.0f) <= 0.0f)
        return 0.0f;
    if (depth >= MAX_DEPTH || p->room == 0)
        return leg_excess(p, a, b, INFINITY);
    p->room--; /* for the via this level adds; given back if it adds none */
    rank_candidates(p, a, b, v, order);
    for (int j = 0; j < NCANDIDATES; j++) {
        float e = via_excess(p, a, v[order[j]], b, best);

        if (e <= 0.0f) {
            add_way(p, v[order[j]]);
            return 0.0f;
        }
        if (e < best) {
            best = e;
            pick = order[j];
        }
    }
    if (best >= (straight = leg_excess(p, a, b, INFINITY))) {
        p->room++;
        return straight;
    }
    best = route(p, a, v[pick], depth + 1);
    add_way(p, v[pick]);
    return fmaxf(fmaxf(best, pose_excess(p, v[pick])), route(p, v[pick], b, depth + 1));
}

/* Appends to p->way the route from a to b through their detached poses
 * (those ends with a contact to leave) and returns its worst excess,
 * INFINITY when neither end has one; stops looking above `stop`. A
 * stand-off that is itself too deep is no way out (stacked fists deep in
 * each other are pushed out past each other, the forearms crossed): that
 * end is left as it stands.
 * The short legs to and from a contact are routed too (one via at most):
 * joint angles interpolated from a stand-off may still swing a thumb into
 * the head or a hand through the other forearm. */
static float route_detached(struct plan *p, const float *a, const float *b, float stop)
{
    float da[NCHAN_MAX], db[NCHAN_MAX], e = 0.0f;
    int from_a = detached(p, a, da) && pose_excess(p, da) <= 0.0f;
    int to_b = detached(p, b, db) && pose_excess(p, db) <= 0.0f;

    if (!from_a && !to_b)
        return INFINITY;
    p->room -= from_a + to_b;
    if (from_a) {
        e = fmaxf(pose_excess(p, da), route(p, a, da, MAX_DEPTH - 1));
        add_way(p, da);
    }
    if (e < stop)
        e = fmaxf(e, route(p, from_a ? da : a, to_b ? db : b, 0));
    if (to_b) {
        add_way(p, db);
        e = fmaxf(e, fmaxf(pose_excess(p, db), route(p, db, b, MAX_DEPTH - 1)));
    }
    return e;
}

/* The plan a -> b into p->way, a and b included: routed between the end
 * poses themselves, or when that does not clear, between them detached
 * from their contacts, if that does better. */
static void plan_ways(struct plan *p, const float *a, const float *b)
{
    float e;

    add_way(p, a);
    e = route(p, a, b, 0);
    if (e > 0.0f) {
        struct plan alt = *p;

        alt.nway = 1;
        alt.room = TRANSITION_MAX_VIA;
        if (route_detached(&alt, a, b, e) < e)
            *p = alt;
    }
    add_way(p, b);
}

/* Each pair may go as deep as the end poses already are (collide_allowance), plus
 * the slack. */
static void allowance(struct plan *p, const float *a, const float *b)
{
    float da[COLLIDE_MAX_PAIRS], db[COLLIDE_MAX_PAIRS];
    mat4 g[SKEL_MAX_BONES];

    skel_fk(p->s, a, g);
    collide_pair_depths(p->cb, g, da);
    skel_fk(p->s, b, g);
    collide_pair_depths(p->cb, g, db);
    collide_allowance(p->cb, da, db, p->allow);
    for (int i = 0; i < p->cb->npairs; i++)
        p->allow[i] += TRANSITION_COLLIDE_SLACK;
}

/* The frames of the legs between the waypoints, each via state included
 * once. On success *frames is malloc'd (caller frees). Returns 0 or
 * -ENOMEM. */
static int emit(const struct plan *p, float **frames, int *nframes)
{
    int k[MAX_WAYPOINTS], total = -1;
    size_t n = (size_t)p->nchan;
    float *out, *o;

    for (int j = 0; j + 1 < p->nway; j++)
        total += k[j] = leg_frames(p, p->way[j], p->way[j + 1]);
    out = malloc(sizeof(float) * n * (size_t)total);
    if (!out)
        return -ENOMEM;
    o = out;
    for (int j = 0; j + 1 < p->nway; j++) {
        transition_fill(p->nchan, p->way[j], p->way[j + 1], k[j], p->mode, o);
        o += (size_t)(k[j] - 1) * n;
        if (j + 2 < p->nway) {
            memcpy(o, p->way[j + 1], sizeof(float) * n);
            o += n;
        }
    }
    *frames = out;
    *nframes = total;
    return 0;
}

int transition_plan(const struct collide_body *cb, const struct skel *s, const float *a,
                    const float *b, float koef, int mode, float **frames, int *nframes, int *via)
{
    struct plan p = {.cb = cb, .s = s, .koef = koef, .mode = mode, .nchan = 3 * s->n,
                     .room = TRANSITION_MAX_VIA};
    int rc;

    if (!(koef > 0.0f) || (mode != TRANSITION_LINEAR && mode != TRANSITION_SMOOTH))
        return -EINVAL;
    allowance(&p, a, b);
    find_arms(&p);
    plan_ways(&p, a, b);
    rc = emit(&p, frames, nframes);
    if (rc == 0)
        *via = p.nway - 2;
    return rc;
}
