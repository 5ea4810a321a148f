/* ad-trial-unc.h — the 95 % bands that the window's Analyse stores with a
 * trial's analysis (issue 16): from every source the store allows. A
 * digitised session gets the video sources too (pixel noise measured on
 * its points, the calibration re-drawn from its clicks: core
 * ad_unc_run_2d); imported 3D markers get markers, static trial and
 * anthropometry (ad_unc_run). Implemented in db/src/ad-trial-unc.c.
 */
#ifndef AD_TRIAL_UNC_H
#define AD_TRIAL_UNC_H

#include "ad-db.h"

#include "armdyn/analysis.h"
#include "armdyn/calib_io.h"
#include "armdyn/trc.h"
#include "armdyn/uncertainty.h"

G_BEGIN_DECLS

/* The bands of analysis a (ad_analysis_run of st, dy with opt) of the
 * trials of session session_id. calib: the calibration the trials were
 * reconstructed with, NULL when they are imported markers; uv_s, uv_d: the
 * 2D observations st and dy were reconstructed from (ad_trial_markers_3d),
 * NULL for imported markers. uo: samples, seed and sources (the
 * calibration source is added for a digitised session, removed
 * otherwise). NULL when the Monte Carlo fails (the bands are optional). */
AdUncResult *ad_trial_uncertainty(AdDb *db, gint64 session_id, const AdCalib *calib,
                                  const AdAnalysis *a, const AdTrc *st, const AdTrc *dy,
                                  const double *uv_s, const double *uv_d,
                                  const AdAnalysisOptions *opt, const AdUncOptions *uo);

/* The video sources' input (each camera's clicks and cube points, loaded
 * once) when the trials are digitised (calib, uv_s, uv_d given; borrowed,
 * they must outlive it) and every camera's calibration holds its cube
 * clicks: then the bands come from the video sources (pixel noise on the
 * points; the calibration re-drawn). NULL otherwise: 3D marker noise. */
typedef struct AdTrialUncVideo AdTrialUncVideo;
AdTrialUncVideo *ad_trial_uncertainty_video(AdDb *db, gint64 session_id, const AdCalib *calib,
                                            const double *uv_s, const double *uv_d);
void ad_trial_uncertainty_video_free(AdTrialUncVideo *v);
/* As ad_trial_uncertainty with exactly uo's sources (`armdyn-cli analyse
 * --trial ID --static-trial ID`): the video model with v (from
 * ad_trial_uncertainty_video), whichever sources are asked for; without
 * (v NULL) the calibration source refused. NULL with error naming why. */
AdUncResult *ad_trial_uncertainty_sources(const AdTrialUncVideo *v, const AdAnalysis *a,
                                          const AdTrc *st, const AdTrc *dy,
                                          const AdAnalysisOptions *opt, const AdUncOptions *uo,
                                          GError **error);

G_END_DECLS

#endif
