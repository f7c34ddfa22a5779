/* The report's headline: the figures a designer reads first, worked out from a run's cycles. */
#ifndef DOSESIM_HEADLINE_H
#define DOSESIM_HEADLINE_H

#include <stddef.h>

#include "simulate.h"

/* SI values. The per-cycle figures are those of the last complete cycle (the run's steady
 * state; the first cycle starts from rest); the spread is over every complete cycle. */
typedef struct headline {
    int valid;              /* 0: no cycle completed, nothing below is set */
    size_t cycle;           /* the cycle the figures are of, 1-based */
    size_t ncomplete;       /* complete cycles (a failed last one does not count) */
    double dose;            /* v_delivered, m^3 */
    double cycle_time;      /* s */
    double flow;            /* dose / cycle_time, m^3/s */
    double stroke_rate;     /* strokes (cycles) per second, 1/s */
    double dose_spread;     /* (max - min) / mean of v_delivered over the complete cycles; NaN
                               for fewer than two */
    double q_delivery_peak, q_delivery_mean, q_delivery_pulsation; /* Q1: m^3/s, m^3/s, ratio */
    double q_supply_peak, q_supply_mean, q_supply_pulsation;       /* Q2 */
    double energy_per_dose; /* motor energy over the cycle, J */
    double mean_power;      /* W */
} headline_t;

/* Pulsation of a flow: (peak - mean) / mean, the fraction by which the peak exceeds the mean
 * (0 for a steady flow); NaN when the mean is not positive or the peak unknown. */
double headline_pulsation(double peak, double mean);
void headline_compute(const run_result_t *r, headline_t *h);

#endif
