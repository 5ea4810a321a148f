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
 * of the window's mean of u to the trial's, qw ← qw · ū_W / ū, a ratio
 * within RTS_QW_DEAD⁻¹..RTS_QW_DEAD taken as 1 (kept within
 * RTS_QW_STEP⁻¹..RTS_QW_STEP per step, RTS_QW_LIM⁻¹..RTS_QW_LIM in all),
 * RTS_LOCAL_ITERS steps over windows of ±RTS_LOCAL_HALF_S.
 * Measured (issue 9, 2026-12-17; core-motion-abrupt_stop,
 * core-motion-default_vs_raw, bench-kinematics-matrix --means 4):
 *  - the EM form with c = B − ū: multipliers near 1, little change (the
 *    dead stop's worst 1.46 → 1.40 × the better path);
 *  - the ratio without a dead zone: the stop 1.46 → 1.02 ×, but on smooth
 *    10 s motions the window's estimate adds variance: rts's misses of
 *    the bar 61 → 144 of 1704 (4 draws);
 *  - with the dead zone of 3: the stop as good (≤ 1.02 ×), the smooth
 *    motions as before (README, RTS smoother, for the matrix).
 * Measured and not kept (issue 9, 2026-12-17): the energies on every
 * second frame (the exact model of a 2-frame step, F² and F Q1 Fᵀ + Q1;
 * each frame the multiplier of the sampled frame whose step it is in):
 * 12.0 → 6.2 M instructions on bench-kinematics's 10 s trial, the matrix's
 * cells within ±7 %, but the bar's misses at 2 px (bench-kinematics-matrix
 * --means 4), already the noise model with most, 30 → 36; every third
 * frame: the 3 mm worst T10y1 1.29 ×.
 * Cost: 1.6 M instructions per step on a 10 s trial at 60 Hz (the 7
 * coordinates 4, 2 and 1 at a time; 3.7 M
 * until the fourth round of speed, 2026-12-17: every loop now with the
 * lanes innermost, the stores lane by lane, F and Q1 constants, the same
 * bits; 1.5 M since the fifth round, 2026-12-18: the filters in Taylor
 * units, rts_taylor.h, F's products additions, results within rounding;
 * 0.94 M since the ninth, 2026-12-18: also compiled for AVX2, the same
 * bits, CPU per pair median 0.985 × over 12 pairs; 0.69 M since the tenth,
 * the last 3 coordinates as one 4-lane pass); memory 0.3 kB per frame
 * while it runs (the multipliers, 56 B a frame, stay for the filter).
 */
#include "rts_internal.h"
#include "rts_taylor.h"

#include <math.h>
#include <stdlib.h>

/* What the backward pass needs of one frame, lane by lane (the innermost
 * index, as the filter's loops): K = P⁻ Hᵀ / S and ν / S (both 0 where
 * the frame has no update). */
enum { LN_G = 4 };
typedef struct {
  double k[RTS_B][LN_G], e[LN_G];
} ScalarStore;

/* u[f·RTS_NZ + jl[g]] of the coordinates jl[0..G) over frames 0..n (0
 * where none), G ≤ LN_G lanes at once (the innermost loops over the lanes,
 * as rts_noise.c's filter_loglik); st: n stores. */
static RTS_ALWAYS_INLINE void scalar_energy(double *u, ScalarStore *st, const RtsMeas *z,
                                            size_t n, const int *jl, const double *q,
                                            const double *s, const double *qw, const int G)
{
  enum { B = RTS_B, Z = RTS_NZ };
  RtsTaylorModel tm; /* the state in Taylor units (rts_taylor.h) */
  rts_taylor_model(&tm);
  double x[B][RTS_LANES] = {{0}}, P[B][B][RTS_LANES] = {{{0}}};
  int started = 0;
  size_t first = n, last = 0;
  for (size_t f = 0; f < n; f++) {
    ScalarStore *sf = st + f;
    for (int g = 0; g < G; g++)
      u[f * Z + jl[g]] = 0.0;
    if (started) { /* x = F x, P = F P Fᵀ + q_f Q1 (P: its upper triangle only) */
      double qf[RTS_LANES];
      for (int g = 0; g < G; g++)
        qf[g] = q[g] * qw[f * Z + jl[g]];
      rts_pascal_predict(x, P, qf, tm.q1, NULL, G);
    }
    if (!z[f].have || !started) /* no update: K and ν / S 0 (an update writes them all) */
      for (int g = 0; g < G; g++) {
        sf->e[g] = 0.0;
        for (int a = 0; a < B; a++)
          sf->k[a][g] = 0.0;
      }
    if (!z[f].have)
      continue;
    double r[LN_G], zz[LN_G];
    for (int g = 0; g < G; g++)
      r[g] = s[g] * z[f].r[jl[g] * Z + jl[g]], zz[g] = z[f].z[jl[g]];
    if (!started) {
      for (int a = 0; a < B; a++)
        for (int c = 0; c < B; c++)
          for (int g = 0; g < G; g++) {
            x[a][g] = a ? 0.0 : zz[g];
            P[a][c][g] = a != c ? 0.0 : a ? tm.p0[a] : r[g];
          }
      started = 1;
      first = last = f;
      continue;
    }
    last = f;
    double p0[B][LN_G], nu[LN_G];
    double inv[LN_G];
    for (int g = 0; g < G; g++) {
      double S = P[0][0][g] + r[g];
      inv[g] = S > 0.0 ? 1.0 / S : 0.0;
      nu[g] = zz[g] - x[0][g];
      sf->e[g] = inv[g] != 0.0 ? nu[g] * inv[g] : 0.0; /* S ≤ 0 (or NaN): no update, even
                                                          for a NaN innovation */
    }
    RTS_UNROLL
    for (int a = 0; a < B; a++)
      for (int g = 0; g < G; g++)
        p0[a][g] = P[0][a][g], sf->k[a][g] = p0[a][g] * inv[g];
    RTS_UNROLL
    for (int a = 0; a < B; a++) {
      for (int g = 0; g < G; g++)
        x[a][g] += sf->k[a][g] * nu[g];
      RTS_UNROLL
      for (int c = a; c < B; c++)
        for (int g = 0; g < G; g++)
          P[a][c][g] -= sf->k[a][g] * p0[c][g];
    }
  }
  if (first >= last)
    return;
  double lam[B][RTS_LANES] = {{0}};
  for (size_t f = last + 1; f-- > first + 1;) {
    const ScalarStore *sf = st + f;
    double kl[LN_G] = {0}; /* λ̃ = λ − Hᵀ Kᵀ λ + Hᵀ ν / S (K, ν / S 0: λ) */
    RTS_UNROLL
    for (int a = 0; a < B; a++)
      for (int g = 0; g < G; g++)
        kl[g] += sf->k[a][g] * lam[a][g];
    for (int g = 0; g < G; g++)
      lam[0][g] += sf->e[g] - kl[g];
    double v[LN_G] = {0}; /* λᵀ Q1 λ: Q1's upper triangle, the off-diagonal twice */
    RTS_UNROLL
    for (int a = 0; a < B; a++) {
      double w[LN_G];
      for (int g = 0; g < G; g++)
        w[g] = 0.5 * tm.q1[a][a] * lam[a][g];
      RTS_UNROLL
      for (int c = a + 1; c < B; c++)
        for (int g = 0; g < G; g++)
          w[g] += tm.q1[a][c] * lam[c][g];
      for (int g = 0; g < G; g++)
        v[g] += lam[a][g] * w[g];
    }
    for (int g = 0; g < G; g++)
      v[g] *= 2.0;
    for (int g = 0; g < G; g++)
      u[f * Z + jl[g]] = q[g] * qw[f * Z + jl[g]] * v[g];
    rts_pascal_adjoint(lam, G); /* λ ← Fᵀ λ̃ */
  }
}

/* The 7 coordinates 4 and 4 at a time, the 8th lane a copy of the 7th
 * (the lanes' arithmetic is independent: it writes the 7th's u again, the
 * same bits; one pass instead of 2 + 1, issue 9, 2026-12-18); also
 * compiled for AVX2 (rts_taylor.h; without FMA: the same bits). */
static RTS_ALWAYS_INLINE void energies_body(double *u, ScalarStore *st, const RtsMeas *z,
                                            size_t n, const double *q, const double *s,
                                            const double *qw)
{
  static const int jl[8] = {0, 1, 2, 3, 4, 5, 6, 6};
  const double q8[4] = {q[4], q[5], q[6], q[6]}, s8[4] = {s[4], s[5], s[6], s[6]};
  scalar_energy(u, st, z, n, jl, q, s, qw, 4);
  scalar_energy(u, st, z, n, jl + 4, q8, s8, qw, 4);
}

#if RTS_AVX2
RTS_TARGET_AVX2 static void energies_avx2(double *u, ScalarStore *st, const RtsMeas *z, size_t n,
                                          const double *q, const double *s, const double *qw)
{
  energies_body(u, st, z, n, q, s, qw);
}
#endif

static void energies(double *u, ScalarStore *st, const RtsMeas *z, size_t n, const double *q,
                     const double *s, const double *qw)
{
#if RTS_AVX2
  if (rts_avx2()) {
    energies_avx2(u, st, z, n, q, s, qw);
    return;
  }
#endif
  energies_body(u, st, z, n, q, s, qw);
}

/* fmin(fmax(x, lo), hi) for 0 < lo < hi without the calls (libm's, not
 * inlined without -ffinite-math-only): a NaN x gives lo, as fmax's. */
static inline double clamp(double x, double lo, double hi)
{
  x = x > lo ? x : lo;
  return x < hi ? x : hi;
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
  for (int it = 0; it < RTS_LOCAL_ITERS; it++) {
    energies(u, st, z, n, q, s, qw);
    for (int j = 0; j < Z; j++) {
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
        k = k < RTS_QW_DEAD && k > 1.0 / RTS_QW_DEAD ? 1.0 : k;
        k = clamp(k, 1.0 / RTS_QW_STEP, RTS_QW_STEP);
        qw[f * Z + j] = clamp(qw[f * Z + j] * k, 1.0 / RTS_QW_LIM, RTS_QW_LIM);
      }
    }
  }
  free(u), free(cs), free(st);
  return 1;
}
