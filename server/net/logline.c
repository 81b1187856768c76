#include "net/logline.h"

#include <stdio.h>
#include <unistd.h>

#define LINE_MAX_BYTES 2048

void logline_v(const char *prefix, const char *fmt, va_list ap)
{
    char line[LINE_MAX_BYTES];
    int n = snprintf(line, sizeof line, "%s", prefix ? prefix : "");
    int m = vsnprintf(line + n, sizeof line - (size_t)n, fmt, ap);
    size_t len = (size_t)n + (m > 0 ? (size_t)m : 0);

    if (len > sizeof line - 2)
        len = sizeof line - 2; /* cut: keep room for the newline */
    if (len == 0 || line[len - 1] != '\n')
        line[len++] = '\n';
    /* stderr is the log; a failed write has nowhere else to be told. */
    if (write(STDERR_FILENO, line, len) < 0)
        return;
}

void logline(const char *fmt, ...)
{
    va_list ap;

    va_start(ap, fmt);
    logline_v(NULL, fmt, ap);
    va_end(ap);
}
