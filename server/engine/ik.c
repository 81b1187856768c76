/* ik: an arm (upperArm, lowerArm, hand) brought to a target.
 *
 * First analytically: the wrist follows from the target, the hand's
 * orientation and the hand point; shoulder-elbow-wrist is a two-bone
 * problem, which leaves the elbow free on a circle (the swivel). For a
 * swivel the upper arm's rotation aims it at the elbow with the elbow's
 * flexion axis normal to the arm's plane, and the forearm's pronation and
 * the wrist's two angles come from one XZY decomposition of what is left of
 * the hand's rotation, so the hand bone never twists. The swivel is the one
 * that keeps every angle inside rom_range and is nearest the natural elbow
 * (down, a little out and back, going out as the hand rises): a coarse scan
 * of the circle and a parabolic step. Then the angles are clamped, and when
 * that moved the hand point, damped least-squares steps on the shoulder and
 * elbow (re-solving the forearm and wrist after each) bring it back. If the
 * asked orientation still holds the point off, the solve is repeated for
 * the orientation the clamped pose reached (position first).
 *
 * "Beyond reach" (-ERANGE) means the hand point ends more than IK_REACHED
 * from the target: too far or too near the shoulder for the arm's lengths,
 * or held off by the joint ranges. The hand orientation is met exactly when
 * some swivel keeps every angle in range, otherwise as nearly as the clamped
 * angles allow (position first).
 *
 * Asked with ik_body.nearest (a key state of a hand in the air), a solve
 * whose pose a reader would take for another one (the palm or the fingers
 * more than 30 degrees off, the elbow raised over the shoulder) is tried
 * again for the nearest orientation that the ranges allow with the elbow
 * down, found by a pattern search over the swivel, the pronation and the
 * wrist's two angles; that pose is kept when it reads wrong in fewer ways.
 * A pose that reads right but holds a low hand with the elbow out over the
 * middle of the shoulder-wrist line (the forearm across the chest and the
 * hand dangling from it) is searched again the same way with the elbow
 * drawn down, and the lower elbow kept when the pose misreads in no new
 * way.
 *
 * The left and right arms run the same code: `sign` is +1 for the left arm
 * (bones along +X) and -1 for the right. */
#include "engine/ik.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "engine/hand.h"
#include "engine/rom.h"

#define IK_REACHED 1e-3f   /* metres: the hand point is on the target */
#define IK_CONVERGED 2e-5f /* metres: refinement stops here */
#define IK_STEPS 16        /* refinement steps at most */
#define IK_FIXED_SPAN glm_rad(12.0f) /* a range this narrow holds its joint still */
#define IK_AT_LIMIT 1e-4f  /* radians: an angle this close to a limit is on it */
#define IK_DAMPING 0.02f
#define IK_RETRIES 3       /* position-first solves with a relaxed orientation */
#define IK_MAX_FLEX glm_rad(150.0f)
#define IK_SWIVEL_SAMPLES 24          /* the whole circle, every 15 degrees */
#define IK_SWIVEL_WEIGHT 0.1f         /* per squared radian away from the natural elbow */
#define IK_LIFT_WEIGHT 8.0f           /* per squared upper arm the elbow rises above shoulder and wrist */
#define IK_KEEP_WEIGHT 2.0f           /* per squared upper arm the elbow moves from where it was */
#define IK_KEEP_ARC glm_rad(12.0f)    /* a movement's elbow swivels at most this far a frame */
#define IK_BODY_WEIGHT 1000.0f        /* per squared metre the arm goes into the body beyond: */
#define IK_BODY_SLACK 0.01f           /* metres: the capsules are rounder than the skin */
#define IK_ARMPIT 0.4f                /* of the upper arm from the shoulder: meets the chest's side */
#define IK_WRIST_END 0.6f             /* of the forearm from the elbow: beyond, the hand's contact */
#define IK_NEAR_BELOW 3e-3f           /* squared radians out of range (3 degrees) the clamp may take */
#define IK_NEAR_LIFTED 0.03f          /* upper arms the elbow may rise before an orientation is sought */
#define IK_NEAR_RAISED 0.01f          /* metres: a solved pose's elbow higher over the shoulder is raised */
#define IK_NEAR_RANGE 100.0f          /* per squared radian out of range, in that search */
#define IK_NEAR_LIFT 2000.0f          /* per squared upper arm the elbow rises, in that search */
#define IK_NEAR_READ glm_rad(24.0f)   /* the palm or the fingers this far off read as another direction: */
#define IK_NEAR_FAR_WEIGHT 20.0f      /* per squared radian beyond */
#define IK_NEAR_PLACE 3               /* fixed-point steps of the wrist for a tried orientation */
#define IK_NEAR_FINEST glm_rad(0.5f)
#define IK_NEAR_ROUNDS 60
#define IK_NEAR_FIRST 10.0f           /* the weight of the palm (or fingers) kept first */
#define IK_NEAR_KEPT glm_rad(27.0f)   /* kept: read as the asked direction, with a margin */
#define IK_NEAR_READS glm_rad(30.0f)  /* a solved pose's palm or fingers further off read as another direction */
#define IK_NEAR_BAD 1e3f              /* a pose's score for each thing a reader takes for another sign */
#define IK_HANG_SHARE 0.65f           /* of the wrist's drop below the shoulder the elbow hangs at least */
#define IK_HANG_SLACK 0.01f           /* metres the elbow may be over that before it is drawn down */
#define IK_HANG_WEIGHT 50.0f          /* per squared upper arm over it, in that search */
#define IK_HANG_GAIN 0.02f            /* metres lower that the elbow must come for the search's pose */

enum { UPPER, FORE, HAND, NARM };

struct arm {
    const struct skel *s;
    int bone[NARM];   /* upperArm, lowerArm, hand */
    float sign;       /* +1 left, -1 right */
    float upper, fore; /* bone lengths: shoulder-elbow, elbow-wrist */
    mat4 parent;      /* world matrix of the clavicle */
    mat4 torso;       /* world rotation of the clavicle's parent: the body's frame */
    vec3 joint;       /* the shoulder joint (upperArm start), world */
    vec3 elbow0;      /* the elbow in the pose solved from, from the joint */
    vec3 lo[NARM], hi[NARM]; /* rom_range of each bone, looked up once */
};

/* What the solve is asked for. */
struct goal {
    vec3 target;
    mat4 rot; /* the hand's world rotation (translation zero) */
    vec3 point; /* in the hand bone's frame */
    const struct ik_body *body; /* NULL: none */
    float hang; /* the weight of elbow_hang in the nearest-orientation search; 0: none */
};

/* The world matrix of bone b in pose `angles`, walking up to the root
 * (at most SKEL_MAX_BONES ancestors; no full forward pass needed). */
static void bone_world(const struct skel *s, const float *angles, int b, mat4 out)
{
    int chain[SKEL_MAX_BONES], n = 0;

    for (int i = b; i >= 0 && n < SKEL_MAX_BONES; i = s->bones[i].parent)
        chain[n++] = i;
    glm_mat4_identity(out);
    while (n-- > 0) {
        const struct skel_bone *bone = &s->bones[chain[n]];
        mat4 rot;

        glm_translate(out, (float *)bone->offset);
        skel_euler(bone->order, &angles[3 * chain[n]], rot);
        glm_mat4_mul(out, rot, out);
    }
}

static int find_side_bone(const struct skel *s, int side, const char *name)
{
    char full[SKEL_NAME_MAX];

    snprintf(full, sizeof(full), "%s%s", side == HAND_LEFT ? "left" : "right", name);
    return skel_find(s, full);
}

/* Resolves the arm's bones and measures it in the pose `angles` (the
 * clavicle and torso as they are). Returns 0 or -EINVAL. */
static int arm_setup(const struct skel *s, int side, const float *angles, struct arm *arm)
{
    static const char *names[NARM] = {"UpperArm", "LowerArm", "Hand"};
    int clavicle;

    arm->s = s;
    for (int i = 0; i < NARM; i++) {
        arm->bone[i] = find_side_bone(s, side, names[i]);
        if (arm->bone[i] < 0 || (i > 0 && s->bones[arm->bone[i]].parent != arm->bone[i - 1]))
            return -EINVAL;
    }
    clavicle = s->bones[arm->bone[UPPER]].parent;
    /* one angle per anatomical motion: flexion then pronation, no hand twist */
    if (clavicle < 0 || s->bones[arm->bone[FORE]].order != SKEL_YXZ || s->bones[arm->bone[HAND]].order != SKEL_ZXY)
        return -EINVAL;
    arm->sign = side == HAND_LEFT ? 1.0f : -1.0f;
    arm->upper = glm_vec3_norm((float *)s->bones[arm->bone[FORE]].offset);
    arm->fore = glm_vec3_norm((float *)s->bones[arm->bone[HAND]].offset);
    if (arm->upper <= 0 || arm->fore <= 0)
        return -EINVAL;
    bone_world(s, angles, clavicle, arm->parent);
    if (s->bones[clavicle].parent >= 0)
        bone_world(s, angles, s->bones[clavicle].parent, arm->torso);
    else
        glm_mat4_identity(arm->torso);
    glm_mat4_mulv3(arm->parent, (float *)s->bones[arm->bone[UPPER]].offset, 1.0f, arm->joint);
    for (int i = 0; i < NARM; i++)
        rom_range(s, arm->bone[i], arm->lo[i], arm->hi[i]);
    {
        mat4 upper;

        bone_world(s, angles, arm->bone[UPPER], upper);
        glm_mat4_mulv3(upper, (float *)s->bones[arm->bone[FORE]].offset, 1.0f, arm->elbow0);
        glm_vec3_sub(arm->elbow0, arm->joint, arm->elbow0);
    }
    return 0;
}

/* The world matrices of upperArm, lowerArm and hand. */
static void arm_fk(const struct arm *arm, const float *angles, mat4 g[NARM])
{
    for (int i = 0; i < NARM; i++) {
        const struct skel_bone *b = &arm->s->bones[arm->bone[i]];
        mat4 rot;

        glm_mat4_copy(i == 0 ? (vec4 *)arm->parent : g[i - 1], g[i]);
        glm_translate(g[i], (float *)b->offset);
        skel_euler(b->order, &angles[3 * arm->bone[i]], rot);
        glm_mat4_mul(g[i], rot, g[i]);
    }
}

/* Where the hand point is in pose `angles`. */
static void arm_point(const struct arm *arm, const struct goal *goal, const float *angles, vec3 out)
{
    mat4 g[NARM];

    arm_fk(arm, angles, g);
    glm_mat4_mulv3(g[HAND], (float *)goal->point, 1.0f, out);
}

/* The preferred direction of the elbow from the shoulder-wrist line, in the
 * world: down, a little out and back while the hand is below the shoulder;
 * more out and less down as the hand rises above it (as one lifts a hand to
 * the forehead or over the head, the elbow goes to the side). */
static void swivel_preference(const struct arm *arm, const vec3 wrist, vec3 out)
{
    vec3 rel, local;
    float up;

    glm_vec3_sub((float *)wrist, (float *)arm->joint, rel);
    /* the wrist's height over the shoulder in the body's frame */
    up = glm_vec3_dot(rel, (float *)arm->torso[1]) / (arm->upper + arm->fore);
    up = glm_clamp(up, 0.0f, 1.0f);
    glm_vec3_copy((vec3){arm->sign * (0.35f + 0.8f * up), -(1.0f - 0.7f * up), -0.25f}, local);
    glm_mat4_mulv3((vec4 *)arm->torso, local, 0.0f, out);
    glm_vec3_normalize(out);
}

/* The unit direction v perpendicular to u nearest to `pref`; when pref is
 * along u, the body's backward axis stands in. */
static void perpendicular_towards(const vec3 u, const vec3 pref, const mat4 torso, vec3 v)
{
    glm_vec3_copy((float *)pref, v);
    glm_vec3_muladds((float *)u, -glm_vec3_dot((float *)u, (float *)pref), v);
    if (glm_vec3_norm2(v) < 1e-8f) {
        glm_vec3_negate_to((float *)torso[2], v);
        glm_vec3_muladds((float *)u, -glm_vec3_dot((float *)u, v), v);
    }
    glm_vec3_normalize(v);
}

/* The two-bone geometry of a wrist position: the elbow is at
 * shoulder + a u + r (cos φ v0 + sin φ w0) for swivel φ, φ = 0 the
 * preferred side. */
struct reach_geom {
    vec3 u, v0, w0;
    float a, r;
    float flex; /* elbow flexion, radians, 0 = straight */
    float d;    /* shoulder to wrist, clamped to the reachable */
    bool reach; /* the distance was within [fully bent, straight] */
};

/* Distances outside [fully bent, straight] are clamped to that range. */
static void two_bone(const struct arm *arm, const vec3 wrist, struct reach_geom *g)
{
    float l1 = arm->upper, l2 = arm->fore;
    float dmax = l1 + l2, dmin = sqrtf(l1 * l1 + l2 * l2 - 2 * l1 * l2 * cosf(GLM_PIf - IK_MAX_FLEX));
    vec3 pref;
    float d;

    glm_vec3_sub((float *)wrist, (float *)arm->joint, g->u);
    d = glm_vec3_norm(g->u);
    g->reach = d <= dmax && d >= dmin;
    glm_vec3_normalize(g->u);
    d = glm_clamp(d, dmin, dmax);
    g->d = d;
    swivel_preference(arm, wrist, pref);
    perpendicular_towards(g->u, pref, arm->torso, g->v0);
    glm_vec3_cross(g->u, g->v0, g->w0);
    /* the law of cosines */
    g->a = (l1 * l1 - l2 * l2 + d * d) / (2 * d);
    g->r = sqrtf(fmaxf(l1 * l1 - g->a * g->a, 0));
    g->flex = GLM_PIf - acosf(glm_clamp((l1 * l1 + l2 * l2 - d * d) / (2 * l1 * l2), -1, 1));
}

/* For swivel φ: the upper arm's unit direction e1 and the unit direction f
 * perpendicular to it in the arm's plane, towards the forearm. */
static void swivel_frame(const struct arm *arm, const struct reach_geom *g, float phi, vec3 e1, vec3 f)
{
    vec3 v;

    glm_vec3_scale((float *)g->v0, cosf(phi), v);
    glm_vec3_muladds((float *)g->w0, sinf(phi), v);
    glm_vec3_scale((float *)g->u, g->a / arm->upper, e1);
    glm_vec3_muladds(v, g->r / arm->upper, e1);
    glm_vec3_scale((float *)g->u, g->r / arm->upper, f);
    glm_vec3_muladds(v, -g->a / arm->upper, f);
}

/* The pure rotation part of a world matrix. */
static void rotation_of(const mat4 m, mat4 out)
{
    glm_mat4_copy((vec4 *)m, out);
    out[3][0] = out[3][1] = out[3][2] = 0;
}

/* The upper arm's angles that point it along e1 with the elbow bending
 * towards f: in the world its X axis is sign*e1 (the T-pose arm lies on
 * sign*X) and its Z axis is f, since elbow flexion turns the forearm from
 * sign*X towards +Z on both sides. */
static void solve_upper(const struct arm *arm, const vec3 e1, const vec3 f, float *angles)
{
    mat4 world = GLM_MAT4_IDENTITY_INIT, local;

    glm_vec3_scale((float *)e1, arm->sign, world[0]);
    glm_vec3_copy((float *)f, world[2]);
    glm_vec3_cross(world[2], world[0], world[1]);
    rotation_of(arm->parent, local);
    glm_mat4_transpose(local);
    glm_mat4_mul(local, world, local);
    skel_euler_decompose(arm->s->bones[arm->bone[UPPER]].order, local, &angles[3 * arm->bone[UPPER]]);
}

/* Given the upper arm and the elbow flexion, the forearm's pronation and
 * the wrist's flexion and deviation that give the hand rotation `rot`:
 * what is left, M = (upper * Ry(flexion))^T * rot, decomposed as
 * Rx(pronation) * Rz(wrist flexion) * Ry(deviation), i.e. the forearm
 * takes all the twist and the hand none (arm_setup checked the orders:
 * forearm YXZ, hand ZXY). Not clamped. */
static void solve_forearm_hand(const struct arm *arm, const mat4 rot, float flex_y, float *angles)
{
    mat4 g[NARM], fore, rest, upper;
    vec3 xzy;

    arm_fk(arm, angles, g);
    skel_euler(SKEL_YXZ, (vec3){0, flex_y, 0}, fore);
    rotation_of(g[UPPER], upper);
    glm_mat4_mul(upper, fore, fore);
    glm_mat4_transpose(fore);
    glm_mat4_mul(fore, (vec4 *)rot, rest);
    skel_euler_decompose(SKEL_XZY, rest, xzy);
    glm_vec3_copy((vec3){xzy[0], flex_y, 0}, &angles[3 * arm->bone[FORE]]);
    glm_vec3_copy((vec3){0, xzy[1], xzy[2]}, &angles[3 * arm->bone[HAND]]);
}

/* The elbow flexion as the forearm's y angle: negative on the left. */
static float flexion_angle(const struct arm *arm, float flex)
{
    return -arm->sign * flex;
}

/* The pose (unclamped) for swivel φ. */
static void pose_at_swivel(const struct arm *arm, const struct goal *goal, const struct reach_geom *g, float phi,
                           float *angles)
{
    vec3 e1, f;

    swivel_frame(arm, g, phi, e1, f);
    solve_upper(arm, e1, f, angles);
    solve_forearm_hand(arm, goal->rot, flexion_angle(arm, g->flex), angles);
}

/* Clamps the arm's angles into their ranges. */
static void arm_clamp(const struct arm *arm, float *angles)
{
    for (int i = 0; i < NARM; i++)
        for (int k = 0; k < 3; k++)
            angles[3 * arm->bone[i] + k] = glm_clamp(angles[3 * arm->bone[i] + k], arm->lo[i][k], arm->hi[i][k]);
}

/* How far (squared radians) the arm's angles are outside their ranges. */
static float range_excess(const struct arm *arm, const float *angles)
{
    float sum = 0;

    for (int i = 0; i < NARM; i++) {
        for (int k = 0; k < 3; k++) {
            float v = angles[3 * arm->bone[i] + k];
            float e = fmaxf(arm->lo[i][k] - v, 0) + fmaxf(v - arm->hi[i][k], 0);

            sum += e * e;
        }
    }
    return sum;
}

/* Where swivel φ puts the elbow, from the shoulder. */
static void elbow_from_shoulder(const struct reach_geom *g, float phi, vec3 out)
{
    glm_vec3_scale((float *)g->u, g->a, out);
    glm_vec3_muladds((float *)g->v0, g->r * cosf(phi), out);
    glm_vec3_muladds((float *)g->w0, g->r * sinf(phi), out);
}

/* How far (in upper-arm lengths) swivel φ lifts the elbow above both the
 * shoulder and the wrist: a hand held low with the elbow in the air is what
 * a signer never does, so it costs like leaving the ranges (a hand held
 * up may take its elbow up with it). */
static float elbow_lift(const struct arm *arm, const struct reach_geom *g, float phi)
{
    const float *up = arm->torso[1];
    vec3 elbow;
    float wrist_h = g->d * glm_vec3_dot((float *)g->u, (float *)up), over;

    elbow_from_shoulder(g, phi, elbow);
    over = glm_vec3_dot(elbow, (float *)up) - fmaxf(wrist_h, 0.0f);
    return over > 0 ? over / arm->upper : 0.0f;
}

/* How far (metres) an elbow at height `elbow` is over where the arm of a
 * hand held at height `wrist` (both from the shoulder) hangs it: for a
 * wrist below the shoulder, IK_HANG_SHARE of the wrist's drop; 0 for a
 * wrist above the shoulder (elbow_lift's rule holds there). */
static float hang_over(float elbow, float wrist)
{
    return wrist < 0.0f ? fmaxf(elbow - IK_HANG_SHARE * wrist, 0.0f) : 0.0f;
}

/* hang_over for swivel φ, in upper-arm lengths. */
static float elbow_hang(const struct arm *arm, const struct reach_geom *g, float phi)
{
    const float *up = arm->torso[1];
    vec3 elbow;

    elbow_from_shoulder(g, phi, elbow);
    return hang_over(glm_vec3_dot(elbow, (float *)up), g->d * glm_vec3_dot((float *)g->u, (float *)up)) /
           arm->upper;
}

/* How deep (metres) swivel φ puts the upper arm below the armpit or the
 * forearm short of the wrist into the body. */
static float body_depth(const struct arm *arm, const struct ik_body *body, const struct reach_geom *g,
                        float phi)
{
    vec3 elbow, wrist, a, b;

    elbow_from_shoulder(g, phi, elbow);
    glm_vec3_add(elbow, (float *)arm->joint, elbow);
    glm_vec3_copy((float *)arm->joint, wrist);
    glm_vec3_muladds((float *)g->u, g->d, wrist);
    glm_vec3_lerp((float *)arm->joint, elbow, IK_ARMPIT, a);
    glm_vec3_lerp(elbow, wrist, IK_WRIST_END, b);
    return fmaxf(body->depth(body->ctx, a, elbow, body->upper_radius),
                 body->depth(body->ctx, elbow, b, body->fore_radius));
}

/* What makes swivel φ unnatural, in the units of range_excess: far from
 * the natural elbow, the elbow lifted, the arm in the body. */
static float swivel_terms(const struct arm *arm, const struct goal *goal, const struct reach_geom *g, float phi)
{
    float lift = elbow_lift(arm, g, phi), cost, moved;
    vec3 elbow;

    elbow_from_shoulder(g, phi, elbow);
    moved = glm_vec3_distance(elbow, (float *)arm->elbow0) / arm->upper;
    cost = IK_SWIVEL_WEIGHT * phi * phi + IK_LIFT_WEIGHT * lift * lift;
    if (goal->body && goal->body->keep_elbow)
        cost += IK_KEEP_WEIGHT * moved * moved;
    if (goal->body) {
        float depth = fmaxf(body_depth(arm, goal->body, g, phi) - IK_BODY_SLACK, 0.0f);

        cost += IK_BODY_WEIGHT * depth * depth;
    }
    return cost;
}

/* The cost of swivel φ: leaving the ranges, lifting the elbow or putting
 * the arm into the body costs far more than leaving the natural elbow. */
static float swivel_cost(const struct arm *arm, const struct goal *goal, const struct reach_geom *g, float phi,
                         float *angles)
{
    pose_at_swivel(arm, goal, g, phi, angles);
    return range_excess(arm, angles) + swivel_terms(arm, goal, g, phi);
}

/* The swivel of the elbow in the pose solved from, in g's geometry. */
static float swivel_now(const struct arm *arm, const struct reach_geom *g)
{
    vec3 e;

    glm_vec3_copy((float *)arm->elbow0, e);
    glm_vec3_muladds((float *)g->u, -glm_vec3_dot(e, (float *)g->u), e);
    return atan2f(glm_vec3_dot(e, (float *)g->w0), glm_vec3_dot(e, (float *)g->v0));
}

/* The best swivel: a scan of the whole circle (a raised hand may need the
 * elbow out to the side or up, far from the hanging one), then the vertex
 * of the parabola through the best sample and its neighbours. Samples run
 * from -pi, so the neighbours of the last and first wrap round. In the
 * frames of a movement (keep_elbow) only the arc around the elbow's swivel
 * in the frame before is scanned: an elbow that jumps to another branch
 * between two frames is a flip, however much better that branch is; where
 * the wrist cannot keep the orientation on this branch the clamp and the
 * refinement give it up, position first. */
static float best_swivel(const struct arm *arm, const struct goal *goal, const struct reach_geom *g, float *angles)
{
    float cost[IK_SWIVEL_SAMPLES], step = 2 * GLM_PIf / IK_SWIVEL_SAMPLES, from = -GLM_PIf, phi, den, prev,
          next;
    int best = 0, keep = goal->body && goal->body->keep_elbow;

    if (keep) {
        step = 2 * IK_KEEP_ARC / (IK_SWIVEL_SAMPLES - 1);
        from = swivel_now(arm, g) - IK_KEEP_ARC;
    }
    for (int i = 0; i < IK_SWIVEL_SAMPLES; i++) {
        cost[i] = swivel_cost(arm, goal, g, from + step * (float)i, angles);
        if (cost[i] < cost[best])
            best = i;
    }
    phi = from + step * (float)best;
    if (keep && (best == 0 || best == IK_SWIVEL_SAMPLES - 1))
        return phi; /* the arc's end: no neighbour beyond it */
    prev = cost[(best + IK_SWIVEL_SAMPLES - 1) % IK_SWIVEL_SAMPLES];
    next = cost[(best + 1) % IK_SWIVEL_SAMPLES];
    den = prev - 2 * cost[best] + next;
    if (den > 1e-12f)
        phi += 0.5f * step * (prev - next) / den;
    return phi;
}

/* The two-bone geometry of the wrist that puts goal's point on its target
 * with goal's orientation; returns how far (metres) that wrist is outside
 * the arm's reach. */
static float goal_geom(const struct arm *arm, const struct goal *goal, struct reach_geom *g)
{
    vec3 wrist;
    float d;

    glm_mat4_mulv3((vec4 *)goal->rot, (float *)goal->point, 0.0f, wrist);
    glm_vec3_sub((float *)goal->target, wrist, wrist);
    two_bone(arm, wrist, g);
    d = glm_vec3_distance(wrist, (float *)arm->joint);
    return fabsf(d - g->d);
}

/* The analytic pose at swivel *phi (NULL: the best one), clamped. Returns
 * false when the wrist is beyond the straight arm. */
static bool solve_analytic(const struct arm *arm, const struct goal *goal, const float *phi, float *angles)
{
    struct reach_geom g;

    goal_geom(arm, goal, &g);
    pose_at_swivel(arm, goal, &g, phi ? *phi : best_swivel(arm, goal, &g, angles), angles);
    arm_clamp(arm, angles);
    return g.reach || g.flex > 0.5f * IK_MAX_FLEX;
}

/* The search for the nearest reachable orientation runs over the swivel,
 * the forearm's pronation and the wrist's flexion and deviation, the last
 * three held in their ranges, so that every pose tried is one the forearm
 * and wrist can take. */
enum { N_SWIVEL, N_PRON, N_FLEX, N_DEV, NNEAR };

/* The search's first step of each variable, degrees. */
static const float near_step[NNEAR] = {15.0f, 16.0f, 16.0f, 8.0f};

/* How far (squared radians) the upper arm is outside its range. */
static float upper_excess(const struct arm *arm, const float *angles)
{
    float sum = 0;

    for (int k = 0; k < 3; k++) {
        float v = angles[3 * arm->bone[UPPER] + k];
        float e = fmaxf(arm->lo[UPPER][k] - v, 0) + fmaxf(v - arm->hi[UPPER][k], 0);

        sum += e * e;
    }
    return sum;
}

/* The arm's angles for variables v (the forearm and wrist clamped into
 * their ranges) with the wrist in g; rot gets the hand's world rotation. */
static void near_pose(const struct arm *arm, const struct reach_geom *g, vec4 v, float *angles, mat4 rot)
{
    mat4 w[NARM];
    vec3 e1, f;

    v[N_PRON] = glm_clamp(v[N_PRON], arm->lo[FORE][0], arm->hi[FORE][0]);
    v[N_FLEX] = glm_clamp(v[N_FLEX], arm->lo[HAND][2], arm->hi[HAND][2]);
    v[N_DEV] = glm_clamp(v[N_DEV], arm->lo[HAND][1], arm->hi[HAND][1]);
    swivel_frame(arm, g, v[N_SWIVEL], e1, f);
    solve_upper(arm, e1, f, angles);
    glm_vec3_copy((vec3){v[N_PRON], flexion_angle(arm, g->flex), 0}, &angles[3 * arm->bone[FORE]]);
    glm_vec3_copy((vec3){0, v[N_DEV], v[N_FLEX]}, &angles[3 * arm->bone[HAND]]);
    arm_fk(arm, angles, w);
    rotation_of(w[HAND], rot);
}

/* How far (radians) orientation rot is from the asked one: off[0] the
 * palm's normal, off[1] the fingers' axis. */
static void near_off(const struct goal *goal, const mat4 rot, float off[2])
{
    off[0] = glm_vec3_angle((float *)rot[1], (float *)goal->rot[1]);
    off[1] = glm_vec3_angle((float *)rot[0], (float *)goal->rot[0]);
}

/* The pose of variables v with the hand point on the target: the wrist is
 * where the hand's orientation puts it, which the orientation itself
 * depends on, so it is found by a few fixed-point steps from the asked
 * orientation's. Returns how far (metres) the wrist is outside the arm's
 * reach; trial->rot gets the orientation, g the last geometry. */
static float near_place(const struct arm *arm, const struct goal *goal, vec4 v, struct goal *trial,
                        struct reach_geom *g, float *angles)
{
    float out = 0;

    glm_mat4_copy((vec4 *)goal->rot, trial->rot);
    for (int i = 0; i < IK_NEAR_PLACE; i++) {
        out = goal_geom(arm, trial, g);
        near_pose(arm, g, v, angles, trial->rot);
    }
    return out;
}

/* The cost of v: the palm's and the fingers' squared angles off the asked
 * ones, weighed by weight[0] and weight[1] (beyond IK_NEAR_READ, where a
 * reader takes either for another direction, far more), the upper arm out
 * of its range and the elbow raised over the shoulder (a hand in the air
 * below the face never is) far more again, the wrist beyond the arm's
 * reach, the elbow over where a low hand's arm hangs it (goal->hang), and
 * what makes a swivel unnatural. */
static float near_cost(const struct arm *arm, const struct goal *goal, vec4 v, const float weight[2],
                       struct goal *trial, float *angles)
{
    struct reach_geom g;
    float off[2], cost = 0, out = near_place(arm, goal, v, trial, &g, angles), lift, hang;

    near_off(goal, trial->rot, off);
    for (int k = 0; k < 2; k++) {
        float far = fmaxf(off[k] - IK_NEAR_READ, 0.0f);

        cost += weight[k] * (off[k] * off[k] + IK_NEAR_FAR_WEIGHT * far * far);
    }
    lift = elbow_lift(arm, &g, v[N_SWIVEL]);
    hang = elbow_hang(arm, &g, v[N_SWIVEL]);
    return cost + IK_NEAR_RANGE * upper_excess(arm, angles) + IK_NEAR_LIFT * lift * lift +
           goal->hang * hang * hang + IK_BODY_WEIGHT * out * out + swivel_terms(arm, trial, &g, v[N_SWIVEL]);
}

/* A pattern search from v (updated): each variable up and down, the steps
 * halved where none helps. */
static void near_search(const struct arm *arm, const struct goal *goal, vec4 v, const float weight[2],
                        struct goal *trial, float *angles)
{
    vec4 step;
    float best = near_cost(arm, goal, v, weight, trial, angles);

    for (int k = 0; k < NNEAR; k++)
        step[k] = glm_rad(near_step[k]);
    for (int round = 0; round < IK_NEAR_ROUNDS && step[N_PRON] >= IK_NEAR_FINEST; round++) {
        bool moved = false;

        for (int k = 0; k < 2 * NNEAR; k++) {
            vec4 t;
            float c;

            glm_vec4_copy(v, t);
            t[k / 2] += k % 2 ? -step[k / 2] : step[k / 2];
            c = near_cost(arm, goal, t, weight, trial, angles);
            if (c < best) {
                best = c;
                glm_vec4_copy(t, v);
                moved = true;
            }
        }
        if (!moved)
            glm_vec4_scale(step, 0.5f, step);
    }
}

/* Where no swivel keeps the arm in its ranges with the asked orientation
 * (fingers pointing back at the chest, past what the wrist bends and the
 * forearm turns), clamping the angles would turn the hand wherever the
 * clamp falls, and a swivel that eases the wrist may lift the elbow. So
 * the orientation nearest the asked one that the ranges allow with the
 * elbow down is sought instead, together with its swivel, from the clamped
 * pose at the asked orientation's best swivel: the elbow and forearm take
 * what the wrist cannot. Where the palm and the fingers cannot both be
 * near, one kept is better than both lost: the search runs with the two
 * weighed alike, the palm first and the fingers first, and the result with
 * the fewer beyond IK_NEAR_KEPT (then the lower even cost) is taken.
 * Returns false, goal untouched, when the asked orientation is (all but)
 * reachable; else goal->rot and *phi get what was found. */
static bool nearest_orientation(const struct arm *arm, struct goal *goal, float *angles, float *phi)
{
    static const float weights[3][2] = {{1, 1}, {IK_NEAR_FIRST, 1}, {1, IK_NEAR_FIRST}};
    struct reach_geom g;
    struct goal trial = *goal;
    vec4 start[IK_SWIVEL_SAMPLES], pick;
    float best = INFINITY, phi0;

    goal_geom(arm, goal, &g);
    phi0 = best_swivel(arm, goal, &g, angles);
    pose_at_swivel(arm, goal, &g, phi0, angles);
    if (range_excess(arm, angles) < IK_NEAR_BELOW && elbow_lift(arm, &g, phi0) < IK_NEAR_LIFTED &&
        (goal->hang == 0.0f || elbow_hang(arm, &g, phi0) * arm->upper < IK_HANG_SLACK))
        return false;
    /* the clamped poses round the circle: the searches start from the best
     * of them for their weights (a raised hand's best elbow may be far from
     * the one that suits the asked orientation) */
    for (int i = 0; i < IK_SWIVEL_SAMPLES; i++) {
        float *v = start[i];

        v[N_SWIVEL] = phi0 + 2 * GLM_PIf * (float)i / IK_SWIVEL_SAMPLES;
        pose_at_swivel(arm, goal, &g, v[N_SWIVEL], angles);
        v[N_PRON] = angles[3 * arm->bone[FORE]];
        v[N_FLEX] = angles[3 * arm->bone[HAND] + 2];
        v[N_DEV] = angles[3 * arm->bone[HAND] + 1];
    }
    glm_vec4_copy(start[0], pick);
    for (int k = 0; k < 3; k++) {
        vec4 v;
        float off[2], c, low = INFINITY;

        for (int i = 0; i < IK_SWIVEL_SAMPLES; i++) {
            vec4 t;

            glm_vec4_copy(start[i], t);
            c = near_cost(arm, goal, t, weights[k], &trial, angles);
            if (c < low) {
                low = c;
                glm_vec4_copy(t, v);
            }
        }
        near_search(arm, goal, v, weights[k], &trial, angles);
        c = near_cost(arm, goal, v, weights[0], &trial, angles);
        near_off(goal, trial.rot, off);
        c += IK_NEAR_BAD * (float)((off[0] > IK_NEAR_KEPT) + (off[1] > IK_NEAR_KEPT));
        if (c < best) {
            best = c;
            glm_vec4_copy(v, pick);
        }
    }
    near_place(arm, goal, pick, &trial, &g, angles);
    glm_mat4_copy(trial.rot, goal->rot);
    *phi = pick[N_SWIVEL];
    return true;
}

/* The world axes about which bone i's three angles (x, y, z) turn, for
 * order ABC: A about the parent's A axis, B about R_A's B axis, C about
 * R_A R_B's C axis. */
static void euler_axes(const struct arm *arm, const mat4 *g, const float *angles, int i, vec3 axes[3])
{
    static const int order_axes[7][3] = {{0, 0, 0}, {0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                         {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    const struct skel_bone *b = &arm->s->bones[arm->bone[i]];
    mat4 frame;

    rotation_of(i == 0 ? (vec4 *)arm->parent : g[i - 1], frame);
    for (int k = 0; k < 3; k++) {
        int ax = order_axes[b->order][k];
        vec3 one = {0, 0, 0};
        mat4 r;

        glm_vec3_copy(frame[ax], axes[ax]);
        one[ax] = angles[3 * arm->bone[i] + ax];
        skel_euler(SKEL_XYZ, one, r);
        glm_mat4_mul(frame, r, frame);
    }
}

/* The variables of the refinement: every angle of the arm that has a range
 * wider than a sliver (the upper arm's three, the elbow's flexion and
 * pronation, the wrist's flexion and deviation). The minimum-norm step
 * changes them little, so the orientation stays near the analytic one while
 * the point comes back. */
#define NVARS (3 * NARM)

/* Whether variable `ax` of bone i takes part in the step: not when its
 * range is a sliver that holds the joint still, nor when it sits on a limit
 * and the error would push it further out (the clamp would undo its share
 * and the others would not make up for it). */
static bool variable_free(const struct arm *arm, int i, int ax, float v, const vec3 col, const vec3 err)
{
    float lo = arm->lo[i][ax], hi = arm->hi[i][ax], push = glm_vec3_dot((float *)col, (float *)err);

    if (hi - lo < IK_FIXED_SPAN)
        return false;
    return !((v <= lo + IK_AT_LIMIT && push < 0) || (v >= hi - IK_AT_LIMIT && push > 0));
}

/* One damped least-squares step dθ = Jᵀ (J Jᵀ + λ² I)⁻¹ e for the position
 * error e over the free variables, clamped to the limits. */
static void refine_step(const struct arm *arm, const struct goal *goal, const vec3 err, float *angles)
{
    mat4 g[NARM];
    vec3 axes[NARM][3], p, col[NVARS], y;
    mat3 jjt = GLM_MAT3_ZERO_INIT, inv;

    arm_fk(arm, angles, g);
    glm_mat4_mulv3(g[HAND], (float *)goal->point, 1.0f, p);
    for (int i = 0; i < NARM; i++) {
        vec3 lever;

        euler_axes(arm, g, angles, i, axes[i]);
        glm_vec3_sub(p, g[i][3], lever);
        for (int ax = 0; ax < 3; ax++) {
            glm_vec3_cross(axes[i][ax], lever, col[3 * i + ax]);
            if (!variable_free(arm, i, ax, angles[3 * arm->bone[i] + ax], col[3 * i + ax], err))
                glm_vec3_zero(col[3 * i + ax]);
        }
    }
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++)
            for (int k = 0; k < NVARS; k++)
                jjt[c][r] += col[k][r] * col[k][c];
    for (int r = 0; r < 3; r++)
        jjt[r][r] += IK_DAMPING * IK_DAMPING;
    glm_mat3_inv(jjt, inv);
    glm_mat3_mulv(inv, (float *)err, y);
    for (int k = 0; k < NVARS; k++)
        angles[3 * arm->bone[k / 3] + k % 3] += glm_vec3_dot(col[k], y);
    arm_clamp(arm, angles);
}

/* Refines a clamped pose until the hand point is on the target or the
 * steps run out. Returns the remaining distance. */
static float refine(const struct arm *arm, const struct goal *goal, float *angles)
{
    vec3 p, err;
    float miss = 0;

    for (int step = 0; step <= IK_STEPS; step++) {
        arm_point(arm, goal, angles, p);
        glm_vec3_sub((float *)goal->target, p, err);
        miss = glm_vec3_norm(err);
        if (miss < IK_CONVERGED || step == IK_STEPS)
            break;
        refine_step(arm, goal, err, angles);
    }
    return miss;
}

/* Position first: when the asked orientation holds the arm off the target,
 * the solve is repeated asking for the orientation the clamped pose ended
 * with (the nearest reachable one), which moves the wrist to where that
 * hand needs it; the pose nearest the target is kept. */
static float reach_position(const struct arm *arm, const struct goal *goal, float *angles, float miss)
{
    float trial[3 * SKEL_MAX_BONES];
    struct goal relaxed = *goal;

    for (int i = 0; i < IK_RETRIES && miss >= IK_REACHED; i++) {
        mat4 g[NARM];
        float m;

        memcpy(trial, angles, sizeof(float) * 3 * (size_t)arm->s->n);
        arm_fk(arm, trial, g);
        rotation_of(g[HAND], relaxed.rot);
        solve_analytic(arm, &relaxed, NULL, trial);
        m = refine(arm, goal, trial);
        if (m < miss) {
            miss = m;
            memcpy(angles, trial, sizeof(float) * 3 * (size_t)arm->s->n);
        }
    }
    return miss;
}

/* Solves for goal at swivel *phi (NULL: the best one): the analytic pose
 * refined to the target, position first. Returns the distance left. */
static float solve_goal(const struct arm *arm, const struct goal *goal, const float *phi, float *angles)
{
    vec3 p;

    /* beyond the straight arm the analytic pose is the nearest; a wrist too
     * near the shoulder for this orientation may still let the point be
     * reached with another one, so that is refined all the same */
    if (solve_analytic(arm, goal, phi, angles))
        return reach_position(arm, goal, angles, refine(arm, goal, angles));
    arm_point(arm, goal, angles, p);
    return glm_vec3_distance(p, (float *)goal->target);
}

/* What makes a reader take a solved pose for another sign: the palm or the
 * fingers beyond IK_NEAR_READS, the elbow raised over the shoulder, the
 * target missed (bits of `misread`). */
enum { MISREAD_PALM = 1, MISREAD_FINGERS = 2, MISREAD_RAISED = 4, MISREAD_MISSED = 8 };

/* A solved pose as the retries weigh it. */
struct reading {
    int misread; /* MISREAD_* bits */
    int count;  /* how many of them */
    float hang; /* metres of hang_over */
};

static void read_pose(const struct arm *arm, const struct goal *asked, const float *angles, float miss,
                      struct reading *r)
{
    const float *up = arm->torso[1];
    mat4 w[NARM];
    vec3 elbow, wrist;
    float off[2], lift, e, h;

    arm_fk(arm, angles, w);
    near_off(asked, w[HAND], off);
    glm_vec3_sub(w[FORE][3], (float *)arm->joint, elbow);
    glm_vec3_sub(w[HAND][3], (float *)arm->joint, wrist);
    e = glm_vec3_dot(elbow, (float *)up);
    h = glm_vec3_dot(wrist, (float *)up);
    lift = e - fmaxf(h, 0.0f);
    r->misread = (off[0] > IK_NEAR_READS ? MISREAD_PALM : 0) | (off[1] > IK_NEAR_READS ? MISREAD_FINGERS : 0) |
                 (lift > IK_NEAR_RAISED ? MISREAD_RAISED : 0) | (miss > IK_REACHED ? MISREAD_MISSED : 0);
    r->count = __builtin_popcount((unsigned)r->misread);
    r->hang = hang_over(e, h);
}

/* Tries goal's nearest orientation (with goal->hang) from pose `angles`
 * into trial; false when the asked one is reachable as it is. */
static bool try_nearest(const struct arm *arm, const struct goal *goal, float hang, const float *angles,
                        float *trial, float *m, struct reading *r)
{
    struct goal near = *goal;
    float phi;

    near.hang = hang;
    memcpy(trial, angles, sizeof(float) * 3 * (size_t)arm->s->n);
    if (!nearest_orientation(arm, &near, trial, &phi))
        return false;
    *m = solve_goal(arm, &near, &phi, trial);
    read_pose(arm, goal, trial, *m, r);
    return true;
}

/* The search of a key state of a hand in the air (angles, *miss): a pose
 * that a reader takes for another sign is searched again for the nearest
 * orientation with the elbow down, kept for fewer of what misreads (the
 * plain solve's pose is the one its neighbours expect). Then a pose that
 * holds a low hand's elbow out is searched with the elbow drawn down too,
 * kept when it misreads in no new way with the elbow lower by
 * IK_HANG_GAIN. */
static void retry_nearest(const struct arm *arm, const struct goal *goal, float *angles, float *miss)
{
    float trial[3 * SKEL_MAX_BONES], m;
    struct reading now, got;

    read_pose(arm, goal, angles, *miss, &now);
    if (now.count > 0 && try_nearest(arm, goal, 0.0f, angles, trial, &m, &got) && got.count < now.count) {
        memcpy(angles, trial, sizeof(float) * 3 * (size_t)arm->s->n);
        *miss = m;
        now = got;
    }
    if (now.hang > IK_HANG_SLACK && try_nearest(arm, goal, IK_HANG_WEIGHT, angles, trial, &m, &got) &&
        (got.misread & ~now.misread) == 0 && got.hang < now.hang - IK_HANG_GAIN) {
        memcpy(angles, trial, sizeof(float) * 3 * (size_t)arm->s->n);
        *miss = m;
    }
}

static bool goal_finite(const vec3 target, const mat4 rot, const vec3 point)
{
    for (int k = 0; k < 3; k++)
        if (!isfinite(target[k]) || !isfinite(point[k]) || !isfinite(rot[k][0]) ||
            !isfinite(rot[k][1]) || !isfinite(rot[k][2]))
            return false;
    return true;
}

int ik_arm(const struct skel *s, int side, const vec3 target, const mat4 hand_rot, const vec3 hand_point,
           const struct ik_body *body, float *angles, float *miss)
{
    struct arm arm;
    struct goal goal = {.hang = 0.0f};
    int rc;

    if (!s || !angles || !miss || (side != HAND_LEFT && side != HAND_RIGHT) ||
        !goal_finite(target, hand_rot, hand_point) || (body && !body->depth))
        return -EINVAL;
    rc = arm_setup(s, side, angles, &arm);
    if (rc < 0)
        return rc;
    glm_vec3_copy((float *)target, goal.target);
    rotation_of(hand_rot, goal.rot);
    glm_vec3_copy((float *)hand_point, goal.point);
    goal.body = body;
    if (body && body->wrist_share > 0) {
        glm_vec3_scale(arm.lo[HAND], body->wrist_share, arm.lo[HAND]);
        glm_vec3_scale(arm.hi[HAND], body->wrist_share, arm.hi[HAND]);
    }
    *miss = solve_goal(&arm, &goal, NULL, angles);
    /* the frames of a movement (keep_elbow) turn from the orientation their
     * key state reached; a search of theirs could pick another from frame
     * to frame */
    if (body && body->nearest && !body->keep_elbow)
        retry_nearest(&arm, &goal, angles, miss);
    if (*miss < IK_REACHED)
        *miss = 0;
    return *miss == 0 ? 0 : -ERANGE;
}
