/* Euler parameters: A(e) against Rodrigues' formula, Haug's identities,
 * Shepperd's conversion near 180°, rates against finite differences. */
#include "ad_test.h"
#include "arm_truth.h"
#include "armdyn/euler.h"

/* Rodrigues: rotation by angle about the unit axis u (test's own). */
static AdMat3 rodrigues(AdVec3 u, double angle)
{
  double c = cos(angle), s = sin(angle);
  double uu[3] = {u.x, u.y, u.z};
  AdMat3 K = {{{0, -u.z, u.y}, {u.z, 0, -u.x}, {-u.y, u.x, 0}}};
  AdMat3 R;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      R.m[i][j] = (i == j ? c : 0.0) + s * K.m[i][j] + (1.0 - c) * uu[i] * uu[j];
  return R;
}

static double mat_diff(AdMat3 a, AdMat3 b)
{
  double d = 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      d = fmax(d, fabs(a.m[i][j] - b.m[i][j]));
  return d;
}

static AdVec3 random_axis(unsigned long *st)
{
  return ad_v3_unit(ad_v3(truth_rand(st, -1, 1), truth_rand(st, -1, 1), truth_rand(st, -1, 1)));
}

static AdQuat random_quat(unsigned long *st)
{
  AdQuat e = ad_quat(truth_rand(st, -1, 1), truth_rand(st, -1, 1), truth_rand(st, -1, 1),
                     truth_rand(st, -1, 1));
  (void)ad_quat_normalize(&e);
  return e;
}

static void test_rotation_matrix(void)
{
  unsigned long st = 1;
  for (int n = 0; n < 50; n++) {
    AdVec3 u = random_axis(&st);
    double ang = truth_rand(&st, -3.1, 3.1);
    AdQuat e = ad_quat_from_axis_angle(u, ang);
    AD_CHECK(mat_diff(ad_quat_to_rot(e), rodrigues(u, ang)) < 1e-14);
    /* A = E Gᵀ, G Gᵀ = E Eᵀ = I, G e = E e = 0 */
    AdMat34 G = ad_quat_G(e), E = ad_quat_E(e);
    AdMat3 EG, GG;
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        EG.m[i][j] = GG.m[i][j] = 0.0;
        for (int k = 0; k < 4; k++) {
          EG.m[i][j] += E.m[i][k] * G.m[j][k];
          GG.m[i][j] += G.m[i][k] * G.m[j][k];
        }
      }
    AD_CHECK(mat_diff(EG, ad_quat_to_rot(e)) < 1e-15);
    AD_CHECK(mat_diff(GG, ad_m3_identity()) < 1e-15);
    AD_CHECK(ad_v3_norm(ad_mat34_mul(&G, e)) < 1e-15);
    AD_CHECK(ad_v3_norm(ad_mat34_mul(&E, e)) < 1e-15);
    /* product: A(p ⊗ q) = A(p) A(q) */
    AdQuat p = random_quat(&st);
    AD_CHECK(mat_diff(ad_quat_to_rot(ad_quat_mul(p, e)),
                      ad_m3_mul(ad_quat_to_rot(p), ad_quat_to_rot(e))) < 1e-14);
    AD_CHECK(mat_diff(ad_quat_to_rot(ad_quat_conj(e)), ad_m3_transpose(ad_quat_to_rot(e))) < 1e-15);
  }
}

static void test_shepperd(void)
{
  unsigned long st = 2;
  double angles[] = {0.0, 1e-9, 0.5, 2.0, 3.0, AD_PI - 1e-6, AD_PI - 1e-10, AD_PI};
  for (size_t a = 0; a < sizeof angles / sizeof angles[0]; a++)
    for (int n = 0; n < 20; n++) {
      AdVec3 u = n < 3 ? ad_v3(n == 0, n == 1, n == 2) : random_axis(&st);
      AdMat3 R = rodrigues(u, angles[a]);
      AdQuat e = ad_quat_from_rot(R);
      AD_CHECK_ABS(ad_quat_norm(e), 1.0, 1e-15);
      AD_CHECK(e.e[0] >= 0.0);
      AD_CHECK_MSG(mat_diff(ad_quat_to_rot(e), R) < 4e-15, "angle %g", angles[a]);
      /* the same Euler parameters up to sign as the axis-angle ones */
      AdQuat t = ad_quat_from_axis_angle(u, angles[a]);
      AD_CHECK(fabs(fabs(ad_quat_dot(e, t)) - 1.0) < 1e-14);
    }
}

static void test_normalize_and_continuity(void)
{
  AdQuat e = ad_quat(2, 0, 0, 0);
  AD_CHECK(ad_quat_normalize(&e) == AD_OK && e.e[0] == 1.0);
  AdQuat z = ad_quat(0, 0, 0, 0);
  AD_CHECK(ad_quat_normalize(&z) == AD_ERR_BAD_INPUT);
  AdQuat n = ad_quat(NAN, 0, 0, 0);
  AD_CHECK(ad_quat_normalize(&n) == AD_ERR_BAD_INPUT);
  AdQuat prev = ad_quat(0.5, 0.5, 0.5, 0.5), cur = ad_quat(-0.5, -0.4, -0.6, -0.5);
  AD_CHECK(ad_quat_continuous(prev, cur).e[0] == 0.5);
  AD_CHECK(ad_quat_continuous(prev, prev).e[0] == 0.5);
}

/* ω' from finite differences of A: [ω'×] = Aᵀ Ȧ. */
static void test_rates(void)
{
  unsigned long st = 3;
  for (int n = 0; n < 20; n++) {
    AdQuat e = random_quat(&st);
    AdVec3 w = ad_v3(truth_rand(&st, -5, 5), truth_rand(&st, -5, 5), truth_rand(&st, -5, 5));
    AdQuat ed = ad_quat_rate_from_omega_body(e, w);
    AD_CHECK_ABS(ad_quat_dot(e, ed), 0.0, 1e-15);
    double h = 1e-6;
    AdMat3 Ap = ad_quat_to_rot(ad_quat_add(e, ad_quat_scale(ed, h)));
    AdMat3 Am = ad_quat_to_rot(ad_quat_add(e, ad_quat_scale(ed, -h)));
    AdMat3 Ad, A = ad_quat_to_rot(e);
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        Ad.m[i][j] = (Ap.m[i][j] - Am.m[i][j]) / (2 * h);
    AdMat3 W = ad_m3_mul(ad_m3_transpose(A), Ad);
    AD_CHECK_ABS(W.m[2][1], w.x, 1e-8);
    AD_CHECK_ABS(W.m[0][2], w.y, 1e-8);
    AD_CHECK_ABS(W.m[1][0], w.z, 1e-8);
    AdVec3 wb = ad_quat_omega_body(e, ed);
    AD_CHECK(ad_v3_norm(ad_v3_sub(wb, w)) < 1e-13);
    /* ω = A ω' */
    AD_CHECK(ad_v3_norm(ad_v3_sub(ad_quat_omega_ground(e, ed), ad_m3_mul_v(A, w))) < 1e-13);
    /* ë: 2 G ë = ω̇' and eᵀë = −ėᵀė (second derivative of |e|² = 1) */
    AdVec3 wd = ad_v3(truth_rand(&st, -50, 50), truth_rand(&st, -50, 50), truth_rand(&st, -50, 50));
    AdQuat edd = ad_quat_accel_from_body(e, w, wd);
    AD_CHECK(ad_v3_norm(ad_v3_sub(ad_quat_omegadot_body(e, edd), wd)) < 1e-12);
    AD_CHECK_ABS(ad_quat_dot(e, edd), -ad_quat_dot(ed, ed), 1e-12);
  }
}

/* B(e, s) = ∂(A(e) s)/∂e by central differences, and Bᵀx. */
static void test_point_jacobian(void)
{
  unsigned long st = 4;
  for (int n = 0; n < 20; n++) {
    AdQuat e = ad_quat_scale(random_quat(&st), truth_rand(&st, 0.9, 1.1));
    AdVec3 s = ad_v3(truth_rand(&st, -1, 1), truth_rand(&st, -1, 1), truth_rand(&st, -1, 1));
    AdMat34 B = ad_quat_B(e, s);
    double h = 1e-6;
    for (int k = 0; k < 4; k++) {
      AdQuat ep = e, em = e;
      ep.e[k] += h;
      em.e[k] -= h;
      AdVec3 d = ad_v3_scale(ad_v3_sub(ad_m3_mul_v(ad_quat_to_rot(ep), s),
                                       ad_m3_mul_v(ad_quat_to_rot(em), s)), 1.0 / (2 * h));
      AD_CHECK_ABS(B.m[0][k], d.x, 1e-9);
      AD_CHECK_ABS(B.m[1][k], d.y, 1e-9);
      AD_CHECK_ABS(B.m[2][k], d.z, 1e-9);
    }
    AdVec3 x = ad_v3(truth_rand(&st, -1, 1), truth_rand(&st, -1, 1), truth_rand(&st, -1, 1));
    AdQuat bt = ad_quat_B_tmul(e, s, x), bt2 = ad_mat34_tmul(&B, x);
    for (int k = 0; k < 4; k++)
      AD_CHECK_ABS(bt.e[k], bt2.e[k], 1e-14);
    /* the projections the fast solver relies on, for non-unit e too:
     * G Bᵀ x = 2 s × (A(e)ᵀ x) and eᵀ Bᵀ x = 2 (A(e) s) · x */
    AdMat34 G = ad_quat_G(e);
    AdMat3 A = ad_quat_to_rot(e);
    AdVec3 gb = ad_mat34_mul(&G, bt);
    AdVec3 mom = ad_v3_scale(ad_v3_cross(s, ad_m3_tmul_v(A, x)), 2.0);
    AD_CHECK(ad_v3_norm(ad_v3_sub(gb, mom)) < 1e-14);
    AD_CHECK_ABS(ad_quat_dot(e, bt), 2.0 * ad_v3_dot(ad_m3_mul_v(A, s), x), 1e-14);
  }
}

int main(void)
{
  AD_TEST_RUN(test_rotation_matrix);
  AD_TEST_RUN(test_shepperd);
  AD_TEST_RUN(test_normalize_and_continuity);
  AD_TEST_RUN(test_rates);
  AD_TEST_RUN(test_point_jacobian);
  return ad_test_finish();
}
