/* rts_loglik.c — the scalar Kalman filters of the joint-space RTS
 * kinematics' likelihood search (rts_noise.c): for each lane (coordinate j,
 * λ) one coordinate's filter in Taylor units over the frames, its profiled
 * log-likelihood −½ (n log ŝ + Σ log S_k) and ŝ = mean of ν_k²/S_k (the
 * model and the criterion: rts_noise.c's header), several lanes in one
 * pass. Split from rts_noise.c (issue 9, 2026-12-18) with no change to the
 * code: the same bits.
 *
 * Pipeline position: inside rts_ml_noise, once per pass of its grid and
 * of its parabolic steps.
 */
#include "rts_internal.h"
#include "rts_taylor.h"

#include <math.h>

/* The scalar filter for G ≤ RTS_NG values of λ at once (one pass over the
 * frames; the innermost loops run over the λ values); writes each one's
 * profiled log-likelihood ll[g] (−HUGE_VAL when it fails) and ŝ s[g],
 * each value's arithmetic the same as alone (the same bits). On a 10 s
 * trial one value alone costs 0.31 M instructions; G values at once go as
 * SSE2 pairs: measured 2026-12-17 (instructions per value; CPU for the 7
 * coordinates' searches, bench-rts-speed): 2 at a time 0.16 M, 1.43 ms;
 * 4 at a time 0.15 M, 1.18 ms; 6 at a time 2.0 ms (registers spilled).
 * So the grid's 12 go 4 at a time (RTS_GRID_G), and the parabolic steps,
 * one after the other for a coordinate, go 4 coordinates at a time (each
 * lane its own coordinate), then 2, then 1. Every pass goes through
 * loglik_lanes, also compiled for AVX2 (RTS_AVX2: the 4 lanes one
 * register, the same bits): measured 2026-12-18, bench-rts-speed 8 pairs,
 * the search 0.649 → 0.502 ms (median), 8.08 → 4.93 M instructions per
 * 10 s trial. 8 lanes at a time (two coordinates' grid passes side by
 * side, or the parabolic steps' 7 in one pass) were slower with AVX2 too
 * (0.63 and 0.56 ms: registers spilled). */
enum { RTS_NG = RTS_LANES };

/* G ≤ RTS_NG values; always inlined, so that each caller's constant G
 * gives loops of known length. */
static RTS_ALWAYS_INLINE void filter_loglik(double *ll, double *s, const RtsMeas *z, size_t n,
                                            const int *jl, const double *lambda, double p0,
                                            const int G, const int one)
{
  enum { B = RTS_B };
  RtsTaylorModel tm; /* the state in Taylor units (rts_taylor.h) */
  rts_taylor_model(&tm);
  double x[B][RTS_NG] = {{0}}, P[B][B][RTS_NG] = {{{0}}}, sum_log[RTS_NG] = {0},
         sum_q[RTS_NG] = {0}, prod[RTS_NG], lq[B][B][RTS_NG];
  double ok[RTS_NG]; /* 1 while every S was > 0 (a double, so that the lanes go as one) */
  long n_meas = 0, n_used = 0;
  for (int g = 0; g < G; g++)
    prod[g] = ok[g] = 1.0;
  for (int a = 0; a < B; a++) /* λ Q1, the same every frame */
    for (int c = a; c < B; c++)
      for (int g = 0; g < G; g++)
        lq[a][c][g] = lambda[g] * tm.q1[a][c];
  for (size_t f = 0; f < n; f++) {
    if (n_meas) { /* x = F x, P = F P Fᵀ + λ Q1 (P: its upper triangle only, P[i][c], i ≤ c) */
      rts_pascal_predict(x, P, lambda, tm.q1, lq, G);
    }
    if (!z[f].have)
      continue;
    double r[RTS_NG], zz[RTS_NG];
    for (int g = 0; g < G; g++) {
      int j = one ? jl[0] : jl[g]; /* one: every lane's coordinate jl[0] (a load, then a broadcast) */
      r[g] = z[f].r[j * RTS_NZ + j], zz[g] = z[f].z[j];
    }
    if (!n_meas) {
      for (int a = 0; a < B; a++)
        for (int g = 0; g < G; g++) {
          x[a][g] = a ? 0.0 : zz[g];
          for (int c = 0; c < B; c++)
            P[a][c][g] = a != c ? 0.0 : a ? p0 / (rts_fact(a) * rts_fact(a)) : r[g];
        }
      n_meas = 1;
      continue;
    }
    double nu[RTS_NG], inv[RTS_NG];
    for (int g = 0; g < G; g++) {
      double S = P[0][0][g] + r[g];
      ok[g] = S > 0.0 ? ok[g] : 0.0;
      S = S > 0.0 ? S : 1.0;
      nu[g] = zz[g] - x[0][g];
      inv[g] = 1.0 / S;
      if (n_meas >= B) {
        /* Σ log S as the log of products, 8 at a time (S stays within
         * 1e-30..1e30 of 1 here). */
        prod[g] *= S;
        sum_q[g] += nu[g] * nu[g] * inv[g];
      }
    }
    if (n_meas >= B && ++n_used % 8 == 0)
      for (int g = 0; g < G; g++) {
        sum_log[g] += log(prod[g]);
        prod[g] = 1.0;
      }
    double k[B][RTS_NG], p0r[B][RTS_NG];
    RTS_UNROLL
    for (int a = 0; a < B; a++)
      for (int g = 0; g < G; g++)
        k[a][g] = P[0][a][g] * inv[g], p0r[a][g] = P[0][a][g];
    RTS_UNROLL
    for (int a = 0; a < B; a++) {
      for (int g = 0; g < G; g++)
        x[a][g] += k[a][g] * nu[g];
      RTS_UNROLL
      for (int c = a; c < B; c++)
        for (int g = 0; g < G; g++)
          P[a][c][g] = P[a][c][g] - k[a][g] * p0r[c][g];
    }
    n_meas++;
  }
  for (int g = 0; g < G; g++) {
    sum_log[g] += log(prod[g]);
    if (ok[g] != 1.0 || n_used < 1 || !(sum_q[g] > 0.0)) {
      s[g] = 0.0;
      ll[g] = -HUGE_VAL;
      continue;
    }
    s[g] = sum_q[g] / (double)n_used;
    ll[g] = -0.5 * ((double)n_used * log(s[g]) + sum_log[g]);
  }
}

/* ll and ŝ of the lanes' (coordinate jl[g], λ lam[g]) for m lanes, 4 at a
 * time, then 2, then 1; 3 left (the parabolic steps' 7 coordinates) go as
 * 4, the 4th lane a copy of the 3rd, whose results are dropped: the lanes'
 * arithmetic is independent, so the same bits in one pass for two (issue
 * 9, 2026-12-18: 2 of 19 passes per 10 s trial, 4.75 → 4.45 M). */
static RTS_ALWAYS_INLINE void loglik_lanes_body(double *ll, double *sv, const RtsMeas *z,
                                                size_t n, const int *jl, const double *lam,
                                                int m, double p0)
{
  int g = 0;
  for (; g + 3 < m; g += 4) {
    if (jl[g + 1] == jl[g] && jl[g + 2] == jl[g] && jl[g + 3] == jl[g]) /* the grid's passes */
      filter_loglik(ll + g, sv + g, z, n, jl + g, lam + g, p0, 4, 1);
    else
      filter_loglik(ll + g, sv + g, z, n, jl + g, lam + g, p0, 4, 0);
  }
  if (m - g == 3) {
    int j4[4] = {jl[g], jl[g + 1], jl[g + 2], jl[g + 2]};
    double l4[4] = {lam[g], lam[g + 1], lam[g + 2], lam[g + 2]}, ll4[4], sv4[4];
    filter_loglik(ll4, sv4, z, n, j4, l4, p0, 4, 0);
    for (int k = 0; k < 3; k++)
      ll[g + k] = ll4[k], sv[g + k] = sv4[k];
    return;
  }
  for (; g + 1 < m; g += 2)
    filter_loglik(ll + g, sv + g, z, n, jl + g, lam + g, p0, 2, 0);
  if (g < m)
    filter_loglik(ll + g, sv + g, z, n, jl + g, lam + g, p0, 1, 1);
}

#if RTS_AVX2
RTS_TARGET_AVX2 static void loglik_lanes_avx2(double *ll, double *sv, const RtsMeas *z, size_t n,
                                              const int *jl, const double *lam, int m, double p0)
{
  loglik_lanes_body(ll, sv, z, n, jl, lam, m, p0);
}
#endif

void rts_loglik_lanes(double *ll, double *sv, const RtsMeas *z, size_t n, const int *jl,
                      const double *lam, int m, double p0)
{
#if RTS_AVX2
  if (rts_avx2()) {
    loglik_lanes_avx2(ll, sv, z, n, jl, lam, m, p0);
    return;
  }
#endif
  loglik_lanes_body(ll, sv, z, n, jl, lam, m, p0);
}
