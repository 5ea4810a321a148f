/* ad-analysis-record.c — an analysis run as the record the store keeps
 * (ad-trial-analyse.h): the torques, joint angles, rcond, the hand's and
 * the shoulder's paths and speeds, the clinical moments, the frames eq. 30
 * flagged as series, their peaks, the metrics' figures, and the subject
 * model and the static trial's lab checks in the parameters.
 *
 * Pipeline position: after ad_analysis_run, the last stage of
 * ad_trial_analyse and of `armdyn-cli analyse --trial` (which stores what
 * it computed from files). */
#include "ad-db-private.h"
#include "ad-trial-analyse.h"

#include "config.h"

#include "armdyn/forward_kinematics.h"
#include "armdyn/metrics.h"
#include "armdyn/workspace.h"

#include <math.h>
#include <string.h>

/* Largest |value| of a series and when. */
static void add_peak(AdAnalysisRecord *r, const AdAnalysis *a, const double *v, size_t stride,
                     const char *name, const char *unit)
{
  double best = 0.0, at = NAN;
  gboolean any = FALSE;
  for (size_t i = 0; i < a->n_frames; i++)
    if (a->valid[i] && isfinite(v[i * stride]) && (!any || fabs(v[i * stride]) > fabs(best))) {
      best = v[i * stride];
      at = a->time_s[i];
      any = TRUE;
    }
  if (any)
    ad_analysis_record_add_peak(r, name, unit, best, at);
}

/* The metrics' own figures (core metrics.h, workspace.h: the same calls
 * as `analyse --summary`, app/cli/cli-summary.c) beside the moments'
 * peaks: movement time, time to peak hand speed, speed peaks, SPARC,
 * workspace volume and reach. A figure that does not exist (no movement
 * phase, fewer than 4 hand positions) is not stored. */
static void add_metric_peaks(AdAnalysisRecord *r, const AdAnalysis *a)
{
  size_t n = a->n_frames;
  double *mom = g_new(double, n * AD_N_MOMENTS + 1);
  AdMetricsInput in;
  ad_metrics_input_from_analysis(&in, mom, a);
  AdMetricsOptions mo = ad_metrics_default_options();
  AdTrialMetrics *m = g_new0(AdTrialMetrics, 1);
  gboolean have_metrics = ad_metrics_trial(m, &in, &mo, NULL) == AD_OK;
  g_free(mom);
  AdWorkspaceTrial wt = {a->hand_lab, a->valid, n, in.shoulder};
  AdWorkspaceMetrics *w = g_new0(AdWorkspaceMetrics, 1);
  gboolean have_ws = ad_workspace_metrics(w, NULL, &wt, 1, NULL) == AD_OK;
  const struct {
    const char *name, *unit;
    gboolean ok;
    double v;
  } rows[] = {
      {"movement time", "s", have_metrics, m->movement_time_s},
      {"time to peak hand speed", "s", have_metrics, m->time_to_peak_speed_s},
      {"hand speed peaks", "1", have_metrics && m->primary >= 0, (double)m->n_speed_peaks},
      {"SPARC smoothness", "1", have_metrics, m->sparc},
      {"workspace volume", "m3", have_ws, w->volume_m3},
      {"reach max", "m", have_ws, w->reach_max_m},
  };
  for (size_t i = 0; i < G_N_ELEMENTS(rows); i++)
    if (rows[i].ok && isfinite(rows[i].v))
      ad_analysis_record_add_peak(r, rows[i].name, rows[i].unit, rows[i].v, NAN);
  g_free(m);
  g_free(w);
}

/* A path of n points (m) as the series names[0..2] of its x, y, z; v
 * holds n values. */
static void add_path(AdAnalysisRecord *r, const char *const names[3], const AdVec3 *p, size_t n,
                     double t0, double rate, double *v)
{
  for (int k = 0; k < 3; k++) {
    for (size_t i = 0; i < n; i++)
      v[i] = k == 0 ? p[i].x : k == 1 ? p[i].y : p[i].z;
    ad_analysis_record_add_series(r, names[k], "m", t0, rate, v, n);
  }
}

/* Whether the stored options (one a line, "--key=value" or "--key") have key. */
static gboolean has_option(const char *parameters, const char *key)
{
  size_t n = strlen(key);
  for (const char *l = parameters; l && *l; l = strchr(l, '\n') ? strchr(l, '\n') + 1 : "")
    if (strncmp(l, key, n) == 0 && (l[n] == '=' || l[n] == '\n' || l[n] == '\0'))
      return TRUE;
  return FALSE;
}

AdAnalysisRecord *ad_analysis_record_from_run(const AdAnalysis *a, gint64 trial_id,
                                              const char *parameters)
{
  static const char *const torques[AD_NTORQUE] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                                  "T21x2", "T32y2", "T32z2"};
  static const char *const angles[AD_N_JOINT_ANGLES] = {
      "shoulder_flexion", "shoulder_abduction", "shoulder_rotation", "elbow_flexion",
      "pronation",        "wrist_flexion",      "wrist_deviation"};
  AdAnalysisRecord *r = ad_analysis_record_new();
  r->trial_id = trial_id;
  r->parameters = g_strdup(parameters);
  r->engine_version = g_strdup("armdyn " PACKAGE_VERSION);
  size_t n = a->n_frames;
  double t0 = n ? a->time_s[0] : 0.0;
  double rate = a->rate_hz > 0 ? a->rate_hz : 1.0;
  double *v = g_new(double, n ? n : 1);
  for (int j = 0; j < AD_NTORQUE; j++) {
    for (size_t i = 0; i < n; i++)
      v[i] = a->valid[i] ? a->torque[i * AD_NTORQUE + (size_t)j] : (double)NAN;
    ad_analysis_record_add_series(r, torques[j], "N.m", t0, rate, v, n);
    gchar *peak = g_strdup_printf("peak %s", torques[j]);
    add_peak(r, a, a->torque + j, AD_NTORQUE, peak, "N.m");
    g_free(peak);
  }
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++) {
    for (size_t i = 0; i < n; i++)
      v[i] = a->valid[i] ? a->angle[i * AD_N_JOINT_ANGLES + (size_t)j] : (double)NAN;
    ad_analysis_record_add_series(r, angles[j], "rad", t0, rate, v, n);
  }
  for (size_t i = 0; i < n; i++)
    v[i] = a->valid[i] ? a->id[i].rcond : (double)NAN;
  ad_analysis_record_add_series(r, "rcond", "1", t0, rate, v, n);
  const char *axes[3] = {"hand_x", "hand_y", "hand_z"};
  add_path(r, axes, a->hand_lab, n, t0, rate, v);
  ad_analysis_record_add_series(r, "hand_speed", "m/s", t0, rate, a->hand_speed, n);
  /* The shoulder centre's path (issue 10: moving with its marker, or fixed). */
  const char *sh_axes[3] = {"shoulder_x", "shoulder_y", "shoulder_z"};
  add_path(r, sh_axes, a->shoulder_lab, n, t0, rate, v);
  ad_analysis_record_add_series(r, "shoulder_speed", "m/s", t0, rate, a->shoulder_speed, n);
  add_peak(r, a, a->hand_speed, 1, "peak hand speed", "m/s");
  /* The clinical moments (joint_moments.h, the series names of
   * ui/render/ad-arm-plots.c) with their peaks, the frames eq. 30 flagged,
   * the effective smoothing cut-off and the subject model (then the
   * shoulder centre in the lab frame), so that the results screen and the
   * report can give % of norm and evaluate car controls from the store
   * alone. */
  static const char *const moments[7] = {
    "shoulder_flexion_moment", "shoulder_abduction_moment", "shoulder_int_rotation_moment",
    "elbow_flexion_moment", "elbow_pronation_moment", "wrist_flexion_moment",
    "wrist_radial_dev_moment"};
  double *mom = g_new(double, 7 * (n ? n : 1));
  for (size_t i = 0; i < n; i++) {
    const AdJointMoments *jm = &a->moments[i];
    const double row[7] = {jm->shoulder_flexion, jm->shoulder_abduction, jm->shoulder_int_rotation,
                           jm->elbow_flexion, jm->elbow_pronation, jm->wrist_flexion,
                           jm->wrist_radial_dev};
    for (int k = 0; k < 7; k++)
      mom[i * 7 + (size_t)k] = a->valid[i] ? row[k] : (double)NAN;
  }
  for (int k = 0; k < 7; k++) {
    for (size_t i = 0; i < n; i++)
      v[i] = mom[i * 7 + (size_t)k];
    ad_analysis_record_add_series(r, moments[k], "N.m", t0, rate, v, n);
    gchar *peak = g_strdup_printf("peak %s", moments[k]);
    add_peak(r, a, mom + k, 7, peak, "N.m");
    g_free(peak);
  }
  g_free(mom);
  for (size_t i = 0; i < n; i++)
    v[i] = a->near_singular[i] ? 1.0 : 0.0;
  ad_analysis_record_add_series(r, "near_singular", "1", t0, rate, v, n);
  GString *model = g_string_new(r->parameters);
  if (model->len && model->str[model->len - 1] != '\n')
    g_string_append_c(model, '\n');
  /* The kinematics used, when the options left it to the default: the
   * default changed (consistent → rts, issue 9), so a record without it
   * would not say which the numbers came from. */
  if (!has_option(r->parameters, "--kinematics")) {
    static const char *const paths[] = {"consistent", "raw", NULL, "rts"};
    if ((size_t)a->path < G_N_ELEMENTS(paths) && paths[a->path])
      g_string_append_printf(model, "--kinematics=%s\n", paths[a->path]);
  }
  if (a->kin && isfinite(a->kin->cutoff_min_hz) && isfinite(a->kin->cutoff_max_hz))
    ad_db_append_c(model, "cutoff-effective-hz=%.3g %.3g\n", a->kin->cutoff_min_hz,
                   a->kin->cutoff_max_hz);
  g_string_append(model, "model=");
  for (int b = 0; b < 3; b++) {
    const AdBodyParams *bp = &a->model.body[b];
    ad_db_append_c(model, "%.17g %.17g %.17g %.17g %.17g %.17g ", bp->mass, bp->a, bp->b,
                   bp->Jxx, bp->Jyy, bp->Jzz);
  }
  AdVec3 sho = ad_static_to_lab(&a->static_trial, a->model.shoulder_centre);
  ad_db_append_c(model, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                 a->model.alpha, a->model.gravity.x, a->model.gravity.y,
                 a->model.gravity.z, a->model.shoulder_centre.x,
                 a->model.shoulder_centre.y, a->model.shoulder_centre.z, sho.x, sho.y,
                 sho.z);
  /* The lab checks of the static trial (lab_axes.h), as `analyse` warns
   * of them, for the Results screen and the report (ad_report_lab_warnings):
   * the static arm's angle from up, and the codes of the CLI's JSON. */
  if (isfinite(a->arm_from_up_deg))
    ad_db_append_c(model, "lab-check-arm-from-up-deg=%.17g\n", a->arm_from_up_deg);
  if (a->arm_not_hanging || a->medial_wrong)
    g_string_append_printf(model, "lab-check-warnings=%s%s%s\n",
                           a->arm_not_hanging ? "arm_not_hanging" : "",
                           a->arm_not_hanging && a->medial_wrong ? "," : "",
                           a->medial_wrong ? "medial_contradicts_side" : "");
  g_free(r->parameters);
  r->parameters = g_string_free(model, FALSE);
  g_free(v);
  add_metric_peaks(r, a);
  return r;
}
