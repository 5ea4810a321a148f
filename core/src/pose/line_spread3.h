/* line_spread3.h — the RMS distance of three points from their best line
 * in closed form (pose.h's ad_pose_line_spread for 3 points): inline, so
 * that the dynamic trial's segment check (marker_trial.c, every segment of
 * every frame) does not pay a call and the general case's bookkeeping
 * (issue 9, 2026-12-18: the checks 1.12 → 0.89 M instructions per 10 s
 * trial, bench-kinematics; the same values).
 *
 * Three points lie in a plane: the scatter matrix has eigenvalues 0, λ2,
 * λ3 with λ2 + λ3 = T = Σ|r|² (r from the centroid) and λ2 λ3 = |u × v|² / 3
 * (u, v two sides; Cauchy–Binet), so the squared distances from the best
 * line sum to λ2, the smaller root of λ² − T λ + λ2 λ3, taken in its stable
 * form. */
#ifndef AD_POSE_LINE_SPREAD3_H
#define AD_POSE_LINE_SPREAD3_H

#include "armdyn/vec.h"

#include <math.h>

/* m; p0, p1, p2 in any one frame (m). */
static inline double pose_line_spread3(AdVec3 p0, AdVec3 p1, AdVec3 p2)
{
  AdVec3 c = ad_v3_scale(ad_v3_add(ad_v3_add(p0, p1), p2), 1.0 / 3.0);
  AdVec3 r0 = ad_v3_sub(p0, c), r1 = ad_v3_sub(p1, c), r2 = ad_v3_sub(p2, c);
  double t = ad_v3_dot(r0, r0) + ad_v3_dot(r1, r1) + ad_v3_dot(r2, r2);
  AdVec3 x = ad_v3_cross(ad_v3_sub(p1, p0), ad_v3_sub(p2, p0));
  double det = ad_v3_dot(x, x) / 3.0, disc = t * t - 4.0 * det;
  disc = disc > 0.0 ? disc : 0.0; /* rounding (and NaN) to 0 */
  double l2 = t > 0.0 ? 2.0 * det / (t + sqrt(disc)) : 0.0;
  return sqrt(l2 / 3.0);
}

#endif
