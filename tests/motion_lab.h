/* motion_lab.h — the virtual-lab chain shared by the motion-analysis end-
 * to-end test and the motion benchmark: the cameras calibrated from the
 * cube's (noisy) views, a trial's markers observed and reconstructed, and
 * the torque error against the truth. Header-only test support (static
 * functions), not part of the product. */
#ifndef ARMDYN_TESTS_MOTION_LAB_H
#define ARMDYN_TESTS_MOTION_LAB_H

#include "armdyn/analysis.h"
#include "armdyn/reconstruct.h"
#include "armdyn/vlab_trial.h"

#include <math.h>
#include <stdlib.h>

/* The two default 640×480 cameras, undistorted. */
static void ml_cameras(AdVlabCamera cams[2])
{
  ad_vlab_camera_default(&cams[0], 0, AD_VLAB_VGA, 0);
  ad_vlab_camera_default(&cams[1], 1, AD_VLAB_VGA, 0);
}

/* DLT of each camera from the default cube seen with noise_px. Returns 0
 * when a calibration fails. */
static int ml_calibrate(AdDltCamera dlt[2], const AdVlabCamera cams[2], double noise_px,
                        AdRng *rng)
{
  AdVec3 cube[AD_VLAB_CUBE_POINTS];
  int ids[AD_VLAB_CUBE_POINTS];
  ad_vlab_cube_points(cube, ids, 1.0);
  for (int c = 0; c < 2; c++) {
    double uv[2 * AD_VLAB_CUBE_POINTS];
    if (ad_vlab_observe(&cams[c], cube, AD_VLAB_CUBE_POINTS, noise_px, rng, uv) !=
        AD_VLAB_CUBE_POINTS)
      return 0;
    AdDltOptions o = ad_dlt_default_options();
    if (ad_dlt_calibrate(&dlt[c], NULL, NULL, cube, uv, AD_VLAB_CUBE_POINTS, &o, NULL) != AD_OK)
      return 0;
  }
  return 1;
}

/* n_frames × n_markers points observed by the cameras with noise_px and
 * reconstructed with dlt into a TRC named by the protocol from role
 * first_role on. uv_keep (may be NULL) receives the 2D tracks (caller
 * frees). NULL when out of memory. */
static AdTrc *ml_reconstruct(const AdVec3 *pts, size_t n_frames, size_t n_markers,
                             int first_role, const AdDltCamera dlt[2],
                             const AdVlabCamera cams[2], double noise_px, AdRng *rng,
                             double rate_hz, double **uv_keep)
{
  double *uv = malloc(sizeof(double) * n_frames * n_markers * 4);
  AdTrc *t = ad_trc_new(n_frames, n_markers, rate_hz);
  if (!uv || !t) {
    free(uv);
    ad_trc_free(t);
    return NULL;
  }
  ad_vlab_observe_trial(uv, pts, n_frames, n_markers, cams, 2, noise_px, rng);
  AdProtocol p = ad_protocol_default();
  for (size_t k = 0; k < n_markers; k++)
    ad_trc_set_name(t, k, p.name[first_role + (int)k]);
  AdReconOptions ro = ad_recon_default_options();
  ad_recon_trial(t, NULL, NULL, dlt, 2, uv, &ro, NULL);
  if (uv_keep)
    *uv_keep = uv;
  else
    free(uv);
  return t;
}

/* Per-component RMS torque error in % of the true range, frames 0.5 s or
 * more from either end; an invalid frame there counts as an infinite
 * error. Returns the worst component. */
static double ml_torque_error(double pct[7], const AdAnalysis *a, const AdVlabTrial *t)
{
  double worst = 0.0, t_end = (double)(t->n_frames - 1) / t->rate_hz;
  for (int j = 0; j < 7; j++) {
    double lo = HUGE_VAL, hi = -HUGE_VAL, ss = 0.0;
    int k = 0;
    for (size_t f = 0; f < t->n_frames; f++) {
      double v = t->torque[f * 7 + (size_t)j], tt = (double)f / t->rate_hz;
      lo = fmin(lo, v);
      hi = fmax(hi, v);
      if (tt < 0.5 || tt > t_end - 0.5)
        continue;
      double e = a->valid[f] ? a->torque[f * 7 + (size_t)j] - v : HUGE_VAL;
      ss += e * e;
      k++;
    }
    pct[j] = 100.0 * sqrt(ss / k) / (hi - lo);
    worst = fmax(worst, pct[j]);
  }
  return worst;
}

#endif
