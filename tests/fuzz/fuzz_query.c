/* libFuzzer harness: the sequence request's query values as zhestd reads
 * them before looking anything up: a plain decimal (speed), a list of
 * items with none empty (signs), each item folded for the dictionary. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "net/param.h"
#include "notation/text.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *s = malloc(size + 1), folded[512], *save = NULL;
    double v;

    if (!s)
        return 0;
    memcpy(s, data, size);
    s[size] = '\0';
    if (param_decimal(s, &v) == 0 && !(v >= 0.0))
        abort(); /* a plain decimal is never negative or NaN */
    if (!param_list_has_empty(s)) {
        for (char *t = strtok_r(s, ",", &save); t; t = strtok_r(NULL, ",", &save))
            text_fold(t, folded, sizeof folded);
    }
    free(s);
    return 0;
}
