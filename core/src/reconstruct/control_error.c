/* control_error.c — the 3D error of the calibration cube's control points,
 * reconstructed from all cameras that see them: the verdict a technician
 * reads after calibration (≤ 2 mm good, ≤ 5 mm acceptable, UI.md). */
#include "armdyn/reconstruct.h"

#include <math.h>
#include <stdlib.h>

AdStatus ad_recon_control_error(AdControlError *report, double *err_m, const AdDltCamera *cams,
                                size_t n_cams, const AdVec3 *X, const double *uv, size_t n,
                                const AdReconOptions *options, AdError *err)
{
  ad_error_clear(err);
  if (n_cams < 2)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "%zu camera: the 3D error needs at least 2 calibrated cameras", n_cams);
  double sum = 0.0, sum2 = 0.0, worst = 0.0;
  size_t used = 0;
  for (size_t i = 0; i < n; i++) {
    AdVec3 p;
    int views = 0;
    AdStatus st = ad_recon_point(&p, NULL, &views, cams, n_cams, uv + i * n_cams * 2, options);
    if (st != AD_OK)
      return ad_error_set(err, st,
                          "control point %zu: the rays of the cameras are parallel, it cannot be "
                          "reconstructed", i + 1);
    if (views < 2) {
      if (err_m)
        err_m[i] = NAN;
      continue;
    }
    double d = ad_v3_norm(ad_v3_sub(p, X[i]));
    if (err_m)
      err_m[i] = d;
    sum += d;
    sum2 += d * d;
    worst = fmax(worst, d);
    used++;
  }
  if (used == 0)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "no control point is seen by two cameras: the 3D error is unknown");
  report->n_points = used;
  report->rms_m = sqrt(sum2 / (double)used);
  report->mean_m = sum / (double)used;
  report->max_m = worst;
  return AD_OK;
}
