/*
 * ode_carry.h - what a caller needs to carry an integration on from one call to the next: steps
 * that pass tout (answered from the interpolant), and the integrator's whole run state as plain
 * bytes, saved and restored, so that a run restored goes on to the bit as the one saved would.
 * The model's dose_step uses both (src/model/run.c, snapshot.c); not public.
 */
#ifndef DOSE_ODE_CARRY_H
#define DOSE_ODE_CARRY_H

#include <stddef.h>

#include "dose.h"

/* on = 1: a step is no longer shortened to land on tout; the one that passes it answers tout
 * from its interpolant (roots searched up to tout only) and the next call goes on from the
 * integrator's own point. on = 0 (the default): every step ends at or before tout. */
int dose_ode_set_pass_tout(dose_ode_t *ode, int on);

/* Bytes a saved run state of an integrator for n equations takes. */
size_t dose_ode_snapshot_size(size_t n);
/* Save ode's run state, options and counters into buf (dose_ode_snapshot_size(n) bytes). */
void dose_ode_snapshot_save(const dose_ode_t *ode, void *buf);
/* Restore a state saved from an integrator of the same n into ode; the problem's functions
 * (f, g, the Jacobian) and user pointer stay ode's own. DOSE_EINVAL (ode unchanged) if buf holds
 * another size of problem. */
int dose_ode_snapshot_restore(dose_ode_t *ode, const void *buf);

#endif /* DOSE_ODE_CARRY_H */
