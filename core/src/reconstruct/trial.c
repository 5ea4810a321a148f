/* trial.c — reconstructing every marker of every frame of a trial from
 * the tracked image points of ≥ 2 cameras into an AdTrc (the input of the
 * smoothing and pose stages). Gaps are left as gaps: filling them is the
 * smoothing stage's job, where the technician can see it happen. */
#include "armdyn/reconstruct.h"

#include <math.h>

AdStatus ad_recon_trial(AdTrc *out, double *residual_px, size_t *n_gaps, const AdDltCamera *cams,
                        size_t n_cams, const double *uv, const AdReconOptions *options,
                        AdError *err)
{
  ad_error_clear(err);
  if (n_cams < 2)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "%zu camera: reconstruction needs at least 2 calibrated cameras", n_cams);
  size_t gaps = 0;
  size_t nm = out->n_markers;
  for (size_t f = 0; f < out->n_frames; f++)
    for (size_t k = 0; k < nm; k++) {
      AdVec3 p;
      double res = NAN;
      int views = 0;
      const double *obs = uv + (f * nm + k) * n_cams * 2;
      AdStatus st =
          ad_recon_point(&p, residual_px ? &res : NULL, &views, cams, n_cams, obs, options);
      if (st != AD_OK || views < 2) {
        ad_trc_set_missing(out, f, k);
        res = NAN;
        gaps++;
      } else {
        ad_trc_set_point(out, f, k, p);
      }
      if (residual_px)
        residual_px[f * nm + k] = res;
    }
  if (n_gaps)
    *n_gaps = gaps;
  return AD_OK;
}
