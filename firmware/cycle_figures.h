/* The cycle figures the Cortex-M images compare with the host's, and the runs they come from:
 * shared by the host program that writes the reference (host_reference.c) and the images
 * (check_cycles.c), so that both run the same cycles and compare the same figures. */
#ifndef FIRMWARE_CYCLE_FIGURES_H
#define FIRMWARE_CYCLE_FIGURES_H

#include "dose.h"

/* The double-valued figures of dose_cycle_t, in this order. */
#define CYCLE_NFIGURES 15
extern const char *const cycle_figure_names[CYCLE_NFIGURES];
void cycle_figures(const dose_cycle_t *c, double figures[CYCLE_NFIGURES]);

/* Whole cycles from the default state, per drive and case: the first (from rest) and the one
 * after it. Few enough for the Cortex-M4's software double under QEMU (docs/firmware.md). */
#define CYCLE_RUNS 2

/* The cases: the default design at the default solver.rtol, and at a tighter one. At the
 * default rtol (1e-6) a figure is only as exact as the step sequence makes it: the cam's
 * lowest chamber pressure in its second cycle is 1.8e-5 from its converged value on the host,
 * and a libm whose pow() rounds differently (the M4's) takes other steps and lands 5e-5 away.
 * At rtol 1e-8 every figure is resolved well inside issue 17's bound of 1e-5, so that the
 * comparison there tests the port, not the step sequence (docs/firmware.md). */
typedef struct cycle_case {
    double rtol;  /* solver.rtol; 0: the default */
    double bound; /* largest relative difference from the host allowed */
} cycle_case_t;
#define CYCLE_NCASES 2
extern const cycle_case_t cycle_cases[CYCLE_NCASES];

/* A model of the drive at its defaults, solver.rtol of the case, in the caller's memory
 * (`mem`, `size` bytes): the way the images place it, and the host program too. */
dose_model_t *cycle_model(void *mem, size_t size, int drive, const cycle_case_t *c);

#endif
