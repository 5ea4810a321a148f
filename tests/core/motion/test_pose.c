/* The least-squares rigid fit (core/src/pose/rigid_fit.c): exact recovery
 * of known motions, agreement with Horn's quaternion method (an
 * independent algorithm) on noisy markers, a proper rotation where the
 * unconstrained optimum is a reflection, and bad input. */
#include "ad_test.h"
#include "armdyn/linalg.h"
#include "armdyn/pose.h"

#include <math.h>

static double rng_state = 777.0;
static double uniform(double a, double b)
{
  rng_state = fmod(rng_state * 16807.0, 2147483647.0);
  return a + (b - a) * rng_state / 2147483647.0;
}

/* Rotation from a unit quaternion (w, x, y, z). */
static AdMat3 quat_matrix(double w, double x, double y, double z)
{
  double n = sqrt(w * w + x * x + y * y + z * z);
  w /= n, x /= n, y /= n, z /= n;
  AdMat3 r = {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
               {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
               {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
  return r;
}

static double det3(AdMat3 a)
{
  return ad_v3_dot(ad_m3_col(a, 0), ad_v3_cross(ad_m3_col(a, 1), ad_m3_col(a, 2)));
}

static double max_diff(AdMat3 a, AdMat3 b)
{
  double m = 0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      m = fmax(m, fabs(a.m[i][j] - b.m[i][j]));
  return m;
}

/* Horn (1987): the rotation is the quaternion of the largest eigenvalue of
 * the symmetric 4×4 matrix N built from the cross-covariance. */
static AdMat3 horn(const AdVec3 *a, const AdVec3 *b, int n)
{
  AdVec3 ca = ad_v3(0, 0, 0), cb = ad_v3(0, 0, 0);
  for (int i = 0; i < n; i++) {
    ca = ad_v3_add(ca, ad_v3_scale(a[i], 1.0 / n));
    cb = ad_v3_add(cb, ad_v3_scale(b[i], 1.0 / n));
  }
  double s[3][3] = {{0}};
  for (int i = 0; i < n; i++) {
    double p[3] = {a[i].x - ca.x, a[i].y - ca.y, a[i].z - ca.z};
    double q[3] = {b[i].x - cb.x, b[i].y - cb.y, b[i].z - cb.z};
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++)
        s[r][c] += p[r] * q[c];
  }
  double nm[16] = {
      s[0][0] + s[1][1] + s[2][2], s[1][2] - s[2][1], s[2][0] - s[0][2], s[0][1] - s[1][0],
      s[1][2] - s[2][1], s[0][0] - s[1][1] - s[2][2], s[0][1] + s[1][0], s[2][0] + s[0][2],
      s[2][0] - s[0][2], s[0][1] + s[1][0], -s[0][0] + s[1][1] - s[2][2], s[1][2] + s[2][1],
      s[0][1] - s[1][0], s[2][0] + s[0][2], s[1][2] + s[2][1], -s[0][0] - s[1][1] + s[2][2]};
  double w[4];
  ad_la_sym_eig(w, nm, 4);
  return quat_matrix(nm[3], nm[7], nm[11], nm[15]);
}

static void test_exact_recovery(void)
{
  for (int trial = 0; trial < 50; trial++) {
    AdMat3 r = quat_matrix(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    AdVec3 d = ad_v3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    AdVec3 ref[3], obs[3];
    for (int i = 0; i < 3; i++) {
      ref[i] = ad_v3(uniform(-0.1, 0.1), uniform(-0.1, 0.1), uniform(-0.1, 0.1));
      obs[i] = ad_v3_add(ad_m3_mul_v(r, ref[i]), d);
    }
    AdRigidFit fit;
    AD_CHECK(ad_pose_rigid_fit(&fit, ref, obs, NULL, 3, 0.0, NULL) == AD_OK);
    AD_CHECK_ABS(max_diff(fit.R, r), 0.0, 1e-12);
    AD_CHECK_ABS(ad_v3_norm(ad_v3_sub(fit.d, d)), 0.0, 1e-12);
    AD_CHECK_ABS(fit.rms_m, 0.0, 1e-12);
  }
}

static void test_noisy_agrees_with_horn(void)
{
  for (int trial = 0; trial < 30; trial++) {
    AdMat3 r = quat_matrix(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    AdVec3 d = ad_v3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    int n = 3 + trial % 4;
    AdVec3 ref[6], obs[6];
    for (int i = 0; i < n; i++) {
      ref[i] = ad_v3(uniform(-0.1, 0.1), uniform(-0.1, 0.1), uniform(-0.1, 0.1));
      AdVec3 noise = ad_v3(uniform(-3e-3, 3e-3), uniform(-3e-3, 3e-3), uniform(-3e-3, 3e-3));
      obs[i] = ad_v3_add(ad_v3_add(ad_m3_mul_v(r, ref[i]), d), noise);
    }
    AdRigidFit fit;
    AD_CHECK(ad_pose_rigid_fit(&fit, ref, obs, NULL, (size_t)n, AD_POSE_MIN_SPREAD_M, NULL) ==
             AD_OK);
    AD_CHECK_ABS(max_diff(fit.R, horn(ref, obs, n)), 0.0, 1e-9);
    AD_CHECK_ABS(det3(fit.R), 1.0, 1e-12);
    /* Least squares: any nearby rotation leaves a larger residual. */
    AdMat3 tweak = ad_m3_mul(quat_matrix(1.0, 1e-3, -2e-3, 1e-3), fit.R);
    double ss0 = 0, ss1 = 0;
    for (int i = 0; i < n; i++) {
      AdVec3 e0 = ad_v3_sub(ad_v3_add(ad_m3_mul_v(fit.R, ref[i]), fit.d), obs[i]);
      AdVec3 c1 = ad_v3(0, 0, 0), c2 = ad_v3(0, 0, 0);
      for (int j = 0; j < n; j++) {
        c1 = ad_v3_add(c1, ad_v3_scale(obs[j], 1.0 / n));
        c2 = ad_v3_add(c2, ad_v3_scale(ad_m3_mul_v(tweak, ref[j]), 1.0 / n));
      }
      AdVec3 e1 = ad_v3_sub(ad_v3_add(ad_m3_mul_v(tweak, ref[i]), ad_v3_sub(c1, c2)), obs[i]);
      ss0 += ad_v3_dot(e0, e0);
      ss1 += ad_v3_dot(e1, e1);
    }
    AD_CHECK(ss1 > ss0);
    AD_CHECK_REL(fit.rms_m, sqrt(ss0 / n), 1e-12, 0);
  }
}

/* Observed = mirror image of the reference: the best orthogonal matrix is
 * a reflection, the fit must still return a rotation. */
static void test_reflection_fix(void)
{
  AdVec3 ref[4] = {{0.1, 0, 0}, {0, 0.1, 0}, {0, 0, 0.1}, {0.05, 0.05, 0.02}}, obs[4];
  for (int i = 0; i < 4; i++)
    obs[i] = ad_v3(ref[i].x, ref[i].y, -ref[i].z);
  AdRigidFit fit;
  AD_CHECK(ad_pose_rigid_fit(&fit, ref, obs, NULL, 4, AD_POSE_MIN_SPREAD_M, NULL) == AD_OK);
  AD_CHECK_ABS(det3(fit.R), 1.0, 1e-12);
  AD_CHECK_ABS(max_diff(fit.R, horn(ref, obs, 4)), 0.0, 1e-9);
  AD_CHECK(fit.rms_m > 1e-3); /* a mirror image cannot be matched by a rotation */
}

static void test_bad_input(void)
{
  AdVec3 ref[3] = {{0, 0, 0}, {0.1, 0, 0}, {0.2, 0.0005, 0}};
  AdVec3 obs[3] = {{0, 0, 0}, {0.1, 0, 0}, {0.2, 0.0005, 0}};
  AdRigidFit fit;
  AdError err;
  ad_error_clear(&err);
  AD_CHECK(ad_pose_rigid_fit(&fit, ref, obs, NULL, 3, AD_POSE_MIN_SPREAD_M, &err) ==
           AD_ERR_DEGENERATE);
  AD_CHECK_MSG(strstr(err.message, "collinear") != NULL, "%s", err.message);
  ref[2].y = obs[2].y = 0.05;
  unsigned char present[3] = {1, 0, 1};
  AD_CHECK(ad_pose_rigid_fit(&fit, ref, obs, present, 3, AD_POSE_MIN_SPREAD_M, &err) ==
           AD_ERR_BAD_INPUT);
  obs[1].x = NAN;
  AD_CHECK(ad_pose_rigid_fit(&fit, ref, obs, NULL, 3, AD_POSE_MIN_SPREAD_M, &err) ==
           AD_ERR_BAD_INPUT);
  AD_CHECK(ad_pose_rigid_fit(&fit, ref, obs, NULL, 3, AD_POSE_MIN_SPREAD_M, &err) ==
           AD_ERR_BAD_INPUT);
  obs[1].x = 0.1;
  AD_CHECK(ad_pose_rigid_fit(&fit, ref, obs, NULL, 3, AD_POSE_MIN_SPREAD_M, &err) == AD_OK);
}

/* The closed form for three points against the eigenvalue path: the same
 * three points given twice have the same best line and spread. */
static void test_line_spread(void)
{
  for (int trial = 0; trial < 40; trial++) {
    double flat = trial < 20 ? 1.0 : 1e-3 * trial; /* down to nearly collinear */
    AdVec3 p[6];
    for (int i = 0; i < 3; i++) {
      p[i] = ad_v3(uniform(-0.1, 0.1), flat * uniform(-0.1, 0.1), flat * uniform(-0.1, 0.1));
      p[i + 3] = p[i];
    }
    double s3 = ad_pose_line_spread(p, NULL, 3), s6 = ad_pose_line_spread(p, NULL, 6);
    AD_CHECK_REL(s3, s6, 1e-7, 1e-12);
  }
  AdVec3 line[3] = {{0, 0, 0}, {0.1, 0.1, 0}, {0.3, 0.3, 0}};
  AD_CHECK_ABS(ad_pose_line_spread(line, NULL, 3), 0.0, 1e-12);
  /* Right triangle legs 0.3 and 0.1: the line is along the long leg's
   * principal axis; its RMS distance is what the 4-point path gives. */
  AdVec3 tri[4] = {{0, 0, 0}, {0.3, 0, 0}, {0, 0.1, 0}, {0.5, 0.5, 0.5}};
  unsigned char use[4] = {1, 1, 1, 0};
  AdVec3 twice[6] = {tri[0], tri[1], tri[2], tri[0], tri[1], tri[2]};
  AD_CHECK_REL(ad_pose_line_spread(tri, use, 4), ad_pose_line_spread(twice, NULL, 6), 1e-9, 0);
  /* By hand: centred scatter of that triangle Sxx = 0.06, Syy = 0.006/0.9,
   * Sxy = −0.01; the smaller eigenvalue is (T − √((Sxx − Syy)² + 4Sxy²))/2
   * and the RMS distance from the best line √(λ/3). */
  double sxx = 0.06, syy = 0.006 / 0.9, sxy = -0.01;
  double lam = 0.5 * (sxx + syy - sqrt((sxx - syy) * (sxx - syy) + 4.0 * sxy * sxy));
  AD_CHECK_REL(ad_pose_line_spread(tri, NULL, 3), sqrt(lam / 3.0), 1e-12, 0);
  AD_CHECK_REL(ad_pose_line_spread(twice, NULL, 6), sqrt(lam / 3.0), 1e-12, 0);
}

int main(void)
{
  AD_TEST_RUN(test_line_spread);
  AD_TEST_RUN(test_exact_recovery);
  AD_TEST_RUN(test_noisy_agrees_with_horn);
  AD_TEST_RUN(test_reflection_fix);
  AD_TEST_RUN(test_bad_input);
  return ad_test_finish();
}
