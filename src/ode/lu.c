/*
 * lu.c - dense LU with partial pivoting (Doolittle, right-looking, as LINPACK's DGEFA and
 * Hairer's DEC), row-major, and the solve with its factors. See lu.h.
 */
#include <math.h>

#include "ode/lu.h"

int ode_lu_factor(size_t n, double *a, int *rows)
{
    size_t i, j, k;
    for (k = 0; k < n; k++)
        rows[k] = (int)k;
    for (k = 0; k < n; k++) {
        double *rk = a + k * n;
        double amax = fabs(rk[k]), pinv;
        size_t p = k;
        for (i = k + 1; i < n; i++) {
            double v = fabs(a[i * n + k]);
            if (v > amax) {
                amax = v;
                p = i;
            }
        }
        if (!(amax > 0.0) || !isfinite(amax))
            return (int)k + 1;
        if (p != k) {
            double *rp = a + p * n;
            int r = rows[k];
            rows[k] = rows[p];
            rows[p] = r;
            for (j = 0; j < n; j++) {
                double tmp = rk[j];
                rk[j] = rp[j];
                rp[j] = tmp;
            }
        }
        pinv = 1.0 / rk[k];
        for (i = k + 1; i < n; i++) {
            double *ri = a + i * n;
            double m = ri[k] * pinv;
            ri[k] = m;
            if (m != 0.0)
                for (j = k + 1; j < n; j++)
                    ri[j] -= m * rk[j];
        }
        rk[k] = pinv; /* the solves multiply: a division on their critical path costs 4x more */
    }
    return 0;
}

/* L y = x, then U x = y, in place. Both substitutions in column (axpy) order: the updates of
 * one column are independent of each other, so the chain of dependent operations is n long
 * instead of n^2 / 2 as in the dot-product order. */
static ODE_ALWAYS_INLINE void substitute(const size_t n, const double *restrict a, double *restrict x)
{
    size_t i, k;
    ODE_UNROLL
    for (k = 0; k + 1 < n; k++) {
        const double yk = x[k];
        ODE_UNROLL
        for (i = k + 1; i < n; i++)
            x[i] -= a[i * n + k] * yk;
    }
    ODE_UNROLL
    for (k = n; k-- > 0;) {
        const double xk = x[k] * a[k * n + k];
        x[k] = xk;
        ODE_UNROLL
        for (i = 0; i < k; i++)
            x[i] -= a[i * n + k] * xk;
    }
}

/* The stiff method's systems have a handful of unknowns and are solved several times per step:
 * for each small n the loops unroll and the unknowns stay in registers. */
#define SOLVE_FIXED(N)                                                                          \
    case N: {                                                                                   \
        double v[N];                                                                            \
        ODE_UNROLL                                                                              \
        for (i = 0; i < N; i++)                                                                 \
            v[i] = b[rows[i]];                                                                  \
        substitute(N, a, v);                                                                    \
        ODE_UNROLL                                                                              \
        for (i = 0; i < N; i++)                                                                 \
            x[i] = v[i];                                                                        \
        return;                                                                                 \
    }

void ode_lu_solve(size_t n, const double *restrict a, const int *restrict rows,
                  const double *restrict b, double *restrict x)
{
    size_t i;
    switch (n) {
    SOLVE_FIXED(1)
    SOLVE_FIXED(2)
    SOLVE_FIXED(3)
    SOLVE_FIXED(4)
    SOLVE_FIXED(5)
    SOLVE_FIXED(6)
    SOLVE_FIXED(7)
    SOLVE_FIXED(8)
    default:
        for (i = 0; i < n; i++)
            x[i] = b[rows[i]];
        substitute(n, a, x);
    }
}
