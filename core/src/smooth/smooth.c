/* smooth.c — ad_smooth() and ad_smooth_many(): gaps, runs and the choice
 * of smoother for sampled signals (see smooth.h).
 *
 * Pipeline position: called for the marker coordinates (raw kinematics)
 * or the joint angles (consistent kinematics) before poses and inverse
 * dynamics.
 *
 * The signals are split into runs of present samples separated by gaps
 * longer than max_gap_frames. Each run is smoothed on its own: the spline
 * is fitted on the run's present samples (unequal knot spacing across short
 * gaps is native to both spline forms) and evaluated at every frame of the
 * run, which fills the short gaps; the Butterworth needs equal spacing, so
 * the short gaps of a run are first interpolated by the natural cubic
 * spline (α = 0) through the present samples. Frames outside every run
 * are excluded: NaN and valid = 0.
 *
 * GCV: on a grid of α (GCV_GRID = 20 values, log-spaced between the cut-offs
 * fc_max = 0.4 × rate and fc_min = max(0.05 Hz, one cycle per run)) each
 * signal's score is minimised by gcv.c, starting at 4 Hz (GCV_START_HZ);
 * the minimum is refined by a parabola through the three grid points
 * around it (in log α, log V; gcv.c); the signal is then fitted at that α
 * (the quintic's signals four at a time, spline_lanes.c).
 */
#include "armdyn/smooth.h"
#include "smoother.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { GCV_GRID = SM_GCV_GRID };
/* Hz: where the search for the GCV minimum starts (file comment). */
#define GCV_START_HZ 4.0

AdSmoothOptions ad_smooth_default_options(void)
{
  AdSmoothOptions o = {AD_SMOOTH_SPLINE_GCV, 3, 15.0, 10, 8, NULL};
  return o;
}

/* One run (frames first..last) of n_sig signals; the knots are in w->t
 * (np of them) and knot_of[f − first] gives the knot of a present frame or
 * −1. Outputs go to s, sd, sdd (n_sig × n). */
typedef struct {
  const AdSmoothOptions *opt;
  double rate_hz;
  size_t n, n_sig;
  const double *y;
  double *s, *sd, *sdd;
  AdSmoothReport *rep; /* n_sig entries, never NULL here */
  double *score;       /* n_sig × GCV_GRID (NaN: not evaluated) */
  int *cur;            /* n_sig: the grid point GCV chose */
  double *alpha;       /* 2 n_sig: the α GCV chose, then tr(I − A) there */
  long *knot_of;       /* n entries */
} Job;

static void gather(AdSmoother *w, const Job *job, size_t sig, size_t first, size_t last)
{
  const double *y = job->y + sig * job->n;
  for (size_t f = first; f <= last; f++)
    if (job->knot_of[f] >= 0)
      w->y[job->knot_of[f]] = y[f];
}

static void emit(const AdSmoother *w, const Job *job, size_t sig, size_t first, size_t last)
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

static void report(const Job *job, size_t sig, int m, double alpha, double trace, size_t np)
{
  AdSmoothReport *r = &job->rep[sig];
  r->alpha = alpha;
  r->cutoff_hz = ad_spline_cutoff_from_alpha(m, alpha, 1.0 / job->rate_hz);
  r->dof = (double)np - trace;
}

static AdStatus run_butterworth(AdSmoother *w, const Job *job, size_t first, size_t last,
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
static AdStatus final_fit(AdSmoother *w, const Job *job, size_t sig, double alpha, double trace,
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
static void emit_lanes(AdSmoother *w, const Job *job, size_t sig0, int nl, size_t first,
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

static AdStatus run_spline(AdSmoother *w, const Job *job, size_t first, size_t last, size_t np,
                           int longest)
{
  int m = job->opt->spline_m;
  double dt = 1.0 / job->rate_hz, trace = 0.0;
  sm_prepare(w, m, np, w->t);
  if (job->opt->method == AD_SMOOTH_SPLINE_CUTOFF) {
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
  AdStatus gst = sm_gcv_choose(w, &run, u_lo, step,
                               log(ad_spline_alpha_from_cutoff(m, GCV_START_HZ, dt)),
                               job->score, bestk, trace_k);
  if (gst != AD_OK)
    return gst;
  double *al = job->alpha, *tr = job->alpha + job->n_sig;
  sm_gcv_refine(job->score, bestk, trace_k, job->n_sig, u_lo, step, al, tr);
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
        AdStatus st = final_fit(w, job, sl, al[sl], tr[sl], exp(u_lo + step * bestk[sl]),
                                trace_k[bestk[sl]], first, last, np, longest);
        if (st != AD_OK)
          return st;
      }
    }
  }
  for (; sig < job->n_sig; sig++) {
    AdStatus st = final_fit(w, job, sig, al[sig], tr[sig], exp(u_lo + step * bestk[sig]),
                            trace_k[bestk[sig]], first, last, np, longest);
    if (st != AD_OK)
      return st;
  }
  return AD_OK;
}

AdStatus ad_smooth_many(AdSmoother *w, const AdSmoothOptions *opt, double rate_hz, size_t n,
                        size_t n_sig, const double *y, const unsigned char *present, double *s,
                        double *sd, double *sdd, unsigned char *valid, AdSmoothReport *rep,
                        AdError *err)
{
  AD_ASSERT(w && opt && y && s && n_sig >= 1);
  if (!(rate_hz > 0.0) || !isfinite(rate_hz))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "sample rate %g Hz is not positive", rate_hz);
  if (n > w->n_max)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%zu samples exceed the workspace (%zu)", n,
                        w->n_max);
  if (opt->method != AD_SMOOTH_BUTTERWORTH && opt->spline_m != 2 && opt->spline_m != 3)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "spline order M = %d: only 2 (cubic) and 3 (quintic) are available",
                        opt->spline_m);
  if (opt->max_gap_frames < 0 || opt->min_run_frames < 4)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "gap length %d must be >= 0 and minimum run %d frames >= 4",
                        opt->max_gap_frames, opt->min_run_frames);
  if (opt->method != AD_SMOOTH_SPLINE_GCV &&
      (!(opt->cutoff_hz > 0.0) || !(opt->cutoff_hz < 0.4 * rate_hz)))
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "cut-off %g Hz must be above 0 and below %g Hz (0.4 x the rate)",
                        opt->cutoff_hz, 0.4 * rate_hz);
  for (size_t sig = 0; sig < n_sig; sig++)
    for (size_t f = 0; f < n; f++)
      if ((!present || present[f]) && !isfinite(y[sig * n + f])) {
        if (err)
          err->frame = (long)f;
        return ad_error_set(err, AD_ERR_BAD_INPUT, "frame %zu: sample is not a finite number",
                            f);
      }
  AdSmoothReport local, zero = {0};
  Job job = {opt, rate_hz, n, n_sig, y, s, sd, sdd, rep ? rep : &local, NULL, NULL, NULL, NULL};
  if (!rep && n_sig > 1) {
    job.rep = malloc(sizeof *job.rep * n_sig);
    if (!job.rep)
      return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
  }
  for (size_t sig = 0; sig < n_sig; sig++)
    job.rep[sig] = zero;
  job.score = malloc(sizeof(double) * n_sig * GCV_GRID);
  job.knot_of = malloc(sizeof(long) * (n + 1));
  job.cur = malloc(sizeof(int) * n_sig);
  job.alpha = malloc(sizeof(double) * 2 * n_sig);
  if (!job.score || !job.knot_of || !job.cur || !job.alpha) {
    free(job.alpha);
    free(job.score);
    free(job.knot_of);
    free(job.cur);
    if (job.rep != rep && job.rep != &local)
      free(job.rep);
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory");
  }
  for (size_t i = 0; i < n_sig * n; i++) {
    s[i] = NAN;
    if (sd)
      sd[i] = NAN;
    if (sdd)
      sdd[i] = NAN;
  }
  if (valid)
    memset(valid, 0, n);
  /* Find the runs (pass 0), remember the longest for the report, then
   * smooth them (pass 1). */
  size_t best_first = 0, best_len = 0;
  int n_runs = 0, n_filled = 0;
  AdStatus status = AD_OK;
  for (int pass = 0; pass < 2 && status == AD_OK; pass++) {
    size_t f = 0;
    while (f < n && status == AD_OK) {
      while (f < n && present && !present[f])
        f++;
      if (f >= n)
        break;
      size_t first = f, last = f, np = 1;
      for (size_t g = f + 1; g < n; g++) {
        if (present && !present[g])
          continue;
        if (g - last - 1 > (size_t)opt->max_gap_frames)
          break;
        last = g;
        np++;
      }
      size_t len = last - first + 1;
      if (len >= (size_t)opt->min_run_frames && np >= 4) {
        if (pass == 0) {
          if (len > best_len) {
            best_len = len;
            best_first = first;
          }
        } else {
          size_t k = 0;
          for (size_t g = first; g <= last; g++) {
            if (!present || present[g]) {
              w->t[k] = (double)g / rate_hz;
              job.knot_of[g] = (long)k++;
            } else {
              job.knot_of[g] = -1;
            }
          }
          int longest = first == best_first;
          status = opt->method == AD_SMOOTH_BUTTERWORTH
                       ? run_butterworth(w, &job, first, last, np, longest)
                       : run_spline(w, &job, first, last, np, longest);
          if (status != AD_OK) {
            ad_error_set(err, status, "frames %zu-%zu: smoothing failed (%s)", first, last,
                         ad_status_str(status));
            break;
          }
          n_runs++;
          n_filled += (int)(len - np);
          if (valid)
            memset(valid + first, 1, len);
        }
      }
      f = last + 1;
    }
  }
  if (status == AD_OK && best_len == 0)
    status = ad_error_set(err, AD_ERR_DEGENERATE,
                          "seen in no stretch of %d frames or more (gaps of up to %d frames "
                          "bridged, at least 4 frames seen): digitise or track it further",
                          opt->min_run_frames, opt->max_gap_frames);
  if (status == AD_OK) {
    int excluded = 0;
    for (size_t f = 0; f < n; f++)
      excluded += !isfinite(s[f]);
    for (size_t sig = 0; sig < n_sig; sig++) {
      job.rep[sig].n_runs = n_runs;
      job.rep[sig].n_filled = n_filled;
      job.rep[sig].n_excluded = excluded;
    }
  }
  free(job.score);
  free(job.knot_of);
  free(job.cur);
  free(job.alpha);
  if (job.rep != rep && job.rep != &local)
    free(job.rep);
  return status;
}

AdStatus ad_smooth(AdSmoother *w, const AdSmoothOptions *opt, double rate_hz, size_t n,
                   const double *y, const unsigned char *present, double *s, double *sd,
                   double *sdd, unsigned char *valid, AdSmoothReport *rep, AdError *err)
{
  return ad_smooth_many(w, opt, rate_hz, n, 1, y, present, s, sd, sdd, valid, rep, err);
}
