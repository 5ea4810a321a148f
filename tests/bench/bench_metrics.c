/* bench_metrics.c — the metrics of a 10 s, 60 Hz trial (DESIGN §6: the
 * whole analysis ≤ 2 ms, metrics included): trial metrics (phases, peaks,
 * RMS, powers, work, SPARC per phase and for the whole trial), the
 * workspace (Qhull hull, reach, planes), and the car-control check
 * (posture + demand per control). Not a test: prints process CPU time per
 * call (median of repeats), robust to a shared machine.
 *
 * The trial: forward kinematics of a joint motion (5 minimum-jerk reaches
 * out and back with short holds: 10 phases), its clinical moments by eq. 30.
 */
#include "armdyn/controls.h"
#include "armdyn/forward_kinematics.h"
#include "armdyn/invdyn.h"
#include "armdyn/joint_moments.h"
#include "armdyn/metrics.h"
#include "armdyn/workspace.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define DEG (AD_PI / 180.0)

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

enum { REPEATS = 41 };

static double median(double *v)
{
  qsort(v, REPEATS, sizeof *v, cmp);
  return v[REPEATS / 2];
}

int main(void)
{
  AdModel m;
  ad_model_paper(&m);
  size_t n = 600;
  double fs = 60;
  double *t = malloc(sizeof(double) * n), *ang = malloc(sizeof(double) * n * 7);
  double *rate = malloc(sizeof(double) * n * 7), *mom = malloc(sizeof(double) * n * 7);
  double *tor = malloc(sizeof(double) * n * 7), *speed = malloc(sizeof(double) * n);
  AdVec3 *hand = malloc(sizeof(AdVec3) * n);
  unsigned char *valid = malloc(n);
  AdInvdynWork w;
  for (size_t i = 0; i < n; i++) {
    t[i] = (double)i / fs;
    /* Reach 0.8 s, hold 0.2 s, back 0.8 s, rest 0.2 s (minimum jerk). */
    double u = fmod(t[i], 2.0), T = 0.8, tau, sgn = 1, s0 = 0;
    if (u < 0.8)
      tau = u / T;
    else if (u < 1.0)
      tau = 1, s0 = 0;
    else if (u < 1.8)
      tau = (u - 1.0) / T, sgn = -1, s0 = 1;
    else
      tau = 0, s0 = 0, sgn = 1;
    if (u >= 0.8 && u < 1.0)
      tau = 1;
    double s = s0 + sgn * tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
    double sd = (tau > 0 && tau < 1) ? sgn * 30 * tau * tau * (1 - tau) * (1 - tau) / T : 0;
    double sdd = (tau > 0 && tau < 1) ? sgn * 60 * tau * (1 - tau) * (1 - 2 * tau) / (T * T) : 0;
    AdJointState js;
    memset(&js, 0, sizeof js);
    static const double c[7] = {10, 10, 0, 80, 70, 0, 0}, a[7] = {70, 20, 15, -60, 20, 15, 10};
    for (int j = 0; j < 7; j++) {
      js.angle[j] = (c[j] + a[j] * s) * DEG;
      js.rate[j] = a[j] * sd * DEG;
      js.accel[j] = a[j] * sdd * DEG;
    }
    AdFkResult fk;
    ad_fk_solve(&m, &js, &fk, NULL);
    AdInvdynResult r;
    ad_invdyn_frame(&r, &m, &w, AD_SOLVER_FAST, fk.q, fk.qd, fk.qdd, NULL);
    AdJointMoments jm;
    ad_joint_moments(&jm, &m, fk.q, &r);
    double v[7] = {jm.shoulder_flexion, jm.shoulder_abduction, jm.shoulder_int_rotation,
                   jm.elbow_flexion,    jm.elbow_pronation,    jm.wrist_flexion,
                   jm.wrist_radial_dev};
    memcpy(mom + 7 * i, v, sizeof v);
    memcpy(tor + 7 * i, r.torque, sizeof r.torque);
    memcpy(ang + 7 * i, js.angle, sizeof js.angle);
    memcpy(rate + 7 * i, js.rate, sizeof js.rate);
    hand[i] = fk.point[AD_FK_HAND_END];
    speed[i] = ad_v3_norm(fk.point_vel[AD_FK_HAND_END]);
    valid[i] = 1;
  }
  AdMetricsInput in = {n, t, valid, ang, NULL, mom, tor, hand, speed, m.shoulder_centre};
  AdMetricsOptions mo = ad_metrics_default_options();
  AdTrialMetrics tm;
  AdWorkspaceMetrics wm;
  double tt[REPEATS], tw[REPEATS], tc[REPEATS];
  AdControl ctl[8];
  memset(ctl, 0, sizeof ctl);
  for (int k = 0; k < 8; k++) {
    ctl[k].pos_m = ad_v3(0.3 + 0.02 * k, -0.1 + 0.05 * k, -0.25);
    ctl[k].force_N = ad_v3(10, 0, -5);
  }
  AdControlOptions co = ad_control_default_options();
  AdCapacity cap;
  ad_capacity_clear(&cap);
  ad_capacity_add(&cap, mom, valid, n);
  for (int r = 0; r < REPEATS; r++) {
    double t0 = now();
    ad_metrics_trial(&tm, &in, &mo, NULL);
    double t1 = now();
    AdWorkspaceTrial wt = {hand, valid, n, m.shoulder_centre};
    AdHull *h = NULL;
    ad_workspace_metrics(&wm, &h, &wt, 1, NULL);
    double t2 = now();
    AdControlDemand d;
    for (int k = 0; k < 8; k++)
      ad_control_evaluate(&d, &m, &ctl[k], &co, h, &cap, NULL, AD_SEX_MALE, 40, NULL);
    double t3 = now();
    ad_hull_free(h);
    tt[r] = t1 - t0;
    tw[r] = t2 - t1;
    tc[r] = (t3 - t2) / 8;
  }
  double a = median(tt), b = median(tw), c = median(tc);
  printf("metrics of a 10 s, 60 Hz trial (%zu frames, %zu phases), median of %d runs, CPU time:\n",
         n, tm.n_phases, REPEATS);
  printf("  trial metrics (phases, peaks, RMS, powers, work, SPARC) %8.3f ms\n", 1e3 * a);
  printf("  workspace (Qhull hull of %zu points, reach, 3 planes)    %8.3f ms\n", wm.n_points,
         1e3 * b);
  printf("  metrics + workspace                                      %8.3f ms (goal <= 2 ms)\n",
         1e3 * (a + b));
  printf("  one car control (posture IK + static demand)             %8.3f ms\n", 1e3 * c);
  free(t);
  free(ang);
  free(rate);
  free(mom);
  free(tor);
  free(speed);
  free(hand);
  free(valid);
  return 0;
}
