/* libFuzzer harness: the notation. Bytes -> JSON -> desc_parse against the
 * seed inventory (schema/seed/inventory.json, or $ZHEST_SCHEMA's). */
#include <stddef.h>
#include <stdint.h>

#include <jansson.h>

#include "inventory.h"
#include "notation/desc.h"

static struct inventory inv;

FUZZ_INITIALIZE_INVENTORY("fuzz_desc", inv)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    json_t *j = json_loadb((const char *)data, size, JSON_REJECT_DUPLICATES, NULL);
    struct desc d;
    struct desc_error err;

    if (j) {
        desc_parse(j, &inv, &d, &err);
        json_decref(j);
    }
    return 0;
}
