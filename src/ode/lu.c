/*
 * lu.c - dense LU with partial pivoting (Doolittle, right-looking, as LINPACK's DGEFA and
 * Hairer's DEC), row-major; the substitutions with its factors are inline in lu.h.
 *
 * The stiff method factors a small matrix every attempt (the dosing models: 1 to 5 unknowns):
 * the kernel is instantiated for each size up to 6 (the switch of dose_lu_factor), where its
 * loops unroll and the index arithmetic folds; every size takes the same operations in the same
 * order.
 */
#include <math.h>

#include "ode/lu.h"

static ODE_ALWAYS_INLINE int lu_factor(const size_t n, double *restrict a, int *restrict rows)
{
    size_t i, j, k;
    ODE_UNROLL
    for (k = 0; k < n; k++)
        rows[k] = (int)k;
    ODE_UNROLL
    for (k = 0; k < n; k++) {
        double *rk = a + k * n;
        double amax = fabs(rk[k]), pinv;
        size_t p = k;
        ODE_UNROLL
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
            ODE_UNROLL
            for (j = 0; j < n; j++) {
                double tmp = rk[j];
                rk[j] = rp[j];
                rp[j] = tmp;
            }
        }
        pinv = 1.0 / rk[k];
        ODE_UNROLL
        for (j = k + 1; j < n; j++)
            rk[j] *= pinv;
        ODE_UNROLL
        for (i = k + 1; i < n; i++) {
            double *ri = a + i * n;
            double lik = ri[k];
            ri[k] = lik * pinv;
            if (lik != 0.0) {
                ODE_UNROLL
                for (j = k + 1; j < n; j++)
                    ri[j] -= lik * rk[j];
            }
        }
        rk[k] = pinv;
    }
    return 0;
}

#define FACTOR_FIXED(N)                                                                         \
    case N:                                                                                     \
        return lu_factor(N, a, rows);

int dose_lu_factor(size_t n, double *a, int *rows)
{
    switch (n) {
    FACTOR_FIXED(1)
    FACTOR_FIXED(2)
    FACTOR_FIXED(3)
    FACTOR_FIXED(4)
    FACTOR_FIXED(5)
    FACTOR_FIXED(6)
    default:
        return lu_factor(n, a, rows);
    }
}
