/* band.c — Cholesky factorisation and solve of the symmetric positive
 * definite band systems of the smoothing splines, in plain C.
 *
 * Pipeline position: inside every spline fit (spline.c, spline_bspline.c),
 * i.e. tens of thousands of times per analysis (GCV grid × signals). The
 * bandwidths are 2 (Reinsch) and 5 (quintic B-spline): at these sizes the
 * generic LAPACK/BLAS band routines (dpbtrf, dpbtrs) spend most of their
 * time in call and stride overhead, so the two loops are written out here
 * (issue 9: the whole analysis must get faster). Same storage as
 * ad_la_band_chol_factor (linalg.h): row j of the n × (kd + 1) array holds
 * A(j + o, j), o = 0..kd; the factor L replaces it. The tests check the
 * splines against closed forms and the conformance data, so against LAPACK's
 * results to rounding.
 */
#include "smoother.h"

#include <math.h>

AdStatus sm_band_chol_factor(double *ab, size_t n, int kd)
{
  size_t w = (size_t)kd + 1;
  for (size_t j = 0; j < n; j++) {
    double *col = ab + j * w;
    double d = col[0];
    if (!(d > 0.0) || !isfinite(d))
      return AD_ERR_SINGULAR;
    double l = sqrt(d), inv = 1.0 / l;
    col[0] = l;
    size_t last = j + (size_t)kd < n ? (size_t)kd : n - 1 - j;
    for (size_t o = 1; o <= last; o++)
      col[o] *= inv;
    /* A(k, i) −= L(k, j) L(i, j) for j < i ≤ k ≤ j + kd. */
    for (size_t o1 = 1; o1 <= last; o1++) {
      double *ci = ab + (j + o1) * w, lij = col[o1];
      for (size_t o2 = o1; o2 <= last; o2++)
        ci[o2 - o1] -= col[o2] * lij;
    }
  }
  return AD_OK;
}

void sm_band_chol_solve(const double *ab, size_t n, int kd, double *b)
{
  size_t w = (size_t)kd + 1;
  for (size_t j = 0; j < n; j++) {
    const double *col = ab + j * w;
    double x = b[j] / col[0];
    b[j] = x;
    size_t last = j + (size_t)kd < n ? (size_t)kd : n - 1 - j;
    for (size_t o = 1; o <= last; o++)
      b[j + o] -= col[o] * x;
  }
  for (size_t j = n; j-- > 0;) {
    const double *col = ab + j * w;
    double s = b[j];
    size_t last = j + (size_t)kd < n ? (size_t)kd : n - 1 - j;
    for (size_t o = 1; o <= last; o++)
      s -= col[o] * b[j + o];
    b[j] = s / col[0];
  }
}
