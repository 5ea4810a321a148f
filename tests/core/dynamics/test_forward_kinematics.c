/* test_forward_kinematics.c — joint angles → q, q̇, q̈ against independent
 * truth: the constraints of constraints.h (Ψ = 0, Ψq q̇ = 0, Ψq q̈ = γ to
 * 1e-12), central finite differences of q and q̇ along a smooth trajectory,
 * hand-calculated poses (signs of every angle), and the angle → pose →
 * angle round trip.
 */
#include "ad_test.h"

#include "armdyn/constraints.h"
#include "armdyn/forward_kinematics.h"

#define DEG (AD_PI / 180.0)

static double urand(unsigned long *s, double lo, double hi)
{
  *s = *s * 6364136223846793005UL + 1442695040888963407UL;
  return lo + (hi - lo) * (double)(*s >> 11) / 9007199254740992.0;
}

static void random_state(unsigned long *s, AdJointState *js)
{
  /* Angles well inside (−π/2, π/2) for the middle Cardan angles. */
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++) {
    js->angle[j] = urand(s, -1.3, 1.3);
    js->rate[j] = urand(s, -5.0, 5.0);
    js->accel[j] = urand(s, -40.0, 40.0);
  }
}

static double max_abs(const double *v, int n)
{
  double m = 0.0;
  for (int i = 0; i < n; i++)
    m = fmax(m, fabs(v[i]));
  return m;
}

static void test_constraints_hold(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long s = 12345;
  double worst[3] = {0, 0, 0};
  for (int trial = 0; trial < 200; trial++) {
    AdJointState js;
    random_state(&s, &js);
    AdFkResult r;
    AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
    double psi[AD_NCONS], psid[AD_NCONS], gam[AD_NCONS], jac[AD_NCONS * AD_NQ];
    ad_constraints_eval(psi, &m, r.q, AD_ELBOW_DOT);
    ad_constraints_velocity(psid, &m, r.q, r.qd);
    ad_constraints_gamma(gam, &m, r.q, r.qd);
    ad_constraints_jacobian(jac, &m, r.q, AD_ELBOW_DOT);
    double acc[AD_NCONS];
    for (int i = 0; i < AD_NCONS; i++) {
      acc[i] = -gam[i];
      for (int k = 0; k < AD_NQ; k++)
        acc[i] += jac[i * AD_NQ + k] * r.qdd[k];
    }
    worst[0] = fmax(worst[0], max_abs(psi, AD_NCONS));
    worst[1] = fmax(worst[1], max_abs(psid, AD_NCONS));
    worst[2] = fmax(worst[2], max_abs(acc, AD_NCONS));
  }
  printf("  constraint residuals over 200 random states: |Ψ| %.2e, |Ψq q̇| %.2e, |Ψq q̈ − γ| %.2e\n",
         worst[0], worst[1], worst[2]);
  AD_CHECK(worst[0] <= 1e-12);
  AD_CHECK(worst[1] <= 1e-12);
  /* q̈ holds terms up to |ω|² · L ≈ 100 m/s², hence a relative 1e-12. */
  AD_CHECK(worst[2] <= 1e-12 * 100.0);
}

/* A smooth trajectory: angle_j(t) = c_j + A_j sin(w_j t + p_j), analytic. */
static void traj(double t, AdJointState *js)
{
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++) {
    double A = 0.4 + 0.05 * j, w = 2.0 + 0.7 * j, p = 0.3 * j, c = 0.1 * (j - 3);
    js->angle[j] = c + A * sin(w * t + p);
    js->rate[j] = A * w * cos(w * t + p);
    js->accel[j] = -A * w * w * sin(w * t + p);
  }
}

static void test_finite_differences(void)
{
  AdModel m;
  ad_model_paper(&m);
  const double h = 1e-5;
  double worst_v = 0.0, worst_a = 0.0, worst_w = 0.0;
  for (int k = 0; k < 40; k++) {
    double t = 0.05 * k;
    AdJointState j0, jp, jm;
    traj(t, &j0);
    traj(t + h, &jp);
    traj(t - h, &jm);
    AdFkResult r0, rp, rm;
    AD_CHECK(ad_fk_solve(&m, &j0, &r0, NULL) == AD_OK);
    AD_CHECK(ad_fk_solve(&m, &jp, &rp, NULL) == AD_OK);
    AD_CHECK(ad_fk_solve(&m, &jm, &rm, NULL) == AD_OK);
    for (int i = 0; i < AD_NQ; i++) {
      worst_v = fmax(worst_v, fabs((rp.q[i] - rm.q[i]) / (2 * h) - r0.qd[i]));
      worst_a = fmax(worst_a, fabs((rp.qd[i] - rm.qd[i]) / (2 * h) - r0.qdd[i]));
    }
    for (int p = 0; p < AD_FK_N_POINTS; p++) {
      AdVec3 dv = ad_v3_sub(ad_v3_scale(ad_v3_sub(rp.point[p], rm.point[p]), 1 / (2 * h)), r0.point_vel[p]);
      AdVec3 da = ad_v3_sub(ad_v3_scale(ad_v3_sub(rp.point_vel[p], rm.point_vel[p]), 1 / (2 * h)), r0.point_acc[p]);
      worst_v = fmax(worst_v, ad_v3_norm(dv));
      worst_a = fmax(worst_a, ad_v3_norm(da));
    }
    /* ω̇' is the derivative of the body components of ω'. */
    for (int b = 0; b < 3; b++) {
      AdVec3 d = ad_v3_sub(ad_v3_scale(ad_v3_sub(rp.omega[b], rm.omega[b]), 1 / (2 * h)), r0.omega_dot[b]);
      worst_w = fmax(worst_w, ad_v3_norm(d));
    }
  }
  printf("  finite differences (h = 1e-5 s): |q̇ − Δq| %.2e, |q̈ − Δq̇| %.2e, |ω̇' − Δω'| %.2e\n",
         worst_v, worst_a, worst_w);
  /* Truncation h² q''' / 6 ≈ 1e-10 · 1e3 and rounding 1e-16/1e-5: ≤ 1e-6. */
  AD_CHECK(worst_v < 1e-7);
  AD_CHECK(worst_a < 1e-6);
  AD_CHECK(worst_w < 1e-6);
}

static AdJointState pose(const double deg[AD_N_JOINT_ANGLES])
{
  AdJointState js;
  memset(&js, 0, sizeof js);
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++)
    js.angle[j] = deg[j] * DEG;
  return js;
}

static void check_vec(AdVec3 got, AdVec3 want, double tol, const char *what)
{
  AD_CHECK_MSG(ad_v3_norm(ad_v3_sub(got, want)) <= tol, "%s: (%.15g %.15g %.15g) vs (%.15g %.15g %.15g)",
               what, got.x, got.y, got.z, want.x, want.y, want.z);
}

/* Hand-calculated poses: what each angle does, in ground coordinates. */
static void test_hand_calculated_poses(void)
{
  AdModel m;
  ad_model_paper(&m);
  m.shoulder_centre = ad_v3(0.1, -0.2, 1.3);
  const AdVec3 S = m.shoulder_centre;
  const double L1 = 0.118 + 0.151, L2 = 0.114 + 0.151, L3 = 0.039 + 0.038;
  const double d = AD_PI / 2 - m.alpha; /* −5°: forearm tilt at rest */
  AdFkResult r;

  /* All zero: arm hanging along −Z; the forearm axis f22 = (0, sin d, cos d). */
  const double z0[7] = {0};
  AdJointState js = pose(z0);
  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  AdVec3 E = ad_v3_add(S, ad_v3(0, 0, -L1));
  AdVec3 f22 = ad_v3(0, sin(d), cos(d));
  check_vec(r.point[AD_FK_ELBOW], E, 1e-14, "rest elbow");
  check_vec(r.point[AD_FK_WRIST], ad_v3_sub(E, ad_v3_scale(f22, L2)), 1e-14, "rest wrist");
  check_vec(ad_v3(r.q[0], r.q[1], r.q[2]), ad_v3_add(S, ad_v3(0, 0, -0.118)), 1e-14, "rest arm CoM");
  check_vec(ad_m3_col(r.R[0], 1), ad_v3(0, 1, 0), 1e-15, "rest arm y medial (+Y)");
  check_vec(ad_m3_col(r.R[0], 2), ad_v3(-1, 0, 0), 1e-15, "rest arm z posterior");

  /* Shoulder flexion 90°: the arm points forward (+X). */
  const double f90[7] = {90, 0, 0, 0, 0, 0, 0};
  js = pose(f90);
  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  check_vec(r.point[AD_FK_ELBOW], ad_v3_add(S, ad_v3(L1, 0, 0)), 1e-14, "flexion 90 elbow");
  /* Abduction 90°: the arm points laterally (−Y for a right arm). */
  const double a90[7] = {0, 90, 0, 0, 0, 0, 0};
  js = pose(a90);
  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  check_vec(r.point[AD_FK_ELBOW], ad_v3_add(S, ad_v3(0, -L1, 0)), 1e-14, "abduction 90 elbow");
  /* Elbow flexion 90° at rest: the forearm points forward (+X) and the
   * rest of f22 is along the flexion axis. */
  const double e90[7] = {0, 0, 0, 90, 0, 0, 0};
  js = pose(e90);
  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  check_vec(ad_v3_sub(r.point[AD_FK_WRIST], r.point[AD_FK_ELBOW]), ad_v3(L2 * cos(d), -L2 * sin(d), 0),
            1e-14, "elbow flexion 90 forearm");
  /* Internal rotation 90° with the elbow at 90°: the forearm swings medially (+Y). */
  const double r90[7] = {0, 0, 90, 90, 0, 0, 0};
  js = pose(r90);
  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  AdVec3 fa = ad_v3_sub(r.point[AD_FK_WRIST], r.point[AD_FK_ELBOW]);
  AD_CHECK_MSG(fa.y > 0.99 * L2 * cos(d) && fabs(fa.z) < 1e-12, "internal rotation: forearm (%g %g %g)",
               fa.x, fa.y, fa.z);
  /* Pronation 90°: the forearm y (ulnar styloid − radial styloid, medial
   * at rest) turns posterior (−X): the thumb comes forward, the palm faces
   * the body. */
  const double p90[7] = {0, 0, 0, 0, 90, 0, 0};
  js = pose(p90);
  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  AdVec3 y2 = ad_m3_col(r.R[1], 1);
  AD_CHECK_MSG(y2.x < -0.99, "pronation: forearm y (%g %g %g)", y2.x, y2.y, y2.z);
  /* Wrist flexion 90° (palm forward at rest): the hand points forward (+X). */
  const double w90[7] = {0, 0, 0, 0, 0, 90, 0};
  js = pose(w90);
  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  AdVec3 hd = ad_v3_sub(r.point[AD_FK_HAND_END], r.point[AD_FK_WRIST]);
  AD_CHECK_MSG(hd.x > 0.99 * L3, "wrist flexion: hand (%g %g %g)", hd.x, hd.y, hd.z);
  /* Radial deviation −30° (ulnar 30°): the hand swings medially (+Y). */
  const double u30[7] = {0, 0, 0, 0, 0, 0, -30};
  js = pose(u30);
  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  hd = ad_v3_sub(r.point[AD_FK_HAND_END], r.point[AD_FK_WRIST]);
  AD_CHECK_ABS(hd.y, L3 * sin(30 * DEG - d), 1e-14);

  /* The paper's middle configuration: flexion 90°, elbow 90°, rotation
   * π/2 − α: arm horizontal forward, forearm and hand vertical. */
  const double mid[7] = {90, 0, d / DEG, 90, 0, 0, 0};
  js = pose(mid);
  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  check_vec(r.point[AD_FK_ELBOW], ad_v3_add(S, ad_v3(L1, 0, 0)), 1e-14, "middle elbow");
  check_vec(r.point[AD_FK_WRIST], ad_v3_add(S, ad_v3(L1, 0, L2)), 1e-14, "middle wrist");
  check_vec(r.point[AD_FK_HAND_END], ad_v3_add(S, ad_v3(L1, 0, L2 + L3)), 1e-14, "middle hand end");
}

static void test_round_trip(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long s = 777;
  double worst = 0.0, worst_off = 0.0, worst_q = 0.0;
  for (int trial = 0; trial < 300; trial++) {
    AdJointState js;
    random_state(&s, &js);
    AdFkResult r;
    AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
    double ang[7], off[2];
    AD_CHECK(ad_fk_angles_from_rotations(r.R, m.alpha, ang, off, NULL) == AD_OK);
    for (int j = 0; j < 7; j++)
      worst = fmax(worst, fabs(ang[j] - js.angle[j]));
    worst_off = fmax(worst_off, fmax(fabs(off[0]), fabs(off[1])));
    /* From q with Euler parameters scaled (not unit) the angles are the same. */
    double q[21];
    memcpy(q, r.q, sizeof q);
    for (int k = 0; k < 4; k++)
      q[AD_Q_EUL(1) + k] *= -1.7;
    AD_CHECK(ad_fk_angles_from_q(q, m.alpha, ang, NULL, NULL) == AD_OK);
    for (int j = 0; j < 7; j++)
      worst_q = fmax(worst_q, fabs(ang[j] - js.angle[j]));
  }
  printf("  round trip angle → pose → angle: %.2e rad (from q %.2e), off-joint parts %.2e rad\n",
         worst, worst_q, worst_off);
  AD_CHECK(worst < 1e-12);
  AD_CHECK(worst_q < 1e-12);
  AD_CHECK(worst_off < 1e-12);

  /* An orientation the elbow cannot produce shows up in off[0]. */
  AdJointState js;
  random_state(&s, &js);
  AdFkResult r;
  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  double ang[7], off[2];
  AD_CHECK(ad_fk_angles_from_rotations(r.R, m.alpha + 0.02, ang, off, NULL) == AD_OK);
  AD_CHECK_ABS(off[0], 0.02, 1e-12);
}

/* ∂q/∂angle and the ω' columns against central differences of the pose. */
static void test_jacobian(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long s = 4242;
  double worst = 0.0, worst_w = 0.0;
  for (int trial = 0; trial < 20; trial++) {
    AdJointState js;
    random_state(&s, &js);
    double dq[21 * 7], dw[3][21];
    AD_CHECK(ad_fk_jacobian(&m, js.angle, dq, dw, NULL) == AD_OK);
    AdJointState z = js;
    memset(z.rate, 0, sizeof z.rate);
    memset(z.accel, 0, sizeof z.accel);
    AdFkResult r0;
    AD_CHECK(ad_fk_solve(&m, &z, &r0, NULL) == AD_OK);
    for (int j = 0; j < 7; j++) {
      const double h = 1e-6;
      AdJointState p = z, n = z;
      p.angle[j] += h;
      n.angle[j] -= h;
      AdFkResult rp, rn;
      AD_CHECK(ad_fk_solve(&m, &p, &rp, NULL) == AD_OK);
      AD_CHECK(ad_fk_solve(&m, &n, &rn, NULL) == AD_OK);
      for (int i = 0; i < 21; i++)
        worst = fmax(worst, fabs((rp.q[i] - rn.q[i]) / (2 * h) - dq[i * 7 + j]));
      /* ω' column: [ω'×] = Aᵀ dA/dangle. */
      for (int b = 0; b < 3; b++) {
        AdMat3 dA;
        for (int r = 0; r < 3; r++)
          for (int c = 0; c < 3; c++)
            dA.m[r][c] = (rp.R[b].m[r][c] - rn.R[b].m[r][c]) / (2 * h);
        AdMat3 W = ad_m3_mul(ad_m3_transpose(r0.R[b]), dA);
        worst_w = fmax(worst_w, fabs(W.m[2][1] - dw[b][0 * 7 + j]));
        worst_w = fmax(worst_w, fabs(W.m[0][2] - dw[b][1 * 7 + j]));
        worst_w = fmax(worst_w, fabs(W.m[1][0] - dw[b][2 * 7 + j]));
      }
    }
  }
  printf("  Jacobians vs central differences: dq %.2e, ω' %.2e\n", worst, worst_w);
  AD_CHECK(worst < 1e-8);
  AD_CHECK(worst_w < 1e-8);
}

static void test_bad_input(void)
{
  AdModel m;
  ad_model_paper(&m);
  AdJointState js;
  memset(&js, 0, sizeof js);
  js.rate[AD_JA_PRONATION] = NAN;
  AdFkResult r;
  AdError err;
  ad_error_clear(&err);
  AD_CHECK(ad_fk_solve(&m, &js, &r, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "pronation") != NULL, "%s", err.message);
  js.rate[AD_JA_PRONATION] = 0.0;
  AdModel m2 = m;
  m2.g12 = ad_v3(0, 0, 1);
  AD_CHECK(ad_fk_solve(&m2, &js, &r, &err) == AD_ERR_BAD_INPUT);

  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  AdMat3 R[3] = {r.R[0], r.R[1], r.R[2]};
  double ang[7];
  R[1].m[0][0] = 1.5; /* not orthogonal */
  AD_CHECK(ad_fk_angles_from_rotations(R, m.alpha, ang, NULL, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "forearm") != NULL, "%s", err.message);
  R[1] = r.R[1];
  R[2] = ad_m3_mul(R[2], ad_m3_from_cols(ad_v3(-1, 0, 0), ad_v3(0, 1, 0), ad_v3(0, 0, 1))); /* reflection */
  AD_CHECK(ad_fk_angles_from_rotations(R, m.alpha, ang, NULL, &err) == AD_ERR_BAD_INPUT);
  /* Abduction 90°: the shoulder sequence is singular. */
  const double a90[7] = {10, 90, 0, 0, 0, 0, 0};
  js = pose(a90);
  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  AD_CHECK(ad_fk_angles_from_rotations(r.R, m.alpha, ang, NULL, &err) == AD_ERR_DEGENERATE);
  double q[21] = {0};
  AD_CHECK(ad_fk_angles_from_q(q, m.alpha, ang, NULL, &err) == AD_ERR_BAD_INPUT);
}

int main(void)
{
  AD_TEST_RUN(test_constraints_hold);
  AD_TEST_RUN(test_finite_differences);
  AD_TEST_RUN(test_hand_calculated_poses);
  AD_TEST_RUN(test_round_trip);
  AD_TEST_RUN(test_jacobian);
  AD_TEST_RUN(test_bad_input);
  return ad_test_finish();
}
