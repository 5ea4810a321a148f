/* cameras.c — the virtual lab's pinhole cameras with lens distortion:
 * placement, projection, the exact inverse of the lens, the true DLT
 * parameters of the linear part, and noisy observation of 3D points.
 * They make the ground truth the calibration and reconstruction stages
 * are tested and benchmarked against (DESIGN §5). See vlab_cameras.h. */
#include "armdyn/vlab_cameras.h"

#include <math.h>
#include <string.h>

AdStatus ad_vlab_camera_look_at(AdVlabCamera *cam, int width_px, int height_px, double fx_px,
                                double fy_px, AdVec3 centre_m, AdVec3 target_m, AdVec3 up)
{
  if (width_px <= 0 || height_px <= 0 || !(fx_px > 0) || !(fy_px > 0))
    return AD_ERR_BAD_INPUT;
  AdVec3 z = ad_v3_sub(target_m, centre_m);
  if (!(ad_v3_norm(z) > 0))
    return AD_ERR_BAD_INPUT;
  z = ad_v3_unit(z);
  AdVec3 x = ad_v3_cross(z, up);
  if (!(ad_v3_norm(x) > 1e-9 * ad_v3_norm(up)))
    return AD_ERR_BAD_INPUT;
  x = ad_v3_unit(x);
  AdVec3 y = ad_v3_cross(z, x); /* image down */
  memset(cam, 0, sizeof *cam);
  cam->width_px = width_px;
  cam->height_px = height_px;
  cam->fx_px = fx_px;
  cam->fy_px = fy_px;
  cam->cx_px = 0.5 * width_px;
  cam->cy_px = 0.5 * height_px;
  cam->R_cam_ground = ad_m3_transpose(ad_m3_from_cols(x, y, z));
  cam->centre_m = centre_m;
  return AD_OK;
}

void ad_vlab_camera_default(AdVlabCamera *cam, int index, AdVlabResolution res, int distorted)
{
  const double deg = 3.14159265358979323846 / 180.0;
  double az = (index == 0 ? -30.0 : -120.0) * deg;
  AdVec3 target = ad_v3(0.5, 0.5, 0.5); /* the centre of the 1 m cube */
  AdVec3 centre = ad_v3(0.5 + 4.0 * cos(az), 0.5 + 4.0 * sin(az), 1.2);
  if (res == AD_VLAB_HD) {
    ad_vlab_camera_look_at(cam, 1920, 1080, 1800.0, 1800.0, centre, target, ad_v3(0, 0, 1));
    cam->cx_px += index == 0 ? 7.5 : -6.0;
    cam->cy_px += index == 0 ? -5.0 : 4.0;
    if (distorted) {
      cam->k1 = -0.12;
      cam->k2 = 0.05;
      cam->p1 = 2e-4;
      cam->p2 = 3e-4;
    }
  } else {
    /* Digitised NTSC: pixels slightly taller than wide. */
    ad_vlab_camera_look_at(cam, 640, 480, 800.0, 796.0, centre, target, ad_v3(0, 0, 1));
    cam->cx_px += index == 0 ? 4.2 : -3.6;
    cam->cy_px += index == 0 ? -3.1 : 2.5;
    if (distorted) {
      cam->k1 = -0.22;
      cam->k2 = 0.09;
      cam->p1 = 4e-4;
      cam->p2 = -6e-4;
    }
  }
}

double ad_vlab_depth(const AdVlabCamera *cam, AdVec3 X)
{
  return ad_m3_mul_v(cam->R_cam_ground, ad_v3_sub(X, cam->centre_m)).z;
}

/* Lens model in normalised coordinates, with its Jacobian (row-major 2×2). */
static void distort(const AdVlabCamera *c, double x, double y, double *xd, double *yd, double j[4])
{
  double r2 = x * x + y * y;
  double rad = 1.0 + r2 * (c->k1 + r2 * (c->k2 + r2 * c->k3));
  *xd = x * rad + 2.0 * c->p1 * x * y + c->p2 * (r2 + 2.0 * x * x);
  *yd = y * rad + c->p1 * (r2 + 2.0 * y * y) + 2.0 * c->p2 * x * y;
  if (j) {
    double g = 2.0 * c->k1 + r2 * (4.0 * c->k2 + 6.0 * c->k3 * r2);
    j[0] = rad + g * x * x + 2.0 * c->p1 * y + 6.0 * c->p2 * x;
    j[1] = g * x * y + 2.0 * c->p1 * x + 2.0 * c->p2 * y;
    j[2] = g * x * y + 2.0 * c->p1 * x + 2.0 * c->p2 * y;
    j[3] = rad + g * y * y + 6.0 * c->p1 * y + 2.0 * c->p2 * x;
  }
}

int ad_vlab_project(const AdVlabCamera *cam, AdVec3 X, double *u, double *v)
{
  AdVec3 p = ad_m3_mul_v(cam->R_cam_ground, ad_v3_sub(X, cam->centre_m));
  if (!(p.z > 1e-9))
    return -1;
  double xd, yd;
  distort(cam, p.x / p.z, p.y / p.z, &xd, &yd, NULL);
  *u = cam->fx_px * xd + cam->cx_px;
  *v = cam->fy_px * yd + cam->cy_px;
  return 0;
}

int ad_vlab_undistort(const AdVlabCamera *cam, double u, double v, double *ui, double *vi)
{
  double xd = (u - cam->cx_px) / cam->fx_px, yd = (v - cam->cy_px) / cam->fy_px;
  double x = xd, y = yd;
  for (int it = 0; it < 50; it++) {
    double fx, fy, j[4];
    distort(cam, x, y, &fx, &fy, j);
    fx -= xd;
    fy -= yd;
    double det = j[0] * j[3] - j[1] * j[2];
    if (!(fabs(det) > 1e-12))
      return -1;
    double sx = (j[3] * fx - j[1] * fy) / det, sy = (j[0] * fy - j[2] * fx) / det;
    x -= sx;
    y -= sy;
    if (fabs(sx) + fabs(sy) < 1e-15) {
      *ui = cam->fx_px * x + cam->cx_px;
      *vi = cam->fy_px * y + cam->cy_px;
      return 0;
    }
  }
  return -1;
}

AdStatus ad_vlab_camera_dlt(const AdVlabCamera *cam, AdDltCamera *dlt)
{
  /* P = K [R | −R C] */
  const AdMat3 *R = &cam->R_cam_ground;
  double K[3][3] = {{cam->fx_px, 0, cam->cx_px}, {0, cam->fy_px, cam->cy_px}, {0, 0, 1}};
  double P[3][4];
  AdVec3 rc = ad_m3_mul_v(*R, cam->centre_m);
  double t[3] = {-rc.x, -rc.y, -rc.z};
  for (int r = 0; r < 3; r++) {
    for (int c = 0; c < 3; c++)
      P[r][c] = K[r][0] * R->m[0][c] + K[r][1] * R->m[1][c] + K[r][2] * R->m[2][c];
    P[r][3] = K[r][0] * t[0] + K[r][1] * t[1] + K[r][2] * t[2];
  }
  double w = P[2][3]; /* depth of the ground origin */
  if (!(fabs(w) > 1e-9))
    return AD_ERR_DEGENERATE;
  memset(dlt, 0, sizeof *dlt);
  for (int k = 0; k < 4; k++) {
    dlt->L[k] = P[0][k] / w;
    dlt->L[4 + k] = P[1][k] / w;
  }
  for (int k = 0; k < 3; k++)
    dlt->L[8 + k] = P[2][k] / w;
  return AD_OK;
}

size_t ad_vlab_observe(const AdVlabCamera *cam, const AdVec3 *X, size_t n, double sigma_px,
                       AdRng *rng, double *uv)
{
  size_t seen = 0;
  for (size_t i = 0; i < n; i++) {
    double u, v;
    if (ad_vlab_project(cam, X[i], &u, &v) != 0 || !(u >= 0 && u < cam->width_px) ||
        !(v >= 0 && v < cam->height_px)) {
      uv[2 * i] = uv[2 * i + 1] = NAN;
      continue;
    }
    if (sigma_px > 0) {
      u += sigma_px * ad_rng_gauss(rng);
      v += sigma_px * ad_rng_gauss(rng);
    }
    uv[2 * i] = u;
    uv[2 * i + 1] = v;
    seen++;
  }
  return seen;
}
