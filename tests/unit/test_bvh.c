/* Unit tests of BVH in and out and of retargeting: a hand-written file
 * whose joint positions are worked out by hand, files that must be
 * refused, the round trip of the default skeleton (written, read, its
 * joints where skel_fk puts them; retargeted, its bones within 1 mm), and
 * three rig families built here from their published joint layouts: a
 * Mixamo rig with fingers (ZYX, centimetres, "mixamorig:" names, fingers
 * up to 20 degrees off our rest), a mocap rig with elbow names (19
 * joints, ZXY, arms hanging at rest, no fingers) and a dance clip at 120
 * fps without root position and with buttock joints. For those, every
 * bone our skeleton and the rig share must point the way the rig's does,
 * frame by frame. A transition recorded as BVH then gives the koef worked
 * out by hand, as its Motion JSON twin does (store/clip.h). */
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

#include "formats/bvh.h"
#include "formats/retarget.h"
#include "store/clip.h"
#include "tmpdb.h"

static void assert_near(const float *a, const float *b, float tol)
{
    float d = glm_vec3_distance((float *)a, (float *)b);

    if (d > tol)
        fail_msg("(%g %g %g) and (%g %g %g) are %g apart, more than %g", a[0], a[1], a[2], b[0],
                 b[1], b[2], d, tol);
}

static const char hand_file[] =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "  OFFSET 0 0 0\n"
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "  JOINT Arm\n"
    "  {\n"
    "    OFFSET 1 0 0\n"
    "    CHANNELS 3 Yrotation Xrotation Zrotation\n"
    "    End Site\n"
    "    {\n"
    "      OFFSET 0 2 0\n"
    "    }\n"
    "  }\n"
    "}\n"
    "MOTION\n"
    "Frames: 2\n"
    "Frame Time: 0.5\n"
    "0 0 0  0 0 0  0 0 0\n"
    "0 1 0  90 0 0  0 90 0\n";

/* Frame 1 by hand: the root at (0, 1, 0) turned 90 degrees about Z takes
 * the arm's offset (1, 0, 0) to (0, 1, 0), so the arm starts at (0, 2, 0);
 * the arm turns 90 about X (its channel order puts X between Y and Z, both
 * 0), taking the End Site (0, 2, 0) to (0, 0, 2), which Rz(90) leaves:
 * the end is at (0, 2, 2). */
static void test_parse_hand_computed(void **state)
{
    struct bvh *b = calloc(1, sizeof(*b));
    char err[256];
    mat4 g[2];
    vec3 end;

    (void)state;
    assert_int_equal(bvh_parse(hand_file, strlen(hand_file), b, err, sizeof(err)), 0);
    assert_int_equal(b->njoints, 2);
    assert_string_equal(b->joints[1].name, "Arm");
    assert_int_equal(b->joints[1].parent, 0);
    assert_int_equal(b->nchannels, 9);
    assert_int_equal(b->joints[1].first, 6);
    assert_int_equal(b->joints[1].channels[0], BVH_YROT);
    assert_int_equal(b->joints[1].channels[1], BVH_XROT);
    assert_int_equal(b->joints[1].channels[2], BVH_ZROT);
    assert_true(b->joints[1].has_end);
    assert_int_equal(b->nframes, 2);
    assert_true(fabs(b->frame_time - 0.5) < 1e-12);
    bvh_fk(b, 0, g);
    assert_near(g[1][3], (vec3){1, 0, 0}, 1e-6f);
    bvh_fk(b, 1, g);
    assert_near(g[0][3], (vec3){0, 1, 0}, 1e-6f);
    assert_near(g[1][3], (vec3){0, 2, 0}, 1e-6f);
    glm_mat4_mulv3(g[1], b->joints[1].end, 1.0f, end);
    assert_near(end, (vec3){0, 2, 2}, 1e-6f);
    bvh_free(b);
    free(b);
}

static void test_parse_refuses(void **state)
{
    static const struct {
        const char *text, *why;
    } cases[] = {
        {"ROOT Hips { OFFSET 0 0 0 }", "line 1: expected HIERARCHY"},
        {"HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 1 Wrotation\n}\n", "line 5: unknown channel"},
        {"HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 x\n", "line 4: expected a number"},
        {"HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 1 Xrotation\n", "ends early"},
        {"HIERARCHY ROOT Hips { OFFSET 0 0 0 CHANNELS 2 Xrotation Xrotation } MOTION Frames: 1 "
         "Frame Time: 0.1 0 0", "twice"},
        {"HIERARCHY ROOT Hips { OFFSET 0 0 0 CHANNELS 3 Xrotation Yrotation Zrotation } MOTION "
         "Frames: 2 Frame Time: 0.1 0 0 0 0 0", "values expected"},
        {"HIERARCHY ROOT Hips { OFFSET 0 0 0 CHANNELS 1 Xrotation } MOTION Frames: 1 Frame Time: "
         "0.1 0 0", "more values"},
        {"HIERARCHY ROOT Hips { OFFSET 0 0 0 CHANNELS 1 Xrotation } MOTION Frames: 90000 Frame "
         "Time: 0.1 0", "do not fit"},
        {"HIERARCHY ROOT Hips { OFFSET 0 0 0 CHANNELS 1 Xrotation } MOTION Frames: 1 Frame Time: "
         "0 0", "Frame Time"},
        {"HIERARCHY ROOT Hips { OFFSET 0 0 0 CHANNELS 1 Xrotation } MOTION Frames: 1 Frame Time: "
         "0.1 nan", "expected a number"},
    };
    struct bvh *b = calloc(1, sizeof(*b));
    char err[256];

    (void)state;
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
        err[0] = '\0';
        assert_int_equal(bvh_parse(cases[i].text, strlen(cases[i].text), b, err, sizeof(err)),
                         -EINVAL);
        if (!strstr(err, cases[i].why))
            fail_msg("case %zu: \"%s\" does not say \"%s\"", i, err, cases[i].why);
        assert_null(b->values);
    }
    free(b);
}

/* A motion of the default skeleton that moves every bone: smooth,
 * different per bone and axis, within +-50 degrees. */
static void make_motion(const struct skel *s, int nframes, struct motion *m)
{
    memset(m, 0, sizeof(*m));
    m->fps = MOTION_FPS;
    m->nbones = s->n;
    m->nframes = nframes;
    m->frames = calloc((size_t)nframes * 3 * (size_t)s->n, sizeof(float));
    m->morphs = calloc(1, sizeof(float));
    for (int f = 0; f < nframes; f++)
        for (int c = 0; c < 3 * s->n; c++)
            m->frames[(size_t)f * 3 * s->n + c] =
                glm_rad(50.0f * sinf(0.37f * (float)c + 0.5f * (float)f));
}

static void test_round_trip(void **state)
{
    struct skel s;
    struct motion m, back;
    struct bvh *b = calloc(1, sizeof(*b));
    int driven[SKEL_MAX_BONES];
    char *text, err[512];
    size_t len;
    mat4 ours[SKEL_MAX_BONES], again[SKEL_MAX_BONES], theirs[BVH_MAX_JOINTS];
    float worst = 0;

    (void)state;
    skel_default(&s);
    make_motion(&s, 9, &m);
    assert_int_equal(bvh_write(&s, &m, &text, &len), 0);
    assert_int_equal(strlen(text), len);
    assert_int_equal(bvh_parse(text, len, b, err, sizeof(err)), 0);
    assert_int_equal(b->njoints, s.n);
    assert_int_equal(b->nframes, 9);
    assert_int_equal(retarget_bvh(b, &s, &back, driven, err, sizeof(err)), 0);
    assert_int_equal(back.nframes, 9);
    assert_int_equal(back.nbones, s.n);
    for (int f = 0; f < 9; f++) {
        skel_fk(&s, &m.frames[(size_t)f * 3 * s.n], ours);
        skel_fk(&s, &back.frames[(size_t)f * 3 * s.n], again);
        bvh_fk(b, f, theirs);
        for (int j = 0; j < b->njoints; j++) {
            int i = skel_find(&s, b->joints[j].name);
            vec3 e1, e2;

            assert_true(i >= 0);
            assert_near(theirs[j][3], ours[i][3], 1e-5f);
            assert_near(again[i][3], ours[i][3], 1e-3f);
            skel_bone_end(&s, ours, i, e1);
            skel_bone_end(&s, again, i, e2);
            assert_near(e2, e1, 1e-3f);
            worst = fmaxf(worst, glm_vec3_distance(e1, e2));
        }
    }
    for (int i = 0; i < s.n; i++)
        assert_int_equal(driven[i], 1);
    print_message("round trip: bone ends within %.2g m\n", (double)worst);
    free(text);
    bvh_free(b);
    free(b);
    motion_free(&m);
    motion_free(&back);
}

/* --- rig families --- */

struct fix_joint {
    const char *name, *parent;
    float offset[3];
    int end;        /* an End Site of `endv` */
    float endv[3];
};

struct rig {
    const char *label;
    const struct fix_joint *joints;
    int njoints;
    const char *order; /* rotation channel order of every joint */
    int root_position;
    int fps, nframes;
    float amplitude; /* degrees */
    const char *turning; /* if set, only this joint moves: Y from 0 to amplitude */
};

static int parent_of(const struct rig *r, int j)
{
    for (int k = 0; k < j && r->joints[j].parent; k++)
        if (strcmp(r->joints[k].name, r->joints[j].parent) == 0)
            return k;
    return -1;
}

static void rig_joint(FILE *f, const struct rig *r, int j)
{
    const struct fix_joint *fj = &r->joints[j];
    int root = parent_of(r, j) < 0;

    fprintf(f, "%s %s\n{\nOFFSET %f %f %f\nCHANNELS %d%s %crotation %crotation %crotation\n",
            root ? "ROOT" : "JOINT", fj->name, fj->offset[0], fj->offset[1], fj->offset[2],
            root && r->root_position ? 6 : 3, root && r->root_position ? " Xposition Yposition Zposition" : "",
            r->order[0], r->order[1], r->order[2]);
    for (int k = j + 1; k < r->njoints; k++)
        if (parent_of(r, k) == j)
            rig_joint(f, r, k);
    if (fj->end)
        fprintf(f, "End Site\n{\nOFFSET %f %f %f\n}\n", fj->endv[0], fj->endv[1], fj->endv[2]);
    fputs("}\n", f);
}

/* Writes the rig (joints listed parent first, each subtree together, so
 * that the file's joint order is the list's) with a motion: every rotation
 * channel a sine of its own phase, fading in and out so that frame 0 is
 * the rest pose. */
static char *rig_text(const struct rig *r)
{
    char *buf;
    size_t size;
    FILE *f = open_memstream(&buf, &size);
    int nch = 3 * r->njoints + (r->root_position ? 3 : 0);

    fputs("HIERARCHY\n", f);
    rig_joint(f, r, 0);
    fprintf(f, "MOTION\nFrames: %d\nFrame Time: %.9f\n", r->nframes, 1.0 / r->fps);
    for (int fr = 0; fr < r->nframes; fr++) {
        for (int c = 0; c < nch; c++) {
            int pos = r->root_position && c < 3, rc = c - (r->root_position ? 3 : 0);
            double v = pos ? r->joints[0].offset[c] + 2.0 * sin(0.1 * fr)
                           : r->amplitude * sin(0.9 * c + 2.0 * GLM_PI * fr / r->nframes) *
                                 sin(GLM_PI * fr / (r->nframes - 1));

            if (r->turning && !pos)
                v = strcmp(r->joints[rc / 3].name, r->turning) == 0 && r->order[rc % 3] == 'Y'
                        ? (double)r->amplitude * fr / (r->nframes - 1)
                        : 0.0;

            fprintf(f, "%s%.4f", c ? " " : "", v);
        }
        fputc('\n', f);
    }
    fclose(f);
    return buf;
}

/* Both sides of a rig from its left side: "Left" names mirrored to
 * "Right", x negated. Names live in `names`. */
static int mirror(const struct fix_joint *centre, int nc, const struct fix_joint *left, int nl,
                  struct fix_joint *out, char (*names)[2][48])
{
    int n = 0;

    for (int i = 0; i < nc; i++)
        out[n++] = centre[i];
    for (int side = 0; side < 2; side++) {
        for (int i = 0; i < nl; i++) {
            struct fix_joint j = left[i];
            const char *pfx = side ? "Right" : "Left";

            for (int k = 0; k < 2; k++) {
                const char *src = k ? left[i].parent : left[i].name;
                const char *at = strstr(src, "Left");

                if (at)
                    snprintf(names[side * nl + i][k], 48, "%.*s%s%s", (int)(at - src), src, pfx, at + 4);
                else
                    snprintf(names[side * nl + i][k], 48, "%s", src);
            }
            j.name = names[side * nl + i][0];
            j.parent = names[side * nl + i][1];
            if (side) {
                j.offset[0] = -j.offset[0];
                j.endv[0] = -j.endv[0];
            }
            out[n++] = j;
        }
    }
    return n;
}

#define MX "mixamorig:"

/* Mixamo's standard skeleton, in centimetres: T-pose, the fingers bent
 * down 14 to 20 degrees at rest, a head-top end joint no bone matches. */
static const struct fix_joint mixamo_centre[] = {
    {MX "Hips", NULL, {0, 100, 0}, 0, {0}},
    {MX "Spine", MX "Hips", {0, 9.9f, 1.2f}, 0, {0}},
    {MX "Spine1", MX "Spine", {0, 11.6f, 0}, 0, {0}},
    {MX "Spine2", MX "Spine1", {0, 13.3f, 0}, 0, {0}},
    {MX "Neck", MX "Spine2", {0, 15, 0}, 0, {0}},
    {MX "Head", MX "Neck", {0, 10, 2}, 0, {0}},
    {MX "HeadTop_End", MX "Head", {0, 18, 0}, 1, {0, 3, 0}},
};

static const struct fix_joint mixamo_left[] = {
    {MX "LeftEye", MX "Head", {3, 7, 8}, 1, {0, 0, 2}},
    {MX "LeftShoulder", MX "Spine2", {6, 9, 0}, 0, {0}},
    {MX "LeftArm", MX "LeftShoulder", {12, 0, 0}, 0, {0}},
    {MX "LeftForeArm", MX "LeftArm", {27, 0, 0}, 0, {0}},
    {MX "LeftHand", MX "LeftForeArm", {27, 0, 0}, 0, {0}},
    {MX "LeftHandThumb1", MX "LeftHand", {3, -1, 3}, 0, {0}},
    {MX "LeftHandThumb2", MX "LeftHandThumb1", {3, -0.8f, 2.5f}, 0, {0}},
    {MX "LeftHandThumb3", MX "LeftHandThumb2", {2.5f, -0.7f, 2}, 1, {2, -0.5f, 1.5f}},
    {MX "LeftHandIndex1", MX "LeftHand", {9.5f, 0.3f, 2.5f}, 0, {0}},
    {MX "LeftHandIndex2", MX "LeftHandIndex1", {3.5f, -1.0f, 0}, 0, {0}},
    {MX "LeftHandIndex3", MX "LeftHandIndex2", {2.5f, -0.8f, 0}, 1, {2, -0.7f, 0}},
    {MX "LeftHandMiddle1", MX "LeftHand", {9.5f, 0.3f, 0.5f}, 0, {0}},
    {MX "LeftHandMiddle2", MX "LeftHandMiddle1", {4, -1.3f, 0}, 0, {0}},
    {MX "LeftHandMiddle3", MX "LeftHandMiddle2", {3, -1, 0}, 1, {2.2f, -0.8f, 0}},
    {MX "LeftHandRing1", MX "LeftHand", {9, 0.2f, -1.5f}, 0, {0}},
    {MX "LeftHandRing2", MX "LeftHandRing1", {3.6f, -1.2f, 0}, 0, {0}},
    {MX "LeftHandRing3", MX "LeftHandRing2", {2.6f, -0.9f, 0}, 1, {2, -0.7f, 0}},
    {MX "LeftHandPinky1", MX "LeftHand", {8.5f, 0, -3.2f}, 0, {0}},
    {MX "LeftHandPinky2", MX "LeftHandPinky1", {2.7f, -1, 0}, 0, {0}},
    {MX "LeftHandPinky3", MX "LeftHandPinky2", {2, -0.7f, 0}, 1, {1.8f, -0.6f, 0}},
    {MX "LeftUpLeg", MX "Hips", {9, -6, 0}, 0, {0}},
    {MX "LeftLeg", MX "LeftUpLeg", {0, -42, 0}, 0, {0}},
    {MX "LeftFoot", MX "LeftLeg", {0, -42, 0}, 0, {0}},
    {MX "LeftToeBase", MX "LeftFoot", {0, -6, 13}, 1, {0, 0, 6}},
};

/* A mocap rig that names the arm's joints: its shoulder is our upper arm,
 * the arms hang at rest, no fingers, no collarbones, one chest bone. */
static const struct fix_joint elbow_centre[] = {
    {"Hips", NULL, {0, 95, 0}, 0, {0}},
    {"Spine", "Hips", {0, 10, 0}, 0, {0}},
    {"Chest", "Spine", {0, 24, 0}, 0, {0}},
    {"Neck", "Chest", {0, 24, 0}, 0, {0}},
    {"Head", "Neck", {0, 9, 0}, 1, {0, 18, 0}},
};

static const struct fix_joint elbow_left[] = {
    {"LeftShoulder", "Chest", {18, 24, 0}, 0, {0}},
    {"LeftElbow", "LeftShoulder", {0, -28, 0}, 0, {0}},
    {"LeftWrist", "LeftElbow", {0, -25, 0}, 1, {0, -9, 0}},
    {"LeftHip", "Hips", {9, -3, 0}, 0, {0}},
    {"LeftKnee", "LeftHip", {0, -42, 0}, 0, {0}},
    {"LeftAnkle", "LeftKnee", {0, -42, 0}, 0, {0}},
    {"LeftToe", "LeftAnkle", {0, -5, 12}, 1, {0, 0, 6}},
};

/* A dance capture: buttock joints between the hips and the legs. */
static const struct fix_joint dance_centre[] = {
    {"Hips", NULL, {0, 95, 0}, 0, {0}},
    {"Spine", "Hips", {0, 10, 0}, 0, {0}},
    {"Spine1", "Spine", {0, 12, 0}, 0, {0}},
    {"Spine2", "Spine1", {0, 12, 0}, 0, {0}},
    {"Neck", "Spine2", {0, 14, 0}, 0, {0}},
    {"Head", "Neck", {0, 9, 0}, 1, {0, 18, 0}},
};

static const struct fix_joint dance_left[] = {
    {"LeftShoulder", "Spine2", {2.5f, 11.5f, 0}, 0, {0}},
    {"LeftArm", "LeftShoulder", {15.5f, 1.5f, 0}, 0, {0}},
    {"LeftForeArm", "LeftArm", {28, 0, 0}, 0, {0}},
    {"LeftHand", "LeftForeArm", {25, 0, 0}, 1, {9, 0, 0}},
    {"LeftButtock", "Hips", {5, -2, -5}, 0, {0}},
    {"LeftUpLeg", "LeftButtock", {4, -1, 5}, 0, {0}},
    {"LeftLeg", "LeftUpLeg", {0, -42, 0}, 0, {0}},
    {"LeftFoot", "LeftLeg", {0, -42, 0}, 0, {0}},
    {"LeftToeBase", "LeftFoot", {0, -5, 12}, 1, {0, 0, 6}},
};

/* A bone of ours and its child, and the rig's joints for them. */
struct pair {
    const char *ours, *ours_child, *theirs, *theirs_child;
};

#define N(a) ((int)(sizeof(a) / sizeof((a)[0])))

static int joint_index(const struct bvh *b, const char *name)
{
    for (int j = 0; j < b->njoints; j++)
        if (strcmp(b->joints[j].name, name) == 0)
            return j;
    fail_msg("no joint %s", name);
    return -1;
}

/* Retargets the rig and checks the frame count and, frame by frame, that
 * each pair points the same way in our skeleton as in the rig. */
static void check_rig(const struct rig *r, const struct pair *pairs, int npairs, int want_frames,
                      int *driven, struct motion *m)
{
    struct skel s;
    struct bvh *b = calloc(1, sizeof(*b));
    char *text = rig_text(r), err[512];
    mat4 ours[SKEL_MAX_BONES], theirs[BVH_MAX_JOINTS];
    float worst = 0;

    skel_default(&s);
    assert_int_equal(bvh_parse(text, strlen(text), b, err, sizeof(err)), 0);
    assert_int_equal(b->njoints, r->njoints);
    if (retarget_bvh(b, &s, m, driven, err, sizeof(err)) < 0)
        fail_msg("%s: %s", r->label, err);
    assert_int_equal(m->fps, 30);
    assert_int_equal(m->nframes, want_frames);
    for (int k = 0; k < m->nframes; k++) {
        int f = k * r->fps / 30;

        skel_fk(&s, &m->frames[(size_t)k * 3 * s.n], ours);
        bvh_fk(b, f, theirs);
        for (int p = 0; p < npairs; p++) {
            vec3 a, c;
            int i = skel_find(&s, pairs[p].ours), ic = skel_find(&s, pairs[p].ours_child);
            int j = joint_index(b, pairs[p].theirs), jc = joint_index(b, pairs[p].theirs_child);
            float angle;

            glm_vec3_sub(ours[ic][3], ours[i][3], a);
            glm_vec3_sub(theirs[jc][3], theirs[j][3], c);
            angle = glm_deg(glm_vec3_angle(a, c));
            worst = fmaxf(worst, angle);
            if (angle > 0.5f)
                fail_msg("%s frame %d: %s points %.2f degrees off %s", r->label, k, pairs[p].ours,
                         (double)angle, pairs[p].theirs);
        }
    }
    print_message("%s: %d frames, bones within %.3f degrees of the rig's\n", r->label, m->nframes,
                  (double)worst);
    free(text);
    bvh_free(b);
    free(b);
}

static void test_mixamo(void **state)
{
    static char names[64][2][48];
    struct fix_joint joints[64];
    int n = mirror(mixamo_centre, N(mixamo_centre), mixamo_left, N(mixamo_left), joints, names);
    struct rig r = {"mixamo", joints, n, "ZYX", 1, 30, 20, 40, NULL};
    static const struct pair pairs[] = {
        {"spine", "chest", MX "Spine", MX "Spine1"},
        {"chest", "upperChest", MX "Spine1", MX "Spine2"},
        {"neck", "head", MX "Neck", MX "Head"},
        {"leftShoulder", "leftUpperArm", MX "LeftShoulder", MX "LeftArm"},
        {"leftUpperArm", "leftLowerArm", MX "LeftArm", MX "LeftForeArm"},
        {"rightLowerArm", "rightHand", MX "RightForeArm", MX "RightHand"},
        {"leftThumbMetacarpal", "leftThumbProximal", MX "LeftHandThumb1", MX "LeftHandThumb2"},
        {"leftIndexProximal", "leftIndexIntermediate", MX "LeftHandIndex1", MX "LeftHandIndex2"},
        {"leftIndexIntermediate", "leftIndexDistal", MX "LeftHandIndex2", MX "LeftHandIndex3"},
        {"rightLittleProximal", "rightLittleIntermediate", MX "RightHandPinky1", MX "RightHandPinky2"},
        {"rightUpperLeg", "rightLowerLeg", MX "RightUpLeg", MX "RightLeg"},
        {"leftLowerLeg", "leftFoot", MX "LeftLeg", MX "LeftFoot"},
    };
    struct skel s;
    struct motion m;
    int driven[SKEL_MAX_BONES], nd = 0;

    (void)state;
    assert_int_equal(n, 55);
    check_rig(&r, pairs, N(pairs), 20, driven, &m);
    skel_default(&s);
    for (int i = 0; i < s.n; i++)
        nd += driven[i];
    /* 54 of 55 joints map (not HeadTop_End); our jaw has no joint. */
    assert_int_equal(nd, 54);
    assert_int_equal(driven[skel_find(&s, "jaw")], 0);
    motion_free(&m);
}

static void test_elbow_rig_hanging_arms(void **state)
{
    static char names[64][2][48];
    struct fix_joint joints[64];
    int n = mirror(elbow_centre, N(elbow_centre), elbow_left, N(elbow_left), joints, names);
    struct rig r = {"mocap (elbow names)", joints, n, "ZXY", 1, 60, 31, 35, NULL};
    static const struct pair pairs[] = {
        {"neck", "head", "Neck", "Head"},
        {"leftUpperArm", "leftLowerArm", "LeftShoulder", "LeftElbow"},
        {"leftLowerArm", "leftHand", "LeftElbow", "LeftWrist"},
        {"rightUpperArm", "rightLowerArm", "RightShoulder", "RightElbow"},
        {"rightLowerArm", "rightHand", "RightElbow", "RightWrist"},
        {"leftUpperLeg", "leftLowerLeg", "LeftHip", "LeftKnee"},
        {"rightLowerLeg", "rightFoot", "RightKnee", "RightAnkle"},
    };
    struct skel s;
    struct motion m;
    mat4 g[SKEL_MAX_BONES];
    int driven[SKEL_MAX_BONES];
    vec3 arm, hand;

    (void)state;
    assert_int_equal(n, 19);
    /* 0.5 s at 60 fps: 31 frames become 16 at 30. */
    check_rig(&r, pairs, N(pairs), 16, driven, &m);
    skel_default(&s);
    /* Frame 0 is the rig's rest: our arms hang straight down. */
    skel_fk(&s, m.frames, g);
    glm_vec3_sub(g[skel_find(&s, "leftLowerArm")][3], g[skel_find(&s, "leftUpperArm")][3], arm);
    glm_vec3_normalize(arm);
    assert_near(arm, (vec3){0, -1, 0}, 1e-3f);
    skel_bone_end(&s, g, skel_find(&s, "rightHand"), hand);
    assert_true(hand[1] < g[skel_find(&s, "rightUpperArm")][3][1] - 0.5f);
    /* The collarbone and upper chest sit between driven bones; the
     * fingers, eyes and jaw have nothing to follow. */
    assert_int_equal(driven[skel_find(&s, "leftShoulder")], 1);
    assert_int_equal(driven[skel_find(&s, "upperChest")], 1);
    assert_int_equal(driven[skel_find(&s, "leftIndexProximal")], 0);
    assert_int_equal(driven[skel_find(&s, "rightThumbDistal")], 0);
    assert_int_equal(driven[skel_find(&s, "jaw")], 0);
    motion_free(&m);
}

static void test_dance_120fps_buttocks(void **state)
{
    static char names[64][2][48];
    struct fix_joint joints[64];
    int n = mirror(dance_centre, N(dance_centre), dance_left, N(dance_left), joints, names);
    struct rig r = {"dance (120 fps)", joints, n, "YXZ", 0, 120, 121, 45, NULL};
    static const struct pair pairs[] = {
        {"leftUpperLeg", "leftLowerLeg", "LeftUpLeg", "LeftLeg"},
        {"rightUpperLeg", "rightLowerLeg", "RightUpLeg", "RightLeg"},
        {"rightLowerLeg", "rightFoot", "RightLeg", "RightFoot"},
        {"leftUpperArm", "leftLowerArm", "LeftArm", "LeftForeArm"},
        {"rightLowerArm", "rightHand", "RightForeArm", "RightHand"},
        {"neck", "head", "Neck", "Head"},
    };
    struct motion m;
    int driven[SKEL_MAX_BONES];

    (void)state;
    /* One second at 120 fps: 31 frames at 30. */
    check_rig(&r, pairs, N(pairs), 31, driven, &m);
    motion_free(&m);
}

static void test_unmapped_rig_refused(void **state)
{
    static const struct fix_joint joints[] = {
        {"Root", NULL, {0, 90, 0}, 0, {0}},
        {"Bone1", "Root", {0, 10, 0}, 0, {0}},
        {"Bone2", "Bone1", {0, 10, 0}, 1, {0, 10, 0}},
    };
    struct rig r = {"unmapped", joints, 3, "ZXY", 1, 30, 3, 10, NULL};
    struct skel s;
    struct bvh *b = calloc(1, sizeof(*b));
    struct motion m;
    int driven[SKEL_MAX_BONES];
    char *text = rig_text(&r), err[512];

    (void)state;
    skel_default(&s);
    assert_int_equal(bvh_parse(text, strlen(text), b, err, sizeof(err)), 0);
    assert_int_equal(retarget_bvh(b, &s, &m, driven, err, sizeof(err)), -EINVAL);
    assert_non_null(strstr(err, "hips, leftUpperArm, leftLowerArm, leftHand"));
    assert_non_null(strstr(err, "Root, Bone1, Bone2"));
    assert_null(m.frames);
    free(text);
    bvh_free(b);
    free(b);
}

/* A recorded transition as BVH feeds koef as its Motion JSON twin does:
 * the dance rig's left forearm turns 90 degrees about the vertical in 21
 * frames at 60 fps (11 at 30). The farthest bone end past our elbow is the
 * middle fingertip, r = hypot(0.44, 0.01) m from it (skeleton.c), so it
 * travels L = 2 r sin(45 deg) and koef = 10 / L. A rig that does not map is
 * refused with its joints, and nothing is stored. */
static void test_clip_koef_from_bvh(void **state)
{
    static char names[64][2][48];
    struct fix_joint joints[64];
    int n = mirror(dance_centre, N(dance_centre), dance_left, N(dance_left), joints, names);
    struct rig r = {"turn", joints, n, "ZXY", 1, 60, 21, 90, "LeftForeArm"};
    static const struct fix_joint odd_joints[] = {
        {"Root", NULL, {0, 90, 0}, 0, {0}},
        {"Bone1", "Root", {0, 10, 0}, 1, {0, 10, 0}},
    };
    struct rig odd = {"odd", odd_joints, 2, "ZXY", 1, 30, 3, 10, NULL};
    const float want = 10.0f / (2.0f * hypotf(0.44f, 0.01f) * sinf(GLM_PI_4f));
    struct tmpdb db;
    struct store *st = NULL;
    struct avatar a;
    json_t *frames = json_array(), *motion;
    char *text = rig_text(&r), *odd_text = rig_text(&odd), err[640];
    float koef = 0;
    int nclips = 0;

    (void)state;
    for (int f = 0; f < 11; f++)
        json_array_append_new(frames, json_pack("[f, f, f]", 0.0, 9.0 * f, 0.0));
    motion = json_pack("{s:i, s:[s], s:o}", "fps", 30, "bones", "leftLowerArm", "frames", frames);
    assert_int_equal(tmpdb_open(&db, &st), 0);
    assert_int_equal(avatar_generate(&a), 0);
    assert_int_equal(store_avatar_put(st, &a), 0);

    assert_int_equal(clip_import_bvh(st, &a, "turn.bvh", text, strlen(text), err, sizeof(err)), 0);
    assert_int_equal(clip_koef(st, &a, &koef, &nclips), 0);
    assert_int_equal(nclips, 1);
    print_message("koef by hand %.4f, from the BVH clip %.4f\n", (double)want, (double)koef);
    assert_true(fabsf(koef - want) < 1e-3f * want);

    assert_int_equal(clip_import_bvh(st, &a, "odd.bvh", odd_text, strlen(odd_text), err, sizeof(err)),
                     -EINVAL);
    assert_non_null(strstr(err, "bvh: "));
    assert_non_null(strstr(err, "Root, Bone1"));

    /* Both clips give the same k / L: the estimate over them is unchanged. */
    assert_int_equal(clip_import(st, &a, "turn.json", motion, err, sizeof(err)), 0);
    assert_int_equal(clip_koef(st, &a, &koef, &nclips), 0);
    assert_int_equal(nclips, 2);
    assert_true(fabsf(koef - want) < 1e-3f * want);

    json_decref(motion);
    free(text);
    free(odd_text);
    avatar_free(&a);
    store_close(st);
    tmpdb_remove(&db);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_parse_hand_computed),
        cmocka_unit_test(test_parse_refuses),
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_mixamo),
        cmocka_unit_test(test_elbow_rig_hanging_arms),
        cmocka_unit_test(test_dance_120fps_buttocks),
        cmocka_unit_test(test_unmapped_rig_refused),
        cmocka_unit_test(test_clip_koef_from_bvh),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
