/* calib_solve.c — every camera of a session from its clicked control
 * points (DLT per camera, dlt_calibrate.c), then the 3D error of the
 * control points reconstructed from all cameras (reconstruct.c). The one
 * path from clicks to a calibration for the CLI and the application
 * (calib_solve.h). */
#include "armdyn/calib_solve.h"

#include "armdyn/reconstruct.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

AdCalibVerdict ad_calib_verdict(double error_3d_mm)
{
  if (error_3d_mm <= 2.0)
    return AD_CALIB_GOOD;
  if (error_3d_mm <= 5.0)
    return AD_CALIB_ACCEPTABLE;
  return AD_CALIB_RECALIBRATE;
}

AdStatus ad_calib_solve(AdCalib *calib, double *residual_px, double *err3d_m,
                        AdCalibSolveReport *report, const double *cube_xyz, size_t n_points,
                        const double *uv, size_t n_cameras, const AdDltOptions *opt,
                        AdError *err)
{
  ad_error_clear(err);
  if (!calib || !cube_xyz || !uv || n_points == 0 || n_cameras == 0 ||
      n_cameras > AD_CALIB_MAX_CAMERAS)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "calibration: 1 to %d cameras and at least one control point",
                        AD_CALIB_MAX_CAMERAS);
  AdDltOptions o = opt ? *opt : ad_dlt_default_options();
  AdCalibSolveReport rep;
  memset(&rep, 0, sizeof rep);
  rep.n_cameras = n_cameras;
  rep.rms_3d_m = rep.mean_3d_m = rep.max_3d_m = NAN;
  AdVec3 *X = malloc(n_points * sizeof *X);
  AdVec3 *Xall = malloc(n_points * sizeof *Xall);
  double *p = malloc(n_points * 2 * sizeof *p);
  double *res = malloc(n_points * sizeof *res);
  size_t *idx = malloc(n_points * sizeof *idx);
  AdStatus st = AD_OK;
  if (!X || !Xall || !p || !res || !idx) {
    st = ad_error_set(err, AD_ERR_NOMEM, "calibration: out of memory");
    goto done;
  }
  for (size_t i = 0; i < n_points; i++)
    Xall[i] = ad_v3(cube_xyz[3 * i], cube_xyz[3 * i + 1], cube_xyz[3 * i + 2]);
  if (residual_px)
    for (size_t i = 0; i < n_points * n_cameras; i++)
      residual_px[i] = NAN;
  if (err3d_m)
    for (size_t i = 0; i < n_points; i++)
      err3d_m[i] = NAN;
  calib->n_cameras = n_cameras;
  for (size_t c = 0; c < n_cameras; c++) {
    size_t n = 0;
    for (size_t i = 0; i < n_points; i++) {
      const double *q = &uv[(i * n_cameras + c) * 2];
      if (!isfinite(q[0]) || !isfinite(q[1]))
        continue;
      X[n] = Xall[i];
      p[2 * n] = q[0];
      p[2 * n + 1] = q[1];
      idx[n++] = i;
    }
    AdDltReport dr;
    st = ad_dlt_calibrate(&calib->cameras[c], &dr, res, X, p, n, &o, err);
    if (st != AD_OK) {
      rep.failed_camera = c;
      goto done;
    }
    size_t worst = 0;
    for (size_t k = 0; k < n; k++) {
      if (residual_px)
        residual_px[idx[k] * n_cameras + c] = res[k];
      if (res[k] > res[worst])
        worst = k;
    }
    calib->rms_px[c] = dr.rms_px;
    calib->n_points[c] = n;
    rep.n_used[c] = n;
    rep.rms_px[c] = dr.rms_px;
    rep.max_px[c] = dr.max_px;
    rep.worst[c] = idx[worst];
  }
  calib->rms_3d_m = calib->mean_3d_m = calib->max_3d_m = NAN;
  if (n_cameras >= 2) {
    double *e = err3d_m ? err3d_m : res; /* res has n_points entries */
    AdControlError ce;
    st = ad_recon_control_error(&ce, e, calib->cameras, n_cameras, Xall, uv, n_points, NULL,
                                err);
    if (st != AD_OK)
      goto done;
    size_t worst = 0;
    for (size_t i = 0; i < n_points; i++)
      if (isfinite(e[i]) && (!isfinite(e[worst]) || e[i] > e[worst]))
        worst = i;
    calib->rms_3d_m = ce.rms_m;
    calib->mean_3d_m = ce.mean_m;
    calib->max_3d_m = ce.max_m;
    rep.has_3d = 1;
    rep.n_3d = ce.n_points;
    rep.rms_3d_m = ce.rms_m;
    rep.mean_3d_m = ce.mean_m;
    rep.max_3d_m = ce.max_m;
    rep.worst_3d = worst;
  }
done:
  if (report)
    *report = rep;
  free(X);
  free(Xall);
  free(p);
  free(res);
  free(idx);
  return st;
}
