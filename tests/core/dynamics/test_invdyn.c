/* Inverse dynamics (eq. 30): dense and fast solvers against an independent
 * per-body Newton–Euler (newton_euler.h) on consistent kinematics built
 * from joint angles (arm_truth.h), fast against dense on inconsistent
 * frames, static poses against hand calculations, the normalisation
 * multiplier identity of REFERENCE §0.2, near-singular flagging, bad input. */
#include "ad_test.h"
#include "arm_truth.h"
#include "newton_euler.h"
#include "armdyn/constraints.h"
#include "armdyn/eom.h"
#include "armdyn/forward_kinematics.h"
#include "armdyn/invdyn.h"
#include "armdyn/joint_moments.h"
#include "armdyn/linalg.h"

static double vmax(const double *v, int n)
{
  double s = 0;
  for (int i = 0; i < n; i++)
    s = fmax(s, fabs(v[i]));
  return s;
}

/* |a − b| ≤ rel · max(|b_i|, ‖b‖∞) per component (relative to the vector scale) */
static int close_vec(const double *a, const double *b, int n, double rel)
{
  double s = vmax(b, n);
  for (int i = 0; i < n; i++)
    if (!(fabs(a[i] - b[i]) <= rel * fmax(fabs(b[i]), s)))
      return 0;
  return 1;
}

static void test_newton_euler_oracle(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 31;
  AdInvdynWork w;
  double worst = 0;
  for (int n = 0; n < 200; n++) {
    double th[7], thd[7], thdd[7], q[21], qd[21], qdd[21];
    truth_random_joints(&st, th, thd, thdd);
    arm_truth(q, qd, qdd, &m, th, thd, thdd);
    double T[7], mu[2];
    AdVec3 F[3], M[3];
    ne_inverse_dynamics_m(T, F, mu, M, &m, q, qd, qdd);
    for (int s = 0; s < 2; s++) {
      AdInvdynResult r;
      AD_CHECK(ad_invdyn_frame(&r, &m, &w, (AdInvdynSolver)s, q, qd, qdd, NULL) == AD_OK);
      for (int k = 0; k < 7; k++)
        worst = fmax(worst, fabs(r.torque[k] - T[k]) / fmax(fabs(T[k]), vmax(T, 7)));
      AD_CHECK_MSG(close_vec(r.torque, T, 7, 1e-9), "solver %d frame %d", s, n);
      /* and each component against its own size (1e-12 N·m floor) */
      for (int k = 0; k < 7; k++)
        AD_CHECK_REL(r.torque[k], T[k], 1e-9, 1e-12);
      AdVec3 Fr[3];
      ad_invdyn_reactions(Fr, &r);
      for (int j = 0; j < 3; j++)
        AD_CHECK(ad_v3_norm(ad_v3_sub(Fr[j], F[j])) <= 1e-9 * ad_v3_norm(F[j]));
      AD_CHECK_REL(r.lambda[AD_CONS_ELBOW_ANGLE], mu[0], 1e-9, vmax(T, 7));
      AD_CHECK_REL(r.lambda[AD_CONS_WRIST_ANGLE], mu[1], 1e-9, vmax(T, 7));
      /* clinical moments: the net moment vectors are the Newton–Euler ones */
      AdJointMoments jm;
      ad_joint_moments(&jm, &m, q, &r);
      for (int j = 0; j < 3; j++)
        AD_CHECK(ad_v3_norm(ad_v3_sub(jm.net[j], M[j])) <= 1e-9 * vmax(T, 7));
      AdVec3 x1 = ne_rot(ne_at(q, 0), ad_v3(1, 0, 0)), y1 = ne_rot(ne_at(q, 0), ad_v3(0, 1, 0));
      AdVec3 g12 = y1, f22 = ne_rot(ne_at(q, 1), ad_v3(1, 0, 0));
      AdVec3 g23 = ne_rot(ne_at(q, 1), ad_v3(0, 1, 0)), h33 = ne_rot(ne_at(q, 2), ad_v3(0, 0, 1));
      AD_CHECK_REL(jm.shoulder_flexion, -ad_v3_dot(M[0], y1), 1e-9, vmax(T, 7));
      AD_CHECK_REL(jm.shoulder_int_rotation, ad_v3_dot(M[0], x1), 1e-9, vmax(T, 7));
      AD_CHECK_REL(jm.elbow_flexion, -ad_v3_dot(M[1], g12), 1e-9, vmax(T, 7));
      AD_CHECK_REL(jm.elbow_pronation, ad_v3_dot(M[1], f22), 1e-9, vmax(T, 7));
      AD_CHECK_REL(jm.wrist_flexion, -ad_v3_dot(M[2], g23), 1e-9, vmax(T, 7));
      AD_CHECK_REL(jm.wrist_radial_dev, ad_v3_dot(M[2], h33), 1e-9, vmax(T, 7));
      /* REFERENCE §0.4: on consistent data the elbow projections follow from
       * the oblique components */
      double c = m.cos_alpha;
      AD_CHECK_REL(jm.elbow_flexion, r.torque[3] - c * r.torque[4], 1e-9, vmax(T, 7));
      AD_CHECK_REL(jm.elbow_pronation, r.torque[4] - c * r.torque[3], 1e-9, vmax(T, 7));
    }
  }
  printf("  worst torque difference to Newton-Euler: %.3g relative\n", worst);
}

/* A model away from the paper's defaults: shoulder centre off the origin,
 * gravity not along −Z, another valgus angle; both solvers against the
 * Newton–Euler oracle. */
static void test_other_model(void)
{
  AdBodyParams b[3];
  for (int i = 0; i < 3; i++)
    b[i] = ad_model_paper_body(i);
  AdModel m;
  AD_CHECK(ad_model_init(&m, b, 82.0 * AD_PI / 180.0, ad_v3(0.5, -1.0, -9.7),
                         ad_v3(0.3, -0.2, 1.4), NULL) == AD_OK);
  unsigned long st = 37;
  AdInvdynWork w;
  for (int n = 0; n < 40; n++) {
    double th[7], thd[7], thdd[7], q[21], qd[21], qdd[21], T[7], mu[2];
    AdVec3 F[3];
    truth_random_joints(&st, th, thd, thdd);
    arm_truth(q, qd, qdd, &m, th, thd, thdd);
    ne_inverse_dynamics(T, F, mu, &m, q, qd, qdd);
    for (int s = 0; s < 2; s++) {
      AdInvdynResult r;
      AD_CHECK(ad_invdyn_frame(&r, &m, &w, (AdInvdynSolver)s, q, qd, qdd, NULL) == AD_OK);
      for (int k = 0; k < 7; k++)
        AD_CHECK_REL(r.torque[k], T[k], 1e-9, 1e-12);
      AdVec3 Fr[3];
      ad_invdyn_reactions(Fr, &r);
      for (int j = 0; j < 3; j++)
        AD_CHECK(ad_v3_norm(ad_v3_sub(Fr[j], F[j])) <= 1e-9 * ad_v3_norm(F[j]));
    }
  }
}

/* Random frames: consistent ones, and inconsistent ones (random q, q̇, q̈,
 * Euler parameters off unit length by up to 1e-3). */
static void test_fast_matches_dense(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 32;
  AdInvdynWork w;
  double worst_t = 0, worst_l = 0, min_rd = 1, min_rf = 1;
  for (int n = 0; n < 400; n++) {
    double th[7], thd[7], thdd[7], q[21], qd[21], qdd[21];
    truth_random_joints(&st, th, thd, thdd);
    arm_truth(q, qd, qdd, &m, th, thd, thdd);
    if (n % 2) {
      for (int i = 0; i < 21; i++) {
        q[i] += truth_rand(&st, -0.02, 0.02);
        qd[i] += truth_rand(&st, -0.5, 0.5);
        qdd[i] += truth_rand(&st, -5, 5);
      }
      for (int b = 0; b < 3; b++) {
        AdQuat e = ad_q_eul(q, b);
        (void)ad_quat_normalize(&e);
        ad_q_set_eul(q, b, ad_quat_scale(e, 1.0 + truth_rand(&st, -9e-4, 9e-4)));
      }
    }
    AdInvdynResult rf, rd;
    AD_CHECK(ad_invdyn_frame(&rd, &m, &w, AD_SOLVER_DENSE, q, qd, qdd, NULL) == AD_OK);
    AD_CHECK(ad_invdyn_frame(&rf, &m, &w, AD_SOLVER_FAST, q, qd, qdd, NULL) == AD_OK);
    AD_CHECK_MSG(close_vec(rf.torque, rd.torque, 7, 1e-10), "frame %d torques", n);
    /* λ blocks have different units: compare each block to its own scale */
    const int blocks[6][2] = {{0, 3}, {3, 3}, {6, 1}, {7, 3}, {10, 1}, {11, 3}};
    for (int b = 0; b < 6; b++) {
      const double *lf = rf.lambda + blocks[b][0], *ld = rd.lambda + blocks[b][0];
      double scale = fmax(vmax(ld, blocks[b][1]), b == 2 || b == 4 ? vmax(rd.torque, 7) : 0);
      for (int k = 0; k < blocks[b][1]; k++) {
        double d = fabs(lf[k] - ld[k]) / fmax(fabs(ld[k]), scale);
        worst_l = fmax(worst_l, d);
        AD_CHECK_MSG(d <= 1e-10, "frame %d lambda %d: %.17g vs %.17g", n, blocks[b][0] + k, lf[k], ld[k]);
      }
    }
    for (int k = 0; k < 7; k++)
      worst_t = fmax(worst_t, fabs(rf.torque[k] - rd.torque[k]) / fmax(fabs(rd.torque[k]), vmax(rd.torque, 7)));
    /* random wrist flexion stays within ±80°: no frame is near-singular */
    AD_CHECK_MSG(!rf.near_singular && !rd.near_singular, "frame %d: rcond %g %g", n, rd.rcond, rf.rcond);
    min_rd = fmin(min_rd, rd.rcond);
    min_rf = fmin(min_rf, rf.rcond);
  }
  printf("  smallest rcond: dense %.3g, fast %.3g\n", min_rd, min_rf);
  printf("  worst fast/dense difference: torques %.3g, multipliers %.3g relative\n", worst_t, worst_l);
}

/* Static poses (q̇ = q̈ = 0), hand calculations of Σ m_i g × lever arm. */
static void static_result(const AdModel *m, AdMat3 R[3], AdInvdynResult *r, double q[21])
{
  double qd[21] = {0}, qdd[21] = {0};
  AdVec3 c = m->shoulder_centre;
  AdVec3 r1 = ad_v3_sub(c, ad_m3_mul_v(R[0], m->shoulder_arm));
  AdVec3 pe = ad_v3_add(r1, ad_m3_mul_v(R[0], m->elbow_arm));
  AdVec3 r2 = ad_v3_sub(pe, ad_m3_mul_v(R[1], m->elbow_forearm));
  AdVec3 pw = ad_v3_add(r2, ad_m3_mul_v(R[1], m->wrist_forearm));
  AdVec3 r3 = ad_v3_sub(pw, ad_m3_mul_v(R[2], m->wrist_hand));
  AdVec3 rr[3] = {r1, r2, r3};
  for (int i = 0; i < 3; i++) {
    ad_q_set_pos(q, i, rr[i]);
    ad_q_set_eul(q, i, ad_quat_from_rot(R[i]));
  }
  double psi[14];
  ad_constraints_eval(psi, m, q, AD_ELBOW_DOT);
  AD_CHECK(vmax(psi, 14) < 1e-14);
  AdInvdynWork w;
  AD_CHECK(ad_invdyn_frame(r, m, &w, AD_SOLVER_DENSE, q, qd, qdd, NULL) == AD_OK);
  AdInvdynResult rf;
  AD_CHECK(ad_invdyn_frame(&rf, m, &w, AD_SOLVER_FAST, q, qd, qdd, NULL) == AD_OK);
  AD_CHECK(close_vec(rf.torque, r->torque, 7, 1e-10));
}

static void test_static_poses(void)
{
  AdModel m;
  ad_model_paper(&m);
  const double G = 9.81, ca = cos(m.alpha), sa = sin(m.alpha);
  const AdBodyParams *b = m.body;
  double L1 = b[0].a + b[0].b, L2 = b[1].a + b[1].b;
  double q[21];
  AdInvdynResult r;
  AdJointMoments jm;

  /* Paper's middle configuration: arm horizontal forward (x1 = −X,
   * y1 = +Y medial, z1 = −Z), forearm and hand vertical up, leaning
   * medially by the valgus (x2 = (0, cos α, −sin α)). */
  AdMat3 Ra[3];
  Ra[0] = ad_m3_from_cols(ad_v3(-1, 0, 0), ad_v3(0, 1, 0), ad_v3(0, 0, -1));
  Ra[1] = ad_m3_from_cols(ad_v3(0, ca, -sa), ad_v3(0, sa, ca), ad_v3(1, 0, 0));
  Ra[2] = Ra[1];
  static_result(&m, Ra, &r, q);
  /* shoulder: the trunk holds Σ m_i g x_i about Y (x_i forward levers) */
  double lever = b[0].mass * b[0].a + (b[1].mass + b[2].mass) * L1;
  AD_CHECK_REL(r.torque[1], -G * lever, 1e-12, 1e-12);
  AD_CHECK_ABS(r.torque[2], 0.0, 1e-12);
  /* medial levers of forearm and hand from the valgus tilt: y_i */
  double ylev = b[1].mass * (-b[1].a * ca) + b[2].mass * (-(L2 + b[2].a) * ca);
  AD_CHECK_REL(r.torque[0], -G * ylev, 1e-12, 1e-12);
  ad_joint_moments(&jm, &m, q, &r);
  AD_CHECK_REL(jm.shoulder_flexion, G * lever, 1e-12, 1e-12);
  printf("  middle configuration: shoulder flexion moment %.6f N·m (hand calc %.6f)\n",
         jm.shoulder_flexion, G * lever);
  /* forearm vertical: no flexion moment at the elbow or the wrist */
  AD_CHECK_ABS(jm.elbow_flexion, 0.0, 1e-12);
  AD_CHECK_ABS(jm.wrist_flexion, 0.0, 1e-12);

  /* Arm hanging (x1 = +Z, y1 = +Y, z1 = −X), elbow flexed 90°: forearm and
   * hand horizontal forward, x2 = (−sin α, cos α, 0). */
  AdMat3 Rb[3];
  Rb[0] = ad_m3_from_cols(ad_v3(0, 0, 1), ad_v3(0, 1, 0), ad_v3(-1, 0, 0));
  AdVec3 x2 = ad_v3(-sa, ca, 0), z2 = ad_v3(0, 0, -1); /* y2 = z2 × x2 medial */
  Rb[1] = ad_m3_from_cols(x2, ad_v3_cross(z2, x2), z2);
  Rb[2] = Rb[1];
  static_result(&m, Rb, &r, q);
  ad_joint_moments(&jm, &m, q, &r);
  /* elbow: forearm CoM a2 sin α and hand CoM (L2 + a3) sin α in front of it */
  double flex = G * sa * (b[1].mass * b[1].a + b[2].mass * (L2 + b[2].a));
  AD_CHECK_REL(jm.elbow_flexion, flex, 1e-12, 1e-12);
  AD_CHECK_ABS(jm.elbow_pronation, 0.0, 1e-12);
  /* oblique components (REFERENCE §0.4): flex = T12 − c T21, 0 = T21 − c T12 */
  AD_CHECK_REL(r.torque[3], flex / (1 - ca * ca), 1e-12, 1e-12);
  AD_CHECK_REL(r.torque[4], ca * flex / (1 - ca * ca), 1e-12, 1e-12);
  /* wrist: the hand (palm up, z2 = −Z dorsal) held horizontal by the
   * flexors, its CoM a3 from the wrist */
  double wflex = G * b[2].mass * b[2].a;
  AD_CHECK_REL(jm.wrist_flexion, wflex, 1e-12, 1e-12);
  AD_CHECK_REL(r.torque[5], wflex, 1e-12, 1e-12);
  AD_CHECK_ABS(jm.wrist_radial_dev, 0.0, 1e-12);
  /* shoulder: the whole arm's weight in front of the shoulder */
  double slever = sa * (b[1].mass * b[1].a + b[2].mass * (L2 + b[2].a));
  AD_CHECK_REL(jm.shoulder_flexion, G * slever, 1e-12, 1e-12);
  printf("  elbow at 90 deg: elbow flexion moment %.6f N·m (hand calc %.6f)\n", jm.elbow_flexion, flex);

  /* Arm abducted 90° (hanging pose turned about +z1 = −X: x1 = +Y,
   * y1 = −Z), elbow extended: the trunk holds the arm with an abduction
   * moment Σ m_i g |y_i|, the lateral levers of the three CoMs. */
  AdMat3 Rc[3];
  Rc[0] = ad_m3_from_cols(ad_v3(0, 1, 0), ad_v3(0, 0, -1), ad_v3(-1, 0, 0));
  Rc[1] = ad_m3_from_cols(ad_v3(0, sa, -ca), ad_v3(0, ca, sa), ad_v3(1, 0, 0));
  Rc[2] = Rc[1];
  static_result(&m, Rc, &r, q);
  ad_joint_moments(&jm, &m, q, &r);
  double lat = 0;
  for (int i = 0; i < 3; i++)
    lat += b[i].mass * -q[AD_Q_POS(i) + 1];
  AD_CHECK(lat > 0.5);
  AD_CHECK_REL(jm.shoulder_abduction, G * lat, 1e-12, 1e-12);
  AD_CHECK_REL(r.torque[2], G * lat, 1e-12, 1e-12);
  AD_CHECK_ABS(jm.shoulder_flexion, 0.0, 1e-12);

  /* Forearm horizontal forward, thumb up (x2 = −X, y2 = −Z ulnar side
   * down, z2 = −Y), hand in line: the hand's weight would deviate it
   * ulnarly, so the wrist holds it with a radial deviation moment m3 g a3.
   * The arm hangs, turned about Z so that g12 · f22 = cos α. */
  AdMat3 Rd[3];
  Rd[0] = ad_m3_from_cols(ad_v3(0, 0, 1), ad_v3(-ca, sa, 0), ad_v3(-sa, -ca, 0));
  Rd[1] = ad_m3_from_cols(ad_v3(-1, 0, 0), ad_v3(0, 0, -1), ad_v3(0, -1, 0));
  Rd[2] = Rd[1];
  static_result(&m, Rd, &r, q);
  ad_joint_moments(&jm, &m, q, &r);
  AD_CHECK_REL(jm.wrist_radial_dev, G * b[2].mass * b[2].a, 1e-12, 1e-12);
  AD_CHECK_ABS(jm.wrist_flexion, 0.0, 1e-12);
  /* the elbow holds forearm and hand, whose CoMs are a2 and L2 + a3 in
   * front of it; the flexion axis g12 is turned by 90° − α from Y */
  AD_CHECK_REL(jm.elbow_flexion, G * sa * (b[1].mass * b[1].a + b[2].mass * (L2 + b[2].a)),
               1e-12, 1e-12);
}

/* The signs of pronation and internal rotation against hand calculations
 * (the other clinical components are checked in test_static_poses). */
static void test_static_rotation_poses(void)
{
  AdModel m;
  ad_model_paper(&m);
  const double G = 9.81, ca = cos(m.alpha), sa = sin(m.alpha);
  const AdBodyParams *b = m.body;
  double L2 = b[1].a + b[1].b;
  double q[21];
  AdInvdynResult r;
  AdJointMoments jm;

  /* Forearm horizontal forward, thumb up (x2 = −X, y2 = −Z, z2 = −Y, the
   * palm medial), wrist flexed by 45° so the hand points forward and
   * medially: hand CoM a3 sin 45° medial of the forearm axis. Its weight
   * turns the palm down (pronation, about +f22 = −X), so the elbow holds it
   * with a supination moment: elbow_pronation = −m3 g a3 sin 45°. The
   * flexion in the horizontal plane needs no wrist flexion moment; the
   * hand's weight still needs m3 g a3 of radial deviation. */
  const double th = 45.0 * AD_PI / 180.0;
  AdMat3 Rp[3];
  Rp[0] = ad_m3_from_cols(ad_v3(0, 0, 1), ad_v3(-ca, sa, 0), ad_v3(-sa, -ca, 0));
  Rp[1] = ad_m3_from_cols(ad_v3(-1, 0, 0), ad_v3(0, 0, -1), ad_v3(0, -1, 0));
  Rp[2] = ad_m3_from_cols(ad_v3(-cos(th), -sin(th), 0), ad_v3(0, 0, -1),
                          ad_v3(sin(th), -cos(th), 0));
  static_result(&m, Rp, &r, q);
  ad_joint_moments(&jm, &m, q, &r);
  AD_CHECK_REL(jm.elbow_pronation, -G * b[2].mass * b[2].a * sin(th), 1e-12, 1e-12);
  AD_CHECK_ABS(jm.wrist_flexion, 0.0, 1e-12);
  AD_CHECK_REL(jm.wrist_radial_dev, G * b[2].mass * b[2].a, 1e-12, 1e-12);

  /* Arm abducted 90° to the side (x1 = +Y, the elbow at −Y; y1 tilted by
   * the valgus so that g12 · f22 = cos α), elbow flexed 90° with forearm
   * and hand horizontal forward (x2 = −X): their weights, a2 and L2 + a3
   * in front of the humerus, turn it internally (about +x1 = +Y), so the
   * trunk holds it with an external rotation moment. */
  AdMat3 Ri[3];
  Ri[0] = ad_m3_from_cols(ad_v3(0, 1, 0), ad_v3(-ca, 0, -sa), ad_v3(-sa, 0, ca));
  Ri[1] = ad_m3_from_cols(ad_v3(-1, 0, 0), ad_v3(0, 0, -1), ad_v3(0, -1, 0));
  Ri[2] = Ri[1];
  static_result(&m, Ri, &r, q);
  ad_joint_moments(&jm, &m, q, &r);
  double ext = G * (b[1].mass * b[1].a + b[2].mass * (L2 + b[2].a));
  AD_CHECK_REL(jm.shoulder_int_rotation, -ext, 1e-12, 1e-12);
  AD_CHECK_REL(r.torque[0], -ext, 1e-12, 1e-12);
}

/* The elbow and wrist clinical components are about the axes of the joint
 * angles (joint_moments.h): each joint's power, net moment · relative
 * angular velocity, is Σ component × angle rate of forward_kinematics.h. */
static void test_joint_power(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 36;
  for (int n = 0; n < 50; n++) {
    AdJointState js;
    for (int j = 0; j < AD_N_JOINT_ANGLES; j++) {
      js.angle[j] = truth_rand(&st, -1.2, 1.2);
      js.rate[j] = truth_rand(&st, -4.0, 4.0);
      js.accel[j] = truth_rand(&st, -30.0, 30.0);
    }
    AdFkResult fk;
    AdInvdynResult r;
    AdJointMoments jm;
    AD_CHECK(ad_fk_solve(&m, &js, &fk, NULL) == AD_OK);
    AD_CHECK(ad_invdyn_frame(&r, &m, NULL, AD_SOLVER_FAST, fk.q, fk.qd, fk.qdd, NULL) == AD_OK);
    ad_joint_moments(&jm, &m, fk.q, &r);
    AdVec3 w[3];
    for (int i = 0; i < 3; i++)
      w[i] = ad_m3_mul_v(fk.R[i], fk.omega[i]);
    double pe = ad_v3_dot(jm.net[1], ad_v3_sub(w[1], w[0]));
    double pw = ad_v3_dot(jm.net[2], ad_v3_sub(w[2], w[1]));
    double scale = vmax(r.torque, 7) * 4.0;
    AD_CHECK_REL(pe, jm.elbow_flexion * js.rate[AD_JA_ELBOW_FLEXION] +
                         jm.elbow_pronation * js.rate[AD_JA_PRONATION], 1e-12, scale);
    AD_CHECK_REL(pw, jm.wrist_flexion * js.rate[AD_JA_WRIST_FLEXION] +
                         jm.wrist_radial_dev * js.rate[AD_JA_WRIST_DEVIATION], 1e-12, scale);
  }
}

/* REFERENCE §0.2: with tangent-form joint Jacobians (Ψ_e (I − e eᵀ)), each
 * body's normalisation multiplier is ω'ᵀ J ω'; the torques do not change. */
static void test_normalisation_multiplier(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 33;
  static double a[21 * 21], R[21 * 7], J[14 * 21];
  for (int n = 0; n < 20; n++) {
    double th[7], thd[7], thdd[7], q[21], qd[21], qdd[21];
    truth_random_joints(&st, th, thd, thdd);
    arm_truth(q, qd, qdd, &m, th, thd, thdd);
    ad_eom_torque_matrix(R, &m, q);
    ad_constraints_jacobian(J, &m, q, AD_ELBOW_DOT);
    for (int row = 0; row < 11; row++)
      for (int i = 0; i < 3; i++) {
        AdQuat e = ad_q_eul(q, i);
        double *p = J + row * 21 + AD_Q_EUL(i);
        double d = p[0] * e.e[0] + p[1] * e.e[1] + p[2] * e.e[2] + p[3] * e.e[3];
        for (int k = 0; k < 4; k++)
          p[k] -= d * e.e[k];
      }
    for (int r = 0; r < 21; r++) {
      for (int c = 0; c < 7; c++)
        a[r * 21 + c] = R[r * 7 + c];
      for (int c = 0; c < 14; c++)
        a[r * 21 + 7 + c] = J[c * 21 + r];
    }
    double rhs[21], mq[21], fw[21], fc[21];
    ad_eom_mass_times(mq, &m, q, qdd);
    ad_eom_weight(fw, &m);
    ad_eom_quadratic_velocity(fc, &m, q, qd);
    for (int i = 0; i < 21; i++)
      rhs[i] = mq[i] - fw[i] - fc[i];
    int ipiv[21];
    AD_CHECK(ad_la_lu_factor(a, 21, ipiv, NULL) == AD_OK);
    AD_CHECK(ad_la_lu_solve(a, 21, ipiv, rhs, 1) == AD_OK);
    AdInvdynResult r;
    AD_CHECK(ad_invdyn_frame(&r, &m, NULL, AD_SOLVER_FAST, q, qd, qdd, NULL) == AD_OK);
    AD_CHECK(close_vec(rhs, r.torque, 7, 1e-9));
    for (int i = 0; i < 3; i++) {
      const AdBodyParams *b = &m.body[i];
      AdVec3 wb = ad_quat_omega_body(ad_q_eul(q, i), ad_q_eul(qd, i));
      double wjw = b->Jxx * wb.x * wb.x + b->Jyy * wb.y * wb.y + b->Jzz * wb.z * wb.z;
      AD_CHECK_REL(-rhs[7 + AD_CONS_NORM + i], wjw, 1e-9, 1e-9);
    }
  }
}

/* Near wrist flexion ±90° the axis h23 of T32z2 becomes perpendicular to
 * the hand's h33, so T32z2 and the wrist angle-constraint moment act along
 * the same direction and eq. 30 is singular: both solvers flag the frame;
 * at moderate angles neither does. */
static void test_near_singular(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 34;
  AdInvdynWork w;
  const double dev_deg[] = {0, 30, 60, 80, 88, 89.5, 89.9, 89.99, -89.99};
  for (size_t k = 0; k < sizeof dev_deg / sizeof dev_deg[0]; k++) {
    double th[7], thd[7], thdd[7], q[21], qd[21], qdd[21];
    truth_random_joints(&st, th, thd, thdd);
    th[5] = dev_deg[k] * AD_PI / 180.0;
    arm_truth(q, qd, qdd, &m, th, thd, thdd);
    AdInvdynResult rf, rd;
    AD_CHECK(ad_invdyn_frame(&rd, &m, &w, AD_SOLVER_DENSE, q, qd, qdd, NULL) == AD_OK);
    AD_CHECK(ad_invdyn_frame(&rf, &m, &w, AD_SOLVER_FAST, q, qd, qdd, NULL) == AD_OK);
    printf("  wrist flexion %6.2f deg: rcond dense %.3g fast %.3g, flags %d %d\n", dev_deg[k],
           rd.rcond, rf.rcond, rd.near_singular, rf.near_singular);
    /* the two solvers agree where the frame is usable, and still closely
     * (1e-8, rounding amplified by 1/rcond) where it is flagged */
    double tol = fabs(dev_deg[k]) <= 88 ? 1e-10 : 1e-8;
    double d = 0;
    for (int c = 0; c < 7; c++)
      d = fmax(d, fabs(rf.torque[c] - rd.torque[c]) / fmax(fabs(rd.torque[c]), vmax(rd.torque, 7)));
    AD_CHECK_MSG(d <= tol, "wrist flexion %g deg: fast/dense differ by %.3g", dev_deg[k], d);
    int expect = fabs(dev_deg[k]) > 89.45;
    if (fabs(dev_deg[k]) <= 88 || fabs(dev_deg[k]) >= 89.9) {
      AD_CHECK_MSG(rd.near_singular == expect, "dense at %g deg", dev_deg[k]);
      AD_CHECK_MSG(rf.near_singular == expect, "fast at %g deg", dev_deg[k]);
    }
  }
}

static void test_bad_input(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 35;
  double th[7], thd[7], thdd[7], q[21], qd[21], qdd[21];
  truth_random_joints(&st, th, thd, thdd);
  arm_truth(q, qd, qdd, &m, th, thd, thdd);
  AdInvdynWork w;
  AdInvdynResult r;
  AdError err;
  ad_error_clear(&err);
  qd[12] = NAN;
  AD_CHECK(ad_invdyn_frame(&r, &m, &w, AD_SOLVER_FAST, q, qd, qdd, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "qd e2_2") != NULL, "%s", err.message);
  qd[12] = 0.0;
  /* NaN and ±∞ in each of q, q̇, q̈, first, middle and last (invdyn.c checks
   * all 63 values at once first, then names the one) */
  {
    double *vs[3] = {q, qd, qdd}, bad[3] = {NAN, INFINITY, -INFINITY};
    const char *want[3][3] = {{"q x_1", "q e0_2", "q e3_3"},
                              {"qd x_1", "qd e0_2", "qd e3_3"},
                              {"qdd x_1", "qdd e0_2", "qdd e3_3"}};
    const int at[3] = {0, 10, 20};
    for (int k = 0; k < 3; k++)
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) {
          double keep = vs[k][at[a]];
          vs[k][at[a]] = bad[b];
          AD_CHECK(ad_invdyn_frame(&r, &m, &w, AD_SOLVER_FAST, q, qd, qdd, &err) ==
                   AD_ERR_BAD_INPUT);
          char expect[64];
          snprintf(expect, sizeof expect, "%s is not finite", want[k][a]);
          AD_CHECK_MSG(strstr(err.message, expect) != NULL, "%s", err.message);
          vs[k][at[a]] = keep;
        }
    AD_CHECK(ad_invdyn_frame(&r, &m, &w, AD_SOLVER_FAST, q, qd, qdd, &err) == AD_OK);
  }
  q[3] *= 1.01;
  AD_CHECK(ad_invdyn_frame(&r, &m, &w, AD_SOLVER_DENSE, q, qd, qdd, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "body 1") != NULL, "%s", err.message);
  /* a trial names the failing frame */
  double Q[3 * 21], QD[3 * 21], QDD[3 * 21];
  for (int f = 0; f < 3; f++)
    for (int i = 0; i < 21; i++) {
      Q[f * 21 + i] = q[i];
      QD[f * 21 + i] = qd[i];
      QDD[f * 21 + i] = qdd[i];
    }
  q[3] /= 1.01;
  for (int i = 0; i < 21; i++)
    Q[i] = Q[21 + i] = q[i];
  AdInvdynResult out[3];
  AD_CHECK(ad_invdyn_trial(out, &m, AD_SOLVER_FAST, 3, Q, QD, QDD, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(err.frame == 2);
  AD_CHECK_MSG(strstr(err.message, "frame 2") != NULL, "%s", err.message);
  AD_CHECK(ad_invdyn_trial(out, &m, AD_SOLVER_FAST, 2, Q, QD, QDD, &err) == AD_OK);
  AdInvdynSolver s;
  AD_CHECK(ad_invdyn_solver_parse("dense", &s) == AD_OK && s == AD_SOLVER_DENSE);
  AD_CHECK(ad_invdyn_solver_parse("lu", &s) == AD_ERR_BAD_INPUT);
}

int main(void)
{
  AD_TEST_RUN(test_newton_euler_oracle);
  AD_TEST_RUN(test_other_model);
  AD_TEST_RUN(test_fast_matches_dense);
  AD_TEST_RUN(test_static_poses);
  AD_TEST_RUN(test_static_rotation_poses);
  AD_TEST_RUN(test_joint_power);
  AD_TEST_RUN(test_normalisation_multiplier);
  AD_TEST_RUN(test_near_singular);
  AD_TEST_RUN(test_bad_input);
  return ad_test_finish();
}
