#include "net/param.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#define DECIMAL_MAX 32

static size_t digits(const char *s)
{
    return strspn(s, "0123456789");
}

int param_decimal(const char *s, double *out)
{
    size_t whole = s ? digits(s) : 0, frac = 0;

    if (whole == 0 || strlen(s) > DECIMAL_MAX)
        return -EINVAL;
    if (s[whole] == '.' && (frac = digits(s + whole + 1)) == 0)
        return -EINVAL;
    if (s[whole + (frac ? frac + 1 : 0)] != '\0')
        return -EINVAL;
    *out = strtod(s, NULL); /* now only digits and a point: plain decimal */
    return 0;
}

int param_list_has_empty(const char *s)
{
    size_t n = strlen(s);

    return n == 0 || s[0] == ',' || s[n - 1] == ',' || strstr(s, ",,") != NULL;
}
