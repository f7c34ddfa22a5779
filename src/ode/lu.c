/*
 * lu.c - dense LU with partial pivoting (Doolittle, right-looking, as LINPACK's DGEFA and
 * Hairer's DEC), row-major; the substitutions with its factors are inline in lu.h.
 */
#include <math.h>

#include "ode/lu.h"

int dose_lu_factor(size_t n, double *a, int *rows)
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
        for (j = k + 1; j < n; j++)
            rk[j] *= pinv;
        for (i = k + 1; i < n; i++) {
            double *ri = a + i * n;
            double lik = ri[k];
            ri[k] = lik * pinv;
            if (lik != 0.0)
                for (j = k + 1; j < n; j++)
                    ri[j] -= lik * rk[j];
        }
        rk[k] = pinv;
    }
    return 0;
}
