/* reconstruct.h — 3D points from their image points in ≥ 2 calibrated
 * views (least squares over the cameras, REFERENCE §1), with residuals;
 * the 3D error of the control points after a calibration; a whole trial
 * of tracked markers to an AdTrc.
 *
 * Where it sits: after calibration (dlt.h), before smoothing and poses.
 * A point seen by fewer than 2 cameras is not guessed: it stays a gap.
 * Observed pixels are corrected for lens distortion (ad_dlt_correct)
 * before the linear system is solved. Thread-safe: no shared state.
 */
#ifndef ARMDYN_RECONSTRUCT_H
#define ARMDYN_RECONSTRUCT_H

#include <stddef.h>

#include "armdyn/dlt.h"
#include "armdyn/status.h"
#include "armdyn/trc.h"
#include "armdyn/vec.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  /* 1: after the plain solve, re-solve with each camera's two rows divided
   * by its R = L9 X + L10 Y + L11 Z + 1 at the previous estimate, so that
   * the least squares minimise pixel residuals (default). 0: the plain
   * unweighted algebraic least squares (what most DLT tools publish). */
  int reweight;
  int max_iterations; /* reweighting passes, default 5 */
} AdReconOptions;

AdReconOptions ad_recon_default_options(void);

/* One point. cams: n_cams cameras. uv: n_cams × 2 observed pixels, a NaN
 * component meaning "not seen by this camera".
 * Out: *X (m, lab frame), *residual_px (RMS over the views used of the
 * distance between the corrected pixel and the projection of X, px; may
 * be NULL), *n_views (cameras used; may be NULL).
 * Returns AD_OK with a finite X when ≥ 2 cameras see the point; AD_OK with
 * X = NaN and *n_views < 2 when fewer do (a gap, not an error);
 * AD_ERR_DEGENERATE with X = NaN when the rays are (nearly) parallel. */
AdStatus ad_recon_point(AdVec3 *X, double *residual_px, int *n_views, const AdDltCamera *cams,
                        size_t n_cams, const double *uv, const AdReconOptions *options);

/* The 3D error of the control points, the figure a technician must see
 * after calibration: each of the n points is reconstructed from all the
 * cameras that see it and compared with its cube coordinates.
 * X: n cube points (m, lab frame). uv: n × n_cams × 2 observed pixels (NaN:
 * not seen). err_m: NULL or n distances |X̂ − X| in m (NaN for a point seen
 * by < 2 cameras). */
typedef struct {
  size_t n_points;  /* points seen by ≥ 2 cameras */
  double rms_m;     /* RMS 3D error, m */
  double mean_m;    /* mean 3D error, m */
  double max_m;     /* largest 3D error, m */
} AdControlError;

AdStatus ad_recon_control_error(AdControlError *report, double *err_m, const AdDltCamera *cams,
                                size_t n_cams, const AdVec3 *X, const double *uv, size_t n,
                                const AdReconOptions *options, AdError *err);

/* A whole trial. uv: n_frames × n_markers × n_cams × 2 observed pixels
 * (row-major; NaN where a camera does not see a marker), with n_frames and
 * n_markers those of out, which the caller allocated (ad_trc_new) and named.
 * Fills out->xyz_m / valid: markers seen by < 2 cameras, or with parallel
 * rays, stay missing. residual_px: NULL or n_frames × n_markers (NaN at
 * gaps). *n_gaps (may be NULL): marker-frames left missing.
 * AD_ERR_BAD_INPUT when n_cams < 2. */
AdStatus ad_recon_trial(AdTrc *out, double *residual_px, size_t *n_gaps, const AdDltCamera *cams,
                        size_t n_cams, const double *uv, const AdReconOptions *options,
                        AdError *err);

#ifdef __cplusplus
}
#endif
#endif
