/* rts_gains.c — the coupled filter's gains of one RTS analysis recorded,
 * and the smoother run again on other pseudo-measurements with them: only
 * the linear recursion of the states, no covariance recursion (issue 16:
 * the linearised RTS of the Monte Carlo's samples, AdSmoothOptions.rts_gains).
 *
 * Pipeline position: rts_smoother.c steps 3 and 4, in place of
 * rts_local_noise.c and rts_filter.c when the gains are given.
 *
 * Why it is exact in z: with the process noise (q, qw), the measurement
 * scale sc and each frame's covariance r fixed, the filter's gains W and L
 * (rts_filter_step.c: S = L Lᵀ, W = L⁻¹ H P⁻) and the anchors' P⁻ do not
 * depend on the measurements z; the states do, linearly:
 *   x⁻_k = F x_{k−1},  e_k = L_k⁻¹ (z_k − H x⁻_k),  x_k = x⁻_k + W_kᵀ e_k,
 * and the backward pass (rts_backward.h) is linear in (x⁻, e). So a sample
 * whose frames are measured where the nominal's are gets, from its own z,
 * the smoothed states that the nominal's levels and covariances give. What
 * it leaves out is the sample's own r (its pose's Jacobian, a change of
 * about the noise over the lever arms) and its own per-frame noise qw
 * (rts_local_noise.c): AdRtsLevels' qw, the nominal's.
 * Memory: per frame W and L (2.4 kB) and per anchor P⁻ (5 kB), about
 * 3.7 kB a frame; trials over RTS_GAINS_MAX_FRAMES (rts_gains.h) are not
 * recorded.
 */
#include "rts_gains.h"

#include "rts_backward.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>


AdRtsGains *ad_rts_gains_new(void)
{
  return calloc(1, sizeof(AdRtsGains));
}

AdRtsGains *ad_rts_gains_new_sharing(const AdRtsGains *fits)
{
  AdRtsGains *g = calloc(1, sizeof(AdRtsGains));
  if (g)
    g->fits_of = fits;
  return g;
}

static void gains_clear(AdRtsGains *g)
{
  const AdRtsGains *fits_of = g->fits_of;
  free(g->fit);
  free(g->w);
  free(g->l);
  free(g->pp);
  free(g->qf);
  free(g->have);
  free(g->upd);
  memset(g, 0, sizeof *g);
  g->fits_of = fits_of;
}

void ad_rts_gains_free(AdRtsGains *g)
{
  if (!g)
    return;
  gains_clear(g);
  free(g);
}

size_t ad_rts_gains_frames(const AdRtsGains *g)
{
  return g ? g->n : 0;
}

/* The anchor slot of frame f (rts_filter.c's rule, in one segment): the
 * start's own, every RTS_ANCHOR-th frame's, else none (−1). */
static long anchor_slot(const AdRtsGains *g, int started, int have, size_t f)
{
  if (!started && have)
    return (long)g->nan;
  return f % RTS_ANCHOR ? -1 : (long)(f / RTS_ANCHOR);
}

int rts_gains_record(AdRtsGains *g, const RtsMeas *z, size_t n, const double q[RTS_NZ],
                     const double *qw, const double sc[RTS_NZ])
{
  gains_clear(g);
  if (n == 0 || n > RTS_GAINS_MAX_FRAMES)
    return 0;
  g->nan = (n + RTS_ANCHOR - 1) / RTS_ANCHOR;
  g->w = calloc(n * Z * NS, sizeof(double));
  g->l = malloc(sizeof(double) * n * Z * Z);
  g->pp = malloc(sizeof(double) * (g->nan + 1) * NP);
  g->qf = malloc(sizeof(double) * n * Z);
  g->have = malloc(n);
  g->upd = malloc(n);
  FrameStore *st = malloc(sizeof *st);
  Anchor *an = malloc(sizeof *an);
  FilterState *fs = malloc(sizeof *fs);
  int ok = g->w && g->l && g->pp && g->qf && g->have && g->upd && st && an && fs;
  if (ok) {
    RtsTaylorModel tm;
    rts_taylor_model(&tm);
    double ssc[Z * Z];
    for (int i = 0; i < Z; i++)
      for (int c = 0; c < Z; c++)
        ssc[i * Z + c] = sqrt(sc[i] * sc[c]);
    fs->started = 0;
    g->first = n, g->last = 0;
    for (size_t f = 0; f < n; f++) {
      double *qf = g->qf + f * Z;
      for (int j = 0; j < Z; j++)
        qf[j] = qw ? q[j] * qw[f * Z + j] : q[j];
      long slot = anchor_slot(g, fs->started, z[f].have, f);
      g->have[f] = z[f].have != 0;
      if (rts_filter_frame(fs, st, slot < 0 ? NULL : an, z + f, qf, ssc, &tm)) {
        g->first = g->first < n ? g->first : f;
        g->last = f;
      }
      g->upd[f] = (unsigned char)st->upd;
      if (st->upd) {
        memcpy(g->w + f * Z * NS, st->w, sizeof st->w);
        memcpy(g->l + f * Z * Z, st->l, sizeof st->l);
      }
      if (slot >= 0 && fs->started)
        memcpy(g->pp + (size_t)slot * NP, an->pp, sizeof an->pp);
    }
    g->n = g->first < n ? n : 0;
  }
  free(st);
  free(an);
  free(fs);
  if (!ok || !g->n) {
    gains_clear(g);
    return 0;
  }
  return 1;
}

int rts_gains_smooth(double *xs, size_t *first, size_t *last, const AdRtsGains *g,
                     const RtsMeas *z, size_t n)
{
  if (!g || g->n != n)
    return 0;
  for (size_t f = 0; f < n; f++)
    if ((z[f].have != 0) != g->have[f])
      return 0; /* measured elsewhere than the nominal: the whole filter */
  double *e = malloc(sizeof(double) * n * Z), *lt = malloc(sizeof(double) * n * N);
  double *xp = malloc(sizeof(double) * (g->nan + 1) * N);
  if (!e || !lt || !xp) {
    free(e), free(lt), free(xp);
    return 0;
  }
  RtsTaylorModel tm;
  rts_taylor_model(&tm);
  /* Forward: the states only (the gains the nominal's). */
  double x[NS] = {0};
  int started = 0;
  for (size_t f = g->first; f <= g->last; f++) {
    long slot = anchor_slot(g, started, z[f].have, f);
    int start = 0;
    if (started)
      for (int j = 0; j < Z; j++)
        rts_pascal_shift(x + j * B);
    else if (z[f].have) {
      memset(x, 0, sizeof x);
      for (int i = 0; i < Z; i++)
        x[i * B] = z[f].z[i];
      started = start = 1;
    }
    if (slot >= 0)
      memcpy(xp + (size_t)slot * N, x, sizeof(double) * N);
    if (start || !g->upd[f])
      continue;
    const double *w = g->w + f * Z * NS, *l = g->l + f * Z * Z;
    double *ef = e + f * Z;
    for (int i = 0; i < Z; i++) { /* e = L⁻¹ (z − H x⁻) */
      double s = z[f].z[i] - x[i * B];
      for (int k = 0; k < i; k++)
        s -= l[i * Z + k] * ef[k];
      ef[i] = s * l[i * Z + i];
    }
    for (int r = 0; r < NS; r += 2) { /* x += Wᵀ e, as rts_filter_step.c (W's padding 0) */
      V2 dx = v2_zero();
      for (int k = 0; k < Z; k++)
        dx = v2_madd(dx, ef[k], v2_ld(w + k * NS + r));
      v2_st(x + r, v2_add(v2_ld(x + r), dx));
    }
  }
  /* Backward, then the smoothed states forward from the anchors. */
  double lam[NS] = {0}, xh[N];
  for (size_t f = g->last + 1; f-- > g->first;)
    rts_backward_step(lam, g->w + f * Z * NS, g->l + f * Z * Z, e + f * Z, lt + f * N,
                      g->upd[f]);
  for (size_t f = g->first; f <= g->last; f++) {
    const double *ltf = lt + f * N;
    if (f == g->first)
      rts_smoothed_at(xh, xp + g->nan * N, g->pp + g->nan * NP, ltf);
    else if (f % RTS_ANCHOR == 0)
      rts_smoothed_at(xh, xp + f / RTS_ANCHOR * N, g->pp + f / RTS_ANCHOR * NP, ltf);
    else
      rts_smoothed_next(xh, ltf, g->qf + f * Z, &tm);
    rts_store_smoothed(xs + f * N, xh, &tm); /* from the Taylor units */
  }
  *first = g->first;
  *last = g->last;
  free(e);
  free(lt);
  free(xp);
  return 1;
}
