/* Atomic output files: mkstemp in the target's directory (so rename stays on one file system),
 * then rename(2), which replaces the target in one step. A SIGINT or SIGTERM while temporaries
 * are open removes them before the program dies, so an interrupted run leaves no litter. */
#include "outfile.h"

#include <errno.h>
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

int outfile_open(outfile_t *o, const char *path)
{
    o->path = path;
    o->tmp_path = NULL;
    o->f = NULL;
    const char *slash = strrchr(path, '/');
    size_t dir_len = slash != NULL ? (size_t)(slash - path) + 1 : 0;
    const char *base = path + dir_len;
    if (*base == '\0') {
        diag_error("cannot write '%s': names a directory, not a file", path);
        return -1;
    }
    size_t size = strlen(path) + sizeof "/..XXXXXX";
    char *tmp = malloc(size);
    if (tmp == NULL) {
        diag_error("cannot write '%s': out of memory", path);
        return -1;
    }
    memcpy(tmp, path, dir_len);
    snprintf(tmp + dir_len, size - dir_len, ".%s.XXXXXX", base);
    install_handlers();
    int fd = mkstemp(tmp);
    if (fd < 0) {
        diag_error("cannot write '%s': %s", path, strerror(errno));
        free(tmp);
        return -1;
    }
    /* mkstemp makes the file 0600; the result should get the usual mode under the umask. */
    mode_t mask = umask(0);
    umask(mask);
    fchmod(fd, (mode_t)(0666 & ~mask));
    o->f = fdopen(fd, "w");
    if (o->f == NULL) {
        diag_error("cannot write '%s': %s", path, strerror(errno));
        close(fd);
        unlink(tmp);
        free(tmp);
        return -1;
    }
    o->tmp_path = tmp;
    track(tmp, 1);
    return 0;
}

int outfile_commit(outfile_t *o)
{
    if (o->f == NULL) return -1;
    int failed = ferror(o->f);
    int saved = failed ? EIO : 0;
    if (fclose(o->f) != 0 && !failed) {
        failed = 1;
        saved = errno;
    }
    o->f = NULL;
    if (!failed && rename(o->tmp_path, o->path) != 0) {
        failed = 1;
        saved = errno;
    }
    if (failed) {
        diag_error("cannot write '%s': %s", o->path, strerror(saved));
        unlink(o->tmp_path);
    }
    track(o->tmp_path, 0);
    free(o->tmp_path);
    o->tmp_path = NULL;
    return failed ? -1 : 0;
}

void outfile_abort(outfile_t *o)
{
    if (o->f != NULL) fclose(o->f);
    o->f = NULL;
    if (o->tmp_path != NULL) {
        unlink(o->tmp_path);
        track(o->tmp_path, 0);
        free(o->tmp_path);
        o->tmp_path = NULL;
    }
}
