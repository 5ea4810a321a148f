/* spline.c — the cubic smoothing spline in Reinsch's form, with the
 * smoothing weight chosen by generalised cross-validation.
 *
 * Pipeline position: inside ad_smooth() (smooth.c), which calls it once per
 * run of samples of a marker coordinate or joint angle. The GCV search and
 * the order-generic entry points (cubic here, quintic in
 * spline_bspline.c) are here too.
 *
 * Method (Green & Silverman 1994, ch. 2; Reinsch 1967): with knot
 * intervals h_i, the tridiagonal Q (n×(n−2)) and R ((n−2)×(n−2)) of
 * REFERENCE §2, the second derivatives γ at the interior knots solve
 * (R + α QᵀQ) γ = Qᵀ y, a positive definite system of bandwidth 2 factored
 * by band Cholesky, and the fitted values are g = y − α Q γ. The hat matrix
 * is A = I − α Q (R + αQᵀQ)⁻¹ Qᵀ, so tr(I − A) = α tr((R + αQᵀQ)⁻¹ QᵀQ),
 * which needs only the band of the inverse; Hutchinson & de Hoog (1985)
 * obtain that band from the Cholesky factor in O(n) with the recursion of
 * band_inverse() below. GCV (Craven & Wahba 1979) minimises
 * V(α) = n RSS(α) / tr(I − A)².
 */
#include "armdyn/linalg.h"
#include "armdyn/smooth.h"
#include "smoother.h"

#include <math.h>

/* −3 dB of H(f) = 1/(1 + αT(2πf)^(2m)): αT(2πfc)^(2m) = √2 − 1 (smooth.h). */
double ad_spline_alpha_from_cutoff(int m, double fc_hz, double dt_s)
{
  return (SM_SQRT2 - 1.0) / (dt_s * pow(2.0 * SM_PI * fc_hz, 2.0 * m));
}

double ad_spline_cutoff_from_alpha(int m, double alpha, double dt_s)
{
  return pow((SM_SQRT2 - 1.0) / (alpha * dt_s), 1.0 / (2.0 * m)) / (2.0 * SM_PI);
}

/* Band of S = B⁻¹ from the band Cholesky factor L of B (B = L Lᵀ),
 * Hutchinson & de Hoog (1985). From Lᵀ S = L⁻¹, upper triangular part:
 *   S_ij = (δ_ij / L_ii − Σ_{k=i+1}^{i+kd} L_ki S_kj) / L_ii,  j = i..i+kd,
 * for i from the last row up; the S_kj needed (k, j > i, |k − j| ≤ kd) are
 * already known. O(m kd²). */
void sm_band_inverse(double *sb, const double *lb, size_t m, int kd)
{
  size_t w = (size_t)kd + 1;
  for (size_t ii = m; ii-- > 0;) {
    double lii = lb[w * ii];
    size_t last = ii + (size_t)kd < m ? ii + (size_t)kd : m - 1;
    /* Off-diagonal entries first (j = last … ii+1), then the diagonal. */
    for (size_t j = last; j > ii; j--) {
      double sum = 0.0;
      for (size_t k = ii + 1; k <= last; k++) {
        size_t a = k < j ? k : j, b = k < j ? j : k;
        sum += lb[w * ii + (k - ii)] * sb[w * a + (b - a)];
      }
      sb[w * ii + (j - ii)] = -sum / lii;
    }
    double sum = 0.0;
    for (size_t k = ii + 1; k <= last; k++)
      sum += lb[w * ii + (k - ii)] * sb[w * ii + (k - ii)];
    sb[w * ii] = (1.0 / lii - sum) / lii;
    for (size_t k = last + 1; k <= ii + (size_t)kd; k++)
      sb[w * ii + (k - ii)] = 0.0;
  }
}

AdStatus ad_spline_fit(AdSmoother *w, size_t n, const double *t, const double *y, double alpha,
                       double *g, double *gam, double *trace)
{
  AD_ASSERT(w && t && y && g && gam && n >= 3 && n <= w->n_max && alpha >= 0.0);
  size_t m = n - 2; /* interior knots; interior j is knot j + 1 */
  double *h = w->h, *ab = w->ab, *qq = w->qq, *r = w->rhs;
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
    ab[3 * j] = (h[i - 1] + h[i]) / 3.0 + alpha * qq[3 * j];
    ab[3 * j + 1] = (j + 1 < m ? h[i] / 6.0 : 0.0) + alpha * qq[3 * j + 1];
    ab[3 * j + 2] = alpha * qq[3 * j + 2];
    r[j] = (y[i + 1] - y[i]) * ip - (y[i] - y[i - 1]) * im;
  }
  AdStatus st = ad_la_band_chol_factor(ab, (int)m, 2);
  if (st != AD_OK)
    return st;
  st = ad_la_band_chol_solve(ab, (int)m, 2, r);
  if (st != AD_OK)
    return st;
  gam[0] = 0.0;
  gam[n - 1] = 0.0;
  for (size_t j = 0; j < m; j++)
    gam[j + 1] = r[j];
  /* g = y − α Q γ; (Qγ)_i sums the interior columns touching row i. */
  for (size_t i = 0; i < n; i++) {
    double qg = 0.0;
    if (i >= 1 && i - 1 >= 1)
      qg += gam[i - 1] / h[i - 1];
    if (i >= 1 && i + 1 < n)
      qg += (-1.0 / h[i - 1] - 1.0 / h[i]) * gam[i];
    if (i + 2 < n)
      qg += gam[i + 1] / h[i];
    g[i] = y[i] - alpha * qg;
  }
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

AdStatus sm_fit(AdSmoother *w, int m, size_t n, const double *t, const double *y, double alpha,
                double *trace)
{
  if (m == 2)
    return ad_spline_fit(w, n, t, y, alpha, w->g, w->gam, trace);
  sm_bspline_assemble(w, m, n, t, y);
  return sm_bspline_solve(w, alpha, w->g, trace);
}

void sm_eval(const AdSmoother *w, int m, size_t n, const double *t, double x, double *v,
             double *d, double *dd)
{
  if (m == 2)
    ad_spline_eval(n, t, w->g, w->gam, x, v, d, dd);
  else
    ad_spline_eval_bspline(w, x, v, d, dd);
}

/* GCV score at log α = u; the fit lands in w. For the B-spline form the
 * problem is assembled once by sm_fit_gcv and only re-solved here. */
static AdStatus gcv_score(AdSmoother *w, int m, size_t n, const double *t, const double *y,
                          double u, double *score)
{
  double tr = 0.0;
  AdStatus st = m == 2 ? ad_spline_fit(w, n, t, y, exp(u), w->g, w->gam, &tr)
                       : sm_bspline_solve(w, exp(u), w->g, &tr);
  if (st == AD_ERR_SINGULAR) {
    /* At extreme α the band matrix is too ill-conditioned to factor: that
     * α is simply not a candidate. */
    *score = HUGE_VAL;
    return AD_OK;
  }
  if (st != AD_OK)
    return st;
  double rss = 0.0;
  for (size_t i = 0; i < n; i++)
    rss += (y[i] - w->g[i]) * (y[i] - w->g[i]);
  *score = tr > 0.0 ? (double)n * rss / (tr * tr) : HUGE_VAL;
  return AD_OK;
}

AdStatus sm_fit_gcv(AdSmoother *w, int m, size_t n, const double *t, const double *y,
                    double fc_min_hz, double fc_max_hz, double *alpha, double *trace)
{
  AD_ASSERT(n >= 3 && fc_min_hz > 0.0 && fc_max_hz > fc_min_hz);
  if (m != 2)
    sm_bspline_assemble(w, m, n, t, y);
  double dt = (t[n - 1] - t[0]) / (double)(n - 1);
  double u_lo = log(ad_spline_alpha_from_cutoff(m, fc_max_hz, dt));
  double u_hi = log(ad_spline_alpha_from_cutoff(m, fc_min_hz, dt));
  /* A coarse scan guards against local minima; golden section refines. */
  enum { GRID = 24 };
  double best_u = u_lo, best_v = HUGE_VAL;
  int best_k = 0;
  for (int k = 0; k < GRID; k++) {
    double u = u_lo + (u_hi - u_lo) * k / (GRID - 1);
    double v;
    AdStatus st = gcv_score(w, m, n, t, y, u, &v);
    if (st != AD_OK)
      return st;
    if (v < best_v) {
      best_v = v;
      best_u = u;
      best_k = k;
    }
  }
  double step = (u_hi - u_lo) / (GRID - 1);
  double a = best_k > 0 ? best_u - step : best_u;
  double b = best_k < GRID - 1 ? best_u + step : best_u;
  const double ratio = 0.6180339887498949;
  double c = b - ratio * (b - a), d = a + ratio * (b - a), vc, vd;
  AdStatus st = gcv_score(w, m, n, t, y, c, &vc);
  if (st == AD_OK)
    st = gcv_score(w, m, n, t, y, d, &vd);
  for (int it = 0; st == AD_OK && it < 30 && b - a > 1e-3; it++) {
    if (vc < vd) {
      b = d;
      d = c;
      vd = vc;
      c = b - ratio * (b - a);
      st = gcv_score(w, m, n, t, y, c, &vc);
    } else {
      a = c;
      c = d;
      vc = vd;
      d = a + ratio * (b - a);
      st = gcv_score(w, m, n, t, y, d, &vd);
    }
  }
  if (st != AD_OK)
    return st;
  double u = 0.5 * (a + b), vu;
  st = gcv_score(w, m, n, t, y, u, &vu);
  if (st == AD_OK && best_v < vu) { /* the bracket's midpoint lost to the grid */
    u = best_u;
    st = gcv_score(w, m, n, t, y, u, &vu);
  }
  if (st != AD_OK)
    return st;
  if (!(vu < HUGE_VAL))
    return AD_ERR_SINGULAR;
  *alpha = exp(u);
  if (trace) /* the last score was computed at u: its fit is in w */
    return m == 2 ? ad_spline_fit(w, n, t, y, *alpha, w->g, w->gam, trace)
                  : sm_bspline_solve(w, *alpha, w->g, trace);
  return AD_OK;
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
