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
 *
 * This file finds the runs and hands each to smooth_run.c, which smooths
 * it (Butterworth, or spline at a given cut-off or by GCV).
 */
#include "armdyn/smooth.h"
#include "smooth_run.h"
#include "smoother.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { GCV_GRID = SM_GCV_GRID };

AdSmoothOptions ad_smooth_default_options(void)
{
  AdSmoothOptions o = {AD_SMOOTH_SPLINE_GCV, 3, 15.0, 10, 8, NULL, NULL, NULL, NULL, NULL};
  return o;
}

/* Frames [from, to) of every signal excluded: NaN (a run's frames are
 * all written by its smoothing, so only the frames outside the runs are
 * filled). */
static void nan_fill(const SmJob *job, size_t from, size_t to)
{
  for (size_t sig = 0; sig < job->n_sig; sig++)
    for (size_t f = from; f < to; f++) {
      size_t i = sig * job->n + f;
      job->s[i] = NAN;
      if (job->sd)
        job->sd[i] = NAN;
      if (job->sdd)
        job->sdd[i] = NAN;
    }
}

static AdStatus smooth_many(AdSmoother *w, const AdSmoothOptions *opt, const double *fixed_hz,
                            double rate_hz, size_t n, size_t n_sig, const double *y,
                            const unsigned char *present, double *s, double *sd, double *sdd,
                            unsigned char *valid, AdSmoothReport *rep, AdError *err)
{
  AD_ASSERT(w && opt && y && s && n_sig >= 1);
  if (fixed_hz && opt->method == AD_SMOOTH_BUTTERWORTH)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "a cut-off per signal needs a spline smoother");
  for (size_t sig = 0; fixed_hz && sig < n_sig; sig++)
    if (!(fixed_hz[sig] > 0.0) || !(fixed_hz[sig] < 0.4 * rate_hz))
      return ad_error_set(err, AD_ERR_BAD_INPUT,
                          "signal %zu: cut-off %g Hz must be above 0 and below %g Hz (0.4 x "
                          "the rate)",
                          sig + 1, fixed_hz[sig], 0.4 * rate_hz);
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
  SmJob job = {opt,  rate_hz, n,    n_sig, y,   s,   sd,      sdd, rep ? rep : &local,
               NULL, NULL,    NULL, NULL,  fixed_hz};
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
  if (valid)
    memset(valid, 0, n);
  /* Find the runs (pass 0), remember the longest for the report, then
   * smooth them (pass 1). */
  size_t best_first = 0, best_len = 0, done = 0; /* frames before done: written */
  int n_runs = 0, n_filled = 0;
  AdStatus status = AD_OK;
  for (int pass = 0; pass < 2 && status == AD_OK; pass++) {
    size_t f = 0, first, last, np;
    while (status == AD_OK &&
           ad_smooth_next_run(present, 1, n, f, opt->max_gap_frames, &first, &last, &np)) {
      size_t len = last - first + 1;
      if (ad_smooth_run_kept(opt, first, last, np)) {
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
          nan_fill(&job, done, first); /* frames outside every run */
          done = first;
          int longest = first == best_first;
          status = opt->method == AD_SMOOTH_BUTTERWORTH
                       ? sm_run_butterworth(w, &job, first, last, np, longest)
                       : sm_run_spline(w, &job, first, last, np, longest);
          if (status != AD_OK) {
            ad_error_set(err, status, "frames %zu-%zu: smoothing failed (%s)", first, last,
                         ad_status_str(status));
            break;
          }
          done = last + 1;
          n_runs++;
          n_filled += (int)(len - np);
          if (valid)
            memset(valid + first, 1, len);
        }
      }
      f = last + 1;
    }
  }
  nan_fill(&job, done, n);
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

AdStatus ad_smooth_many(AdSmoother *w, const AdSmoothOptions *opt, double rate_hz, size_t n,
                        size_t n_sig, const double *y, const unsigned char *present, double *s,
                        double *sd, double *sdd, unsigned char *valid, AdSmoothReport *rep,
                        AdError *err)
{
  return smooth_many(w, opt, NULL, rate_hz, n, n_sig, y, present, s, sd, sdd, valid, rep, err);
}

AdStatus ad_smooth_many_at(AdSmoother *w, const AdSmoothOptions *opt, const double *cutoff_hz,
                           double rate_hz, size_t n, size_t n_sig, const double *y,
                           const unsigned char *present, double *s, double *sd, double *sdd,
                           unsigned char *valid, AdSmoothReport *rep, AdError *err)
{
  AD_ASSERT(cutoff_hz);
  return smooth_many(w, opt, cutoff_hz, rate_hz, n, n_sig, y, present, s, sd, sdd, valid, rep,
                     err);
}

int ad_smooth_next_run(const unsigned char *present, size_t stride, size_t n, size_t f,
                       int max_gap_frames, size_t *first, size_t *last, size_t *n_present)
{
  while (f < n && present && !present[f * stride])
    f++;
  if (f >= n)
    return 0;
  size_t end = f, np = 1;
  for (size_t g = f + 1; g < n; g++) {
    if (present && !present[g * stride])
      continue;
    if (g - end - 1 > (size_t)max_gap_frames)
      break;
    end = g;
    np++;
  }
  *first = f;
  *last = end;
  *n_present = np;
  return 1;
}

AdStatus ad_smooth(AdSmoother *w, const AdSmoothOptions *opt, double rate_hz, size_t n,
                   const double *y, const unsigned char *present, double *s, double *sd,
                   double *sdd, unsigned char *valid, AdSmoothReport *rep, AdError *err)
{
  return ad_smooth_many(w, opt, rate_hz, n, 1, y, present, s, sd, sdd, valid, rep, err);
}
