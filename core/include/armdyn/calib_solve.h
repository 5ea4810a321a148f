/* calib_solve.h — calibrating every camera of a session at once from the
 * cube's control points clicked in each view, and the 3D error of the
 * control points that says whether the calibration can be used.
 *
 * Where it sits: workflow step 3 (DESIGN §1), between the clicks (a view
 * file of `armdyn-cli calibrate`, or the calibration assistant of the
 * application) and the stored calibration. Both callers go through this
 * one function, so the same clicks give the same cameras, residuals and
 * 3D error bit for bit. Thread-safe (no state).
 */
#ifndef ARMDYN_CALIB_SOLVE_H
#define ARMDYN_CALIB_SOLVE_H

#include <stddef.h>

#include "armdyn/calib_io.h"
#include "armdyn/dlt.h"
#include "armdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a calibration of n cameras measured. */
typedef struct {
  size_t n_cameras;
  size_t n_used[AD_CALIB_MAX_CAMERAS];  /* control points used per camera */
  double rms_px[AD_CALIB_MAX_CAMERAS];  /* px, RMS reprojection residual */
  double max_px[AD_CALIB_MAX_CAMERAS];  /* px, largest residual */
  size_t worst[AD_CALIB_MAX_CAMERAS];   /* cube index of that point */
  int has_3d;           /* 1 when ≥ 2 cameras: the figures below are set */
  size_t n_3d;          /* control points seen by ≥ 2 cameras */
  double rms_3d_m, mean_3d_m, max_3d_m; /* m, 3D error of the control points */
  size_t worst_3d;      /* cube index of the largest 3D error */
  size_t failed_camera; /* on a DLT failure: the camera (0-based) that failed */
} AdCalibSolveReport;

/* Calibrates n_cameras (1 … AD_CALIB_MAX_CAMERAS) from the clicks of
 * n_points control points.
 *  cube_xyz:    n_points × 3, the cube's points (m, lab frame), cube order.
 *  uv:          n_points × n_cameras × 2 px, element ((i · n_cameras + c) · 2):
 *               point i in camera c (origin top-left, u right, v down);
 *               NaN where the point was not clicked or is excluded.
 *  opt:         DLT options (NULL: ad_dlt_default_options()).
 * Outputs (caller's buffers):
 *  calib:       n_cameras, cameras, rms_px, n_points and the 3D error set
 *               (names left as they were; rms_3d_m NaN with one camera).
 *  residual_px: NULL or n_points × n_cameras, each point's reprojection
 *               residual in its camera, NaN where it was not used.
 *  err3d_m:     NULL or n_points, each point's 3D error (NaN: seen by < 2).
 *  report:      NULL or the figures above.
 * Statuses: those of ad_dlt_calibrate for the camera named in
 * report->failed_camera (AD_ERR_BAD_INPUT for fewer than 6 points,
 * AD_ERR_DEGENERATE for coplanar points, …), AD_ERR_BAD_INPUT for bad
 * sizes, AD_ERR_NOMEM. Points are taken in cube order. */
AdStatus ad_calib_solve(AdCalib *calib, double *residual_px, double *err3d_m,
                        AdCalibSolveReport *report, const double *cube_xyz, size_t n_points,
                        const double *uv, size_t n_cameras, const AdDltOptions *opt,
                        AdError *err);

/* The verdict on a 3D error (UI.md): good ≤ 2 mm, acceptable ≤ 5 mm,
 * else recalibrate. */
typedef enum {
  AD_CALIB_GOOD = 0,
  AD_CALIB_ACCEPTABLE,
  AD_CALIB_RECALIBRATE
} AdCalibVerdict;

AdCalibVerdict ad_calib_verdict(double error_3d_mm);

#ifdef __cplusplus
}
#endif
#endif
