/* smooth.c — ad_smooth(): gaps, runs and the choice of smoother for one
 * sampled signal (see smooth.h).
 *
 * Pipeline position: called per marker coordinate (raw kinematics) or per
 * joint angle (consistent kinematics) before poses and inverse dynamics.
 *
 * A signal is split into runs of present samples separated by gaps longer
 * than max_gap_frames. Each run is smoothed on its own: the spline is
 * fitted on the run's present samples (unequal knot spacing across short
 * gaps is native to Reinsch's form) and evaluated at every frame of the run,
 * which fills the short gaps; the Butterworth needs equal spacing, so the
 * short gaps of a run are first interpolated by the natural cubic spline
 * (α = 0) through the present samples. Frames outside every run are
 * excluded: NaN and valid = 0.
 */
#include "armdyn/smooth.h"
#include "smoother.h"

#include <math.h>
#include <stdlib.h>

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
  double **band[] = {&w->bs_val, &w->bs_btb, &w->bs_om, &w->bs_fac, &w->bs_inv};
  size_t nb = n_max + 2 * SM_MAX_DEGREE;
  int ok = 1;
  for (size_t i = 0; i < sizeof one / sizeof one[0]; i++)
    ok &= (*one[i] = malloc(sizeof(double) * n_max)) != NULL;
  for (size_t i = 0; i < sizeof three / sizeof three[0]; i++)
    ok &= (*three[i] = malloc(sizeof(double) * 3 * n_max)) != NULL;
  for (size_t i = 0; i < sizeof band / sizeof band[0]; i++)
    ok &= (*band[i] = malloc(sizeof(double) * SM_BW * nb)) != NULL;
  ok &= (w->bs_tau = malloc(sizeof(double) * (nb + SM_BW))) != NULL;
  ok &= (w->bs_bty = malloc(sizeof(double) * nb)) != NULL;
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
  free(w->h);
  free(w->rhs);
  free(w->t);
  free(w->y);
  free(w->g);
  free(w->gam);
  free(w->fill);
  free(w->ab);
  free(w->qq);
  free(w->sb);
  free(w->pad_a);
  free(w->pad_b);
  free(w->bs_val);
  free(w->bs_btb);
  free(w->bs_om);
  free(w->bs_fac);
  free(w->bs_inv);
  free(w->bs_tau);
  free(w->bs_bty);
  free(w->bs_coef);
  free(w->bs_span);
  free(w);
}

static void put(double *a, size_t i, double v)
{
  if (a)
    a[i] = v;
}

/* Smooths frames first..last (a run); present flags mark the knots. */
static AdStatus smooth_run(AdSmoother *w, const AdSmoothOptions *opt, double rate_hz,
                           size_t first, size_t last, const double *y,
                           const unsigned char *present, double *s, double *sd, double *sdd,
                           AdSmoothReport *rep, int longest)
{
  size_t np = 0;
  for (size_t f = first; f <= last; f++)
    if (!present || present[f]) {
      w->t[np] = (double)f / rate_hz;
      w->y[np] = y[f];
      np++;
    }
  double dt = 1.0 / rate_hz;
  AdStatus st = AD_OK;
  double alpha = 0.0, trace = 0.0;
  if (opt->method == AD_SMOOTH_BUTTERWORTH) {
    size_t len = last - first + 1;
    if (np < len) {
      st = ad_spline_fit(w, np, w->t, w->y, 0.0, w->g, w->gam, NULL);
      if (st != AD_OK)
        return st;
      for (size_t f = first; f <= last; f++)
        ad_spline_eval(np, w->t, w->g, w->gam, (double)f / rate_hz, &w->fill[f - first], NULL,
                       NULL);
    } else {
      for (size_t f = first; f <= last; f++)
        w->fill[f - first] = y[f];
    }
    /* pad_a/pad_b are the filter's; the outputs go straight to s, sd, sdd. */
    st = ad_butterworth(w, len, w->fill, rate_hz, opt->cutoff_hz, s + first,
                        sd ? sd + first : NULL, sdd ? sdd + first : NULL);
    if (st == AD_OK && longest) {
      rep->cutoff_hz = opt->cutoff_hz;
      rep->alpha = 0.0;
      rep->dof = 0.0;
    }
    return st;
  }
  int m = opt->spline_m;
  if (opt->method == AD_SMOOTH_SPLINE_GCV) {
    /* Below about one cycle per run the spline is the null-space polynomial
     * already; lower cut-offs only make the band system ill-conditioned. */
    double fc_min = fmax(0.05, rate_hz / (double)(last - first + 1));
    st = sm_fit_gcv(w, m, np, w->t, w->y, fc_min, 0.4 * rate_hz, &alpha, &trace);
  } else {
    alpha = ad_spline_alpha_from_cutoff(m, opt->cutoff_hz, dt);
    st = sm_fit(w, m, np, w->t, w->y, alpha, &trace);
  }
  if (st != AD_OK)
    return st;
  if (longest) {
    rep->alpha = alpha;
    rep->cutoff_hz = ad_spline_cutoff_from_alpha(m, alpha, dt);
    rep->dof = (double)np - trace;
  }
  for (size_t f = first; f <= last; f++) {
    double v, d, dd;
    sm_eval(w, m, np, w->t, (double)f / rate_hz, &v, &d, &dd);
    s[f] = v;
    put(sd, f, d);
    put(sdd, f, dd);
  }
  return AD_OK;
}

AdStatus ad_smooth(AdSmoother *w, const AdSmoothOptions *opt, double rate_hz, size_t n,
                   const double *y, const unsigned char *present, double *s, double *sd,
                   double *sdd, unsigned char *valid, AdSmoothReport *rep, AdError *err)
{
  AD_ASSERT(w && opt && y && s);
  AdSmoothReport local;
  if (!rep)
    rep = &local;
  AdSmoothReport zero = {0};
  *rep = zero;
  if (!(rate_hz > 0.0) || !isfinite(rate_hz))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "sample rate %g Hz is not positive", rate_hz);
  if (n > w->n_max)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "%zu samples exceed the workspace (%zu)", n,
                        w->n_max);
  if (opt->method != AD_SMOOTH_BUTTERWORTH && opt->spline_m != 2 && opt->spline_m != 3)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "spline order M = %d: only 2 (cubic) and 3 "
                        "(quintic) are available", opt->spline_m);
  if (opt->max_gap_frames < 0 || opt->min_run_frames < 4)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "gap length %d must be >= 0 and minimum run %d frames >= 4",
                        opt->max_gap_frames, opt->min_run_frames);
  if (opt->method != AD_SMOOTH_SPLINE_GCV &&
      (!(opt->cutoff_hz > 0.0) || !(opt->cutoff_hz < 0.4 * rate_hz)))
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "cut-off %g Hz must be above 0 and below %g Hz (0.4 x the rate)",
                        opt->cutoff_hz, 0.4 * rate_hz);
  for (size_t f = 0; f < n; f++)
    if ((!present || present[f]) && !isfinite(y[f])) {
      if (err)
        err->frame = (long)f;
      return ad_error_set(err, AD_ERR_BAD_INPUT, "frame %zu: sample is not a finite number", f);
    }
  for (size_t f = 0; f < n; f++) {
    s[f] = NAN;
    put(sd, f, NAN);
    put(sdd, f, NAN);
    if (valid)
      valid[f] = 0;
  }
  /* Find the runs; remember the longest for the report. */
  size_t best_first = 0, best_len = 0;
  for (int pass = 0; pass < 2; pass++) {
    size_t f = 0;
    while (f < n) {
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
          AdStatus st = smooth_run(w, opt, rate_hz, first, last, y, present, s, sd, sdd, rep,
                                   first == best_first);
          if (st != AD_OK)
            return ad_error_set(err, st, "frames %zu-%zu: smoothing failed (%s)", first, last,
                                ad_status_str(st));
          rep->n_runs++;
          rep->n_filled += (int)(len - np);
          if (valid)
            for (size_t k = first; k <= last; k++)
              valid[k] = 1;
        }
      }
      f = last + 1;
    }
  }
  if (best_len == 0)
    return ad_error_set(err, AD_ERR_DEGENERATE,
                        "no run of at least %d frames with 4 samples to smooth",
                        opt->min_run_frames);
  int excluded = 0;
  for (size_t f = 0; f < n; f++)
    excluded += !isfinite(s[f]);
  rep->n_excluded = excluded;
  return AD_OK;
}
