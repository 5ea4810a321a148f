/* rts_noise.c — the process noise of the joint-space Kalman / RTS
 * kinematics (rts_smoother.c), chosen per coordinate from the data by
 * maximum likelihood.
 *
 * Pipeline position: between the per-frame pseudo-measurements
 * (rts_measure.c) and the coupled filter.
 *
 * Model of coordinate j (state y = (z, ż dt, z̈ dt²), time in frames):
 * white jerk of spectral density λ s, discretised exactly (Bar-Shalom, Li
 * & Kirubarajan 2001, Estimation with Applications to Tracking and
 * Navigation, §6.2.3):
 *   y_{k+1} = F y_k + w,  F = [1 1 ½; 0 1 1; 0 0 1],
 *   Q = λ s [1/20 1/8 1/6; 1/8 1/3 1/2; 1/6 1/2 1],
 * measured as z_k = y_k,0 + v, v ~ N(0, s r_k) with r_k the fit's
 * covariance per unit marker variance (its diagonal element j). The
 * marginal of the measurements of one coordinate is exactly this scalar
 * model (the coordinates' processes are independent), so its likelihood
 * is a consistent criterion for λ; the coupled filter then uses all 7.
 * The log-likelihood is the prediction-error decomposition of the Kalman
 * filter (Harvey 1989, Forecasting, Structural Time Series Models and the
 * Kalman Filter, eq. 3.4.7): −½ Σ (log S_k + ν_k² / S_k) over the
 * innovations ν_k of variance S_k, the first 3 measured frames left out
 * (they only determine the diffuse start), with s profiled out (ŝ = mean of
 * ν_k²/S_k, eq. 3.4.9 there). With this model the smoother is a quintic
 * smoothing spline (Wecker & Ansley 1983, JASA 78:81) and the maximum-
 * likelihood λ is Wahba's GML choice (Wahba 1985, Ann. Stat. 13:1378).
 *
 * λ is searched as the equivalent −3 dB cut-off fc of the steady-state
 * smoother, gain 1/(1 + r (2π fc dt)⁶ ... ) written as
 * λ = r̃ (2π fc dt)⁶ / (√2 − 1) with r̃ the median r_k: a grid of fc from
 * 0.2 Hz to 0.4 × the frame rate, then golden sections around the best.
 */
#include "rts_internal.h"

#include <math.h>
#include <stdlib.h>

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* Median of coordinate j's measurement variances (per unit variance). */
static double median_r(const RtsMeas *z, size_t n, int j)
{
  double *v = malloc(sizeof(double) * (n + 1));
  size_t k = 0;
  if (!v)
    return 1.0;
  for (size_t f = 0; f < n; f++)
    if (z[f].have)
      v[k++] = z[f].r[j * RTS_NZ + j];
  double med = 1.0;
  if (k) {
    qsort(v, k, sizeof(double), cmp_double);
    med = v[k / 2];
  }
  free(v);
  return med;
}

static double lambda_of(double fc_hz, double r_med, double rate_hz)
{
  return r_med * pow(2.0 * AD_PI * fc_hz / rate_hz, 6.0) / (sqrt(2.0) - 1.0);
}

/* The scalar filter; returns the profiled log-likelihood and writes ŝ. */
static double filter_loglik(double *s, const RtsMeas *z, size_t n, int j, double lambda, double p0)
{
  static const double q1[3][3] = {{1.0 / 20, 1.0 / 8, 1.0 / 6},
                                  {1.0 / 8, 1.0 / 3, 1.0 / 2},
                                  {1.0 / 6, 1.0 / 2, 1.0}};
  double x[3] = {0}, P[3][3] = {{0}}, sum_log = 0.0, sum_q = 0.0;
  long n_meas = 0, n_used = 0;
  for (size_t f = 0; f < n; f++) {
    if (n_meas) {
      /* x = F x, P = F P Fᵀ + λ Q1 */
      x[0] += x[1] + 0.5 * x[2];
      x[1] += x[2];
      double A[3][3];
      for (int c = 0; c < 3; c++) {
        A[0][c] = P[0][c] + P[1][c] + 0.5 * P[2][c];
        A[1][c] = P[1][c] + P[2][c];
        A[2][c] = P[2][c];
      }
      for (int r = 0; r < 3; r++) {
        P[r][0] = A[r][0] + A[r][1] + 0.5 * A[r][2] + lambda * q1[r][0];
        P[r][1] = A[r][1] + A[r][2] + lambda * q1[r][1];
        P[r][2] = A[r][2] + lambda * q1[r][2];
      }
    }
    if (!z[f].have)
      continue;
    double r = z[f].r[j * RTS_NZ + j], zz = z[f].z[j];
    if (!n_meas) {
      x[0] = zz, x[1] = x[2] = 0.0;
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
          P[a][b] = 0.0;
      P[0][0] = r, P[1][1] = P[2][2] = p0;
      n_meas = 1;
      continue;
    }
    double S = P[0][0] + r, nu = zz - x[0];
    if (!(S > 0.0))
      return -HUGE_VAL;
    if (n_meas >= 3) {
      sum_log += log(S);
      sum_q += nu * nu / S;
      n_used++;
    }
    double k[3] = {P[0][0] / S, P[1][0] / S, P[2][0] / S}, p0r[3] = {P[0][0], P[0][1], P[0][2]};
    for (int a = 0; a < 3; a++) {
      x[a] += k[a] * nu;
      for (int b = 0; b < 3; b++)
        P[a][b] -= k[a] * p0r[b];
    }
    n_meas++;
  }
  if (n_used < 1 || !(sum_q > 0.0)) {
    *s = 0.0;
    return -HUGE_VAL;
  }
  *s = sum_q / (double)n_used;
  return -0.5 * ((double)n_used * log(*s) + sum_log);
}

double rts_loglik(double *s, const RtsMeas *z, size_t n, int j, double sigma2, double fc_hz,
                  double rate_hz)
{
  double r_med = median_r(z, n, j);
  return filter_loglik(s, z, n, j, lambda_of(fc_hz, r_med, rate_hz),
                       RTS_P0_RATE / fmax(sigma2, 1e-10));
}

double rts_ml_noise(double *q, double *s, const RtsMeas *z, size_t n, int j, double sigma2,
                    double rate_hz, double fixed_fc_hz)
{
  double r_med = median_r(z, n, j), p0 = RTS_P0_RATE / fmax(sigma2, 1e-10);
  double fc = fixed_fc_hz;
  if (!(fixed_fc_hz > 0.0)) {
    enum { NG = 24 };
    double lo = log(0.2), hi = log(0.4 * rate_hz), best = -HUGE_VAL, step = (hi - lo) / (NG - 1);
    int ib = 0;
    for (int i = 0; i < NG; i++) {
      double si, l = filter_loglik(&si, z, n, j, lambda_of(exp(lo + step * i), r_med, rate_hz), p0);
      if (l > best) {
        best = l;
        ib = i;
      }
    }
    /* Golden sections on log fc within the grid neighbours of the best. */
    double a = lo + step * (ib > 0 ? ib - 1 : 0), b = lo + step * (ib < NG - 1 ? ib + 1 : NG - 1);
    const double g = 0.5 * (sqrt(5.0) - 1.0);
    double c = b - g * (b - a), d = a + g * (b - a), sc, sd;
    double lc = filter_loglik(&sc, z, n, j, lambda_of(exp(c), r_med, rate_hz), p0);
    double ld = filter_loglik(&sd, z, n, j, lambda_of(exp(d), r_med, rate_hz), p0);
    for (int it = 0; it < 14; it++) {
      if (lc > ld) {
        b = d, d = c, ld = lc;
        c = b - g * (b - a);
        lc = filter_loglik(&sc, z, n, j, lambda_of(exp(c), r_med, rate_hz), p0);
      } else {
        a = c, c = d, lc = ld;
        d = a + g * (b - a);
        ld = filter_loglik(&sd, z, n, j, lambda_of(exp(d), r_med, rate_hz), p0);
      }
    }
    fc = exp(0.5 * (a + b));
  }
  double lam = lambda_of(fc, r_med, rate_hz);
  if (filter_loglik(s, z, n, j, lam, p0) == -HUGE_VAL || !(*s > 0.0))
    *s = fmax(sigma2, 1e-10);
  *q = lam * *s;
  return fc;
}
