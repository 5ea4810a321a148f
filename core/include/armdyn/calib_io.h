/* calib_io.h — the calibration file (calib.ini) that `calibrate` writes and
 * every later command (reconstruct, the digitiser, analyse) reads.
 *
 * Format (INI; '#' or ';' starts a comment line; keys are case-sensitive):
 *
 *   [calibration]
 *   format = armdyn-dlt 1
 *   cameras = 2
 *   cube = cube.csv          ; optional: the cube file used
 *   rms_3d_mm = 0.84         ; optional: 3D RMS error of the control points
 *   mean_3d_mm, max_3d_mm    ; optional
 *
 *   [camera 1]               ; one section per camera, numbered from 1
 *   view = cam1.csv          ; optional
 *   points = 26              ; optional: control points used
 *   rms_px = 0.61            ; optional: RMS reprojection residual
 *   L1 = … L11 = …           ; required: the DLT parameters (px, m; dlt.h)
 *   L12 = … L16 = …          ; optional lens-distortion terms (default 0)
 *   u0_px = …  v0_px = …     ; optional: centre of the distortion terms, px
 *                            ; (absent: the principal point of L1..L11)
 *
 * Numbers are written with 17 significant digits, so reading a written
 * file gives back exactly the same doubles. Optional figures that are
 * absent read as NaN (sizes as 0, names as ""). */
#ifndef ARMDYN_CALIB_IO_H
#define ARMDYN_CALIB_IO_H

#include <stddef.h>

#include "armdyn/dlt.h"
#include "armdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define AD_CALIB_MAX_CAMERAS 16
#define AD_CALIB_NAME_SIZE 512

typedef struct {
  size_t n_cameras;                           /* 1 … AD_CALIB_MAX_CAMERAS */
  AdDltCamera cameras[AD_CALIB_MAX_CAMERAS];  /* camera k is section [camera k+1] */
  double rms_px[AD_CALIB_MAX_CAMERAS];        /* px, NaN when unknown */
  size_t n_points[AD_CALIB_MAX_CAMERAS];      /* control points used, 0 when unknown */
  char view[AD_CALIB_MAX_CAMERAS][AD_CALIB_NAME_SIZE]; /* view files, "" when unknown */
  char cube[AD_CALIB_NAME_SIZE];              /* cube file, "" when unknown */
  double rms_3d_m, mean_3d_m, max_3d_m;       /* control-point 3D error, m, NaN when unknown */
} AdCalib;

/* Empty calibration: no cameras, figures unknown. */
void ad_calib_init(AdCalib *calib);

/* Writes calib to path. AD_ERR_BAD_INPUT for 0 or too many cameras or a
 * non-finite parameter; AD_ERR_IO when the file cannot be written. */
AdStatus ad_calib_write(const char *path, const AdCalib *calib, AdError *err);

/* Reads path into *calib. AD_ERR_IO; AD_ERR_PARSE naming file and line for
 * a malformed line, a number that is not one, a key given twice, a camera
 * section out of range, a missing [calibration] or `cameras`, a camera
 * lacking one of L1..L11. */
AdStatus ad_calib_read(const char *path, AdCalib *calib, AdError *err);

/* Same, from a NUL-terminated buffer; name is used in messages. */
AdStatus ad_calib_parse(const char *text, const char *name, AdCalib *calib, AdError *err);

#ifdef __cplusplus
}
#endif
#endif
