/* Stopping a run from outside it: dose_interrupt's flag and the progress callback, which the run
 * loop (run.c) consults at every step boundary. */
#include "model/model_internal.h"

void dose_interrupt(dose_model_t *m)
{
    if (m != NULL) dose_interrupt_flag_store(&m->interrupt, 1);
}

int dose_set_progress(dose_model_t *m, dose_progress_fn f, void *user, uint64_t every)
{
    if (m == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    if (f != NULL && every == 0)
        return dose_model_fail(m, DOSE_EINVAL, "dose_set_progress: every = 0: must be at least 1 step");
    m->progress = f;
    m->progress_user = f ? user : NULL;
    m->progress_every = f ? every : 0;
    m->error->code = DOSE_OK;
    m->error->text[0] = '\0';
    return DOSE_OK;
}
