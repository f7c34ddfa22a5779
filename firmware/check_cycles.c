/* check_cycles.h */
#include <math.h>
#include <string.h>

#include "check_cycles.h"
#include "cycle_figures.h"
#include "print.h"

typedef struct reference_cycle {
    int which, drive, index; /* cycle_cases[which] */
    double figures[CYCLE_NFIGURES];
    unsigned long long nsteps, nfev;
} reference_cycle_t;

#include "reference.h" /* generated: reference_cycles[] */

/* |a - b| relative to the reference b; a reference of exactly 0 (a figure the drive does not
 * have, such as the cam's p_pow_max) must be matched exactly. */
static double relative_difference(double a, double b)
{
    if (b == 0.0) return a == 0.0 ? 0.0 : (double)INFINITY;
    return fabs(a - b) / fabs(b);
}

static int check_run(dose_model_t *m, const reference_cycle_t *ref)
{
    dose_cycle_t c;
    memset(&c, 0, sizeof c);
    c.size = sizeof c;
    int rc = dose_run_cycle(m, &c);
    const cycle_case_t *cc = &cycle_cases[ref->which];
    print_str(ref->drive == DOSE_DRIVE_CAM ? "cam       " : "hydraulic ");
    print_str("rtol ");
    print_sci(cc->rtol > 0.0 ? cc->rtol : 1e-6, 0);
    print_str(" cycle ");
    print_int(ref->index);
    if (rc != DOSE_OK) {
        print_str(": FAILED: ");
        print_str(dose_last_error(m));
        print_str("\n");
        return 1;
    }
    double f[CYCLE_NFIGURES], worst = 0.0;
    int worst_at = 0;
    cycle_figures(&c, f);
    for (int i = 0; i < CYCLE_NFIGURES; i++) {
        double d = relative_difference(f[i], ref->figures[i]);
        if (!(d <= worst)) worst = d, worst_at = i; /* NaN counts as worst */
    }
    print_str(": dose ");
    print_fixed(f[2] * 1e6, 6);
    print_str(" mL, duration ");
    print_fixed(f[0], 7);
    print_str(" s; largest difference ");
    print_sci(worst, 2);
    print_str(" (");
    print_str(cycle_figure_names[worst_at]);
    print_str("); steps ");
    print_uint(c.nsteps);
    print_str(" (host ");
    print_uint(ref->nsteps);
    print_str("), evaluations ");
    print_uint(c.nfev);
    print_str(" (host ");
    print_uint(ref->nfev);
    print_str(")");
    print_str(", bound ");
    print_sci(cc->bound, 0);
    int failed = !(worst <= cc->bound);
    print_str(failed ? "  FAILED\n" : "\n");
    return failed;
}

int check_cycles(void *mem, unsigned long size)
{
    int failed = 0;
    dose_model_t *m = NULL;
    for (int k = 0; k < REFERENCE_RUNS; k++) {
        const reference_cycle_t *ref = &reference_cycles[k];
        /* each case's cycles follow on from its first, on one model */
        if (ref->index == 0 && (m = cycle_model(mem, size, ref->drive, &cycle_cases[ref->which])) == NULL) {
            print_str("cannot place the model in its memory\n");
            return failed + 1;
        }
        failed += check_run(m, ref);
    }
    return failed;
}
