/* spline.c — the cubic smoothing spline in Reinsch's form, and the
 * order-generic prepare / factor / solve / evaluate steps that smooth.c
 * uses for both spline orders (the quintic's are in spline_bspline.c).
 *
 * Pipeline position: inside ad_smooth() (smooth.c), once per run of
 * samples of the marker coordinates or joint angles.
 *
 * Method (Green & Silverman 1994, ch. 2; Reinsch 1967): with knot
 * intervals h_i, the tridiagonal Q (n×(n−2)) and R ((n−2)×(n−2)) of
 * REFERENCE §2, the second derivatives γ at the interior knots solve
 * (R + α QᵀQ) γ = Qᵀ y, a positive definite system of bandwidth 2 factored
 * by band Cholesky, and the fitted values are g = y − α Q γ. The hat matrix
 * is A = I − α Q (R + αQᵀQ)⁻¹ Qᵀ, so tr(I − A) = α tr((R + αQᵀQ)⁻¹ QᵀQ),
 * which needs only the band of the inverse; Hutchinson & de Hoog (1985)
 * obtain that band from the Cholesky factor in O(n) with the recursion of
 * sm_band_inverse() below. The factor and the trace depend on the knots
 * and α only, not on y: signals sampled alike share them.
 */
#include "armdyn/linalg.h"
#include "armdyn/smooth.h"
#include "smoother.h"

#include <math.h>
#include <string.h>

/* −3 dB of H(f) = 1/(1 + αT(2πf)^(2m)): αT(2πfc)^(2m) = √2 − 1 (smooth.h). */
double ad_spline_alpha_from_cutoff(int m, double fc_hz, double dt_s)
{
  return (SM_SQRT2 - 1.0) / (dt_s * pow(2.0 * SM_PI * fc_hz, 2.0 * m));
}

double ad_spline_cutoff_from_alpha(int m, double alpha, double dt_s)
{
  return pow((SM_SQRT2 - 1.0) / (alpha * dt_s), 1.0 / (2.0 * m)) / (2.0 * SM_PI);
}

/* ---- Reinsch form ------------------------------------------------------ */

static void reinsch_prepare(AdSmoother *w, size_t n)
{
  size_t m = n - 2; /* interior knots; interior j is knot j + 1 */
  const double *t = w->t;
  double *h = w->h, *qq = w->qq;
  for (size_t i = 0; i + 1 < n; i++) {
    h[i] = t[i + 1] - t[i];
    AD_ASSERT(h[i] > 0.0);
  }
  for (size_t j = 0; j < m; j++) {
    size_t i = j + 1;
    double im = 1.0 / h[i - 1], ip = 1.0 / h[i];
    double qd = -im - ip; /* Q_ii */
    qq[3 * j] = im * im + qd * qd + ip * ip;
    qq[3 * j + 1] = j + 1 < m ? qd * ip + ip * (-ip - 1.0 / h[i + 1]) : 0.0;
    qq[3 * j + 2] = j + 2 < m ? ip / h[i + 1] : 0.0;
  }
}

static AdStatus reinsch_factor(AdSmoother *w, double alpha, double *trace)
{
  size_t m = w->cur_n - 2;
  const double *h = w->h, *qq = w->qq;
  double *ab = w->ab;
  for (size_t j = 0; j < m; j++) {
    size_t i = j + 1;
    ab[3 * j] = (h[i - 1] + h[i]) / 3.0 + alpha * qq[3 * j];
    ab[3 * j + 1] = (j + 1 < m ? h[i] / 6.0 : 0.0) + alpha * qq[3 * j + 1];
    ab[3 * j + 2] = alpha * qq[3 * j + 2];
  }
  AdStatus st = sm_band_chol_factor(ab, m, 2);
  if (st != AD_OK)
    return st;
  if (trace) {
    sm_band_inverse(w->sb, ab, m, 2);
    double tr = 0.0;
    for (size_t j = 0; j < m; j++)
      tr += w->sb[3 * j] * qq[3 * j] + 2.0 * w->sb[3 * j + 1] * qq[3 * j + 1] +
            2.0 * w->sb[3 * j + 2] * qq[3 * j + 2];
    *trace = alpha * tr;
  }
  return AD_OK;
}

static AdStatus reinsch_solve(AdSmoother *w, const double *y, double *g)
{
  size_t n = w->cur_n, m = n - 2;
  const double *h = w->h;
  double *r = w->rhs, *gam = w->gam, alpha = w->cur_alpha;
  for (size_t j = 0; j < m; j++) {
    size_t i = j + 1;
    r[j] = (y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1];
  }
  sm_band_chol_solve(w->ab, m, 2, r);
  gam[0] = 0.0;
  gam[n - 1] = 0.0;
  for (size_t j = 0; j < m; j++)
    gam[j + 1] = r[j];
  /* g = y − α Q γ; (Qγ)_i sums the interior columns touching row i. */
  for (size_t i = 0; i < n; i++) {
    double qg = 0.0;
    if (i >= 2)
      qg += gam[i - 1] / h[i - 1];
    if (i >= 1 && i + 1 < n)
      qg += (-1.0 / h[i - 1] - 1.0 / h[i]) * gam[i];
    if (i + 2 < n)
      qg += gam[i + 1] / h[i];
    w->g[i] = y[i] - alpha * qg;
  }
  if (g != w->g)
    memcpy(g, w->g, sizeof(double) * n);
  return AD_OK;
}

/* ---- order-generic steps ----------------------------------------------- */

void sm_prepare(AdSmoother *w, int m, size_t n, const double *t)
{
  AD_ASSERT(w && (m == 2 || m == 3) && n >= 3 && n <= w->n_max);
  if (t != w->t)
    memcpy(w->t, t, sizeof(double) * n);
  w->cur_form = m == 2 ? 0 : 1;
  w->cur_n = n;
  w->cur_alpha = -1.0;
  if (m == 2)
    reinsch_prepare(w, n);
  else
    sm_bspline_prepare(w, m, n, w->t);
}

AdStatus sm_factor(AdSmoother *w, double alpha, double *trace)
{
  AD_ASSERT(alpha >= 0.0);
  w->cur_alpha = alpha;
  return w->cur_form == 0 ? reinsch_factor(w, alpha, trace) : sm_bspline_factor(w, alpha, trace);
}

AdStatus sm_solve(AdSmoother *w, const double *y, double *g)
{
  AD_ASSERT(w->cur_alpha >= 0.0);
  return w->cur_form == 0 ? reinsch_solve(w, y, g) : sm_bspline_solve(w, y, g);
}

void sm_eval(const AdSmoother *w, double x, double *v, double *d, double *dd)
{
  if (w->cur_form == 0)
    ad_spline_eval(w->cur_n, w->t, w->g, w->gam, x, v, d, dd);
  else
    ad_spline_eval_bspline(w, x, v, d, dd);
}

/* The cubic on [t_i, t_i + h] in powers of x − t_i (a = g_i, c = γ_i/2). */
static void piece(const double *t, const double *g, const double *gam, size_t i, double *b,
                  double *c, double *d)
{
  double h = t[i + 1] - t[i];
  *b = (g[i + 1] - g[i]) / h - h * (2.0 * gam[i] + gam[i + 1]) / 6.0;
  *c = 0.5 * gam[i];
  *d = (gam[i + 1] - gam[i]) / (6.0 * h);
}

void sm_eval_knot(const AdSmoother *w, size_t i, double *v, double *d, double *dd)
{
  if (w->cur_form != 0) {
    sm_bspline_eval_knot(w, i, v, d, dd);
    return;
  }
  size_t n = w->cur_n;
  double b, c, e;
  *v = w->g[i];
  if (i + 1 < n) {
    piece(w->t, w->g, w->gam, i, &b, &c, &e);
    *d = b;
  } else {
    piece(w->t, w->g, w->gam, n - 2, &b, &c, &e);
    double h = w->t[n - 1] - w->t[n - 2];
    *d = b + 2.0 * c * h + 3.0 * e * h * h;
  }
  *dd = w->gam[i];
}

/* ---- public one-shot entry points --------------------------------------- */

AdStatus ad_spline_fit(AdSmoother *w, size_t n, const double *t, const double *y, double alpha,
                       double *g, double *gam, double *trace)
{
  AD_ASSERT(w && t && y && g && gam && n >= 3 && n <= w->n_max && alpha >= 0.0);
  sm_prepare(w, 2, n, t);
  AdStatus st = sm_factor(w, alpha, trace);
  if (st == AD_OK)
    st = sm_solve(w, y, g);
  if (st == AD_OK && gam != w->gam)
    memcpy(gam, w->gam, sizeof(double) * n);
  return st;
}

AdStatus ad_spline_fit_bspline(AdSmoother *w, int m, size_t n, const double *t, const double *y,
                               double alpha, double *g, double *trace)
{
  AD_ASSERT(w && t && y && g && alpha >= 0.0 && (m == 2 || m == 3));
  /* sm_prepare would pick Reinsch for m = 2: call the B-spline steps. */
  w->cur_alpha = -1.0;
  AD_ASSERT(n >= (size_t)m + 1 && n <= w->n_max);
  if (t != w->t)
    memcpy(w->t, t, sizeof(double) * n);
  w->cur_form = 1;
  w->cur_n = n;
  sm_bspline_prepare(w, m, n, w->t);
  w->cur_alpha = alpha;
  AdStatus st = sm_bspline_factor(w, alpha, trace);
  if (st == AD_OK)
    st = sm_bspline_solve(w, y, g);
  return st;
}

void ad_spline_eval(size_t n, const double *t, const double *g, const double *gam, double x,
                    double *v, double *dv, double *ddv)
{
  AD_ASSERT(n >= 2);
  double b, c, d;
  if (x <= t[0]) {
    piece(t, g, gam, 0, &b, &c, &d);
    *v = g[0] + b * (x - t[0]);
    if (dv)
      *dv = b;
    if (ddv)
      *ddv = 0.0;
    return;
  }
  if (x >= t[n - 1]) {
    piece(t, g, gam, n - 2, &b, &c, &d);
    double h = t[n - 1] - t[n - 2];
    double slope = b + 2.0 * c * h + 3.0 * d * h * h;
    *v = g[n - 1] + slope * (x - t[n - 1]);
    if (dv)
      *dv = slope;
    if (ddv)
      *ddv = 0.0;
    return;
  }
  size_t lo = 0, hi = n - 1; /* t[lo] <= x < t[hi] */
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (t[mid] <= x)
      lo = mid;
    else
      hi = mid;
  }
  piece(t, g, gam, lo, &b, &c, &d);
  double u = x - t[lo];
  *v = g[lo] + u * (b + u * (c + u * d));
  if (dv)
    *dv = b + u * (2.0 * c + 3.0 * d * u);
  if (ddv)
    *ddv = 2.0 * c + 6.0 * d * u;
}
