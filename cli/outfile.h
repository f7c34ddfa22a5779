/* Output files. A regular file (or a new one) is written to a temporary name beside it and
 * renamed over it when complete, so that a failure or an interruption never leaves half a file
 * over a good one. A FIFO, a device or a socket is written directly (renaming would replace the
 * node itself); a symbolic link is followed to its target, which is then treated the same way;
 * a directory, or a link to nothing, is refused. */
#ifndef DOSESIM_OUTFILE_H
#define DOSESIM_OUTFILE_H

#include <stdio.h>

typedef struct outfile {
    const char *path; /* the target, as the user named it */
    char *target;     /* the file written: path, or the resolved target of a link (owned) */
    char *tmp_path;   /* "DIR/.NAME.XXXXXX" while open, NULL otherwise or when written directly */
    FILE *f;          /* write here */
    int error;        /* errno of the first failed write, 0 while none failed */
} outfile_t;

/* Create the temporary file, or open a special file for writing. On failure says why on stderr
 * and returns -1. */
int outfile_open(outfile_t *o, const char *path);
/* Whether a write failed so far (keeps the errno of the first failure): call after writing. */
int outfile_failed(outfile_t *o);
/* Flush, close and rename over the target. On failure (now or in an earlier write) says why
 * with the system's reason ("No space left on device"), removes the temporary, returns -1. */
int outfile_commit(outfile_t *o);
/* Close and remove the temporary (nothing happens to the target). Safe on a closed outfile. */
void outfile_abort(outfile_t *o);

#endif
