/* libFuzzer harness: BVH, as a recorded sign is uploaded (POST
 * /api/v1/signs.bvh, zhestd sign import): bytes -> bvh_parse -> forward
 * kinematics of the rest pose and the first and last frames -> retarget
 * onto the default avatar's skeleton. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "formats/bvh.h"
#include "formats/retarget.h"
#include "model/avatar.h"

static struct avatar av;
static struct bvh b;              /* large: off the stack */
static mat4 global[BVH_MAX_JOINTS];

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    if (avatar_generate(&av) < 0) {
        fprintf(stderr, "fuzz_bvh: cannot make the default avatar\n");
        exit(1);
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[512];
    int driven[SKEL_MAX_BONES];
    struct motion m;

    if (bvh_parse((const char *)data, size, &b, err, sizeof err) < 0)
        return 0;
    bvh_fk(&b, -1, global);
    if (b.nframes > 0) {
        bvh_fk(&b, 0, global);
        bvh_fk(&b, b.nframes - 1, global);
    }
    if (retarget_bvh(&b, &av.skel, &m, driven, err, sizeof err) == 0)
        motion_free(&m);
    bvh_free(&b);
    return 0;
}
