/* scene_cube.c — the calibration cube as a camera sees it: a frame of dark
 * anodised rods along its 12 edges, thinner grey rods crossing each face
 * through its centre, and white balls at the 26 control points
 * (ad_vlab_cube_points), whose projected centres and visible fractions are
 * the truth of a calibration video. */
#include "scene_private.h"

#include <math.h>

void ad_scene_draw_cube(AdVlabScene *sc, AdImageRGB *img)
{
  double s = sc->opt.cube_side_m;
  AdRgb rod = ad_rgb(0.20, 0.21, 0.23), cross = ad_rgb(0.42, 0.42, 0.44);
  /* Edges: from each corner to its neighbours in +x, +y, +z. */
  for (int c = 0; c < 8; c++) {
    AdVec3 a = ad_v3(s * (c & 1), s * ((c >> 1) & 1), s * ((c >> 2) & 1));
    for (int axis = 0; axis < 3; axis++) {
      if (c & (1 << axis))
        continue;
      AdVec3 pts[5];
      double r[5];
      for (int k = 0; k < 5; k++) {
        double f = s * k / 4.0;
        pts[k] = ad_v3_add(a, ad_v3(axis == 0 ? f : 0, axis == 1 ? f : 0, axis == 2 ? f : 0));
        r[k] = 0.0025 * s;
      }
      ad_scene_draw_tube(sc, img, pts, r, 5, rod, 0.35);
    }
  }
  /* Face crosses: on each face, two rods through its centre. */
  for (int axis = 0; axis < 3; axis++)
    for (int side = 0; side < 2; side++)
      for (int dir = 0; dir < 2; dir++) {
        int a1 = (axis + 1 + dir) % 3, a2 = (axis + 2 - dir) % 3;
        AdVec3 pts[4];
        double r[4];
        for (int k = 0; k < 4; k++) {
          double p[3];
          p[axis] = side * s;
          p[a1] = 0.5 * s;
          p[a2] = s * k / 3.0;
          pts[k] = ad_v3(p[0], p[1], p[2]);
          r[k] = 0.0015 * s;
        }
        ad_scene_draw_tube(sc, img, pts, r, 4, cross, 0.25);
      }
  AdVec3 X[AD_VLAB_CUBE_POINTS];
  int ids[AD_VLAB_CUBE_POINTS];
  ad_vlab_cube_points(X, ids, s);
  /* Nearest first, so that a ball hides those behind it. */
  int order[AD_VLAB_CUBE_POINTS];
  for (int k = 0; k < AD_VLAB_CUBE_POINTS; k++) {
    int p = k;
    while (p > 0 && ad_vlab_depth(&sc->cam, X[order[p - 1]]) > ad_vlab_depth(&sc->cam, X[k])) {
      order[p] = order[p - 1];
      p--;
    }
    order[p] = k;
  }
  for (int n = 0; n < AD_VLAB_CUBE_POINTS; n++) {
    int k = order[n];
    sc->cube_truth[k] =
        ad_scene_draw_ball(sc, img, X[k], AD_VLAB_CUBE_BALL_M * s, NULL, NULL, 0.03 * s);
  }
}
