/* metrics_input.c — the stable names of the metrics' signals, the default
 * options, and an AdAnalysis seen as the plain arrays of AdMetricsInput.
 *
 * Pipeline position: the entry of the metrics stage (metrics.h), between
 * the analysis (analysis.h) and the statistics of the other files here.
 */
#include "armdyn/metrics.h"

#include <math.h>
#include <string.h>

static const char *const moment_names[AD_N_MOMENTS] = {
    "shoulder_flexion", "shoulder_abduction", "shoulder_int_rotation", "elbow_flexion",
    "elbow_pronation",  "wrist_flexion",      "wrist_radial_dev"};
static const char *const torque_names[AD_NTORQUE] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                                     "T21x2", "T32y2", "T32z2"};
static const char *const angle_names[AD_N_JOINT_ANGLES] = {
    "shoulder_flexion", "shoulder_abduction", "shoulder_rotation", "elbow_flexion",
    "pronation",        "wrist_flexion",      "wrist_deviation"};
static const char *const power_names[AD_N_POWERS] = {"shoulder", "elbow_flexion", "pronation",
                                                     "wrist_flexion", "wrist_deviation"};

const char *ad_moment_name(int k) { return k >= 0 && k < AD_N_MOMENTS ? moment_names[k] : NULL; }
const char *ad_torque_name(int k) { return k >= 0 && k < AD_NTORQUE ? torque_names[k] : NULL; }
const char *ad_angle_name(int k)
{
  return k >= 0 && k < AD_N_JOINT_ANGLES ? angle_names[k] : NULL;
}
const char *ad_power_name(int k) { return k >= 0 && k < AD_N_POWERS ? power_names[k] : NULL; }

int ad_moment_index(const char *name)
{
  for (int k = 0; name && k < AD_N_MOMENTS; k++)
    if (strcmp(name, moment_names[k]) == 0)
      return k;
  return -1;
}

AdMetricsOptions ad_metrics_default_options(void)
{
  AdMetricsOptions o;
  o.onset_fraction = 0.05;
  o.floor_m_s = 0.02;
  o.min_phase_s = 0.10;
  o.merge_gap_s = 0.10;
  o.peak_prominence_fraction = 0.05;
  o.sparc_fmax_hz = 10.0;
  o.sparc_threshold = 0.05;
  o.sparc_pad_level = 4;
  return o;
}

void ad_metrics_input_from_analysis(AdMetricsInput *in, double *moment_buf, const AdAnalysis *a)
{
  memset(in, 0, sizeof *in);
  size_t n = a->n_frames;
  for (size_t f = 0; f < n; f++) {
    const AdJointMoments *m = &a->moments[f];
    const double v[AD_N_MOMENTS] = {m->shoulder_flexion, m->shoulder_abduction,
                                    m->shoulder_int_rotation, m->elbow_flexion,
                                    m->elbow_pronation, m->wrist_flexion, m->wrist_radial_dev};
    for (int k = 0; k < AD_N_MOMENTS; k++)
      moment_buf[f * AD_N_MOMENTS + (size_t)k] = a->valid[f] ? v[k] : (double)NAN;
  }
  in->n_frames = n;
  in->time_s = a->time_s;
  in->valid = a->valid;
  in->angle = a->angle;
  /* The consistent path has analytic rates of the fitted angles; the raw
   * path has none (NaN): differences then. */
  in->angle_rate = NULL;
  for (size_t f = 0; a->kin && a->kin->theta_d && f < n; f++)
    if (a->valid[f]) {
      if (isfinite(a->kin->theta_d[f * AD_N_JOINT_ANGLES]))
        in->angle_rate = a->kin->theta_d;
      break;
    }
  in->moment = moment_buf;
  in->torque = a->torque;
  in->hand = a->hand_lab;
  in->hand_speed = a->hand_speed;
  in->shoulder = ad_static_to_lab(&a->static_trial, ad_v3(0, 0, 0));
}
