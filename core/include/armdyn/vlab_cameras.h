/* vlab_cameras.h — the virtual lab's half that makes the measuring chain's
 * ground truth (DESIGN §5): the calibration cube, pinhole cameras with
 * realistic intrinsics, extrinsics and lens distortion, and projection of
 * 3D points with seeded Gaussian pixel noise.
 *
 * Frames and units: ground (lab) frame of DESIGN §3 (Z up, X anterior,
 * Y = Z × X), metres; the cube's corner is its origin and it spans
 * [0, side]³. Pixels: origin at the image's top-left corner, u right,
 * v down; the centre of pixel column i is at u = i + 0.5. Camera axes:
 * x right, y down, z along the optical axis (forwards).
 * Distortion uses the common normalised-coordinate model (x, y = X_c/Z_c,
 * Y_c/Z_c; r² = x² + y²):
 *   x_d = x (1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2 x²),
 *   y_d = y (1 + k1 r² + k2 r⁴ + k3 r⁶) + p1 (r² + 2 y²) + 2 p2 x y,
 *   u = fx x_d + cx, v = fy y_d + cy,
 * deliberately not the DLT's own model (dlt.h), so that calibration is
 * tested against a lens it does not describe exactly. Thread-safe.
 */
#ifndef ARMDYN_VLAB_CAMERAS_H
#define ARMDYN_VLAB_CAMERAS_H

#include <stddef.h>

#include "armdyn/dlt.h"
#include "armdyn/rng.h"
#include "armdyn/status.h"
#include "armdyn/trc.h"
#include "armdyn/vec.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the cube ---------------------------------------------------------- */

/* Number of control points of the default cube: the 3 × 3 × 3 grid of a
 * cube's corners (8), edge midpoints (12) and face centres (6), without
 * the centre. */
#define AD_VLAB_CUBE_POINTS 26

/* The default cube's control points, side side_m (1 m for the default):
 * X receives AD_VLAB_CUBE_POINTS points (m, ground frame) and ids their
 * ids 1..26, ordered by height (Z = 0, side/2, side), then Y, then X.
 * This is the content of data/cubes/cube-1m.csv. */
void ad_vlab_cube_points(AdVec3 X[AD_VLAB_CUBE_POINTS], int ids[AD_VLAB_CUBE_POINTS],
                         double side_m);

/* ---- cameras ----------------------------------------------------------- */

typedef struct {
  int width_px, height_px; /* image size, px */
  double fx_px, fy_px;     /* focal lengths, px (fy ≠ fx: non-square pixels) */
  double cx_px, cy_px;     /* principal point, px */
  AdMat3 R_cam_ground;     /* maps ground vectors to camera coordinates (rows: camera axes) */
  AdVec3 centre_m;         /* projection centre, m, ground frame */
  double k1, k2, k3;       /* radial distortion, normalised coordinates */
  double p1, p2;           /* decentring distortion, normalised coordinates */
} AdVlabCamera;

typedef enum {
  AD_VLAB_VGA = 0, /* 640 × 480 (the paper's NTSC cameras, digitised) */
  AD_VLAB_HD       /* 1920 × 1080 */
} AdVlabResolution;

/* A camera at centre_m looking at target_m, with the image's "up" as close
 * to up (ground) as possible; intrinsics as given, no distortion.
 * AD_ERR_BAD_INPUT when centre = target, the view is along up, or a size or
 * focal length is not positive. */
AdStatus ad_vlab_camera_look_at(AdVlabCamera *cam, int width_px, int height_px, double fx_px,
                                double fy_px, AdVec3 centre_m, AdVec3 target_m, AdVec3 up);

/* One of the two default cameras (index 0 or 1), both on the subject's
 * right, filming the right arm in the cube volume (the paper does not say
 * where its two cameras stood): 4 m from the cube centre horizontally,
 * 1.2 m high, aimed at the centre; azimuth measured from +X (anterior)
 * towards +Y (left), so negative is to the right. Camera 0 at −30°: in
 * front and to the right. Camera 1 at −120°: behind and to the right,
 * 30° behind the right side (−90°): it sees the right side and some of
 * the back. The two are 90° apart. Lenses that frame the cube with
 * margin. distorted: 1 gives each lens a realistic barrel distortion and
 * a slight decentring. */
void ad_vlab_camera_default(AdVlabCamera *cam, int index, AdVlabResolution res, int distorted);

/* Observed (distorted) pixel of X (m, ground). Returns 0, or -1 when X is
 * not in front of the camera. The point may fall outside the image. */
int ad_vlab_project(const AdVlabCamera *cam, AdVec3 X, double *u, double *v);

/* Depth of X along the optical axis, m (negative behind the camera). */
double ad_vlab_depth(const AdVlabCamera *cam, AdVec3 X);

/* The ideal (undistorted) pixel whose distorted image is (u, v): inverts
 * the lens model by Newton iterations. Returns 0, or -1 if it fails. */
int ad_vlab_undistort(const AdVlabCamera *cam, double u, double v, double *ui, double *vi);

/* The true 11 DLT parameters of the camera's linear part K [R | −R C]
 * (exact for a distortion-free camera); dist terms are set to 0.
 * AD_ERR_DEGENERATE when the ground origin lies in the principal plane. */
AdStatus ad_vlab_camera_dlt(const AdVlabCamera *cam, AdDltCamera *dlt);

/* Projects n points and adds independent Gaussian noise of sigma_px to u
 * and v (sigma_px 0: none; rng may then be NULL). uv: n × 2; a point
 * behind the camera or outside the image gets NaN (not seen). Returns the
 * number of points seen. */
size_t ad_vlab_observe(const AdVlabCamera *cam, const AdVec3 *X, size_t n, double sigma_px,
                       AdRng *rng, double *uv);

/* ---- demo trajectories ------------------------------------------------ */

/* Fills out (allocated by the caller with ad_trc_new; any size) with
 * markers named P1, P2 … moving on smooth Lissajous paths inside the 1 m
 * cube (within 0.2 … 0.8 m on each axis), at out's times. AD_ERR_NOMEM. */
AdStatus ad_vlab_demo_points(AdTrc *out);

#ifdef __cplusplus
}
#endif
#endif
