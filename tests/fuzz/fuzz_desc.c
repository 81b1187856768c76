/* libFuzzer harness: the notation. Bytes -> JSON -> desc_parse against the
 * seed inventory (schema/seed/inventory.json, or $ZHEST_SCHEMA's). */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <jansson.h>

#include "notation/desc.h"
#include "notation/inv.h"

static struct inventory inv;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    const char *dir = getenv("ZHEST_SCHEMA") ? getenv("ZHEST_SCHEMA") : "schema";
    char path[4096], err[256];
    json_t *doc;

    (void)argc;
    (void)argv;
    snprintf(path, sizeof path, "%s/seed/inventory.json", dir);
    doc = json_load_file(path, 0, NULL);
    if (!doc || inv_load(doc, &inv, err, sizeof err) < 0) {
        fprintf(stderr, "fuzz_desc: %s: cannot load the inventory\n", path);
        exit(1);
    }
    json_decref(doc);
    return 0;
}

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
