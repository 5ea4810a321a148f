/* The likelihood search of the joint-space RTS kinematics
 * (core/src/kinematics/rts_noise.c, private: the 7 coordinates' searches
 * run together, their filters several values or coordinates at a time)
 * against a plain scalar Kalman filter written out here with 5 × 5
 * matrices: K = P Hᵀ / S, P in Joseph's form, the prediction-error
 * log-likelihood −½ Σ (log S + ν²/S) over the measured frames after the
 * first 5, the measurement scale profiled out (ŝ = mean ν²/S), as
 * rts_noise.c defines it. Measurements: 7 coordinates of slow sines with
 * correlated noise whose covariance changes from frame to frame, each
 * coordinate its own frequencies and noise level, a 6-frame gap.
 * Checked per coordinate: the cut-off the search chose is within 5 % of
 * the best of a dense grid of 240 cut-offs (0.2–24 Hz) under the
 * reference's log-likelihood, and within 1 of its value (measured: 0.3–1.4 %
 * and 0.01–0.55: the search's 4 parabolic steps stop short); ŝ and q are
 * the reference's at that cut-off (1e-9: they fail if a lane reads another
 * coordinate's data); with a fixed cut-off likewise. About 0.25 s CPU. */
#include "ad_test.h"
#include "armdyn/rng.h"
#include "rts_internal.h"

#include <stdlib.h>

enum { NF = 400, Z = RTS_NZ, B = RTS_B };

static void make_meas(RtsMeas *z, AdRng *rng)
{
  for (size_t f = 0; f < NF; f++) {
    double a[Z * Z], l[Z * Z] = {0}, e[Z];
    for (int i = 0; i < Z * Z; i++)
      a[i] = 0.5 * sin(0.013 * (double)f * (1.0 + 0.1 * i) + i);
    for (int i = 0; i < Z; i++)
      for (int c = 0; c < Z; c++) {
        double s = i == c ? 0.3 * (1 + i) : 0.0;
        for (int k = 0; k < Z; k++)
          s += a[i * Z + k] * a[c * Z + k];
        z[f].r[i * Z + c] = s;
      }
    for (int i = 0; i < Z; i++) { /* Cholesky factor of r, for correlated noise */
      for (int c = 0; c <= i; c++) {
        double s = z[f].r[i * Z + c];
        for (int k = 0; k < c; k++)
          s -= l[i * Z + k] * l[c * Z + k];
        l[i * Z + c] = c == i ? sqrt(s) : s / l[c * Z + c];
      }
      e[i] = ad_rng_gauss(rng);
    }
    double t = (double)f / 60.0;
    for (int i = 0; i < Z; i++) {
      double v = 0.0;
      for (int k = 0; k <= i; k++)
        v += l[i * Z + k] * e[k];
      z[f].z[i] = 0.3 * sin((0.8 + 0.35 * i) * 2.0 * AD_PI * t + i) +
                  0.1 * cos((1.9 + 0.2 * i) * 2.0 * AD_PI * t) + 1e-3 * (1 + 0.5 * i) * v;
    }
    z[f].have = f < 150 || f >= 156;
  }
}

static int cmpd(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* λ of cut-off fc (Hz) for coordinate j, as rts_noise.c defines it:
 * r̃ (2π fc dt)^(2B) / (√2 − 1), r̃ the median of r_jj over the measured frames. */
static double lambda_ref(const RtsMeas *z, int j, double fc)
{
  double v[NF];
  int k = 0;
  for (int f = 0; f < NF; f++)
    if (z[f].have)
      v[k++] = z[f].r[j * Z + j];
  qsort(v, (size_t)k, sizeof(double), cmpd);
  return v[k / 2] * pow(2.0 * AD_PI * fc / 60.0, 2.0 * B) / (sqrt(2.0) - 1.0);
}

/* The profiled log-likelihood of coordinate j at λ; *s_hat: ŝ. */
static double loglik_ref(double *s_hat, const RtsMeas *z, int j, double lambda, double p0)
{
  double F[B][B], Q1[B][B], x[B] = {0}, P[B][B] = {{0}}, sum_log = 0.0, sum_q = 0.0;
  double fact[2 * B] = {1.0};
  for (int i = 1; i < 2 * B; i++)
    fact[i] = fact[i - 1] * i;
  for (int i = 0; i < B; i++)
    for (int c = 0; c < B; c++) {
      F[i][c] = c >= i ? 1.0 / fact[c - i] : 0.0;
      Q1[i][c] = 1.0 / (fact[B - 1 - i] * fact[B - 1 - c] * (2 * B - 1 - i - c));
    }
  int n_meas = 0, n_used = 0;
  for (int f = 0; f < NF; f++) {
    if (n_meas) {
      double x2[B] = {0}, T[B][B] = {{0}}, P2[B][B];
      for (int i = 0; i < B; i++)
        for (int k = 0; k < B; k++) {
          x2[i] += F[i][k] * x[k];
          for (int c = 0; c < B; c++)
            T[i][c] += F[i][k] * P[k][c];
        }
      for (int i = 0; i < B; i++)
        for (int c = 0; c < B; c++) {
          P2[i][c] = lambda * Q1[i][c];
          for (int k = 0; k < B; k++)
            P2[i][c] += T[i][k] * F[c][k];
        }
      memcpy(x, x2, sizeof x);
      memcpy(P, P2, sizeof P);
    }
    if (!z[f].have)
      continue;
    double r = z[f].r[j * Z + j], zz = z[f].z[j];
    if (!n_meas) {
      for (int i = 0; i < B; i++) {
        x[i] = i ? 0.0 : zz;
        P[i][i] = i ? p0 : r;
      }
      n_meas = 1;
      continue;
    }
    double S = P[0][0] + r, nu = zz - x[0], K[B];
    if (n_meas >= B) {
      sum_log += log(S);
      sum_q += nu * nu / S;
      n_used++;
    }
    for (int i = 0; i < B; i++)
      K[i] = P[i][0] / S;
    /* Joseph's form, P ← (I − K H) P (I − K H)ᵀ + K r Kᵀ, then symmetric */
    double A[B][B], T[B][B] = {{0}};
    for (int i = 0; i < B; i++) {
      x[i] += K[i] * nu;
      for (int c = 0; c < B; c++)
        A[i][c] = (i == c) - (c == 0 ? K[i] : 0.0);
    }
    for (int i = 0; i < B; i++)
      for (int c = 0; c < B; c++)
        for (int k = 0; k < B; k++)
          T[i][c] += A[i][k] * P[k][c];
    for (int i = 0; i < B; i++)
      for (int c = 0; c < B; c++) {
        double v = K[i] * r * K[c];
        for (int k = 0; k < B; k++)
          v += T[i][k] * A[c][k];
        P[i][c] = v;
      }
    for (int i = 0; i < B; i++)
      for (int c = 0; c < i; c++)
        P[i][c] = P[c][i] = 0.5 * (P[i][c] + P[c][i]);
    n_meas++;
  }
  *s_hat = sum_q / n_used;
  return -0.5 * (n_used * log(*s_hat) + sum_log);
}

int main(void)
{
  RtsMeas *z = malloc(sizeof *z * NF);
  AD_CHECK(z);
  if (!z)
    return ad_test_finish();
  AdRng rng;
  ad_rng_seed(&rng, 21);
  make_meas(z, &rng);
  const double sigma2 = 1e-6, p0 = RTS_P0_RATE / sigma2;
  double q[Z], s[Z], fc[Z];
  rts_ml_noise(q, s, fc, z, NF, sigma2, 60.0, 0.0);
  for (int j = 0; j < Z; j++) {
    enum { NGRID = 240 };
    double best = -HUGE_VAL, best_fc = 0.0, sh;
    for (int i = 0; i < NGRID; i++) {
      double f = 0.2 * pow(120.0, (double)i / (NGRID - 1)), ll = loglik_ref(&sh, z, j, lambda_ref(z, j, f), p0);
      if (ll > best)
        best = ll, best_fc = f;
    }
    double ll = loglik_ref(&sh, z, j, lambda_ref(z, j, fc[j]), p0);
    printf("coordinate %d: search %.4f Hz (log-likelihood %.6f), dense grid %.4f Hz (%.6f)\n", j,
           fc[j], ll, best_fc, best);
    AD_CHECK_MSG(best_fc > 0.21 && best_fc < 23.0, "coordinate %d: the grid's best %.3f Hz at an end",
                 j, best_fc);
    AD_CHECK_MSG(ll >= best - 1.0 && fabs(log(fc[j] / best_fc)) < 0.05,
                 "coordinate %d: %.4f Hz has %.9g, the grid's best %.4f Hz %.9g", j, fc[j], ll,
                 best_fc, best);
    AD_CHECK_MSG(fabs(s[j] - sh) <= 1e-9 * sh, "coordinate %d: s %.12g, reference %.12g", j, s[j],
                 sh);
    double qr = lambda_ref(z, j, fc[j]) * sh;
    AD_CHECK_MSG(fabs(q[j] - qr) <= 1e-9 * qr, "coordinate %d: q %.12g, reference %.12g", j, q[j],
                 qr);
  }
  /* A fixed cut-off: every coordinate's ŝ at 5 Hz. */
  rts_ml_noise(q, s, fc, z, NF, sigma2, 60.0, 5.0);
  for (int j = 0; j < Z; j++) {
    double sh;
    loglik_ref(&sh, z, j, lambda_ref(z, j, 5.0), p0);
    AD_CHECK(fc[j] == 5.0);
    AD_CHECK_MSG(fabs(s[j] - sh) <= 1e-9 * sh, "fixed: coordinate %d: s %.12g, reference %.12g",
                 j, s[j], sh);
  }
  free(z);
  return ad_test_finish();
}
