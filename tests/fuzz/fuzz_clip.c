/* libFuzzer harness: clip import. Bytes -> JSON -> clip_import onto the
 * default avatar, into a database in memory. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <jansson.h>

#include "model/avatar.h"
#include "store/clip.h"
#include "store/store.h"

static struct store *st;
static struct avatar av;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    const char *dir = getenv("ZHEST_SCHEMA") ? getenv("ZHEST_SCHEMA") : "schema";
    char err[256] = "";

    (void)argc;
    (void)argv;
    if (store_open(":memory:", dir, &st, err, sizeof err) < 0 || avatar_generate(&av) < 0) {
        fprintf(stderr, "fuzz_clip: cannot set up: %s\n", err);
        exit(1);
    }
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    json_t *j = json_loadb((const char *)data, size, 0, NULL);
    char err[256];

    if (j) {
        clip_import(st, &av, "fuzz", j, err, sizeof err);
        json_decref(j);
    }
    return 0;
}
