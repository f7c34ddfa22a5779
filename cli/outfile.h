/* Output files written to a temporary name beside the target and renamed when complete, so that
 * a failure or an interruption never leaves half a file over a good one. */
#ifndef DOSESIM_OUTFILE_H
#define DOSESIM_OUTFILE_H

#include <stdio.h>

typedef struct outfile {
    const char *path; /* the target, as the user named it */
    char *tmp_path;   /* "DIR/.NAME.XXXXXX" while open, NULL otherwise */
    FILE *f;          /* write here */
} outfile_t;

/* Create the temporary file. On failure says why on stderr and returns -1. */
int outfile_open(outfile_t *o, const char *path);
/* Flush, close and rename over the target. On failure says why, removes the temporary, -1. */
int outfile_commit(outfile_t *o);
/* Close and remove the temporary (nothing happens to the target). Safe on a closed outfile. */
void outfile_abort(outfile_t *o);

#endif
