/* dlt.h — camera calibration by the direct linear transformation (DLT,
 * Abdel-Aziz & Karara 1971; REFERENCE §1), with optional lens-distortion
 * terms, and what a calibrated camera can tell: projection, camera centre,
 * principal point, epipolar line.
 *
 * Where it sits: first stage of the measuring chain. The technician clicks
 * the cube's control points in one frame per camera; ad_dlt_calibrate()
 * turns the (X, Y, Z) ↔ (u, v) pairs into an AdDltCamera; reconstruct.h
 * then triangulates markers from ≥ 2 such cameras.
 *
 * Conventions. Object space: the lab (ground) frame defined by the cube,
 * metres. Image: pixels, origin at the top-left corner, u to the right,
 * v downwards. The model (REFERENCE §1):
 *   u + Δu = (L1 X + L2 Y + L3 Z + L4) / R,  v + Δv = (L5 X + L6 Y + L7 Z + L8) / R,
 *   R = L9 X + L10 Y + L11 Z + 1,
 * where (u, v) is the observed (distorted) pixel and, with ξ = u − u0,
 * η = v − v0, r² = ξ² + η² and (u0, v0) the distortion centre,
 *   Δu = ξ (L12 r² + L13 r⁴ + L14 r⁶) + L15 (r² + 2 ξ²) + L16 ξ η,
 *   Δv = η (L12 r² + L13 r⁴ + L14 r⁶) + L15 ξ η + L16 (r² + 2 η²).
 * The same sign convention is used to calibrate and to correct points
 * before reconstruction. The distortion centre is the principal point of
 * the linear (11-parameter) solution, held fixed while the distortion
 * terms are refined. REFERENCE §1 lets it follow the principal point of
 * the refined L1..L11 (option centre_follows_L); with a cube's 26 points
 * that point is barely determined, and Levenberg–Marquardt then crawls
 * along a flat valley (3× the iterations, up to 66 against 8) to centres
 * twice as far from the true one, for the same 3D accuracy
 * (test_dlt.c: test_distortion_refinement_converges).
 * A camera read from elsewhere without a centre uses the principal point.
 * All functions are thread-safe (no shared state).
 */
#ifndef ARMDYN_DLT_H
#define ARMDYN_DLT_H

#include <stddef.h>

#include "armdyn/status.h"
#include "armdyn/vec.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A calibrated camera: plain data, copy freely. */
typedef struct {
  double L[11];   /* L1..L11: L1–L3, L5–L7 in px/m; L4, L8 in px; L9–L11 in 1/m */
  double dist[5]; /* L12 (px⁻²), L13 (px⁻⁴), L14 (px⁻⁶) radial; L15, L16 (px⁻¹)
                     decentring; all 0 for a distortion-free camera */
  int has_centre; /* 1: (u0, v0) of the distortion terms is centre_px, fixed at
                     calibration; 0: it is the principal point of L1..L11 (Kwon) */
  double centre_px[2]; /* px, used when has_centre */
} AdDltCamera;

typedef enum {
  AD_DLT_NORMALISED = 0, /* Hartley normalisation, homogeneous 12-vector by SVD (default) */
  AD_DLT_PLAIN           /* unnormalised linear least squares with L12 = 1 (vailá, Kwon) */
} AdDltMethod;

typedef struct {
  AdDltMethod method;
  int n_radial;   /* radial distortion terms to estimate: 0 (none) … 3 (L12..L14) */
  int decentring; /* 1: also estimate L15, L16 */
  int max_iterations;       /* Levenberg–Marquardt iterations (distortion only) */
  int centre_follows_L;     /* 1: the distortion centre is the principal point of the
                               refined L1..L11 (Kwon's model as REFERENCE §1 reads);
                               0 (default): held at the linear solution's (see above) */
  double planarity_limit;   /* smallest/largest singular value of the centred control points
                               below which they count as coplanar (default 0.01) */
  double mismatch_limit;    /* RMS reprojection residual / RMS distance of the image points
                               from their centroid above which the clicks do not belong to
                               the control points (default 0.25; 0: no check) */
} AdDltOptions;

/* Defaults: normalised linear DLT, no distortion, 100 iterations, fixed
 * distortion centre, planarity limit 0.01, mismatch limit 0.25. */
AdDltOptions ad_dlt_default_options(void);

/* What a calibration measured. */
typedef struct {
  size_t n_points;     /* control points used */
  size_t n_params;     /* parameters estimated (11 + distortion terms) */
  double rms_px;       /* RMS reprojection distance, px: sqrt(Σ(du² + dv²) / n) */
  double max_px;       /* largest reprojection distance, px */
  int iterations;      /* Levenberg–Marquardt iterations done (0 without distortion) */
  double rank_ratio;   /* smallest / largest singular value of the normalised linear
                          system: near 0 means the points barely determine the camera */
} AdDltReport;

/* Calibrates one camera from n matched control points.
 * X: n object points, m, lab frame. uv: n × 2 observed pixels (u, v).
 * residual_px: NULL or n entries receiving each point's reprojection
 * distance, px. report may be NULL.
 * Statuses: AD_ERR_BAD_INPUT (n < 6, fewer than (11 + terms)/2 points for
 * the distortion asked, a non-finite coordinate: the message names the
 * point, counted from 1), AD_ERR_DEGENERATE (collinear or
 * coplanar control points, found by the SVD of the centred cloud; image
 * points that leave the system rank deficient; image points that fit no
 * camera, i.e. an RMS residual above mismatch_limit × their spread, as
 * when the clicks are not in the order of the ids), AD_ERR_NO_CONVERGE,
 * AD_ERR_NOMEM. Nothing is written to *cam unless AD_OK. */
AdStatus ad_dlt_calibrate(AdDltCamera *cam, AdDltReport *report, double *residual_px,
                          const AdVec3 *X, const double *uv, size_t n,
                          const AdDltOptions *options, AdError *err);

/* Checks that n control points span 3D space: AD_ERR_BAD_INPUT when n < 6
 * or a point is not finite, AD_ERR_DEGENERATE when they are collinear or
 * coplanar (singular values of the centred cloud: s2 < limit·s1, resp.
 * s3 < limit·s1), with a sentence giving the extent in mm. */
AdStatus ad_dlt_check_geometry(const AdVec3 *X, size_t n, double planarity_limit, AdError *err);

/* Linear projection (no distortion): the corrected pixel (u + Δu, v + Δv)
 * of X (m, lab frame). Returns 0, or -1 when X lies in the camera's
 * principal plane (R = 0). (Points behind the camera also project: the
 * DLT has no sign.) */
int ad_dlt_project_linear(const AdDltCamera *cam, AdVec3 X, double *u, double *v);

/* Corrects an observed pixel for lens distortion: (u + Δu, v + Δv). */
void ad_dlt_correct(const AdDltCamera *cam, double u, double v, double *uc, double *vc);

/* Inverse of ad_dlt_correct: the observed pixel (u, v) whose correction
 * is (uc, vc), by Newton iterations (for drawing a corrected-space line,
 * e.g. the epipolar line, on the image as the curve the lens makes of it).
 * Returns 0, or -1 when the iteration does not converge. */
int ad_dlt_uncorrect(const AdDltCamera *cam, double uc, double vc, double *u, double *v);

/* Full projection: the observed (distorted) pixel of X, i.e.
 * ad_dlt_uncorrect of the linear projection. Returns 0, or -1 when the
 * linear projection fails or the inversion does not converge. */
int ad_dlt_project(const AdDltCamera *cam, AdVec3 X, double *u, double *v);

/* 1 when any distortion term is non-zero. */
int ad_dlt_has_distortion(const AdDltCamera *cam);

/* Centre (u0, v0) of the distortion terms, px: centre_px when has_centre,
 * else the principal point. */
void ad_dlt_distortion_centre(const AdDltCamera *cam, double *u0, double *v0);

/* Principal point (u0, v0), px (REFERENCE §1). */
void ad_dlt_principal_point(const AdDltCamera *cam, double *u0, double *v0);

/* Camera (projection) centre, m, lab frame: solves
 * [L1 L2 L3; L5 L6 L7; L9 L10 L11] C = −[L4; L8; 1].
 * AD_ERR_SINGULAR for a degenerate camera. */
AdStatus ad_dlt_camera_centre(const AdDltCamera *cam, AdVec3 *centre);

/* Epipolar line in view b of the observed pixel (ua, va) of view a:
 * line[0] u + line[1] v + line[2] = 0 in b's corrected pixel coordinates,
 * scaled so that line[0]² + line[1]² = 1 (so line·(u, v, 1) is a signed
 * distance in px). The ray of camera a through the pixel is projected
 * into b. With lens distortion, draw it on b's image through
 * ad_dlt_uncorrect. AD_ERR_SINGULAR when a has no camera centre (its
 * L1–L3, L5–L7, L9–L11 are singular); AD_ERR_DEGENERATE when the two
 * cameras share a centre. */
AdStatus ad_dlt_epipolar_line(double line[3], const AdDltCamera *a, const AdDltCamera *b,
                              double ua, double va);

#ifdef __cplusplus
}
#endif
#endif
