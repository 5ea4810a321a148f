/* test_motions.c — the virtual-lab motions: the lift-and-lower reaches the
 * paper's middle configuration (arm horizontal forward, forearm and hand
 * vertical, hand-checked positions) and returns to rest; the reach puts the
 * hand end on the target; the random motion stays inside the joint limits
 * and is reproducible; every motion's rates and accelerations match finite
 * differences of its angles, and it is C² across phase boundaries.
 */
#include "ad_test.h"

#include "armdyn/motions.h"

#define DEG (AD_PI / 180.0)

/* Rates and accelerations against central differences at n points, and
 * continuity of the acceleration (C²) everywhere sampled. */
static void check_derivatives(const AdMotion *mo, const char *name)
{
  const double h = 1e-5;
  double worst_v = 0.0, worst_a = 0.0, worst_jump = 0.0;
  for (int k = 0; k <= 400; k++) {
    double t = mo->duration * k / 400.0;
    AdJointState s0, sp, sm;
    AD_CHECK(ad_motion_eval(mo, t, &s0, NULL) == AD_OK);
    AD_CHECK(ad_motion_eval(mo, t + h, &sp, NULL) == AD_OK);
    AD_CHECK(ad_motion_eval(mo, t - h, &sm, NULL) == AD_OK);
    for (int j = 0; j < AD_N_JOINT_ANGLES; j++) {
      worst_v = fmax(worst_v, fabs((sp.angle[j] - sm.angle[j]) / (2 * h) - s0.rate[j]));
      worst_a = fmax(worst_a, fabs((sp.rate[j] - sm.rate[j]) / (2 * h) - s0.accel[j]));
      worst_jump = fmax(worst_jump, fabs(sp.accel[j] - sm.accel[j]));
    }
  }
  printf("  %s: |rate − Δangle| %.2e, |accel − Δrate| %.2e, max accel jump over 2e-5 s %.2e\n", name,
         worst_v, worst_a, worst_jump);
  AD_CHECK(worst_v < 1e-7);
  /* Minimum-jerk phases meet with a jump in jerk (C² but not C³): there the
   * central difference is off by up to h · |Δjerk| / 4 ≈ 3e-4. */
  AD_CHECK(worst_a < 1e-3);
  AD_CHECK(worst_jump < 1e-2); /* continuous: jumps scale with h */
}

static void test_lift(void)
{
  AdModel m;
  ad_model_paper(&m);
  AdMotion mo;
  AD_CHECK(ad_motion_lift(&mo, m.alpha, 4.0, NULL) == AD_OK);
  AD_CHECK(mo.kind == AD_MOTION_LIFT);
  const double L1 = 0.269, L2 = 0.265, L3 = 0.077;
  /* Middle of the hold: 0.4 + 1.2 + 0.4 s. */
  AdJointState js;
  AD_CHECK(ad_motion_eval(&mo, 2.0, &js, NULL) == AD_OK);
  AdFkResult r;
  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  AdVec3 e = r.point[AD_FK_ELBOW], w = r.point[AD_FK_WRIST], he = r.point[AD_FK_HAND_END];
  AD_CHECK_ABS(e.x, L1, 1e-14);
  AD_CHECK_ABS(e.y, 0.0, 1e-14);
  AD_CHECK_ABS(e.z, 0.0, 1e-14);
  AD_CHECK_ABS(w.x, L1, 1e-14);
  AD_CHECK_ABS(w.z, L2, 1e-14);
  AD_CHECK_ABS(he.x, L1, 1e-14);
  AD_CHECK_ABS(he.z, L2 + L3, 1e-14);
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++)
    AD_CHECK(js.rate[j] == 0.0 && js.accel[j] == 0.0);
  /* Sagittal plane: the hand end keeps y ≈ 0 up to the carrying-angle tilt
   * L · sin 5° of the rest pose; the arm itself stays exactly at y = 0. */
  double max_y_elbow = 0.0;
  for (int k = 0; k <= 100; k++) {
    AD_CHECK(ad_motion_eval(&mo, 0.04 * k, &js, NULL) == AD_OK);
    AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
    max_y_elbow = fmax(max_y_elbow, fabs(r.point[AD_FK_ELBOW].y));
    AD_CHECK(fabs(r.point[AD_FK_HAND_END].y) <= (L2 + L3) * sin(5.0 * DEG) + 1e-12);
  }
  AD_CHECK_ABS(max_y_elbow, 0.0, 1e-14);
  /* Initial = final = rest, at rest. */
  AdJointState a, b;
  AD_CHECK(ad_motion_eval(&mo, 0.0, &a, NULL) == AD_OK);
  AD_CHECK(ad_motion_eval(&mo, 4.0, &b, NULL) == AD_OK);
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++) {
    AD_CHECK(a.angle[j] == 0.0 && b.angle[j] == 0.0);
    AD_CHECK(a.rate[j] == 0.0 && b.rate[j] == 0.0);
  }
  /* Half-way up (t = 0.4 + 0.6 s) the min-jerk profile is at 1/2. */
  AD_CHECK(ad_motion_eval(&mo, 1.0, &js, NULL) == AD_OK);
  AD_CHECK_ABS(js.angle[AD_JA_SHOULDER_FLEXION], 45.0 * DEG, 1e-14);
  /* Peak min-jerk speed 1.875 · Δ / T_move. */
  AD_CHECK_ABS(js.rate[AD_JA_ELBOW_FLEXION], 1.875 * 90.0 * DEG / 1.2, 1e-12);
  check_derivatives(&mo, "lift");

  AdError err;
  AD_CHECK(ad_motion_lift(&mo, m.alpha, 0.1, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_motion_lift(&mo, NAN, 4.0, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(ad_motion_eval(&mo, NAN, &js, &err) == AD_ERR_BAD_INPUT);
}

static void test_reach(void)
{
  AdModel m;
  ad_model_paper(&m);
  m.shoulder_centre = ad_v3(0.0, 0.0, 1.2);
  /* A steering-wheel rim point ahead of and below the shoulder. */
  AdVec3 target = ad_v3(0.40, 0.05, 1.08);
  AdMotion mo;
  AdError err;
  ad_error_clear(&err);
  AD_CHECK_MSG(ad_motion_reach(&mo, &m, target, 3.0, &err) == AD_OK, "%s", err.message);
  AdJointState js;
  AD_CHECK(ad_motion_eval(&mo, 1.5, &js, NULL) == AD_OK); /* hold: 0.3 + 1.05 … 1.35 + 0.3 */
  AdFkResult r;
  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  AdVec3 d = ad_v3_sub(r.point[AD_FK_HAND_END], target);
  AD_CHECK_MSG(ad_v3_norm(d) < 1e-10, "hand end misses the target by %g m", ad_v3_norm(d));
  double lo[7], hi[7];
  ad_motion_joint_limits(lo, hi);
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++)
    AD_CHECK(js.angle[j] >= lo[j] && js.angle[j] <= hi[j]);
  AD_CHECK_ABS(js.angle[AD_JA_PRONATION], 60.0 * DEG, 1e-15);
  check_derivatives(&mo, "reach");

  AD_CHECK(ad_motion_reach(&mo, &m, ad_v3(1.0, 0.0, 1.2), 3.0, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "out of reach") != NULL, "%s", err.message);
  AD_CHECK(ad_motion_reach(&mo, &m, ad_v3(NAN, 0.0, 1.2), 3.0, &err) == AD_ERR_BAD_INPUT);
  /* Behind the back, reachable in length but not inside the joint limits. */
  AD_CHECK(ad_motion_reach(&mo, &m, ad_v3(-0.35, -0.1, 0.95), 3.0, &err) == AD_ERR_NO_CONVERGE);
}

static void test_random(void)
{
  AdMotion a, b, c;
  AD_CHECK(ad_motion_random(&a, 42, 10.0, NULL) == AD_OK);
  AD_CHECK(ad_motion_random(&b, 42, 10.0, NULL) == AD_OK);
  AD_CHECK(ad_motion_random(&c, 43, 10.0, NULL) == AD_OK);
  AD_CHECK(memcmp(&a, &b, sizeof a) == 0);
  AD_CHECK(memcmp(&a, &c, sizeof a) != 0);
  double lo[7], hi[7];
  ad_motion_joint_limits(lo, hi);
  AdModel m;
  ad_model_paper(&m);
  double span[7] = {0}, min_a[7], max_a[7];
  for (int j = 0; j < 7; j++) {
    min_a[j] = 1e9;
    max_a[j] = -1e9;
  }
  for (int k = 0; k <= 6000; k++) {
    AdJointState js;
    AD_CHECK(ad_motion_eval(&a, 10.0 * k / 6000.0, &js, NULL) == AD_OK);
    for (int j = 0; j < 7; j++) {
      AD_CHECK(js.angle[j] >= lo[j] && js.angle[j] <= hi[j]);
      min_a[j] = fmin(min_a[j], js.angle[j]);
      max_a[j] = fmax(max_a[j], js.angle[j]);
    }
    /* The joint angles read back from the poses (away from singularity). */
    if (k % 100 == 0) {
      AdFkResult r;
      double ang[7];
      AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
      AD_CHECK(ad_fk_angles_from_rotations(r.R, m.alpha, ang, NULL, NULL) == AD_OK);
      for (int j = 0; j < 7; j++)
        AD_CHECK_ABS(ang[j], js.angle[j], 1e-12);
    }
  }
  /* A 3D motion: every joint moves over a good part of its range. */
  for (int j = 0; j < 7; j++) {
    span[j] = (max_a[j] - min_a[j]) / (hi[j] - lo[j]);
    AD_CHECK_MSG(span[j] > 0.3, "joint %d spans %.2f of its range", j, span[j]);
  }
  check_derivatives(&a, "random");
  AD_CHECK(ad_motion_random(&a, 1, -1.0, NULL) == AD_ERR_BAD_INPUT);
  AD_CHECK(strcmp(ad_motion_name(AD_MOTION_REACH), "reach") == 0);
}

int main(void)
{
  AD_TEST_RUN(test_lift);
  AD_TEST_RUN(test_reach);
  AD_TEST_RUN(test_random);
  return ad_test_finish();
}
