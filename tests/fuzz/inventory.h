/* The harnesses' shared set-up: the seed inventory that the notation is
 * read against. */
#ifndef ZHEST_FUZZ_INVENTORY_H
#define ZHEST_FUZZ_INVENTORY_H

#include "notation/inv.h"

/* Loads schema/seed/inventory.json (or $ZHEST_SCHEMA's) into *inv, or
 * exits with a message naming the harness `who`. */
void fuzz_inventory(const char *who, struct inventory *inv);

/* The harness's LLVMFuzzerInitialize when that is all its set-up:
 * fuzz_inventory(who, &inv). */
#define FUZZ_INITIALIZE_INVENTORY(who, inv)               \
    int LLVMFuzzerInitialize(int *argc, char ***argv)     \
    {                                                     \
        (void)argc;                                       \
        (void)argv;                                       \
        fuzz_inventory(who, &(inv));                      \
        return 0;                                         \
    }

#endif
