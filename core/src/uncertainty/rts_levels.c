/* rts_levels.c — the nominal analysis' RTS noise levels for the Monte
 * Carlo's samples (AdUncOptions.rts_nominal_levels, issue 16): the RTS
 * kinematics choose each coordinate's process noise and measurement scale
 * by likelihood and then a per-frame process noise (rts_noise.c,
 * rts_local_noise.c), about a third of a sample's instructions; with the
 * option the samples take the nominal's instead (AdRtsLevels).
 *
 * Pipeline position: the uncertainty stage, before the samples
 * (monte_carlo.c); the levels are recorded by one analysis of the data
 * (the nominal's options, so the nominal's choice).
 */
#include "unc_internal.h"

#include <stdlib.h>

int ad_unc_rts_levels(AdRtsLevels *lv, const AdTrc *static_trc, const AdTrc *dynamic_trc,
                      size_t n_frames, const AdAnalysisOptions *aopt, int mode)
{
  if (mode < 1 || aopt->path != AD_KIN_RTS || aopt->smooth.method != AD_SMOOTH_SPLINE_GCV)
    return 0;
  lv->have = 0;
  lv->qw = NULL;
  lv->n_frames = 0;
  if (mode >= 2) {
    lv->qw = malloc(sizeof(double) * (7 * n_frames + 1));
    if (!lv->qw)
      return 0;
    lv->n_frames = n_frames;
  }
  AdAnalysisOptions o = *aopt;
  o.smooth.rts_levels = lv;
  AdAnalysis *a = NULL;
  int ok = ad_analysis_run(&a, static_trc, dynamic_trc, &o, NULL) == AD_OK && lv->have;
  ad_analysis_free(a);
  return ok;
}
