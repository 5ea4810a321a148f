/* rts_backward.h — private: the backward (Bryson–Frazier) pass's steps of
 * the joint-space RTS kinematics, shared by the coupled filter's driver
 * (rts_filter.c) and the linear pass on recorded gains (rts_gains.c), so
 * that both run the same operations in the same order. Not installed.
 * The equations: rts_filter.c's head comment (step 4 of rts_smoother.c).
 * Speed (issue 9, eighth round, 2026-12-18): the fixed loops unrolled and
 * x⁻ + P⁻ λ̃'s column part two at a time (s's sum in its order): 0.76 +
 * 0.33 M instructions less per 10 s trial, the same bits (the linear
 * pass's too).
 */
#ifndef ARMDYN_RTS_BACKWARD_H
#define ARMDYN_RTS_BACKWARD_H

#include "rts_filter.h"
#include "rts_v2.h"

#include <string.h>

/* One backward step at a frame: λ becomes λ̃ (kept in lt), then
 * λ ← Fᵀ λ̃; λ padded to NS (the padding 0). w, l, e: the frame's W, L
 * and L⁻¹ ν (FrameStore); upd: 1 when the frame was updated. */
static inline void rts_backward_step(double lam[NS], const double *w, const double *l,
                                     const double *e, double *lt, int upd)
{
  if (upd) {
    double u[Z];
    for (int k = 0; k < Z; k++) { /* W λ − e, two columns at a time (W's and λ's padding 0) */
      V2 v = v2_zero();
      RTS_UNROLL
      for (int c = 0; c < NS; c += 2)
        v = v2_vmadd(v, v2_ld(w + k * NS + c), v2_ld(lam + c));
      u[k] = v2_hsum(v) - e[k];
    }
    RTS_UNROLL
    for (int i = Z - 1; i >= 0; i--) { /* Lᵀ y = u */
      double v = u[i];
      RTS_UNROLL
      for (int k = i + 1; k < Z; k++)
        v -= l[k * Z + i] * u[k];
      u[i] = v * l[i * Z + i];
      lam[i * B] -= u[i];
    }
  }
  memcpy(lt, lam, sizeof(double) * N);
  for (int j = 0; j < Z; j++)
    rts_pascal_shift_t(lam + j * B);
}

/* rts_backward_step on one FrameStore (its λ̃ into st->lt). */
static inline void rts_backward_frame(double lam[NS], FrameStore *st)
{
  rts_backward_step(lam, st->w, st->l, st->e, st->lt, st->upd);
}

/* x̂ at an anchor: x⁻ + P⁻ λ̃ (xp: x⁻; pp: P⁻, packed as Anchor's). */
static inline void rts_smoothed_at(double xh[N], const double *xp, const double *pp,
                                   const double lt[N])
{
  memcpy(xh, xp, sizeof(double) * N);
  const double *p = pp;
  for (int i = 0; i < N; i++) {
    double s = 0.0;
    int c = 0;
    for (; c + 2 <= i; c += 2) { /* xh's two at a time; s in its order */
      s += p[c] * lt[c];
      s += p[c + 1] * lt[c + 1];
      v2_st(xh + c, v2_madd(v2_ld(xh + c), lt[i], v2_ld(p + c)));
    }
    for (; c < i; c++) {
      s += p[c] * lt[c];
      xh[c] += p[c] * lt[i];
    }
    xh[i] += s + p[i] * lt[i];
    p += i + 1;
  }
}

static inline void rts_smoothed_at_anchor(double xh[N], const Anchor *an, const double lt[N])
{
  rts_smoothed_at(xh, an->xp, an->pp, lt);
}

/* x̂ of the next frame from this one's: F x̂ + Q λ̃ (Q = q_j Q1 per coordinate). */
static inline void rts_smoothed_next(double xh[N], const double lt[N], const double q[Z],
                                     const RtsTaylorModel *tm)
{
  for (int j = 0; j < Z; j++) {
    double *x = xh + j * B;
    const double *l = lt + j * B;
    rts_pascal_shift(x);
    RTS_UNROLL
    for (int a = 0; a < B; a++) {
      double u = 0.0;
      RTS_UNROLL
      for (int c = 0; c < B; c++)
        u += tm->q1[a][c] * l[c];
      x[a] += q[j] * u;
    }
  }
}

/* The smoothed state of a frame out of the Taylor units into xs's layout
 * (derivative by derivative, rts_filter_smooth's). */
static inline void rts_store_smoothed(double *out, const double xh[N], const RtsTaylorModel *tm)
{
  for (int j = 0; j < Z; j++)
    RTS_UNROLL
    for (int d = 0; d < B; d++)
      out[d * Z + j] = xh[j * B + d] * tm->fact[d];
}

#endif
