/* What a designer must be told about a run: stall, cavitation, stiffness, a cam pressure angle
 * over 30°, a failure, and results no real pump gives (a siphon through both valves, more
 * delivered than swept, negative absolute pressures: most often a value in the wrong unit).
 * Collected once, shown by the table, the JSON and the report alike. */
#ifndef DOSESIM_WARNINGS_H
#define DOSESIM_WARNINGS_H

#include <stddef.h>

#include "design.h"
#include "simulate.h"

typedef enum {
    WARNING_STALLED,
    WARNING_FAILED,
    WARNING_CAVITATION,
    WARNING_STIFF,
    WARNING_PRESSURE_ANGLE,
    WARNING_SIPHON,            /* delivery pressure at or below the supply pressure */
    WARNING_EFFICIENCY,        /* more delivered than the plunger swept */
    WARNING_NEGATIVE_PRESSURE, /* an absolute pressure below zero */
    WARNING_RELIEF,            /* the hydraulic drive's relief valve opened */
    WARNING_KINDS
} warning_kind_t;

typedef struct warning {
    const char *key;      /* "stalled", "failed", "cavitation", "stiff", "pressure_angle", "siphon",
                             "efficiency", "negative_pressure", "relief" */
    int suspicious;       /* a result no real pump gives: an error under --strict */
    char message[900];    /* one sentence, UTF-8 */
    size_t ncycles;       /* cycles concerned */
    size_t *cycles;       /* their 1-based numbers (points into the warnings_t storage) */
} warning_t;

typedef struct warnings {
    warning_t items[WARNING_KINDS];
    size_t count;
    size_t *storage;      /* cycle numbers of all items */
} warnings_t;

/* The pressure angle above which a cam follower risks jamming (docs/model.md section 5, "Cam drive"). */
#define WARN_PRESSURE_ANGLE_DEG 30.0

/* Collect the warnings of a run. Returns 0, or -1 when out of memory. */
int warnings_collect(const design_t *d, const run_result_t *r, warnings_t *w);
/* The number of suspicious warnings (see warning_t.suspicious). */
size_t warnings_suspicious(const warnings_t *w);
void warnings_free(warnings_t *w);

#endif
