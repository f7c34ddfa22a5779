/* Output files (outfile.h). What the target is decides how it is written:
 *   - absent or a regular file: mkstemp in the target's directory (so rename stays on one file
 *     system), then rename(2), which replaces the target in one step; an existing file's
 *     permissions are kept;
 *   - a FIFO, a character or block device, a socket: opened and written directly, never
 *     created, truncated or replaced (dosesim run --csv /dev/stdout, a FIFO to a plotter);
 *     so is the file that is the standard output or error (/dev/stdout redirected to a file);
 *   - a symbolic link: resolved, and its target handled as above, so the link stays a link;
 *     a link whose target does not exist is refused rather than guessed at;
 *   - a directory: refused.
 * A SIGINT, SIGTERM, SIGHUP or SIGPIPE while temporaries are open removes them before the
 * program dies, so an interrupted run leaves no litter. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "diag.h"

/* Temporaries the signal handler removes; a handful of outputs at most per run. */
enum { MAX_OPEN = 8 };
static char *volatile open_temps[MAX_OPEN];
static int handlers_installed;

static void remove_temps_and_die(int sig)
{
    for (int k = 0; k < MAX_OPEN; k++)
        if (open_temps[k] != NULL) unlink(open_temps[k]); /* async-signal-safe */
    signal(sig, SIG_DFL);
    raise(sig);
}

static void install_handlers(void)
{
    if (handlers_installed) return;
    handlers_installed = 1;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = remove_temps_and_die;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
    sigaction(SIGPIPE, &sa, NULL); /* a FIFO's or a pipe's reader went away */
}

static void track(char *tmp, int on)
{
    for (int k = 0; k < MAX_OPEN; k++) {
        if (on && open_temps[k] == NULL) {
            open_temps[k] = tmp;
            return;
        }
        if (!on && open_temps[k] == tmp) {
            open_temps[k] = NULL;
            return;
        }
    }
}

typedef enum { TARGET_NEW, TARGET_REGULAR, TARGET_SPECIAL, TARGET_STDOUT, TARGET_STDERR } target_kind_t;

/* Whether st is the file open as descriptor fd: --csv /dev/stdout with stdout redirected to a
 * file resolves to that file, which is written through the descriptor (at its offset, after
 * what was printed) rather than replaced. */
static int is_open_as(const struct stat *st, int fd)
{
    struct stat open_st;
    return fstat(fd, &open_st) == 0 && open_st.st_dev == st->st_dev && open_st.st_ino == st->st_ino;
}

/* What o->path names, with o->target set to the file to write (a link's target). Says why and
 * returns -1 when it cannot be an output. */
static int resolve_target(outfile_t *o, target_kind_t *kind, struct stat *st)
{
    const char *path = o->path;
    const char *slash = strrchr(path, '/');
    if (slash != NULL && slash[1] == '\0') {
        diag_error("cannot write '%s': names a directory, not a file", path);
        return -1;
    }
    if (lstat(path, st) != 0) {
        if (errno != ENOENT) {
            diag_error("cannot write '%s': %s", path, strerror(errno));
            return -1;
        }
        o->target = strdup(path);
        *kind = TARGET_NEW;
        if (o->target != NULL) return 0;
        diag_error("cannot write '%s': out of memory", path);
        return -1;
    }
    if (S_ISLNK(st->st_mode)) {
        o->target = realpath(path, NULL);
        if (o->target == NULL) {
            if (errno == ENOENT)
                diag_error("cannot write '%s': a symbolic link to a file that does not exist", path);
            else
                diag_error("cannot write '%s': %s", path, strerror(errno));
            return -1;
        }
        if (stat(o->target, st) != 0) {
            diag_error("cannot write '%s': %s", path, strerror(errno));
            return -1;
        }
    } else {
        o->target = strdup(path);
        if (o->target == NULL) {
            diag_error("cannot write '%s': out of memory", path);
            return -1;
        }
    }
    if (S_ISDIR(st->st_mode)) {
        diag_error("cannot write '%s': is a directory", path);
        return -1;
    }
    if (!S_ISREG(st->st_mode))
        *kind = TARGET_SPECIAL;
    else
        *kind = is_open_as(st, STDOUT_FILENO) ? TARGET_STDOUT : is_open_as(st, STDERR_FILENO) ? TARGET_STDERR
                                                                                           : TARGET_REGULAR;
    return 0;
}

/* A FIFO, device or socket: written in place. Opening a FIFO waits for its reader, as the
 * shell's "> fifo" does. */
static int open_special(outfile_t *o, target_kind_t kind)
{
    int fd = kind == TARGET_STDOUT   ? dup(STDOUT_FILENO)
             : kind == TARGET_STDERR ? dup(STDERR_FILENO)
                                     : open(o->target, O_WRONLY | O_NOCTTY);
    if (fd < 0 || (o->f = fdopen(fd, "w")) == NULL) {
        diag_error("cannot write '%s': %s", o->path, strerror(errno));
        if (fd >= 0) close(fd);
        return -1;
    }
    return 0;
}

static int open_temporary(outfile_t *o, target_kind_t kind, const struct stat *st)
{
    const char *target = o->target;
    const char *slash = strrchr(target, '/');
    size_t dir_len = slash != NULL ? (size_t)(slash - target) + 1 : 0;
    size_t size = strlen(target) + sizeof "/..XXXXXX";
    char *tmp = malloc(size);
    if (tmp == NULL) {
        diag_error("cannot write '%s': out of memory", o->path);
        return -1;
    }
    memcpy(tmp, target, dir_len);
    snprintf(tmp + dir_len, size - dir_len, ".%s.XXXXXX", target + dir_len);
    install_handlers();
    int fd = mkstemp(tmp);
    if (fd < 0) {
        diag_error("cannot write '%s': %s", o->path, strerror(errno));
        free(tmp);
        return -1;
    }
    /* mkstemp makes the file 0600: a replaced file keeps its permissions, a new one gets the
     * usual mode under the umask. */
    mode_t mode;
    if (kind == TARGET_REGULAR) {
        mode = st->st_mode & 07777;
    } else {
        mode_t mask = umask(0);
        umask(mask);
        mode = (mode_t)(0666 & ~mask);
    }
    fchmod(fd, mode);
    o->f = fdopen(fd, "w");
    if (o->f == NULL) {
        diag_error("cannot write '%s': %s", o->path, strerror(errno));
        close(fd);
        unlink(tmp);
        free(tmp);
        return -1;
    }
    o->tmp_path = tmp;
    track(tmp, 1);
    return 0;
}

int outfile_open(outfile_t *o, const char *path)
{
    memset(o, 0, sizeof *o);
    o->path = path;
    target_kind_t kind;
    struct stat st;
    int rc = resolve_target(o, &kind, &st);
    if (rc == 0) rc = kind == TARGET_NEW || kind == TARGET_REGULAR ? open_temporary(o, kind, &st) : open_special(o, kind);
    if (rc != 0) {
        free(o->target);
        o->target = NULL;
    }
    return rc;
}

int outfile_failed(outfile_t *o)
{
    if (o->f != NULL && o->error == 0 && ferror(o->f)) o->error = errno != 0 ? errno : EIO;
    return o->error != 0;
}

static void release(outfile_t *o)
{
    if (o->tmp_path != NULL) {
        unlink(o->tmp_path);
        track(o->tmp_path, 0);
        free(o->tmp_path);
        o->tmp_path = NULL;
    }
    free(o->target);
    o->target = NULL;
}

int outfile_commit(outfile_t *o)
{
    if (o->f == NULL) return -1;
    errno = 0;
    if (fflush(o->f) != 0 && o->error == 0) o->error = errno != 0 ? errno : EIO;
    outfile_failed(o);
    if (fclose(o->f) != 0 && o->error == 0) o->error = errno != 0 ? errno : EIO;
    o->f = NULL;
    if (o->error == 0 && o->tmp_path != NULL) {
        if (rename(o->tmp_path, o->target) != 0) {
            o->error = errno;
        } else {
            track(o->tmp_path, 0);
            free(o->tmp_path);
            o->tmp_path = NULL;
        }
    }
    int failed = o->error != 0;
    if (failed) diag_error("cannot write '%s': %s", o->path, strerror(o->error));
    release(o);
    return failed ? -1 : 0;
}

void outfile_abort(outfile_t *o)
{
    if (o->f != NULL) fclose(o->f);
    o->f = NULL;
    release(o);
}
