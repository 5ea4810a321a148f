/* posture.c — the posture of the arm at a car control: the 7 joint angles
 * that put the hand end at a target, least squares with a
 * comfortable-posture prior (controls.h documents the objective and the
 * defaults), and the static demand there (eq. 30 with the control's
 * reaction on the hand, ext_load.h).
 *
 * Pipeline position: metrics, the car-control check (control_demand.c).
 * Jacobian: ∂p/∂θ_j = ∂r3/∂θ_j + A3 (ω'_3j × s'), s' = (−b3, 0, 0)
 * (forward_kinematics.h, ad_fk_jacobian).
 */
#include "armdyn/controls.h"

#include "armdyn/ext_load.h"
#include "armdyn/linalg.h"

#include <math.h>
#include <string.h>

#define DEG (AD_PI / 180.0)

AdControlOptions ad_control_default_options(void)
{
  AdControlOptions o;
  memset(&o, 0, sizeof o);
  o.side = AD_SIDE_RIGHT;
  o.shoulder_half_width_m = 0.18;
  static const double comfort[7] = {40, 20, 0, 60, 80, 0, 0};
  static const double sigma[7] = {60, 45, 45, 60, 60, 30, 20};
  static const double lo[7] = {-60, -45, -90, 0, -10, -70, -35};
  static const double hi[7] = {180, 85, 90, 150, 170, 80, 20};
  for (int j = 0; j < 7; j++) {
    o.comfort_rad[j] = comfort[j] * DEG;
    o.sigma_rad[j] = sigma[j] * DEG;
    o.lower_rad[j] = lo[j] * DEG;
    o.upper_rad[j] = hi[j] * DEG;
  }
  o.sigma_pos_m = 1e-3;
  o.min_demand_Nm = 0.05;
  o.arm_reach_tol_m = 0.01;
  return o;
}

/* Hand end and its 3×7 Jacobian at θ. */
static AdStatus hand_and_jacobian(AdVec3 *p, double jac[3 * 7], const AdModel *m,
                                  const double angle[7])
{
  AdJointState js;
  memset(&js, 0, sizeof js);
  memcpy(js.angle, angle, sizeof js.angle);
  AdFkResult fk;
  AdStatus st = ad_fk_solve(m, &js, &fk, NULL);
  if (st != AD_OK)
    return st;
  *p = fk.point[AD_FK_HAND_END];
  if (!jac)
    return AD_OK;
  double dq[AD_NQ * 7], dw[3][3 * 7];
  st = ad_fk_jacobian(m, angle, dq, dw, NULL);
  if (st != AD_OK)
    return st;
  AdVec3 s = ad_v3(-m->body[AD_BODY_HAND].b, 0, 0);
  for (int j = 0; j < 7; j++) {
    AdVec3 w = ad_v3(dw[2][j], dw[2][7 + j], dw[2][14 + j]);
    AdVec3 d = ad_m3_mul_v(fk.R[2], ad_v3_cross(w, s));
    int r = AD_Q_POS(AD_BODY_HAND);
    jac[j] = dq[r * 7 + j] + d.x;
    jac[7 + j] = dq[(r + 1) * 7 + j] + d.y;
    jac[14 + j] = dq[(r + 2) * 7 + j] + d.z;
  }
  return AD_OK;
}

static double cost(const AdModel *m, const double th[7], AdVec3 target,
                   const AdControlOptions *o, AdVec3 *p_out)
{
  AdVec3 p;
  if (hand_and_jacobian(&p, NULL, m, th) != AD_OK)
    return INFINITY;
  if (p_out)
    *p_out = p;
  AdVec3 e = ad_v3_sub(p, target);
  double c = ad_v3_dot(e, e) / (o->sigma_pos_m * o->sigma_pos_m);
  for (int j = 0; j < 7; j++) {
    double u = (th[j] - o->comfort_rad[j]) / o->sigma_rad[j];
    c += u * u;
  }
  return c;
}

static void clamp(double th[7], const AdControlOptions *o)
{
  for (int j = 0; j < 7; j++)
    th[j] = fmin(fmax(th[j], o->lower_rad[j]), o->upper_rad[j]);
}

AdStatus ad_control_posture(double angle[AD_N_JOINT_ANGLES], double *error_m, const AdModel *m,
                            AdVec3 target, const AdControlOptions *o)
{
  double th[7];
  memcpy(th, angle, sizeof th);
  clamp(th, o);
  AdVec3 p;
  double c = cost(m, th, target, o, &p);
  double mu = 1e-3;
  int converged = 0;
  double isp2 = 1.0 / (o->sigma_pos_m * o->sigma_pos_m);
  /* Out of reach, the arm stretched at a joint limit leaves a valley the
   * prior alone shapes (e.g. the humerus's rotation with the elbow
   * straight) where Gauss–Newton crawls: every 50 iterations, a cost
   * lowered by less than 1e-6 of it, or an out-of-reach hand that moved
   * less than 1 µm, is convergence. */
  double c_before = c, e_before = ad_v3_norm(ad_v3_sub(p, target));
  for (int it = 0; it < 500 && isfinite(c); it++) {
    if (it > 0 && it % 50 == 0) {
      double e_now = ad_v3_norm(ad_v3_sub(p, target));
      /* Out of reach (10 σ_p away), the hand stays put while the prior's
       * directions drift: its distance is settled. */
      if (c_before - c <= 1e-6 * c_before ||
          (e_now > 10.0 * o->sigma_pos_m && fabs(e_before - e_now) < 1e-6)) {
        converged = 1;
        break;
      }
      c_before = c;
      e_before = e_now;
    }
    double jac[21];
    if (hand_and_jacobian(&p, jac, m, th) != AD_OK)
      break;
    AdVec3 e = ad_v3_sub(p, target);
    double ev[3] = {e.x, e.y, e.z};
    double h[49], g[7];
    for (int a = 0; a < 7; a++) {
      double wa = 1.0 / (o->sigma_rad[a] * o->sigma_rad[a]);
      g[a] = wa * (th[a] - o->comfort_rad[a]);
      for (int k = 0; k < 3; k++)
        g[a] += isp2 * jac[k * 7 + a] * ev[k];
      for (int b = 0; b < 7; b++) {
        double s = 0.0;
        for (int k = 0; k < 3; k++)
          s += jac[k * 7 + a] * jac[k * 7 + b];
        h[a * 7 + b] = isp2 * s + (a == b ? wa : 0.0);
      }
    }
    /* Joints held at a limit by the gradient are fixed for this step
     * (projected Newton): a clamped full step would spoil the others. */
    for (int a = 0; a < 7; a++) {
      int at_lo = th[a] <= o->lower_rad[a] && g[a] > 0, at_hi = th[a] >= o->upper_rad[a] && g[a] < 0;
      if (!at_lo && !at_hi)
        continue;
      for (int b = 0; b < 7; b++)
        h[a * 7 + b] = h[b * 7 + a] = 0.0;
      h[a * 7 + a] = 1.0;
      g[a] = 0.0;
    }
    int accepted = 0;
    for (int tries = 0; tries < 30 && !accepted; tries++) {
      double a2[49], step[7];
      memcpy(a2, h, sizeof a2);
      for (int a = 0; a < 7; a++) {
        a2[a * 7 + a] += mu * h[a * 7 + a];
        step[a] = -g[a];
      }
      if (ad_la_spd_solve(a2, 7, step, 1) != AD_OK) {
        mu *= 10.0;
        continue;
      }
      double tn[7], size = 0.0;
      for (int a = 0; a < 7; a++) {
        tn[a] = th[a] + step[a];
        size = fmax(size, fabs(step[a]));
      }
      clamp(tn, o);
      double cn = cost(m, tn, target, o, NULL);
      if (cn <= c) {
        accepted = 1;
        double drop = c - cn;
        memcpy(th, tn, sizeof th);
        c = cn;
        mu = fmax(mu / 3.0, 1e-9);
        if (size < 1e-9 || drop <= 1e-10 * (1.0 + c))
          converged = 1;
      } else {
        mu *= 4.0;
      }
    }
    if (!accepted || converged) {
      converged = 1;
      break;
    }
  }
  cost(m, th, target, o, &p);
  memcpy(angle, th, sizeof th);
  if (error_m)
    *error_m = ad_v3_norm(ad_v3_sub(p, target));
  return converged && isfinite(c) ? AD_OK : AD_ERR_NO_CONVERGE;
}

AdStatus ad_control_static_demand(double torque[AD_NTORQUE], double moment[AD_N_MOMENTS],
                                  const AdModel *m, const double angle[AD_N_JOINT_ANGLES],
                                  AdVec3 hand_force_N, AdVec3 hand_moment_Nm, AdError *err)
{
  AdJointState js;
  memset(&js, 0, sizeof js);
  memcpy(js.angle, angle, sizeof js.angle);
  AdFkResult fk;
  AdStatus st = ad_fk_solve(m, &js, &fk, err);
  if (st != AD_OK)
    return st;
  AdExtLoad load = ad_ext_load_none();
  load.force_N = hand_force_N;
  load.moment_Nm = hand_moment_Nm;
  double zero[AD_NQ] = {0};
  AdInvdynWork w;
  AdInvdynResult r;
  st = ad_invdyn_load_frame(&r, m, &w, AD_SOLVER_DENSE, fk.q, zero, zero, &load, err);
  if (st != AD_OK)
    return st;
  memcpy(torque, r.torque, sizeof r.torque);
  AdJointMoments jm;
  ad_joint_moments(&jm, m, fk.q, &r);
  const double v[AD_N_MOMENTS] = {jm.shoulder_flexion, jm.shoulder_abduction,
                                  jm.shoulder_int_rotation, jm.elbow_flexion,
                                  jm.elbow_pronation, jm.wrist_flexion, jm.wrist_radial_dev};
  memcpy(moment, v, sizeof v);
  return AD_OK;
}
