/* bench_simulate.c — time of the virtual lab's kinematic and dynamic
 * generators (not a test): forward kinematics per frame, one forward-
 * dynamics evaluation by the Schur complement and by the dense 35×35 LU,
 * and a simulated second of the arm at the default 1 ms RK4 step. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "armdyn/forward_kinematics.h"
#include "armdyn/motions.h"
#include "armdyn/simulate.h"

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts); /* CPU time: stable on a shared machine */
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(void)
{
  AdModel m;
  ad_model_paper(&m);
  AdMotion mo;
  if (ad_motion_random(&mo, 3, 10.0, NULL) != AD_OK)
    return 1;
  enum { N = 200000 };
  double sink = 0.0, t0 = now();
  for (int k = 0; k < N; k++) {
    AdJointState js;
    AdFkResult r;
    ad_motion_eval(&mo, 1e-4 * k, &js, NULL);
    ad_fk_solve(&m, &js, &r, NULL);
    sink += r.qdd[20];
  }
  double t_fk = (now() - t0) / N;

  AdJointState js;
  AdFkResult r;
  ad_motion_eval(&mo, 1.0, &js, NULL);
  ad_fk_solve(&m, &js, &r, NULL);
  double T[7] = {0.1, -2.0, 0.3, 0.5, 0.02, 0.01, 0.005}, qdd[21], lam[14], rc;
  enum { M = 20000 };
  t0 = now();
  for (int k = 0; k < M; k++) {
    ad_sim_accelerations_schur(qdd, lam, &m, r.q, r.qd, T);
    sink += qdd[3];
  }
  double t_schur = (now() - t0) / M;
  t0 = now();
  for (int k = 0; k < M; k++) {
    ad_sim_accelerations(qdd, lam, &rc, &m, r.q, r.qd, T);
    sink += qdd[3];
  }
  double t_dense = (now() - t0) / M;

  AdSimSample *out = malloc(101 * sizeof *out);
  AdSimOptions o = ad_sim_default_options();
  t0 = now();
  for (int k = 0; k < 5; k++)
    ad_sim_run(&m, &o, 0.0, r.q, r.qd, 100.0, 101, out, NULL, NULL);
  double t_sim = (now() - t0) / 5;
  sink += out[100].q[0];
  free(out);

  printf("motion + forward kinematics (q, q̇, q̈):   %8.3f µs per frame\n", 1e6 * t_fk);
  printf("forward dynamics, Schur complement:       %8.3f µs per evaluation\n", 1e6 * t_schur);
  printf("forward dynamics, dense 35×35 LU:         %8.3f µs per evaluation\n", 1e6 * t_dense);
  printf("simulation, RK4 1 ms + projection:        %8.2f ms per simulated second\n", 1e3 * t_sim);
  return sink == 12345.678 ? 1 : 0;
}
