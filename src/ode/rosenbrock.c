/*
 * rosenbrock.c - stiffly accurate, L-stable Rosenbrock methods with dense output, driven by a
 * tableau (rosenbrock_tableaus.c): RODAS4, order 4(3) in six stages (Hairer & Wanner, Solving
 * ODEs II, 2nd ed., section IV.7, and their code rodas), and Rodas5P, order 5(4) in eight
 * stages (Steinebach 2023). docs/stiff.md explains the choice.
 *
 * One step from (t, y), with J = df/dy (t, y), fx = df/dt (t, y) and the iteration matrix
 * E = I / (h gamma) - J, factored once per attempt, stages i = 1 .. s:
 *   E k_i = f(t + alpha_i h, y + sum_{j<i} a_ij k_j) + sum_{j<i} (c_ij / h) k_j + h d_i fx
 *   y1 = y + sum_{j<s} a_sj k_j + k_s,   err = ||k_s||.
 * Both methods are stiffly accurate: the last stages' values are the previous stage value plus
 * its increment, so the solution is the last stage value plus k_s and the embedded solution of
 * one order less is the last stage value itself; the error estimate is k_s.
 * The Jacobian (and fx) is that of the step's start point: after a rejection it is re-used and
 * only E is refactored; after an accepted step it is evaluated anew. J comes from the user's
 * callback (dose_ode_set_jacobian) or by forward differences, column by column, with the
 * increments 1e-8 max(|y_j|, atol_j / rtol) (docs/stiff.md says why not rodas' own); fx by a
 * forward difference in t (one evaluation per Jacobian), or 0 without one for a problem
 * declared autonomous. A J with a NaN or an infinity stops with DOSE_ENONFINITE and is not kept.
 *
 * States that f does not depend on (an all-zero column of J: integral states such as a
 * delivered volume or an energy) are not part of the linear algebra. With A the other states
 * and Q these, E = [E_AA 0; -J_QA I/(h gamma)] is block lower triangular, so each stage solves
 * E_AA k_A = r_A with the factors of E_AA alone and then k_Q = h gamma (r_Q + J_QA k_A): the
 * same solution, found from an m x m factorization instead of an n x n one (the hydraulic
 * dosing model: 5 of its 9 states). The zero columns are found anew with every Jacobian.
 *
 * Error norm and controller are those of rodas: err = sqrt(1/n sum (k_s,i / sk_i)^2) with
 * sk_i = atol_i + rtol max(|y0_i|, |y1_i|); fac = max(1/6, min(5, err^(1/q) / 0.9)), h_new =
 * h / fac, q the order of the solution, with Gustafsson's predictive controller on accepted
 * steps. A singular E (zero or non-finite pivot) makes the driver retry with a smaller step;
 * SINGULAR_LIMIT singular matrices in a row end with DOSE_ESINGULAR.
 *
 * Dense output: y(s) = (1 - s) y0 + s (y1 + (1 - s)(w_1 + s (w_2 + s w_3 ...))), the w_r
 * combinations of the stages given by the tableau (order 3 for both methods).
 *
 * Workspace: all in the integrator's block (stage[0 .. s-1] = k_1 .. k_s, then fx, a scratch
 * vector and the A part of a stage; ynew holds the stage values; jacobian; lu holds the
 * factors of E_AA, m x m, followed by J_QA, dense ((n - m) x m) or its nonzero entries
 * (sparse_jqa: values, row starts, columns; within the n x n block, as m + 2 <= 2 n);
 * pivots = the state behind each row of the factored E_AA; active = the indices of A then
 * those of Q); nothing is allocated.
 */
#include <math.h>
#include <string.h>

#include "minmax.h"
#include "ode/lu.h"
#include "ode/ode_internal.h"
#include "ode/rosenbrock.h"

/* Controller of rodas: 0.2 <= h_new / h <= 6 (FAC1 = 1/0.2, FAC2 = 1/6), SAFE = 0.9. */
#define SAFE 0.9
#define FACL 5.0
#define FACR (1.0 / 6.0)
#define PREDICTIVE 1           /* Gustafsson's controller (rodas' default, IWORK(3) = 1) */
#define SINGULAR_LIMIT 5       /* singular matrices in a row before DOSE_ESINGULAR */
#define FD_UROUND 1.0e-16      /* rodas' UROUND in the difference increments */
#define SQRT_UROUND 1.0e-8

/* The work vectors after the stages */
enum { FX = ROS_MAX_STAGES, DY, KA };
typedef char rosenbrock_stages_fit[KA < ODE_NSTAGE ? 1 : -1];

static const rosenbrock_tableau_t *tableau(const struct dose_ode *ode)
{
    return ode->method->tableau;
}

static void rosenbrock_reset(struct dose_ode *ode)
{
    struct ode_rosenbrock_state *s = &ode->method_state.rosenbrock;
    s->jac_valid = 0;
    s->nsing = 0;
    s->naccpt = 0;
    s->hacc = 0.0;
    s->erracc_floor = pow(1.0e-2, 1.0 / (double)tableau(ode)->order);
    s->erracc_root = s->erracc_floor;
}

static double sq(double x) { return x * x; }

/* HINIT of Hairer's codes for the method's order (hinit.c); rodas itself starts at 1e-6. */
static int rosenbrock_initial_step(struct dose_ode *ode, double tout, double hmax, double *hout)
{
    return dose_ode_initial_step(ode, tout, hmax, (double)tableau(ode)->order, hout);
}

/* J and fx at the step's start (t, y), f0 = f(t, y). */
static int rosenbrock_jacobian(struct dose_ode *ode)
{
    const size_t n = ode->n;
    const double t = ode->t, *y = ode->y, *f0 = ode->f;
    double *jac = ode->jacobian, *yp = ode->ynew, *fp = ode->stage[DY], *fx = ode->stage[FX];
    double delt;
    size_t i, j;
    int rc;

    ode->stats.njac++;
    if (ode->jac != NULL) {
        if (ode->jac(dose_ode_public_time(ode, t), y, f0, jac, ode->user) != 0)
            return DOSE_ECALLBACK;
    } else {
        memcpy(yp, y, n * sizeof *yp);
        for (j = 0; j < n; j++) {
            double ysafe = y[j], scale = fmax(fabs(ysafe), ode->atol[j] / ode->rtol);
            delt = scale > 0.0 ? SQRT_UROUND * scale : sqrt(FD_UROUND * 1.0e-5);
            yp[j] = ysafe + delt;
            delt = yp[j] - ysafe; /* the increment actually representable */
            if ((rc = dose_ode_call_rhs(ode, t, yp, fp)) != 0)
                return rc;
            for (i = 0; i < n; i++)
                jac[i * n + j] = (fp[i] - f0[i]) / delt;
            yp[j] = ysafe;
        }
    }
    if (ode->autonomous) {
        memset(fx, 0, n * sizeof *fx);
    } else {
        /* the increment of the caller's time, which f sees (t is internal: ode_internal.h) */
        const double t_caller = dose_ode_public_time(ode, t);
        double tp = t + sqrt(FD_UROUND * fmax(1.0e-5, fabs(t_caller)));
        delt = dose_ode_public_time(ode, tp) - t_caller;
        if ((rc = dose_ode_call_rhs(ode, tp, y, fp)) != 0)
            return rc;
        for (i = 0; i < n; i++)
            fx[i] = (fp[i] - f0[i]) / delt;
    }
    return 0;
}

/* Sort the states into A (f depends on them: a column of J with a non-zero entry), listed
 * first in ode->active, and Q (the rest), listed after them. A column's scan stops at its first
 * non-zero entry (a NaN counts as one): only Q's columns are read in full. */
static void rosenbrock_partition(struct dose_ode *ode)
{
    const size_t n = ode->n;
    const double *jac = ode->jacobian;
    int *order = ode->active;
    size_t i, j, m = 0, q = n;
    for (j = 0; j < n; j++) {
        const double *column = jac + j;
        for (i = 0; i < n && column[i * n] == 0.0; i++)
            ;
        if (i < n)
            order[m++] = (int)j;
        else
            order[--q] = (int)j;
    }
    ode->method_state.rosenbrock.nactive = m;
}

/* J_QA is kept after the factors of E_AA in lu, once per Jacobian. With m below
 * SPARSE_QA_MIN it is dense, (n - m) x m, and the stage solves' product k_Q = hgamma (r_Q +
 * J_QA k_A) unrolls over its rows; from SPARSE_QA_MIN on only its nonzero entries are kept:
 * their values row by row (room for (n - m) m of them), then as ints the start of each row's
 * entries (n - m + 1) and the column (in A's order) of each entry. The rows of Q are the
 * integrals' (a volume's, an energy's: one or two entries of m each); in callgrind the sparse
 * rows saved 1.2% of a hydraulic cycle (m up to 5) and cost 0.7% of a cam cycle (m up to 3). */
#define SPARSE_QA_MIN 4

typedef struct {
    double *values;
    int *starts, *columns;
} sparse_jqa_t;

static sparse_jqa_t sparse_jqa(const struct dose_ode *ode, size_t m)
{
    const size_t n = ode->n;
    sparse_jqa_t j;
    j.values = ode->lu + m * m;
    j.starts = (int *)(void *)(j.values + (n - m) * m);
    j.columns = j.starts + (n - m + 1);
    return j;
}

/* J_QA from J, dense or sparse as m says. Returns 0, or ODE_NONFINITE when J has a NaN or an
 * infinity there (x * 0 is 0 for every finite x and NaN otherwise). */
static int split_jacobian(struct dose_ode *ode)
{
    const size_t n = ode->n, m = ode->method_state.rosenbrock.nactive;
    const double *jac = ode->jacobian;
    const int *order = ode->active;
    const sparse_jqa_t j = sparse_jqa(ode, m);
    double finite_probe = 0.0;
    size_t b, q;
    int count = 0;
    if (m == n)
        return 0; /* no Q: nothing to keep (and no room past the factors) */
    for (q = m; q < n; q++) {
        const double *row = jac + (size_t)order[q] * n;
        if (m < SPARSE_QA_MIN) {
            for (b = 0; b < m; b++) {
                j.values[(q - m) * m + b] = row[order[b]];
                finite_probe += row[order[b]] * 0.0;
            }
            continue;
        }
        j.starts[q - m] = count;
        for (b = 0; b < m; b++) {
            const double entry = row[order[b]];
            finite_probe += entry * 0.0;
            if (entry != 0.0) {
                j.values[count] = entry;
                j.columns[count] = (int)b;
                count++;
            }
        }
    }
    if (m >= SPARSE_QA_MIN)
        j.starts[n - m] = count;
    return finite_probe != 0.0 ? ODE_NONFINITE : 0;
}

/* E_AA = I / (h gamma) - J_AA into lu (m x m); factor E_AA. The pivots end up composed with
 * the partition: pivots[r] is the state whose equation is row r of P E_AA. Returns 0,
 * ODE_NONFINITE when J_AA has a NaN or an infinity (a user's Jacobian may; J_QA is checked by
 * split_jacobian), or ODE_RECOVER when E_AA is singular. */
static int iteration_matrix(struct dose_ode *ode, double fac)
{
    const size_t n = ode->n, m = ode->method_state.rosenbrock.nactive;
    const double *jac = ode->jacobian;
    const int *order = ode->active;
    int *rows = ode->pivots;
    double *lu = ode->lu;
    double finite_probe = 0.0;
    size_t a, b;
    for (a = 0; a < m; a++) {
        const double *row = jac + (size_t)order[a] * n;
        for (b = 0; b < m; b++) {
            const double entry = row[order[b]];
            lu[a * m + b] = -entry;
            finite_probe += entry * 0.0;
        }
        lu[a * m + a] += fac;
    }
    if (finite_probe != 0.0)
        return ODE_NONFINITE;
    if (dose_lu_factor(m, lu, rows) != 0)
        return ODE_RECOVER;
    for (a = 0; a < m; a++)
        rows[a] = order[rows[a]];
    return 0;
}

/* k = E^-1 r for one stage, r = k + f on entry (the sums over the earlier stages in k, the
 * stage's f added as it is gathered): E_AA k_A = r_A, then k_Q = hgamma (r_Q + J_QA k_A).
 * Instantiated per small m like the LU solve: the unknowns stay in registers. */
static ODE_ALWAYS_INLINE void solve_partitioned(struct dose_ode *ode, const size_t m, double hgamma,
                                                double *restrict k, const double *restrict f, double *restrict v)
{
    const size_t n = ode->n;
    const int *restrict rows = ode->pivots, *restrict order = ode->active;
    const double *restrict lu = ode->lu;
    const sparse_jqa_t jqa = sparse_jqa(ode, m);
    size_t a, q;
    int e;
    ODE_UNROLL
    for (a = 0; a < m; a++)
        v[a] = k[rows[a]] + f[rows[a]];
    dose_lu_substitute(m, lu, v);
    for (q = m; q < n; q++) {
        double s = k[order[q]] + f[order[q]];
        if (m < SPARSE_QA_MIN) {
            const double *restrict row = jqa.values + (q - m) * m;
            ODE_UNROLL
            for (a = 0; a < m; a++)
                s += row[a] * v[a];
        } else {
            for (e = jqa.starts[q - m]; e < jqa.starts[q - m + 1]; e++)
                s += jqa.values[e] * v[jqa.columns[e]];
        }
        k[order[q]] = hgamma * s;
    }
    ODE_UNROLL
    for (a = 0; a < m; a++)
        k[order[a]] = v[a];
}

#define SOLVE_FIXED(M)                                                                          \
    case M: {                                                                                   \
        double v[M];                                                                            \
        solve_partitioned(ode, M, hgamma, k, f, v);                                             \
        return;                                                                                 \
    }

static void stage_solve(struct dose_ode *ode, double hgamma, double *restrict k, const double *restrict f)
{
    switch (ode->method_state.rosenbrock.nactive) {
    SOLVE_FIXED(1)
    SOLVE_FIXED(2)
    SOLVE_FIXED(3)
    SOLVE_FIXED(4)
    SOLVE_FIXED(5)
    SOLVE_FIXED(6)
    SOLVE_FIXED(7)
    SOLVE_FIXED(8)
    default:
        solve_partitioned(ode, ode->method_state.rosenbrock.nactive, hgamma, k, f, ode->stage[KA]);
    }
}

/* The stages of one attempt, for a tableau of ns stages; E is factored. Instantiated for each
 * method's stage count, so that the loops over the stages unroll, and with and without the
 * h d_i df/dt terms (with_fx 0: an autonomous problem, whose df/dt is 0). */
static ODE_ALWAYS_INLINE int stages(struct dose_ode *ode, const rosenbrock_tableau_t *tab, const int ns,
                                    const int with_fx, double h)
{
    const size_t n = ode->n;
    const double t = ode->t, hgamma = h * tab->gamma, inv_h = 1.0 / h;
    const double *restrict y = ode->y, *restrict fx = ode->stage[FX];
    double *restrict yn = ode->ynew, *restrict dy = ode->stage[DY];
    double *restrict kall = ode->stage[0]; /* the stages lie one after the other: k_j at j n */
    size_t c;
    int i, j, rc;

    ODE_UNROLL /* the stage index a constant: the sums over the earlier stages unroll fully */
    for (i = 0; i < ns; i++) {
        const double hd = h * tab->d[i];
        double ch[ROS_MAX_STAGES] = {0};
        double *restrict ki = kall + (size_t)i * n;
        const double *restrict fi = ode->f;
        ODE_UNROLL
        for (j = 0; j < i; j++)
            ch[j] = tab->c[i][j] * inv_h;
        /* The sums over the earlier stages, the stage value's and the right side's in one pass
         * (each k_j read once); f of this stage is added last, in the solve. */
        if (i >= tab->chained) { /* the previous stage value (in yn) plus its increment */
            const double *restrict kp = kall + (size_t)(i - 1) * n;
            for (c = 0; c < n; c++) {
                double sum = with_fx ? hd * fx[c] : 0.0;
                yn[c] += kp[c];
                ODE_UNROLL
                for (j = 0; j < i; j++)
                    sum += ch[j] * kall[(size_t)j * n + c];
                ki[c] = sum;
            }
        } else {
            /* component by component: the sums stay in registers */
            for (c = 0; c < n; c++) {
                double value = y[c], sum = with_fx ? hd * fx[c] : 0.0;
                ODE_UNROLL
                for (j = 0; j < i; j++) {
                    const double kj = kall[(size_t)j * n + c];
                    value += tab->a[i][j] * kj;
                    sum += ch[j] * kj;
                }
                if (i > 0)
                    yn[c] = value;
                ki[c] = sum;
            }
        }
        if (i > 0) {
            if ((rc = dose_ode_call_rhs(ode, t + tab->alpha[i] * h, yn, dy)) != 0)
                return rc;
            fi = dy;
        }
        stage_solve(ode, hgamma, ki, fi);
    }
    return 0;
}

static int rosenbrock_attempt(struct dose_ode *ode, double h, double *errout)
{
    const rosenbrock_tableau_t *tab = tableau(ode);
    struct ode_rosenbrock_state *s = &ode->method_state.rosenbrock;
    const size_t n = ode->n;
    const double rtol = ode->rtol;
    const double *restrict y = ode->y, *restrict atol = ode->atol;
    const double *restrict klast = ode->stage[tab->stages - 1];
    double *restrict yn = ode->ynew;
    double err = 0.0;
    size_t c;
    int rc;

    if (!s->jac_valid) {
        if ((rc = rosenbrock_jacobian(ode)) != 0)
            return rc;
        rosenbrock_partition(ode);
        if (split_jacobian(ode) != 0) { /* not kept: a later call evaluates J anew */
            ode->stats.ndecomp++;
            return DOSE_ENONFINITE;
        }
        s->jac_valid = 1;
    }

    ode->stats.ndecomp++;
    rc = iteration_matrix(ode, 1.0 / (h * tab->gamma));
    if (rc == ODE_NONFINITE) { /* not kept: a later call evaluates J anew */
        s->jac_valid = 0;
        return DOSE_ENONFINITE;
    }
    if (rc != 0) {
        if (++s->nsing >= SINGULAR_LIMIT)
            return DOSE_ESINGULAR;
        return ODE_RECOVER;
    }
    s->nsing = 0;

    /* rosenbrock_tableaus.c: every tableau has 6 or 8 stages */
    if (ode->autonomous) /* df/dt = 0: its terms left out (they add zeros) */
        rc = tab->stages == 6 ? stages(ode, tab, 6, 0, h) : stages(ode, tab, ROS_MAX_STAGES, 0, h);
    else
        rc = tab->stages == 6 ? stages(ode, tab, 6, 1, h) : stages(ode, tab, ROS_MAX_STAGES, 1, h);
    if (rc != 0)
        return rc;

    /* the solution: the last stage value plus its increment, whose size is the error */
    for (c = 0; c < n; c++) {
        double sk;
        yn[c] += klast[c];
        sk = atol[c] + rtol * dose_larger(fabs(yn[c]), fabs(y[c]));
        if (sk < 1e-300)
            sk = 1e-300;
        err += sq(klast[c] / sk);
    }
    err = sqrt(err / (double)n);
    if (!isfinite(err)) /* the stages overflowed: retry smaller */
        return ODE_NONFINITE;
    *errout = err;
    /* f at the new point, the next step's f0: only needed when the step is accepted */
    if (err <= 1.0 && (rc = dose_ode_call_rhs(ode, ode->t + h, yn, ode->fnew)) != 0)
        return rc;
    return 0;
}

/* One power per step: Gustafsson's (err^2 / erracc)^(1/q) is err_root^2 / erracc_root. */
static double rosenbrock_control(struct dose_ode *ode, double h, double err)
{
    struct ode_rosenbrock_state *s = &ode->method_state.rosenbrock;
    const double err_root = pow(err, 1.0 / (double)tableau(ode)->order);
    double fac = dose_larger(dose_smaller(err_root / SAFE, FACL), FACR);
    double hnew = h / fac;
    if (err <= 1.0) {
        if (PREDICTIVE) {
            if (s->naccpt >= 1) {
                double facgus = (s->hacc / h) * (err_root * err_root / s->erracc_root) / SAFE;
                facgus = dose_larger(dose_smaller(facgus, FACL), FACR);
                fac = dose_larger(facgus, fac);
                hnew = h / fac;
            }
            s->hacc = h;
            s->erracc_root = dose_larger(err_root, s->erracc_floor);
        }
        s->naccpt++;
    }
    return hnew;
}

/* w_r = sum_j dense_rj k_j for ns stages and nd combinations, constants where instantiated. */
static ODE_ALWAYS_INLINE void dense_coefficients(struct dose_ode *ode, const rosenbrock_tableau_t *tab,
                                                 const int ns, const int nd)
{
    const size_t n = ode->n;
    const double *restrict kall = ode->stage[0];
    int r, j;
    size_t c;
    ODE_UNROLL
    for (r = 0; r < nd; r++) {
        double *restrict w = ode->cont[2 + r];
        const double *coef = tab->dense[r];
        for (c = 0; c < n; c++) {
            double sum = 0.0;
            ODE_UNROLL
            for (j = 0; j < ns; j++)
                sum += coef[j] * kall[(size_t)j * n + c];
            w[c] = sum;
        }
    }
}

/* The dense coefficients: cont[0] = y0, cont[1] = y1, cont[1 + r] = w_r. The Jacobian of the
 * step's start no longer applies at its end. */
static void rosenbrock_accepted(struct dose_ode *ode, double h)
{
    const rosenbrock_tableau_t *tab = tableau(ode);
    const size_t n = ode->n;
    (void)h;
    memcpy(ode->cont[0], ode->y, n * sizeof(double));
    memcpy(ode->cont[1], ode->ynew, n * sizeof(double));
    /* rosenbrock_tableaus.c: 6 stages with 2 combinations, or 8 with 3 */
    if (tab->stages == 6)
        dense_coefficients(ode, tab, 6, 2);
    else
        dense_coefficients(ode, tab, ROS_MAX_STAGES, ROS_MAX_DENSE);
    ode->method_state.rosenbrock.jac_valid = 0;
}

/* The interpolant of the last step at t. A caller sampling a fine grid asks it at many points
 * inside each step, so with GCC or Clang the components go in pairs, as one vector of two: the
 * same operations in the same order for each component as one at a time, and no contraction
 * into fused multiply-adds in ISO C mode, so the results are identical to the bit. */
#define ROS_DENSE3(c) (y0[c] * s1 + s * (y1[c] + s1 * (w1[c] + s * (w2[c] + s * w3[c]))))
#define ROS_DENSE2(c) (y0[c] * s1 + s * (y1[c] + s1 * (w1[c] + s * w2[c])))
#if defined(__GNUC__)
typedef double ros_pair_t __attribute__((vector_size(2 * sizeof(double))));
static ros_pair_t ros_pair_at(const double *p)
{
    ros_pair_t v;
    memcpy(&v, p, sizeof v);
    return v;
}
#define ROS_PAIRS 1
#else
#define ROS_PAIRS 0
#endif

static void rosenbrock_dense(const struct dose_ode *ode, double t, double *y)
{
    const int nd = tableau(ode)->ndense;
    const size_t n = ode->n;
    const double s = (t - ode->t_old) / ode->h_done, s1 = 1.0 - s;
    const double *restrict y0 = ode->cont[0], *restrict y1 = ode->cont[1];
    const double *restrict w1 = ode->cont[2], *restrict w2 = ode->cont[3], *restrict w3 = ode->cont[4];
    size_t c = 0;
    int r;
    if (nd == 3) {
#if ROS_PAIRS
        const ros_pair_t ps = {s, s}, ps1 = {s1, s1};
        for (; c + 1 < n; c += 2) {
            ros_pair_t v = ps1 * (ros_pair_at(w1 + c) + ps * (ros_pair_at(w2 + c) + ps * ros_pair_at(w3 + c)));
            v = ros_pair_at(y0 + c) * ps1 + ps * (ros_pair_at(y1 + c) + v);
            memcpy(y + c, &v, sizeof v);
        }
#endif
        for (; c < n; c++)
            y[c] = ROS_DENSE3(c);
    } else if (nd == 2) {
#if ROS_PAIRS
        const ros_pair_t ps = {s, s}, ps1 = {s1, s1};
        for (; c + 1 < n; c += 2) {
            ros_pair_t v = ps1 * (ros_pair_at(w1 + c) + ps * ros_pair_at(w2 + c));
            v = ros_pair_at(y0 + c) * ps1 + ps * (ros_pair_at(y1 + c) + v);
            memcpy(y + c, &v, sizeof v);
        }
#endif
        for (; c < n; c++)
            y[c] = ROS_DENSE2(c);
    } else {
        for (; c < n; c++) {
            double w = ode->cont[1 + nd][c];
            for (r = nd - 1; r >= 1; r--)
                w = ode->cont[1 + r][c] + s * w;
            y[c] = y0[c] * s1 + s * (y1[c] + s1 * w);
        }
    }
}
#undef ROS_DENSE3
#undef ROS_DENSE2
#undef ROS_PAIRS

const ode_method_t dose_ode_method_rodas4 = {
    "rodas4", rosenbrock_reset, rosenbrock_initial_step, rosenbrock_attempt,
    rosenbrock_control, rosenbrock_accepted, rosenbrock_dense, &dose_rosenbrock_rodas4,
    {4, 3, 3, 1, 0, 1}
};

const ode_method_t dose_ode_method_rodas5p = {
    "rodas5p", rosenbrock_reset, rosenbrock_initial_step, rosenbrock_attempt,
    rosenbrock_control, rosenbrock_accepted, rosenbrock_dense, &dose_rosenbrock_rodas5p,
    {5, 4, 3, 1, 0, 1}
};
