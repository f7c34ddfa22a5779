/* One design of a study, run from nothing: a model placed in the caller's memory, the base
 * design's settings and then the design's values applied, C cycles, the first and the last
 * cycle's figures kept. A design's result depends on that design alone, never on which worker
 * ran it or what ran before. */
#ifndef DOSESIM_STUDY_RUN_H
#define DOSESIM_STUDY_RUN_H

#include "dose.h"
#include "study.h"

typedef enum {
    RESULT_OK = 0,       /* every cycle ran */
    RESULT_INVALID,      /* a value or a rule across parameters was refused: nothing ran */
    RESULT_STALLED,      /* a cycle did not end within cycle.t_max */
    RESULT_STEP_CAP,     /* the design used up its --max-steps */
    RESULT_FAILED        /* the integration failed otherwise */
} result_status_t;

typedef struct study_result {
    size_t index;               /* the design's index in the study */
    result_status_t status;
    int code;                   /* DOSE_OK or the library's error code */
    char message[640];          /* why, when status != RESULT_OK */
    long cycles_done;           /* cycles that ran to their end */
    int have_first, have_last;  /* figures of the first and the last cycle run (a failed one's so far) */
    dose_cycle_t first, last;
    /* with --require: each requirement's margin (NaN: no value) and the verdict */
    double margins[STUDY_MAX_REQUIREMENTS];
    int feasible;
} study_result_t;

/* "ok", "invalid", "stalled", "step_cap", "failed". */
const char *result_status_word(result_status_t status);
/* Run design `index` of s in model_mem (dose_model_size() bytes, aligned for double). */
void study_run_design(const study_t *s, size_t index, void *model_mem, study_result_t *r);

#endif
