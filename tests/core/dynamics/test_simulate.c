/* test_simulate.c — the forward-dynamics simulator against independent
 * truth:
 *  - a planar triple pendulum (α = 90°, sagittal plane) integrated here from
 *    its own Lagrange equations in 3 absolute angles: the 21-coordinate
 *    simulation must follow it;
 *  - energy: kinetic energy conserved with no gravity and no torque, total
 *    energy with gravity, and the work of the torques (∫ (R T)·q̇ dt) equal
 *    to the change of energy;
 *  - constraint drift and bad input.
 * (The round trip through eq. 30 lives in test_simulate_invdyn.c.)
 */
#include "ad_test.h"

#include "armdyn/eom.h"
#include "armdyn/forward_kinematics.h"
#include "armdyn/simulate.h"

#include <stdlib.h>

#define DEG (AD_PI / 180.0)

/* --- the planar triple pendulum, written from scratch ------------------ */
/* Absolute angles θ_i of each segment's distal direction from straight
 * down, positive forward (towards +X). Segment i: mass m_i, CoM at c_i from
 * its proximal joint, length L_i, inertia I_i about the CoM (here Jyy).
 * M_jk = Σ_i m_i l_ij l_ik cos(θj − θk) + δ_jk I_j,
 * Σ_k M_jk θ̈_k + Σ_k (Σ_i m_i l_ij l_ik) sin(θj − θk) θ̇_k² + g Σ_i m_i l_ij sin θ_j = 0,
 * with l_ij = L_j (j < i), c_j (j = i), 0 (j > i). */
typedef struct { double m[3], c[3], L[3], I[3], g; } Planar;

static void planar_accel(const Planar *p, const double th[3], const double thd[3], double thdd[3])
{
  double M[3][3], rhs[3];
  for (int j = 0; j < 3; j++) {
    rhs[j] = 0.0;
    for (int k = 0; k < 3; k++) {
      double s = 0.0;
      for (int i = 0; i < 3; i++) {
        double lj = j < i ? p->L[j] : (j == i ? p->c[j] : 0.0);
        double lk = k < i ? p->L[k] : (k == i ? p->c[k] : 0.0);
        s += p->m[i] * lj * lk;
      }
      M[j][k] = s * cos(th[j] - th[k]) + (j == k ? p->I[j] : 0.0);
      rhs[j] -= s * sin(th[j] - th[k]) * thd[k] * thd[k];
    }
    for (int i = 0; i < 3; i++) {
      double lj = j < i ? p->L[j] : (j == i ? p->c[j] : 0.0);
      rhs[j] -= p->g * p->m[i] * lj * sin(th[j]);
    }
  }
  /* Gaussian elimination on the 3×3 (symmetric positive definite). */
  for (int c = 0; c < 3; c++)
    for (int r = c + 1; r < 3; r++) {
      double f = M[r][c] / M[c][c];
      for (int k = c; k < 3; k++)
        M[r][k] -= f * M[c][k];
      rhs[r] -= f * rhs[c];
    }
  for (int r = 2; r >= 0; r--) {
    double s = rhs[r];
    for (int k = r + 1; k < 3; k++)
      s -= M[r][k] * thdd[k];
    thdd[r] = s / M[r][r];
  }
}

static void planar_rk4(const Planar *p, double th[3], double thd[3], double h)
{
  double k1[3], k2[3], k3[3], k4[3], a[3], b[3];
  planar_accel(p, th, thd, k1);
  for (int i = 0; i < 3; i++) { a[i] = th[i] + 0.5 * h * thd[i]; b[i] = thd[i] + 0.5 * h * k1[i]; }
  double v2[3] = {b[0], b[1], b[2]};
  planar_accel(p, a, b, k2);
  for (int i = 0; i < 3; i++) { a[i] = th[i] + 0.5 * h * v2[i]; b[i] = thd[i] + 0.5 * h * k2[i]; }
  double v3[3] = {b[0], b[1], b[2]};
  planar_accel(p, a, b, k3);
  for (int i = 0; i < 3; i++) { a[i] = th[i] + h * v3[i]; b[i] = thd[i] + h * k3[i]; }
  double v4[3] = {b[0], b[1], b[2]};
  planar_accel(p, a, b, k4);
  for (int i = 0; i < 3; i++) {
    th[i] += h / 6.0 * (thd[i] + 2 * v2[i] + 2 * v3[i] + v4[i]);
    thd[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
}

/* Initial consistent state from joint angles and rates. */
static void initial_state(const AdModel *m, const double ang[7], const double rate[7], double q[21],
                          double qd[21])
{
  AdJointState js;
  memset(&js, 0, sizeof js);
  memcpy(js.angle, ang, sizeof js.angle);
  memcpy(js.rate, rate, sizeof js.rate);
  AdFkResult r;
  AD_CHECK(ad_fk_solve(m, &js, &r, NULL) == AD_OK);
  memcpy(q, r.q, sizeof r.q);
  memcpy(qd, r.qd, sizeof r.qd);
}

static void test_planar_pendulum(void)
{
  AdModel m;
  ad_model_paper(&m);
  m.alpha = AD_PI / 2; /* no carrying angle: the chain stays in the sagittal plane */
  m.cos_alpha = cos(m.alpha);
  AD_CHECK(ad_model_validate(&m, NULL) == AD_OK);
  Planar p;
  for (int i = 0; i < 3; i++) {
    p.m[i] = m.body[i].mass;
    p.c[i] = m.body[i].a;
    p.L[i] = m.body[i].a + m.body[i].b;
    p.I[i] = m.body[i].Jyy;
  }
  p.g = 9.81;
  /* Released from horizontal-forward with some elbow and wrist speed. */
  double th[3] = {90 * DEG, 90 * DEG, 90 * DEG}, thd[3] = {0.0, 1.0, -2.0};
  double ang[7] = {90 * DEG, 0, 0, 0, 0, 0, 0}, rate[7] = {0, 0, 0, 1.0, 0, -3.0, 0};
  double q[21], qd[21];
  initial_state(&m, ang, rate, q, qd);

  enum { N = 101 };
  static AdSimSample out[N];
  AdSimOptions o = ad_sim_default_options();
  o.step = 1e-3;
  size_t done = 0;
  AdError err;
  ad_error_clear(&err);
  AD_CHECK_MSG(ad_sim_run(&m, &o, 0.0, q, qd, 200.0, N, out, &done, &err) == AD_OK, "%s", err.message);
  AD_CHECK(done == N);
  double worst = 0.0, worst_plane = 0.0, worst_drift = 0.0;
  for (int s = 0; s < N; s++) {
    if (s > 0)
      for (int k = 0; k < 20; k++)
        planar_rk4(&p, th, thd, 2.5e-4);
    double a[7];
    AD_CHECK(ad_fk_angles_from_q(out[s].q, m.alpha, a, NULL, NULL) == AD_OK);
    double want[3] = {th[0], th[1] - th[0], th[2] - th[1]};
    double got[3] = {a[AD_JA_SHOULDER_FLEXION], a[AD_JA_ELBOW_FLEXION], a[AD_JA_WRIST_FLEXION]};
    for (int k = 0; k < 3; k++)
      worst = fmax(worst, fabs(remainder(got[k] - want[k], 2 * AD_PI)));
    worst_plane = fmax(worst_plane, fmax(fabs(a[AD_JA_SHOULDER_ABDUCTION]), fabs(a[AD_JA_PRONATION])));
    for (int b = 0; b < 3; b++)
      worst_plane = fmax(worst_plane, fabs(out[s].q[AD_Q_POS(b) + 1]));
    worst_drift = fmax(worst_drift, fmax(out[s].drift_pos, out[s].drift_vel));
  }
  printf("  planar triple pendulum, 0.5 s: max joint-angle difference %.2e rad, out of plane %.2e, drift %.2e\n",
         worst, worst_plane, worst_drift);
  /* RK4 at 1 ms: 1.9e-7 rad measured (1.2e-8 at 0.5 ms). */
  AD_CHECK(worst < 1e-6);
  AD_CHECK(worst_plane < 1e-12);
  AD_CHECK(worst_drift < 1e-12);
  /* It really moved: the falling arm has swung well below horizontal. */
  AD_CHECK(th[0] < 60 * DEG);
}

/* Torques for the energy tests: smooth in time, independent of the state. */
static AdStatus sine_torques(void *user, double t, const double q[21], const double qd[21], double T[7])
{
  (void)user;
  (void)q;
  (void)qd;
  for (int j = 0; j < 7; j++)
    T[j] = (j < 3 ? 0.5 : (j < 4 ? 0.2 : (j < 5 ? 0.01 : 0.003))) * sin((2.0 + 0.5 * j) * t + j);
  return AD_OK;
}

static double power(const AdModel *m, const AdSimSample *s)
{
  double f[AD_NQ], p = 0.0;
  ad_eom_torque_force(f, m, s->q, s->torque);
  for (int i = 0; i < AD_NQ; i++)
    p += f[i] * s->qd[i];
  return p;
}

static void test_energy(void)
{
  AdModel m;
  ad_model_paper(&m);
  double ang[7] = {40 * DEG, 20 * DEG, 10 * DEG, 60 * DEG, 30 * DEG, 10 * DEG, 5 * DEG};
  double rate[7] = {0.5, -0.4, 0.7, 1.0, -1.5, 1.2, -0.5};
  double q[21], qd[21];
  initial_state(&m, ang, rate, q, qd);
  /* 1 s at 200 Hz, RK4 step 1 ms. */
  enum { N = 201 };
  const double rate_hz = 200.0;
  AdSimSample *out = malloc(N * sizeof *out);
  AdSimOptions o = ad_sim_default_options();
  o.step = 1e-3;

  /* 1. No gravity, no torque: kinetic energy is conserved. */
  AdModel m0 = m;
  m0.gravity = ad_v3(0, 0, 0);
  AD_CHECK(ad_sim_run(&m0, &o, 0.0, q, qd, rate_hz, N, out, NULL, NULL) == AD_OK);
  double ke0 = out[0].kinetic, worst = 0.0, drift = 0.0;
  for (int s = 0; s < N; s++) {
    worst = fmax(worst, fabs(out[s].kinetic - ke0));
    drift = fmax(drift, fmax(out[s].drift_pos, out[s].drift_vel));
  }
  printf("  no gravity, 1 s: kinetic energy %.6f J, max change %.2e J (rel %.2e), drift %.2e\n", ke0,
         worst, worst / ke0, drift);
  AD_CHECK(ke0 > 0.1);
  AD_CHECK(worst / ke0 < 1e-7);
  AD_CHECK(drift < 1e-12);

  /* 2. Gravity, no torque: kinetic + potential is conserved. */
  AD_CHECK(ad_sim_run(&m, &o, 0.0, q, qd, rate_hz, N, out, NULL, NULL) == AD_OK);
  double e0 = out[0].kinetic + out[0].potential, swing = 0.0;
  worst = 0.0;
  for (int s = 0; s < N; s++) {
    worst = fmax(worst, fabs(out[s].kinetic + out[s].potential - e0));
    swing = fmax(swing, fabs(out[s].kinetic - out[0].kinetic));
  }
  printf("  gravity, 1 s: total energy max change %.2e J while kinetic energy varies by %.3f J\n", worst,
         swing);
  AD_CHECK(swing > 0.5);
  AD_CHECK(worst < 1e-6 * swing); /* 2.6e-7 measured at 1 ms */

  /* 3. Gravity and torques: ΔE = ∫ (R T)·q̇ dt (Simpson on 200 intervals). */
  o.torque = sine_torques;
  AD_CHECK(ad_sim_run(&m, &o, 0.0, q, qd, rate_hz, N, out, NULL, NULL) == AD_OK);
  double work = 0.0;
  for (int s = 0; s < N; s++) {
    double wgt = (s == 0 || s == N - 1) ? 1.0 : (s % 2 ? 4.0 : 2.0);
    work += wgt * power(&m, &out[s]);
  }
  work *= 1.0 / rate_hz / 3.0;
  double de = out[N - 1].kinetic + out[N - 1].potential - e0;
  printf("  torques, 1 s: energy change %.6f J, work of the torques %.6f J\n", de, work);
  AD_CHECK(fabs(work) > 0.05);
  /* Limited by Simpson's rule on the 200 Hz power samples (≈ 5e-6 relative). */
  AD_CHECK_ABS(de, work, 2e-5 * fabs(work));
  free(out);
}

static void test_torque_table(void)
{
  AdModel m;
  ad_model_paper(&m);
  double zero[7] = {0};
  double q[21], qd[21];
  initial_state(&m, zero, zero, q, qd);
  /* A constant table equal to the callback: same trajectory. */
  double table[3 * 7];
  for (int k = 0; k < 3; k++)
    for (int j = 0; j < 7; j++)
      table[k * 7 + j] = 0.3 * (j + 1) * (j % 2 ? -1 : 1);
  AdSimSample a[21], b[21];
  AdSimOptions o = ad_sim_default_options();
  o.torque_table = table;
  o.n_table = 3;
  o.table_rate_hz = 5.0;
  AD_CHECK(ad_sim_run(&m, &o, 0.0, q, qd, 50.0, 21, a, NULL, NULL) == AD_OK);
  for (int j = 0; j < 7; j++)
    AD_CHECK(a[20].torque[j] == table[j]);
  /* Hanging at rest with no torque: stays at rest (an equilibrium). */
  o = ad_sim_default_options();
  AD_CHECK(ad_sim_run(&m, &o, 0.0, q, qd, 50.0, 21, b, NULL, NULL) == AD_OK);
  double moved = 0.0;
  for (int i = 0; i < 21; i++)
    moved = fmax(moved, fabs(b[20].q[i] - q[i]));
  /* The rest pose is not exactly an equilibrium: the forearm hangs at the
   * carrying angle, so it swings a little towards the vertical. */
  AD_CHECK(moved < 0.05);
  AD_CHECK(fabs(b[20].t - 0.4) < 1e-12);

  /* Far from the ground origin the projection still converges (its
   * tolerance follows the rounding of the coordinates). */
  AdModel far = m;
  far.shoulder_centre = ad_v3(300.0, -150.0, 80.0);
  initial_state(&far, zero, zero, q, qd);
  AdError err;
  ad_error_clear(&err);
  AD_CHECK_MSG(ad_sim_run(&far, &o, 0.0, q, qd, 50.0, 21, b, NULL, &err) == AD_OK, "%s", err.message);
  AD_CHECK(b[20].drift_pos < 1e-11);
  double moved_far = 0.0;
  for (int i = 0; i < 21; i++)
    moved_far = fmax(moved_far, fabs((b[20].q[i] - q[i])));
  AD_CHECK_ABS(moved_far, moved, 1e-8);
}

/* The Schur-complement solve (used by the integrator) against the dense
 * 35×35 LU, at random states and torques, also with Euler parameters off
 * unit length (as inside an RK4 stage). */
static void test_schur_vs_dense(void)
{
  AdModel m;
  ad_model_paper(&m);
  unsigned long st = 99;
  double worst_a = 0.0, worst_l = 0.0;
  for (int trial = 0; trial < 100; trial++) {
    AdJointState js;
    for (int j = 0; j < 7; j++) {
      st = st * 6364136223846793005UL + 1442695040888963407UL;
      double u = (double)(st >> 11) / 9007199254740992.0;
      js.angle[j] = -1.2 + 2.4 * u;
      js.rate[j] = -4.0 + 8.0 * u * u;
      js.accel[j] = 0.0;
    }
    AdFkResult r;
    AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
    if (trial % 2)
      for (int k = 0; k < 4; k++)
        r.q[AD_Q_EUL(trial % 3) + k] *= 1.0 + 1e-3;
    double T[7];
    for (int j = 0; j < 7; j++)
      T[j] = sin(1.0 + trial + 2.0 * j);
    double a1[21], a2[21], l1[14], l2[14], rc;
    AD_CHECK(ad_sim_accelerations(a1, l1, &rc, &m, r.q, r.qd, T) == AD_OK);
    AD_CHECK(ad_sim_accelerations_schur(a2, l2, &m, r.q, r.qd, T) == AD_OK);
    AD_CHECK(rc > 0.0);
    double sa = 1.0, sl = 1.0;
    for (int i = 0; i < 21; i++)
      sa = fmax(sa, fabs(a1[i]));
    for (int i = 0; i < 14; i++)
      sl = fmax(sl, fabs(l1[i]));
    for (int i = 0; i < 21; i++)
      worst_a = fmax(worst_a, fabs(a1[i] - a2[i]) / sa);
    for (int i = 0; i < 14; i++)
      worst_l = fmax(worst_l, fabs(l1[i] - l2[i]) / sl);
  }
  printf("  Schur complement vs dense LU: q̈ %.2e, λ %.2e (relative to the largest entry)\n", worst_a,
         worst_l);
  AD_CHECK(worst_a < 1e-11);
  AD_CHECK(worst_l < 1e-11);
}

static AdStatus nan_torques(void *user, double t, const double q[21], const double qd[21], double T[7])
{
  (void)user;
  (void)q;
  (void)qd;
  for (int j = 0; j < 7; j++)
    T[j] = t > 0.053 ? (double)NAN : 0.0;
  return AD_OK;
}

static void test_bad_input(void)
{
  AdModel m;
  ad_model_paper(&m);
  double zero[7] = {0};
  double q[21], qd[21];
  initial_state(&m, zero, zero, q, qd);
  AdSimSample out[20];
  AdSimOptions o = ad_sim_default_options();
  AdError err;
  size_t done = 99;
  o.step = 0.0;
  AD_CHECK(ad_sim_run(&m, &o, 0.0, q, qd, 100.0, 20, out, &done, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(done == 0);
  o = ad_sim_default_options();
  AD_CHECK(ad_sim_run(&m, &o, 0.0, q, qd, -1.0, 20, out, NULL, &err) == AD_ERR_BAD_INPUT);
  double qbad[21];
  memcpy(qbad, q, sizeof q);
  qbad[0] += 0.01; /* the arm's CoM 1 cm off its shoulder */
  AD_CHECK(ad_sim_run(&m, &o, 0.0, qbad, qd, 100.0, 20, out, NULL, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "constraints") != NULL, "%s", err.message);
  qbad[0] = NAN;
  AD_CHECK(ad_sim_run(&m, &o, 0.0, qbad, qd, 100.0, 20, out, NULL, &err) == AD_ERR_BAD_INPUT);
  o.torque = nan_torques;
  AD_CHECK(ad_sim_run(&m, &o, 0.0, q, qd, 100.0, 20, out, &done, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "t = 0.05") != NULL, "%s", err.message);
  AD_CHECK(done == 6); /* samples 0 … 0.05 s */
}

int main(void)
{
  AD_TEST_RUN(test_schur_vs_dense);
  AD_TEST_RUN(test_planar_pendulum);
  AD_TEST_RUN(test_energy);
  AD_TEST_RUN(test_torque_table);
  AD_TEST_RUN(test_bad_input);
  return ad_test_finish();
}
