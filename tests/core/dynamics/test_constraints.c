/* Constraints: Ψ vanishes on consistent kinematics built independently
 * (arm_truth.h), Ψq against central differences, γ against differences of
 * Ψq q̇, and the squared elbow form of eq. 2–4 losing rank (DESIGN §3). */
#include "ad_test.h"
#include "arm_truth.h"
#include "armdyn/constraints.h"
#include "armdyn/eom.h"
#include "armdyn/linalg.h"

static void random_state(unsigned long *st, double q[21], double qd[21])
{
  for (int i = 0; i < 21; i++) {
    q[i] = truth_rand(st, -0.5, 0.5);
    qd[i] = truth_rand(st, -2, 2);
  }
}

static void test_consistent_kinematics(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 11;
  for (int n = 0; n < 30; n++) {
    double th[7], thd[7], thdd[7], q[21], qd[21], qdd[21];
    truth_random_joints(&st, th, thd, thdd);
    arm_truth(q, qd, qdd, &m, th, thd, thdd);
    double psi[14], psid[14], gam[14], jac[14 * 21];
    ad_constraints_eval(psi, &m, q, AD_ELBOW_DOT);
    ad_constraints_velocity(psid, &m, q, qd);
    ad_constraints_gamma(gam, &m, q, qd);
    ad_constraints_jacobian(jac, &m, q, AD_ELBOW_DOT);
    for (int r = 0; r < 14; r++) {
      double jv = 0, ja = 0;
      for (int c = 0; c < 21; c++) {
        jv += jac[r * 21 + c] * qd[c];
        ja += jac[r * 21 + c] * qdd[c];
      }
      AD_CHECK_MSG(fabs(psi[r]) < 1e-14, "row %d psi %g", r, psi[r]);
      AD_CHECK_MSG(fabs(psid[r]) < 1e-12 && fabs(jv) < 1e-12, "row %d", r);
      AD_CHECK_MSG(fabs(ja - gam[r]) < 1e-10 * (1 + fabs(gam[r])), "row %d: %g vs %g", r, ja, gam[r]);
    }
    double psq[14];
    ad_constraints_eval(psq, &m, q, AD_ELBOW_SQUARED);
    AD_CHECK(fabs(psq[AD_CONS_ELBOW_ANGLE]) < 1e-14);
  }
}

static void fd_jacobian_check(const AdModel *m, AdElbowForm form, const double q[21])
{
  double jac[14 * 21], qp[21], qm[21], pp[14], pm[14];
  ad_constraints_jacobian(jac, m, q, form);
  double h = 1e-6, worst = 0;
  for (int c = 0; c < 21; c++) {
    for (int i = 0; i < 21; i++)
      qp[i] = qm[i] = q[i];
    qp[c] += h;
    qm[c] -= h;
    ad_constraints_eval(pp, m, qp, form);
    ad_constraints_eval(pm, m, qm, form);
    for (int r = 0; r < 14; r++) {
      double fd = (pp[r] - pm[r]) / (2 * h);
      worst = fmax(worst, fabs(fd - jac[r * 21 + c]) / (1 + fabs(fd)));
    }
  }
  AD_CHECK_MSG(worst < 1e-8, "form %d: worst %g", (int)form, worst);
}

static void test_jacobian_fd(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 12;
  for (int n = 0; n < 20; n++) {
    double q[21], qd[21];
    random_state(&st, q, qd);
    fd_jacobian_check(&m, AD_ELBOW_DOT, q);
    fd_jacobian_check(&m, AD_ELBOW_SQUARED, q);
    /* Ψq q̇ from the velocity function equals the Jacobian product */
    double jac[14 * 21], psid[14];
    ad_constraints_jacobian(jac, &m, q, AD_ELBOW_DOT);
    ad_constraints_velocity(psid, &m, q, qd);
    for (int r = 0; r < 14; r++) {
      double s = 0;
      for (int c = 0; c < 21; c++)
        s += jac[r * 21 + c] * qd[c];
      AD_CHECK_ABS(psid[r], s, 1e-13);
    }
  }
}

/* γ = −(Ψq q̇)_q q̇: central difference of Ψq q̇ along q̇. */
static void test_gamma_fd(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 13;
  for (int n = 0; n < 20; n++) {
    double q[21], qd[21], qp[21], qm[21], vp[14], vm[14], gam[14];
    random_state(&st, q, qd);
    double h = 1e-6;
    for (int i = 0; i < 21; i++) {
      qp[i] = q[i] + h * qd[i];
      qm[i] = q[i] - h * qd[i];
    }
    ad_constraints_velocity(vp, &m, qp, qd);
    ad_constraints_velocity(vm, &m, qm, qd);
    ad_constraints_gamma(gam, &m, q, qd);
    for (int r = 0; r < 14; r++) {
      double fd = -(vp[r] - vm[r]) / (2 * h);
      AD_CHECK_MSG(fabs(fd - gam[r]) < 1e-7 * (1 + fabs(fd)), "row %d: %g vs %g", r, gam[r], fd);
    }
  }
}

/* The squared form equals eq. 2–4 evaluated literally (Rodrigues rotation
 * of f22 about u = f22 × g12 by α) for unit Euler parameters. */
static void test_squared_form_literal(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 14;
  for (int n = 0; n < 20; n++) {
    double q[21], qd[21];
    random_state(&st, q, qd);
    for (int i = 0; i < 3; i++) {
      AdQuat e = ad_q_eul(q, i);
      (void)ad_quat_normalize(&e);
      ad_q_set_eul(q, i, e);
    }
    AdVec3 g = ad_m3_mul_v(ad_quat_to_rot(ad_q_eul(q, 0)), m.g12);
    AdVec3 f = ad_m3_mul_v(ad_quat_to_rot(ad_q_eul(q, 1)), m.f22);
    AdVec3 u = ad_v3_unit(ad_v3_cross(f, g));
    double ca = cos(m.alpha), sa = sin(m.alpha);
    /* eq. 4: r = (I cos α + (1 − cos α) u uᵀ + sin α [u×]) f */
    AdVec3 r = ad_v3_add(ad_v3_add(ad_v3_scale(f, ca), ad_v3_scale(u, (1 - ca) * ad_v3_dot(u, f))),
                         ad_v3_scale(ad_v3_cross(u, f), sa));
    AdVec3 d = ad_v3_sub(r, g);
    double psi[14];
    ad_constraints_eval(psi, &m, q, AD_ELBOW_SQUARED);
    AD_CHECK_ABS(psi[AD_CONS_ELBOW_ANGLE], ad_v3_dot(d, d), 1e-12);
  }
}

/* Rank of [R Ψqᵀ] (eq. 30) on consistent kinematics: 21 with the dot form,
 * 20 with the squared form, whose Jacobian row vanishes there. */
static void test_rank(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 15;
  for (int n = 0; n < 10; n++) {
    double th[7], thd[7], thdd[7], q[21], qd[21], qdd[21];
    truth_random_joints(&st, th, thd, thdd);
    th[5] *= 0.5; /* stay away from wrist flexion ±90° (see test_invdyn) */
    arm_truth(q, qd, qdd, &m, th, thd, thdd);
    for (int form = 0; form < 2; form++) {
      double R[21 * 7], J[14 * 21], a[21 * 21], s[21];
      ad_eom_torque_matrix(R, &m, q);
      ad_constraints_jacobian(J, &m, q, (AdElbowForm)form);
      for (int r = 0; r < 21; r++) {
        for (int c = 0; c < 7; c++)
          a[r * 21 + c] = R[r * 7 + c];
        for (int c = 0; c < 14; c++)
          a[r * 21 + 7 + c] = J[c * 21 + r];
      }
      if (form == AD_ELBOW_SQUARED) {
        double rowsq = 0;
        for (int c = 0; c < 21; c++)
          rowsq += J[AD_CONS_ELBOW_ANGLE * 21 + c] * J[AD_CONS_ELBOW_ANGLE * 21 + c];
        AD_CHECK_MSG(sqrt(rowsq) < 1e-12, "squared-form row norm %g", sqrt(rowsq));
      }
      AD_CHECK(ad_la_svd(NULL, s, NULL, a, 21, 21) == AD_OK);
      double ratio = s[20] / s[0];
      if (form == AD_ELBOW_DOT)
        AD_CHECK_MSG(ratio > 1e-6, "dot form: smallest/largest singular value %g", ratio);
      else
        AD_CHECK_MSG(ratio < 1e-12 && s[19] / s[0] > 1e-6, "squared form: s20/s0 %g, s19/s0 %g",
                     ratio, s[19] / s[0]);
    }
  }
}

int main(void)
{
  AD_TEST_RUN(test_consistent_kinematics);
  AD_TEST_RUN(test_jacobian_fd);
  AD_TEST_RUN(test_gamma_fd);
  AD_TEST_RUN(test_squared_form_literal);
  AD_TEST_RUN(test_rank);
  return ad_test_finish();
}
