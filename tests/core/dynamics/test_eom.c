/* Equations-of-motion terms against physics: kinetic energy ½ q̇ᵀ M q̇,
 * gyroscopic torque ½ G Fc = −ω' × J ω', weight, and the power of the joint
 * torques R T · q̇ computed from angular velocities (signs of eqs. 14–24). */
#include "ad_test.h"
#include "arm_truth.h"
#include "armdyn/eom.h"

static void normalised_state(unsigned long *st, double q[21], double qd[21])
{
  for (int i = 0; i < 21; i++) {
    q[i] = truth_rand(st, -0.5, 0.5);
    qd[i] = truth_rand(st, -2, 2);
  }
  for (int i = 0; i < 3; i++) {
    AdQuat e = ad_q_eul(q, i);
    (void)ad_quat_normalize(&e);
    ad_q_set_eul(q, i, e);
    /* tangent rate: ė ⊥ e */
    AdQuat ed = ad_q_eul(qd, i);
    ad_q_set_eul(qd, i, ad_quat_add(ed, ad_quat_scale(e, -ad_quat_dot(e, ed))));
  }
}

static AdVec3 body_omega(const double q[21], const double qd[21], int i)
{
  return ad_quat_omega_body(ad_q_eul(q, i), ad_q_eul(qd, i));
}

static void test_kinetic_energy(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 21;
  static double M[21 * 21];
  for (int n = 0; n < 20; n++) {
    double q[21], qd[21], Mv[21];
    normalised_state(&st, q, qd);
    ad_eom_mass_matrix(M, &m, q);
    ad_eom_mass_times(Mv, &m, q, qd);
    double e2 = 0, ref = 0;
    for (int r = 0; r < 21; r++) {
      double s = 0;
      for (int c = 0; c < 21; c++)
        s += M[r * 21 + c] * qd[c];
      AD_CHECK_ABS(Mv[r], s, 1e-14);
      e2 += 0.5 * qd[r] * s;
    }
    for (int i = 0; i < 3; i++) {
      const AdBodyParams *b = &m.body[i];
      AdVec3 v = ad_q_pos(qd, i), w = body_omega(q, qd, i);
      ref += 0.5 * b->mass * ad_v3_dot(v, v) +
             0.5 * (b->Jxx * w.x * w.x + b->Jyy * w.y * w.y + b->Jzz * w.z * w.z);
    }
    AD_CHECK_REL(e2, ref, 1e-13, 1e-12);
  }
}

static void test_quadratic_velocity(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 22;
  for (int n = 0; n < 20; n++) {
    double q[21], qd[21], fc[21], fw[21];
    normalised_state(&st, q, qd);
    ad_eom_quadratic_velocity(fc, &m, q, qd);
    ad_eom_weight(fw, &m);
    for (int i = 0; i < 3; i++) {
      const AdBodyParams *b = &m.body[i];
      AdQuat e = ad_q_eul(q, i);
      AdMat34 G = ad_quat_G(e);
      AdVec3 t = ad_v3_scale(ad_mat34_mul(&G, ad_q_eul(fc, i)), 0.5);
      AdVec3 w = body_omega(q, qd, i);
      AdVec3 Jw = ad_v3(b->Jxx * w.x, b->Jyy * w.y, b->Jzz * w.z);
      AdVec3 gyro = ad_v3_scale(ad_v3_cross(w, Jw), -1.0);
      AD_CHECK(ad_v3_norm(ad_v3_sub(t, gyro)) < 1e-13);
      /* eᵀ Fc = 2 ω'ᵀ J ω' (REFERENCE §0.2) */
      AD_CHECK_ABS(ad_quat_dot(e, ad_q_eul(fc, i)), 2 * ad_v3_dot(w, Jw), 1e-13);
      AD_CHECK(ad_v3_norm(ad_q_pos(fc, i)) == 0.0);
      AD_CHECK_ABS(fw[AD_Q_POS(i) + 2], -9.81 * b->mass, 1e-15);
      AD_CHECK(fw[AD_Q_POS(i)] == 0.0 && ad_quat_norm(ad_q_eul(fw, i)) == 0.0);
    }
  }
}

/* Power of the joint torques: each component times the relative angular
 * velocity about its axis (ground vectors), with the action/reaction pairs
 * of DESIGN §3, must equal (R T) · q̇. */
static void test_torque_power(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 23;
  for (int n = 0; n < 20; n++) {
    double q[21], qd[21], T[7], RT[21], R[21 * 7];
    normalised_state(&st, q, qd);
    for (int k = 0; k < 7; k++)
      T[k] = truth_rand(&st, -5, 5);
    ad_eom_torque_force(RT, &m, q, T);
    ad_eom_torque_matrix(R, &m, q);
    double p = 0;
    for (int r = 0; r < 21; r++) {
      double s = 0;
      for (int c = 0; c < 7; c++)
        s += R[r * 7 + c] * T[c];
      AD_CHECK_ABS(RT[r], s, 1e-13);
      p += RT[r] * qd[r];
    }
    AdMat3 A[3];
    AdVec3 w[3];
    for (int i = 0; i < 3; i++) {
      A[i] = ad_quat_to_rot(ad_q_eul(q, i));
      w[i] = ad_m3_mul_v(A[i], body_omega(q, qd, i));
    }
    AdVec3 g12 = ad_m3_mul_v(A[0], m.g12), f22 = ad_m3_mul_v(A[1], m.f22);
    AdVec3 g23 = ad_m3_mul_v(A[1], m.g23), h23 = ad_m3_mul_v(A[1], m.h23);
    AdVec3 T10 = ad_m3_mul_v(A[0], ad_v3(T[0], T[1], T[2]));
    double ref = ad_v3_dot(T10, w[0]) + T[3] * ad_v3_dot(g12, ad_v3_sub(w[0], w[1])) +
                 T[4] * ad_v3_dot(f22, ad_v3_sub(w[1], w[0])) +
                 T[5] * ad_v3_dot(g23, ad_v3_sub(w[1], w[2])) +
                 T[6] * ad_v3_dot(h23, ad_v3_sub(w[1], w[2]));
    AD_CHECK_REL(p, ref, 1e-12, 1e-12);
  }
}

int main(void)
{
  AD_TEST_RUN(test_kinetic_energy);
  AD_TEST_RUN(test_quadratic_velocity);
  AD_TEST_RUN(test_torque_power);
  return ad_test_finish();
}
