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
 * around it (in log α, log V); the signal is then fitted at that α.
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
  AdSmoothOptions o = {AD_SMOOTH_SPLINE_GCV, 3, 15.0, 10, 8};
  return o;
}

AdSmoother *ad_smoother_new(size_t n_max)
{
  if (n_max < 4)
    n_max = 4;
  AdSmoother *w = calloc(1, sizeof *w);
  if (!w)
    return NULL;
  w->n_max = n_max;
  double **one[] = {&w->h, &w->rhs, &w->t, &w->y, &w->g, &w->gam, &w->fill};
  double **three[] = {&w->ab, &w->qq, &w->sb, &w->pad_a, &w->pad_b};
  double **band[] = {&w->bs_val, &w->bs_d1, &w->bs_d2, &w->bs_btb,
                     &w->bs_om,  &w->bs_fac, &w->bs_inv};
  size_t nb = n_max + 2 * SM_MAX_DEGREE;
  int ok = 1;
  for (size_t i = 0; i < sizeof one / sizeof one[0]; i++)
    ok &= (*one[i] = malloc(sizeof(double) * n_max)) != NULL;
  for (size_t i = 0; i < sizeof three / sizeof three[0]; i++)
    ok &= (*three[i] = malloc(sizeof(double) * 3 * n_max)) != NULL;
  for (size_t i = 0; i < sizeof band / sizeof band[0]; i++)
    ok &= (*band[i] = malloc(sizeof(double) * SM_BW * nb)) != NULL;
  ok &= (w->bs_tau = malloc(sizeof(double) * (nb + SM_BW))) != NULL;
  ok &= (w->bs_coef = malloc(sizeof(double) * nb)) != NULL;
  ok &= (w->bs_span = malloc(sizeof(size_t) * n_max)) != NULL;
  if (!ok) {
    ad_smoother_free(w);
    return NULL;
  }
  return w;
}

void ad_smoother_free(AdSmoother *w)
{
  if (!w)
    return;
  double *all[] = {w->h,      w->rhs,    w->t,      w->y,     w->g,      w->gam,
                   w->fill,   w->ab,     w->qq,     w->sb,    w->pad_a,  w->pad_b,
                   w->bs_val, w->bs_d1,  w->bs_d2,  w->bs_btb, w->bs_om, w->bs_fac,
                   w->bs_inv, w->bs_tau, w->bs_coef};
  for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
    free(all[i]);
  free(w->bs_span);
  free(w);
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
  AdStatus gst = sm_gcv_choose(w, &run, u_lo, step,
                               log(ad_spline_alpha_from_cutoff(m, GCV_START_HZ, dt)),
                               job->score, bestk);
  if (gst != AD_OK)
    return gst;
  for (size_t sig = 0; sig < job->n_sig; sig++) {
    const double *sc = job->score + sig * GCV_GRID;
    int best = bestk[sig];
    double u = u_lo + step * best;
    if (best > 0 && best < GCV_GRID - 1 && sc[best - 1] < HUGE_VAL && sc[best + 1] < HUGE_VAL &&
        sc[best] > 0.0) {
      /* Vertex of the parabola through the three log V values. */
      double a = log(sc[best - 1]), b = log(sc[best]), c = log(sc[best + 1]);
      double den = a - 2.0 * b + c;
      if (den > 0.0)
        u += 0.5 * step * (a - c) / den;
    }
    double alpha = exp(u);
    /* The trace only feeds the report (degrees of freedom). */
    double *tr = longest ? &trace : NULL;
    AdStatus st = sm_factor(w, alpha, tr);
    if (st != AD_OK) { /* fall back on the grid point itself */
      alpha = exp(u_lo + step * best);
      st = sm_factor(w, alpha, tr);
    }
    gather(w, job, sig, first, last);
    if (st == AD_OK)
      st = sm_solve(w, w->y, w->g);
    if (st != AD_OK)
      return st;
    emit(w, job, sig, first, last);
    if (longest)
      report(job, sig, m, alpha, trace, np);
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
  Job job = {opt, rate_hz, n, n_sig, y, s, sd, sdd, rep ? rep : &local, NULL, NULL, NULL};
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
  if (!job.score || !job.knot_of || !job.cur) {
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
                          "no run of at least %d frames with 4 samples to smooth",
                          opt->min_run_frames);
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
