/* gcv.c — the generalised cross-validation choice of the smoothing weight
 * α for several signals sampled alike (Craven & Wahba 1979; smooth.h).
 *
 * Pipeline position: inside ad_smooth_many (smooth.c), once per run of
 * samples, for the marker coordinates, the joint angles or pronation.
 *
 * On the grid of SM_GCV_GRID values of log α that smooth.c sets, each
 * signal's score V(α) = n·RSS / tr(I − A)² is minimised by a walk: from the
 * grid point nearest the start downhill to the neighbouring point as long
 * as that lowers the score. Only the points the walks pass are evaluated
 * (usually 4–9 of 20); where V is unimodal on the grid — every trial of the
 * tests and the conformance data — that is the grid's minimum. A grid
 * point's band system is factored and its trace computed once for all
 * signals; in the B-spline form their solves run in one sweep (Bᵀy once,
 * signals in blocks of SM_LANES, only the signals whose walks need that
 * point: a block wanted whole in place, the others' wanted lanes gathered
 * four at a time), which gives one signal the same arithmetic as many
 * (ad_smooth and ad_smooth_many agree to the bit); Bᵀy is left in the workspace for
 * the final fits (smooth.c). If no
 * score near the start is finite (the band systems failed to factor there)
 * the whole grid is evaluated.
 */
#include "smoother.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* One GCV grid evaluation for all signals of a run: the band system at
 * α_k factored once, every signal's score V = n·RSS / tr(I − A)². */
typedef struct {
  AdSmoother *w;
  const SmRun *run;
  double *score; /* n_sig × SM_GCV_GRID */
  size_t first, last, np;
  double u_lo, step;
  double *batch, *yi, *bty, *work; /* B-spline form: interleaved data (smoother.h) */
  double *rss, *pack;
  size_t nblk;
  double *trace; /* SM_GCV_GRID: tr(I − A) at each evaluated grid point */
} Grid;

static void gather(AdSmoother *w, const SmRun *run, size_t sig)
{
  const double *y = run->y + sig * run->n;
  for (size_t f = run->first; f <= run->last; f++)
    if (run->knot_of[f] >= 0)
      w->y[run->knot_of[f]] = y[f];
}

/* Grid point k; in the B-spline form only the signals whose lanes
 * want[block] has set (bit l for lane l; want NULL: all), the others'
 * scores left NaN: the lanes wanted of blocks not wanted whole are solved
 * four at a time (sm_bspline_rss_many; every lane's arithmetic the same
 * either way). */
static void grid_point(Grid *g, int k, double *trace, const unsigned char *want)
{
  const SmRun *job = g->run;
  AdStatus st = sm_factor(g->w, exp(g->u_lo + g->step * k), trace);
  int good = st == AD_OK && *trace > 0.0;
  g->trace[k] = good ? *trace : (double)NAN;
  if (!g->batch)
    want = NULL;
  if (good && g->batch)
    sm_bspline_rss_many(g->w, g->nblk, job->n_sig, g->yi, g->bty, g->work, g->pack, g->rss,
                        want);
  for (size_t sig = 0; sig < job->n_sig; sig++) {
    double *sc = g->score + sig * SM_GCV_GRID;
    if (want && !(want[sig / SM_LANES] >> (sig % SM_LANES) & 1u))
      continue;
    if (!good) {
      /* At extreme α the band matrix is too ill-conditioned to factor:
       * that α is simply not a candidate. */
      sc[k] = HUGE_VAL;
      continue;
    }
    double rss = 0.0;
    if (g->batch) {
      rss = g->rss[sig];
    } else {
      gather(g->w, job, sig);
      if (sm_solve(g->w, g->w->y, g->w->g) != AD_OK) {
        sc[k] = HUGE_VAL;
        continue;
      }
      for (size_t i = 0; i < g->np; i++)
        rss += (g->w->y[i] - g->w->g[i]) * (g->w->y[i] - g->w->g[i]);
    }
    sc[k] = (double)g->np * rss / (*trace * *trace);
  }
}

AdStatus sm_gcv_choose(AdSmoother *w, const SmRun *run, double u_lo, double step,
                       double u_start, double *score, int *best, double *trace_k)
{
  size_t ns = run->n_sig, np = run->np;
  double trace = 0.0;
  size_t nblk_all = (ns + SM_LANES - 1) / SM_LANES;
  int *cur = malloc(sizeof(int) * ns + 1);
  unsigned char *want = calloc(SM_GCV_GRID * nblk_all + 1, 1); /* grid point × block */
  if (!cur || !want) {
    free(cur);
    free(want);
    return AD_ERR_NOMEM;
  }
  Grid g = {w,    run,  score, run->first, run->last, np, u_lo, step, NULL, NULL, NULL, NULL,
            NULL, NULL, 0,     trace_k};
  for (int k = 0; k < SM_GCV_GRID; k++)
    trace_k[k] = NAN;
  w->gcv_bty = NULL;
  w->gcv_blocks = 0;
  if (w->cur_form == 1) {
    g.nblk = (ns + SM_LANES - 1) / SM_LANES;
    size_t nl = g.nblk * SM_LANES;
    size_t need = nl * (np + 2 * w->bs_nb + 1) + SM_LANES * (np + w->bs_nb) + 1;
    if (w->gcv_cap < need) {
      double *grown = realloc(w->gcv_buf, sizeof(double) * need);
      if (grown) {
        w->gcv_buf = grown;
        w->gcv_cap = need;
      }
    }
    g.batch = w->gcv_cap >= need ? w->gcv_buf : NULL;
    if (g.batch) {
      g.yi = g.batch;
      g.bty = g.yi + np * nl;
      g.work = g.bty + w->bs_nb * nl;
      g.rss = g.work + w->bs_nb * SM_LANES;
      g.pack = g.rss + nl;
      /* Every lane of a signal is written below: only the last block's
       * spare lanes need their zeros. */
      for (size_t j = (g.nblk - 1) * np * SM_LANES; ns % SM_LANES && j < np * nl; j++)
        if (j % SM_LANES >= ns % SM_LANES)
          g.yi[j] = 0.0;
      for (size_t f = run->first; f <= run->last; f++)
        if (run->knot_of[f] >= 0)
          for (size_t sig = 0; sig < ns; sig++)
            g.yi[((sig / SM_LANES) * np + (size_t)run->knot_of[f]) * SM_LANES + sig % SM_LANES] =
                run->y[sig * run->n + f];
      sm_bspline_bty_many(w, g.nblk, g.yi, g.bty);
    }
  }
  for (size_t i = 0; i < ns * SM_GCV_GRID; i++)
    score[i] = NAN;
  int k0 = (int)lround((u_start - u_lo) / step);
  k0 = k0 < 0 ? 0 : k0 > SM_GCV_GRID - 1 ? SM_GCV_GRID - 1 : k0;
  for (size_t sig = 0; sig < ns; sig++)
    cur[sig] = k0;
  for (;;) {
    int need[SM_GCV_GRID] = {0}, any = 0, moved = 0;
    for (size_t sig = 0; sig < ns; sig++) {
      if (cur[sig] < 0)
        continue;
      const double *sc = score + sig * SM_GCV_GRID;
      for (int k = cur[sig] - 1; k <= cur[sig] + 1; k++)
        if (k >= 0 && k < SM_GCV_GRID && isnan(sc[k])) {
          any = need[k] = 1;
          want[(size_t)k * nblk_all + sig / SM_LANES] |= (unsigned char)(1u << sig % SM_LANES);
        }
    }
    /* Only the blocks whose signals need a point are solved there (the
     * walks of signals that settle early skip the points the others go
     * on to; a second visit costs a factorisation, the trace is kept). */
    for (int k = 0; k < SM_GCV_GRID; k++)
      if (need[k]) {
        grid_point(&g, k, &trace, want + (size_t)k * nblk_all);
        memset(want + (size_t)k * nblk_all, 0, nblk_all);
      }
    if (any)
      continue;
    for (size_t sig = 0; sig < ns; sig++) {
      int c = cur[sig];
      if (c < 0)
        continue;
      const double *sc = score + sig * SM_GCV_GRID;
      double lo = c > 0 ? sc[c - 1] : HUGE_VAL, hi = c < SM_GCV_GRID - 1 ? sc[c + 1] : HUGE_VAL;
      if (lo < sc[c] && lo <= hi)
        cur[sig] = c - 1;
      else if (hi < sc[c])
        cur[sig] = c + 1;
      else
        cur[sig] = -1 - c; /* settled at c */
      moved |= cur[sig] >= 0;
    }
    if (!moved)
      break;
  }
  w->gcv_bty = g.batch ? g.bty : NULL; /* for the final fits (smooth.c) */
  w->gcv_blocks = g.batch ? g.nblk : 0;
  g.batch = NULL;
  AdStatus status = AD_OK;
  for (size_t sig = 0; sig < ns && status == AD_OK; sig++) {
    const double *sc = score + sig * SM_GCV_GRID;
    best[sig] = -1 - cur[sig];
    if (!(sc[best[sig]] < HUGE_VAL)) {
      /* No finite score near the start: look at the whole grid. */
      for (int k = 0; k < SM_GCV_GRID; k++)
        if (isnan(sc[k]))
          grid_point(&g, k, &trace, NULL);
      best[sig] = -1;
      for (int k = 0; k < SM_GCV_GRID; k++)
        if (sc[k] < HUGE_VAL && (best[sig] < 0 || sc[k] < sc[best[sig]]))
          best[sig] = k;
      if (best[sig] < 0)
        status = AD_ERR_SINGULAR;
    }
  }
  free(cur);
  free(want);
  return status;
}

void sm_gcv_refine(const double *score, const int *best, const double *trace_k, size_t n_sig,
                   double u_lo, double step, double *alpha, double *trace)
{
  for (size_t sig = 0; sig < n_sig; sig++) {
    const double *sc = score + sig * SM_GCV_GRID;
    int b = best[sig];
    double u = u_lo + step * b;
    trace[sig] = trace_k[b];
    if (b > 0 && b < SM_GCV_GRID - 1 && sc[b - 1] < HUGE_VAL && sc[b + 1] < HUGE_VAL &&
        sc[b] > 0.0) {
      /* Vertex of the parabola through the three log V values; the trace
       * (for the report) by the parabola through the three traces. */
      double lm = log(sc[b - 1]), l0 = log(sc[b]), lp = log(sc[b + 1]);
      double den = lm - 2.0 * l0 + lp;
      if (den > 0.0) {
        double d = 0.5 * (lm - lp) / den; /* |d| ≤ 1/2: the middle score is the smallest */
        const double *t3 = trace_k + b - 1;
        u += step * d;
        trace[sig] = t3[1] + 0.5 * d * (t3[2] - t3[0]) + 0.5 * d * d * (t3[2] - 2.0 * t3[1] + t3[0]);
      }
    }
    alpha[sig] = exp(u);
  }
}
