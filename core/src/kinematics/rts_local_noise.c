/* rts_local_noise.c — the process noise of the joint-space RTS kinematics
 * made to vary over the trial (issue 9): one level per coordinate
 * (rts_noise.c) cannot follow both a movement and the hold where the arm
 * stops and turns.
 *
 * Pipeline position: after the likelihood's levels q_j (rts_noise.c),
 * before the coupled filter (rts_filter.c), which then takes q_j qw_f,j at
 * frame f.
 *
 * For coordinate j alone (the scalar model of rts_noise.c, measurement
 * variance ŝ_j r_f,jj) a Kalman filter and a Bryson–Frazier backward pass
 * (Bierman 1973, Int. J. Control 18:65) give the adjoint λ̃_f and the
 * smoothed noise of the step into frame f, ŵ_f = Q_f λ̃_f, Q_f = q_f Q1;
 * its energy in units of its own covariance is u_f = ŵᵀ Q_f⁻¹ ŵ =
 * q_f λ̃ᵀ Q1 λ̃. EM for the noise intensity (Shumway & Stoffer 1982, J
 * Time Ser. Anal. 3:253) re-estimates q in a window W as
 * q · mean_W(u_f + c_f) / B, c_f the part of the smoothed noise's
 * covariance. c_f is not computed: the multiplier is taken as the ratio
 * of the window's mean of u to the trial's, qw ← qw · ū_W / ū (kept within
 * RTS_QW_STEP⁻¹..RTS_QW_STEP per step and RTS_QW_LIM⁻¹..RTS_QW_LIM), so
 * the trial's mean level stays the likelihood's. Measured (issue 9,
 * core-motion-abrupt_stop, core-motion-default_vs_raw, bench-kinematics-
 * matrix --means): with c = B − ū the multipliers stay near 1 and help
 * little; the ratio, RTS_LOCAL_ITERS steps, window ±RTS_LOCAL_HALF_S,
 * is what lowered the errors at a dead stop.
 */
#include "rts_internal.h"

#include <math.h>
#include <stdlib.h>

/* What the backward pass needs of one frame: K = P⁻ Hᵀ / S and ν / S. */
typedef struct {
  double k[RTS_B], e;
  int upd;
} ScalarStore;

/* u[f·RTS_NZ + j] of coordinate j over frames 0..n (0 where none). */
static void scalar_energy(double *u, ScalarStore *st, const RtsMeas *z, size_t n, int j,
                          double q, double s, const double *qw)
{
  enum { B = RTS_B, Z = RTS_NZ };
  double F[B][B], q1[B][B], x[B] = {0}, P[B][B] = {{0}};
  rts_model(F, q1);
  int started = 0;
  size_t first = n, last = 0;
  for (size_t f = 0; f < n; f++) {
    st[f].upd = 0;
    u[f * Z + j] = 0.0;
    if (started) {
      for (int a = 0; a < B; a++)
        for (int c = a + 1; c < B; c++)
          x[a] += F[a][c] * x[c];
      rts_fmf(P, F, 1);
      double qf = q * qw[f * Z + j];
      for (int a = 0; a < B; a++)
        for (int c = 0; c < B; c++)
          P[a][c] += qf * q1[a][c];
    }
    if (!z[f].have)
      continue;
    double r = s * z[f].r[j * Z + j];
    if (!started) {
      for (int a = 0; a < B; a++) {
        x[a] = a ? 0.0 : z[f].z[j];
        for (int c = 0; c < B; c++)
          P[a][c] = a != c ? 0.0 : a ? RTS_P0_RATE : r;
      }
      started = 1;
      first = last = f;
      continue;
    }
    double S = P[0][0] + r;
    if (!(S > 0.0))
      continue;
    double nu = z[f].z[j] - x[0], p0[B];
    for (int a = 0; a < B; a++)
      p0[a] = P[0][a], st[f].k[a] = p0[a] / S;
    st[f].e = nu / S;
    st[f].upd = 1;
    last = f;
    for (int a = 0; a < B; a++) {
      x[a] += st[f].k[a] * nu;
      for (int c = 0; c < B; c++)
        P[a][c] -= st[f].k[a] * p0[c];
    }
  }
  if (first >= last)
    return;
  double lam[B] = {0};
  for (size_t f = last + 1; f-- > first + 1;) {
    if (st[f].upd) { /* λ̃ = λ − Hᵀ Kᵀ λ + Hᵀ ν / S */
      double kl = 0.0;
      for (int a = 0; a < B; a++)
        kl += st[f].k[a] * lam[a];
      lam[0] += st[f].e - kl;
    }
    double v = 0.0;
    for (int a = 0; a < B; a++)
      for (int c = 0; c < B; c++)
        v += lam[a] * q1[a][c] * lam[c];
    u[f * Z + j] = q * qw[f * Z + j] * v;
    double g[B]; /* λ ← Fᵀ λ̃ */
    for (int a = 0; a < B; a++) {
      g[a] = 0.0;
      for (int c = 0; c <= a; c++)
        g[a] += F[c][a] * lam[c];
    }
    for (int a = 0; a < B; a++)
      lam[a] = g[a];
  }
}

int rts_local_noise(double *qw, const RtsMeas *z, size_t n, const double q[RTS_NZ],
                    const double s[RTS_NZ], double rate_hz)
{
  enum { Z = RTS_NZ };
  size_t half = (size_t)lround(RTS_LOCAL_HALF_S * rate_hz);
  for (size_t i = 0; i < n * Z; i++)
    qw[i] = 1.0;
  double *u = malloc(sizeof(double) * Z * (n + 1)), *cs = malloc(sizeof(double) * (n + 1));
  ScalarStore *st = malloc(sizeof *st * (n + 1));
  if (!u || !cs || !st) {
    free(u), free(cs), free(st);
    return 0;
  }
  for (int it = 0; it < RTS_LOCAL_ITERS; it++)
    for (int j = 0; j < Z; j++) {
      scalar_energy(u, st, z, n, j, q[j], s[j], qw);
      /* Frames with a noise: those after the first measured one up to the
       * last one; ū_W over the window ±half cut at their ends. */
      size_t a = n, b = 0;
      for (size_t f = 0; f < n; f++)
        if (u[f * Z + j] > 0.0)
          a = f < a ? f : a, b = f;
      if (a >= b)
        continue;
      cs[a] = 0.0;
      for (size_t f = a; f <= b; f++)
        cs[f + 1] = cs[f] + u[f * Z + j];
      double mean = cs[b + 1] / (double)(b + 1 - a);
      if (!(mean > 0.0))
        continue;
      for (size_t f = a; f <= b; f++) {
        size_t lo = f >= a + half ? f - half : a, hi = f + half <= b ? f + half : b;
        double k = (cs[hi + 1] - cs[lo]) / (double)(hi + 1 - lo) / mean;
        k = fmin(fmax(k, 1.0 / RTS_QW_STEP), RTS_QW_STEP);
        qw[f * Z + j] = fmin(fmax(qw[f * Z + j] * k, 1.0 / RTS_QW_LIM), RTS_QW_LIM);
      }
    }
  free(u), free(cs), free(st);
  return 1;
}
