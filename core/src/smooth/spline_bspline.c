/* spline_bspline.c — the natural smoothing spline of any order 2M (used for
 * the quintic, M = 3) in a B-spline basis with knots at the data.
 *
 * Pipeline position: inside ad_smooth() (smooth.c) when the quintic spline
 * is asked for; the cubic uses Reinsch's form (spline.c), and the tests
 * check that this general form reproduces it for M = 2.
 *
 * Method: minimise Σ (y_i − s(u_i))² + α_u ∫ (s⁽ᴹ⁾)² over splines of
 * degree k = 2M − 1 with simple knots at the data and k + 1 fold end knots.
 * That space contains the natural spline, the minimiser over all smooth
 * functions (Schoenberg; Woltring 1986), so its minimiser is that spline.
 * With B the n × (n + k − 1) collocation matrix and Ω the Gram matrix of
 * the M-th derivatives (Gauss–Legendre, exact), the coefficients solve
 * (BᵀB + α_u Ω) c = Bᵀ y, a band system of half-width k (band Cholesky).
 * The hat matrix is A = B (BᵀB + α_u Ω)⁻¹ Bᵀ; each row of B has k + 1
 * consecutive non-zeros, so tr A needs only the band of the inverse, which
 * sm_band_inverse gives in O(n k²) (Hutchinson & de Hoog 1985).
 * Time is scaled to u = (t − t0)/T (T the mean interval) so the matrices
 * stay well scaled: α_u = α T^(1 − 2M).
 */
#include "armdyn/linalg.h"
#include "armdyn/smooth.h"
#include "smoother.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  double v[SM_MAX_DEGREE + 1][SM_MAX_DEGREE + 1]; /* v[p][r] = B_{μ−p+r, p}(x) */
} Triangle;

/* All non-zero B-splines of degrees 0..k at x in knot span μ (Cox–de Boor). */
static void triangle(Triangle *tr, const double *tau, size_t mu, int k, double x)
{
  tr->v[0][0] = 1.0;
  for (int p = 1; p <= k; p++)
    for (int r = 0; r <= p; r++) {
      size_t j = mu - (size_t)p + (size_t)r;
      double v = 0.0;
      if (r >= 1) {
        double den = tau[j + (size_t)p] - tau[j];
        if (den > 0.0)
          v += (x - tau[j]) / den * tr->v[p - 1][r - 1];
      }
      if (r <= p - 1) {
        double den = tau[j + (size_t)p + 1] - tau[j + 1];
        if (den > 0.0)
          v += (tau[j + (size_t)p + 1] - x) / den * tr->v[p - 1][r];
      }
      tr->v[p][r] = v;
    }
}

/* d-th derivative of B_{j,p} at the triangle's x:
 * D B_{j,p} = p (B_{j,p−1} / (τ_{j+p} − τ_j) − B_{j+1,p−1} / (τ_{j+p+1} − τ_{j+1})). */
static double deriv(const Triangle *tr, const double *tau, size_t mu, size_t j, int p, int d)
{
  if (d == 0) {
    long r = (long)j - ((long)mu - p);
    return r >= 0 && r <= p ? tr->v[p][r] : 0.0;
  }
  double v = 0.0, den1 = tau[j + (size_t)p] - tau[j], den2 = tau[j + (size_t)p + 1] - tau[j + 1];
  if (den1 > 0.0)
    v += p / den1 * deriv(tr, tau, mu, j, p - 1, d - 1);
  if (den2 > 0.0)
    v -= p / den2 * deriv(tr, tau, mu, j + 1, p - 1, d - 1);
  return v;
}

/* Knot span of x: τ_μ ≤ x < τ_{μ+1}, the last span for the right end. */
static size_t span_of(const AdSmoother *w, double x)
{
  int k = 2 * w->bs_m - 1;
  size_t lo = (size_t)k, hi = (size_t)k + w->cur_n - 1; /* spans lo .. hi−1 */
  if (x >= w->bs_tau[hi - 1])
    return hi - 1;
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (w->bs_tau[mid] <= x)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

void sm_bspline_prepare(AdSmoother *w, int m, size_t n, const double *t)
{
  AD_ASSERT(w && (m == 2 || m == 3) && n >= (size_t)m + 1 && n <= w->n_max);
  if (w->bs_key_m == m && w->bs_key_n == n && memcmp(w->bs_key_t, t, sizeof(double) * n) == 0)
    return; /* prepared already (smoother.h) */
  w->bs_key_m = 0;
  w->bs_tr_n = 0;
  w->bs_fc_n = 0;
  int k = 2 * m - 1;
  size_t nb = n + (size_t)k - 1;
  w->bs_m = m;
  w->bs_nb = nb;
  w->bs_t0 = t[0];
  w->bs_T = (t[n - 1] - t[0]) / (double)(n - 1);
  double *tau = w->bs_tau;
  for (int i = 0; i <= k; i++) {
    tau[i] = 0.0;
    tau[(size_t)k + n - 1 + (size_t)i] = (t[n - 1] - t[0]) / w->bs_T;
  }
  for (size_t i = 1; i + 1 < n; i++)
    tau[(size_t)k + i] = (t[i] - t[0]) / w->bs_T;
  for (size_t j = 0; j < nb * SM_BW; j++)
    w->bs_btb[j] = w->bs_om[j] = 0.0;
  /* Equally spaced samples (no gap: the usual case) make every span whose
   * 2k + 2 surrounding knots are simple, i.e. span μ in [2k, n − 2], the
   * same up to a shift: its basis values and Gram contributions are
   * computed once (the recursions below are most of this function's
   * time). */
  int uniform = 1;
  for (size_t i = 1; i < n && uniform; i++)
    uniform = fabs(tau[(size_t)k + i] - (double)i) < 1e-9;
  size_t lo = 2 * (size_t)k, hi = n >= 2 ? n - 2 : 0; /* uniform spans lo..hi */
  if (!uniform || hi < lo)
    lo = 1, hi = 0;
  /* Collocation: BᵀB, and the basis (with 2 derivatives) at the data. */
  Triangle tr;
  const double *tv = NULL, *t1 = NULL, *t2 = NULL; /* template of the uniform spans */
  for (size_t i = 0; i < n; i++) {
    double x = i + 1 < n ? tau[(size_t)k + i] : tau[(size_t)k + n - 1];
    size_t mu = i + 1 < n ? (size_t)k + i : (size_t)k + n - 2;
    w->bs_span[i] = mu;
    double *bv = w->bs_val + i * SM_BW, *b1 = w->bs_d1 + i * SM_BW, *b2 = w->bs_d2 + i * SM_BW;
    size_t j0 = mu - (size_t)k;
    if (tv && mu >= lo && mu <= hi) {
      for (int r = 0; r <= k; r++) {
        bv[r] = tv[r];
        b1[r] = t1[r];
        b2[r] = t2[r];
      }
    } else {
      triangle(&tr, tau, mu, k, x);
      for (int r = 0; r <= k; r++) {
        bv[r] = tr.v[k][r];
        b1[r] = deriv(&tr, tau, mu, j0 + (size_t)r, k, 1);
        b2[r] = deriv(&tr, tau, mu, j0 + (size_t)r, k, 2);
      }
      if (mu >= lo && mu <= hi) {
        tv = bv;
        t1 = b1;
        t2 = b2;
      }
    }
    for (int r = 0; r <= k; r++)
      for (int s = 0; s <= r; s++)
        w->bs_btb[(j0 + (size_t)s) * SM_BW + (size_t)(r - s)] += bv[r] * bv[s];
  }
  /* Roughness Ω_jl = ∫ D^M B_j D^M B_l: the integrand is a polynomial of
   * degree 2(k − M) ≤ 4 per span, which 3-point Gauss–Legendre integrates
   * exactly. */
  static const double gx[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
  static const double gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double loc[SM_BW][SM_BW];
  int have_loc = 0;
  for (size_t mu = (size_t)k; mu + 1 < (size_t)k + n; mu++) {
    double a = tau[mu], h = tau[mu + 1] - a;
    if (!(h > 0.0))
      continue;
    size_t j0 = mu - (size_t)k;
    int reuse = have_loc && mu >= lo && mu <= hi;
    if (!reuse) {
      for (int r = 0; r <= k; r++)
        for (int s = 0; s <= r; s++)
          loc[r][s] = 0.0;
      for (int q = 0; q < 3; q++) {
        double x = a + 0.5 * h * (1.0 + gx[q]), wq = 0.5 * h * gw[q];
        triangle(&tr, tau, mu, k, x);
        double dm[SM_MAX_DEGREE + 1];
        for (int r = 0; r <= k; r++)
          dm[r] = deriv(&tr, tau, mu, j0 + (size_t)r, k, m);
        for (int r = 0; r <= k; r++)
          for (int s = 0; s <= r; s++)
            loc[r][s] += wq * dm[r] * dm[s];
      }
      have_loc = mu >= lo && mu <= hi;
    }
    for (int r = 0; r <= k; r++)
      for (int s = 0; s <= r; s++)
        w->bs_om[(j0 + (size_t)s) * SM_BW + (size_t)(r - s)] += loc[r][s];
  }
  memcpy(w->bs_key_t, t, sizeof(double) * n);
  w->bs_key_m = m;
  w->bs_key_n = n;
}

/* The factor in w->bs_fac (len doubles) kept for weight au when there is
 * room (smoother.h). */
static void keep_factor(AdSmoother *w, double au, size_t len)
{
  size_t cap = SM_BW * (w->n_max + 2 * SM_MAX_DEGREE);
  if (w->bs_fc_n >= SM_FAC_CACHE ||
      (size_t)(w->bs_fc_n + 1) * cap * sizeof(double) > SM_FAC_CACHE_BYTES)
    return;
  double **slot = &w->bs_fc[w->bs_fc_n];
  if (!*slot)
    *slot = malloc(sizeof(double) * cap);
  if (!*slot)
    return;
  memcpy(*slot, w->bs_fac, sizeof(double) * len);
  w->bs_fc_alpha[w->bs_fc_n++] = au;
}

/* tr(S BᵀB) from the bands of S (k + 1 wide) and BᵀB (k constant where
 * inlined: the interior rows' loop unrolls). */
SM_ALWAYS_INLINE
static inline double trace_sum(const double *restrict inv, const double *restrict btb, size_t nb,
                               const size_t k)
{
  double tr = 0.0;
  for (size_t j = 0; j < nb; j++) {
    const double *s = inv + j * (k + 1), *g = btb + j * SM_BW;
    double row = s[0] * g[0];
    if (j + k < nb) {
      SM_UNROLL
      for (size_t o = 1; o <= k; o++)
        row += 2.0 * s[o] * g[o];
    } else {
      for (size_t o = 1; o <= nb - 1 - j; o++)
        row += 2.0 * s[o] * g[o];
    }
    tr += row;
  }
  return tr;
}

/* BᵀB + au Ω into the bw-wide band fac (bw constant where inlined). */
SM_ALWAYS_INLINE
static inline void repack(double *restrict fac, const double *restrict btb,
                          const double *restrict om, double au, size_t nb, const size_t bw)
{
  for (size_t j = 0; j < nb; j++)
    SM_UNROLL
    for (size_t o = 0; o < bw; o++)
      fac[j * bw + o] = j + o < nb ? btb[j * SM_BW + o] + au * om[j * SM_BW + o] : 0.0;
}

AdStatus sm_bspline_factor(AdSmoother *w, double alpha, double *trace)
{
  int m = w->bs_m, k = 2 * m - 1;
  size_t nb = w->bs_nb, n = w->cur_n, bw = (size_t)k + 1;
  double au = alpha * pow(w->bs_T, 1.0 - 2.0 * m);
  double *fac = w->bs_fac;
  /* A factor of this problem at this α computed before (a grid point: the
   * same arithmetic on the same numbers, so the same bits) is copied. */
  int keep = trace && w->bs_key_m == m, hit = 0;
  for (int i = 0; keep && !hit && i < w->bs_fc_n; i++)
    if (w->bs_fc_alpha[i] == au) {
      memcpy(fac, w->bs_fc[i], sizeof(double) * nb * bw);
      hit = 1;
    }
  if (!hit) {
    /* Repack from the SM_BW-wide arrays into the k+1-wide band LAPACK gets. */
    if (k == 5)
      repack(fac, w->bs_btb, w->bs_om, au, nb, 6);
    else
      repack(fac, w->bs_btb, w->bs_om, au, nb, bw);
    AdStatus st = sm_band_chol_factor(fac, nb, k);
    if (st != AD_OK || !trace)
      return st;
    if (keep)
      keep_factor(w, au, nb * bw);
  }
  int cached = w->bs_key_m == m ? w->bs_tr_n : 0;
  for (int i = 0; i < cached; i++)
    if (w->bs_tr_alpha[i] == au) {
      *trace = w->bs_tr_val[i];
      return AD_OK;
    }
  double *inv = w->bs_inv;
  sm_band_inverse(inv, fac, nb, k);
  /* tr A = tr(S BᵀB), S = (BᵀB + αΩ)⁻¹: both bands, so only S's band is
   * needed (Hutchinson & de Hoog). */
  double tr =
      k == 5 ? trace_sum(inv, w->bs_btb, nb, 5) : trace_sum(inv, w->bs_btb, nb, (size_t)k);
  *trace = (double)n - tr;
  if (w->bs_key_m == m && w->bs_tr_n < SM_TRACE_CACHE) {
    w->bs_tr_alpha[w->bs_tr_n] = au;
    w->bs_tr_val[w->bs_tr_n++] = *trace;
  }
  return AD_OK;
}

/* sm_bspline_solve for degree k (constant where inlined: the quintic's
 * loops over the basis functions unroll). */
SM_ALWAYS_INLINE
static inline void solve_k(AdSmoother *w, const double *y, double *g, const int k)
{
  size_t nb = w->bs_nb, n = w->cur_n;
  double *c = w->bs_coef;
  const double *val = w->bs_val;
  const size_t *span = w->bs_span;
  for (size_t j = 0; j < nb; j++)
    c[j] = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double *bv = val + i * SM_BW;
    size_t j0 = span[i] - (size_t)k;
    double yv = y[i];
    SM_UNROLL
    for (int r = 0; r <= k; r++)
      c[j0 + (size_t)r] += bv[r] * yv;
  }
  sm_band_chol_solve(w->bs_fac, nb, k, c);
  for (size_t i = 0; i < n; i++) {
    const double *bv = val + i * SM_BW;
    size_t j0 = span[i] - (size_t)k;
    double v = 0.0;
    SM_UNROLL
    for (int r = 0; r <= k; r++)
      v += bv[r] * c[j0 + (size_t)r];
    g[i] = v;
  }
}

AdStatus sm_bspline_solve(AdSmoother *w, const double *y, double *g)
{
  if (w->bs_m == 3)
    solve_k(w, y, g, 5);
  else
    solve_k(w, y, g, 2 * w->bs_m - 1);
  return AD_OK;
}

SM_ALWAYS_INLINE
static inline void eval_knot_k(const AdSmoother *w, size_t i, double *v, double *d, double *dd,
                               const int k)
{
  size_t j0 = w->bs_span[i] - (size_t)k;
  const double *bv = w->bs_val + i * SM_BW, *b1 = w->bs_d1 + i * SM_BW,
               *b2 = w->bs_d2 + i * SM_BW, *c = w->bs_coef + j0;
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
  SM_UNROLL
  for (int r = 0; r <= k; r++) {
    s0 += c[r] * bv[r];
    s1 += c[r] * b1[r];
    s2 += c[r] * b2[r];
  }
  *v = s0;
  *d = s1 / w->bs_T;
  *dd = s2 / (w->bs_T * w->bs_T);
}

void sm_bspline_eval_knot(const AdSmoother *w, size_t i, double *v, double *d, double *dd)
{
  if (w->bs_m == 3)
    eval_knot_k(w, i, v, d, dd, 5);
  else
    eval_knot_k(w, i, v, d, dd, 2 * w->bs_m - 1);
}

void ad_spline_eval_bspline(const AdSmoother *w, double x, double *v, double *d, double *dd)
{
  int k = 2 * w->bs_m - 1;
  double u = (x - w->bs_t0) / w->bs_T;
  size_t mu = span_of(w, u), j0 = mu - (size_t)k;
  Triangle tr;
  triangle(&tr, w->bs_tau, mu, k, u);
  double s0 = 0.0, s1 = 0.0, s2 = 0.0;
  for (int r = 0; r <= k; r++) {
    double c = w->bs_coef[j0 + (size_t)r];
    s0 += c * tr.v[k][r];
    if (d)
      s1 += c * deriv(&tr, w->bs_tau, mu, j0 + (size_t)r, k, 1);
    if (dd)
      s2 += c * deriv(&tr, w->bs_tau, mu, j0 + (size_t)r, k, 2);
  }
  *v = s0;
  if (d)
    *d = s1 / w->bs_T;
  if (dd)
    *dd = s2 / (w->bs_T * w->bs_T);
}
