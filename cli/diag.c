/* Messages to the user: one line each on stderr, so that stdout carries only results. */
#include "diag.h"

#include <stdarg.h>
#include <stdio.h>

void diag_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("dosesim: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

void diag_located(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}
