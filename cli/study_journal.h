/* The journal of a sweep, OUT.journal: the rows as they finish, so that a sweep killed at any
 * moment loses only the designs that were running. A journal line holds a whole row with a
 * checksum and is written with one write(2) on a file opened for appending: after a crash a line
 * is either complete and correct or it is cut short or garbled, and then it is dropped and its
 * design computed again. */
#ifndef DOSESIM_STUDY_JOURNAL_H
#define DOSESIM_STUDY_JOURNAL_H

#include <stddef.h>

#include "study.h"

typedef struct journal {
    int fd;
    char *path;
} journal_t;

/* A row found in the journal on --resume: design index and the row's text (owned by the
 * callee: it must free() it). Returns 0, or -1 to stop (out of memory). */
typedef int (*journal_row_fn)(size_t index, char *text, void *user);

/* Create the journal (refused if one exists: --resume goes on with it), or with resume != 0
 * read the existing one, check that it belongs to study s and shard, hand over its rows and
 * cut off a last line a crash left incomplete. Returns EXIT_DONE, or EXIT_USAGE / EXIT_IO after
 * a message. */
int journal_open(journal_t *j, const study_t *s, int resume, journal_row_fn on_row, void *user);
/* Append one row. Returns 0, or -1 after a message (the sweep goes on without journaling). */
int journal_append(journal_t *j, size_t index, const char *text);
/* Close; with remove != 0 also delete it (the study's file is in place). */
void journal_close(journal_t *j, int remove);

#endif
