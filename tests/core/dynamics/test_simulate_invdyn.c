/* test_simulate_invdyn.c — simulator ↔ inverse dynamics (eq. 30):
 *  - round trip: simulate with a known torque history, feed every sample's
 *    q, q̇, q̈ to eq. 30 (dense and fast solvers), recover the torques;
 *  - computed torque: the torques eq. 30 gives for a known motion (forward
 *    kinematics of a virtual-lab motion), fed open-loop to the simulator,
 *    reproduce that motion (joint angles within the stated tolerance) —
 *    this checks the simulator's integration and both directions of the
 *    dynamics against the analytic trajectory.
 */
#include "ad_test.h"

#include "armdyn/forward_kinematics.h"
#include "armdyn/invdyn.h"
#include "armdyn/motions.h"
#include "armdyn/simulate.h"

#include <stdlib.h>

#define DEG (AD_PI / 180.0)

static AdStatus known_torques(void *user, double t, const double q[21], const double qd[21], double T[7])
{
  (void)user;
  (void)q;
  (void)qd;
  /* Roughly holding the arm up (shoulder, elbow) plus smooth variation. */
  static const double base[7] = {0.0, -3.0, 0.0, 0.8, 0.0, 0.0, 0.0};
  static const double amp[7] = {0.6, 1.0, 0.5, 0.5, 0.05, 0.03, 0.02};
  for (int j = 0; j < 7; j++)
    T[j] = base[j] + amp[j] * sin((1.5 + 0.4 * j) * t + 0.7 * j);
  return AD_OK;
}

static void test_round_trip(void)
{
  AdModel m;
  ad_model_paper(&m);
  AdJointState js;
  memset(&js, 0, sizeof js);
  js.angle[AD_JA_SHOULDER_FLEXION] = 50 * DEG;
  js.angle[AD_JA_ELBOW_FLEXION] = 70 * DEG;
  js.angle[AD_JA_PRONATION] = 30 * DEG;
  js.rate[AD_JA_SHOULDER_ABDUCTION] = 0.5;
  AdFkResult r;
  AD_CHECK(ad_fk_solve(&m, &js, &r, NULL) == AD_OK);
  enum { N = 61 };
  AdSimSample *out = malloc(N * sizeof *out);
  AdSimOptions o = ad_sim_default_options();
  o.torque = known_torques;
  AdError err;
  ad_error_clear(&err);
  AD_CHECK_MSG(ad_sim_run(&m, &o, 0.0, r.q, r.qd, 60.0, N, out, NULL, &err) == AD_OK, "%s", err.message);
  double worst[2] = {0, 0}, worst_l = 0.0;
  AdInvdynWork w;
  for (int s = 0; s < N; s++) {
    for (int solver = 0; solver < 2; solver++) {
      AdInvdynResult id;
      AD_CHECK(ad_invdyn_frame(&id, &m, &w, (AdInvdynSolver)solver, out[s].q, out[s].qd, out[s].qdd,
                               NULL) == AD_OK);
      for (int j = 0; j < 7; j++)
        worst[solver] = fmax(worst[solver], fabs(id.torque[j] - out[s].torque[j]));
      /* The multipliers are the same λ (eq. 29 and eq. 30 share it). */
      for (int k = 0; k < 11; k++)
        worst_l = fmax(worst_l, fabs(id.lambda[k] - out[s].lambda[k]) / fmax(1.0, fabs(out[s].lambda[k])));
    }
  }
  printf("  round trip, 1 s at 60 Hz: max |T_eq30 − T_applied| %.2e N·m (fast), %.2e N·m (dense); λ %.2e\n",
         worst[0], worst[1], worst_l);
  /* Torques of a few N·m; the sample states satisfy the constraints to
   * 1e-14, so the two equations agree to rounding: 1e-9 N·m. */
  AD_CHECK(worst[0] < 1e-9);
  AD_CHECK(worst[1] < 1e-9);
  AD_CHECK(worst_l < 1e-9);
  free(out);
}

typedef struct {
  const AdModel *m;
  const AdMotion *mo;
} Feedforward;

/* Open-loop torques of the analytic motion at time t (the state is ignored). */
static AdStatus feedforward(void *user, double t, const double q[21], const double qd[21], double T[7])
{
  (void)q;
  (void)qd;
  const Feedforward *ff = user;
  AdJointState js;
  AdFkResult r;
  AdInvdynResult id;
  AdStatus st = ad_motion_eval(ff->mo, t, &js, NULL);
  if (st == AD_OK)
    st = ad_fk_solve(ff->m, &js, &r, NULL);
  if (st == AD_OK)
    st = ad_invdyn_frame(&id, ff->m, NULL, AD_SOLVER_FAST, r.q, r.qd, r.qdd, NULL);
  if (st == AD_OK)
    memcpy(T, id.torque, sizeof id.torque);
  return st;
}

/* Simulates `seconds` of motion `mo` under its own open-loop torques with
 * RK4 step `step`; returns the largest joint-angle error (rad). */
static double track(const AdModel *m, const AdMotion *mo, double seconds, double step, const char *name)
{
  Feedforward ff = {m, mo};
  AdJointState js;
  AdFkResult r;
  AD_CHECK(ad_motion_eval(mo, 0.0, &js, NULL) == AD_OK);
  AD_CHECK(ad_fk_solve(m, &js, &r, NULL) == AD_OK);
  size_t n = (size_t)(seconds * 50.0) + 1;
  AdSimSample *out = malloc(n * sizeof *out);
  AdSimOptions o = ad_sim_default_options();
  o.step = step;
  o.torque = feedforward;
  o.user = &ff;
  AdError err;
  ad_error_clear(&err);
  AD_CHECK_MSG(ad_sim_run(m, &o, 0.0, r.q, r.qd, 50.0, n, out, NULL, &err) == AD_OK, "%s", err.message);
  double worst = 0.0, peak_t = 0.0, worst_qdd = 0.0;
  for (size_t s = 0; s < n; s++) {
    double ang[7];
    AD_CHECK(ad_motion_eval(mo, out[s].t, &js, NULL) == AD_OK);
    AD_CHECK(ad_fk_angles_from_q(out[s].q, m->alpha, ang, NULL, NULL) == AD_OK);
    for (int j = 0; j < 7; j++) {
      double d = fabs(remainder(ang[j] - js.angle[j], 2 * AD_PI));
      if (d > worst) {
        worst = d;
        peak_t = out[s].t;
      }
    }
    AD_CHECK(ad_fk_solve(m, &js, &r, NULL) == AD_OK);
    for (int i = 0; i < AD_NQ; i++)
      worst_qdd = fmax(worst_qdd, fabs(out[s].qdd[i] - r.qdd[i]));
  }
  printf("  %s, open-loop computed torques, %.1f s, step %.2g s: max joint-angle error %.2e rad "
         "(at %.2f s), max |q̈ error| %.2e\n", name, seconds, step, worst, peak_t, worst_qdd);
  free(out);
  return worst;
}

static void test_computed_torque(void)
{
  AdModel m;
  ad_model_paper(&m);
  AdMotion mo;
  /* A random 3D motion, 0.6 s. Open loop, any error grows about 3× per
   * 0.1 s (the passive chain is unstable), so the test stays short. */
  AD_CHECK(ad_motion_random(&mo, 7, 10.0, NULL) == AD_OK);
  double e1 = track(&m, &mo, 0.6, 2e-3, "random motion");
  double e2 = track(&m, &mo, 0.6, 1e-3, "random motion");
  AD_CHECK(e2 < 1e-6);
  /* Fourth order: halving the step divides the error by ≈ 16. */
  AD_CHECK_MSG(e1 / e2 > 10.0 && e1 / e2 < 25.0, "error ratio %.2f", e1 / e2);
  /* The paper's lift-and-lower up to the start of the hold at the top
   * (1.6 s; the top pose, forearm vertical above the elbow, is an inverted
   * pendulum, where open-loop errors grow fastest). */
  AD_CHECK(ad_motion_lift(&mo, m.alpha, 4.0, NULL) == AD_OK);
  AD_CHECK(track(&m, &mo, 1.6, 1e-3, "lift-and-lower") < 1e-6);
}

int main(void)
{
  AD_TEST_RUN(test_round_trip);
  AD_TEST_RUN(test_computed_torque);
  return ad_test_finish();
}
