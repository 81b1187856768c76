/* logline: the daemon's log on stderr, each line formatted first and then
 * written with one write(2), so that lines from many threads never
 * interleave. */
#ifndef ZHEST_LOGLINE_H
#define ZHEST_LOGLINE_H

#include <stdarg.h>

/* Writes one line (a newline is added unless fmt's text ends with one);
 * lines past 2 KiB are cut. */
void logline(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void logline_v(const char *prefix, const char *fmt, va_list ap);

#endif
