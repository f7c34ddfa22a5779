/* The side file of a study's output, OUT.meta.json: which study the rows belong to (its
 * fingerprint, the number of designs, the shard), how it was set up (drive, base settings,
 * cycles, step cap, the varied parameters) and every column with its SI unit. `dosesim merge`
 * reads the parts' side files to check that they belong to one study. */
#ifndef DOSESIM_STUDY_META_H
#define DOSESIM_STUDY_META_H

#include <stddef.h>
#include <stdio.h>

#include "study.h"

typedef struct study_meta {
    char study[17];          /* the fingerprint */
    char format[8];          /* "csv" or "jsonl" */
    size_t designs;          /* in the whole study */
    size_t shard_k, shard_m; /* 1-based K of M */
    size_t rows;
    char *text;              /* the whole file (malloc'd) */
} study_meta_t;

/* "OUT.meta.json" as a malloc'd string (NULL: out of memory). */
char *study_meta_path(const char *out_path);
/* The side file's text for `rows` rows of shard K/M (1-based). */
void study_meta_write(FILE *f, const study_t *s, size_t shard_k, size_t shard_m, size_t rows);
/* Read a side file. Returns 0, or -1 after a message naming the file. */
int study_meta_read(const char *path, study_meta_t *m);
/* Whether s's output file is in place already, complete: its side file names this study and
 * shard and counts all its rows (what --resume finds after a sweep that ended). */
int study_output_complete(const study_t *s);
/* m's text with its shard and rows replaced, to f. */
void study_meta_rewrite(FILE *f, const study_meta_t *m, size_t shard_k, size_t shard_m, size_t rows);
void study_meta_free(study_meta_t *m);

#endif
