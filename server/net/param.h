/* param: strict readers of query-string values. strtod and strtol take far
 * more than a person would type into a URL (leading spaces, signs, hex
 * floats such as 0x1p-2, exponents); these take plain decimals only. */
#ifndef ZHEST_PARAM_H
#define ZHEST_PARAM_H

/* Reads a plain decimal ("1", "0.25": digits, at most one point with
 * digits on both sides, 32 characters at most) into *out. Returns 0 or
 * -EINVAL. */
int param_decimal(const char *s, double *out);

/* Whether the comma-separated list s has an empty item (",,", or a comma
 * first or last). */
int param_list_has_empty(const char *s);

#endif
