/* ad-trial-analyse.c — the store's points of a trial to 3D markers and a
 * stored analysis (see the header). Stages: the session's calibration,
 * reconstruction of both trials (reconstruct.c, least squares over the
 * cameras), ad_analysis_run (smoothing, poses, eq. 30), and the record
 * with the series and peaks that `armdyn-cli analyse --trial` stores. */
#include "ad-trial-analyse.h"
#include "ad-analysis-exclusions.h"
#include "ad-trial-markers.h"

#include "ad-camera.h"
#include "ad-points.h"
#include "ad-protocol.h"
#include "ad-trial.h"
#include "ad-trial-settings.h"
#include "ad-trial-unc.h"

#include "config.h"

#include "armdyn/forward_kinematics.h"
#include "armdyn/metrics.h"
#include "armdyn/reconstruct.h"
#include "armdyn/workspace.h"

#include <glib/gi18n.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

gboolean ad_session_load_calib(AdDb *db, gint64 session_id, AdCalib *calib, GError **error)
{
  ad_calib_init(calib);
  g_autoptr(GPtrArray) cams = ad_camera_list(db, session_id, error);
  if (!cams)
    return FALSE;
  for (guint c = 0; c < cams->len && c < AD_CALIB_MAX_CAMERAS; c++) {
    const AdCamera *cam = cams->pdata[c];
    g_autoptr(AdCalibration) k = ad_calibration_latest(db, cam->id, error);
    if (!k) {
      g_prefix_error(error, _("camera %u of session %lld is not calibrated: "), c + 1,
                     (long long)session_id);
      return FALSE;
    }
    memcpy(calib->cameras[c].L, k->dlt, sizeof calib->cameras[c].L);
    for (int j = 0; j < 5; j++)
      calib->cameras[c].dist[j] = k->n_params == 16 ? k->dlt[11 + j] : 0.0;
    calib->rms_px[c] = k->rms_residual_px;
    calib->n_cameras = c + 1;
  }
  if (calib->n_cameras < 2) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("session %lld has %zu calibrated cameras; reconstruction needs two."),
                (long long)session_id, calib->n_cameras);
    return FALSE;
  }
  return TRUE;
}

AdTrc *ad_trial_reconstruct(AdDb *db, gint64 trial_id, const AdCalib *calib, GError **error)
{
  return ad_trial_reconstruct_uv(db, trial_id, calib, NULL, error);
}

AdTrc *ad_trial_reconstruct_uv(AdDb *db, gint64 trial_id, const AdCalib *calib, double **uv_out,
                               GError **error)
{
  if (uv_out)
    *uv_out = NULL;
  g_autoptr(AdTrial) t = ad_trial_get(db, trial_id, error);
  if (!t)
    return NULL;
  g_autoptr(AdMarkerProtocol) p =
      t->protocol_id ? ad_marker_protocol_get(db, t->protocol_id, error)
                     : ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, error);
  if (!p)
    return NULL;
  g_autoptr(GPtrArray) cams = ad_camera_list(db, t->session_id, error);
  if (!cams)
    return NULL;
  size_t nc = MIN(calib->n_cameras, cams->len), nm = p->markers->len;
  GArray *pts[AD_CALIB_MAX_CAMERAS] = {0};
  int max_frame = -1;
  gboolean ok = TRUE;
  for (size_t c = 0; ok && c < nc; c++) {
    pts[c] = ad_points_get(db, trial_id, ((AdCamera *)cams->pdata[c])->id, error);
    ok = pts[c] != NULL;
    for (guint i = 0; ok && i < pts[c]->len; i++)
      max_frame = MAX(max_frame, g_array_index(pts[c], AdPoint, i).frame);
  }
  AdTrc *trc = NULL;
  double *uv = NULL;
  if (ok && max_frame < 0) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("trial %lld has no digitised points."),
                (long long)trial_id);
    ok = FALSE;
  }
  size_t nf = (size_t)max_frame + 1;
  if (ok) {
    trc = ad_trc_new(nf, nm, t->frame_rate_hz);
    uv = g_try_new(double, nf * nm * nc * 2);
    if (!trc || !uv) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("trial %lld: out of memory."),
                  (long long)trial_id);
      ok = FALSE;
    }
  }
  for (size_t m = 0; ok && m < nm; m++)
    ad_trc_set_name(trc, m, g_array_index(p->markers, AdProtocolMarker, m).label);
  for (size_t i = 0; ok && i < nf * nm * nc * 2; i++)
    uv[i] = NAN;
  for (size_t c = 0; ok && c < nc; c++)
    for (guint i = 0; ok && i < pts[c]->len; i++) {
      const AdPoint *q = &g_array_index(pts[c], AdPoint, i);
      size_t m = 0;
      while (m < nm && g_array_index(p->markers, AdProtocolMarker, m).index != q->marker_index)
        m++;
      if (m == nm) {
        g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                    _("trial %lld: marker %d is not in protocol %s."), (long long)trial_id,
                    q->marker_index, p->name);
        ok = FALSE;
      } else if (!q->occluded) {
        double *o = uv + (((size_t)q->frame * nm + m) * nc + c) * 2;
        o[0] = q->u_px;
        o[1] = q->v_px;
      }
    }
  AdError err;
  if (ok && ad_recon_trial(trc, NULL, NULL, calib->cameras, nc, uv, NULL, &err) != AD_OK) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("trial %lld: %s"),
                (long long)trial_id, err.message);
    ok = FALSE;
  }
  for (size_t c = 0; c < nc; c++)
    if (pts[c])
      g_array_unref(pts[c]);
  if (ok && uv_out)
    *uv_out = g_steal_pointer(&uv);
  g_free(uv);
  if (!ok) {
    ad_trc_free(trc);
    return NULL;
  }
  return trc;
}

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
  for (int k = 0; k < 3; k++) {
    for (size_t i = 0; i < n; i++) {
      const AdVec3 *h = &a->hand_lab[i];
      v[i] = k == 0 ? h->x : k == 1 ? h->y : h->z;
    }
    ad_analysis_record_add_series(r, axes[k], "m", t0, rate, v, n);
  }
  ad_analysis_record_add_series(r, "hand_speed", "m/s", t0, rate, a->hand_speed, n);
  /* The shoulder centre's path (issue 10: moving with its marker, or fixed). */
  const char *sh_axes[3] = {"shoulder_x", "shoulder_y", "shoulder_z"};
  for (int k = 0; k < 3; k++) {
    for (size_t i = 0; i < n; i++) {
      const AdVec3 *h = &a->shoulder_lab[i];
      v[i] = k == 0 ? h->x : k == 1 ? h->y : h->z;
    }
    ad_analysis_record_add_series(r, sh_axes[k], "m", t0, rate, v, n);
  }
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
  if (a->kin && isfinite(a->kin->cutoff_min_hz) && isfinite(a->kin->cutoff_max_hz))
    g_string_append_printf(model, "cutoff-effective-hz=%.3g %.3g\n", a->kin->cutoff_min_hz,
                           a->kin->cutoff_max_hz);
  g_string_append(model, "model=");
  for (int b = 0; b < 3; b++) {
    const AdBodyParams *bp = &a->model.body[b];
    g_string_append_printf(model, "%.17g %.17g %.17g %.17g %.17g %.17g ", bp->mass, bp->a, bp->b,
                           bp->Jxx, bp->Jyy, bp->Jzz);
  }
  AdVec3 sho = ad_static_to_lab(&a->static_trial, a->model.shoulder_centre);
  g_string_append_printf(model, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                         a->model.alpha, a->model.gravity.x, a->model.gravity.y,
                         a->model.gravity.z, a->model.shoulder_centre.x,
                         a->model.shoulder_centre.y, a->model.shoulder_centre.z, sho.x, sho.y,
                         sho.z);
  g_free(r->parameters);
  r->parameters = g_string_free(model, FALSE);
  g_free(v);
  add_metric_peaks(r, a);
  return r;
}

static gboolean stop(gboolean (*cancelled)(gpointer), gpointer data, GError **error)

{
  return cancelled && cancelled(data); /* no error: the caller knows it cancelled */
}

gint64 ad_trial_analyse(AdDb *db, gint64 trial_id, gint64 static_trial_id,
                        const AdAnalysisOptions *options, const char *parameters,
                        gboolean (*cancelled)(gpointer), gpointer cancel_data, GError **error)
{
  g_autoptr(AdTrial) t = ad_trial_get(db, trial_id, error);
  if (!t)
    return 0;
  /* Imported markers (C3D/TRC, ad-trial-markers.c) or the digitised points
   * reconstructed; the calibration is loaded only for the latter. */
  AdCalib calib;
  gboolean have_calib = FALSE;
  g_autoptr(AdTrial) s = ad_trial_get(db, static_trial_id, error);
  /* the 2D observations of digitised trials, for the bands */
  g_autofree double *uv_s = NULL;
  g_autofree double *uv_d = NULL;
  AdTrc *st = s ? ad_trial_markers_3d(db, s, &calib, &have_calib, &uv_s, error) : NULL;
  if (!st)
    return 0;
  AdTrc *dy = stop(cancelled, cancel_data, error)
                  ? NULL
                  : ad_trial_markers_3d(db, t, &calib, &have_calib, &uv_d, error);
  if (!dy || stop(cancelled, cancel_data, error)) {
    ad_trc_free(st);
    ad_trc_free(dy);
    return 0;
  }
  /* The trial's protocol (3–32 markers per segment, thorax, shoulder-centre
   * method; ad-protocol-analysis.c) and own settings (held mass, load
   * file, shoulder, lab axes, window, neutral, shoulder centre;
   * ad-trial-settings.h) on top of the caller's options. */
  AdTrialSettings set;
  AdAnalysisOptions opt = *options;
  AdHandLoad *load = NULL;
  if (!ad_marker_protocol_analysis_by_id(db, t->protocol_id, &opt.protocol, error) ||
      !ad_trial_settings_get(db, trial_id, &set, error) ||
      !ad_trial_settings_apply(&set, &opt, &load, error)) {
    ad_trial_settings_clear(&set);
    ad_trc_free(st);
    ad_trc_free(dy);
    return 0;
  }
  g_autofree gchar *described = ad_trial_settings_describe(&set);
  size_t np = parameters ? strlen(parameters) : 0;
  g_autofree gchar *params = g_strdup_printf("%s%s%s", np ? parameters : "",
                                             np && parameters[np - 1] != '\n' ? "\n" : "",
                                             described);
  ad_trial_settings_clear(&set);
  AdAnalysis *a = NULL;
  AdError err;
  AdStatus status = ad_analysis_run(&a, st, dy, &opt, &err);
  /* Uncertainty bands (issue 16) from every source the store allows
   * (ad-trial-unc.c): optional, a failure leaves them out. */
  AdUncResult *unc = NULL;
  if (status == AD_OK && !stop(cancelled, cancel_data, NULL)) {
    AdUncOptions uo = ad_unc_default_options();
    uo.n_samples = AD_TRIAL_ANALYSE_UNC_SAMPLES;
    uo.sensitivity_samples = AD_TRIAL_ANALYSE_SENS_SAMPLES;
    unc = ad_trial_uncertainty(db, t->session_id, have_calib ? &calib : NULL, a, st, dy, uv_s,
                               uv_d, &opt, &uo);
  }
  ad_hand_load_free(load);
  ad_trc_free(st);
  ad_trc_free(dy);
  if (status != AD_OK) {
    /* Translators: trial id, the reason the analysis failed */
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("trial %lld: %s"),
                (long long)trial_id, err.message);
    return 0;
  }
  gint64 id = 0;
  if (!stop(cancelled, cancel_data, error)) {
    g_autoptr(AdAnalysisRecord) r = ad_analysis_record_from_run(a, trial_id, params);
    if (unc)
      ad_analysis_record_add_bands(r, a, unc);
    if (unc)
      ad_analysis_record_describe_bands(r, unc);
    ad_analysis_record_add_thorax(r, a);
    /* the analysis and its excluded stretches in one transaction */
    g_autoptr(GArray) ex = ad_analysis_exclusions_from_run(a);
    gboolean ok = ad_db_transaction_begin(db, error);
    id = ok ? ad_analysis_add(db, r, error) : 0;
    ok = ok && id > 0 && ad_analysis_exclusions_add(db, id, ex, error);
    if (!ad_db_transaction_end(db, ok, ok ? error : NULL) || !ok)
      id = 0;
  }
  ad_unc_free(unc);
  ad_analysis_free(a);
  return id;
}
