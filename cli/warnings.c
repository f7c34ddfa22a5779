/* Warnings name the cycles they concern ("cycle 2", "cycles 1-3", "4 cycles from 2 to 9") and
 * say what to do about them where there is an obvious remedy. */
#include "warnings.h"

#include "drive.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static void describe_cycles(const warning_t *w, char *out, size_t size)
{
    size_t first = w->cycles[0], last = w->cycles[w->ncycles - 1];
    if (w->ncycles == 1)
        snprintf(out, size, "cycle %zu", first);
    else if (w->ncycles == last - first + 1)
        snprintf(out, size, "cycles %zu-%zu", first, last);
    else
        snprintf(out, size, "%zu cycles from %zu to %zu", w->ncycles, first, last);
}

/* Which cycles meet a condition; the item is counted only if some do. */
static warning_t *start(warnings_t *w, size_t *storage, const char *key)
{
    warning_t *item = &w->items[w->count];
    memset(item, 0, sizeof *item);
    item->key = key;
    item->cycles = storage;
    return item;
}

static int stiff_applies(const design_t *d)
{
    double method = 0.0;
    dose_get(d->model, "solver.method", &method);
    return (int)method == DOSE_METHOD_DOPRI5;
}

/* The liquid siphons from the tank through both check valves when the consumer's pressure is
 * not above the tank's: no dosing pump is built to run so, and it is the typical result of a
 * pressure typed in MPa or bar where the parameter is in Pa. */
static void collect_siphon(const design_t *d, warnings_t *w, size_t n)
{
    double p_supply = 0.0, p_delivery = 0.0;
    dose_get(d->model, "line.supply_pressure", &p_supply);
    dose_get(d->model, "line.delivery_pressure", &p_delivery);
    if (p_delivery > p_supply) return;
    warning_t *item = start(w, w->storage + w->count * n, "siphon");
    for (size_t i = 0; i < n; i++) item->cycles[item->ncycles++] = i + 1;
    item->suspicious = 1;
    snprintf(item->message, sizeof item->message, "line.delivery_pressure (%.4g Pa) is not above "
             "line.supply_pressure (%.4g Pa): the liquid flows from the tank through both valves to the consumer "
             "whatever the plunger does. Pressures are absolute, in Pa (e.g. 8e6 or 8MPa).", p_delivery, p_supply);
    w->count++;
}

static void collect_implausible(const design_t *d, const run_result_t *r, warnings_t *w)
{
    size_t n = r->ncycles;
    char cycles[96];
    if (n == 0) return;
    collect_siphon(d, w, n);

    double eta_max = 0.0;
    warning_t *eta = start(w, w->storage + w->count * n, "efficiency");
    for (size_t i = 0; i < n; i++)
        if (r->cycles[i].volumetric_efficiency > 1.0) {
            eta->cycles[eta->ncycles++] = i + 1;
            if (r->cycles[i].volumetric_efficiency > eta_max) eta_max = r->cycles[i].volumetric_efficiency;
        }
    if (eta->ncycles > 0) {
        describe_cycles(eta, cycles, sizeof cycles);
        eta->suspicious = 1;
        snprintf(eta->message, sizeof eta->message, "Volumetric efficiency %.1f %% in %s: more liquid was delivered "
                 "than the plunger swept, which a positive-displacement pump cannot do; look for a pressure or a "
                 "size in the wrong unit.", eta_max * 100.0, cycles);
        w->count++;
    }

    double p_min = 0.0;
    warning_t *negative = start(w, w->storage + w->count * n, "negative_pressure");
    for (size_t i = 0; i < n; i++)
        if (r->cycles[i].p_disp_min < 0.0) {
            negative->cycles[negative->ncycles++] = i + 1;
            if (r->cycles[i].p_disp_min < p_min) p_min = r->cycles[i].p_disp_min;
        }
    if (negative->ncycles > 0) {
        describe_cycles(negative, cycles, sizeof cycles);
        negative->suspicious = 1;
        snprintf(negative->message, sizeof negative->message, "Absolute dispenser pressure %.4g kPa in %s: below "
                 "zero, which liquid cannot sustain; the model has no cavitation physics, so the figures of these "
                 "cycles are not physical (a supply pressure given as gauge, or in bar or MPa?).", p_min * 1e-3,
                 cycles);
        w->count++;
    }
}

int warnings_collect(const design_t *d, const run_result_t *r, warnings_t *w)
{
    memset(w, 0, sizeof *w);
    size_t n = r->ncycles;
    w->storage = malloc((n ? n : 1) * WARNING_KINDS * sizeof *w->storage);
    if (w->storage == NULL) return -1;
    char cycles[96];
    int failed = r->status != DOSE_OK;

    if (failed) {
        warning_t *item = start(w, w->storage + w->count * n, r->status == DOSE_ESTALL ? "stalled" : "failed");
        if (n > 0) item->cycles[item->ncycles++] = n;
        if (r->status == DOSE_ESTALL) {
            /* the library says "cycle stalled: not finished after ..."; the cycle number says which */
            const char *why = r->reason;
            if (strncmp(why, "cycle stalled: ", 15) == 0) why += 15;
            snprintf(item->message, sizeof item->message, "Cycle %zu stalled: %s. The drive could not finish the "
                     "cycle within cycle.t_max (e.g. against a consumer pressure it cannot overcome); the run "
                     "stopped there.", n, why);
        } else {
            snprintf(item->message, sizeof item->message, "Simulation failed in cycle %zu: %s.", n, r->reason);
        }
        w->count++;
    }

    double p_min = 1e300, alpha_max = 0.0;
    warning_t *cav = start(w, w->storage + w->count * n, "cavitation");
    for (size_t i = 0; i < n; i++)
        if (r->cycles[i].flags & DOSE_FLAG_CAVITATION) {
            cav->cycles[cav->ncycles++] = i + 1;
            if (r->cycles[i].p_disp_min < p_min) p_min = r->cycles[i].p_disp_min;
        }
    if (cav->ncycles > 0) {
        double p_vap = 0.0;
        dose_get(d->model, "liquid.vapor_pressure", &p_vap);
        describe_cycles(cav, cycles, sizeof cycles);
        snprintf(cav->message, sizeof cav->message, "Cavitation in %s: the dispenser pressure fell to %.4g kPa, "
                 "below liquid.vapor_pressure (%.4g kPa); the chamber does not fill with liquid.",
                 cycles, p_min * 1e-3, p_vap * 1e-3);
        w->count++;
    }

    warning_t *stiff = start(w, w->storage + w->count * n, "stiff");
    for (size_t i = 0; i < n; i++)
        if (r->cycles[i].flags & DOSE_FLAG_STIFF) stiff->cycles[stiff->ncycles++] = i + 1;
    if (stiff->ncycles > 0) {
        describe_cycles(stiff, cycles, sizeof cycles);
        snprintf(stiff->message, sizeof stiff->message, "Stiffness in %s: the DOPRI5 stiffness test fired, "
                 "so the step size was held by stability, not accuracy.%s", cycles,
                 stiff_applies(d) ? " The stiff method (--method rodas5p) takes far fewer steps." : "");
        w->count++;
    }

    double p_pow_max = 0.0;
    warning_t *relief = start(w, w->storage + w->count * n, "relief");
    for (size_t i = 0; i < n; i++)
        if (r->cycles[i].flags & DOSE_FLAG_RELIEF) {
            relief->cycles[relief->ncycles++] = i + 1;
            if (r->cycles[i].p_pow_max > p_pow_max) p_pow_max = r->cycles[i].p_pow_max;
        }
    if (relief->ncycles > 0) {
        double p_relief = 0.0;
        dose_get(d->model, "power.relief_pressure", &p_relief);
        describe_cycles(relief, cycles, sizeof cycles);
        snprintf(relief->message, sizeof relief->message, "Relief valve open in %s: the power-chamber pressure "
                 "reached %.4g MPa, above power.relief_pressure (%.4g MPa); the delivery was limited by the relief, "
                 "not by the drive.", cycles, p_pow_max * 1e-6, p_relief * 1e-6);
        w->count++;
    }

    warning_t *angle = start(w, w->storage + w->count * n, "pressure_angle");
    for (size_t i = 0; (drive_reports(d->drive) & DOSE_REPORTS_CAM) && i < n; i++) {
        double deg = r->cycles[i].pressure_angle_max * 180.0 / PI;
        if (deg > WARN_PRESSURE_ANGLE_DEG) {
            angle->cycles[angle->ncycles++] = i + 1;
            if (deg > alpha_max) alpha_max = deg;
        }
    }
    if (angle->ncycles > 0) {
        describe_cycles(angle, cycles, sizeof cycles);
        snprintf(angle->message, sizeof angle->message, "Pressure angle in %s: max |\xce\xb1| = %.2f\xc2\xb0 is over "
                 "%.0f\xc2\xb0, where the follower risks jamming; a larger cam.base_radius or a longer cam.rise "
                 "lowers it.", cycles, alpha_max, WARN_PRESSURE_ANGLE_DEG);
        w->count++;
    }
    collect_implausible(d, r, w);
    return 0;
}

size_t warnings_suspicious(const warnings_t *w)
{
    size_t n = 0;
    for (size_t k = 0; k < w->count; k++) n += w->items[k].suspicious != 0;
    return n;
}

void warnings_free(warnings_t *w)
{
    free(w->storage);
    w->storage = NULL;
    w->count = 0;
}
