/* ad-trial-analyse.h — from what the store holds to a stored analysis
 * (DESIGN §1 step 6): the session's calibrated cameras, the digitised 2D
 * points of a trial → 3D markers (core reconstruct), a static and a
 * dynamic trial → ad_analysis_run → the analysis record with its time
 * series and peaks. One implementation for `armdyn-cli analyse --trial`
 * (which stores what it computed from files through
 * ad_analysis_record_from_run) and the application's Analyse action (which
 * runs the whole chain from the store with ad_trial_analyse).
 *
 * Threads: each function works on the AdDb it is given; give a worker
 * thread its own connection (ad_db_open of the same path).
 */
#ifndef AD_TRIAL_ANALYSE_H
#define AD_TRIAL_ANALYSE_H

#include "ad-analysis.h"
#include "ad-db.h"

#include "armdyn/analysis.h"
#include "armdyn/calib_io.h"
#include "armdyn/trc.h"
#include "armdyn/uncertainty.h"

G_BEGIN_DECLS

/* The latest calibration of each camera of session `session_id`, in
 * camera order, into *calib (n_cameras, cameras, rms_px). FALSE with
 * error naming the camera that is not calibrated, or when fewer than two
 * are. */
gboolean ad_session_load_calib(AdDb *db, gint64 session_id, AdCalib *calib, GError **error);

/* The trial's markers in 3D: every camera's points (occluded ones are
 * gaps) reconstructed with `calib` (ad_recon_trial); markers in protocol
 * order and named by their protocol labels, frames 0 … the last frame with
 * a point, at the trial's frame rate. Free with ad_trc_free. NULL with
 * error for a trial without points or a marker not in its protocol. */
AdTrc *ad_trial_reconstruct(AdDb *db, gint64 trial_id, const AdCalib *calib, GError **error);
/* As ad_trial_reconstruct; *uv_out (may be NULL) gets the observations it
 * reconstructed from: frames × markers × calib->n_cameras × 2 px, NaN
 * where a camera does not see a marker (g_free). */
AdTrc *ad_trial_reconstruct_uv(AdDb *db, gint64 trial_id, const AdCalib *calib, double **uv_out,
                               GError **error);

/* The record `armdyn-cli analyse --trial` and the window's Analyse store
 * for an analysis: the 7 torques (N.m) with their peaks, the 7 joint
 * angles (rad), rcond, the hand's path (m) and speed (m/s) with its peak,
 * the clinical moments with their peaks; invalid frames NaN; and the
 * metrics' figures (core metrics.h, workspace.h, as `analyse --summary`
 * computes them) as peak rows without a time: "movement time" (s), "time
 * to peak hand speed" (s), "hand speed peaks" (1), "SPARC smoothness" (1),
 * "workspace volume" (m3), "reach max" (m) — each only where it exists.
 * `parameters` (copied, may be NULL) says how it was run. */
AdAnalysisRecord *ad_analysis_record_from_run(const AdAnalysis *a, gint64 trial_id,
                                              const char *parameters);

/* Uncertainty (issue 16, ad-analysis-bands.c): adds to r, for every torque,
 * clinical moment, joint angle and the hand speed of the record, the
 * series "<name>_lo" and "<name>_hi" of the 95 % band in u (same unit,
 * NaN where there is none), which the results screen and the report
 * shade; and the bands "max <name>", "min <name>" (u's peak_max, peak_min)
 * and "workspace volume" (m3) where u has them (ad-analysis.h AdBand). */
void ad_analysis_record_add_bands(AdAnalysisRecord *r, const AdAnalysis *a,
                                  const AdUncResult *u);
/* Appends to r's parameters how the bands were made, as key=value lines:
 * uncertainty-samples, uncertainty-sources (names of uncertainty.h, comma
 * separated), for 3D input uncertainty-marker-noise-mm, for video input
 * uncertainty-pixel-noise-px and uncertainty-calibration-residual-px (one
 * figure per camera), and the sensitivity table: one line
 * "uncertainty-share-<name>=m c s a" per banded series, the variance
 * shares of the markers, calibration, static and anthropometry sources
 * ("nan" for a source not run). */
void ad_analysis_record_describe_bands(AdAnalysisRecord *r, const AdUncResult *u);

/* Monte Carlo samples of the bands that ad_trial_analyse stores (every
 * source the store allows, seed 1; uncertainty.h, ad-trial-unc.h), and of
 * each source alone for the sensitivity table. */
#define AD_TRIAL_ANALYSE_UNC_SAMPLES 200
#define AD_TRIAL_ANALYSE_SENS_SAMPLES 50

/* The whole chain for dynamic trial `trial_id` with static trial
 * `static_trial_id` of the same session: calibration and points from the
 * store, ad_analysis_run with `options` (mass, height, sex, side… set by
 * the caller), the record stored. `cancelled` (may be NULL) is asked
 * between the stages: TRUE stops, returning 0 with no error set and
 * nothing stored. The record also holds the 95 % bands of its torques,
 * moments, angles and hand speed (ad_analysis_record_add_bands, from
 * AD_TRIAL_ANALYSE_UNC_SAMPLES samples). Returns the analysis id, or 0 with
 * error. */
gint64 ad_trial_analyse(AdDb *db, gint64 trial_id, gint64 static_trial_id,
                        const AdAnalysisOptions *options, const char *parameters,
                        gboolean (*cancelled)(gpointer), gpointer cancel_data, GError **error);

G_END_DECLS

#endif
