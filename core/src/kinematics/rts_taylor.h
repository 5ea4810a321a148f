/* rts_taylor.h — private: the joint-space RTS kinematics' process model
 * in Taylor units, shared by the coupled filter (rts_filter.h) and the
 * per-coordinate scalar filters of the likelihood search (rts_loglik.c) and
 * the varying process noise (rts_local_noise.c). Not installed.
 */
#ifndef ARMDYN_RTS_TAYLOR_H
#define ARMDYN_RTS_TAYLOR_H

#include "rts_internal.h"

#include "armdyn/simd.h"

/* Units: the filter's state is the Taylor coefficients of each coordinate
 * over one frame interval, x_a = z^(a) dt^a / a! (RTS_B of them), not
 * rts_model's scaled derivatives z^(a) dt^a. With D = diag(1/a!), F
 * becomes D F D⁻¹, the Pascal matrix (F_ak = C(k, a)), whose products with
 * P the prediction does with additions only (rts_filter_step.c's f_rows;
 * x⁻ = F x, F x̂ and Fᵀ λ too since the fifth round: rts_pascal_shift and
 * rts_pascal_shift_t below), Q1 becomes D Q1 D and the
 * start's rate variances RTS_P0_RATE / a!²; rts_filter.c converts the
 * smoothed states back. The same model: the results differ by rounding
 * only (bench-rts-check --compare: README, "Speed, fourth round"). The
 * scalar filters of rts_loglik.c and rts_local_noise.c use the same units
 * since the fifth round (rts_pascal_predict below). */
static inline double rts_fact(int a) /* a! */
{
  double f = 1.0;
  for (int i = 2; i <= a; i++)
    f *= i;
  return f;
}

/* The process model in those units, built in one place (rts_taylor_model)
 * for the forward step and the backward pass alike. */
typedef struct {
  double F[RTS_B][RTS_B];  /* D F D⁻¹: F_ak = C(k, a), exact in double; the filters apply it
                              by the shifts below (test_rts_taylor: the same matrix) */
  double q1[RTS_B][RTS_B]; /* D Q1 D */
  double p0[RTS_B]; /* the start's variances of x_a, a ≥ 1: RTS_P0_RATE / a!² (p0[0] unused) */
  double fact[RTS_B]; /* a!: a state's units back from the Taylor units (rts_filter.c) */
} RtsTaylorModel;

static inline void rts_taylor_model(RtsTaylorModel *tm)
{
  double *fact = tm->fact; /* a!, as rts_fact; a table and unrolled loops, so that the
                              entries fold to constants where this is inlined */
  fact[0] = 1.0;
  RTS_UNROLL_ALL
  for (int i = 1; i < RTS_B; i++)
    fact[i] = fact[i - 1] * i;
  rts_model(tm->F, tm->q1);
  RTS_UNROLL_ALL
  for (int a = 0; a < RTS_B; a++) {
    RTS_UNROLL_ALL
    for (int k = 0; k < RTS_B; k++) {
      tm->F[a][k] *= fact[k] / fact[a];
      tm->q1[a][k] /= fact[a] * fact[k];
    }
    tm->p0[a] = a ? RTS_P0_RATE / (fact[a] * fact[a]) : 0.0;
  }
}

/* Lanes of the scalar filters: each holds one (coordinate, noise level)
 * of its own; the innermost index of their x and P. */
enum { RTS_LANES = 8 };

#if defined(__GNUC__)
#define RTS_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define RTS_ALWAYS_INLINE inline
#endif

/* RTS_AVX2: the scalar filters' lanes (4 doubles, one register; the
 * likelihood's and the varying noise's), the coupled filter's prediction
 * and update, the fits and the output stage also compiled
 * for AVX2 (RTS_TARGET_AVX2, without FMA: the same bits), chosen at run
 * time by rts_avx2(): common's probe (armdyn/simd.h), shared with eq. 30
 * (issue 9, README "Speed, sixth round"). rts_avx2_allow(0) is for the
 * tests (core-motion-rts_simd): the SSE2 versions on an AVX2 machine. */
#define RTS_AVX2 AD_AVX2
#if AD_AVX2
#define RTS_TARGET_AVX2 AD_TARGET_AVX2
#endif

static inline int rts_avx2(void)
{
  return ad_avx2();
}

static inline void rts_avx2_allow(int allow)
{
  ad_avx2_allow(allow);
}

/* The scalar filters' prediction in Taylor units, for G ≤ RTS_LANES
 * lanes: x ← F x and P ← F P Fᵀ + q_g Q1 (q1: rts_taylor_model's; or
 * lq[a][c][g] = q_g Q1_ac when given, the same every frame) on P's upper
 * triangle (P[a][c], a ≤ c), F the upper Pascal matrix (F_ak = C(k, a)), by the
 * Ruffini–Horner shift (v_a += v_{a+1} for a from RTS_B − 2 down to i,
 * i = 0 … RTS_B − 2), additions only:
 *  - x: the shift, 10 additions;
 *  - A = F P, A's upper triangle (all the next step reads): column k of
 *    P (its lower part from the upper by symmetry) shifted; rows a ≤ k
 *    are final after the passes i ≤ k, so the later passes are left out
 *    (40 additions instead of 50);
 *  - P = A Fᵀ, the upper triangle: row a of A shifted, entries c ≥ a only
 *    (they read entries ≥ c only; 30 additions).
 * In rts_model's units the same F P Fᵀ took 60 products with F's
 * entries, 24 of them by 1. Issue 9, 2026-12-18 (README, "Speed, fifth
 * round"): per 10 s trial the likelihood search 9.67 → 8.08 M
 * instructions (with lq, λ Q1 formed once), the varying noise 5.65 →
 * 5.41 M; bench-rts-check within 1.5e-9 of each block's largest value,
 * bench-kinematics-matrix's output the same. Always inlined, so that G is
 * a constant. */
static RTS_ALWAYS_INLINE void rts_pascal_predict(double x[RTS_B][RTS_LANES],
                                                 double P[RTS_B][RTS_B][RTS_LANES],
                                                 const double q[RTS_LANES],
                                                 double q1[RTS_B][RTS_B],
                                                 double lq[RTS_B][RTS_B][RTS_LANES], const int G)
{
  RTS_UNROLL
  for (int i = 0; i < RTS_B - 1; i++)
    RTS_UNROLL
    for (int a = RTS_B - 2; a >= i; a--)
      for (int g = 0; g < G; g++)
        x[a][g] += x[a + 1][g];
  double A[RTS_B][RTS_B][RTS_LANES];
  RTS_UNROLL
  for (int k = 0; k < RTS_B; k++) {
    double v[RTS_B][RTS_LANES];
    RTS_UNROLL
    for (int a = 0; a < RTS_B; a++)
      for (int g = 0; g < G; g++)
        v[a][g] = a <= k ? P[a][k][g] : P[k][a][g];
    RTS_UNROLL
    for (int i = 0; i <= (k < RTS_B - 2 ? k : RTS_B - 2); i++)
      RTS_UNROLL
      for (int a = RTS_B - 2; a >= i; a--)
        for (int g = 0; g < G; g++)
          v[a][g] += v[a + 1][g];
    RTS_UNROLL
    for (int a = 0; a <= k; a++)
      for (int g = 0; g < G; g++)
        A[a][k][g] = v[a][g];
  }
  RTS_UNROLL
  for (int a = 0; a < RTS_B; a++) {
    double v[RTS_B][RTS_LANES];
    RTS_UNROLL
    for (int c = a; c < RTS_B; c++)
      for (int g = 0; g < G; g++)
        v[c][g] = A[a][c][g];
    RTS_UNROLL
    for (int i = 0; i < RTS_B - 1; i++)
      RTS_UNROLL
      for (int c = RTS_B - 2; c >= (i > a ? i : a); c--)
        for (int g = 0; g < G; g++)
          v[c][g] += v[c + 1][g];
    RTS_UNROLL
    for (int c = a; c < RTS_B; c++)
      for (int g = 0; g < G; g++)
        P[a][c][g] = v[c][g] + (lq ? lq[a][c][g] : q[g] * q1[a][c]);
  }
}

/* λ ← Fᵀ λ for G lanes (the backward pass's adjoint in Taylor units, the
 * dual of x's D: λ_a = λ'_a a!): the shift's steps transposed in the
 * reverse order (λ_{a+1} += λ_a for a from i up to RTS_B − 2, i = RTS_B
 * − 2 down to 0), 10 additions. */
static RTS_ALWAYS_INLINE void rts_pascal_adjoint(double lam[RTS_B][RTS_LANES], const int G)
{
  RTS_UNROLL
  for (int i = RTS_B - 2; i >= 0; i--)
    RTS_UNROLL
    for (int a = i; a <= RTS_B - 2; a++)
      for (int g = 0; g < G; g++)
        lam[a + 1][g] += lam[a][g];
}

/* The same two on one coordinate's RTS_B values (the coupled filter's
 * layout): v ← F v (the shift) and v ← Fᵀ v (its steps transposed in the
 * reverse order), 10 additions each. */
static inline void rts_pascal_shift(double v[RTS_B])
{
  RTS_UNROLL
  for (int i = 0; i < RTS_B - 1; i++)
    RTS_UNROLL
    for (int a = RTS_B - 2; a >= i; a--)
      v[a] += v[a + 1];
}

static inline void rts_pascal_shift_t(double v[RTS_B])
{
  RTS_UNROLL
  for (int i = RTS_B - 2; i >= 0; i--)
    RTS_UNROLL
    for (int a = i; a <= RTS_B - 2; a++)
      v[a + 1] += v[a];
}

#endif
