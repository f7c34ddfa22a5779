/* The edit distance behind every "did you mean": parameter names (suggest.c) and the figures of
 * an expression (expr.c). */
#ifndef DOSESIM_EDIT_DISTANCE_H
#define DOSESIM_EDIT_DISTANCE_H

#include <stddef.h>

/* Edits (insert, delete, substitute) from a to b (Levenshtein), or (size_t)-1 for a string of
 * EDIT_DISTANCE_LONGEST characters or more: names are short, and one row on the stack does. */
enum { EDIT_DISTANCE_LONGEST = 128 };
size_t edit_distance(const char *a, const char *b);

#endif
