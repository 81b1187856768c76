/* Unit tests of the sentence's transition memo: a pair of poses planned
 * once is asked for again and not planned again, and the sentence built
 * from kept plans is the one built without them, frame for frame. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "engine/collide.h"
#include "engine/sequence.h"
#include "model/avatar.h"

#define KEPT_MAX 16

static struct avatar avatar;
static struct collide_body body;

/* A memo of its own for the test: plans in an array, found by the two
 * poses bit for bit, and counts of what was asked and kept. */
struct kept {
    int n, gets, hits, puts;
    struct {
        float *from, *to, *frames;
        int nframes, via;
    } plan[KEPT_MAX];
};

static int kept_get(void *ctx, const struct seq_plan_key *k, float **frames, int *nframes, int *via)
{
    struct kept *m = ctx;
    size_t row = sizeof(float) * (size_t)k->nchan;

    m->gets++;
    for (int i = 0; i < m->n; i++) {
        size_t bytes = row * (size_t)m->plan[i].nframes;

        if (memcmp(m->plan[i].from, k->from, row) != 0 || memcmp(m->plan[i].to, k->to, row) != 0)
            continue;
        *frames = malloc(bytes ? bytes : 1);
        assert_non_null(*frames);
        memcpy(*frames, m->plan[i].frames, bytes);
        *nframes = m->plan[i].nframes;
        *via = m->plan[i].via;
        m->hits++;
        return 0;
    }
    return -ENOENT;
}

static float *copy(const float *x, size_t n)
{
    float *c = malloc(sizeof(float) * (n ? n : 1));

    assert_non_null(c);
    memcpy(c, x, sizeof(float) * n);
    return c;
}

static void kept_put(void *ctx, const struct seq_plan_key *k, const float *frames, int nframes, int via)
{
    struct kept *m = ctx;

    assert_true(m->n < KEPT_MAX);
    m->puts++;
    m->plan[m->n].from = copy(k->from, (size_t)k->nchan);
    m->plan[m->n].to = copy(k->to, (size_t)k->nchan);
    m->plan[m->n].frames = copy(frames, (size_t)k->nchan * (size_t)nframes);
    m->plan[m->n].nframes = nframes;
    m->plan[m->n].via = via;
    m->n++;
}

static void kept_free(struct kept *m)
{
    for (int i = 0; i < m->n; i++) {
        free(m->plan[i].from);
        free(m->plan[i].to);
        free(m->plan[i].frames);
    }
}

/* A one-frame motion: the T-pose with one forearm bent by deg about Y. */
static void pose(struct motion *m, const char *bone, float deg)
{
    memset(m, 0, sizeof(*m));
    m->fps = MOTION_FPS;
    m->nbones = avatar.skel.n;
    m->nframes = 1;
    m->frames = calloc((size_t)avatar.skel.n * 3, sizeof(float));
    m->morphs = calloc(1, sizeof(float));
    assert_non_null(m->frames);
    assert_non_null(m->morphs);
    if (bone)
        m->frames[3 * skel_find(&avatar.skel, bone) + 1] = glm_rad(deg);
}

static void build(const struct seq_memo *memo, struct motion *out)
{
    static struct motion neutral, a, b;
    struct seq_part posture = {.m = &neutral, .sign = 1, .gloss = "P", .kind = "posture", .word = -1};
    struct seq_part parts[4] = {
        {.m = &a, .sign = 2, .gloss = "A", .kind = "sign", .word = -1},
        {.m = &b, .sign = 3, .gloss = "B", .kind = "sign", .word = -1},
        {.m = &a, .sign = 2, .gloss = "A", .kind = "sign", .word = -1},
        {.m = &b, .sign = 3, .gloss = "B", .kind = "sign", .word = -1},
    };
    struct seq_opts o = {.memo = memo, .mode = TRANSITION_LINEAR, .koef = 30.0f, .fps = 30,
                         .speed = 1.0f};
    json_t *segs = NULL;

    if (!neutral.frames) {
        pose(&neutral, NULL, 0.0f);
        pose(&a, "rightLowerArm", -40.0f);
        pose(&b, "leftLowerArm", 40.0f);
    }
    assert_int_equal(sequence_build(&body, &avatar.skel, &posture, parts, 4, &o, out, &segs), 0);
    json_decref(segs);
    if (!memo) {
        motion_free(&neutral);
        motion_free(&a);
        motion_free(&b);
    }
}

/* P A B A B P: five transitions over four pairs (A -> B twice). */
static void test_a_pair_is_planned_once(void **state)
{
    struct kept m = {0};
    struct seq_memo memo = {.ctx = &m, .get = kept_get, .put = kept_put};
    struct motion first, again, plain;

    (void)state;
    assert_int_equal(avatar_generate(&avatar), 0);
    assert_int_equal(collide_init(&avatar, &body), 0);
    build(&memo, &first);
    assert_int_equal(m.gets, 5);
    assert_int_equal(m.puts, 4);
    assert_int_equal(m.hits, 1);
    build(&memo, &again);
    assert_int_equal(m.gets, 10);
    assert_int_equal(m.puts, 4);
    assert_int_equal(m.hits, 6);
    build(NULL, &plain);
    assert_int_equal(first.nframes, plain.nframes);
    assert_int_equal(again.nframes, plain.nframes);
    assert_memory_equal(first.frames, plain.frames, sizeof(float) * (size_t)plain.nframes * (size_t)avatar.skel.n * 3);
    assert_memory_equal(again.frames, plain.frames, sizeof(float) * (size_t)plain.nframes * (size_t)avatar.skel.n * 3);
    motion_free(&first);
    motion_free(&again);
    motion_free(&plain);
    kept_free(&m);
    avatar_free(&avatar);
}

/* A forearm bent 0, 10 and 35 degrees in three frames: its fastest step
 * is the second, 25 degrees (the forearm and the hand below it turn by
 * that much; nothing else moves). A pose held still has none, nor a step
 * between two key states. */
static void test_fastest_step(void **state)
{
    struct motion m, still;
    int fore;

    (void)state;
    assert_int_equal(avatar_generate(&avatar), 0);
    pose(&m, NULL, 0.0f);
    pose(&still, "rightLowerArm", 30.0f);
    fore = skel_find(&avatar.skel, "rightLowerArm");
    free(m.frames);
    m.nframes = 3;
    m.frames = calloc((size_t)avatar.skel.n * 9, sizeof(float));
    assert_non_null(m.frames);
    m.frames[3 * avatar.skel.n + 3 * fore + 1] = glm_rad(10.0f);
    m.frames[6 * avatar.skel.n + 3 * fore + 1] = glm_rad(35.0f);
    assert_float_equal(sequence_fastest(&avatar.skel, &m), 25.0f, 1e-3f);
    assert_float_equal(sequence_fastest(&avatar.skel, &still), 0.0f, 0.0f);
    /* The same bend ending at a key state is a step between two phases,
     * which a sentence times as a transition: no movement is left. */
    m.nkeys = 2;
    m.key_frames = (int[]){0, 2};
    assert_float_equal(sequence_fastest(&avatar.skel, &m), 0.0f, 0.0f);
    m.nkeys = 0;
    m.key_frames = NULL;
    motion_free(&m);
    motion_free(&still);
    avatar_free(&avatar);
}

/* A two-phase sign made by hand: the forearm straight, held 15 frames,
 * then bent 60 degrees in a 30-frame step (citation timing) to its second
 * key state, held 15. In a sentence of two the step takes what formula
 * (4) gives the same two poses at koef 1 (the hand moves under 0.5 m: 1
 * frame, raised to SEQUENCE_STEP_LEAST), or more so that no joint turns
 * past TRANSITION_STEP (19.5 deg): ceil(60 / 19.5) = 4 equal steps of 15
 * degrees, after the first key's 2-frame hold. Alone it keeps its 30. */
static void test_step_between_phases(void **state)
{
    struct motion neutral, two, out;
    struct seq_part posture = {.m = &neutral, .sign = 1, .gloss = "P", .kind = "posture", .word = -1};
    struct seq_part parts[2] = {{.m = &two, .sign = 2, .gloss = "T", .kind = "sign", .word = -1},
                                {.m = &two, .sign = 2, .gloss = "T", .kind = "sign", .word = -1}};
    struct seq_opts o = {.mode = TRANSITION_LINEAR, .koef = 1.0f, .fps = 30, .speed = 1.0f};
    int key_frames[2] = {0, 45}, fore;
    size_t n;
    json_t *segs = NULL, *keys;

    (void)state;
    assert_int_equal(avatar_generate(&avatar), 0);
    assert_int_equal(collide_init(&avatar, &body), 0);
    fore = skel_find(&avatar.skel, "rightLowerArm");
    n = 3 * (size_t)avatar.skel.n;
    pose(&neutral, NULL, 0.0f);
    pose(&two, NULL, 0.0f);
    free(two.frames);
    free(two.morphs);
    two.nframes = 61;
    two.frames = calloc(n * 61, sizeof(float));
    two.morphs = calloc(61, sizeof(float));
    assert_non_null(two.frames);
    assert_non_null(two.morphs);
    for (int f = 16; f < 61; f++)
        two.frames[(size_t)f * n + 3 * (size_t)fore + 1] =
            glm_rad(-60.0f) * (f >= 45 ? 1.0f : 0.5f - 0.5f * cosf(GLM_PIf * (float)(f - 15) / 30.0f));
    two.nkeys = 2;
    two.key_frames = key_frames;
    assert_int_equal(sequence_build(&body, &avatar.skel, &posture, parts, 2, &o, &out, &segs), 0);
    keys = json_object_get(json_array_get(segs, 2), "keys");
    assert_string_equal(json_string_value(json_object_get(json_array_get(segs, 2), "gloss")), "T");
    assert_int_equal(json_integer_value(json_array_get(keys, 1)) - json_integer_value(json_array_get(keys, 0)), 2 + 4);
    for (int i = 1; i <= 4; i++)
        assert_float_equal(glm_deg(out.frames[(size_t)(json_integer_value(json_array_get(keys, 0)) + 2 + i) * n +
                                              3 * (size_t)fore + 1]),
                           -15.0f * (float)i, 1e-3f);
    json_decref(segs);
    motion_free(&out);
    assert_int_equal(sequence_build(&body, &avatar.skel, &posture, parts, 1, &o, &out, &segs), 0);
    keys = json_object_get(json_array_get(segs, 2), "keys");
    assert_int_equal(json_integer_value(json_array_get(keys, 1)) - json_integer_value(json_array_get(keys, 0)), 45);
    json_decref(segs);
    motion_free(&out);
    two.key_frames = NULL;
    two.nkeys = 0;
    motion_free(&two);
    motion_free(&neutral);
    avatar_free(&avatar);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_pair_is_planned_once),
        cmocka_unit_test(test_fastest_step),
        cmocka_unit_test(test_step_between_phases),
    };

    return cmocka_run_group_tests_name("sequence", tests, NULL, NULL);
}
