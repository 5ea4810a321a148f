/* joint_power.c — rates by differences, the hand speed, and joint powers
 * (moment × angular velocity).
 *
 * Pipeline position: metrics (metrics.h), before the statistics.
 *
 * Powers: the elbow and wrist clinical moments are projections on the
 * joint axes (joint_moments.h), so each times its angle rate is a power.
 * The shoulder moments are the net moment M_s in the humerus's own axes
 * (x1, y1, z1): M_s' = (int_rotation, −flexion, abduction); its power is
 * M_s' · ω'_arm, with ω'_arm from the y–z–x Cardan rates of
 * forward_kinematics.h: R = Rot_Y(−90°) Rot_y(−φ) Rot_z(β) Rot_x(γ), so
 *   ω' = Rot_x(γ)ᵀ [Rot_z(β)ᵀ (0, −φ̇, 0) + (0, 0, β̇)] + (γ̇, 0, 0)
 *      = (γ̇ − φ̇ sin β,  −φ̇ cos β cos γ + β̇ sin γ,  φ̇ cos β sin γ + β̇ cos γ).
 */
#include "armdyn/metrics.h"

#include <math.h>

/* d/dt of x[i·stride] at frame i from valid neighbours: central where both
 * exist, one-sided at a run's end, NaN for an isolated frame; angular:
 * differences taken modulo 2π. */
static double rate_at(const double *time_s, const double *x, size_t stride,
                      const unsigned char *valid, size_t n, size_t i, int angular)
{
  int ok_i = (!valid || valid[i]) && isfinite(x[i * stride]);
  if (!ok_i)
    return NAN;
  int ok_p = i > 0 && (!valid || valid[i - 1]) && isfinite(x[(i - 1) * stride]);
  int ok_n = i + 1 < n && (!valid || valid[i + 1]) && isfinite(x[(i + 1) * stride]);
  size_t a = ok_p ? i - 1 : i, b = ok_n ? i + 1 : i;
  if (a == b)
    return NAN;
  double d = x[b * stride] - x[a * stride];
  /* Angles given as principal values jump by 2π; a joint never turns by
   * more than π between two frames. */
  if (angular)
    d = remainder(d, 2.0 * AD_PI);
  return d / (time_s[b] - time_s[a]);
}

void ad_metrics_angle_rates(double *rate, const double *time_s, const double *angle,
                            const unsigned char *valid, size_t n)
{
  for (size_t i = 0; i < n; i++)
    for (int j = 0; j < AD_N_JOINT_ANGLES; j++)
      rate[i * AD_N_JOINT_ANGLES + (size_t)j] =
          rate_at(time_s, angle + j, AD_N_JOINT_ANGLES, valid, n, i, 1);
}

void ad_metrics_hand_speed(double *speed, const double *time_s, const AdVec3 *hand,
                           const unsigned char *valid, size_t n)
{
  for (size_t i = 0; i < n; i++) {
    int ok_i = (!valid || valid[i]) && ad_v3_isfinite(hand[i]);
    int ok_p = i > 0 && (!valid || valid[i - 1]) && ad_v3_isfinite(hand[i - 1]);
    int ok_n = i + 1 < n && (!valid || valid[i + 1]) && ad_v3_isfinite(hand[i + 1]);
    speed[i] = NAN;
    if (ok_i && (ok_p || ok_n)) {
      size_t a = ok_p ? i - 1 : i, b = ok_n ? i + 1 : i;
      speed[i] = ad_v3_norm(ad_v3_sub(hand[b], hand[a])) / (time_s[b] - time_s[a]);
    }
  }
}

AdVec3 ad_metrics_arm_omega(const double angle[AD_N_JOINT_ANGLES],
                            const double rate[AD_N_JOINT_ANGLES])
{
  double b = angle[AD_JA_SHOULDER_ABDUCTION], g = angle[AD_JA_SHOULDER_ROTATION];
  double pd = rate[AD_JA_SHOULDER_FLEXION], bd = rate[AD_JA_SHOULDER_ABDUCTION],
         gd = rate[AD_JA_SHOULDER_ROTATION];
  return ad_v3(gd - pd * sin(b), -pd * cos(b) * cos(g) + bd * sin(g),
               pd * cos(b) * sin(g) + bd * cos(g));
}

void ad_metrics_joint_power(double *power, const double *moment, const double *angle,
                            const double *angle_rate, const unsigned char *valid, size_t n)
{
  for (size_t i = 0; i < n; i++) {
    double *p = power + i * AD_N_POWERS;
    const double *m = moment + i * AD_N_MOMENTS, *a = angle + i * AD_N_JOINT_ANGLES,
                 *r = angle_rate + i * AD_N_JOINT_ANGLES;
    if (valid && !valid[i]) {
      for (int k = 0; k < AD_N_POWERS; k++)
        p[k] = NAN;
      continue;
    }
    AdVec3 w = ad_metrics_arm_omega(a, r);
    AdVec3 ms = ad_v3(m[AD_MOM_SHOULDER_INT_ROTATION], -m[AD_MOM_SHOULDER_FLEXION],
                      m[AD_MOM_SHOULDER_ABDUCTION]);
    p[AD_POW_SHOULDER] = ad_v3_dot(ms, w);
    p[AD_POW_ELBOW_FLEXION] = m[AD_MOM_ELBOW_FLEXION] * r[AD_JA_ELBOW_FLEXION];
    p[AD_POW_PRONATION] = m[AD_MOM_ELBOW_PRONATION] * r[AD_JA_PRONATION];
    p[AD_POW_WRIST_FLEXION] = m[AD_MOM_WRIST_FLEXION] * r[AD_JA_WRIST_FLEXION];
    p[AD_POW_WRIST_DEVIATION] = m[AD_MOM_WRIST_RADIAL_DEV] * r[AD_JA_WRIST_DEVIATION];
  }
}
