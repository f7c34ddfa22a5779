/* Display units follow the paper's tables: ms, mL, MPa, N·m, J, W, %, and the pressure angle in
 * degrees. The JSON keeps SI values and the library's member names instead (for scripts). */
#include "figures.h"

#include "drive.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846
#define ANY 0 /* every drive has it */
#define SHAFT DOSE_REPORTS_SHAFT
#define AT(member) offsetof(dose_cycle_t, member)

static const figure_t list[] = {
    {"t_start", "start", "Start time", "ms", 1e3, 1, ANY, 1, 0, AT(t_start)},
    {"duration", "duration", "Cycle duration", "ms", 1e3, 1, ANY, 1, 0, AT(duration)},
    {"forward_duration", "delivery", "Delivery stroke", "ms", 1e3, 1, ANY, 1, 0, AT(forward_duration)},
    {"v_delivered", "V_out", "Volume delivered V_out", "mL", 1e6, 4, ANY, 1, 0, AT(v_delivered)},
    {"v_intake", "V_in", "Volume drawn V_in", "mL", 1e6, 4, ANY, 1, 0, AT(v_intake)},
    {"v_geometric", "V_geo", "Geometric volume A2\xc2\xb7L", "mL", 1e6, 4, ANY, 1, 0, AT(v_geometric)},
    {"volumetric_efficiency", "\xce\xb7_V", "Volumetric efficiency", "%", 100.0, 2, ANY, 1, 0,
     AT(volumetric_efficiency)},
    {"p_disp_max", "p_disp max", "Dispenser pressure, max", "MPa", 1e-6, 3, ANY, 1, 0, AT(p_disp_max)},
    {"p_disp_min", "p_disp min", "Dispenser pressure, min", "MPa", 1e-6, 4, ANY, 1, 0, AT(p_disp_min)},
    {"p_pow_max", "p_pow max", "Power-cylinder pressure, max", "MPa", 1e-6, 3, DOSE_REPORTS_POWER_CHAMBER, 1, 0,
     AT(p_pow_max)},
    {"omega_min", "\xcf\x89 min", "Shaft speed, min", "rad/s", 1.0, 2, SHAFT, 1, 0, AT(omega_min)},
    {"omega_max", "\xcf\x89 max", "Shaft speed, max", "rad/s", 1.0, 2, SHAFT, 1, 0, AT(omega_max)},
    {"motor_torque_max", "M_motor max", "Motor torque, max", "N\xc2\xb7m", 1.0, 3, SHAFT, 1, 0,
     AT(motor_torque_max)},
    {"e_motor", "E_motor", "Motor energy", "J", 1.0, 2, ANY, 1, 0, AT(e_motor)},
    {"mean_power", "P_mean", "Mean motor power", "W", 1.0, 2, ANY, 1, 0, AT(mean_power)},
    {"pressure_angle_max", "\xce\xb1 max", "Cam pressure angle, max |\xce\xb1|", "\xc2\xb0", 180.0 / PI, 2,
     DOSE_REPORTS_CAM, 1, 0, AT(pressure_angle_max)},
    {"nsteps", "steps", "Solver: steps", "", 1.0, 0, ANY, 1, 1, AT(nsteps)},
    {"nrejected", "rejected", "Solver: rejected steps", "", 1.0, 0, ANY, 1, 1, AT(nrejected)},
    {"nfev", "rhs evals", "Solver: right-hand-side evaluations", "", 1.0, 0, ANY, 1, 1, AT(nfev)},
    {"nevents", "events", "Solver: events", "", 1.0, 0, ANY, 1, 1, AT(nevents)},
    {"njac", "jacobians", "Solver: Jacobian evaluations", "", 1.0, 0, ANY, 0, 1, AT(njac)},
    {"ndecomp", "LU", "Solver: LU factorizations", "", 1.0, 0, ANY, 0, 1, AT(ndecomp)},
};

const figure_t *figures_list(size_t *count)
{
    *count = sizeof list / sizeof list[0];
    return list;
}

double figure_value(const figure_t *f, const dose_cycle_t *c)
{
    const char *base = (const char *)c + f->offset;
    if (f->is_count) {
        uint64_t n;
        memcpy(&n, base, sizeof n);
        return (double)n;
    }
    double v;
    memcpy(&v, base, sizeof v);
    return v;
}

int figure_applies(const figure_t *f, int drive) { return (f->requires & ~drive_reports(drive)) == 0; }

void figure_format(const figure_t *f, const dose_cycle_t *c, char *out, size_t size)
{
    if (f->is_count) {
        uint64_t n;
        memcpy(&n, (const char *)c + f->offset, sizeof n);
        snprintf(out, size, "%llu", (unsigned long long)n);
        return;
    }
    double v = figure_value(f, c) * f->scale;
    snprintf(out, size, "%.*f", f->decimals, v);
    if (strcmp(out, "-0") == 0 || (strncmp(out, "-0.", 3) == 0 && strspn(out + 3, "0") == strlen(out + 3)))
        memmove(out, out + 1, strlen(out)); /* no "-0.000" */
}

/* Append ", word" (or "word" first) to out, truncating at size. */
static void append_word(char *out, size_t size, const char *word)
{
    size_t used = strlen(out);
    snprintf(out + used, size - used, "%s%s", used ? ", " : "", word);
}

void figure_flags_words(int flags, int failed, char *out, size_t size)
{
    if (size == 0) return;
    out[0] = '\0';
    if (flags & DOSE_FLAG_STALLED) append_word(out, size, "stalled");
    if (flags & DOSE_FLAG_CAVITATION) append_word(out, size, "cavitation");
    if (flags & DOSE_FLAG_STIFF) append_word(out, size, "stiff");
    if (flags & DOSE_FLAG_RELIEF) append_word(out, size, "relief");
    if (failed && !(flags & DOSE_FLAG_STALLED)) append_word(out, size, "failed");
}
