/* rts_filter.h — private: what the two files of the coupled filter of the
 * joint-space RTS kinematics share: the forward step (rts_filter_step.c:
 * the prediction and the update of one frame) and the driver with the
 * backward pass (rts_filter.c). Not installed.
 */
#ifndef ARMDYN_RTS_FILTER_H
#define ARMDYN_RTS_FILTER_H

#include "rts_internal.h"
#include "rts_taylor.h"

#include <stddef.h>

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

static inline size_t rts_pk(int i, int c) /* packed index, c ≤ i */
{
  return (size_t)i * (size_t)(i + 1) / 2 + (size_t)c;
}

/* Frame f of the filter (rts_filter_step.c): the prediction (once
 * started), at an anchor (an) the store of x⁻ and P⁻, then the update (or
 * the start). Returns 1 when the frame is measured (the start or an
 * update). */
int rts_filter_frame(FilterState *fs, FrameStore *st, Anchor *an, const RtsMeas *zf,
                     const double q[RTS_NZ], const double ssc[RTS_NZ * RTS_NZ],
                     const RtsTaylorModel *tm);

#endif
