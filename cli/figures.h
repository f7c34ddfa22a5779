/* The cycle figures of docs/model.md section 8 as the program shows them: one list that the table,
 * the JSON and the report all read, so that they never disagree on names, units or rounding. */
#ifndef DOSESIM_FIGURES_H
#define DOSESIM_FIGURES_H

#include <stddef.h>

#include "dose.h"

typedef struct figure {
    const char *key;     /* JSON key: the dose_cycle_t member name */
    const char *heading; /* short column heading of the text table */
    const char *label;   /* long name for the report and the compare table */
    const char *unit;    /* display unit ("" for counts) */
    double scale;        /* display value = SI value * scale */
    int decimals;        /* display decimals */
    int requires;        /* DOSE_REPORTS_* a drive must have for this figure (0: every drive) */
    int in_table;        /* shown in tables (the rest only in JSON) */
    int is_count;        /* a uint64_t member, else a double */
    size_t offset;       /* offsetof(dose_cycle_t, member) */
} figure_t;

/* The figures in display order; *count is set to their number. */
const figure_t *figures_list(size_t *count);
/* The SI value of a figure of a cycle (counts converted to double). */
double figure_value(const figure_t *f, const dose_cycle_t *c);
/* Whether the figure applies to the drive. */
int figure_applies(const figure_t *f, int drive);
/* The display value as text with the figure's decimals, e.g. "1532.1". */
void figure_format(const figure_t *f, const dose_cycle_t *c, char *out, size_t size);
/* The cycle's flags in words, "stalled, cavitation, stiff" ("" if none); failed adds "failed". */
void figure_flags_words(int flags, int failed, char *out, size_t size);

#endif
