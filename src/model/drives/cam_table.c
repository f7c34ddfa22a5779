/* The cam law given as a table: the lift over one turn from arrays the caller owns, as a
 * firmware's "electronic cam" keeps it (dose_set_cam_table; docs/api.md, "Tabulated laws").
 *
 * The rows are interpolated by a periodic cubic spline: the lift, its slope and its curvature
 * (the follower's velocity and acceleration per unit shaft speed) are continuous everywhere,
 * also where the last row closes the turn onto the first, and the curvature is exactly the
 * derivative of the slope, as the shaft equation needs (its inertia term carries s' s''). The
 * spline's second derivatives are solved once, into the caller's workspace; evaluating it needs
 * a bisection for the row and a cubic.
 *
 * The phases of the turn come from the rows: the rise runs from the lowest row to the highest
 * (the last of the rows at the lowest value to the first at the highest), a run of rows at the
 * highest value is the dwell at the top, the return falls back to the lowest, and rows at the
 * lowest value close the turn as the dwell at the bottom. Between them the rows must rise (or
 * stay) and fall (or stay): one stroke per turn, as for the built-in laws. The lift is measured
 * from the lowest row and scaled so that its range is plunger.stroke exactly (the range must
 * be the stroke to within CAM_TABLE_STROKE_TOLERANCE: more is a wrong unit or a wrong stroke). */
#include <math.h>
#include <string.h>

#include "constants.h"
#include "model/drives/cam.h"
#include "model/drives/cam_table.h"

#define CAM_TABLE_MIN_ROWS 5            /* four intervals: the cyclic system is a proper one */
#define CAM_TABLE_TURN_TOLERANCE 1e-6   /* rad: the first row at 0, the last at 2 pi */
#define CAM_TABLE_CLOSE_TOLERANCE 1e-6  /* of the range: the last row repeats the first's lift */
#define CAM_TABLE_STROKE_TOLERANCE 5e-3 /* of plunger.stroke: the lift's range */
/* Slopes below this fraction of the range per radian are the rounding of the spline's solve
 * (a table of poly5 has s' = -1e-15 m/rad at its lowest row, where the law has 0): they are 0.
 * Else a plunger at rest at the bottom reads as drawing back, and the stiff method's valve
 * slopes close the supply valve on the first step (the first dose came out 1e-4 short; cam.c's
 * dose_cam_phase_tau holds the built-in laws to their phase for the same reason). */
#define CAM_TABLE_SLOPE_NOISE 1e-12

int dose_cam_uses_table(const dose_model_t *m) { return (int)cam_params(m)->law == CAM_TABLE && m->cam_table.n > 0; }

size_t dose_cam_table_work_size(size_t n)
{
    if (n < CAM_TABLE_MIN_ROWS || n > ((size_t)-1) / (3 * sizeof(double))) return 0;
    return 3 * n;
}

/* The lift of row k, the last row being the first again (the spline is periodic exactly). */
static double cam_table_y(const double *lift, size_t n, size_t k) { return k == n - 1 ? lift[0] : lift[k]; }

/* Solve the periodic spline's equations for its second derivatives M[0..N-1] at the rows (N =
 * n - 1 intervals; M[N] = M[0]):
 *   h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1] = 6 (d[i] - d[i-1]),
 * indices cyclic, h the intervals and d the secants. The cyclic tridiagonal system is strictly
 * diagonally dominant; it is solved as a tridiagonal one with its corners moved into a rank-one
 * correction (Sherman and Morrison). work: 3 n doubles, M in the first n. */
static void cam_table_solve(const double *phi, const double *lift, size_t n, double *work)
{
    const size_t N = n - 1;
    double *M = work, *cp = work + n, *z = work + 2 * n;
#define H(i) (phi[(i) + 1] - phi[(i)])
#define D(i) ((cam_table_y(lift, n, (i) + 1) - cam_table_y(lift, n, (i))) / H(i))
    const double corner = H(N - 1), b0 = 2.0 * (H(N - 1) + H(0)), gamma = -b0;
    /* forward elimination of both right-hand sides: r (into M) and u = (gamma, 0, ..., corner) */
    for (size_t i = 0; i < N; i++) {
        size_t prev = i == 0 ? N - 1 : i - 1;
        double a = H(prev), b = 2.0 * (H(prev) + H(i)), c = H(i);
        if (i == 0) b -= gamma;
        if (i == N - 1) b -= corner * corner / gamma;
        double r = 6.0 * (D(i) - D(prev)), u = i == 0 ? gamma : i == N - 1 ? corner : 0.0;
        double den = i == 0 ? b : b - a * cp[i - 1];
        cp[i] = c / den;
        M[i] = i == 0 ? r / den : (r - a * M[i - 1]) / den;
        z[i] = i == 0 ? u / den : (u - a * z[i - 1]) / den;
    }
    for (size_t i = N - 1; i-- > 0;) {
        M[i] -= cp[i] * M[i + 1];
        z[i] -= cp[i] * z[i + 1];
    }
    double factor = (M[0] + corner * M[N - 1] / gamma) / (1.0 + z[0] + corner * z[N - 1] / gamma);
    for (size_t i = 0; i < N; i++) M[i] -= factor * z[i];
    M[N] = M[0];
#undef H
#undef D
}

/* The model's angle (from 0, in [0, 2 pi)) of row k. */
static double cam_table_angle(const double *phi, size_t k, double angle_scale)
{
    return (phi[k] - phi[0]) / angle_scale;
}

/* The phases from the rows (the file's comment): rise from row a (the last at the lowest value
 * before the rise) to b (the first at the highest), the dwell to c (the last at the highest), the
 * return to d (the first at the lowest again), the dwell at the bottom back to a. 0, or the error
 * naming the row (1-based, as a file would number them) that breaks the rule. */
static int cam_table_phases_of_rows(const dose_model_t *m, const double *phi, const double *lift, size_t n,
                                    dose_cam_table_t *t)
{
    const size_t N = n - 1;
    double lo = lift[0], hi = lift[0];
    for (size_t k = 1; k < N; k++) lo = fmin(lo, lift[k]), hi = fmax(hi, lift[k]);
    if (!(hi > lo))
        return dose_model_fail(m, DOSE_EINVAL, "cam table: the lift is %g m in every row: a cam must lift the plunger",
                               lo);
    size_t a = 0;
    while (!(lift[a] == lo && lift[(a + 1) % N] > lo)) a++;
    size_t k = a, b, c, d;
    while (lift[k] < hi) { /* the rise */
        size_t next = (k + 1) % N;
        if (lift[next] < lift[k])
            return dose_model_fail(
                m, DOSE_EINVAL,
                "cam table row %zu (phi = %g rad): lift %.9g m is below row %zu's %.9g m within the rise "
                "(from row %zu, the lowest, to the highest): the lift must rise from its lowest row "
                "to its highest and fall back, once per turn",
                next + 1, phi[next], lift[next], k + 1, lift[k], a + 1);
        k = next;
    }
    b = k;
    while (lift[(k + 1) % N] == hi) k = (k + 1) % N;
    c = k;
    while (lift[k] > lo) { /* the return */
        size_t next = (k + 1) % N;
        if (lift[next] > lift[k])
            return dose_model_fail(m, DOSE_EINVAL,
                                   "cam table row %zu (phi = %g rad): lift %.9g m is above row %zu's %.9g m within the "
                                   "return (from row %zu, the highest, to the lowest): the lift must rise from its "
                                   "lowest row to its highest and fall back, once per turn",
                                   next + 1, phi[next], lift[next], k + 1, lift[k], c + 1);
        k = next;
    }
    d = k;
    for (k = d; k != a; k = (k + 1) % N)
        if (lift[k] != lo)
            return dose_model_fail(
                m, DOSE_EINVAL,
                "cam table row %zu (phi = %g rad): lift %.9g m rises again after the return ended at "
                "row %zu: the lift must rise from its lowest row to its highest and fall back, once "
                "per turn",
                k + 1, phi[k], lift[k], d + 1);
    const double s = t->angle_scale;
    double at[4] = {cam_table_angle(phi, a, s), cam_table_angle(phi, b, s), cam_table_angle(phi, c, s),
                    cam_table_angle(phi, d, s)};
    double length[4];
    for (int j = 0; j < 3; j++) {
        length[j] = at[j + 1] - at[j];
        if (length[j] < 0.0) length[j] += DOSE_TWO_PI;
    }
    length[CAM_PHASE_DWELL_BOTTOM] = fmax(0.0, DOSE_TWO_PI - (length[0] + length[1] + length[2]));
    double start = at[0];
    for (int j = 0; j < 4; j++) {
        t->phase_start[j] = start;
        t->phase_length[j] = length[j];
        start += length[j];
    }
    t->low = lo, t->range = hi - lo;
    return 0;
}

/* The rows alone: enough, finite, angles increasing over the turn from 0 to 2 pi, the last row
 * repeating the first. */
static int cam_table_check(const dose_model_t *m, const double *phi, const double *lift, size_t n)
{
    if (phi == NULL || lift == NULL)
        return dose_model_fail(m, DOSE_EINVAL, "dose_set_cam_table: the %s array is NULL (n = %zu)",
                               phi == NULL ? "angle" : "lift", n);
    if (n < CAM_TABLE_MIN_ROWS)
        return dose_model_fail(m, DOSE_EINVAL,
                               "cam table: %zu row%s: needs at least %d (angle, lift) rows over the turn, the last at "
                               "2*pi repeating the first at 0",
                               n, n == 1 ? "" : "s", CAM_TABLE_MIN_ROWS);
    for (size_t k = 0; k < n; k++) {
        if (!isfinite(phi[k]) || !isfinite(lift[k]))
            return dose_model_fail(m, DOSE_EINVAL, "cam table row %zu: angle %g rad, lift %g m: must be finite", k + 1,
                                   phi[k], lift[k]);
        if (k > 0 && !(phi[k] > phi[k - 1]))
            return dose_model_fail(m, DOSE_EINVAL,
                                   "cam table row %zu: angle %.17g rad: the angles must increase from row to row (row "
                                   "%zu has %.17g rad)",
                                   k + 1, phi[k], k, phi[k - 1]);
    }
    if (!(fabs(phi[0]) <= CAM_TABLE_TURN_TOLERANCE))
        return dose_model_fail(m, DOSE_EINVAL,
                               "cam table row 1: angle %.17g rad: the table begins the turn at 0 (to within %g rad)",
                               phi[0], CAM_TABLE_TURN_TOLERANCE);
    if (!(fabs(phi[n - 1] - DOSE_TWO_PI) <= CAM_TABLE_TURN_TOLERANCE))
        return dose_model_fail(
            m, DOSE_EINVAL,
            "cam table row %zu: angle %.17g rad: the last row closes the turn at 2*pi = %.17g rad (to "
            "within %g rad; 360 deg)",
            n, phi[n - 1], DOSE_TWO_PI, CAM_TABLE_TURN_TOLERANCE);
    double lo = lift[0], hi = lift[0];
    for (size_t k = 1; k < n; k++) lo = fmin(lo, lift[k]), hi = fmax(hi, lift[k]);
    if (!(fabs(lift[n - 1] - lift[0]) <= CAM_TABLE_CLOSE_TOLERANCE * (hi - lo)))
        return dose_model_fail(m, DOSE_EINVAL,
                               "cam table row %zu (phi = 2*pi): lift %.9g m differs from row 1's %.9g m: the last row "
                               "closes the turn and repeats the first",
                               n, lift[n - 1], lift[0]);
    return DOSE_OK;
}

int dose_set_cam_table(dose_model_t *m, const double *phi, const double *lift, size_t n, double *work, size_t nwork)
{
    if (m == NULL) return DOSE_EINVAL;
    if (dose_model_refuse_busy(m)) return DOSE_EMISUSE;
    if (!(m->ops->reports & DOSE_REPORTS_CAM))
        return dose_model_fail(m, DOSE_EINVAL, "dose_set_cam_table: the %s drive has no cam", m->ops->name);
    dose_cam_table_t t;
    memset(&t, 0, sizeof t);
    if (n != 0 || phi != NULL || lift != NULL) { /* (all three empty: the table removed) */
        int rc = cam_table_check(m, phi, lift, n);
        if (rc != DOSE_OK) return rc;
        size_t need = dose_cam_table_work_size(n);
        if (work == NULL || nwork < need)
            return dose_model_fail(m, DOSE_ENOMEM,
                                   "dose_set_cam_table: the workspace has %zu doubles; %zu rows need %zu "
                                   "(dose_cam_table_work_size)",
                                   work == NULL ? (size_t)0 : nwork, n, need);
        t.angle_scale = (phi[n - 1] - phi[0]) / DOSE_TWO_PI;
        rc = cam_table_phases_of_rows(m, phi, lift, n, &t);
        if (rc != DOSE_OK) return rc;
        cam_table_solve(phi, lift, n, work); /* cannot fail: everything is checked */
        t.phi = phi, t.lift = lift, t.curvature = work, t.n = n;
    }
    m->cam_table = t;
    m->carry = 0;         /* the next tick restarts on the new law (docs/api.md, "Ticks") */
    dose_model_derive(m); /* the phases of the turn */
    m->error->code = DOSE_OK, m->error->text[0] = '\0';
    if (!m->follows_defaults) return DOSE_OK;
    dose_model_enter(m);
    m->ops->initial_state(m); /* the plunger on the new law, the shaft at its lowest point */
    return dose_model_leave(m, DOSE_OK);
}

void dose_cam_table_lift(const dose_model_t *m, double phi, double s[3], double *s3)
{
    const dose_cam_table_t *t = &m->cam_table;
    const size_t last = t->n - 1;
    double turn = phi - DOSE_TWO_PI * floor(phi / DOSE_TWO_PI);
    double u = t->phi[0] + turn * t->angle_scale;
    size_t lo = 0, hi = last; /* phi[lo] <= u <= phi[hi] (u is held to the table's span) */
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (t->phi[mid] <= u)
            lo = mid;
        else
            hi = mid;
    }
    const double *M = t->curvature;
    double h = t->phi[hi] - t->phi[lo], a = t->phi[hi] - u, b = u - t->phi[lo];
    double y0 = cam_table_y(t->lift, t->n, lo), y1 = cam_table_y(t->lift, t->n, hi);
    double value = (M[lo] * a * a * a + M[hi] * b * b * b) / (6.0 * h) + (y0 / h - M[lo] * h / 6.0) * a +
                   (y1 / h - M[hi] * h / 6.0) * b;
    double slope = (M[hi] * b * b - M[lo] * a * a) / (2.0 * h) + (y1 - y0) / h - (M[hi] - M[lo]) * h / 6.0;
    double curvature = (M[lo] * a + M[hi] * b) / h;
    if (fabs(slope) <= CAM_TABLE_SLOPE_NOISE * t->range) slope = 0.0;
    /* from the table's angle u and lift to the model's phi and x (0 .. plunger.stroke) */
    double k = m->params.plunger_stroke / t->range, g = t->angle_scale;
    s[0] = (value - t->low) * k;
    s[1] = slope * g * k;
    s[2] = curvature * g * g * k;
    if (s3 != NULL) *s3 = (M[hi] - M[lo]) / h * g * g * g * k;
}

void dose_cam_table_phases(const dose_model_t *m, double start[4], double length[4])
{
    for (int j = 0; j < 4; j++) start[j] = m->cam_table.phase_start[j], length[j] = m->cam_table.phase_length[j];
}

void dose_cam_table_validate(const dose_model_t *m, dose_rule_report_t *r)
{
    if ((int)cam_params(m)->law != CAM_TABLE) return;
    const dose_cam_table_t *t = &m->cam_table;
    double stroke = m->params.plunger_stroke;
    if (t->n == 0)
        dose_rule_broken(r, "cam.law = table: needs a cam table (dose_set_cam_table; dosesim: cam.table = FILE.csv)");
    else if (!(fabs(t->range - stroke) <= CAM_TABLE_STROKE_TOLERANCE * stroke))
        dose_rule_broken(r,
                         "cam table: its lift spans %.9g m (lowest to highest row); plunger.stroke = %.9g m must be "
                         "that range to within %g %% (a lift in mm rather than m, or a stroke not set?)",
                         t->range, stroke, 100.0 * CAM_TABLE_STROKE_TOLERANCE);
}
