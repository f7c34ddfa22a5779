/* format.h - the library's own snprintf for its error messages, and the names the error paths
 * format with: the C library's vsnprintf and snprintf by default (the messages of the default
 * build are exactly those), the library's formatter under DOSE_NO_MALLOC (docs/firmware.md),
 * which references neither the printf family nor an allocator.
 *
 * Conversions: %d %i %u %ld %lu %zu %c %s %% and %e %f %g with a precision; flags - + space 0
 * and a width. A double is converted from its exact decimal value, rounded half to even, as
 * glibc's printf does, so that the messages agree with the default build's to the last digit.
 * Precision above DOSE_FORMAT_MAX_PRECISION is cut to it. */
#ifndef DOSE_TEXT_FORMAT_H
#define DOSE_TEXT_FORMAT_H

#include <stdarg.h>
#include <stddef.h>

#define DOSE_FORMAT_MAX_PRECISION 40

#if defined(__GNUC__)
#define DOSE_FORMAT_ATTR_(f, a) __attribute__((format(printf, f, a)))
#else
#define DOSE_FORMAT_ATTR_(f, a)
#endif

/* As vsnprintf and snprintf: writes at most size bytes, NUL included, and returns the length
 * the whole text has. */
int dose_vformat(char *buf, size_t size, const char *fmt, va_list ap) DOSE_FORMAT_ATTR_(3, 0);
int dose_format(char *buf, size_t size, const char *fmt, ...) DOSE_FORMAT_ATTR_(3, 4);

#ifdef DOSE_NO_MALLOC
#define DOSE_VSNPRINTF dose_vformat
#define DOSE_SNPRINTF dose_format
#else
#include <stdio.h>
#define DOSE_VSNPRINTF vsnprintf
#define DOSE_SNPRINTF snprintf
#endif

#endif /* DOSE_TEXT_FORMAT_H */
