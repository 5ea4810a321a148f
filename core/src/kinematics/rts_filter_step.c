/* rts_filter_step.c — one frame of the coupled forward Kalman filter of
 * the joint-space RTS kinematics (rts_filter.c runs it over the trial and
 * back): the prediction and the update.
 *
 * Pipeline position: rts_smoother.c step 3, inside rts_filter.c.
 *
 * State (35): per coordinate j its RTS_B Taylor coefficients over one
 * frame interval (rts_filter.h), stored coordinate by coordinate (index
 * j·RTS_B + a), so that F acts on 5 × 5 blocks of P and the measurement
 * rows of P are rows j·RTS_B.
 *   prediction  x⁻ = F x,  P⁻ = F P Fᵀ + Q  (Särkkä 2013, Th. 4.2)
 *   update      S = H P⁻ Hᵀ + R = L Lᵀ (Cholesky),  W = L⁻¹ H P⁻,
 *               e = L⁻¹ (z − H x⁻),  x = x⁻ + Wᵀ e,  P = P⁻ − Wᵀ W
 * (the same as K = P⁻ Hᵀ S⁻¹, x = x⁻ + K ν, P = P⁻ − K S Kᵀ, with half the
 * work: W is 7 × 35 and P − WᵀW is a symmetric rank-7 update).
 * Speed (issue 9, 2026-12-17): the rows of P and W go two doubles at a
 * time, the prediction's column step is a row step on the transposed half,
 * the update writes the upper triangle only; each the same bits as the
 * scalar loops. Fourth round (2026-12-17): the state in Taylor units
 * (rts_filter.h), so that F's products are additions (f_rows; 2.5 M
 * instructions less on a 10 s trial, results within 1.5e-9), and the
 * rank-7 update two rows at a time, W's loads shared (0.8 M; the same
 * bits). Eighth round (2026-12-18): the prediction also compiled for
 * AVX2 (its shifts and transposes four doubles at a time), its Q and the
 * update's mirror and W's rows unrolled, P − WᵀW four rows at a time in
 * the AVX2 version: with chain.c's output stage and rts_backward.h
 * 40.63 → 34.35 M instructions per 10 s trial, the same bits.
 */
#include "kin_lsq.h"
#include "rts_filter.h"
#include "rts_v2.h"

#include <string.h>

/* Four doubles at a time for the update's two long loops and the
 * prediction's shifts and transposes, in their AVX2 versions only (with
 * SSE2 they were slower than V2: the filter 1.09 → 1.34 ms,
 * bench-rts-speed); each element's arithmetic V2's, the same bits. */
#if RTS_AVX2
typedef double V4 __attribute__((vector_size(32)));
/* By pointer: a 32-byte vector by value would change the SSE2 build's ABI. */
static inline void v4_ld(V4 *v, const double *p)
{
  memcpy(v, p, sizeof *v);
}
static inline void v4_st(double *p, const V4 *v)
{
  memcpy(p, v, sizeof *v);
}
/* The 4 × 4 transposes by shuffles (GCC ≥ 12, Clang); else by V2. */
#if defined(__has_builtin)
#if __has_builtin(__builtin_shufflevector)
#define RTS_WIDE_TRANSPOSE 1
#endif
#endif
#endif
#ifndef RTS_WIDE_TRANSPOSE
#define RTS_WIDE_TRANSPOSE 0
#endif

/* One triangle of the NS × NS matrix P copied into the other, 2 × 2
 * blocks at a time (wide: 4 × 4 blocks off the diagonal, the AVX2
 * version): up: the upper into the lower, else the lower into the
 * upper. */
static RTS_ALWAYS_INLINE void transpose_half(double *P, int up, const int wide)
{
  int r0 = 0;
#if RTS_WIDE_TRANSPOSE
  for (; wide && r0 + 4 <= NS; r0 += 4) {
    double *g = P + r0 * NS + r0; /* the diagonal block */
    if (up) {
      RTS_UNROLL
      for (int a = 0; a < 4; a++)
        RTS_UNROLL
        for (int c = a + 1; c < 4; c++)
          g[c * NS + a] = g[a * NS + c];
    } else {
      RTS_UNROLL
      for (int a = 0; a < 4; a++)
        RTS_UNROLL
        for (int c = a + 1; c < 4; c++)
          g[a * NS + c] = g[c * NS + a];
    }
    _Static_assert(NS % 4 == 0, "the wide transpose takes 4 columns at a time");
    for (int c = r0 + 4; c < NS; c += 4) {
      double *u = P + r0 * NS + c, *l = P + c * NS + r0, *from = up ? u : l, *to = up ? l : u;
      V4 a, b, d, e;
      v4_ld(&a, from), v4_ld(&b, from + NS), v4_ld(&d, from + 2 * NS), v4_ld(&e, from + 3 * NS);
      /* (a0 b0 a2 b2), (a1 b1 a3 b3), the same of d and e, then their halves */
      V4 ab0 = __builtin_shufflevector(a, b, 0, 4, 2, 6);
      V4 ab1 = __builtin_shufflevector(a, b, 1, 5, 3, 7);
      V4 de0 = __builtin_shufflevector(d, e, 0, 4, 2, 6);
      V4 de1 = __builtin_shufflevector(d, e, 1, 5, 3, 7);
      V4 t0 = __builtin_shufflevector(ab0, de0, 0, 1, 4, 5);
      V4 t1 = __builtin_shufflevector(ab1, de1, 0, 1, 4, 5);
      V4 t2 = __builtin_shufflevector(ab0, de0, 2, 3, 6, 7);
      V4 t3 = __builtin_shufflevector(ab1, de1, 2, 3, 6, 7);
      v4_st(to, &t0), v4_st(to + NS, &t1), v4_st(to + 2 * NS, &t2), v4_st(to + 3 * NS, &t3);
    }
  }
#endif
  (void)wide;
  for (int r = r0; r < NS; r += 2) {
    double *d = P + r * NS + r;
    if (up) {
      d[NS] = d[1];
      for (int c = r + 2; c < NS; c += 2) {
        double *u = P + r * NS + c, *l = P + c * NS + r;
        V2 a = v2_ld(u), b = v2_ld(u + NS);
        v2_st(l, v2_lo(a, b));
        v2_st(l + NS, v2_hi(a, b));
      }
    } else {
      d[1] = d[NS];
      for (int c = r + 2; c < NS; c += 2) {
        double *u = P + r * NS + c, *l = P + c * NS + r;
        V2 a = v2_ld(l), b = v2_ld(l + NS);
        v2_st(u, v2_lo(a, b));
        v2_st(u + NS, v2_hi(a, b));
      }
    }
  }
}

/* F times the B rows of one coordinate's block pb (row stride NS), columns
 * c0 up to c1 (not included; c0 even), two at a time. In the filter's
 * Taylor units (rts_filter.h) F is the upper Pascal matrix, F_ak = C(k, a):
 * the shift of a polynomial's coefficients from t to t + 1, which the
 * Ruffini–Horner scheme computes with B(B − 1)/2 additions and no
 * product (x_a += x_{a+1} for a from B − 2 down to i, i = 0 … B − 2). */
static RTS_ALWAYS_INLINE void f_rows(double *pb, int c0, int c1, const int wide)
{
  int c = c0;
#if RTS_AVX2
  for (; wide && c + 4 <= ((c1 + 1) & ~1); c += 4) { /* the columns V2 would do */
    V4 v[B];
    RTS_UNROLL
    for (int a = 0; a < B; a++)
      v4_ld(&v[a], pb + a * NS + c);
    RTS_UNROLL
    for (int i = 0; i < B - 1; i++)
      RTS_UNROLL
      for (int a = B - 2; a >= i; a--)
        v[a] = v[a] + v[a + 1];
    RTS_UNROLL
    for (int a = 0; a < B - 1; a++)
      v4_st(pb + a * NS + c, &v[a]);
  }
#endif
  (void)wide;
  for (; c < c1; c += 2) {
    V2 v[B];
    RTS_UNROLL
    for (int a = 0; a < B; a++)
      v[a] = v2_ld(pb + a * NS + c);
    RTS_UNROLL
    for (int i = 0; i < B - 1; i++)
      RTS_UNROLL
      for (int a = B - 2; a >= i; a--)
        v[a] = v2_add(v[a], v[a + 1]);
    RTS_UNROLL
    for (int a = 0; a < B - 1; a++)
      v2_st(pb + a * NS + c, v[a]);
  }
}

/* x⁻ = F x, P⁻ = F P Fᵀ + Q, F block-diagonal (one B × B block per
 * coordinate), every entry in rts_fmf's order (first the rows, A = F P,
 * then the columns, A Fᵀ), each step on whole rows two columns at a time:
 *  1. A = F P on the rows of coordinate j, from the first column of
 *     block j on (rts_fmf's blocks (j, l ≥ j));
 *  2. A's upper triangle transposed into the lower: T = Aᵀ there;
 *  3. F T on the rows of each block l, the columns up to its diagonal in
 *     block l: entry (l B + c, r) is then A's row r times Fᵀ's column c, which
 *     is rts_fmf's entry (r, l B + c);
 *  4. Q added, and the lower triangle mirrored.
 * tm: rts_taylor_model's Q1; F (the Pascal matrix) applied to x by
 * rts_pascal_shift, to P by f_rows (the same shift, two columns at a
 * time; wide: four, the AVX2 version predict_avx2). */
static RTS_ALWAYS_INLINE void predict_body(FilterState *fs, const RtsTaylorModel *tm,
                                           const double q[Z], const int wide)
{
  double *x = fs->x, *P = fs->P;
  for (int j = 0; j < Z; j++)
    rts_pascal_shift(x + j * B);
  for (int j = 0; j < Z; j++) /* 1 */
    f_rows(P + j * B * NS, (j * B) & ~1, NS, wide);
  transpose_half(P, 1, wide); /* 2 */
  for (int l = 0; l < Z; l++) { /* 3 */
    double *pl = P + l * B * NS;
    f_rows(pl, 0, l * B + B - 1, wide); /* rows a < B − 1 need columns ≤ l B + a */
    RTS_UNROLL
    for (int c = 0; c < B; c++) /* 4 */
      RTS_UNROLL
      for (int a = 0; a <= c; a++)
        pl[c * NS + l * B + a] += q[l] * tm->q1[a][c];
  }
  transpose_half(P, 0, wide);
}

#if RTS_AVX2
RTS_TARGET_AVX2 static void predict_avx2(FilterState *fs, const RtsTaylorModel *tm,
                                         const double q[Z])
{
  predict_body(fs, tm, q, 1);
}
#endif

/* predict_body, its AVX2 version where the CPU has it (issue 9, eighth
 * round: README, "Speed, eighth round"). */
static void predict(FilterState *fs, const RtsTaylorModel *tm, const double q[Z])
{
#if RTS_AVX2
  if (rts_avx2()) {
    predict_avx2(fs, tm, q);
    return;
  }
#endif
  predict_body(fs, tm, q, 0);
}

/* The update of fs with z (covariance R); writes st's w, l, e. 0 when S
 * is not positive definite (no update). wide: V4 where it fits (the
 * AVX2 version, update_avx2). */
static RTS_ALWAYS_INLINE int update_body(FilterState *fs, FrameStore *st, const double z[Z],
                                         const double R[Z * Z], const int wide)
{
  double *x = fs->x, *P = fs->P, *w = st->w, *l = st->l, *e = st->e;
  RTS_UNROLL
  for (int i = 0; i < Z; i++)
    RTS_UNROLL
    for (int c = 0; c <= i; c++)
      l[i * Z + c] = P[i * B * NS + c * B] + R[i * Z + c];
  if (!chol7(l))
    return 0;
  RTS_UNROLL
  for (int i = 0; i < Z; i++) { /* W = L⁻¹ H P⁻, e = L⁻¹ ν */
    const double *pr = P + i * B * NS;
    double s = z[i] - x[i * B];
    for (int k = 0; k < i; k++)
      s -= l[i * Z + k] * e[k];
    e[i] = s * l[i * Z + i];
    int c = 0;
#if RTS_AVX2
    V4 li[Z]; /* L's row i, each entry in all four lanes (once, not at every c) */
    RTS_UNROLL
    for (int k = 0; k <= i; k++) {
      double v = l[i * Z + k];
      li[k] = (V4){v, v, v, v};
    }
    for (; wide && c + 4 <= NS; c += 4) {
      V4 v, u;
      v4_ld(&v, pr + c);
      RTS_UNROLL
      for (int k = 0; k < i; k++) {
        v4_ld(&u, w + k * NS + c);
        v = v - li[k] * u;
      }
      v = v * li[i];
      v4_st(w + i * NS + c, &v);
    }
#endif
    for (; c < NS; c += 2) {
      V2 v = v2_ld(pr + c);
      RTS_UNROLL
      for (int k = 0; k < i; k++)
        v = v2_msub(v, l[i * Z + k], v2_ld(w + k * NS + c));
      v2_st(w + i * NS + c, v2_scale(v, l[i * Z + i]));
    }
  }
  for (int r = 0; r < NS; r += 2) { /* x += Wᵀ e */
    V2 dx = v2_zero();
    RTS_UNROLL
    for (int k = 0; k < Z; k++)
      dx = v2_madd(dx, e[k], v2_ld(w + k * NS + r));
    v2_st(x + r, v2_add(v2_ld(x + r), dx));
  }
  /* P −= WᵀW: the upper triangle (from the even column at or before the
   * diagonal), then the lower halves of the diagonal blocks, all the next
   * prediction reads. */
  int r = 0;
#if RTS_AVX2
  /* Wide: rows r … r + 3 share W's loads, from column r (the entries left of
   * the diagonal that rows r + 2 and r + 3 get are below it, where the next
   * prediction reads nothing). */
  for (; wide && r + 4 <= NS; r += 4) {
    V4 wr[4][Z]; /* W's entries of rows r … r + 3, each in all four lanes */
    RTS_UNROLL
    for (int k = 0; k < Z; k++)
      RTS_UNROLL
      for (int i = 0; i < 4; i++) {
        double v = w[k * NS + r + i];
        wr[i][k] = (V4){v, v, v, v};
      }
    _Static_assert(NS % 4 == 0, "P - W'W takes 4 columns at a time");
    for (int c = r; c < NS; c += 4) {
      V4 s4[4] = {{0.0, 0.0, 0.0, 0.0}}; /* all four 0 */
      RTS_UNROLL
      for (int k = 0; k < Z; k++) {
        V4 v;
        v4_ld(&v, w + k * NS + c);
        RTS_UNROLL
        for (int i = 0; i < 4; i++)
          s4[i] = s4[i] + wr[i][k] * v;
      }
      RTS_UNROLL
      for (int i = 0; i < 4; i++) {
        V4 a4;
        v4_ld(&a4, P + (r + i) * NS + c);
        a4 = a4 - s4[i];
        v4_st(P + (r + i) * NS + c, &a4);
      }
    }
  }
#endif
  for (; r < N; r += 2) { /* rows r and r + 1 share W's loads */
    double w0[Z], w1[Z], *p0 = P + r * NS, *p1 = p0 + NS;
    for (int k = 0; k < Z; k++)
      w0[k] = w[k * NS + r], w1[k] = w[k * NS + r + 1]; /* W's padding column is 0 */
    for (int c = r; c < NS; c += 2) {
      V2 s0 = v2_zero(), s1 = v2_zero();
      RTS_UNROLL
      for (int k = 0; k < Z; k++) {
        V2 v = v2_ld(w + k * NS + c);
        s0 = v2_madd(s0, w0[k], v);
        s1 = v2_madd(s1, w1[k], v);
      }
      v2_st(p0 + c, v2_sub(v2_ld(p0 + c), s0));
      v2_st(p1 + c, v2_sub(v2_ld(p1 + c), s1));
    }
  }
  for (int j = 0; j < Z; j++)
    RTS_UNROLL
    for (int a = 1; a < B; a++)
      RTS_UNROLL
      for (int c = 0; c < a; c++)
        P[(j * B + a) * NS + j * B + c] = P[(j * B + c) * NS + j * B + a];
  return 1;
}

#if RTS_AVX2
RTS_TARGET_AVX2 static int update_avx2(FilterState *fs, FrameStore *st, const double z[Z],
                                       const double R[Z * Z])
{
  return update_body(fs, st, z, R, 1);
}
#endif

/* update_body, its AVX2 version where the CPU has it (issue 9,
 * 2026-12-18: the filter 1.13 → 0.98 ms, bench-rts-speed; README, "Speed,
 * sixth round"). */
static int update(FilterState *fs, FrameStore *st, const double z[Z], const double R[Z * Z])
{
#if RTS_AVX2
  if (rts_avx2())
    return update_avx2(fs, st, z, R);
#endif
  return update_body(fs, st, z, R, 0);
}

int rts_filter_frame(FilterState *fs, FrameStore *st, Anchor *an, const RtsMeas *zf,
                     const double q[Z], const double ssc[Z * Z], const RtsTaylorModel *tm)
{
  double R[Z * Z];
  int start = 0;
  st->upd = 0;
  if (fs->started)
    predict(fs, tm, q);
  if (zf->have) {
    RTS_UNROLL_ALL
    for (int i = 0; i < Z * Z; i++)
      R[i] = ssc[i] * zf->r[i];
    if (!fs->started) {
      memset(fs->x, 0, sizeof fs->x);
      memset(fs->P, 0, sizeof fs->P);
      for (int i = 0; i < Z; i++) {
        fs->x[i * B] = zf->z[i];
        for (int c = 0; c < Z; c++)
          fs->P[i * B * NS + c * B] = R[i * Z + c];
        for (int a = 1; a < B; a++) /* RTS_P0_RATE in Taylor units */
          fs->P[(i * B + a) * NS + i * B + a] = tm->p0[a];
      }
      fs->started = start = 1;
    }
  }
  if (!fs->started)
    return 0;
  if (an) {
    memcpy(an->xp, fs->x, sizeof an->xp);
    for (int i = 0; i < N; i++)
      memcpy(an->pp + rts_pk(i, 0), fs->P + i * NS, sizeof(double) * (size_t)(i + 1));
  }
  if (start)
    return 1;
  if (zf->have && update(fs, st, zf->z, R))
    return st->upd = 1;
  return 0;
}
