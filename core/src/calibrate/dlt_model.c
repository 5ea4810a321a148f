/* dlt_model.c — evaluating a calibrated DLT camera: linear projection,
 * lens-distortion correction and its inverse, principal point, camera
 * centre, epipolar line (REFERENCE §1). Used by calibration (residuals),
 * reconstruction (correction of observed points) and the digitiser (the
 * epipolar line of a point clicked in the other view). */
#include "armdyn/dlt.h"

#include <math.h>

#include "armdyn/linalg.h"

int ad_dlt_project_linear(const AdDltCamera *cam, AdVec3 X, double *u, double *v)
{
  const double *L = cam->L;
  double r = L[8] * X.x + L[9] * X.y + L[10] * X.z + 1.0;
  if (!(fabs(r) > 1e-300))
    return -1;
  *u = (L[0] * X.x + L[1] * X.y + L[2] * X.z + L[3]) / r;
  *v = (L[4] * X.x + L[5] * X.y + L[6] * X.z + L[7]) / r;
  return isfinite(*u) && isfinite(*v) ? 0 : -1;
}

void ad_dlt_principal_point(const AdDltCamera *cam, double *u0, double *v0)
{
  const double *L = cam->L;
  double n = L[8] * L[8] + L[9] * L[9] + L[10] * L[10];
  *u0 = (L[0] * L[8] + L[1] * L[9] + L[2] * L[10]) / n;
  *v0 = (L[4] * L[8] + L[5] * L[9] + L[6] * L[10]) / n;
}

void ad_dlt_distortion_centre(const AdDltCamera *cam, double *u0, double *v0)
{
  if (cam->has_centre) {
    *u0 = cam->centre_px[0];
    *v0 = cam->centre_px[1];
  } else {
    ad_dlt_principal_point(cam, u0, v0);
  }
}

int ad_dlt_has_distortion(const AdDltCamera *cam)
{
  for (int i = 0; i < 5; i++)
    if (cam->dist[i] != 0.0)
      return 1;
  return 0;
}

/* Δ(ξ, η) and, when jac is not NULL, ∂Δ/∂(ξ, η) (row-major 2×2). */
static void distortion(const double d[5], double xi, double eta, double delta[2], double jac[4])
{
  double r2 = xi * xi + eta * eta;
  double k = r2 * (d[0] + r2 * (d[1] + r2 * d[2]));
  double p1 = d[3], p2 = d[4];
  delta[0] = xi * k + p1 * (r2 + 2.0 * xi * xi) + p2 * xi * eta;
  delta[1] = eta * k + p1 * xi * eta + p2 * (r2 + 2.0 * eta * eta);
  if (jac) {
    double g = 2.0 * d[0] + r2 * (4.0 * d[1] + 6.0 * d[2] * r2); /* dk/dξ = g ξ */
    jac[0] = k + g * xi * xi + 6.0 * p1 * xi + p2 * eta;
    jac[1] = g * xi * eta + 2.0 * p1 * eta + p2 * xi;
    jac[2] = g * xi * eta + p1 * eta + 2.0 * p2 * xi;
    jac[3] = k + g * eta * eta + p1 * xi + 6.0 * p2 * eta;
  }
}

void ad_dlt_correct(const AdDltCamera *cam, double u, double v, double *uc, double *vc)
{
  double u0, v0, delta[2];
  ad_dlt_distortion_centre(cam, &u0, &v0);
  distortion(cam->dist, u - u0, v - v0, delta, NULL);
  *uc = u + delta[0];
  *vc = v + delta[1];
}

int ad_dlt_uncorrect(const AdDltCamera *cam, double uc, double vc, double *u, double *v)
{
  if (!ad_dlt_has_distortion(cam)) {
    *u = uc;
    *v = vc;
    return 0;
  }
  /* Newton on (u, v) + Δ(u − u0, v − v0) = (uc, vc), from (uc, vc). */
  double u0, v0;
  ad_dlt_distortion_centre(cam, &u0, &v0);
  double x = uc, y = vc;
  for (int it = 0; it < 50; it++) {
    double delta[2], j[4];
    distortion(cam->dist, x - u0, y - v0, delta, j);
    double fx = x + delta[0] - uc, fy = y + delta[1] - vc;
    double a = 1.0 + j[0], b = j[1], c = j[2], d = 1.0 + j[3];
    double det = a * d - b * c;
    if (!(fabs(det) > 1e-12))
      return -1;
    double sx = (d * fx - b * fy) / det, sy = (a * fy - c * fx) / det;
    x -= sx;
    y -= sy;
    if (!isfinite(x) || !isfinite(y))
      return -1;
    if (fabs(sx) + fabs(sy) < 1e-10 * (1.0 + fabs(x) + fabs(y))) {
      *u = x;
      *v = y;
      return 0;
    }
  }
  return -1;
}

int ad_dlt_project(const AdDltCamera *cam, AdVec3 X, double *u, double *v)
{
  double tu, tv;
  if (ad_dlt_project_linear(cam, X, &tu, &tv) != 0)
    return -1;
  return ad_dlt_uncorrect(cam, tu, tv, u, v);
}

AdStatus ad_dlt_camera_centre(const AdDltCamera *cam, AdVec3 *centre)
{
  const double *L = cam->L;
  double a[9] = {L[0], L[1], L[2], L[4], L[5], L[6], L[8], L[9], L[10]};
  double b[3] = {-L[3], -L[7], -1.0};
  int ipiv[3];
  double rcond = 0.0;
  AdStatus st = ad_la_lu_factor(a, 3, ipiv, &rcond);
  if (st != AD_OK || !(rcond > 1e-14))
    return AD_ERR_SINGULAR;
  st = ad_la_lu_solve(a, 3, ipiv, b, 1);
  if (st != AD_OK)
    return st;
  *centre = ad_v3(b[0], b[1], b[2]);
  return ad_v3_isfinite(*centre) ? AD_OK : AD_ERR_SINGULAR;
}

/* P X̃ for the 3×4 projection matrix of cam and a homogeneous point. */
static void project_h(const AdDltCamera *cam, const double X[4], double x[3])
{
  const double *L = cam->L;
  x[0] = L[0] * X[0] + L[1] * X[1] + L[2] * X[2] + L[3] * X[3];
  x[1] = L[4] * X[0] + L[5] * X[1] + L[6] * X[2] + L[7] * X[3];
  x[2] = L[8] * X[0] + L[9] * X[1] + L[10] * X[2] + X[3];
}

AdStatus ad_dlt_epipolar_line(double line[3], const AdDltCamera *a, const AdDltCamera *b,
                              double ua, double va)
{
  AdVec3 c;
  if (ad_dlt_camera_centre(a, &c) != AD_OK)
    return AD_ERR_SINGULAR;
  double u, v;
  ad_dlt_correct(a, ua, va, &u, &v);
  /* The ray of a through (u, v) is the intersection of the planes
   * (row1 − u row3)·X̃ = 0 and (row2 − v row3)·X̃ = 0: its direction is
   * the cross product of their normals, and it passes through c. */
  const double *L = a->L;
  AdVec3 n1 = ad_v3(L[0] - u * L[8], L[1] - u * L[9], L[2] - u * L[10]);
  AdVec3 n2 = ad_v3(L[4] - v * L[8], L[5] - v * L[9], L[6] - v * L[10]);
  AdVec3 d = ad_v3_cross(n1, n2);
  double ch[4] = {c.x, c.y, c.z, 1.0}, dh[4] = {d.x, d.y, d.z, 0.0};
  double e[3], x[3];
  project_h(b, ch, e); /* the epipole */
  project_h(b, dh, x); /* the vanishing point of the ray */
  double scale = 1.0 + fabs(c.x) + fabs(c.y) + fabs(c.z);
  double lb = 1.0;
  for (int k = 0; k < 11; k++)
    lb += fabs(b->L[k]);
  if (!(sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) > 1e-10 * scale * lb))
    return AD_ERR_DEGENERATE; /* a's centre projects nowhere in b: the same centre */
  double l[3] = {e[1] * x[2] - e[2] * x[1], e[2] * x[0] - e[0] * x[2], e[0] * x[1] - e[1] * x[0]};
  double s = hypot(l[0], l[1]);
  if (!(s > 0.0) || !isfinite(s))
    return AD_ERR_DEGENERATE;
  for (int i = 0; i < 3; i++)
    line[i] = l[i] / s;
  return AD_OK;
}
