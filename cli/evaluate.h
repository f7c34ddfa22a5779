/* One design of a study or a search: the base design's settings, then the varied parameters,
 * then its cycles. Each call builds its own model, so calls may run in threads side by side;
 * nothing is printed (errors come back in the evaluation). */
#ifndef DOSESIM_EVALUATE_H
#define DOSESIM_EVALUATE_H

#include <stddef.h>

#include "design.h"
#include "dose.h"

typedef enum { EVAL_OK = 0, EVAL_INVALID, EVAL_STALLED, EVAL_FAILED } eval_status_t;

typedef struct evaluation {
    dose_cycle_t *cycles;  /* the cycles run (capacity: the cycles asked for); after a failure
                              the last one is the failed cycle's figures so far */
    size_t ncycles;
    eval_status_t status;
    char error[640];       /* what went wrong, "" when ok */
} evaluation_t;

/* Allocate room for `cycles` cycles. Returns 0 or -1 (out of memory). */
int evaluation_init(evaluation_t *e, long cycles);
/* Run the design base + {names[i] = values[i]} for `cycles` cycles into e. The model is built
 * as design_build builds it (base->settings in order), so a run of the same parameters by
 * `dosesim run` gives the same doubles. Returns e->status. */
eval_status_t evaluate_design(const design_t *base, const char *const *names, const double *values, size_t n,
                              long cycles, evaluation_t *e);
/* "ok", "invalid", "stalled", "failed": the status column of study files. */
const char *eval_status_word(eval_status_t s);
void evaluation_free(evaluation_t *e);

/* A model of base + {names[i] = values[i]}, validated; NULL with err set on failure. Free it
 * with evaluate_model_free (it holds its cam table's workspace). */
dose_model_t *evaluate_model(const design_t *base, const char *const *names, const double *values, size_t n,
                             char *err, size_t errsize);
void evaluate_model_free(dose_model_t *m);

#endif
