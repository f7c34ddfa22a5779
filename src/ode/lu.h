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

/* Factor the n x n row-major matrix a (a[i*n + j]) into P A = L U in place: U above the
 * diagonal and the reciprocals of its pivots on it, the multipliers of L (unit diagonal) below
 * it; rows[k] is the row of A that became row k of P A. Returns 0, or k + 1 when the pivot of
 * column k is zero or not finite (singular: the contents of a are then unusable). */
int ode_lu_factor(size_t n, double *a, int *rows);

/* x = A^-1 (b[rows[0]], ..., b[rows[n-1]]) with the factors of ode_lu_factor: the right-hand
 * side is gathered through rows, so a caller may pass the index composition of its own
 * permutation and rows (x and b must not overlap). */
void ode_lu_solve(size_t n, const double *restrict a, const int *restrict rows,
                  const double *restrict b, double *restrict x);

#endif /* DOSE_ODE_LU_H */
