/* test_power.c — joint powers against energy: for the arm in motion, the
 * sum of the joint powers (moment × angular velocity, metrics.h) equals
 * d/dt (kinetic + potential energy, computed here from the bodies'
 * velocities) along smooth joint motions — an identity independent of how
 * the powers are split; the humerus's ω' from the shoulder Cardan rates
 * equals forward kinematics' ω' for random states.
 */
#include "ad_test.h"

#include "armdyn/forward_kinematics.h"
#include "armdyn/invdyn.h"
#include "armdyn/joint_moments.h"
#include "armdyn/metrics.h"
#include "armdyn/rng.h"

#include <stdlib.h>

#define DEG (AD_PI / 180.0)

static void test_arm_omega(void)
{
  AdModel m;
  ad_model_paper(&m);
  AdRng rng;
  ad_rng_seed(&rng, 7);
  for (int k = 0; k < 50; k++) {
    AdJointState js;
    memset(&js, 0, sizeof js);
    for (int j = 0; j < 7; j++) {
      js.angle[j] = (ad_rng_uniform(&rng) - 0.5) * 2.0;
      js.rate[j] = ad_rng_gauss(&rng);
    }
    AdFkResult fk;
    AD_CHECK(ad_fk_solve(&m, &js, &fk, NULL) == AD_OK);
    AdVec3 w = ad_metrics_arm_omega(js.angle, js.rate);
    AD_CHECK_ABS(w.x, fk.omega[0].x, 1e-12);
    AD_CHECK_ABS(w.y, fk.omega[0].y, 1e-12);
    AD_CHECK_ABS(w.z, fk.omega[0].z, 1e-12);
  }
}

/* A smooth joint motion: angle_j = c_j + a_j sin(w_j t + p_j). */
static void motion(AdJointState *js, int kind, double t)
{
  static const double c[7] = {40, 15, 0, 70, 60, 0, 0};
  static const double a[3][7] = {{30, 10, 20, 40, 40, 30, 10},
                                 {60, 25, 30, 50, 60, 45, 15},
                                 {10, 5, 40, 20, 70, 20, 20}};
  for (int j = 0; j < 7; j++) {
    double w = 2.0 + 0.7 * j + kind, p = 0.5 * j, A = a[kind][j] * DEG;
    js->angle[j] = c[j] * DEG + A * sin(w * t + p);
    js->rate[j] = A * w * cos(w * t + p);
    js->accel[j] = -A * w * w * sin(w * t + p);
  }
}

/* Kinetic + potential energy of the arm at a forward-kinematics state. */
static double energy(const AdModel *m, const AdFkResult *fk)
{
  double e = 0;
  for (int b = 0; b < 3; b++) {
    const AdBodyParams *p = &m->body[b];
    AdVec3 v = ad_q_pos(fk->qd, b), w = fk->omega[b];
    e += 0.5 * p->mass * ad_v3_dot(v, v) +
         0.5 * (p->Jxx * w.x * w.x + p->Jyy * w.y * w.y + p->Jzz * w.z * w.z);
    e -= p->mass * ad_v3_dot(m->gravity, ad_q_pos(fk->q, b));
  }
  return e;
}

static void test_energy(void)
{
  AdModel m;
  ad_model_paper(&m);
  enum { N = 2001 };
  double fs = 1000;
  double *t = malloc(sizeof(double) * N), *ang = malloc(sizeof(double) * N * 7);
  double *mom = malloc(sizeof(double) * N * 7), *rate = malloc(sizeof(double) * N * 7);
  double *pw = malloc(sizeof(double) * N * AD_N_POWERS), *en = malloc(sizeof(double) * N);
  AdInvdynWork w;
  for (int kind = 0; kind < 3; kind++) {
    for (int i = 0; i < N; i++) {
      t[i] = i / fs;
      AdJointState js;
      motion(&js, kind, t[i]);
      AdFkResult fk;
      AD_CHECK(ad_fk_solve(&m, &js, &fk, NULL) == AD_OK);
      memcpy(ang + 7 * i, js.angle, sizeof js.angle);
      memcpy(rate + 7 * i, js.rate, sizeof js.rate);
      en[i] = energy(&m, &fk);
      AdInvdynResult r;
      AD_CHECK(ad_invdyn_frame(&r, &m, &w, AD_SOLVER_DENSE, fk.q, fk.qd, fk.qdd, NULL) == AD_OK);
      AdJointMoments jm;
      ad_joint_moments(&jm, &m, fk.q, &r);
      double v[7] = {jm.shoulder_flexion, jm.shoulder_abduction, jm.shoulder_int_rotation,
                     jm.elbow_flexion,    jm.elbow_pronation,    jm.wrist_flexion,
                     jm.wrist_radial_dev};
      memcpy(mom + 7 * i, v, sizeof v);
    }
    ad_metrics_joint_power(pw, mom, ang, rate, NULL, N);
    double worst = 0, top = 0;
    for (int i = 1; i + 1 < N; i++) {
      double sum = 0;
      for (int k = 0; k < AD_N_POWERS; k++)
        sum += pw[i * AD_N_POWERS + k];
      double dE = (en[i + 1] - en[i - 1]) / (t[i + 1] - t[i - 1]);
      worst = fmax(worst, fabs(sum - dE));
      top = fmax(top, fabs(dE));
    }
    printf("  motion %d: Σ joint power vs dE/dt over 2 s: max diff %.2e W (|dE/dt| up to %.2f W)\n",
           kind, worst, top);
    AD_CHECK(top > 0.5);
    AD_CHECK(worst < 1e-4 * top);
    /* The same with rates by differences (what stored series give). */
    ad_metrics_angle_rates(rate, t, ang, NULL, N);
    ad_metrics_joint_power(pw, mom, ang, rate, NULL, N);
    double worst2 = 0;
    for (int i = 1; i + 1 < N; i++) {
      double sum = 0;
      for (int k = 0; k < AD_N_POWERS; k++)
        sum += pw[i * AD_N_POWERS + k];
      worst2 = fmax(worst2, fabs(sum - (en[i + 1] - en[i - 1]) / (t[i + 1] - t[i - 1])));
    }
    AD_CHECK(worst2 < 1e-3 * top);
  }
  free(t);
  free(ang);
  free(mom);
  free(rate);
  free(pw);
  free(en);
}

int main(void)
{
  AD_TEST_RUN(test_arm_omega);
  AD_TEST_RUN(test_energy);
  return ad_test_finish();
}
