/* ad-trial-analyse.c — the store's trial to a stored analysis (see the
 * header): the chain ad_trial_analyse runs. Stages: the trial's 3D markers
 * (imported, or its digitised points reconstructed with the session's
 * calibration: ad-trial-markers.c, ad-trial-reconstruct.c), the trial's
 * protocol and settings on the caller's options, ad_analysis_run
 * (smoothing, poses, eq. 30), the uncertainty bands (ad-trial-unc.c), and
 * the record with the series and peaks (ad-analysis-record.c) stored with
 * the excluded stretches in one transaction. */
#include "ad-trial-analyse.h"
#include "ad-analysis-exclusions.h"
#include "ad-trial-markers.h"

#include "ad-protocol.h"
#include "ad-trial.h"
#include "ad-trial-settings.h"
#include "ad-trial-unc.h"

#include <glib/gi18n.h>
#include <string.h>

static gboolean stop(gboolean (*cancelled)(gpointer), gpointer data, GError **error)

{
  return cancelled && cancelled(data); /* no error: the caller knows it cancelled */
}

/* The bands' samples: AD_TRIAL_ANALYSE_UNC_SAMPLES, or ARMDYN_UNC_SAMPLES
 * (2 to 100 000; a slow computer, or a test that checks no band), the
 * sensitivity table's a quarter of them, at least 2 (ad_unc_sensitivity's
 * least) and at most AD_TRIAL_ANALYSE_SENS_SAMPLES. Another value is
 * ignored with a warning. The record's parameters say how many ran
 * (uncertainty-samples). */
static void band_samples(AdUncOptions *uo)
{
  uo->n_samples = AD_TRIAL_ANALYSE_UNC_SAMPLES;
  uo->sensitivity_samples = AD_TRIAL_ANALYSE_SENS_SAMPLES;
  const char *env = g_getenv("ARMDYN_UNC_SAMPLES");
  if (!env)
    return;
  gchar *end = NULL;
  gint64 n = g_ascii_strtoll(env, &end, 10);
  if (end == env || *end != '\0' || n < 2 || n > 100000) {
    g_warning("ARMDYN_UNC_SAMPLES=%s is not a count from 2 to 100000: %d samples", env,
              AD_TRIAL_ANALYSE_UNC_SAMPLES);
    return;
  }
  uo->n_samples = (int)n;
  uo->sensitivity_samples = (int)CLAMP(n / 4, 2, AD_TRIAL_ANALYSE_SENS_SAMPLES);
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
    band_samples(&uo);
    unc = ad_trial_uncertainty(db, t->session_id, have_calib ? &calib : NULL, a, st, dy, uv_s,
                               uv_d, &opt, &uo);
  }
  ad_hand_load_free(load);
  ad_trc_free(st);
  ad_trc_free(dy);
  if (status != AD_OK) {
    /* The trial by its title, as every screen names it (the store's id
     * meant nothing to the user: "trial 6"). */
    g_autoptr(GPtrArray) trials = ad_trial_list(db, t->session_id, NULL);
    g_autofree gchar *title = ad_trial_title(t, trials);
    /* Translators: the trial's title ("Dynamic trial 1: reach"), then the
     * reason its analysis failed */
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, C_("analysis failed", "%s — %s"), title,
                err.message);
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
