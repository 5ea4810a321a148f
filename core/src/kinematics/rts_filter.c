/* rts_filter.c — the coupled forward Kalman filter (one frame of it:
 * rts_filter_step.c) run over the trial, and the backward (Bryson–Frazier)
 * pass of the joint-space RTS kinematics (rts_smoother.c steps 3 and 4),
 * in bounded memory.
 *
 * Pipeline position: after the per-frame pseudo-measurements
 * (rts_measure.c) and the process noise (rts_noise.c); its smoothed
 * states go to the output stage (rts_smoother.c step 5).
 *
 * State (35) and the forward step: rts_filter_step.c (x⁻, P⁻; W = L⁻¹ H P⁻,
 * e = L⁻¹ ν with S = L Lᵀ).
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
 * Speed (issue 9, 2026-12-17): the anchors change the results by
 * ≤ 4.4e-10 relative (the forward step's speed: rts_filter_step.c).
 */
#include "rts_backward.h"
#include "rts_filter.h"
#include "rts_v2.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
  double ssc[Z * Z];
  RtsTaylorModel tm; /* in Taylor units (rts_filter.h) */
  rts_taylor_model(&tm);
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
        if (rts_filter_frame(&fs, fst + i, af, z + f, frame_q(qb, q, qw, f), ssc, &tm)) {
          *first = *first < n ? *first : f;
          *last = f;
        }
      }
      continue;
    }
    double lam[NS] = {0}, xh[N];
    for (size_t k = nseg; *first < n && k-- > 0;) {
      size_t a = k * seg, b = a + seg < n ? a + seg : n;
      if (k + 1 < nseg) {
        fs = cp[k];
        for (size_t f = a; f < b; f++) {
          size_t i = f - a;
          Anchor *af = !fs.started && z[f].have ? an + nan
                       : i % RTS_ANCHOR                ? NULL
                                                       : an + i / RTS_ANCHOR;
          rts_filter_frame(&fs, fst + i, af, z + f, frame_q(qb, q, qw, f), ssc, &tm);
        }
      }
      size_t lo = a > *first ? a : *first, hi = b <= *last ? b : *last + 1;
      for (size_t f = hi; f-- > lo;)
        rts_backward_frame(lam, fst + (f - a));
      for (size_t f = lo; f < hi; f++) {
        size_t i = f - a;
        if (f == *first)
          rts_smoothed_at_anchor(xh, an + nan, fst[i].lt);
        else if (i % RTS_ANCHOR == 0)
          rts_smoothed_at_anchor(xh, an + i / RTS_ANCHOR, fst[i].lt);
        else
          rts_smoothed_next(xh, fst[i].lt, frame_q(qb, q, qw, f), &tm);
        rts_store_smoothed(xs + f * N, xh, &tm); /* from the Taylor units */
      }
    }
  }
  free(fst);
  free(an);
  free(cp);
  return 1;
}
