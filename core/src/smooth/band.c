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

/* The loops below take the bandwidth as a parameter; the public entry
 * points call them with the constants 2 and 5, so that the compiler can
 * unroll the inner loops (inline, constant propagation). */
/* Row j of the factorisation with `last` = min(kd, n − 1 − j) entries
 * below the diagonal; 0 when the pivot is not positive. */
static inline int chol_row(double *ab, size_t j, size_t w, size_t last)
{
  double *col = ab + j * w;
  double d = col[0];
  if (!(d > 0.0) || !isfinite(d))
    return 0;
  double l = sqrt(d), inv = 1.0 / l;
  col[0] = l;
  for (size_t o = 1; o <= last; o++)
    col[o] *= inv;
  /* A(k, i) −= L(k, j) L(i, j) for j < i ≤ k ≤ j + last. */
  for (size_t o1 = 1; o1 <= last; o1++) {
    double *ci = ab + (j + o1) * w, lij = col[o1];
    for (size_t o2 = o1; o2 <= last; o2++)
      ci[o2 - o1] -= col[o2] * lij;
  }
  return 1;
}

/* The interior rows of the quintic's factorisation (kd = 5) with constant
 * trip counts, which the compiler unrolls. Same arithmetic as chol_row. */
enum { K5 = 5, W5 = 6 };

static inline int chol_row5(double *ab, size_t j)
{
  double *col = ab + j * W5;
  double d = col[0];
  if (!(d > 0.0) || !isfinite(d))
    return 0;
  double l = sqrt(d), inv = 1.0 / l;
  col[0] = l;
  for (int o = 1; o <= K5; o++)
    col[o] *= inv;
  for (int o1 = 1; o1 <= K5; o1++) {
    double *ci = ab + (j + (size_t)o1) * W5, lij = col[o1];
    for (int o2 = o1; o2 <= K5; o2++)
      ci[o2 - o1] -= col[o2] * lij;
  }
  return 1;
}

static inline AdStatus chol_factor(double *ab, size_t n, int kd)
{
  size_t w = (size_t)kd + 1, k = (size_t)kd, j = 0;
  for (; j + k < n; j++) /* interior: the full band */
    if (!(kd == K5 ? chol_row5(ab, j) : chol_row(ab, j, w, k)))
      return AD_ERR_SINGULAR;
  for (; j < n; j++)
    if (!chol_row(ab, j, w, n - 1 - j))
      return AD_ERR_SINGULAR;
  return AD_OK;
}

static inline void fwd_row(const double *ab, size_t j, size_t w, size_t last, double *b)
{
  const double *col = ab + j * w;
  double x = b[j] / col[0];
  b[j] = x;
  for (size_t o = 1; o <= last; o++)
    b[j + o] -= col[o] * x;
}

static inline void back_row(const double *ab, size_t j, size_t w, size_t last, double *b)
{
  const double *col = ab + j * w;
  double s = b[j];
  for (size_t o = 1; o <= last; o++)
    s -= col[o] * b[j + o];
  b[j] = s / col[0];
}

static inline void chol_solve(const double *ab, size_t n, int kd, double *b)
{
  size_t w = (size_t)kd + 1, k = (size_t)kd, j = 0;
  for (; j + k < n; j++)
    fwd_row(ab, j, w, k, b);
  for (; j < n; j++)
    fwd_row(ab, j, w, n - 1 - j, b);
  for (j = n; j-- > 0;)
    back_row(ab, j, w, j + k < n ? k : n - 1 - j, b);
}

/* Row ii of S = B⁻¹ from the factor (Hutchinson & de Hoog; see spline.c
 * for the recursion), `last` = min(kd, m − 1 − ii); S(k, j) is stored in
 * the row of min(k, j). */
static inline void inverse_row(double *sb, const double *lb, size_t ii, size_t w, size_t kd,
                               size_t last)
{
  const double *l = lb + w * ii; /* l[o] = L(ii + o, ii) */
  double inv = 1.0 / l[0];
  double *si = sb + w * ii;
  /* Off-diagonal entries first (o = last … 1), then the diagonal. */
  for (size_t o = last; o >= 1; o--) {
    double sum = 0.0;
    for (size_t p = 1; p < o; p++)
      sum += l[p] * sb[w * (ii + p) + (o - p)];
    const double *sj = sb + w * (ii + o);
    for (size_t p = o; p <= last; p++)
      sum += l[p] * sj[p - o];
    si[o] = -sum * inv;
  }
  double sum = 0.0;
  for (size_t o = 1; o <= last; o++)
    sum += l[o] * si[o];
  si[0] = (inv - sum) * inv;
  for (size_t o = last + 1; o <= kd; o++)
    si[o] = 0.0;
}

static inline void band_inverse(double *sb, const double *lb, size_t m, int kd)
{
  size_t w = (size_t)kd + 1, k = (size_t)kd;
  for (size_t ii = m; ii-- > 0;)
    if (ii + k < m)
      inverse_row(sb, lb, ii, w, k, k);
    else
      inverse_row(sb, lb, ii, w, k, m - 1 - ii);
}

AdStatus sm_band_chol_factor(double *ab, size_t n, int kd)
{
  return kd == 5 ? chol_factor(ab, n, 5) : kd == 2 ? chol_factor(ab, n, 2) : chol_factor(ab, n, kd);
}

void sm_band_chol_solve(const double *ab, size_t n, int kd, double *b)
{
  if (kd == 5)
    chol_solve(ab, n, 5, b);
  else if (kd == 2)
    chol_solve(ab, n, 2, b);
  else
    chol_solve(ab, n, kd, b);
}

void sm_band_inverse(double *sb, const double *lb, size_t m, int kd)
{
  if (kd == 5)
    band_inverse(sb, lb, m, 5);
  else if (kd == 2)
    band_inverse(sb, lb, m, 2);
  else
    band_inverse(sb, lb, m, kd);
}
