/* trial_metrics.c — ad_metrics_trial(): the phases of a trial and, per
 * phase and for the whole trial, reach speed, SPARC, peaks and RMS of the
 * torques and clinical moments, angle ranges, joint powers and work.
 *
 * Pipeline position: metrics (metrics.h); the CLI's summary, the results
 * screen and the report call it on an analysis or on stored series.
 */
#include "armdyn/metrics.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  const AdMetricsInput *in;
  const AdMetricsOptions *opt;
  const unsigned char *valid; /* NULL = all valid */
  const double *speed;        /* n, NaN where not usable */
  const double *power;        /* n × AD_N_POWERS, or NULL */
  double *sparc_work;
} Ctx;

static int ok(const Ctx *c, size_t i) { return !c->valid || c->valid[i]; }

/* ∫ x dt by trapezoids over consecutive usable frames; pos/neg parts. */
static void integrate(double *pos, double *neg, const double *t, const double *x, size_t stride,
                      size_t first, size_t last)
{
  double p = 0.0, q = 0.0;
  for (size_t i = first; i < last; i++) {
    double a = x[i * stride], b = x[(i + 1) * stride];
    if (!isfinite(a) || !isfinite(b))
      continue;
    double h = 0.5 * (t[i + 1] - t[i]);
    p += h * (fmax(a, 0.0) + fmax(b, 0.0));
    q += h * (fmin(a, 0.0) + fmin(b, 0.0));
  }
  *pos = p;
  if (neg)
    *neg = q;
}

static double phase_sparc(const Ctx *c, size_t first, size_t last)
{
  size_t m = last - first + 1;
  for (size_t i = first; i <= last; i++)
    if (!isfinite(c->speed[i]))
      return NAN; /* a gap inside: the spectrum of made-up samples means nothing */
  const double *t = c->in->time_s;
  if (m < 8 || !(t[last] > t[first]))
    return NAN;
  double rate = (double)(m - 1) / (t[last] - t[first]);
  return ad_sparc(c->speed + first, m, rate, c->opt->sparc_fmax_hz, c->opt->sparc_threshold,
                  c->opt->sparc_pad_level, c->sparc_work);
}

static void fill_phase(AdPhaseMetrics *ph, const Ctx *c)
{
  const AdMetricsInput *in = c->in;
  const double *t = in->time_s;
  size_t a = ph->first, b = ph->last;
  ph->duration_s = ph->end_s - ph->start_s;
  AdSignalStats sp;
  ad_signal_stats(&sp, t, c->speed, 1, NULL, a, b);
  ph->peak_speed_m_s = sp.max;
  ph->t_peak_speed_s = sp.t_max_s;
  ph->time_to_peak_s = sp.n ? sp.t_max_s - ph->start_s : (double)NAN;
  if (sp.n) {
    integrate(&ph->path_length_m, NULL, t, c->speed, 1, a, b);
    ph->mean_speed_m_s = ph->duration_s > 0 ? ph->path_length_m / ph->duration_s : (double)NAN;
    ph->n_speed_peaks = ad_metrics_speed_peaks(c->speed, a, b, c->opt->peak_prominence_fraction);
  } else {
    ph->path_length_m = ph->mean_speed_m_s = NAN;
    ph->n_speed_peaks = 0;
  }
  ph->sparc = sp.n ? phase_sparc(c, a, b) : (double)NAN;
  for (int k = 0; k < AD_NTORQUE; k++)
    ad_signal_stats(&ph->torque[k], t, in->torque ? in->torque + k : NULL, AD_NTORQUE, c->valid,
                    a, b);
  for (int k = 0; k < AD_N_MOMENTS; k++)
    ad_signal_stats(&ph->moment[k], t, in->moment ? in->moment + k : NULL, AD_N_MOMENTS,
                    c->valid, a, b);
  for (int k = 0; k < AD_N_JOINT_ANGLES; k++)
    ad_signal_stats(&ph->angle[k], t, in->angle ? in->angle + k : NULL, AD_N_JOINT_ANGLES,
                    c->valid, a, b);
  for (int k = 0; k < AD_N_POWERS; k++) {
    ad_signal_stats(&ph->power[k], t, c->power ? c->power + k : NULL, AD_N_POWERS, c->valid, a,
                    b);
    if (c->power) {
      integrate(&ph->work_pos_J[k], &ph->work_neg_J[k], t, c->power + k, AD_N_POWERS, a, b);
      ph->work_net_J[k] = ph->work_pos_J[k] + ph->work_neg_J[k];
    } else {
      ph->work_pos_J[k] = ph->work_neg_J[k] = ph->work_net_J[k] = NAN;
    }
  }
}

static AdStatus check_input(const AdMetricsInput *in, AdError *err)
{
  if (!in->time_s || in->n_frames < 2)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "metrics: need the time of at least 2 frames");
  for (size_t i = 0; i < in->n_frames; i++) {
    if (!isfinite(in->time_s[i]) || (i > 0 && !(in->time_s[i] > in->time_s[i - 1]))) {
      if (err)
        err->frame = (long)i;
      return ad_error_set(err, AD_ERR_BAD_INPUT,
                          "metrics: frame %zu: time %g s is not finite or not after the "
                          "previous frame's",
                          i, in->time_s[i]);
    }
  }
  return AD_OK;
}

AdStatus ad_metrics_trial(AdTrialMetrics *out, const AdMetricsInput *in,
                          const AdMetricsOptions *opt, AdError *err)
{
  AD_ASSERT(out && in);
  AdMetricsOptions dflt = ad_metrics_default_options();
  if (!opt)
    opt = &dflt;
  memset(out, 0, sizeof *out);
  out->primary = -1;
  AdStatus st = check_input(in, err);
  if (st != AD_OK)
    return st;
  size_t n = in->n_frames;
  int need_rate = in->angle && !in->angle_rate;
  int have_power = in->angle && in->moment;
  size_t n_sparc = ad_sparc_work_size(n, opt->sparc_pad_level);
  size_t total = n + (need_rate ? n * AD_N_JOINT_ANGLES : 0) +
                 (have_power ? n * AD_N_POWERS : 0) + n_sparc;
  double *buf = malloc(sizeof(double) * total);
  if (!buf)
    return ad_error_set(err, AD_ERR_NOMEM, "metrics: out of memory for %zu frames", n);
  double *speed = buf, *rate = buf + n;
  double *power = rate + (need_rate ? n * AD_N_JOINT_ANGLES : 0);
  double *work = power + (have_power ? n * AD_N_POWERS : 0);
  Ctx c = {in, opt, in->valid, speed, have_power ? power : NULL, work};

  if (in->hand_speed) {
    for (size_t i = 0; i < n; i++)
      speed[i] = ok(&c, i) && isfinite(in->hand_speed[i]) ? in->hand_speed[i] : (double)NAN;
  } else if (in->hand) {
    ad_metrics_hand_speed(speed, in->time_s, in->hand, in->valid, n);
  } else {
    for (size_t i = 0; i < n; i++)
      speed[i] = NAN;
  }
  if (need_rate)
    ad_metrics_angle_rates(rate, in->time_s, in->angle, in->valid, n);
  if (have_power)
    ad_metrics_joint_power(power, in->moment, in->angle, need_rate ? rate : in->angle_rate,
                           in->valid, n);

  out->n_frames = n;
  size_t first = n, last = 0;
  for (size_t i = 0; i < n; i++)
    if (ok(&c, i)) {
      out->n_valid++;
      if (first == n)
        first = i;
      last = i;
    }
  out->peak_hand_speed_m_s = out->t_peak_hand_speed_s = out->movement_time_s = NAN;
  out->time_to_peak_speed_s = out->sparc = out->speed_threshold_m_s = NAN;
  if (out->n_valid == 0) {
    out->trial.start_s = out->trial.end_s = out->trial.duration_s = NAN;
    free(buf);
    return AD_OK;
  }
  out->trial.first = first;
  out->trial.last = last;
  out->trial.start_s = in->time_s[first];
  out->trial.end_s = in->time_s[last];
  fill_phase(&out->trial, &c);

  out->n_phases = ad_metrics_phases(out->phase, AD_METRICS_MAX_PHASES, &out->speed_threshold_m_s,
                                    in->time_s, speed, n, opt);
  double best = -1.0;
  for (size_t p = 0; p < out->n_phases; p++) {
    fill_phase(&out->phase[p], &c);
    if (out->phase[p].peak_speed_m_s > best) {
      best = out->phase[p].peak_speed_m_s;
      out->primary = (int)p;
    }
  }
  if (out->primary >= 0) {
    const AdPhaseMetrics *pp = &out->phase[out->primary];
    out->peak_hand_speed_m_s = pp->peak_speed_m_s;
    out->t_peak_hand_speed_s = pp->t_peak_speed_s;
    out->movement_time_s = pp->duration_s;
    out->time_to_peak_speed_s = pp->time_to_peak_s;
    out->n_speed_peaks = pp->n_speed_peaks;
    out->sparc = pp->sparc;
  }
  free(buf);
  return AD_OK;
}
