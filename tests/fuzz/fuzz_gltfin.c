/* libFuzzer harness: an avatar file, as it is imported (POST
 * /api/v1/avatars, zhestd avatar import): bytes -> gltfin_read (the GLB
 * container, its glTF JSON, the VRM 1.0 / 0.x humanoid, accessors, skins,
 * morphs and the figure brought to the conventions). */
#include <stddef.h>
#include <stdint.h>

#include "formats/gltfin.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct avatar a;
    struct gltf_fault fault;

    if (gltfin_read(data, size, &a, &fault) == 0)
        avatar_free(&a);
    return 0;
}
