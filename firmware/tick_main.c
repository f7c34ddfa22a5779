/* The Cortex-M tick benchmark image: the default designs stepped by dose_step at 1 kHz and
 * 10 kHz for TICK_SECONDS of simulated time, with the motor command of bench/tick_load.h (the
 * same load as the host's bench/tick.c), counting the instructions of every tick under QEMU's
 * -icount (insn_counter.h). Prints instructions per tick (mean, p99, max), right-hand-side
 * evaluations per tick (mean, max) and instructions per evaluation; figures, not pass/fail.
 * Exits non-zero only when a tick fails. */
#include <stdint.h>

#include "dose.h"
#include "insn_counter.h"
#include "model_memory.h"
#include "print.h"
#include "stack.h"
#include "tick_load.h"

#ifndef TICK_SECONDS
#define TICK_SECONDS 2
#endif
#define MAX_TICKS (10000 * TICK_SECONDS)

static firmware_model_memory_t model_memory;

static uint32_t tick_insns[MAX_TICKS];

/* in place, ascending (Shell's sort: no recursion, no allocation) */
static void sort_u32(uint32_t *v, uint32_t n)
{
    for (uint32_t gap = n / 2; gap > 0; gap /= 2)
        for (uint32_t i = gap; i < n; i++) {
            uint32_t x = v[i], j = i;
            for (; j >= gap && v[j - gap] > x; j -= gap) v[j] = v[j - gap];
            v[j] = x;
        }
}

static int bench(int drive, uint32_t rate)
{
    uint32_t n = rate * TICK_SECONDS;
    dose_model_t *m = dose_model_init_in(model_memory.bytes, sizeof model_memory.bytes, drive);
    if (m == NULL) return 1;
    tick_load_t load = {0};
    dose_ode_stats_t before = {sizeof before, 0, 0, 0, 0, 0, 0, 0.0, 0, 0}, after = before;
    uint64_t fev_total = 0, fev_max = 0, insn_total = 0;
    uint32_t worst_tick = 0;
    for (uint32_t k = 0; k < n; k++) {
        double u = tick_load_command(&load, m);
        dose_get_stats(m, &before);
        uint32_t t0 = insn_counter_read();
        int rc = dose_step(m, 1.0 / (double)rate, u);
        uint32_t t1 = insn_counter_read();
        if (rc != DOSE_OK) {
            print_str("FAILED: ");
            print_str(dose_last_error(m));
            print_str("\n");
            return 1;
        }
        dose_get_stats(m, &after);
        uint64_t fev = after.nfev - before.nfev;
        fev_total += fev;
        if (fev > fev_max) fev_max = fev;
        tick_insns[k] = (uint32_t)(insn_counter_instructions(t1 - t0) + 0.5);
        insn_total += tick_insns[k];
        if (tick_insns[k] > tick_insns[worst_tick]) worst_tick = k;
    }
    sort_u32(tick_insns, n);
    print_str(drive == DOSE_DRIVE_CAM ? "cam       " : "hydraulic ");
    print_uint(rate);
    print_str(" Hz, ");
    print_uint(n);
    print_str(" ticks: instructions per tick mean ");
    print_uint((insn_total + n / 2) / n);
    print_str(", p99 ");
    print_uint(tick_insns[(uint32_t)(0.99 * (double)(n - 1) + 0.5)]);
    print_str(", max ");
    print_uint(tick_insns[n - 1]);
    print_str(" (tick ");
    print_uint(worst_tick);
    print_str(")");
    print_str("; rhs per tick mean ");
    print_fixed((double)fev_total / (double)n, 2);
    print_str(", max ");
    print_uint(fev_max);
    print_str("; instructions per rhs ");
    print_uint(fev_total ? insn_total / fev_total : 0);
    print_str("\n");
    return 0;
}

int main(void)
{
    insn_counter_start();
    double expected, measured = insn_counter_calibrate(100000, &expected);
    print_str("libdose ");
    print_str(dose_version_string());
    print_str(" on " FIRMWARE_TARGET_NAME ", default method; counter check: ");
    print_fixed(expected, 0);
    print_str(" instructions measured as ");
    print_fixed(measured, 1);
    print_str("\n");
    int failed = 0;
    static const uint32_t rates[] = {1000, 10000};
    for (int d = 0; d < 2; d++)
        for (int r = 0; r < 2; r++) failed += bench(d == 0 ? DOSE_DRIVE_HYDRAULIC : DOSE_DRIVE_CAM, rates[r]);
    print_str("stack used ");
    print_uint(stack_used());
    print_str(" bytes\n");
    return failed;
}
