/* Where a hook failed: the context a drive's right-hand side, Jacobian or root functions add to
 * the failure's message (hook_context.c). */
#ifndef DOSE_MODEL_HOOK_CONTEXT_H
#define DOSE_MODEL_HOOK_CONTEXT_H

struct dose_model;

enum { DOSE_HOOK_AT_STAGE = 0, DOSE_HOOK_AT_JACOBIAN = 1, DOSE_HOOK_AT_ROOTS = 2 };

/* Append ", t = T s: <place>" (T the public time of the integrator's t) to the model's last
 * error if it is a hook's (DOSE_ECALLBACK) or a motor law's non-finite value; returns -1, the
 * integrator's "stop". */
int dose_hook_failed_at(const struct dose_model *m, double t, int place);

#endif /* DOSE_MODEL_HOOK_CONTEXT_H */
