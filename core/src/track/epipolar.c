/* epipolar.c — what a second calibrated camera tells about a marker
 * (track.h): the epipolar line drawn as the curve the lens makes of it,
 * a pixel's distance from that line, and the tracker's 3D prediction put
 * on the other camera's ray. Lines live in corrected (distortion-free)
 * pixel coordinates (dlt.h); observed pixels are corrected before any
 * distance and uncorrected for drawing. */
#include <math.h>

#include "armdyn/track.h"
#include "stereo_help.h"

double ad_epipolar_distance(const double line[3], const AdDltCamera *b, double u_px, double v_px)
{
  double uc, vc;
  ad_dlt_correct(b, u_px, v_px, &uc, &vc);
  return fabs(line[0] * uc + line[1] * vc + line[2]);
}

AdStatus ad_epipolar_curve(double *uv, size_t max_points, size_t *n_points,
                           const AdDltCamera *a, const AdDltCamera *b, double ua_px, double va_px,
                           int width_px, int height_px, AdError *err)
{
  *n_points = 0;
  if (max_points < 2 || width_px <= 0 || height_px <= 0 || !isfinite(ua_px) || !isfinite(va_px))
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "An epipolar curve needs ≥ 2 points, an image size and a finite pixel.");
  double l[3];
  AdStatus st = ad_dlt_epipolar_line(l, a, b, ua_px, va_px);
  if (st != AD_OK)
    return ad_error_set(err, st, "No epipolar line: %s.", ad_status_str(st));
  /* Clip the line p0 + s d to the image grown by half a frame (Liang–Barsky). */
  double lo[2] = {-0.5 * width_px, -0.5 * height_px}, hi[2] = {1.5 * width_px, 1.5 * height_px};
  double p0[2] = {-l[0] * l[2], -l[1] * l[2]}, d[2] = {-l[1], l[0]};
  double s0 = -INFINITY, s1 = INFINITY;
  for (int k = 0; k < 2; k++) {
    if (fabs(d[k]) < 1e-12) {
      if (p0[k] < lo[k] || p0[k] > hi[k])
        return AD_OK;
      continue;
    }
    double ta = (lo[k] - p0[k]) / d[k], tb = (hi[k] - p0[k]) / d[k];
    s0 = fmax(s0, fmin(ta, tb));
    s1 = fmin(s1, fmax(ta, tb));
  }
  if (!(s0 < s1))
    return AD_OK;
  size_t n = 0;
  for (size_t i = 0; i < max_points; i++) {
    double s = s0 + (s1 - s0) * (double)i / (double)(max_points - 1), u, v;
    if (ad_dlt_uncorrect(b, p0[0] + s * d[0], p0[1] + s * d[1], &u, &v) != 0)
      continue;
    uv[2 * n] = u, uv[2 * n + 1] = v;
    n++;
  }
  *n_points = n;
  return AD_OK;
}

/* (L9, L10, L11)·v: the denominator's row of cam's projection (dlt.h). */
static double denominator_row(const AdDltCamera *cam, AdVec3 v)
{
  const double *L = cam->L;
  return L[8] * v.x + L[9] * v.y + L[10] * v.z;
}

double ad_stereo_denominator(const AdDltCamera *cam, AdVec3 X)
{
  return denominator_row(cam, X) + 1.0;
}

int ad_stereo_ray(AdVec3 *C, AdVec3 *d, const AdDltCamera *cam, double u, double v, int front)
{
  if (ad_dlt_camera_centre(cam, C) != AD_OK)
    return -1;
  double uc, vc;
  ad_dlt_correct(cam, u, v, &uc, &vc);
  const double *L = cam->L;
  AdVec3 nu = ad_v3(L[0] - uc * L[8], L[1] - uc * L[9], L[2] - uc * L[10]);
  AdVec3 nv = ad_v3(L[4] - vc * L[8], L[5] - vc * L[9], L[6] - vc * L[10]);
  AdVec3 n = ad_v3_cross(nu, nv);
  double nn = sqrt(ad_v3_dot(n, n));
  if (!(nn > 0))
    return -1;
  /* n = adj(M) (u, v, 1) for M = L's 3 × 3 part: its sign is Hartley and
   * Zisserman's (2004, §6.2.3: depth ∝ sign(det M) w), front only for a
   * right-handed lab frame seen with u right, v down. The denominator R
   * is 0 at C and R(C + s n) = s (L9, L10, L11)·n, so the side of the
   * camera's principal plane R = 0 that n points to is known; it is
   * turned to the side where R has the sign `front` (that of points the
   * camera saw). */
  double w = denominator_row(cam, n);
  if (front < 0 ? w > 0 : w < 0)
    n = ad_v3_scale(n, -1.0);
  *d = ad_v3_scale(n, 1.0 / nn);
  return 0;
}

int ad_stereo_predict(double *u, double *v, const AdDltCamera *self, const AdDltCamera *other,
                      AdVec3 X_guess, double uo, double vo)
{
  AdVec3 C, d;
  if (ad_stereo_ray(&C, &d, other, uo, vo, 0) != 0) /* d's sign does not matter here */
    return -1;
  AdVec3 X = ad_v3_add(C, ad_v3_scale(d, ad_v3_dot(ad_v3_sub(X_guess, C), d)));
  return ad_dlt_project(self, X, u, v);
}

int ad_epipolar_foot(double *u, double *v, const double line[3], const AdDltCamera *b, double u0,
                     double v0)
{
  double uc, vc;
  ad_dlt_correct(b, u0, v0, &uc, &vc);
  double d = line[0] * uc + line[1] * vc + line[2];
  return ad_dlt_uncorrect(b, uc - d * line[0], vc - d * line[1], u, v);
}
