/* smooth_run.c — one run of present samples smoothed (smooth.h): by the
 * Butterworth (short gaps first filled by the natural cubic spline, α = 0),
 * or by the spline at the weight of a given cut-off or at the weight GCV
 * chooses for each signal (gcv.c: grid, then parabola), the quintic's
 * signals SM_LANES at a time (spline_lanes.c). Frames of the run that are
 * knots take the fit's value there; the short gaps between are evaluated.
 *
 * Pipeline position: inside ad_smooth_many (smooth.c), which splits the
 * signals into runs separated by long gaps and calls this for each run.
 */
#include "smooth_run.h"
#include "armdyn/smooth.h"

#include <math.h>
#include <string.h>

enum { GCV_GRID = SM_GCV_GRID };
/* Hz: where the search for the GCV minimum starts (smooth.c's comment). */
#define GCV_START_HZ 4.0

static void gather(AdSmoother *w, const SmJob *job, size_t sig, size_t first, size_t last)
{
  const double *y = job->y + sig * job->n;
  for (size_t f = first; f <= last; f++)
    if (job->knot_of[f] >= 0)
      w->y[job->knot_of[f]] = y[f];
}

static void emit(const AdSmoother *w, const SmJob *job, size_t sig, size_t first, size_t last)
{
  size_t base = sig * job->n;
  for (size_t f = first; f <= last; f++) {
    double v, d, dd;
    if (job->knot_of[f] >= 0)
      sm_eval_knot(w, (size_t)job->knot_of[f], &v, &d, &dd);
    else
      sm_eval(w, (double)f / job->rate_hz, &v, &d, &dd);
    job->s[base + f] = v;
    if (job->sd)
      job->sd[base + f] = d;
    if (job->sdd)
      job->sdd[base + f] = dd;
  }
}

static void report(const SmJob *job, size_t sig, int m, double alpha, double trace, size_t np)
{
  AdSmoothReport *r = &job->rep[sig];
  r->alpha = alpha;
  r->cutoff_hz = ad_spline_cutoff_from_alpha(m, alpha, 1.0 / job->rate_hz);
  r->dof = (double)np - trace;
}

AdStatus sm_run_butterworth(AdSmoother *w, const SmJob *job, size_t first, size_t last,
                            size_t np, int longest)
{
  size_t len = last - first + 1;
  for (size_t sig = 0; sig < job->n_sig; sig++) {
    const double *y = job->y + sig * job->n;
    if (np < len) {
      gather(w, job, sig, first, last);
      sm_prepare(w, 2, np, w->t);
      AdStatus st = sm_factor(w, 0.0, NULL);
      if (st == AD_OK)
        st = sm_solve(w, w->y, w->g);
      if (st != AD_OK)
        return st;
      for (size_t f = first; f <= last; f++) {
        double d, dd;
        sm_eval(w, (double)f / job->rate_hz, &w->fill[f - first], &d, &dd);
      }
    } else {
      memcpy(w->fill, y + first, sizeof(double) * len);
    }
    size_t base = sig * job->n + first;
    AdStatus st = ad_butterworth(w, len, w->fill, job->rate_hz, job->opt->cutoff_hz,
                                 job->s + base, job->sd ? job->sd + base : NULL,
                                 job->sdd ? job->sdd + base : NULL);
    if (st != AD_OK)
      return st;
    if (longest) {
      job->rep[sig].cutoff_hz = job->opt->cutoff_hz;
      job->rep[sig].alpha = 0.0;
      job->rep[sig].dof = 0.0;
    }
  }
  return AD_OK;
}

/* Signal sig of a run at weight alpha (the GCV choice, with tr(I − A) ≈
 * trace), or at alpha_grid (its grid point, trace_grid) when the system at
 * alpha does not factor. */
static AdStatus final_fit(AdSmoother *w, const SmJob *job, size_t sig, double alpha, double trace,
                          double alpha_grid, double trace_grid, size_t first, size_t last,
                          size_t np, int longest)
{
  AdStatus st = sm_factor(w, alpha, NULL);
  if (st != AD_OK) { /* fall back on the grid point itself */
    alpha = alpha_grid;
    trace = trace_grid;
    st = sm_factor(w, alpha, NULL);
  }
  gather(w, job, sig, first, last);
  if (st == AD_OK)
    st = sm_solve(w, w->y, w->g);
  if (st != AD_OK)
    return st;
  emit(w, job, sig, first, last);
  if (longest)
    report(job, sig, job->opt->spline_m, alpha, trace, np);
  return AD_OK;
}

/* emit() for the nl signals from sig0 of the last sm_bspline_fit_lanes. */
static void emit_lanes(AdSmoother *w, const SmJob *job, size_t sig0, int nl, size_t first,
                       size_t last)
{
  int gaps = 0;
  for (size_t f = first; f <= last; f++) {
    if (job->knot_of[f] < 0) {
      gaps = 1;
      continue;
    }
    double v[SM_LANES], d[SM_LANES], dd[SM_LANES];
    sm_bspline_eval_knot_lanes(w, (size_t)job->knot_of[f], v, d, dd);
    for (int l = 0; l < nl; l++) {
      size_t at = (sig0 + (size_t)l) * job->n + f;
      job->s[at] = v[l];
      if (job->sd)
        job->sd[at] = d[l];
      if (job->sdd)
        job->sdd[at] = dd[l];
    }
  }
  for (int l = 0; l < nl && gaps; l++) {
    sm_bspline_take_lane(w, l);
    for (size_t f = first; f <= last; f++)
      if (job->knot_of[f] < 0) {
        double v, d, dd;
        size_t at = (sig0 + (size_t)l) * job->n + f;
        sm_eval(w, (double)f / job->rate_hz, &v, &d, &dd);
        job->s[at] = v;
        if (job->sd)
          job->sd[at] = d;
        if (job->sdd)
          job->sdd[at] = dd;
      }
  }
}

/* The grid point GCV chose for signal sig, or its given α (no grid). */
static double grid_alpha(double u_lo, double step, const int *bestk, size_t sig, const double *al)
{
  return bestk[sig] >= 0 ? exp(u_lo + step * bestk[sig]) : al[sig];
}

AdStatus sm_run_spline(AdSmoother *w, const SmJob *job, size_t first, size_t last, size_t np,
                       int longest)
{
  int m = job->opt->spline_m;
  double dt = 1.0 / job->rate_hz, trace = 0.0;
  sm_prepare(w, m, np, w->t);
  if (job->opt->method == AD_SMOOTH_SPLINE_CUTOFF && !job->fixed_hz) {
    double alpha = ad_spline_alpha_from_cutoff(m, job->opt->cutoff_hz, dt);
    AdStatus st = sm_factor(w, alpha, &trace);
    for (size_t sig = 0; st == AD_OK && sig < job->n_sig; sig++) {
      gather(w, job, sig, first, last);
      st = sm_solve(w, w->y, w->g);
      if (st == AD_OK) {
        emit(w, job, sig, first, last);
        if (longest)
          report(job, sig, m, alpha, trace, np);
      }
    }
    return st;
  }
  /* GCV on a shared grid. Below about one cycle per run the spline is the
   * null-space polynomial already; lower cut-offs only make the band
   * system ill-conditioned. */
  double fc_min = fmax(0.05, job->rate_hz / (double)(last - first + 1));
  double u_lo = log(ad_spline_alpha_from_cutoff(m, 0.4 * job->rate_hz, dt));
  double u_hi = log(ad_spline_alpha_from_cutoff(m, fc_min, dt));
  double step = (u_hi - u_lo) / (GCV_GRID - 1);
  SmRun run = {job->n, job->n_sig, job->y, job->knot_of, first, last, np};
  int *bestk = job->cur;
  double trace_k[GCV_GRID];
  double *al = job->alpha, *tr = job->alpha + job->n_sig;
  if (job->fixed_hz) {
    /* Each signal at its given cut-off (ad_smooth_many_at): no search, no
     * trace (the report's dof is NaN); the fit below as for GCV's α, with
     * no grid point to fall back on. */
    w->gcv_bty = NULL;
    w->gcv_blocks = 0;
    for (size_t sig = 0; sig < job->n_sig; sig++) {
      al[sig] = ad_spline_alpha_from_cutoff(m, job->fixed_hz[sig], dt);
      tr[sig] = (double)NAN;
      bestk[sig] = -1;
    }
  } else {
    AdStatus gst = sm_gcv_choose(w, &run, u_lo, step,
                                 log(ad_spline_alpha_from_cutoff(m, GCV_START_HZ, dt)),
                                 job->score, bestk, trace_k);
    if (gst != AD_OK)
      return gst;
    sm_gcv_refine(job->score, bestk, trace_k, job->n_sig, u_lo, step, al, tr);
  }
  size_t sig = 0;
  if (w->cur_form == 1 && w->bs_m == 3) {
    /* The quintic: SM_LANES signals at a time, each at its own α
     * (spline_lanes.c); a block whose systems do not all factor falls back
     * on the signals one by one. */
    for (; sig + 1 < job->n_sig; sig += SM_LANES) {
      /* (A signal left alone takes the one-signal routines below: the same
       * arithmetic as a lane, without the three spare ones.) */
      int nl = job->n_sig - sig < SM_LANES ? (int)(job->n_sig - sig) : SM_LANES;
      double a4[SM_LANES];
      const double *ys[SM_LANES];
      for (int l = 0; l < SM_LANES; l++) {
        size_t sl = sig + (size_t)(l < nl ? l : nl - 1); /* spare lanes repeat the last */
        a4[l] = al[sl];
        ys[l] = job->y + sl * job->n;
      }
      /* Bᵀy of the block: GCV's (gcv.c, the same blocks), else here. */
      const double *bty = NULL;
      if (w->gcv_bty && sig / SM_LANES < w->gcv_blocks) {
        bty = w->gcv_bty + (sig / SM_LANES) * w->bs_nb * SM_LANES;
      } else {
        for (size_t f = first; f <= last; f++)
          if (job->knot_of[f] >= 0)
            for (int l = 0; l < SM_LANES; l++)
              w->bs_y4[(size_t)job->knot_of[f] * SM_LANES + (size_t)l] = ys[l][f];
        sm_bspline_bty_many(w, 1, w->bs_y4, w->bs_coef4);
        bty = w->bs_coef4;
      }
      if (sm_bspline_fit_lanes(w, a4, bty) == AD_OK) {
        emit_lanes(w, job, sig, nl, first, last);
        for (int l = 0; l < nl && longest; l++)
          report(job, sig + (size_t)l, m, a4[l], tr[sig + (size_t)l], np);
        continue;
      }
      for (int l = 0; l < nl; l++) {
        size_t sl = sig + (size_t)l;
        AdStatus st = final_fit(w, job, sl, al[sl], tr[sl], grid_alpha(u_lo, step, bestk, sl, al),
                                bestk[sl] >= 0 ? trace_k[bestk[sl]] : tr[sl], first, last, np,
                                longest);
        if (st != AD_OK)
          return st;
      }
    }
  }
  for (; sig < job->n_sig; sig++) {
    AdStatus st = final_fit(w, job, sig, al[sig], tr[sig], grid_alpha(u_lo, step, bestk, sig, al),
                            bestk[sig] >= 0 ? trace_k[bestk[sig]] : tr[sig], first, last, np,
                            longest);
    if (st != AD_OK)
      return st;
  }
  return AD_OK;
}
