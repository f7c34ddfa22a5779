/* The library's error messages and numbers read as text, printed one a line: built against the
 * default library and against the DOSE_NO_MALLOC one (Makefile, check-no-malloc), whose outputs
 * must be identical: the no-malloc build's formatter and number reader give what snprintf and
 * strtod give. Under DOSE_NO_MALLOC it checks too that dose_model_new and dose_ode_new refuse.
 * The model lives in static memory in both builds. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "dose.h"

static union {
    double align;
    unsigned char bytes[16384];
} memory;

static int failures;

static void print_outcome(dose_model_t *m, const char *call, int rc)
{
    printf("%s -> %d (%s): %s\n", call, rc, dose_strerror(rc), dose_last_error(m));
}

static void set_number(dose_model_t *m, const char *name, double v)
{
    char call[160];
    snprintf(call, sizeof call, "dose_set(%s, %a)", name, v);
    print_outcome(m, call, dose_set(m, name, v));
}

static void set_text(dose_model_t *m, const char *name, const char *text)
{
    char call[160];
    snprintf(call, sizeof call, "dose_set_string(%s, \"%s\")", name, text);
    int rc = dose_set_string(m, name, text);
    double v = 0.0;
    dose_get(m, name, &v);
    printf("%s = %a, ", name, v);
    print_outcome(m, call, rc);
}

static int rhs(double t, const double *y, double *dydt, void *user)
{
    (void)t;
    (void)user;
    dydt[0] = -y[0];
    return 0;
}

/* A cycle recorded into static arrays of 8 samples with their envelope (dose_set_recorder),
 * drained at every DOSE_FULL: the samples' count, the grid's and the envelope's supply-flow peak. */
static void record_cycle(dose_model_t *m)
{
    static dose_sample_t samples[8], lo[8], hi[8];
    dose_recorder_t rec = {sizeof rec, sizeof(dose_sample_t), 1e-3, samples, lo, hi, 1, 0, 0};
    print_outcome(m, "dose_set_recorder with capacity 1", dose_set_recorder(m, &rec));
    rec.capacity = 8;
    print_outcome(m, "dose_set_recorder", dose_set_recorder(m, &rec));
    double q_grid = 0.0, q_peak = 0.0;
    unsigned long fulls = 0;
    int rc;
    while ((rc = dose_run_cycle(m, NULL)) == DOSE_FULL || rec.count > 0) {
        for (size_t k = 0; k < rec.count; k++) {
            if (samples[k].q_supply > q_grid) q_grid = samples[k].q_supply;
            if (hi[k].q_supply > q_peak) q_peak = hi[k].q_supply;
        }
        rec.count = 0;
        if (rc != DOSE_FULL) break;
        fulls++;
    }
    printf("recorded cycle -> %d: %llu samples, %lu times full, supply flow peak %a (grid %a)\n", rc,
           (unsigned long long)rec.total, fulls, q_peak, q_grid);
    dose_set_recorder(m, NULL);
}

/* Tabulated laws live in the caller's arrays: their messages, and a cycle on each. */
static void tables(void)
{
    static double phi[37], lift[37], work[3 * 37];
    static const double w[] = {0.0, 80.0, 150.0}, torque[] = {4.0, 5.5, -0.5}, bad_w[] = {0.0, 80.0, 80.0};
    for (int k = 0; k < 37; k++) {
        double tau = k <= 18 ? k / 18.0 : (k - 18) / 18.0, f = tau * tau * (3.0 - 2.0 * tau);
        phi[k] = 6.283185307179586 * k / 36.0;
        lift[k] = 0.02 * (k <= 18 ? f : 1.0 - f);
    }
    lift[36] = lift[0];
    dose_model_t *m = dose_model_init_in(memory.bytes, sizeof memory.bytes, DOSE_DRIVE_CAM);
    printf("== tables\n");
    lift[7] = 0.001;
    print_outcome(m, "dose_set_cam_table (a dip in the rise)", dose_set_cam_table(m, phi, lift, 37, work, 111));
    lift[7] = 0.02 * (7 / 18.0) * (7 / 18.0) * (3.0 - 14 / 18.0);
    print_outcome(m, "dose_set_cam_table (small work)", dose_set_cam_table(m, phi, lift, 37, work, 110));
    print_outcome(m, "dose_set_cam_table", dose_set_cam_table(m, phi, lift, 37, work, 111));
    set_text(m, "cam.law", "table");
    print_outcome(m, "dose_set_motor_table (speeds)", dose_set_motor_table(m, bad_w, torque, 3));
    print_outcome(m, "dose_set_motor_table", dose_set_motor_table(m, w, torque, 3));
    print_outcome(m, "dose_validate (short of motor.sync_speed)", dose_validate(m));
    set_number(m, "motor.sync_speed", 150.0);
    dose_cycle_t cycle;
    memset(&cycle, 0, sizeof cycle);
    cycle.size = sizeof cycle;
    int rc = dose_run_cycle(m, &cycle);
    printf("dose_run_cycle (tables) -> %d, v_delivered %a, duration %a\n", rc, cycle.v_delivered, cycle.duration);
}

int main(void)
{
    if (dose_model_size() > sizeof memory.bytes) {
        printf("dose_model_size() %zu > %zu\n", dose_model_size(), sizeof memory.bytes);
        return 1;
    }
#ifdef DOSE_NO_MALLOC
    if (dose_model_new(DOSE_DRIVE_CAM) != NULL || dose_ode_new(1, rhs, NULL) != NULL) {
        fprintf(stderr, "DOSE_NO_MALLOC: dose_model_new or dose_ode_new returned memory\n");
        failures++;
    }
#else
    dose_ode_free(dose_ode_new(1, rhs, NULL));
#endif
    for (int drive = DOSE_DRIVE_CAM; drive <= DOSE_DRIVE_HYDRAULIC; drive++) {
        dose_model_t *m = dose_model_init_in(memory.bytes, sizeof memory.bytes, drive);
        if (m == NULL) {
            fprintf(stderr, "dose_model_init_in refused drive %d\n", drive);
            return 1;
        }
        printf("== drive %d\n", drive);
        set_number(m, "solver.rtol", -0.5);
        set_number(m, "solver.rtol", 1.0 / 3.0);
        set_number(m, "solver.method", 7.0);
        set_number(m, "solver.method", 1.5);
        set_number(m, "solver.max_steps", 0.0);
        set_number(m, "plunger.stroke", -1.0e-300);
        set_number(m, "plunger.stroke", 1.0 / 0.0);
        set_number(m, "no.such", 1.0);
        set_text(m, "solver.method", "rodas4");
        set_text(m, "solver.method", "bogus");
        set_text(m, "solver.rtol", "1e-7");
        set_text(m, "solver.rtol", "  2.5e-9 ");
        set_text(m, "solver.rtol", "0.000123456789012345678901234567");
        set_text(m, "plunger.stroke", "0.0123x");
        set_text(m, "plunger.stroke", "");
        set_text(m, "dispenser.bore", "3.00000000000000044e-2");
        set_text(m, "dispenser.bore", "inf");
        set_text(m, "dispenser.bore", "1e400");
        set_number(m, "dispenser.rod", 0.5);
        print_outcome(m, "dose_validate", dose_validate(m));
        set_number(m, "dispenser.rod", 0.002);
        set_number(m, "dispenser.bore", 0.03);
        set_number(m, "solver.max_steps", 20.0);
        dose_cycle_t cycle;
        memset(&cycle, 0, sizeof cycle);
        cycle.size = sizeof cycle;
        print_outcome(m, "dose_run_cycle with solver.max_steps 20", dose_run_cycle(m, &cycle));
        set_number(m, "solver.max_steps", 100000.0);
        int rc = dose_run_cycle(m, &cycle);
        printf("dose_run_cycle -> %d, v_delivered %a, duration %a\n", rc, cycle.v_delivered, cycle.duration);
        record_cycle(m);
    }
    tables();
    return failures;
}
