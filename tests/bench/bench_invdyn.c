/* bench_invdyn.c — time per frame of the inverse dynamics (assembly +
 * solve of eq. 30, T and λ): the dense 21×21 LAPACK reference, the fast
 * block-elimination solver, and, side by side, the per-body Newton–Euler
 * of the tests (a recursive-Newton–Euler-like pass over the same arm).
 * Not a test: prints µs/frame of process CPU time (DESIGN §6 goal: fast ≈
 * RNEA ≈ 0.6 µs).
 * Usage: bench-invdyn [repetitions of the 1000-frame set, default 200] */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "arm_truth.h"
#include "newton_euler.h"
#include "armdyn/invdyn.h"

#define NF 1000

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts); /* CPU time: robust to a shared machine */
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
  int reps = argc > 1 ? atoi(argv[1]) : 200;
  if (reps < 1)
    reps = 1;
  AdModel m;
  ad_model_paper(&m);
  static double q[NF][21], qd[NF][21], qdd[NF][21];
  unsigned long st = 7;
  for (int f = 0; f < NF; f++) {
    double th[7], thd[7], thdd[7];
    truth_random_joints(&st, th, thd, thdd);
    arm_truth(q[f], qd[f], qdd[f], &m, th, thd, thdd);
  }
  AdInvdynWork w;
  AdInvdynResult r;
  double sum = 0.0;
  double us[3];
  const char *names[3] = {"dense (21x21 LAPACK LU + rcond)", "fast (block elimination)",
                          "per-body Newton-Euler (side by side)"};
  for (int s = 0; s < 3; s++) {
    int n = s == 0 ? (reps + 3) / 4 : reps; /* the dense solver is slower */
    double t0 = now();
    for (int k = 0; k < n; k++)
      for (int f = 0; f < NF; f++) {
        if (s == 0) {
          ad_invdyn_solve_dense(&r, &m, &w, q[f], qd[f], qdd[f]);
          sum += r.torque[0];
        } else if (s == 1) {
          ad_invdyn_solve_fast(&r, &m, q[f], qd[f], qdd[f]);
          sum += r.torque[0];
        } else {
          double T[7], mu[2];
          AdVec3 F[3];
          ne_inverse_dynamics(T, F, mu, &m, q[f], qd[f], qdd[f]);
          for (int c = 0; c < 7; c++)
            sum += T[c] + (c < 2 ? mu[c] : 0.0) + (c < 3 ? F[c].x : 0.0);
        }
      }
    us[s] = (now() - t0) / ((double)n * NF) * 1e6;
    printf("%-40s %8.3f us/frame  (%d frames)\n", names[s], us[s], n * NF);
  }
  /* the public entry point adds the input checks */
  double t0 = now();
  for (int k = 0; k < reps; k++)
    for (int f = 0; f < NF; f++) {
      ad_invdyn_frame(&r, &m, &w, AD_SOLVER_FAST, q[f], qd[f], qdd[f], NULL);
      sum += r.torque[0];
    }
  printf("%-40s %8.3f us/frame\n", "fast via ad_invdyn_frame (with checks)",
         (now() - t0) / ((double)reps * NF) * 1e6);
  printf("dense / fast: %.1fx; fast / Newton-Euler: %.2fx   (checksum %.6g)\n", us[0] / us[1],
         us[1] / us[2], sum);
  return 0;
}
