/* Synthesis figures: the time to synthesise each seed sign on the default
 * avatar (per sign over the lexicon), and to build sentences of 1, 10 and
 * 50 signs in-process (transitions planned, collisions checked). Prints;
 * asserts nothing. Run from the repository root (make bench). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "engine/collide.h"
#include "notation/desc.h"
#include "notation/inv.h"
#include "engine/sequence.h"
#include "engine/synth.h"

#define MAX_SIGNS 256

static double now_ms(void)
{
    struct timespec t;

    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec / 1e6;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;

    return x < y ? -1 : x > y;
}

int main(void)
{
    static struct motion made[MAX_SIGNS];
    static double took[MAX_SIGNS];
    struct avatar a;
    struct inventory inv;
    struct collide_body cb;
    struct motion neutral;
    char err[256];
    json_t *doc = json_load_file("schema/seed/inventory.json", 0, NULL);
    json_t *demo = json_load_file("schema/seed/signs.json", 0, NULL);
    json_t *lex = json_load_file("schema/seed/lexicon.json", 0, NULL), *e;
    size_t i;
    int n = 0;
    double total = 0, slowest_ms = -1;
    const char *slowest = "";

    if (!doc || !demo || !lex || avatar_generate(&a) < 0 || inv_load(doc, &inv, err, sizeof(err)) < 0 ||
        collide_init(&a, &cb) < 0 ||
        motion_from_keys(json_object_get(json_array_get(json_object_get(demo, "signs"), 0), "keys"),
                         &a.skel, NULL, a.mesh.nmorphs,
                         (const char(*)[MESH_MORPH_NAME_MAX])a.mesh.morph_names, &neutral, err,
                         sizeof(err)) < 0) {
        fprintf(stderr, "bench_synth: cannot load the seed data (run from the repository root)\n");
        return 1;
    }
    json_array_foreach(json_object_get(lex, "signs"), i, e) {
        struct desc d;
        struct desc_error de;
        double t0 = now_ms();

        if (n == MAX_SIGNS || desc_parse(json_object_get(e, "description"), &inv, &d, &de) < 0 ||
            synth_sign(&d, &cb, neutral.frames, NULL, &made[n], &de) < 0)
            continue;
        took[n] = now_ms() - t0;
        if (took[n] > slowest_ms) {
            slowest_ms = took[n];
            slowest = json_string_value(json_object_get(e, "gloss"));
        }
        total += took[n++];
    }
    qsort(took, (size_t)n, sizeof(took[0]), cmp_double);
    printf("synth_signs %d\n", n);
    printf("synth_ms_per_sign_mean %.2f\n", total / n);
    printf("synth_ms_per_sign_median %.2f\n", took[n / 2]);
    printf("synth_ms_per_sign_max %.2f (%s)\n", took[n - 1], slowest);

    for (int len = 1; len <= 50; len = len == 1 ? 10 : 50) {
        struct seq_part parts[50], posture = {.m = &neutral, .gloss = "neutral", .kind = "posture", .word = -1};
        struct seq_opts o = {.mode = TRANSITION_LINEAR, .koef = TRANSITION_KOEF_DEFAULT, .fps = 30, .speed = 1};
        struct motion out;
        json_t *segs;
        const int reps = len == 50 ? 3 : 10;
        double t0 = now_ms();
        int frames = 0;

        for (int k = 0; k < len; k++)
            parts[k] = (struct seq_part){.m = &made[(k * 7) % n], .gloss = "x", .kind = "sign", .word = -1};
        for (int r = 0; r < reps; r++) {
            if (sequence_build(&cb, &a.skel, &posture, parts, len, &o, &out, &segs) < 0)
                return 1;
            frames = out.nframes;
            motion_free(&out);
            json_decref(segs);
        }
        printf("sequence_%d_signs_ms %.1f (%d frames)\n", len, (now_ms() - t0) / reps, frames);
        if (len == 50)
            break;
    }
    for (int k = 0; k < n; k++)
        motion_free(&made[k]);
    motion_free(&neutral);
    inv_free(&inv);
    avatar_free(&a);
    json_decref(doc);
    json_decref(demo);
    json_decref(lex);
    return 0;
}
