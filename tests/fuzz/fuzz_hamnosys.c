/* libFuzzer harness: HamNoSys strings, as the "hamnosys" field of a sign
 * is read: bytes -> hns_parse -> hnsmap_read against the seed inventory ->
 * desc_parse of what the mapping gives, as /synthesize and POST /signs do
 * next. (hnsmap_write, which reads no outside input, searches handshapes
 * for some 30 ms a sign here: it would cut the harness's speed a
 * hundredfold.) */
#include <stddef.h>
#include <stdint.h>

#include <jansson.h>

#include "inventory.h"
#include "notation/desc.h"
#include "notation/hamnosys.h"
#include "notation/hamnosys_map.h"

static struct inventory inv;
static struct hns_ast ast; /* large: off the stack */

FUZZ_INITIALIZE_INVENTORY("fuzz_hamnosys", inv)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct hns_error err;
    struct desc d;
    struct desc_error derr;
    json_t *desc = NULL, *notes = json_array();

    if (!notes || hns_parse((const char *)data, size, &ast, &err) < 0)
        goto out;
    if (hnsmap_read(&ast, NULL, &inv, &desc, notes, &err) == 0)
        desc_parse(desc, &inv, &d, &derr);
out:
    json_decref(desc);
    json_decref(notes);
    return 0;
}
