/* Messages to the user: one line each on stderr, so that stdout carries only results. */
#include "diag.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The message with its control bytes shown as \xNN: a configuration file's text reaches the
 * messages (a value that is not a number, an unknown label), and an escape sequence or a
 * carriage return in it must not act on the user's terminal. */
DIAG_PRINTF(2, 0) static void put_message(const char *prefix, const char *fmt, va_list ap)
{
    char fixed[1024];
    va_list again;
    va_copy(again, ap);
    int n = vsnprintf(fixed, sizeof fixed, fmt, ap);
    char *text = fixed;
    if (n >= (int)sizeof fixed && (text = malloc((size_t)n + 1)) != NULL)
        vsnprintf(text, (size_t)n + 1, fmt, again);
    va_end(again);
    if (text == NULL) text = fixed; /* out of memory: the message cut short */
    fputs(prefix, stderr);
    for (const unsigned char *p = (const unsigned char *)text; n > 0 && *p != '\0'; p++) {
        if (*p < 0x20 || *p == 0x7f)
            fprintf(stderr, "\\x%02x", (unsigned)*p);
        else
            fputc(*p, stderr);
    }
    fputc('\n', stderr);
    if (text != fixed) free(text);
}

void diag_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    put_message("dosesim: ", fmt, ap);
    va_end(ap);
}

void diag_located(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    put_message("", fmt, ap);
    va_end(ap);
}

/* errno of the first failed write to stdout (0: none). */
static int stdout_error;

void diag_check_stdout(void)
{
    if (stdout_error == 0 && ferror(stdout)) stdout_error = errno != 0 ? errno : EIO;
}

void diag_flush_stdout(void)
{
    errno = 0;
    if (fflush(stdout) != 0 && stdout_error == 0) stdout_error = errno != 0 ? errno : EIO;
    diag_check_stdout();
}

int diag_finish_stdout(int rc)
{
    diag_flush_stdout();
    if (stdout_error == 0) return rc;
    diag_error("cannot write the standard output: %s", strerror(stdout_error));
    return rc == EXIT_DONE ? EXIT_IO : rc;
}
