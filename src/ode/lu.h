/*
 * lu.h - small dense LU factorization with partial (row) pivoting, in place, row-major,
 * no allocation: the stiff method's linear algebra (n is the ODE size, a few to a few hundred).
 */
#ifndef DOSE_ODE_LU_H
#define DOSE_ODE_LU_H

#include <stddef.h>

/* Factor the n x n row-major matrix a (a[i*n + j]) into P A = L U in place: U on and above the
 * diagonal, the multipliers of L (unit diagonal) below it; piv[k] is the row swapped with row k
 * at step k. Returns 0, or k + 1 when the pivot of column k is zero or not finite (singular:
 * the contents of a are then unusable). */
int ode_lu_factor(size_t n, double *a, int *piv);

/* Solve A x = b with the factors of ode_lu_factor; b is overwritten by x. */
void ode_lu_solve(size_t n, const double *a, const int *piv, double *b);

#endif /* DOSE_ODE_LU_H */
