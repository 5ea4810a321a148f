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

static double lambda_of(double fc_hz, double r_med, double rate_hz, int b)
{
  return r_med * pow(2.0 * AD_PI * fc_hz / rate_hz, 2.0 * b) / (sqrt(2.0) - 1.0);
}

/* The scalar filter; returns the profiled log-likelihood and writes ŝ. */
static double filter_loglik(double *s, const RtsMeas *z, size_t n, int j, int B, double lambda,
                            double p0)
{
  double F[RTS_BMAX][RTS_BMAX], q1[RTS_BMAX][RTS_BMAX];
  rts_model(F, q1, B);
  double x[RTS_BMAX] = {0}, P[RTS_BMAX][RTS_BMAX] = {{0}}, sum_log = 0.0, sum_q = 0.0;
  long n_meas = 0, n_used = 0;
  for (size_t f = 0; f < n; f++) {
    if (n_meas) {
      /* x = F x, P = F P Fᵀ + λ Q1 */
      double xn[RTS_BMAX], A[RTS_BMAX][RTS_BMAX];
      for (int a = 0; a < B; a++) {
        xn[a] = 0.0;
        for (int k = a; k < B; k++)
          xn[a] += F[a][k] * x[k];
        for (int c = 0; c < B; c++) {
          A[a][c] = 0.0;
          for (int k = a; k < B; k++)
            A[a][c] += F[a][k] * P[k][c];
        }
      }
      for (int a = 0; a < B; a++) {
        x[a] = xn[a];
        for (int c = 0; c < B; c++) {
          double v = lambda * q1[a][c];
          for (int k = c; k < B; k++)
            v += A[a][k] * F[c][k];
          P[a][c] = v;
        }
      }
    }
    if (!z[f].have)
      continue;
    double r = z[f].r[j * RTS_NZ + j], zz = z[f].z[j];
    if (!n_meas) {
      for (int a = 0; a < B; a++) {
        x[a] = 0.0;
        for (int c = 0; c < B; c++)
          P[a][c] = 0.0;
        P[a][a] = p0;
      }
      x[0] = zz, P[0][0] = r;
      n_meas = 1;
      continue;
    }
    double S = P[0][0] + r, nu = zz - x[0];
    if (!(S > 0.0))
      return -HUGE_VAL;
    if (n_meas >= RTS_BMAX) {
      sum_log += log(S);
      sum_q += nu * nu / S;
      n_used++;
    }
    double k[RTS_BMAX], p0r[RTS_BMAX];
    for (int a = 0; a < B; a++)
      k[a] = P[a][0] / S, p0r[a] = P[0][a];
    for (int a = 0; a < B; a++) {
      x[a] += k[a] * nu;
      for (int c = 0; c < B; c++)
        P[a][c] -= k[a] * p0r[c];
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

double rts_ml_noise(double *q, double *s, double *ll, const RtsMeas *z, size_t n, int j, int order,
                    double sigma2, double rate_hz, double fixed_fc_hz)
{
  double r_med = median_r(z, n, j), p0 = RTS_P0_RATE / fmax(sigma2, RTS_MIN_VAR);
  double fc = fixed_fc_hz;
  if (!(fixed_fc_hz > 0.0)) {
    enum { NG = 24 };
    double lo = log(0.2), hi = log(0.4 * rate_hz), best = -HUGE_VAL, step = (hi - lo) / (NG - 1);
    int ib = 0;
    for (int i = 0; i < NG; i++) {
      double si, l = filter_loglik(&si, z, n, j, order, lambda_of(exp(lo + step * i), r_med, rate_hz, order), p0);
      if (l > best) {
        best = l;
        ib = i;
      }
    }
    /* Golden sections on log fc within the grid neighbours of the best. */
    double a = lo + step * (ib > 0 ? ib - 1 : 0), b = lo + step * (ib < NG - 1 ? ib + 1 : NG - 1);
    const double g = 0.5 * (sqrt(5.0) - 1.0);
    double c = b - g * (b - a), d = a + g * (b - a), sc, sd;
    double lc = filter_loglik(&sc, z, n, j, order, lambda_of(exp(c), r_med, rate_hz, order), p0);
    double ld = filter_loglik(&sd, z, n, j, order, lambda_of(exp(d), r_med, rate_hz, order), p0);
    for (int it = 0; it < 14; it++) {
      if (lc > ld) {
        b = d, d = c, ld = lc;
        c = b - g * (b - a);
        lc = filter_loglik(&sc, z, n, j, order, lambda_of(exp(c), r_med, rate_hz, order), p0);
      } else {
        a = c, c = d, lc = ld;
        d = a + g * (b - a);
        ld = filter_loglik(&sd, z, n, j, order, lambda_of(exp(d), r_med, rate_hz, order), p0);
      }
    }
    fc = exp(0.5 * (a + b));
  }
  double lam = lambda_of(fc, r_med, rate_hz, order);
  *ll = filter_loglik(s, z, n, j, order, lam, p0);
  if (*ll == -HUGE_VAL || !(*s > 0.0))
    *s = fmax(sigma2, RTS_MIN_VAR);
  *q = lam * *s;
  return fc;
}
