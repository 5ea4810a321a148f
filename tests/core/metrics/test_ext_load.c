/* test_ext_load.c — eq. 30 with an external load at the hand:
 *  - hand calculation: arm horizontal forward, elbow and wrist straight
 *    (valgus 90°: one straight line), 20 N down at the hand end — shoulder
 *    flexion moment = g Σ m_i r_i + 20 N × reach, elbow and wrist likewise;
 *    with the paper's 95° valgus the moment vector equals the static
 *    moment of the weights and the force about the shoulder;
 *  - the simulator: a hand carrying a 1 kg point mass at its end is a
 *    heavier hand (mass, CoM and inertia by the parallel-axis theorem);
 *    simulate that arm under known torques, then eq. 30 of the ORIGINAL
 *    arm with the point mass as a load must give back those torques (both
 *    solvers), while without the load it must not;
 *  - virtual power: Qᵀ q̇ = f · v_P + n · ω for random states;
 *  - bad loads are refused.
 */
#include "ad_test.h"

#include "armdyn/ext_load.h"
#include "armdyn/forward_kinematics.h"
#include "armdyn/joint_moments.h"
#include "armdyn/rng.h"
#include "armdyn/simulate.h"

#include <stdlib.h>

#define DEG (AD_PI / 180.0)

static void static_state(const AdModel *m, const double ang[7], AdFkResult *fk)
{
  AdJointState js;
  memset(&js, 0, sizeof js);
  memcpy(js.angle, ang, sizeof js.angle);
  AD_CHECK(ad_fk_solve(m, &js, fk, NULL) == AD_OK);
}

static void test_hand_calculation(void)
{
  AdModel paper, m;
  ad_model_paper(&paper);
  AdBodyParams b[3];
  for (int i = 0; i < 3; i++)
    b[i] = paper.body[i];
  AD_CHECK(ad_model_init(&m, b, 90 * DEG, ad_v3(0, 0, -9.81), ad_v3(0, 0, 0), NULL) == AD_OK);
  double L1 = b[0].a + b[0].b, L2 = b[1].a + b[1].b, L3 = b[2].a + b[2].b, g = 9.81;
  static const double forces[] = {0.0, 20.0, 55.0};
  for (int k = 0; k < 3; k++)
    for (int solver = 0; solver < 2; solver++) {
      double F = forces[k];
      double ang[7] = {90 * DEG, 0, 0, 0, 0, 0, 0};
      AdFkResult fk;
      static_state(&m, ang, &fk);
      AdExtLoad load = ad_ext_load_none();
      load.force_N = ad_v3(0, 0, -F);
      double z[21] = {0};
      AdInvdynWork w;
      AdInvdynResult r;
      AD_CHECK(ad_invdyn_load_frame(&r, &m, &w, (AdInvdynSolver)solver, fk.q, z, z, &load, NULL) ==
               AD_OK);
      AdJointMoments jm;
      ad_joint_moments(&jm, &m, fk.q, &r);
      double shoulder = g * (b[0].mass * b[0].a + b[1].mass * (L1 + b[1].a) +
                             b[2].mass * (L1 + L2 + b[2].a)) +
                        F * (L1 + L2 + L3);
      double elbow = g * (b[1].mass * b[1].a + b[2].mass * (L2 + b[2].a)) + F * (L2 + L3);
      double wrist = g * b[2].mass * b[2].a + F * L3;
      AD_CHECK_REL(jm.shoulder_flexion, shoulder, 1e-9, 1e-9);
      AD_CHECK_ABS(jm.shoulder_abduction, 0.0, 1e-9);
      AD_CHECK_REL(jm.elbow_flexion, elbow, 1e-9, 1e-9);
      AD_CHECK_REL(fabs(jm.wrist_flexion), wrist, 1e-9, 1e-9);
      AD_CHECK_ABS(jm.wrist_radial_dev, 0.0, 1e-9);
      if (k == 1 && solver == 0)
        printf("  20 N at the hand, arm horizontal: shoulder %.4f N·m (hand calc. %.4f)\n",
               jm.shoulder_flexion, shoulder);
    }
  /* Paper model (95° valgus), an oblique posture and an oblique force:
   * the net shoulder moment balances the moments of the weights and of
   * the force about the shoulder. */
  double ang[7] = {35 * DEG, 20 * DEG, -15 * DEG, 70 * DEG, 40 * DEG, 10 * DEG, -8 * DEG};
  AdFkResult fk;
  static_state(&paper, ang, &fk);
  AdExtLoad load = ad_ext_load_none();
  load.force_N = ad_v3(12, -7, -20);
  load.moment_Nm = ad_v3(0.3, 0.5, -0.2);
  double z[21] = {0};
  AdInvdynWork w;
  AdInvdynResult r;
  AD_CHECK(ad_invdyn_load_frame(&r, &paper, &w, AD_SOLVER_DENSE, fk.q, z, z, &load, NULL) == AD_OK);
  AdJointMoments jm;
  ad_joint_moments(&jm, &paper, fk.q, &r);
  AdVec3 s = paper.shoulder_centre, sum = load.moment_Nm;
  for (int i = 0; i < 3; i++)
    sum = ad_v3_add(sum, ad_v3_cross(ad_v3_sub(ad_q_pos(fk.q, i), s),
                                     ad_v3_scale(paper.gravity, paper.body[i].mass)));
  sum = ad_v3_add(sum, ad_v3_cross(ad_v3_sub(fk.point[AD_FK_HAND_END], s), load.force_N));
  AD_CHECK_ABS(jm.net[0].x, -sum.x, 1e-9);
  AD_CHECK_ABS(jm.net[0].y, -sum.y, 1e-9);
  AD_CHECK_ABS(jm.net[0].z, -sum.z, 1e-9);
  /* The shoulder's reaction force carries the weights and the force. */
  AdVec3 fr[3];
  ad_invdyn_reactions(fr, &r);
  double mt = ad_model_total_mass(&paper);
  AD_CHECK_ABS(fr[0].z, mt * 9.81 + 20.0, 1e-9);
  AD_CHECK_ABS(fr[0].x, -12.0, 1e-9);
}

/* The hand of m carrying a point mass ml at its end. */
static void heavier_hand(AdModel *out, const AdModel *m, double ml, double *shift)
{
  AdBodyParams b[3];
  for (int i = 0; i < 3; i++)
    b[i] = m->body[i];
  AdBodyParams *h = &b[2];
  double xc = ml * (-h->b) / (h->mass + ml); /* new CoM, old hand frame */
  double add = h->mass * xc * xc + ml * (h->b + xc) * (h->b + xc);
  h->a -= xc;
  h->b += xc;
  h->Jyy += add;
  h->Jzz += add;
  h->mass += ml;
  *shift = xc;
  AD_CHECK(ad_model_init(out, b, m->alpha, m->gravity, m->shoulder_centre, NULL) == AD_OK);
}

static AdStatus torques(void *user, double t, const double q[21], const double qd[21], double T[7])
{
  (void)user;
  (void)q;
  (void)qd;
  static const double base[7] = {0.0, -9.0, 0.0, 4.0, 0.0, 0.3, 0.0};
  static const double amp[7] = {0.8, 1.5, 0.6, 0.9, 0.1, 0.1, 0.05};
  for (int j = 0; j < 7; j++)
    T[j] = base[j] + amp[j] * sin((1.3 + 0.5 * j) * t + 0.4 * j);
  return AD_OK;
}

static void test_simulator(void)
{
  AdModel m, heavy;
  ad_model_paper(&m);
  double ml = 1.0, xc;
  heavier_hand(&heavy, &m, ml, &xc);
  AdJointState js;
  memset(&js, 0, sizeof js);
  js.angle[AD_JA_SHOULDER_FLEXION] = 60 * DEG;
  js.angle[AD_JA_ELBOW_FLEXION] = 80 * DEG;
  js.angle[AD_JA_PRONATION] = 50 * DEG;
  js.rate[AD_JA_SHOULDER_FLEXION] = 0.8;
  js.rate[AD_JA_WRIST_FLEXION] = -1.0;
  AdFkResult fk;
  AD_CHECK(ad_fk_solve(&heavy, &js, &fk, NULL) == AD_OK);
  enum { N = 41 };
  AdSimSample *out = malloc(N * sizeof *out);
  AdSimOptions o = ad_sim_default_options();
  o.torque = torques;
  AD_CHECK(ad_sim_run(&heavy, &o, 0.0, fk.q, fk.qd, 40.0, N, out, NULL, NULL) == AD_OK);
  AdExtLoad load = ad_ext_load_none();
  load.mass_kg = ml;
  double worst[2] = {0, 0}, unloaded = 0.0;
  AdInvdynWork w;
  AdVec3 d = ad_v3(-xc, 0, 0); /* the original CoM from the new one, hand frame */
  for (int s = 0; s < N; s++) {
    double q[21], qd[21], qdd[21];
    memcpy(q, out[s].q, sizeof q);
    memcpy(qd, out[s].qd, sizeof qd);
    memcpy(qdd, out[s].qdd, sizeof qdd);
    AdQuat e = ad_q_eul(q, 2);
    AdMat3 A = ad_quat_to_rot(e);
    AdVec3 om = ad_quat_omega_body(e, ad_q_eul(qd, 2));
    AdVec3 omd = ad_quat_omegadot_body(e, ad_q_eul(qdd, 2));
    ad_q_set_pos(q, 2, ad_v3_add(ad_q_pos(q, 2), ad_m3_mul_v(A, d)));
    ad_q_set_pos(qd, 2, ad_v3_add(ad_q_pos(qd, 2), ad_m3_mul_v(A, ad_v3_cross(om, d))));
    AdVec3 acc = ad_v3_add(ad_v3_cross(omd, d), ad_v3_cross(om, ad_v3_cross(om, d)));
    ad_q_set_pos(qdd, 2, ad_v3_add(ad_q_pos(qdd, 2), ad_m3_mul_v(A, acc)));
    for (int solver = 0; solver < 2; solver++) {
      AdInvdynResult r;
      AD_CHECK(ad_invdyn_load_frame(&r, &m, &w, (AdInvdynSolver)solver, q, qd, qdd, &load, NULL) ==
               AD_OK);
      for (int j = 0; j < 7; j++)
        worst[solver] = fmax(worst[solver], fabs(r.torque[j] - out[s].torque[j]));
    }
    AdInvdynResult r0;
    AD_CHECK(ad_invdyn_frame(&r0, &m, &w, AD_SOLVER_DENSE, q, qd, qdd, NULL) == AD_OK);
    for (int j = 0; j < 7; j++)
      unloaded = fmax(unloaded, fabs(r0.torque[j] - out[s].torque[j]));
  }
  printf("  1 kg at the hand, simulated vs eq. 30 with the load: max |ΔT| %.2e (fast) %.2e "
         "(dense) N·m; without the load %.2f N·m\n",
         worst[0], worst[1], unloaded);
  AD_CHECK(worst[0] < 1e-8);
  AD_CHECK(worst[1] < 1e-8);
  AD_CHECK(unloaded > 1.0);
  free(out);
}

static void test_virtual_power(void)
{
  AdModel m;
  ad_model_paper(&m);
  AdRng rng;
  ad_rng_seed(&rng, 13);
  for (int trial = 0; trial < 20; trial++) {
    double q[21], qd[21];
    for (int i = 0; i < 21; i++) {
      q[i] = ad_rng_gauss(&rng);
      qd[i] = ad_rng_gauss(&rng);
    }
    AdExtLoad load = ad_ext_load_none();
    load.body = trial % 3;
    load.offset_m = ad_v3(0.1 * ad_rng_gauss(&rng), 0.05, -0.02);
    load.force_N = ad_v3(ad_rng_gauss(&rng), ad_rng_gauss(&rng), 10 * ad_rng_gauss(&rng));
    load.moment_Nm = ad_v3(ad_rng_gauss(&rng), ad_rng_gauss(&rng), ad_rng_gauss(&rng));
    int b = load.body;
    AdQuat e = ad_q_eul(q, b), ed = ad_q_eul(qd, b);
    ad_quat_normalize(&e);
    ed = ad_quat_add(ed, ad_quat_scale(e, -ad_quat_dot(e, ed))); /* eᵀė = 0 */
    ad_q_set_eul(q, b, e);
    ad_q_set_eul(qd, b, ed);
    double Q[21];
    ad_ext_load_generalised(Q, &m, q, qd, NULL, &load);
    double power = 0;
    for (int i = 0; i < 21; i++)
      power += Q[i] * qd[i];
    AdVec3 s = ad_ext_load_point(&m, &load);
    AdMat34 B = ad_quat_B(e, s);
    AdVec3 vp = ad_v3_add(ad_q_pos(qd, b), ad_mat34_mul(&B, ed));
    AdVec3 om = ad_quat_omega_ground(e, ed);
    double want = ad_v3_dot(load.force_N, vp) + ad_v3_dot(load.moment_Nm, om);
    AD_CHECK_REL(power, want, 1e-12, 1e-9);
  }
}

static void test_bad_load(void)
{
  AdModel m;
  ad_model_paper(&m);
  double ang[7] = {0};
  AdFkResult fk;
  static_state(&m, ang, &fk);
  double z[21] = {0};
  AdInvdynWork w;
  AdInvdynResult r;
  AdError err;
  AdExtLoad load = ad_ext_load_none();
  AD_CHECK(!ad_ext_load_active(&load));
  load.mass_kg = -1;
  AD_CHECK(ad_invdyn_load_frame(&r, &m, &w, AD_SOLVER_FAST, fk.q, z, z, &load, &err) ==
           AD_ERR_BAD_INPUT);
  load.mass_kg = 0;
  load.force_N.x = NAN;
  AD_CHECK(ad_invdyn_load_frame(&r, &m, &w, AD_SOLVER_FAST, fk.q, z, z, &load, &err) ==
           AD_ERR_BAD_INPUT);
  load.force_N.x = 1;
  load.body = 3;
  AD_CHECK(ad_invdyn_load_frame(&r, &m, &w, AD_SOLVER_FAST, fk.q, z, z, &load, &err) ==
           AD_ERR_BAD_INPUT);
  AD_CHECK(strstr(err.message, "body") != NULL);
  /* Mirroring twice is the identity; the moment is an axial vector. */
  load.body = 2;
  load.moment_Nm = ad_v3(1, 2, 3);
  AdExtLoad mm = ad_ext_load_mirrored(&load), back = ad_ext_load_mirrored(&mm);
  AD_CHECK(mm.moment_Nm.x == -1 && mm.moment_Nm.y == 2 && mm.moment_Nm.z == -3);
  AD_CHECK(back.moment_Nm.x == 1 && back.force_N.y == load.force_N.y);
}

int main(void)
{
  AD_TEST_RUN(test_hand_calculation);
  AD_TEST_RUN(test_simulator);
  AD_TEST_RUN(test_virtual_power);
  AD_TEST_RUN(test_bad_load);
  return ad_test_finish();
}
