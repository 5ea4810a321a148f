/* demo_points.c — a few points moving smoothly through the cube volume,
 * the 3D truth behind the tracks `synth-cameras` writes so that anyone can
 * try `calibrate` and `reconstruct` without a camera. (The arm's own
 * motions are another part of the virtual lab.) */
#include "armdyn/vlab_cameras.h"

#include <math.h>
#include <stdio.h>

#include "armdyn/trc.h"

AdStatus ad_vlab_demo_points(AdTrc *out)
{
  /* Lissajous paths, amplitudes within [0.2, 0.8] m of the 1 m cube. */
  static const double freq[3][3] = {{0.5, 0.75, 0.25}, {0.3, 0.6, 0.9}, {0.8, 0.4, 0.55}};
  static const double phase[3] = {0.0, 1.3, 2.1};
  for (size_t k = 0; k < out->n_markers; k++) {
    char name[32];
    snprintf(name, sizeof name, "P%zu", k + 1);
    AdStatus st = ad_trc_set_name(out, k, name);
    if (st != AD_OK)
      return st;
  }
  const double two_pi = 6.283185307179586476925;
  for (size_t f = 0; f < out->n_frames; f++) {
    double t = out->time_s[f];
    for (size_t k = 0; k < out->n_markers; k++) {
      const double *w = freq[k % 3];
      double ph = phase[k % 3] + 0.7 * (double)(k / 3);
      AdVec3 p = ad_v3(0.5 + 0.3 * sin(two_pi * w[0] * t + ph),
                       0.5 + 0.3 * sin(two_pi * w[1] * t + 2.0 * ph),
                       0.5 + 0.3 * cos(two_pi * w[2] * t + ph));
      ad_trc_set_point(out, f, k, p);
    }
  }
  return AD_OK;
}
