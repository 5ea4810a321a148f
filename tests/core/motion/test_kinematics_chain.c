/* The chain of the consistent kinematics (core/src/kinematics/chain.c:
 * the arm with a free shoulder orientation) against independent truths:
 *  - forward_kinematics.h (ad_fk_solve, its own code along the Cardan
 *    chain): the same pose, velocity and acceleration give the same q, q̇,
 *    q̈ to rounding, at random states;
 *  - finite differences: the marker Jacobian columns, and the markers'
 *    velocities and accelerations along a trajectory of the chain;
 *  - the virtual lab: a sideways reach to 90° of abduction (the Cardan
 *    shoulder's gimbal lock), noise-free, analysed by the default: every
 *    frame valid, torques within 0.2 % of their range of the truth;
 *  - recomputing: the shortcuts that reuse a pose's turns or the markers'
 *    positions give the same bits. */
#include "ad_test.h"
#include "kin_internal.h"
#include "motion_lab.h"

#include <string.h>

static double urand(uint64_t *s)
{
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(*s >> 11) * 0x1.0p-53;
}

static AdQuat qexp(AdVec3 d)
{
  double th = ad_v3_norm(d);
  if (th == 0.0)
    return ad_quat_identity();
  AdVec3 u = ad_v3_scale(d, sin(0.5 * th) / th);
  return ad_quat(cos(0.5 * th), u.x, u.y, u.z);
}

/* A static trial whose anatomical frames are the body frames of the
 * virtual subject (what ad_vlab_subject_default arranges). */
static void subject_static(AdVlabSubject *s, AdStaticTrial *st)
{
  ad_vlab_subject_default(s, ad_v3(0, 0, 0));
  AdVec3 m16[AD_MK_N_ROLES];
  AD_CHECK(ad_vlab_markers(m16, s, s->static_angle, NULL) == AD_OK);
  AdTrc *t = ad_trc_new(1, AD_MK_N_ROLES, 60.0);
  AdProtocol p = ad_protocol_default();
  for (int r = 0; r < AD_MK_N_ROLES; r++) {
    ad_trc_set_name(t, (size_t)r, p.name[r]);
    ad_trc_set_point(t, 0, (size_t)r, m16[r]);
  }
  AD_CHECK(ad_static_trial_build(st, t, &p, AD_SIDE_RIGHT, NULL) == AD_OK);
  ad_trc_free(t);
}

static void test_against_forward_kinematics(void)
{
  AdVlabSubject s;
  AdStaticTrial st;
  subject_static(&s, &st);
  uint64_t seed = 11;
  double worst = 0.0;
  for (int trial = 0; trial < 200; trial++) {
    AdJointState js;
    for (int j = 0; j < 7; j++) {
      js.angle[j] = -1.2 + 2.4 * urand(&seed);
      js.rate[j] = -3.0 + 6.0 * urand(&seed);
      js.accel[j] = -20.0 + 40.0 * urand(&seed);
    }
    AdFkResult fk;
    AD_CHECK(ad_fk_solve(&s.model, &js, &fk, NULL) == AD_OK);
    double v[KIN_NV], vd[KIN_NV], th[4];
    AdVec3 w = ad_m3_mul_v(fk.R[0], fk.omega[0]), wd = ad_m3_mul_v(fk.R[0], fk.omega_dot[0]);
    v[0] = w.x, v[1] = w.y, v[2] = w.z;
    vd[0] = wd.x, vd[1] = wd.y, vd[2] = wd.z;
    for (int j = 0; j < 4; j++) {
      th[j] = js.angle[3 + j];
      v[3 + j] = js.rate[3 + j];
      vd[3 + j] = js.accel[3 + j];
    }
    KinPose pose;
    KinMotion mo;
    double q[AD_NQ], qd[AD_NQ], qdd[AD_NQ];
    kin_pose(&pose, &s.model, ad_q_eul(fk.q, 0), th);
    kin_motion(&mo, NULL, NULL, NULL, q, qd, qdd, &pose, &s.model, &st, v, vd);
    for (int i = 0; i < AD_NQ; i++) {
      worst = fmax(worst, fabs(q[i] - fk.q[i]));
      worst = fmax(worst, fabs(qd[i] - fk.qd[i]) / 10.0);
      worst = fmax(worst, fabs(qdd[i] - fk.qdd[i]) / 100.0);
    }
  }
  AD_CHECK_MSG(worst < 1e-12, "chain vs forward kinematics: %g", worst);
}

static void test_finite_differences(void)
{
  AdVlabSubject s;
  AdStaticTrial st;
  subject_static(&s, &st);
  uint64_t seed = 5;
  double e_jac = 0.0, e_vel = 0.0, e_acc = 0.0;
  for (int trial = 0; trial < 50; trial++) {
    AdQuat e1 = qexp(ad_v3(2 * urand(&seed) - 1, 2 * urand(&seed) - 1, 2 * urand(&seed) - 1));
    double th[4], v[KIN_NV], vd[KIN_NV];
    for (int j = 0; j < 4; j++)
      th[j] = -1.0 + 2.0 * urand(&seed);
    for (int j = 0; j < KIN_NV; j++) {
      v[j] = -2.0 + 4.0 * urand(&seed);
      vd[j] = -10.0 + 20.0 * urand(&seed);
    }
    KinPose pose;
    AdVec3 pred[9], pp[9], pm[9];
    double jac[27 * KIN_NV];
    kin_pose(&pose, &s.model, e1, th);
    kin_markers(pred, jac, &pose, &s.model, &st);
    /* Jacobian column j: the markers' rate for a unit v_j. */
    double h = 1e-6;
    for (int j = 0; j < KIN_NV; j++) {
      AdQuat ep = e1, em = e1;
      double tp[4], tm[4];
      memcpy(tp, th, sizeof tp);
      memcpy(tm, th, sizeof tm);
      if (j < 3) {
        AdVec3 d = ad_v3(j == 0, j == 1, j == 2);
        ep = ad_quat_mul(qexp(ad_v3_scale(d, h)), e1);
        em = ad_quat_mul(qexp(ad_v3_scale(d, -h)), e1);
      } else {
        tp[j - 3] += h;
        tm[j - 3] -= h;
      }
      KinPose a, b;
      kin_pose(&a, &s.model, ep, tp);
      kin_pose(&b, &s.model, em, tm);
      kin_markers(pp, NULL, &a, &s.model, &st);
      kin_markers(pm, NULL, &b, &s.model, &st);
      for (int i = 0; i < 9; i++) {
        AdVec3 fd = ad_v3_scale(ad_v3_sub(pp[i], pm[i]), 0.5 / h);
        e_jac = fmax(e_jac, fabs(fd.x - jac[(3 * i) * KIN_NV + j]));
        e_jac = fmax(e_jac, fabs(fd.y - jac[(3 * i + 1) * KIN_NV + j]));
        e_jac = fmax(e_jac, fabs(fd.z - jac[(3 * i + 2) * KIN_NV + j]));
      }
    }
    /* Markers along the trajectory e1(t) = exp(ω t + ½ ω̇ t²) e1,
     * θ(t) = θ + θ̇ t + ½ θ̈ t²: 5-point differences at t = 0. */
    double dt = 1e-3;
    AdVec3 traj[5][9];
    for (int k = 0; k < 5; k++) {
      double t = (k - 2) * dt, tt[4];
      AdVec3 phi = ad_v3(v[0] * t + 0.5 * vd[0] * t * t, v[1] * t + 0.5 * vd[1] * t * t,
                         v[2] * t + 0.5 * vd[2] * t * t);
      for (int j = 0; j < 4; j++)
        tt[j] = th[j] + v[3 + j] * t + 0.5 * vd[3 + j] * t * t;
      KinPose a;
      kin_pose(&a, &s.model, ad_quat_mul(qexp(phi), e1), tt);
      kin_markers(traj[k], NULL, &a, &s.model, &st);
    }
    KinMotion mo;
    AdVec3 mv[9], ma[9];
    kin_motion(&mo, mv, ma, NULL, NULL, NULL, NULL, &pose, &s.model, &st, v, vd);
    for (int i = 0; i < 9; i++) {
      AdVec3 fv = ad_v3_scale(ad_v3_add(ad_v3_sub(traj[0][i], ad_v3_scale(traj[1][i], 8.0)),
                                        ad_v3_sub(ad_v3_scale(traj[3][i], 8.0), traj[4][i])),
                              1.0 / (12.0 * dt));
      AdVec3 fa = ad_v3_scale(
          ad_v3_add(ad_v3_add(ad_v3_scale(traj[0][i], -1.0), ad_v3_scale(traj[1][i], 16.0)),
                    ad_v3_add(ad_v3_scale(traj[2][i], -30.0),
                              ad_v3_add(ad_v3_scale(traj[3][i], 16.0), ad_v3_scale(traj[4][i], -1.0)))),
          1.0 / (12.0 * dt * dt));
      e_vel = fmax(e_vel, ad_v3_norm(ad_v3_sub(fv, mv[i])));
      e_acc = fmax(e_acc, ad_v3_norm(ad_v3_sub(fa, ma[i])));
    }
  }
  printf("chain: Jacobian vs differences %.2g m/rad, marker velocity %.2g m/s, acceleration "
         "%.2g m/s^2\n", e_jac, e_vel, e_acc);
  AD_CHECK_MSG(e_jac < 1e-8, "Jacobian off by %g", e_jac);
  AD_CHECK_MSG(e_vel < 1e-8, "marker velocity off by %g", e_vel);
  AD_CHECK_MSG(e_acc < 1e-7, "marker acceleration off by %g", e_acc);
}

/* The Cardan shoulder's gimbal lock is no singularity of the default. */
static void test_sideways_reach_to_90(void)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdMotion mo;
  ml_motion_sideways(&mo, 6.0, 0.6, 2.1, 0.6);
  AdVlabTrial *t = NULL;
  AD_CHECK(ad_vlab_trial_new(&t, &s, &mo, 60.0, 360, 30, NULL) == AD_OK);
  if (!t)
    return;
  AdTrc *st = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, 0.0, NULL, 60.0);
  AdTrc *dy = ml_trc_3d(t->markers, 360, 9, AD_MK_DYNAMIC, 0.0, NULL, 60.0);
  double pct[7];
  AD_CHECK(ml_analyse(pct, t, st, dy, AD_KIN_CONSISTENT));
  double worst = 0.0;
  for (int j = 0; j < 7; j++)
    worst = fmax(worst, pct[j]);
  printf("sideways reach to 90 deg, noise-free, default: worst torque error %.3f %% of range\n",
         worst);
  AD_CHECK_MSG(worst < 0.2, "worst component %.3f %%", worst);
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_vlab_trial_free(t);
}

/* The speed-ups of issue 9 that reuse work must give the same bits as
 * computing it again: a pose with another pronation from the first pose's
 * KinTurns (the pronation step, then the output), and the markers'
 * motion from the positions kin_markers gave (the projections). */
static void test_reuse_same_bits(void)
{
  AdVlabSubject s;
  AdStaticTrial st;
  subject_static(&s, &st);
  uint64_t seed = 5;
  int differ = 0;
  for (int trial = 0; trial < 200; trial++) {
    AdVec3 phi = ad_v3(-2.0 + 4.0 * urand(&seed), -2.0 + 4.0 * urand(&seed),
                       -2.0 + 4.0 * urand(&seed));
    AdQuat e1 = qexp(phi);
    double th[4], th2[4], v[KIN_NV], vd[KIN_NV];
    for (int j = 0; j < 4; j++)
      th[j] = -1.5 + 3.0 * urand(&seed);
    memcpy(th2, th, sizeof th);
    th2[1] += -0.3 + 0.6 * urand(&seed);
    for (int j = 0; j < KIN_NV; j++) {
      v[j] = -3.0 + 6.0 * urand(&seed);
      vd[j] = -20.0 + 40.0 * urand(&seed);
    }
    KinPose a, b, c, d;
    KinTurns t;
    kin_pose(&a, &s.model, e1, th);
    kin_pose_turns(&b, &s.model, e1, th, NULL, &t);
    kin_pose(&c, &s.model, e1, th2);
    kin_pose_turns(&d, &s.model, e1, th2, &t, NULL);
    differ += memcmp(&a, &b, sizeof a) != 0;
    differ += memcmp(&c, &d, sizeof c) != 0;
    AdVec3 pred[AD_N_DYN_MARKERS], v1[AD_N_DYN_MARKERS], a1[AD_N_DYN_MARKERS],
        v2[AD_N_DYN_MARKERS], a2[AD_N_DYN_MARKERS];
    kin_markers(pred, NULL, &c, &s.model, &st);
    KinMotion m1, m2;
    kin_motion(&m1, v1, a1, NULL, NULL, NULL, NULL, &c, &s.model, &st, v, vd);
    kin_motion(&m2, v2, a2, pred, NULL, NULL, NULL, &c, &s.model, &st, v, vd);
    differ += memcmp(&m1, &m2, sizeof m1) != 0;
    differ += memcmp(v1, v2, sizeof v1) != 0 || memcmp(a1, a2, sizeof a1) != 0;
  }
  AD_CHECK_MSG(differ == 0, "%d of 800 reused results differ from the recomputed ones", differ);
}

int main(void)
{
  AD_TEST_RUN(test_reuse_same_bits);
  AD_TEST_RUN(test_against_forward_kinematics);
  AD_TEST_RUN(test_finite_differences);
  AD_TEST_RUN(test_sideways_reach_to_90);
  return ad_test_finish();
}
