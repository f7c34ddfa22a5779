/*
 * lu.c - dense LU with partial pivoting (Doolittle, right-looking, as LINPACK's DGEFA/DGESL
 * and Hairer's DEC/SOL), row-major. See lu.h.
 */
#include <math.h>

#include "ode/lu.h"

int ode_lu_factor(size_t n, double *a, int *piv)
{
    size_t i, j, k;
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
        piv[k] = (int)p;
        if (!(amax > 0.0) || !isfinite(amax))
            return (int)k + 1;
        if (p != k) {
            double *rp = a + p * n;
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
    }
    return 0;
}

void ode_lu_solve(size_t n, const double *a, const int *piv, double *b)
{
    size_t i, j, k;
    /* L y = P b */
    for (k = 0; k < n; k++) {
        size_t p = (size_t)piv[k];
        if (p != k) {
            double tmp = b[k];
            b[k] = b[p];
            b[p] = tmp;
        }
    }
    for (i = 1; i < n; i++) {
        const double *ri = a + i * n;
        double s = b[i];
        for (j = 0; j < i; j++)
            s -= ri[j] * b[j];
        b[i] = s;
    }
    /* U x = y */
    for (i = n; i-- > 0;) {
        const double *ri = a + i * n;
        double s = b[i];
        for (j = i + 1; j < n; j++)
            s -= ri[j] * b[j];
        b[i] = s / ri[i];
    }
}
