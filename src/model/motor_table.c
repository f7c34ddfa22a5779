/* A motor characteristic given as a table: torque over motor speed from arrays the caller owns
 * (dose_set_motor_table, docs/api.md "Tabulated laws"). Between the rows a monotone piecewise
 * cubic (Fritsch and Carlson's, with the weighted harmonic-mean slopes of Fritsch and Butland, as
 * PCHIP): continuous with its slope, so that the stiff method's Jacobian sees a continuous
 * dM/d(omega), and never overshooting the rows, so that a falling curve stays falling. Outside
 * the rows the end values are held (slope 0): the integrator's trial stages evaluate the motor
 * far from the speeds the shaft ever has (docs/api.md), and a held torque keeps those stages
 * bounded where an extrapolated cubic or line would not. The slopes are computed from the rows
 * at each evaluation (each needs only its neighbours), so the model keeps nothing but the
 * caller's pointers. */
#include <math.h>

#include "model/model_internal.h"
#include "model/motor_table.h"
#include "model/rules.h"

#define MOTOR_TABLE_MIN_ROWS 2

/* The secant slope of interval k. */
static double motor_table_secant(const dose_motor_table_t *t, size_t k)
{
    return (t->torque[k + 1] - t->torque[k]) / (t->omega[k + 1] - t->omega[k]);
}

/* The slope of the interpolant at row k. */
static double motor_table_row_slope(const dose_motor_table_t *t, size_t k)
{
    const size_t last = t->n - 1;
    if (t->n == 2) return motor_table_secant(t, 0);
    if (k == 0 || k == last) { /* the three-point end formula, kept monotone */
        size_t i = k == 0 ? 0 : last - 1, j = k == 0 ? 1 : last - 2;
        double h0 = t->omega[i + 1] - t->omega[i], h1 = t->omega[j + 1] - t->omega[j];
        double d0 = motor_table_secant(t, i), d1 = motor_table_secant(t, j);
        double d = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if (d * d0 <= 0.0) return 0.0;
        if (d0 * d1 <= 0.0 && fabs(d) > 3.0 * fabs(d0)) return 3.0 * d0;
        return d;
    }
    double h0 = t->omega[k] - t->omega[k - 1], h1 = t->omega[k + 1] - t->omega[k];
    double d0 = motor_table_secant(t, k - 1), d1 = motor_table_secant(t, k);
    if (d0 * d1 <= 0.0) return 0.0; /* a local extreme of the rows: flat there */
    double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;
    return (w0 + w1) / (w0 / d0 + w1 / d1);
}

double dose_motor_table_torque(const dose_motor_table_t *t, double omega_m, double *slope)
{
    const size_t last = t->n - 1;
    if (!(omega_m > t->omega[0]) || omega_m >= t->omega[last]) { /* held beyond the ends (NaN: the first) */
        if (slope != NULL) *slope = 0.0;
        return omega_m >= t->omega[last] ? t->torque[last] : t->torque[0];
    }
    size_t lo = 0, hi = last; /* omega[lo] < omega_m < omega[hi] */
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (t->omega[mid] <= omega_m)
            lo = mid;
        else
            hi = mid;
    }
    double h = t->omega[hi] - t->omega[lo], s = (omega_m - t->omega[lo]) / h;
    double y0 = t->torque[lo], y1 = t->torque[hi];
    double d0 = motor_table_row_slope(t, lo), d1 = motor_table_row_slope(t, hi);
    double s2 = s * s, s3 = s2 * s;
    /* the cubic Hermite basis on [0, 1] */
    double torque = (2.0 * s3 - 3.0 * s2 + 1.0) * y0 + (s3 - 2.0 * s2 + s) * h * d0 + (3.0 * s2 - 2.0 * s3) * y1 +
                    (s3 - s2) * h * d1;
    if (slope != NULL)
        *slope = 6.0 * (s2 - s) * (y0 - y1) / h + (3.0 * s2 - 4.0 * s + 1.0) * d0 + (3.0 * s2 - 2.0 * s) * d1;
    return torque;
}

/* The rows alone: enough of them, finite, speeds strictly increasing. */
static int motor_table_check(const dose_model_t *m, const double *omega, const double *torque, size_t n)
{
    if (omega == NULL || torque == NULL)
        return dose_model_fail(m, DOSE_EINVAL, "dose_set_motor_table: the %s array is NULL (n = %zu)",
                               omega == NULL ? "speed" : "torque", n);
    if (n < MOTOR_TABLE_MIN_ROWS)
        return dose_model_fail(m, DOSE_EINVAL, "motor table: %zu row%s: needs at least %d (speed, torque) rows", n,
                               n == 1 ? "" : "s", MOTOR_TABLE_MIN_ROWS);
    for (size_t k = 0; k < n; k++) {
        if (!isfinite(omega[k]) || !isfinite(torque[k]))
            return dose_model_fail(m, DOSE_EINVAL, "motor table row %zu: speed %g rad/s, torque %g N*m: must be finite",
                                   k + 1, omega[k], torque[k]);
        if (k > 0 && !(omega[k] > omega[k - 1]))
            return dose_model_fail(m, DOSE_EINVAL,
                                   "motor table row %zu: speed %.17g rad/s: the speeds must increase from row to row "
                                   "(row %zu has %.17g rad/s)",
                                   k + 1, omega[k], k, omega[k - 1]);
    }
    return DOSE_OK;
}

int dose_set_motor_table(dose_model_t *m, const double *omega, const double *torque, size_t n)
{
    if (m == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    if (n == 0 && omega == NULL && torque == NULL) { /* removed: back to the Kloss law */
        m->motor_table.n = 0;
        m->carry = 0; /* the next tick restarts under the new motor (docs/api.md, "Ticks") */
        m->error->code = DOSE_OK, m->error->text[0] = '\0';
        return DOSE_OK;
    }
    if (!(m->ops->reports & DOSE_REPORTS_SHAFT))
        return dose_model_fail(m, DOSE_EINVAL, "dose_set_motor_table: the %s drive has no motor", m->ops->name);
    int rc = motor_table_check(m, omega, torque, n);
    if (rc != DOSE_OK) return rc;
    m->motor_table.omega = omega, m->motor_table.torque = torque, m->motor_table.n = n;
    m->motor_hook = NULL, m->motor_user = NULL; /* one motor at a time: the table replaces a hook */
    m->carry = 0;
    m->error->code = DOSE_OK, m->error->text[0] = '\0';
    return DOSE_OK;
}

/* The shaft starts at motor.sync_speed (the initial state) and a load slows it towards rest:
 * the rows must cover [0, motor.sync_speed], the speeds a run passes through. Beyond them the
 * torque is held, for the trial stages of the integrator (above). */
void dose_motor_table_validate(const dose_model_t *m, dose_rule_report_t *r)
{
    const dose_motor_table_t *t = &m->motor_table;
    if (t->n == 0 || !(m->ops->reports & DOSE_REPORTS_SHAFT)) return;
    double sync = m->params.motor_sync_speed, lo = t->omega[0], hi = t->omega[t->n - 1];
    if (lo > 0.0 || hi < sync)
        dose_rule_broken(
            r,
            "motor table: its rows cover motor speeds %g .. %g rad/s; they must cover 0 .. motor.sync_speed "
            "= %g rad/s (the run starts at motor.sync_speed and slows under load)",
            lo, hi, sync);
}
