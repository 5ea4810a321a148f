/* bench_rts_speed.c — issue 9: the time of the joint-space Kalman / RTS
 * kinematics (`--kinematics rts`, the default since 2026-12-17) against the
 * consistent path (the default before), and of its stages.
 *
 *  - the whole analysis of bench-kinematics's trial (the virtual lab's
 *    random motion, seed 3, 10 s at 60 Hz, 0.5 px through the two cameras),
 *    rts and consistent: CPU time of the process, best of 60, and the minor
 *    page faults per analysis (the kernel's, counted by getrusage);
 *  - rts's stages on 600 frames of synthetic pseudo-measurements (7
 *    coordinates of slow sines plus correlated noise, the covariance
 *    changing from frame to frame, as test_rts_filter.c makes them): the
 *    likelihood search of the 7 coordinates (rts_ml_noise) and the coupled
 *    filter and backward pass (rts_filter_smooth), best of 60.
 * For instruction counts: valgrind --tool=callgrind --dump-instr=no
 * --toggle-collect=ad_analysis_run build/tests/bench/bench-kinematics
 * --profile rts (÷ 20).
 * Not a test: it prints figures. Run: build/tests/bench/bench-rts-speed */
#include "armdyn/analysis.h"
#include "armdyn/rng.h"
#include "armdyn/vlab_trial.h"
#include "bench_speed_trial.h"
#include "motion_lab.h"
#include "rts_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

enum { REPS = 60, NF = 600 };

static long minflt(void)
{
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_minflt;
}

static void time_analysis(const AdTrc *st, const AdTrc *dy, AdKinPath path, const char *what)
{
  AdAnalysisOptions o = bs_options(path);
  double best = HUGE_VAL;
  long faults = 0;
  for (int r = 0; r < REPS; r++) {
    AdAnalysis *a = NULL;
    AdError err;
    long f0 = minflt();
    double t0 = bs_cpu_s();
    AdStatus s = ad_analysis_run(&a, st, dy, &o, &err);
    double t1 = bs_cpu_s();
    faults += minflt() - f0;
    if (s != AD_OK) {
      fprintf(stderr, "analysis failed: %s\n", err.message);
      return;
    }
    ad_analysis_free(a);
    best = fmin(best, t1 - t0);
  }
  printf("%-32s %7.3f ms  %6.0f page faults\n", what, 1e3 * best, (double)faults / REPS);
}

/* NF frames: z_j slow sines plus noise of covariance σ² r_f, r_f = A Aᵀ + 0.2 I
 * (A changing slowly), σ = 1e-3; a 5-frame gap at 300. */
static void make_meas(RtsMeas *z, AdRng *rng)
{
  for (size_t f = 0; f < NF; f++) {
    double a[RTS_NZ * RTS_NZ], l[RTS_NZ * RTS_NZ], e[RTS_NZ];
    for (int i = 0; i < RTS_NZ * RTS_NZ; i++)
      a[i] = 0.5 * sin(0.01 * (double)f * (1.0 + 0.1 * i) + i);
    for (int i = 0; i < RTS_NZ; i++)
      for (int c = 0; c < RTS_NZ; c++) {
        double s = i == c ? 0.2 : 0.0;
        for (int k = 0; k < RTS_NZ; k++)
          s += a[i * RTS_NZ + k] * a[c * RTS_NZ + k];
        z[f].r[i * RTS_NZ + c] = s;
      }
    /* noise: the Cholesky factor of r times e */
    memcpy(l, z[f].r, sizeof l);
    for (int i = 0; i < RTS_NZ; i++) {
      for (int c = 0; c <= i; c++) {
        double s = l[i * RTS_NZ + c];
        for (int k = 0; k < c; k++)
          s -= l[i * RTS_NZ + k] * l[c * RTS_NZ + k];
        l[i * RTS_NZ + c] = c == i ? sqrt(s) : s / l[c * RTS_NZ + c];
      }
      e[i] = ad_rng_gauss(rng);
    }
    double t = (double)f / 60.0;
    for (int i = 0; i < RTS_NZ; i++) {
      double v = 0.0;
      for (int k = 0; k <= i; k++)
        v += l[i * RTS_NZ + k] * e[k];
      z[f].z[i] = 0.4 * sin(1.3 * t * (1 + i) + i) + 0.2 * cos(3.1 * t + 0.5 * i) + 1e-3 * v;
    }
    z[f].have = f < 300 || f >= 305;
  }
}

static void time_stages(void)
{
  RtsMeas *z = malloc(sizeof *z * NF);
  double *xs = malloc(sizeof(double) * RTS_NX * NF);
  if (!z || !xs) {
    free(z);
    free(xs);
    fprintf(stderr, "out of memory\n");
    return;
  }
  AdRng rng;
  ad_rng_seed(&rng, 11);
  make_meas(z, &rng);
  double q[RTS_NZ], sc[RTS_NZ], best_ml = HUGE_VAL, best_f = HUGE_VAL, fc[RTS_NZ];
  for (int r = 0; r < REPS; r++) {
    double t0 = bs_cpu_s();
    rts_ml_noise(q, sc, fc, z, NF, 1e-6, 60.0, 0.0);
    best_ml = fmin(best_ml, bs_cpu_s() - t0);
  }
  long faults = 0;
  for (int r = 0; r < REPS; r++) {
    size_t first, last;
    long f0 = minflt();
    double t0 = bs_cpu_s();
    if (!rts_filter_smooth(xs, &first, &last, z, NF, q, sc, RTS_SEG)) {
      fprintf(stderr, "out of memory\n");
      break;
    }
    best_f = fmin(best_f, bs_cpu_s() - t0);
    faults += minflt() - f0;
  }
  printf("likelihood search, 7 coordinates %7.3f ms  (cut-offs %.2f-%.2f Hz)\n", 1e3 * best_ml,
         fmin(fmin(fc[0], fc[1]), fc[2]), fmax(fmax(fc[0], fc[1]), fc[2]));
  printf("filter and backward pass         %7.3f ms  %6.0f page faults\n", 1e3 * best_f,
         (double)faults / REPS);
  free(z);
  free(xs);
}

int main(void)
{
  AdVlabTrial *t;
  AdTrc *st, *dy;
  if (!bs_trial(&t, &st, &dy))
    return 1;
  printf("# rts timing, 10 s at 60 Hz, CPU ms, best of %d\n", REPS);
  time_analysis(st, dy, AD_KIN_RTS, "rts analysis (the default)");
  time_analysis(st, dy, AD_KIN_CONSISTENT, "consistent analysis");
  printf("# rts stages on %d frames of synthetic measurements\n", NF);
  time_stages();
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_vlab_trial_free(t);
  return 0;
}
