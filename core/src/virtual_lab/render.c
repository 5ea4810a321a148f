/* render.c — grey-level frames of the virtual lab (see vlab_render.h): the
 * cube and marker blobs projected through a camera with its lens, drawn
 * with area-weighted anti-aliasing. The truth for tracking tests and the
 * material of demo videos (DESIGN §5). */
#include "armdyn/vlab_render.h"

#include <math.h>

void ad_vlab_draw_disc(AdImage8 *img, double u, double v, double radius_px, unsigned char level)
{
  if (!(radius_px > 0) || !isfinite(u) || !isfinite(v))
    return;
  /* The pixel box of the disc, clipped to the image in floating point
   * (a centre or radius beyond int range must not overflow the casts). */
  double fi0 = fmax(floor(u - radius_px - 1), 0.0);
  double fi1 = fmin(ceil(u + radius_px + 1), img->width - 1.0);
  double fj0 = fmax(floor(v - radius_px - 1), 0.0);
  double fj1 = fmin(ceil(v + radius_px + 1), img->height - 1.0);
  if (!(fi0 <= fi1 && fj0 <= fj1))
    return; /* entirely outside the image */
  int i0 = (int)fi0, i1 = (int)fi1, j0 = (int)fj0, j1 = (int)fj1;
  for (int j = j0; j <= j1; j++)
    for (int i = i0; i <= i1; i++) {
      /* Coverage of the pixel by the disc: 4 × 4 supersampling of the
       * pixel, each sample weighted by a one-sample-wide linear edge. */
      double cov = 0.0;
      for (int b = 0; b < 4; b++)
        for (int a = 0; a < 4; a++) {
          double du = i + (a + 0.5) / 4.0 - u, dv = j + (b + 0.5) / 4.0 - v;
          double c = radius_px + 0.125 - sqrt(du * du + dv * dv);
          cov += c >= 0.25 ? 1.0 : c > 0 ? c / 0.25 : 0.0;
        }
      cov /= 16.0;
      if (cov <= 0)
        continue;
      unsigned char *p = &img->pixels[(size_t)j * (size_t)img->width + (size_t)i];
      double nv = *p + cov * ((double)level - *p);
      *p = (unsigned char)lround(nv < 0 ? 0 : nv > 255 ? 255 : nv);
    }
}

/* Image radius of a sphere of radius r_m at X (simple pinhole estimate). */
static double image_radius(const AdVlabCamera *cam, AdVec3 X, double r_m)
{
  double z = ad_vlab_depth(cam, X);
  return z > 0 ? 0.5 * (cam->fx_px + cam->fy_px) * r_m / z : 0.0;
}

void ad_vlab_render_cube(AdImage8 *img, const AdVlabCamera *cam, double side_m,
                         double marker_radius_m)
{
  /* Edges: from each corner to its neighbours in +x, +y, +z. */
  for (int c = 0; c < 8; c++) {
    AdVec3 a = ad_v3(side_m * (c & 1), side_m * ((c >> 1) & 1), side_m * ((c >> 2) & 1));
    for (int axis = 0; axis < 3; axis++) {
      if (c & (1 << axis))
        continue;
      AdVec3 d = ad_v3(axis == 0 ? side_m : 0, axis == 1 ? side_m : 0, axis == 2 ? side_m : 0);
      double ua, va, ub, vb;
      if (ad_vlab_project(cam, a, &ua, &va) != 0 ||
          ad_vlab_project(cam, ad_v3_add(a, d), &ub, &vb) != 0)
        continue;
      double length_px = hypot(ub - ua, vb - va);
      if (!(length_px < 50000.0))
        continue; /* an edge through the camera's plane: not drawn */
      int steps = (int)ceil(2.0 * length_px) + 1;
      for (int s = 0; s <= steps; s++) {
        double u, v;
        if (ad_vlab_project(cam, ad_v3_add(a, ad_v3_scale(d, (double)s / steps)), &u, &v) == 0)
          ad_vlab_draw_disc(img, u, v, 0.6, AD_VLAB_EDGE);
      }
    }
  }
  AdVec3 X[AD_VLAB_CUBE_POINTS];
  int ids[AD_VLAB_CUBE_POINTS];
  ad_vlab_cube_points(X, ids, side_m);
  ad_vlab_render_markers(img, cam, X, AD_VLAB_CUBE_POINTS, marker_radius_m);
}

size_t ad_vlab_render_markers(AdImage8 *img, const AdVlabCamera *cam, const AdVec3 *X, size_t n,
                              double marker_radius_m)
{
  size_t drawn = 0;
  for (size_t i = 0; i < n; i++) {
    double u, v;
    if (!ad_v3_isfinite(X[i]) || ad_vlab_project(cam, X[i], &u, &v) != 0)
      continue;
    if (u < 0 || v < 0 || u >= img->width || v >= img->height)
      continue;
    ad_vlab_draw_disc(img, u, v, image_radius(cam, X[i], marker_radius_m), AD_VLAB_MARKER);
    drawn++;
  }
  return drawn;
}
