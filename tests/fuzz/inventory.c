/* The harnesses' shared set-up (see inventory.h). */
#include "inventory.h"

#include <stdio.h>
#include <stdlib.h>

#include <jansson.h>

void fuzz_inventory(const char *who, struct inventory *inv)
{
    const char *dir = getenv("ZHEST_SCHEMA") ? getenv("ZHEST_SCHEMA") : "schema";
    char path[4096], err[256] = "";
    json_t *doc;

    snprintf(path, sizeof path, "%s/seed/inventory.json", dir);
    doc = json_load_file(path, 0, NULL);
    if (!doc || inv_load(doc, inv, err, sizeof err) < 0) {
        fprintf(stderr, "%s: %s: cannot load the inventory %s\n", who, path, err);
        exit(1);
    }
    json_decref(doc);
}
