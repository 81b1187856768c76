/* Cost of one movement_at sample, per kind, at normal speed and
 * intermittent (which measures the path on every call). Prints figures,
 * asserts nothing. */
#include <stdio.h>
#include <time.h>

#include "engine/movement.h"
#include "notation/phon.h"

#define SAMPLES 200000

static double now_ns(void)
{
    struct timespec ts;

    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

/* ns per sample over SAMPLES samples spread across the movement; the sum of
 * the samples goes to *sink so the calls are not optimised away. */
static int bench(const struct desc_movement *m, double *ns, float *sink)
{
    vec3 p;
    double start = now_ns();

    for (int i = 0; i < SAMPLES; i++) {
        int rc = movement_at(m, i % 2 ? 1.0f : -1.0f, (float)i / (SAMPLES - 1), p);

        if (rc)
            return rc;
        *sink += p[0] + p[1] + p[2];
    }
    *ns = (now_ns() - start) / SAMPLES;
    return 0;
}

int main(void)
{
    float sink = 0;

    printf("movement_at, ns per sample (repeat 2, size 0.2 m)\n");
    printf("%-22s %10s %14s\n", "kind", "normal", "intermittent");
    for (int i = 0; i < MOVE_N + PATH_N; i++) {
        int dir = i < MOVE_N;
        struct desc_movement m = {dir ? i : -1, dir ? -1 : i - MOVE_N, 0.2f, 2, SPEED_NORMAL};
        double normal, inter;

        if (bench(&m, &normal, &sink))
            return 1;
        m.speed = SPEED_INTERMITTENT;
        if (bench(&m, &inter, &sink))
            return 1;
        printf("%-22s %10.1f %14.1f\n",
               dir ? phon_id(PHON_MOVE, i) : phon_id(PHON_PATH, i - MOVE_N), normal, inter);
    }
    printf("(checksum %g)\n", sink);
    return 0;
}
