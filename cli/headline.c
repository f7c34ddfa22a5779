/* The mean flows are the cycle's volumes over its duration (what the library integrated), the
 * peaks those of every accepted step (cli/simulate.c), so neither depends on --sample. */
#include "headline.h"

#include <math.h>
#include <string.h>

double headline_pulsation(double peak, double mean)
{
    if (!(mean > 0.0) || !isfinite(peak)) return (double)NAN;
    return (peak - mean) / mean;
}

/* (max - min) / mean of the doses of the first n cycles; NaN for fewer than two. */
static double dose_spread(const dose_cycle_t *cycles, size_t n)
{
    if (n < 2) return (double)NAN;
    double lo = cycles[0].v_delivered, hi = lo, sum = 0.0;
    for (size_t i = 0; i < n; i++) {
        double v = cycles[i].v_delivered;
        lo = fmin(lo, v), hi = fmax(hi, v), sum += v;
    }
    double mean = sum / (double)n;
    return mean > 0.0 ? (hi - lo) / mean : (double)NAN;
}

void headline_compute(const run_result_t *r, headline_t *h)
{
    memset(h, 0, sizeof *h);
    size_t complete = r->ncycles - (r->status != DOSE_OK && r->ncycles > 0 ? 1 : 0);
    h->ncomplete = complete;
    if (complete == 0) return;
    const dose_cycle_t *c = &r->cycles[complete - 1];
    if (!(c->duration > 0.0)) return;
    h->valid = 1;
    h->cycle = complete;
    h->dose = c->v_delivered;
    h->cycle_time = c->duration;
    h->flow = c->v_delivered / c->duration;
    h->stroke_rate = 1.0 / c->duration;
    h->dose_spread = dose_spread(r->cycles, complete);
    const cycle_peaks_t *p = r->peaks != NULL ? &r->peaks[complete - 1] : NULL;
    h->q_delivery_peak = p != NULL ? p->q_delivery_max : (double)NAN;
    h->q_delivery_mean = h->flow;
    h->q_delivery_pulsation = headline_pulsation(h->q_delivery_peak, h->q_delivery_mean);
    h->q_supply_peak = p != NULL ? p->q_supply_max : (double)NAN;
    h->q_supply_mean = c->v_intake / c->duration;
    h->q_supply_pulsation = headline_pulsation(h->q_supply_peak, h->q_supply_mean);
    h->energy_per_dose = c->e_motor;
    h->mean_power = c->mean_power;
}
