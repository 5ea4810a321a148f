/* linalg.c — every LAPACK call of the core lives here (STYLE §2).
 * Row-major LAPACKE; each `info` mapped to an AdStatus. */
#include "armdyn/linalg.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

static AdStatus status_from_info(lapack_int info)
{
  if (info == 0)
    return AD_OK;
  if (info < 0)
    return AD_ERR_BAD_INPUT; /* an argument was illegal: a programmer error */
  return AD_ERR_SINGULAR;
}

AdStatus ad_la_lu_factor(double *a, int n, int *ipiv, double *rcond)
{
  AD_ASSERT(a && ipiv && n > 0);
  double anorm = 0.0;
  if (rcond) {
    /* 1-norm: largest column sum of |a|, needed before a is overwritten. */
    for (int j = 0; j < n; j++) {
      double s = 0.0;
      for (int i = 0; i < n; i++)
        s += fabs(a[i * n + j]);
      if (s > anorm)
        anorm = s;
    }
    *rcond = 0.0;
  }
  lapack_int info = LAPACKE_dgetrf(LAPACK_ROW_MAJOR, n, n, a, n, ipiv);
  if (info != 0)
    return status_from_info(info);
  if (rcond) {
    double rc = 0.0;
    info = LAPACKE_dgecon(LAPACK_ROW_MAJOR, '1', n, a, n, anorm, &rc);
    if (info != 0)
      return status_from_info(info);
    *rcond = rc;
  }
  return AD_OK;
}

AdStatus ad_la_lu_solve(const double *lu, int n, const int *ipiv, double *b, int nrhs)
{
  AD_ASSERT(lu && ipiv && b && n > 0 && nrhs > 0);
  return status_from_info(LAPACKE_dgetrs(LAPACK_ROW_MAJOR, 'N', n, nrhs, lu, n, ipiv, b, nrhs));
}

AdStatus ad_la_lstsq(double *a, int m, int n, double *b, int nrhs, double rcond_limit, int *rank)
{
  AD_ASSERT(a && b && m > 0 && n > 0 && nrhs > 0);
  int k = m < n ? m : n;
  double *s = malloc(sizeof *s * (size_t)k);
  if (!s)
    return AD_ERR_NOMEM;
  lapack_int r = 0;
  lapack_int info = LAPACKE_dgelsd(LAPACK_ROW_MAJOR, m, n, nrhs, a, n, b, nrhs, s,
                                   rcond_limit, &r);
  free(s);
  if (rank)
    *rank = (int)r;
  return info > 0 ? AD_ERR_NO_CONVERGE : status_from_info(info);
}

AdStatus ad_la_svd(double *u, double *s, double *vt, double *a, int m, int n)
{
  AD_ASSERT(a && s && m > 0 && n > 0);
  int k = m < n ? m : n;
  double *superb = malloc(sizeof *superb * (size_t)(k > 1 ? k : 2));
  if (!superb)
    return AD_ERR_NOMEM;
  lapack_int info = LAPACKE_dgesvd(LAPACK_ROW_MAJOR, u ? 'S' : 'N', vt ? 'S' : 'N', m, n, a, n,
                                   s, u, u ? k : 1, vt, n, superb);
  free(superb);
  return info > 0 ? AD_ERR_NO_CONVERGE : status_from_info(info);
}

AdStatus ad_la_sym_eig(double *w, double *a, int n)
{
  AD_ASSERT(w && a && n > 0);
  lapack_int info = LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'U', n, a, n, w);
  return info > 0 ? AD_ERR_NO_CONVERGE : status_from_info(info);
}

/* motion-analysis: banded and small symmetric positive definite systems.
 * The _work entry points skip LAPACKE's NaN scan and transposition: the
 * callers check their data, and these run thousands of times per trial. */

AdStatus ad_la_band_chol_factor(double *ab, int n, int kd)
{
  AD_ASSERT(ab && n > 0 && kd >= 0);
  /* Row j of our n×(kd+1) array is column j of LAPACK's lower band
   * storage, i.e. LAPACK's column-major (kd+1)×n array with ldab = kd+1. */
  return status_from_info(LAPACKE_dpbtrf_work(LAPACK_COL_MAJOR, 'L', n, kd, ab, kd + 1));
}

AdStatus ad_la_band_chol_solve(const double *ab, int n, int kd, double *b)
{
  AD_ASSERT(ab && b && n > 0 && kd >= 0);
  return status_from_info(LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', n, kd, 1, ab, kd + 1, b, n));
}

AdStatus ad_la_spd_solve(double *a, int n, double *b, int nrhs)
{
  AD_ASSERT(a && b && n > 0 && nrhs > 0);
  if (n <= 8) {
    /* Unblocked Cholesky in place (lower triangle, row-major): at this size
     * LAPACK's call and blocking overhead costs more than the arithmetic,
     * and the per-frame joint-angle fit solves thousands of these. */
    for (int j = 0; j < n; j++) {
      double d = a[j * n + j];
      for (int k = 0; k < j; k++)
        d -= a[j * n + k] * a[j * n + k];
      if (!(d > 0.0))
        return AD_ERR_SINGULAR;
      d = sqrt(d);
      a[j * n + j] = d;
      for (int i = j + 1; i < n; i++) {
        double v = a[i * n + j];
        for (int k = 0; k < j; k++)
          v -= a[i * n + k] * a[j * n + k];
        a[i * n + j] = v / d;
      }
    }
    for (int c = 0; c < nrhs; c++) {
      for (int i = 0; i < n; i++) { /* L y = b */
        double v = b[i * nrhs + c];
        for (int k = 0; k < i; k++)
          v -= a[i * n + k] * b[k * nrhs + c];
        b[i * nrhs + c] = v / a[i * n + i];
      }
      for (int i = n - 1; i >= 0; i--) { /* Lᵀ x = y */
        double v = b[i * nrhs + c];
        for (int k = i + 1; k < n; k++)
          v -= a[k * n + i] * b[k * nrhs + c];
        b[i * nrhs + c] = v / a[i * n + i];
      }
    }
    return AD_OK;
  }
  return status_from_info(LAPACKE_dposv(LAPACK_ROW_MAJOR, 'L', n, nrhs, a, n, b, nrhs));
}
