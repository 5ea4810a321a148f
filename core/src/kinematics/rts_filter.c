/* rts_filter.c — the coupled forward Kalman filter and the backward
 * (Bryson–Frazier) pass of the joint-space RTS kinematics (rts_smoother.c
 * steps 3 and 4), in bounded memory.
 *
 * Pipeline position: after the per-frame pseudo-measurements
 * (rts_measure.c) and the process noise (rts_noise.c); its smoothed
 * states go to the output stage (rts_smoother.c step 5).
 *
 * State (35): per coordinate j its RTS_B scaled derivatives, stored
 * coordinate by coordinate (index j·RTS_B + a), so that F acts on 5 × 5
 * blocks of P and the measurement rows of P are rows j·RTS_B.
 *   prediction  x⁻ = F x,  P⁻ = F P Fᵀ + Q  (Särkkä 2013, Th. 4.2)
 *   update      S = H P⁻ Hᵀ + R = L Lᵀ (Cholesky),  W = L⁻¹ H P⁻,
 *               e = L⁻¹ (z − H x⁻),  x = x⁻ + Wᵀ e,  P = P⁻ − Wᵀ W
 * (the same as K = P⁻ Hᵀ S⁻¹, x = x⁻ + K ν, P = P⁻ − K S Kᵀ, with half the
 * work: W is 7 × 35 and P − WᵀW is a symmetric rank-7 update).
 * Backward pass (Bierman 1973, Int. J. Control 18:65; the RTS means of
 * Rauch, Tung & Striebel 1965 without a solve with P⁻): the adjoint λ (0
 * after the last frame),
 *   λ̃_k = λ_k − Hᵀ L⁻ᵀ (W λ_k − e)   (at an update; K_kᵀλ − S⁻¹ν = L⁻ᵀ(Wλ − e)),
 *   λ_{k−1} = Fᵀ λ̃_k,   x̂_k = x⁻_k + P⁻_k λ̃_k at every RTS_ANCHOR-th frame,
 *   x̂_{k+1} = F x̂_k + Q λ̃_{k+1} between them (below).
 * Memory: the backward pass needs each frame's W, L, e and λ̃ (2.7 kB)
 * and each anchor's x⁻ and P⁻ (5.3 kB): 4 kB a frame. Trials longer than
 * RTS_SEG frames (rts_internal.h) are done in segments: the forward pass
 * keeps only the filter's state at each segment's start (10 kB), and the
 * backward pass runs the filter again over one segment at a time from
 * there — the same operations on the same numbers, so the same results to
 * the bit, for a second forward pass's time; memory stays below 4.2 MB +
 * 10 kB per RTS_SEG frames (a 10 min trial at 60 Hz: 4.6 MB).
 * Speed (issue 9, 2026-12-17): the rows of P and W go two doubles at a
 * time, the prediction's column step is a row step on the transposed half,
 * the update writes the upper triangle only; each the same bits as the
 * scalar loops; the anchors change the results by ≤ 4.4e-10 relative.
 */
#include "kin_lsq.h"
#include "rts_internal.h"
#include "rts_v2.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* NS: P's and W's row stride, N rounded up to even, so that their rows go
 * two doubles at a time (the padding column stays 0). */
enum { N = RTS_NX, Z = RTS_NZ, B = RTS_B, NP = N * (N + 1) / 2, NS = (N + 1) & ~1 };

/* What the backward pass needs of one frame. */
typedef struct {
  double w[Z * NS]; /* W = L⁻¹ H P⁻ (row stride NS) */
  double l[Z * Z];  /* L (chol7: reciprocal diagonal) */
  double e[Z];      /* L⁻¹ ν */
  double lt[N];     /* λ̃ (the backward pass's) */
  int upd;          /* 1: updated with a measurement */
} FrameStore;

/* x⁻ and P⁻ of an anchor frame (RTS_ANCHOR). */
typedef struct {
  double xp[N];  /* x⁻ (at the first measured frame: the start) */
  double pp[NP]; /* P⁻, lower triangle packed by rows */
} Anchor;

/* Anchors: every RTS_ANCHOR-th frame, and the first measured frame (its
 * own slot). Between anchors x̂_{k+1} = F x̂_k + Q λ̃_{k+1} (from x̂_k =
 * x_k + P_k Fᵀ λ̃_{k+1} and F P_k Fᵀ = P⁻_{k+1} − Q), which needs no P⁻.
 * Rounding errors grow along it with F's Jordan block, so the distance is
 * short. Measured (bench-rts-check --compare against x⁻ + P⁻ λ̃ in every
 * frame, largest relative difference of any output): 3.6e-10 at 2,
 * 4.4e-10 at 4, 1.4e-9 at 8, 2.4e-8 at 32; against test_rts_filter's dense
 * textbook smoother both forms are within 1e-9 of 0.6. 4 keeps 1e-9 and
 * saves 3/4 of the P⁻ stores and products (3.0 of 3.7 M instructions on a
 * 10 s trial). */
#define RTS_ANCHOR 4

/* The filter between frames: x (padded to NS), P (NS × NS, symmetric, the
 * padding row and column 0). */
typedef struct {
  double x[NS], P[NS * NS];
  int started;
} FilterState;

static inline size_t pk(int i, int c) /* packed index, c ≤ i */
{
  return (size_t)i * (size_t)(i + 1) / 2 + (size_t)c;
}

/* One triangle of the NS × NS matrix P copied into the other, 2 × 2
 * blocks at a time: up: the upper into the lower, else the lower into the
 * upper. */
static void transpose_half(double *P, int up)
{
  for (int r = 0; r < NS; r += 2) {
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

/* x⁻ = F x, P⁻ = F P Fᵀ + Q, F block-diagonal (one B × B block per
 * coordinate), every entry in rts_fmf's order (first the rows, A = F P,
 * then the columns, A Fᵀ), each step on whole rows two columns at a time:
 *  1. A = F P on the rows of coordinate j, from the first column of
 *     block j on (rts_fmf's blocks (j, l ≥ j));
 *  2. A's upper triangle transposed into the lower: T = Aᵀ there;
 *  3. F T on the rows of each block l, the columns up to its diagonal in
 *     block l: entry (l B + c, r) is then A's row r times Fᵀ's column c, which
 *     is rts_fmf's entry (r, l B + c);
 *  4. Q added, and the lower triangle mirrored. */
static void predict(FilterState *fs, double F[B][B], double q1[B][B], const double q[Z])
{
  double *x = fs->x, *P = fs->P;
  for (int j = 0; j < Z; j++)
    for (int a = 0; a < B; a++) {
      double v = x[j * B + a];
      for (int k = a + 1; k < B; k++)
        v += F[a][k] * x[j * B + k];
      x[j * B + a] = v;
    }
  for (int j = 0; j < Z; j++) { /* 1 */
    double *pj = P + j * B * NS;
    for (int c = (j * B) & ~1; c < NS; c += 2)
      RTS_UNROLL
      for (int a = 0; a < B - 1; a++) {
        V2 v = v2_ld(pj + a * NS + c);
        RTS_UNROLL
        for (int k = a + 1; k < B; k++)
          v = v2_madd(v, F[a][k], v2_ld(pj + k * NS + c));
        v2_st(pj + a * NS + c, v);
      }
  }
  transpose_half(P, 1); /* 2 */
  for (int l = 0; l < Z; l++) { /* 3 */
    double *pl = P + l * B * NS;
    for (int c = 0; c < l * B + B - 1; c += 2) /* rows a < B − 1 need columns ≤ l B + a */
      RTS_UNROLL
      for (int a = 0; a < B - 1; a++) {
        V2 v = v2_ld(pl + a * NS + c);
        RTS_UNROLL
        for (int k = a + 1; k < B; k++)
          v = v2_madd(v, F[a][k], v2_ld(pl + k * NS + c));
        v2_st(pl + a * NS + c, v);
      }
    for (int c = 0; c < B; c++) /* 4 */
      for (int a = 0; a <= c; a++)
        pl[c * NS + l * B + a] += q[l] * q1[a][c];
  }
  transpose_half(P, 0);
}

/* The update of fs with z (covariance R); writes st's w, l, e. 0 when S
 * is not positive definite (no update). */
static int update(FilterState *fs, FrameStore *st, const double z[Z], const double R[Z * Z])
{
  double *x = fs->x, *P = fs->P, *w = st->w, *l = st->l, *e = st->e;
  for (int i = 0; i < Z; i++)
    for (int c = 0; c <= i; c++)
      l[i * Z + c] = P[i * B * NS + c * B] + R[i * Z + c];
  if (!chol7(l))
    return 0;
  for (int i = 0; i < Z; i++) { /* W = L⁻¹ H P⁻, e = L⁻¹ ν */
    const double *pr = P + i * B * NS;
    double s = z[i] - x[i * B];
    for (int k = 0; k < i; k++)
      s -= l[i * Z + k] * e[k];
    e[i] = s * l[i * Z + i];
    for (int c = 0; c < NS; c += 2) {
      V2 v = v2_ld(pr + c);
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
  for (int r = 0; r < N; r++) {
    double wr[Z], *pr = P + r * NS;
    for (int k = 0; k < Z; k++)
      wr[k] = w[k * NS + r];
    for (int c = r & ~1; c < NS; c += 2) {
      V2 s = v2_zero();
      RTS_UNROLL
      for (int k = 0; k < Z; k++)
        s = v2_madd(s, wr[k], v2_ld(w + k * NS + c));
      v2_st(pr + c, v2_sub(v2_ld(pr + c), s));
    }
  }
  for (int j = 0; j < Z; j++)
    for (int a = 1; a < B; a++)
      for (int c = 0; c < a; c++)
        P[(j * B + a) * NS + j * B + c] = P[(j * B + c) * NS + j * B + a];
  return 1;
}

/* Frame f of the filter: the prediction (once started), at an anchor (an)
 * the store of x⁻ and P⁻, then the update (or the start). Returns 1 when the frame is
 * measured (the start or an update). */
static int filter_frame(FilterState *fs, FrameStore *st, Anchor *an, const RtsMeas *zf,
                        const double q[Z], const double ssc[Z * Z], double F[B][B],
                        double q1[B][B])
{
  double R[Z * Z];
  int start = 0;
  st->upd = 0;
  if (fs->started)
    predict(fs, F, q1, q);
  if (zf->have) {
    for (int i = 0; i < Z; i++)
      for (int c = 0; c < Z; c++)
        R[i * Z + c] = ssc[i * Z + c] * zf->r[i * Z + c];
    if (!fs->started) {
      memset(fs->x, 0, sizeof fs->x);
      memset(fs->P, 0, sizeof fs->P);
      for (int i = 0; i < Z; i++) {
        fs->x[i * B] = zf->z[i];
        for (int c = 0; c < Z; c++)
          fs->P[i * B * NS + c * B] = R[i * Z + c];
        for (int a = 1; a < B; a++)
          fs->P[(i * B + a) * NS + i * B + a] = RTS_P0_RATE;
      }
      fs->started = start = 1;
    }
  }
  if (!fs->started)
    return 0;
  if (an) {
    memcpy(an->xp, fs->x, sizeof an->xp);
    for (int i = 0; i < N; i++)
      memcpy(an->pp + pk(i, 0), fs->P + i * NS, sizeof(double) * (size_t)(i + 1));
  }
  if (start)
    return 1;
  if (zf->have && update(fs, st, zf->z, R))
    return st->upd = 1;
  return 0;
}

/* One backward step at frame f (step 4 above): λ becomes λ̃ (kept in
 * st->lt), then λ ← Fᵀ λ̃. */
static void backward_frame(double lam[N], FrameStore *st, double F[B][B])
{
  if (st->upd) {
    double u[Z];
    for (int k = 0; k < Z; k++) {
      double v = -st->e[k];
      for (int c = 0; c < N; c++)
        v += st->w[k * NS + c] * lam[c];
      u[k] = v;
    }
    for (int i = Z - 1; i >= 0; i--) { /* Lᵀ y = u */
      double v = u[i];
      for (int k = i + 1; k < Z; k++)
        v -= st->l[k * Z + i] * u[k];
      u[i] = v * st->l[i * Z + i];
      lam[i * B] -= u[i];
    }
  }
  memcpy(st->lt, lam, sizeof st->lt);
  double g[N];
  for (int j = 0; j < Z; j++)
    for (int a = 0; a < B; a++) {
      double s = 0.0;
      for (int k = 0; k <= a; k++)
        s += F[k][a] * lam[j * B + k];
      g[j * B + a] = s;
    }
  memcpy(lam, g, sizeof g);
}

/* x̂ at an anchor: x⁻ + P⁻ λ̃. */
static void smoothed_at_anchor(double xh[N], const Anchor *an, const double lt[N])
{
  memcpy(xh, an->xp, sizeof(double) * N);
  const double *p = an->pp;
  for (int i = 0; i < N; i++) {
    double s = 0.0;
    for (int c = 0; c < i; c++) {
      s += p[c] * lt[c];
      xh[c] += p[c] * lt[i];
    }
    xh[i] += s + p[i] * lt[i];
    p += i + 1;
  }
}

/* x̂ of the next frame from this one's: F x̂ + Q λ̃ (Q = q_j Q1 per coordinate). */
static void smoothed_next(double xh[N], const double lt[N], const double q[Z], double F[B][B],
                          double q1[B][B])
{
  for (int j = 0; j < Z; j++) {
    double *x = xh + j * B;
    const double *l = lt + j * B;
    for (int a = 0; a < B; a++) {
      double v = x[a], u = 0.0;
      for (int k = a + 1; k < B; k++)
        v += F[a][k] * x[k];
      for (int c = 0; c < B; c++)
        u += q1[a][c] * l[c];
      x[a] = v + q[j] * u;
    }
  }
}

/* Frame f's process noise: q, times qw's row f when given. */
static const double *frame_q(double buf[Z], const double q[Z], const double *qw, size_t f)
{
  if (!qw)
    return q;
  for (int j = 0; j < Z; j++)
    buf[j] = q[j] * qw[f * Z + j];
  return buf;
}

int rts_filter_smooth(double *xs, size_t *first, size_t *last, const RtsMeas *z, size_t n,
                      const double q[RTS_NZ], const double sc[RTS_NZ], size_t seg_frames)
{
  return rts_filter_smooth_tv(xs, first, last, z, n, q, NULL, sc, seg_frames);
}

int rts_filter_smooth_tv(double *xs, size_t *first, size_t *last, const RtsMeas *z, size_t n,
                         const double q[RTS_NZ], const double *qw, const double sc[RTS_NZ],
                         size_t seg_frames)
{
  double qb[Z];
  double F[B][B], q1[B][B], ssc[Z * Z];
  rts_model(F, q1);
  for (int i = 0; i < Z; i++)
    for (int c = 0; c < Z; c++)
      ssc[i * Z + c] = sqrt(sc[i] * sc[c]);
  /* Segments of a multiple of RTS_ANCHOR frames, so that the anchors are
   * the same frames however the trial is cut. */
  size_t seg = seg_frames ? (seg_frames + RTS_ANCHOR - 1) / RTS_ANCHOR * RTS_ANCHOR : RTS_ANCHOR;
  seg = n < seg ? n : seg;
  size_t nseg = n ? (n + seg - 1) / seg : 0;
  size_t nan = (seg + RTS_ANCHOR - 1) / RTS_ANCHOR; /* + 1: the start's */
  FrameStore *fst = malloc(sizeof *fst * (seg + 1));
  Anchor *an = malloc(sizeof *an * (nan + 1));
  FilterState *cp = malloc(sizeof *cp * (nseg > 1 ? nseg : 1)), fs;
  if (!fst || !an || !cp) {
    free(fst);
    free(an);
    free(cp);
    return 0;
  }
  /* Forward pass; with several segments, the filter's state at each
   * segment's start is kept (the last segment's stores stay in fst). */
  fs.started = 0;
  *first = n, *last = 0;
  for (int pass = 0; pass < 2; pass++) {
    /* pass 0: the forward pass; pass 1: backward, segment by segment from
     * the last, the filter run again over each but the last from its
     * checkpoint, then x̂ forward over the segment from its anchors. Frames
     * after the last measured one leave λ at 0 and are excluded. */
    if (pass == 0) {
      for (size_t f = 0; f < n; f++) {
        size_t i = f % seg;
        if (i == 0)
          cp[nseg > 1 ? f / seg : 0] = fs;
        Anchor *af = !fs.started && z[f].have ? an + nan : i % RTS_ANCHOR ? NULL : an + i / RTS_ANCHOR;
        if (filter_frame(&fs, fst + i, af, z + f, frame_q(qb, q, qw, f), ssc, F, q1)) {
          *first = *first < n ? *first : f;
          *last = f;
        }
      }
      continue;
    }
    double lam[N] = {0}, xh[N];
    for (size_t k = nseg; *first < n && k-- > 0;) {
      size_t a = k * seg, b = a + seg < n ? a + seg : n;
      if (k + 1 < nseg) {
        fs = cp[k];
        for (size_t f = a; f < b; f++) {
          size_t i = f - a;
          Anchor *af = !fs.started && z[f].have ? an + nan
                       : i % RTS_ANCHOR                ? NULL
                                                       : an + i / RTS_ANCHOR;
          filter_frame(&fs, fst + i, af, z + f, frame_q(qb, q, qw, f), ssc, F, q1);
        }
      }
      size_t lo = a > *first ? a : *first, hi = b <= *last ? b : *last + 1;
      for (size_t f = hi; f-- > lo;)
        backward_frame(lam, fst + (f - a), F);
      for (size_t f = lo; f < hi; f++) {
        size_t i = f - a;
        if (f == *first)
          smoothed_at_anchor(xh, an + nan, fst[i].lt);
        else if (i % RTS_ANCHOR == 0)
          smoothed_at_anchor(xh, an + i / RTS_ANCHOR, fst[i].lt);
        else
          smoothed_next(xh, fst[i].lt, frame_q(qb, q, qw, f), F, q1);
        double *out = xs + f * N;
        for (int j = 0; j < Z; j++)
          for (int d = 0; d < B; d++)
            out[d * Z + j] = xh[j * B + d];
      }
    }
  }
  free(fst);
  free(an);
  free(cp);
  return 1;
}
