/* linalg.h — the only gateway to LAPACK (implemented in src/common/linalg.c).
 *
 * Matrices are dense, row-major, with their dimensions spelled out; outputs
 * come first. Every LAPACK `info` is checked and mapped to an AdStatus.
 * These functions are thread-safe (no shared state) and do not keep any
 * pointer they are given.
 */
#ifndef ARMDYN_LINALG_H
#define ARMDYN_LINALG_H

#include "armdyn/status.h"

/* LU factorisation in place of the n×n matrix a (row-major), with partial
 * pivoting (ipiv: n entries). *rcond receives the reciprocal condition
 * number in the 1-norm (0 for a singular matrix); rcond may be NULL.
 * AD_ERR_SINGULAR when an exact zero pivot appears. */
AdStatus ad_la_lu_factor(double *a, int n, int *ipiv, double *rcond);

/* Solves with the factors of ad_la_lu_factor: b (n×nrhs, row-major) is
 * overwritten by the solution. */
AdStatus ad_la_lu_solve(const double *lu, int n, const int *ipiv, double *b, int nrhs);

/* Least-squares / minimum-norm solution of a x = b by SVD (dgelsd).
 * a: m×n row-major, destroyed. b: max(m,n)×nrhs row-major; on return its
 * first n rows hold x. Singular values below rcond_limit·s_max are treated
 * as zero; *rank (may be NULL) receives the effective rank. */
AdStatus ad_la_lstsq(double *a, int m, int n, double *b, int nrhs,
                     double rcond_limit, int *rank);

/* Thin SVD a = U diag(s) Vᵀ of the m×n matrix a (destroyed).
 * s: min(m,n). u: m×min(m,n) or NULL. vt: min(m,n)×n or NULL. */
AdStatus ad_la_svd(double *u, double *s, double *vt, double *a, int m, int n);

/* Eigen-decomposition of the symmetric n×n matrix a: eigenvalues w
 * (ascending) and, in a, the eigenvectors as columns. */
AdStatus ad_la_sym_eig(double *w, double *a, int n);

/* motion-analysis */

/* Cholesky factorisation in place of the symmetric positive definite band
 * matrix a (n×n, kd sub-diagonals). Storage: ab is an n×(kd+1) row-major
 * array whose row j holds column j's lower band, ab[j*(kd+1) + k] = a(j+k, j)
 * for k = 0..kd (entries past the matrix end are ignored). On return ab
 * holds the factor L (a = L Lᵀ) in the same layout.
 * AD_ERR_SINGULAR when a is not positive definite. */
AdStatus ad_la_band_chol_factor(double *ab, int n, int kd);

/* Solves a x = b with the factor of ad_la_band_chol_factor; b (n) is
 * overwritten by x. */
AdStatus ad_la_band_chol_solve(const double *ab, int n, int kd, double *b);

/* Solves a x = b for a small symmetric positive definite a (n×n
 * row-major, lower triangle used, destroyed) by Cholesky; b (n×nrhs,
 * row-major) is overwritten by x. AD_ERR_SINGULAR when a is not positive
 * definite. For n ≤ 8 the factorisation is done here without LAPACK (its
 * call overhead dominates at that size); larger n use dposv. */
AdStatus ad_la_spd_solve(double *a, int n, double *b, int nrhs);

#endif
