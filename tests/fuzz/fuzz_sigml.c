/* libFuzzer harness: SiGML, as the "sigml" field of a sign is read: bytes
 * -> sigml_parse -> each sign's description (sigml_sign_description)
 * against the seed inventory. */
#include <stddef.h>
#include <stdint.h>

#include <jansson.h>

#include "inventory.h"
#include "notation/sigml.h"

static struct inventory inv;

FUZZ_INITIALIZE_INVENTORY("fuzz_sigml", inv)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct sigml_doc doc;
    struct hns_error err;
    char msg[256];

    if (sigml_parse((const char *)data, size, &doc, msg, sizeof msg) < 0)
        return 0;
    for (int i = 0; i < doc.nsigns; i++) {
        json_t *desc = NULL, *notes = json_array();

        if (notes)
            sigml_sign_description(&doc.signs[i], &inv, &desc, notes, &err);
        json_decref(desc);
        json_decref(notes);
    }
    sigml_free(&doc);
    return 0;
}
