/* What newlib asks of the platform, for the parts of it the library pulls in (docs/firmware.md,
 * "What the image takes from newlib"): only _sbrk, for the heap that newlib's number formatting
 * (vsnprintf's %g, through dtoa) allocates from when an error message is written. The heap is a
 * fixed region of cortex-m.ld; its high-water mark is reported by the image. */
#include <errno.h>
#include <stddef.h>
#include <stdint.h>

#include "newlib_glue.h"

extern char __heap_start[], __heap_end[];
static char *heap_top = __heap_start;

void *_sbrk(ptrdiff_t increment);

void *_sbrk(ptrdiff_t increment)
{
    if (increment > __heap_end - heap_top || increment < __heap_start - heap_top) {
        errno = ENOMEM;
        return (void *)-1;
    }
    char *previous = heap_top;
    heap_top += increment;
    return previous;
}

size_t heap_used(void) { return (size_t)(heap_top - __heap_start); }

/* The rest is newlib's file layer, which its string formatting links (vsnprintf goes through
 * the FILE machinery of an in-memory stream) but never calls for a string, and abort(), which
 * its dtoa calls when malloc fails. A firmware image has no files: each call fails as a file
 * system would that has none, and _exit ends the run with the status. */
struct stat;
int _write(int fd, const void *buffer, size_t count);
int _read(int fd, void *buffer, size_t count);
int _close(int fd);
int _lseek(int fd, int offset, int whence);
int _fstat(int fd, struct stat *st);
int _isatty(int fd);
int _kill(int pid, int signal);
int _getpid(void);
void _exit(int status);

#include "semihost.h"

static int no_files(void)
{
    errno = ENOSYS;
    return -1;
}

int _write(int fd, const void *buffer, size_t count) { (void)fd, (void)buffer, (void)count; return no_files(); }
int _read(int fd, void *buffer, size_t count) { (void)fd, (void)buffer, (void)count; return no_files(); }
int _close(int fd) { (void)fd; return no_files(); }
int _lseek(int fd, int offset, int whence) { (void)fd, (void)offset, (void)whence; return no_files(); }
int _fstat(int fd, struct stat *st) { (void)fd, (void)st; return no_files(); }
int _isatty(int fd) { (void)fd; return 0; }
int _kill(int pid, int signal) { (void)pid, (void)signal; return no_files(); }
int _getpid(void) { return 1; }

void _exit(int status)
{
    semihost_write("newlib called _exit (abort after a failed allocation?)\n");
    semihost_exit(status == 0 ? 125 : status);
}
