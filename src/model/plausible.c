/*
 * plausible.c - a success carries a physical result (docs/api.md, "Errors"; docs/model.md
 * section 6, "Plausible results"). At the end of every run the state must be finite, and the
 * pressures and the driven shaft's speed within DOSE_PLAUSIBLE_FACTOR times what the design's
 * parameters set: |p| <= 1e3 * the largest pressure among the parameters or liquid modulus (the
 * liquid's modulus sets what compressing a chamber can give: a few times it, at most), |omega| <= 1e3 * the motor's
 * synchronous speed on the driven shaft. Mildly negative absolute pressures (the model has no
 * cavitation physics) and a back-driven shaft (omega < 0) are inside; what lies beyond only a
 * numerical breakdown gives (an integrator that ran away, a hook's absurd torque).
 */
#include <math.h>
#include <string.h>

#include "model/params.h"
#include "model/plausible.h"

typedef struct pressure_scale {
    int drive;
    double scale;
} pressure_scale_t;

static void widen_scale(void *ctx, int index, const dose_param_entry_t *entry, int drives, double value)
{
    (void)index;
    pressure_scale_t *p = ctx;
    if (strcmp(entry->unit, "Pa") != 0 || !(drives & (1 << p->drive))) return;
    /* a wall's Young's modulus only stiffens its chamber: it produces no pressure */
    const char *dot = strrchr(entry->name, '.');
    if (dot != NULL && strcmp(dot, ".wall_modulus") == 0) return;
    if (fabs(value) > p->scale) p->scale = fabs(value);
}

double dose_design_pressure_scale(const dose_model_t *m)
{
    pressure_scale_t p = {m->drive, 1e5};
    dose_params_each(m, widen_scale, &p);
    return p.scale;
}

static int not_finite(const dose_model_t *m, const char *what, double value)
{
    return dose_model_fail(m, DOSE_ENONFINITE, "the run ended with %s = %g at t = %.9g s: a numerical breakdown",
                           what, value, m->t);
}

static int beyond(const dose_model_t *m, const char *what, double value, const char *unit, double bound,
                  const char *scale)
{
    return dose_model_fail(m, DOSE_ERANGE,
                           "implausible result at t = %.9g s: %s = %.4g %s is beyond %.4g %s, %g times %s: a "
                           "numerical breakdown, not physics (check the parameters and hooks)",
                           m->t, what, value, unit, bound, unit, DOSE_PLAUSIBLE_FACTOR, scale);
}

int dose_check_result(const dose_model_t *m, const cycle_tracker_t *c)
{
    const plant_state_t *s = &m->plant;
    const struct {
        const char *name;
        double value;
    } state[] = {{"t", m->t},         {"phi", s->phi},       {"omega", s->omega},   {"x", s->x},
                 {"v", s->v},         {"p_pow", s->p_pow},   {"p_disp", s->p_disp}, {"v_out", s->v_out},
                 {"v_in", s->v_in},   {"e_motor", s->e_motor}};
    for (size_t k = 0; k < sizeof state / sizeof state[0]; k++)
        if (!isfinite(state[k].value)) return not_finite(m, state[k].name, state[k].value);

    const double p_bound = DOSE_PLAUSIBLE_FACTOR * m->derived.pressure_scale;
    const double w_bound = DOSE_PLAUSIBLE_FACTOR * m->params.motor_sync_speed / m->params.gear_ratio;
    static const char p_scale[] = "the largest pressure or liquid modulus among the design's parameters";
    static const char w_scale[] = "the motor's synchronous speed on the driven shaft";
    double p_pow_hi = s->p_pow, p_pow_lo = s->p_pow, p_disp_hi = s->p_disp, p_disp_lo = s->p_disp;
    double w_hi = s->omega, w_lo = s->omega;
    if (c != NULL) {
        p_pow_hi = fmax(p_pow_hi, c->hi[TRACK_P_POW]), p_pow_lo = fmin(p_pow_lo, c->lo[TRACK_P_POW]);
        p_disp_hi = fmax(p_disp_hi, c->hi[TRACK_P_DISP]), p_disp_lo = fmin(p_disp_lo, c->lo[TRACK_P_DISP]);
        w_hi = fmax(w_hi, c->hi[TRACK_OMEGA]), w_lo = fmin(w_lo, c->lo[TRACK_OMEGA]);
    }
    const struct {
        const char *name;
        double value, bound;
        const char *unit, *scale;
    } bounded[] = {{"p_pow", p_pow_hi, p_bound, "Pa", p_scale},  {"p_pow", p_pow_lo, p_bound, "Pa", p_scale},
                   {"p_disp", p_disp_hi, p_bound, "Pa", p_scale}, {"p_disp", p_disp_lo, p_bound, "Pa", p_scale},
                   {"omega", w_hi, w_bound, "rad/s", w_scale},     {"omega", w_lo, w_bound, "rad/s", w_scale}};
    for (size_t k = 0; k < sizeof bounded / sizeof bounded[0]; k++)
        if (!(fabs(bounded[k].value) <= bounded[k].bound))
            return beyond(m, bounded[k].name, bounded[k].value, bounded[k].unit, bounded[k].bound, bounded[k].scale);
    return DOSE_OK;
}
