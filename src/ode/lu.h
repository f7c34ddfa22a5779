/*
 * lu.h - small dense LU factorization with partial (row) pivoting, in place, row-major,
 * no allocation: the stiff method's linear algebra (n is the ODE size, a few to a few hundred).
 */
#ifndef DOSE_ODE_LU_H
#define DOSE_ODE_LU_H

#include <stddef.h>

/* For kernels instantiated per small size (n unknowns, s stages): inlined with the size a
 * constant, their short loops unroll and their vectors stay in registers. */
#if defined(__GNUC__)
#define ODE_ALWAYS_INLINE __attribute__((always_inline)) inline
#define ODE_UNROLL _Pragma("GCC unroll 8")
#else
#define ODE_ALWAYS_INLINE inline
#define ODE_UNROLL
#endif

/* Factor the n x n row-major matrix a (a[i*n + j]) into P A = L D U in place: the multipliers
 * of L (unit diagonal) below the diagonal, the reciprocals of the pivots (D^-1) on it, U (unit
 * diagonal: each row of the eliminated matrix divided by its pivot) above it; rows[k] is the
 * row of A that became row k of P A. Returns 0, or k + 1 when the pivot of column k is zero or
 * not finite (singular: the contents of a are then unusable). */
int dose_lu_factor(size_t n, double *a, int *rows);

/* L y = x, then D U x = y, in place, with the factors of dose_lu_factor (x already gathered
 * through rows). Both substitutions in column (axpy) order: the updates of one column are
 * independent of each other, so the chain of dependent operations is n long instead of n^2 / 2
 * as in the dot-product order. With U of unit diagonal, D^-1 y is one independent product per
 * component and the chain of the back substitution is one multiply-add per row, not two
 * operations: the stiff method solves 6 to 8 times per step, each solve waiting for the last. */
static ODE_ALWAYS_INLINE void dose_lu_substitute(const size_t n, const double *restrict a,
                                                double *restrict x)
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
    for (k = 0; k < n; k++)
        x[k] *= a[k * n + k];
    ODE_UNROLL
    for (k = n; k-- > 1;) {
        const double xk = x[k];
        ODE_UNROLL
        for (i = 0; i < k; i++)
            x[i] -= a[i * n + k] * xk;
    }
}

#endif /* DOSE_ODE_LU_H */
