/* Smoothing and differentiation (core/src/smooth) against independent
 * truths: analytic curves and derivatives, the variational property of the
 * smoothing spline, a brute-force hat-matrix trace, the −3 dB gain at the
 * cut-off, GCV's noise-variance estimate, and gap handling. */
#include "ad_test.h"
#include "armdyn/smooth.h"

#include <math.h>

#define PI 3.14159265358979323846

/* Deterministic N(0, 1) samples (Box–Muller on an LCG). */
static double rng_state = 12345.0;
static double uniform01(void)
{
  rng_state = fmod(rng_state * 16807.0, 2147483647.0);
  return rng_state / 2147483647.0;
}
static double gauss(void)
{
  double u1 = uniform01(), u2 = uniform01();
  return sqrt(-2.0 * log(u1)) * cos(2.0 * PI * u2);
}

/* ∫ g''² of a cubic spline with knot second derivatives gam: g'' is linear
 * on each interval, ∫ = h/3 (γ_i² + γ_i γ_{i+1} + γ_{i+1}²). */
static double roughness(size_t n, const double *t, const double *gam)
{
  double r = 0.0;
  for (size_t i = 0; i + 1 < n; i++)
    r += (t[i + 1] - t[i]) / 3.0 *
         (gam[i] * gam[i] + gam[i] * gam[i + 1] + gam[i + 1] * gam[i + 1]);
  return r;
}

static void test_linear_data_is_kept(void)
{
  enum { N = 30 };
  double t[N], y[N], g[N], gam[N];
  for (int i = 0; i < N; i++) {
    t[i] = 0.1 * i + 0.013 * (i % 3); /* unequal spacing */
    y[i] = 2.0 - 3.0 * t[i];
  }
  AdSmoother *w = ad_smoother_new(N);
  double tr;
  AD_CHECK(ad_spline_fit(w, N, t, y, 1e3, g, gam, &tr) == AD_OK);
  double err = 0.0, gmax = 0.0;
  for (int i = 0; i < N; i++) {
    err = fmax(err, fabs(g[i] - y[i]));
    gmax = fmax(gmax, fabs(gam[i]));
  }
  AD_CHECK_ABS(err, 0.0, 1e-9);
  AD_CHECK_ABS(gmax, 0.0, 1e-9);
  /* A huge α leaves the 2 degrees of freedom of a line: tr(I − A) → n − 2. */
  AD_CHECK(ad_spline_fit(w, N, t, y, 1e12, g, gam, &tr) == AD_OK);
  AD_CHECK_REL(tr, N - 2.0, 1e-6, 1.0);
  ad_smoother_free(w);
}

/* The spline minimises Σ(y − g)² + α∫g''²: any other natural spline (here
 * through perturbed values) scores higher, and the minimum is stationary. */
static void test_spline_is_the_minimiser(void)
{
  enum { N = 40 };
  double t[N], y[N], g[N], gam[N], gp[N], gamp[N];
  for (int i = 0; i < N; i++) {
    t[i] = 0.02 * i + 0.004 * sin(i);
    y[i] = sin(7.0 * t[i]) + 0.1 * gauss();
  }
  AdSmoother *w = ad_smoother_new(N);
  double alpha = 2e-5;
  AD_CHECK(ad_spline_fit(w, N, t, y, alpha, g, gam, NULL) == AD_OK);
  double j0 = alpha * roughness(N, t, gam);
  for (int i = 0; i < N; i++)
    j0 += (y[i] - g[i]) * (y[i] - g[i]);
  int worse = 0;
  for (int trial = 0; trial < 10; trial++) {
    /* One random direction d, two step sizes: J(g + εd) − J(g) must be
     * positive and grow as ε² (no first-order term at the minimum). */
    double d[N], v[N], dj[2];
    for (int i = 0; i < N; i++)
      d[i] = gauss();
    for (int k = 0; k < 2; k++) {
      double eps = k == 0 ? 1e-3 : 1e-4;
      for (int i = 0; i < N; i++)
        v[i] = g[i] + eps * d[i];
      AD_CHECK(ad_spline_fit(w, N, t, v, 0.0, gp, gamp, NULL) == AD_OK); /* interpolant */
      double j = alpha * roughness(N, t, gamp);
      for (int i = 0; i < N; i++)
        j += (y[i] - gp[i]) * (y[i] - gp[i]);
      dj[k] = j - j0;
      worse += dj[k] > 0.0;
    }
    AD_CHECK_REL(dj[0] / dj[1], 100.0, 1e-3, 0);
  }
  AD_CHECK(worse == 20);
  ad_smoother_free(w);
}

/* tr(I − A) from the O(n) band-inverse recursion against the hat matrix
 * built column by column (A e_k = fit of the k-th unit vector). */
static void test_trace_matches_brute_force(void)
{
  enum { N = 25 };
  double t[N], e[N], g[N], gam[N];
  for (int i = 0; i < N; i++)
    t[i] = 0.05 * i + (i == 7 ? 0.02 : 0.0);
  AdSmoother *w = ad_smoother_new(N);
  double alphas[] = {1e-7, 1e-5, 1e-3, 1e-1};
  for (int a = 0; a < 4; a++) {
    double diag = 0.0, tr = 0.0;
    for (int k = 0; k < N; k++) {
      for (int i = 0; i < N; i++)
        e[i] = i == k;
      AD_CHECK(ad_spline_fit(w, N, t, e, alphas[a], g, gam, k == 0 ? &tr : NULL) == AD_OK);
      diag += g[k];
    }
    AD_CHECK_REL(tr, N - diag, 1e-9, 1e-9);
  }
  ad_smoother_free(w);
}

/* Noise-free smooth curve: value and derivatives against the analytic
 * ones, away from the ends (the cubic's g'' is forced to 0 there). */
static void test_known_curve_derivatives(void)
{
  enum { N = 300 };
  double rate = 100.0, y[N], s[N], sd[N], sdd[N];
  for (int i = 0; i < N; i++) {
    double t = i / rate;
    y[i] = 0.3 * sin(2.0 * PI * 1.3 * t) + 0.05 * t * t;
  }
  AdSmoother *w = ad_smoother_new(N);
  AdSmoothMethod methods[] = {AD_SMOOTH_SPLINE_GCV, AD_SMOOTH_SPLINE_CUTOFF,
                              AD_SMOOTH_BUTTERWORTH, AD_SMOOTH_SPLINE_GCV,
                              AD_SMOOTH_SPLINE_CUTOFF};
  double tol_dd[] = {0.01, 0.03, 0.03, 0.01, 0.03}; /* of the acceleration's amplitude 20 */
  for (int m = 0; m < 5; m++) {
    AdSmoothOptions o = ad_smooth_default_options();
    o.method = methods[m];
    o.spline_m = m < 3 ? 2 : 3;
    o.cutoff_hz = 15.0;
    AdSmoothReport rep;
    AdError err;
    AD_CHECK(ad_smooth(w, &o, rate, N, y, NULL, s, sd, sdd, NULL, &rep, &err) == AD_OK);
    double e0 = 0, e1 = 0, e2 = 0;
    for (int i = 30; i < N - 30; i++) {
      double t = i / rate, wt = 2.0 * PI * 1.3;
      e0 = fmax(e0, fabs(s[i] - y[i]));
      e1 = fmax(e1, fabs(sd[i] - (0.3 * wt * cos(wt * t) + 0.1 * t)));
      e2 = fmax(e2, fabs(sdd[i] - (-0.3 * wt * wt * sin(wt * t) + 0.1)));
    }
    AD_CHECK_MSG(e0 < 1e-4 && e1 < 2e-3 * 2.45 && e2 < tol_dd[m] * 20.0,
                 "method %d: errors %g %g %g", m, e0, e1, e2);
  }
  ad_smoother_free(w);
}

/* A sinusoid at the cut-off comes out at 1/√2 of its amplitude. */
static void test_gain_at_cutoff(void)
{
  enum { N = 2000 };
  double rate = 100.0, fc = 5.0, y[N], s[N];
  for (int i = 0; i < N; i++)
    y[i] = sin(2.0 * PI * fc * i / rate);
  AdSmoother *w = ad_smoother_new(N);
  AdSmoothMethod methods[] = {AD_SMOOTH_SPLINE_CUTOFF, AD_SMOOTH_SPLINE_CUTOFF,
                              AD_SMOOTH_BUTTERWORTH};
  for (int m = 0; m < 3; m++) {
    AdSmoothOptions o = ad_smooth_default_options();
    o.method = methods[m];
    o.spline_m = m == 0 ? 2 : 3;
    o.cutoff_hz = fc;
    AD_CHECK(ad_smooth(w, &o, rate, N, y, NULL, s, NULL, NULL, NULL, NULL, NULL) == AD_OK);
    double num = 0.0, den = 0.0; /* least-squares gain on the middle half */
    for (int i = N / 4; i < 3 * N / 4; i++) {
      num += s[i] * y[i];
      den += y[i] * y[i];
    }
    AD_CHECK_ABS(num / den, 1.0 / sqrt(2.0), 0.02);
  }
  /* and α ↔ fc round trip */
  for (int m = 2; m <= 3; m++)
    AD_CHECK_REL(ad_spline_cutoff_from_alpha(m, ad_spline_alpha_from_cutoff(m, 7.5, 0.01), 0.01),
                 7.5, 1e-12, 0);
  ad_smoother_free(w);
}

/* GCV on a noisy curve: RSS / tr(I − A) estimates the noise variance, the
 * smoothed curve is closer to the truth than the data, and the reported
 * cut-off is that of the chosen α. */
static void test_gcv_noisy_curve(void)
{
  enum { N = 600 };
  double rate = 60.0, sigma = 0.003, y[N], x[N], s[N], sdd[N];
  for (int i = 0; i < N; i++) {
    double t = i / rate;
    x[i] = 0.2 * sin(2.0 * PI * 0.7 * t) + 0.1 * cos(2.0 * PI * 1.9 * t);
    y[i] = x[i] + sigma * gauss();
  }
  AdSmoother *w = ad_smoother_new(N);
  for (int m = 2; m <= 3; m++) {
  AdSmoothOptions o = ad_smooth_default_options();
  o.spline_m = m;
  AdSmoothReport rep;
  AD_CHECK(ad_smooth(w, &o, rate, N, y, NULL, s, NULL, sdd, NULL, &rep, NULL) == AD_OK);
  double rss = 0, err_s = 0, err_y = 0;
  for (int i = 0; i < N; i++) {
    rss += (y[i] - s[i]) * (y[i] - s[i]);
    err_s += (s[i] - x[i]) * (s[i] - x[i]);
    err_y += (y[i] - x[i]) * (y[i] - x[i]);
  }
  double var = rss / (N - rep.dof);
  AD_CHECK_REL(sqrt(var), sigma, 0.1, 0);
  AD_CHECK(err_s < 0.5 * err_y);
  /* GCV is near the oracle: no fixed cut-off does much better. */
  double best = HUGE_VAL;
  for (double fc = 1.0; fc < 20.0; fc *= 1.1) {
    AdSmoothOptions f = ad_smooth_default_options();
    f.method = AD_SMOOTH_SPLINE_CUTOFF;
    f.spline_m = m;
    f.cutoff_hz = fc;
    double sf[N], e = 0.0;
    AD_CHECK(ad_smooth(w, &f, rate, N, y, NULL, sf, NULL, NULL, NULL, NULL, NULL) == AD_OK);
    for (int i = 0; i < N; i++)
      e += (sf[i] - x[i]) * (sf[i] - x[i]);
    best = fmin(best, e);
  }
  AD_CHECK_MSG(err_s < 1.3 * best, "GCV error %g, best fixed %g", err_s, best);
  AD_CHECK_REL(rep.cutoff_hz, ad_spline_cutoff_from_alpha(m, rep.alpha, 1.0 / rate), 1e-12, 0);
  AD_CHECK(rep.cutoff_hz > 2.0 && rep.cutoff_hz < 10.0);
  printf("GCV (M = %d) on a 0.7+1.9 Hz curve, 3 mm noise: effective cut-off %.2f Hz, "
         "%.1f dof\n", m, rep.cutoff_hz, rep.dof);
  }
  ad_smoother_free(w);
}

static void test_gaps(void)
{
  enum { N = 200 };
  double rate = 50.0, y[N], s[N], sd[N], sdd[N];
  unsigned char present[N], valid[N];
  for (int i = 0; i < N; i++) {
    y[i] = cos(2.0 * PI * 0.5 * i / rate);
    present[i] = 1;
  }
  for (int i = 40; i < 46; i++)  /* 6 frames: filled */
    present[i] = 0;
  for (int i = 100; i < 125; i++) /* 25 frames: excluded */
    present[i] = 0;
  y[110] = NAN; /* a missing sample's value is never read */
  for (int i = 0; i < 3; i++)    /* 3 leading frames: excluded */
    present[i] = 0;
  AdSmoother *w = ad_smoother_new(N);
  AdSmoothMethod methods[] = {AD_SMOOTH_SPLINE_GCV, AD_SMOOTH_SPLINE_GCV, AD_SMOOTH_BUTTERWORTH};
  for (int m = 0; m < 3; m++) {
    AdSmoothOptions o = ad_smooth_default_options();
    o.method = methods[m];
    o.spline_m = m == 0 ? 2 : 3;
    o.cutoff_hz = 6.0;
    AdSmoothReport rep;
    AdError err;
    AD_CHECK(ad_smooth(w, &o, rate, N, y, present, s, sd, sdd, valid, &rep, &err) == AD_OK);
    AD_CHECK(rep.n_runs == 2 && rep.n_filled == 6 && rep.n_excluded == 28);
    int bad_flags = 0;
    double fill_err = 0.0;
    for (int i = 0; i < N; i++) {
      int expect = !(i < 3 || (i >= 100 && i < 125));
      bad_flags += valid[i] != expect;
      if (!expect)
        bad_flags += !isnan(s[i]) || !isnan(sd[i]) || !isnan(sdd[i]);
      if (i >= 40 && i < 46)
        fill_err = fmax(fill_err, fabs(s[i] - y[i]));
    }
    AD_CHECK(bad_flags == 0);
    AD_CHECK_MSG(fill_err < 1e-3, "method %d: gap fill error %g", m, fill_err);
  }
  ad_smoother_free(w);
}

/* Two independent algorithms for the cubic smoothing spline: Reinsch's
 * form and the general B-spline form with M = 2 must agree; the quintic
 * (M = 3) keeps quadratics exactly (they have no third derivative) and its
 * trace matches the brute-force hat matrix. */
static void test_bspline_form(void)
{
  enum { N = 35 };
  double t[N], y[N], g[N], gam[N], gb[N], tr_r, tr_b;
  for (int i = 0; i < N; i++) {
    t[i] = 0.02 * i + (i == 11 ? 0.008 : 0.0);
    y[i] = sin(9.0 * t[i]) + 0.05 * gauss();
  }
  AdSmoother *w = ad_smoother_new(N);
  double alphas[] = {1e-9, 1e-7, 1e-5, 1e-3}; /* the B-spline form needs α > 0 */
  for (int a = 0; a < 4; a++) {
    AD_CHECK(ad_spline_fit(w, N, t, y, alphas[a], g, gam, &tr_r) == AD_OK);
    AD_CHECK(ad_spline_fit_bspline(w, 2, N, t, y, alphas[a], gb, &tr_b) == AD_OK);
    double e = 0, ed = 0, edd = 0;
    for (int i = 0; i < N; i++)
      e = fmax(e, fabs(g[i] - gb[i]));
    for (double x = t[0]; x <= t[N - 1]; x += 0.0037) {
      double v1, d1, dd1, v2, d2, dd2;
      ad_spline_eval(N, t, g, gam, x, &v1, &d1, &dd1);
      ad_spline_eval_bspline(w, x, &v2, &d2, &dd2);
      e = fmax(e, fabs(v1 - v2));
      ed = fmax(ed, fabs(d1 - d2));
      edd = fmax(edd, fabs(dd1 - dd2));
    }
    AD_CHECK_MSG(e < 1e-9 && ed < 1e-7 && edd < 1e-5, "alpha %g: %g %g %g", alphas[a], e, ed,
                 edd);
    AD_CHECK_REL(tr_b, tr_r, 1e-9, 1e-9);
  }
  /* Quintic: a quadratic is kept for any α. */
  for (int i = 0; i < N; i++)
    y[i] = 1.0 - 2.0 * t[i] + 3.0 * t[i] * t[i];
  AD_CHECK(ad_spline_fit_bspline(w, 3, N, t, y, 1e-5, gb, NULL) == AD_OK);
  double e = 0;
  for (double x = t[0]; x <= t[N - 1]; x += 0.0041) {
    double v, d, dd;
    ad_spline_eval_bspline(w, x, &v, &d, &dd);
    e = fmax(e, fabs(v - (1.0 - 2.0 * x + 3.0 * x * x)) + fabs(d - (-2.0 + 6.0 * x)) +
                    fabs(dd - 6.0));
  }
  AD_CHECK_ABS(e, 0.0, 1e-7);
  /* Quintic trace against the hat matrix column by column. */
  double ek[N], tr = 0, diag = 0;
  for (int k = 0; k < N; k++) {
    for (int i = 0; i < N; i++)
      ek[i] = i == k;
    AD_CHECK(ad_spline_fit_bspline(w, 3, N, t, ek, 3e-9, gb, k == 0 ? &tr : NULL) == AD_OK);
    diag += gb[k];
  }
  AD_CHECK_REL(tr, N - diag, 1e-8, 1e-9);
  ad_smoother_free(w);
}

/* Several signals in one call (shared factorisations) give exactly what
 * one call per signal gives, with gaps too. */
static void test_many_equals_single(void)
{
  enum { N = 240, S = 4 };
  double y[S * N], s1[S * N], d1[S * N], a1[S * N], s2[N], d2[N], a2[N];
  unsigned char present[N], v1[N], v2[N];
  for (int i = 0; i < N; i++) {
    present[i] = !(i >= 50 && i < 55) && !(i >= 120 && i < 140);
    for (int k = 0; k < S; k++)
      y[k * N + i] = sin(0.05 * i * (k + 1)) + 0.01 * k * gauss();
  }
  AdSmoother *w = ad_smoother_new(N);
  for (int variant = 0; variant < 4; variant++) {
    AdSmoothOptions o = ad_smooth_default_options();
    o.spline_m = variant % 2 ? 2 : 3;
    o.method = variant < 2 ? AD_SMOOTH_SPLINE_GCV : AD_SMOOTH_SPLINE_CUTOFF;
    o.cutoff_hz = 4.0;
    AdSmoothReport rep[S], r1;
    AD_CHECK(ad_smooth_many(w, &o, 50.0, N, S, y, present, s1, d1, a1, v1, rep, NULL) == AD_OK);
    double worst = 0.0;
    int flags = 0;
    for (int k = 0; k < S; k++) {
      AD_CHECK(ad_smooth(w, &o, 50.0, N, y + k * N, present, s2, d2, a2, v2, &r1, NULL) == AD_OK);
      AD_CHECK_REL(rep[k].alpha, r1.alpha, 1e-12, 0);
      for (int i = 0; i < N; i++) {
        flags += v1[i] != v2[i];
        if (v2[i])
          worst = fmax(worst, fabs(s1[k * N + i] - s2[i]) + fabs(d1[k * N + i] - d2[i]) +
                                  fabs(a1[k * N + i] - a2[i]));
        else
          flags += !isnan(s1[k * N + i]);
      }
    }
    AD_CHECK(flags == 0);
    AD_CHECK_MSG(worst < 1e-9, "variant %d: %g", variant, worst);
  }
  ad_smoother_free(w);
}

static void test_bad_input(void)
{
  enum { N = 50 };
  double y[N], s[N];
  unsigned char present[N];
  for (int i = 0; i < N; i++) {
    y[i] = i;
    present[i] = i % 3 == 0; /* gaps of 2 */
  }
  AdSmoother *w = ad_smoother_new(N);
  AdSmoothOptions o = ad_smooth_default_options();
  AdError err;
  ad_error_clear(&err);
  y[17] = INFINITY;
  present[17] = 1;
  AD_CHECK(ad_smooth(w, &o, 60.0, N, y, present, s, NULL, NULL, NULL, NULL, &err) ==
           AD_ERR_BAD_INPUT);
  AD_CHECK(err.frame == 17 && strstr(err.message, "frame 17") != NULL);
  y[17] = 17.0;
  o.max_gap_frames = 1; /* every gap too long: nothing left to smooth */
  AD_CHECK(ad_smooth(w, &o, 60.0, N, y, present, s, NULL, NULL, NULL, NULL, &err) ==
           AD_ERR_DEGENERATE);
  o = ad_smooth_default_options();
  o.method = AD_SMOOTH_BUTTERWORTH;
  o.cutoff_hz = 30.0; /* above 0.4 × 60 Hz */
  AD_CHECK(ad_smooth(w, &o, 60.0, N, y, NULL, s, NULL, NULL, NULL, NULL, &err) ==
           AD_ERR_BAD_INPUT);
  AD_CHECK(ad_smooth(w, &o, 60.0, N + 1, y, NULL, s, NULL, NULL, NULL, NULL, &err) ==
           AD_ERR_BAD_INPUT);
  ad_smoother_free(w);
}

int main(void)
{
  AD_TEST_RUN(test_linear_data_is_kept);
  AD_TEST_RUN(test_spline_is_the_minimiser);
  AD_TEST_RUN(test_trace_matches_brute_force);
  AD_TEST_RUN(test_known_curve_derivatives);
  AD_TEST_RUN(test_gain_at_cutoff);
  AD_TEST_RUN(test_gcv_noisy_curve);
  AD_TEST_RUN(test_gaps);
  AD_TEST_RUN(test_bspline_form);
  AD_TEST_RUN(test_many_equals_single);
  AD_TEST_RUN(test_bad_input);
  return ad_test_finish();
}
