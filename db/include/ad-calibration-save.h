/* ad-calibration-save.h — a session's cameras calibrated from clicks, kept
 * in the store (DESIGN §1 step 3): the one writer that `armdyn-cli
 * calibrate --session` and the application's calibration assistant share,
 * so the same clicks are stored the same way (cameras, cube, parameters,
 * residuals, 3D error, points).
 */
#ifndef AD_CALIBRATION_SAVE_H
#define AD_CALIBRATION_SAVE_H

#include "ad-camera.h"
#include "ad-db.h"

#include "armdyn/calib_io.h"

G_BEGIN_DECLS

/* The camera of `session_id` with `camera_index`, added (with `label`'s
 * base name and the image size, 0 when unknown) when it does not exist
 * yet. Returns its id or 0 with error. */
gint64 ad_camera_ensure(AdDb *db, gint64 session_id, int camera_index, const char *label,
                        int width_px, int height_px, GError **error);

/* Where one camera's clicks were made. */
typedef struct {
  const char *label;      /* camera label if the camera is created (may be NULL) */
  const char *image_path; /* the file the points were clicked on (may be NULL) */
  int image_frame;        /* frame of that video, -1 for a still or a point file */
  int width_px, height_px;/* image size for a new camera, 0 when unknown */
  const gboolean *skipped;/* n_points: the points left out unclicked (hidden on this
                             camera), kept as skipped (schema 10); NULL for none */
} AdCalibrationSource;

/* Saves, in one transaction, the calibration of cameras 0 … calib->n_cameras − 1
 * of `session_id`: each camera made as needed (ad_camera_ensure), the cube
 * definition `cube_name` (stored on first use from n_points ids and
 * cube_xyz, n_points × 3 m), and one calibration per camera: its DLT
 * (16 parameters when it has distortion, else 11), RMS residual, the 3D
 * error of the control points (calib->rms_3d_m in mm; NaN with one camera)
 * and its points in cube order:
 *   uv          n_points × n_cameras × 2 px (calib_solve.h layout): the points
 *               used, NaN where not;
 *   residual_px n_points × n_cameras, their residuals;
 *   clicked     NULL, or the same layout as uv holding also the clicks that
 *               were made but excluded: those are stored with excluded set
 *               and no residual.
 * src: n_cameras entries. ids (may be NULL): receives the calibrations' ids.
 * The session's calibration drafts (ad-calibration-draft.h) are removed
 * in the same transaction.
 * FALSE with error (nothing saved) for an unknown session or invalid data. */
gboolean ad_session_save_calibration(AdDb *db, gint64 session_id, const AdCalib *calib,
                                     const char *cube_name, const char *const *cube_ids,
                                     const double *cube_xyz, size_t n_points, const double *uv,
                                     const double *residual_px, const double *clicked,
                                     const AdCalibrationSource *src, gint64 *ids,
                                     GError **error);

G_END_DECLS

#endif
