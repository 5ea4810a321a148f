/* ad-camera.h — the cameras of a session and their DLT calibrations
 * (DESIGN §1 step 3). A calibration is saved with its clicked control
 * points in one transaction; the latest one of a camera is the one in use.
 */
#ifndef AD_CAMERA_H
#define AD_CAMERA_H

#include "ad-db.h"

G_BEGIN_DECLS

typedef struct {
  gint64 id;           /* row id; 0 before ad_camera_add() */
  gint64 session_id;   /* owning session */
  int camera_index;    /* 0-based, unique within the session */
  gchar *label;        /* e.g. "left", may be NULL */
  int width_px;        /* image size, px; 0 when unknown */
  int height_px;
} AdCamera;

AdCamera *ad_camera_new(void);
void ad_camera_free(AdCamera *c); /* NULL accepted */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdCamera, ad_camera_free)

/* Inserts c (AD_DB_ERROR_INVALID for a negative index or size, a second
 * camera with the same index, an unknown session). Returns the id or 0. */
gint64 ad_camera_add(AdDb *db, AdCamera *c, GError **error);
AdCamera *ad_camera_get(AdDb *db, gint64 id, GError **error);
/* Cameras of a session by camera_index: new array of AdCamera* (owns them). */
GPtrArray *ad_camera_list(AdDb *db, gint64 session_id, GError **error);

/* One clicked control point of a calibration. */
typedef struct {
  int point_index;    /* index of the point in the cube definition */
  double u_px, v_px;  /* image coordinates, px (u right, v down) */
  double residual_px; /* reprojection residual, px; NAN when not computed */
  gboolean excluded;  /* left out of the solution by the technician */
} AdCalibrationPoint;

#define AD_DLT_MAX_PARAMS 16

typedef struct {
  gint64 id;          /* row id; 0 before ad_calibration_add() */
  gint64 camera_id;
  gint64 cube_id;     /* cube definition used (ad-protocol.h), 0 when none */
  gchar *image_path;  /* frame the points were clicked on, may be NULL */
  int image_frame;    /* frame index in that video, -1 when a still */
  int n_params;       /* 11 (plain DLT) or 16 (with L12..L16 distortion) */
  double dlt[AD_DLT_MAX_PARAMS]; /* L1..L16, REFERENCE §1 (units px/m, px, 1/m…) */
  double rms_residual_px; /* RMS reprojection error, px; NAN when unknown */
  double error_3d_mm;     /* 3D error of the control points, mm; NAN when unknown */
  gchar *created_at;      /* read-only, UTC */
  GArray *points;         /* of AdCalibrationPoint, may be NULL for none */
  GArray *skipped;        /* of int: cube points skipped (left out unclicked, hidden on this
                             camera), ascending, none in points; may be NULL (schema 10) */
} AdCalibration;

AdCalibration *ad_calibration_new(void);
void ad_calibration_free(AdCalibration *k); /* NULL accepted */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdCalibration, ad_calibration_free)

/* Validates (finite parameters, 11 or 16 of them, non-negative errors, no
 * point twice) and inserts the calibration with its points in one
 * transaction. Returns the id or 0 with error. */
gint64 ad_calibration_add(AdDb *db, AdCalibration *k, GError **error);
AdCalibration *ad_calibration_get(AdDb *db, gint64 id, GError **error);
/* The newest calibration of a camera, or NULL with AD_DB_ERROR_NOT_FOUND. */
AdCalibration *ad_calibration_latest(AdDb *db, gint64 camera_id, GError **error);

G_END_DECLS

#endif
