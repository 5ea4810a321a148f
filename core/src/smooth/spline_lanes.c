/* spline_lanes.c — the final fits of the quintic smoothing spline (B-spline
 * form, spline_bspline.c) for up to SM_LANES signals at once, each at its
 * own smoothing weight α: the SM_LANES band systems BᵀB + α_l Ω are
 * factored side by side and each signal solved with its own factor.
 *
 * Pipeline position: inside ad_smooth_many (smooth.c), after the GCV
 * choice of gcv.c, for the marker coordinates (27 signals), the joint
 * angles or pronation.
 *
 * Why: after GCV every signal has its own α, so each needs its own
 * factorisation; one at a time that was half the time of the marker
 * smoothing (issue 9: the whole analysis must take ≤ 2 ms). Entry (j, o)
 * of the band, lane l, is at (j·SM_BW + o)·SM_LANES + l, so every inner
 * loop runs over the lanes with a fixed trip count the compiler
 * vectorises. Each lane performs exactly the arithmetic of the one-signal
 * routines (sm_bspline_factor, sm_bspline_solve), so the results are the
 * same to the bit, one signal or many.
 */
#include "smoother.h"

#include <math.h>
#include <string.h>

enum { K = 5, W = SM_BW, NL = SM_LANES };

/* Row j of the factorisation, `last` = min(K, nb − 1 − j) entries below
 * the diagonal; 0 when a lane's pivot is not positive. */
static inline int chol_row(double *fac, size_t j, size_t last)
{
  double *col = fac + j * W * NL;
  double inv[NL];
  for (int l = 0; l < NL; l++)
    if (!(col[l] > 0.0) || !isfinite(col[l]))
      return 0;
  for (int l = 0; l < NL; l++) {
    double s = sqrt(col[l]);
    inv[l] = 1.0 / s;
    col[l] = s;
  }
  /* The scaled column in a local copy: the updates below store into the
   * band the column lies in, and without the copy every store would make
   * the compiler load the column again. */
  double cl[K + 1][NL];
  SM_UNROLL
  for (size_t o = 1; o <= last; o++)
    for (int l = 0; l < NL; l++)
      col[o * NL + (size_t)l] = cl[o][l] = col[o * NL + (size_t)l] * inv[l];
  SM_UNROLL
  for (size_t o1 = 1; o1 <= last; o1++) {
    double *ci = fac + (j + o1) * W * NL;
    SM_UNROLL
    for (size_t o2 = o1; o2 <= last; o2++)
      for (int l = 0; l < NL; l++)
        ci[(o2 - o1) * NL + (size_t)l] -= cl[o2][l] * cl[o1][l];
  }
  return 1;
}

/* Row j of L z = Bᵀy, `first` = min(K, j) earlier rows (bty may be c:
 * row j is read before it is written). */
SM_ALWAYS_INLINE
static inline void fwd_row(const double *restrict fac, const double *bty, double *c, size_t j,
                           size_t first)
{
  double acc[NL];
  for (int l = 0; l < NL; l++)
    acc[l] = bty[j * NL + (size_t)l];
  SM_UNROLL
  for (size_t o = first; o >= 1; o--) {
    const double *lo = fac + ((j - o) * W + o) * NL, *co = c + (j - o) * NL;
    for (int l = 0; l < NL; l++)
      acc[l] -= lo[l] * co[l];
  }
  const double *piv = fac + j * W * NL;
  for (int l = 0; l < NL; l++)
    c[j * NL + (size_t)l] = acc[l] / piv[l];
}

/* Row j of Lᵀ c = z, `last` = min(K, nb − 1 − j) entries below. */
SM_ALWAYS_INLINE
static inline void back_row(const double *restrict fac, double *restrict c, size_t j,
                            size_t last)
{
  const double *col = fac + j * W * NL;
  double *cj = c + j * NL, s[NL];
  for (int l = 0; l < NL; l++)
    s[l] = cj[l];
  SM_UNROLL
  for (size_t o = 1; o <= last; o++)
    for (int l = 0; l < NL; l++)
      s[l] -= col[o * NL + (size_t)l] * cj[o * NL + (size_t)l];
  for (int l = 0; l < NL; l++)
    cj[l] = s[l] / col[l];
}

AdStatus sm_bspline_fit_lanes(AdSmoother *w, const double alpha[SM_LANES], const double *bty)
{
  AD_ASSERT(w->cur_form == 1 && w->bs_m == 3);
  size_t nb = w->bs_nb;
  double *fac = w->bs_fac4, *c = w->bs_coef4;
  double au[NL];
  for (int l = 0; l < NL; l++)
    au[l] = alpha[l] * pow(w->bs_T, 1.0 - 2.0 * 3);
  for (size_t j = 0; j < nb; j++)
    for (size_t o = 0; o < W; o++) {
      double *f = fac + (j * W + o) * NL;
      if (j + o < nb) {
        double b = w->bs_btb[j * SM_BW + o], om = w->bs_om[j * SM_BW + o];
        for (int l = 0; l < NL; l++)
          f[l] = b + au[l] * om;
      } else {
        for (int l = 0; l < NL; l++)
          f[l] = 0.0;
      }
    }
  size_t j = 0;
  for (; j + K < nb; j++)
    if (!chol_row(fac, j, K))
      return AD_ERR_SINGULAR;
  for (; j < nb; j++)
    if (!chol_row(fac, j, nb - 1 - j))
      return AD_ERR_SINGULAR;
  /* L z = Bᵀy and Lᵀ c = z with each lane's factor; the forward sweep by
   * rows, the earlier rows' terms subtracted in ascending order (the
   * arithmetic of the column sweep of sm_band_chol_solve), reading Bᵀy in
   * place (bty may be c). */
  j = 0;
  for (; j < K && j < nb; j++)
    fwd_row(fac, bty, c, j, j);
  for (; j < nb; j++) /* interior rows: the full band, unrolled */
    fwd_row(fac, bty, c, j, K);
  for (j = nb; j-- > 0 && j + K >= nb;)
    back_row(fac, c, j, nb - 1 - j);
  for (j++; j-- > 0;)
    back_row(fac, c, j, K);
  return AD_OK;
}

void sm_bspline_take_lane(AdSmoother *w, int lane)
{
  for (size_t j = 0; j < w->bs_nb; j++)
    w->bs_coef[j] = w->bs_coef4[j * NL + (size_t)lane];
}
