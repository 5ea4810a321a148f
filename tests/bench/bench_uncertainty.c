/* bench-uncertainty — DESIGN §6 / issue 16: 1000 Monte Carlo samples of a
 * 10 s, 60 Hz trial in ≤ 1 s on 2 cores. Prints the time of one analysis,
 * and of the whole ad_unc_run (the band's samples, the bias correction's
 * extra analyses; no sensitivity) on 2 threads, wall and CPU, as it runs
 * (a GCV search in every sample) and with the samples smoothed at the
 * nominal's cut-offs (AdUncOptions.fixed_smoothing: faster, not
 * calibrated), then on 1 thread, and the machine's load.
 *   bench-uncertainty [N]            N samples (1000)
 *   bench-uncertainty --mc-only N [fixed|linear]  only the nominal and one
 *                                    run of N samples on 1 thread, or
 *                                    ARMDYN_UNC_THREADS (fixed: with
 *                                    fixed_smoothing; linear: the first-order
 *                                    method, linear_bands.c): for callgrind,
 *                                    whose instruction counts at two N give
 *                                    the instructions per sample:
 *     valgrind --tool=callgrind bench-uncertainty --mc-only 20   (and 60;
 *     per sample = (Ir(60) − Ir(20)) / 40)
 * ARMDYN_UNC_PATH=consistent|rts times that kinematics instead of the
 * analysis' default; ARMDYN_UNC_RTS_LEVELS=0|1|2|3 sets the samples'
 * rts_nominal_levels (uncertainty.h); ARMDYN_UNC_2D=px runs the trial
 * from video instead (two cameras, pixel noise px, ad_unc_run_2d with the
 * pixel, static and calibration sources). Not a test: it prints figures. */
#include "armdyn/uncertainty.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"
#include "unc_test.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double wall_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cpu_s(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double last_cpu;
/* ARMDYN_UNC_2D: the cameras and observations of the video trial. */
static const AdUnc2D *video;

static double time_mc(const AdAnalysis *a, const AdTrc *st, const AdTrc *dy,
                      const AdAnalysisOptions *o, int n, int threads, int fixed)
{
  AdUncOptions u = ad_unc_default_options();
  u.n_samples = n;
  u.n_threads = threads;
  u.fixed_smoothing = fixed == 1;
  u.method = fixed == 2 ? AD_UNC_METHOD_LINEAR : AD_UNC_METHOD_MC;
  const char *lv = getenv("ARMDYN_UNC_RTS_LEVELS");
  if (lv && lv[0] >= '0' && lv[0] <= '3' && !lv[1])
    u.rts_nominal_levels = lv[0] - '0';
  AdUncResult *r = NULL;
  AdError err;
  double t0 = wall_s(), c0 = cpu_s();
  if (video)
    u.sources = AD_UNC_MARKERS | AD_UNC_STATIC | AD_UNC_CALIBRATION;
  if ((video ? ad_unc_run_2d(&r, a, st, dy, video, o, &u, &err)
             : ad_unc_run(&r, a, st, dy, o, &u, &err)) != AD_OK) {
    fprintf(stderr, "bench-uncertainty: %s\n", err.message);
    return -1.0;
  }
  double t = wall_s() - t0;
  last_cpu = cpu_s() - c0;
  ad_unc_free(r);
  return t;
}

static void print_load(void)
{
  printf("machine load (1, 5, 15 min): ");
  FILE *la = fopen("/proc/loadavg", "r");
  char buf[64] = "";
  if (la && fgets(buf, sizeof buf, la))
    printf("%s", buf);
  else
    printf("unknown\n");
  if (la)
    fclose(la);
}

int main(int argc, char **argv)
{
  int mc_only = argc > 2 && strcmp(argv[1], "--mc-only") == 0;
  int n = argc > 1 ? atoi(argv[mc_only ? 2 : 1]) : 1000;
  if (n < 2) {
    fprintf(stderr, "bench-uncertainty: [--mc-only] N (samples, at least 2)\n");
    return 2;
  }
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdMotion mo;
  AdError err;
  AdVlabTrial *t = NULL;
  if (ad_motion_random(&mo, 7, 10.0, &err) != AD_OK ||
      ad_vlab_trial_new(&t, &s, &mo, 60.0, 600, 30, &err) != AD_OK) {
    fprintf(stderr, "bench-uncertainty: %s\n", err.message);
    return 1;
  }
  AdRng rng;
  ad_rng_seed(&rng, 5);
  AdTrc *st, *dy;
  const char *px = getenv("ARMDYN_UNC_2D");
  AdUnc2D u2;
  AdVlabCamera cams[2];
  AdVec3 cube[AD_VLAB_CUBE_POINTS];
  int ids[AD_VLAB_CUBE_POINTS];
  double clicks[2][2 * AD_VLAB_CUBE_POINTS], *suv = NULL, *duv = NULL;
  if (px && atof(px) > 0.0) {
    ml_cameras(cams);
    ad_vlab_cube_points(cube, ids, 1.0);
    if (!unc_2d_calibrate(&u2, clicks, cube, cams, atof(px), &rng)) {
      fprintf(stderr, "bench-uncertainty: the calibration failed\n");
      return 1;
    }
    st = ml_reconstruct(t->static_markers, 30, AD_MK_N_ROLES, 0, u2.cams, cams, atof(px), &rng,
                        60.0, &suv);
    dy = ml_reconstruct(t->markers, 600, 9, AD_MK_DYNAMIC, u2.cams, cams, atof(px), &rng, 60.0,
                        &duv);
    u2.static_uv = suv;
    u2.dynamic_uv = duv;
    video = &u2;
    printf("from video, %.2f px\n", atof(px));
  } else {
    st = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, 1e-3, &rng, 60.0);
    dy = ml_trc_3d(t->markers, 600, 9, AD_MK_DYNAMIC, 1e-3, &rng, 60.0);
  }
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  /* ARMDYN_UNC_PATH=consistent|rts: that kinematics instead of the default. */
  const char *path = getenv("ARMDYN_UNC_PATH");
  if (path && strcmp(path, "rts") == 0)
    o.path = AD_KIN_RTS;
  else if (path && strcmp(path, "consistent") == 0)
    o.path = AD_KIN_CONSISTENT;
  printf("kinematics: %s\n", o.path == AD_KIN_RTS ? "rts" : o.path == AD_KIN_CONSISTENT
                                                                ? "consistent"
                                                                : "other");
  AdAnalysis *a = NULL;
  if (mc_only) {
    if (ad_analysis_run(&a, st, dy, &o, &err) != AD_OK) {
      fprintf(stderr, "bench-uncertainty: %s\n", err.message);
      return 1;
    }
    int mode = argc > 3 && strcmp(argv[3], "fixed") == 0    ? 1
               : argc > 3 && strcmp(argv[3], "linear") == 0 ? 2
                                                            : 0;
    /* ARMDYN_UNC_THREADS: that many threads (callgrind --separate-threads
     * then gives each thread's instructions: the critical path's). */
    const char *th = getenv("ARMDYN_UNC_THREADS");
    int nt = th && atoi(th) > 0 ? atoi(th) : 1;
    double tm = time_mc(a, st, dy, &o, n, nt, mode);
    printf("%d samples on %d thread(s): %.3f s wall, %.3f s CPU\n", n, nt, tm, last_cpu);
  } else {
    double best = 1e9, best_cpu = 1e9;
    for (int i = 0; i < 7; i++) {
      ad_analysis_free(a);
      double t0 = wall_s(), c0 = cpu_s();
      if (ad_analysis_run(&a, st, dy, &o, &err) != AD_OK) {
        fprintf(stderr, "bench-uncertainty: %s\n", err.message);
        return 1;
      }
      best = fmin(best, wall_s() - t0);
      best_cpu = fmin(best_cpu, cpu_s() - c0);
    }
    printf("one analysis of a 10 s, 60 Hz trial: %.2f ms wall, %.2f ms CPU (best of 7)\n",
           best * 1e3, best_cpu * 1e3);
    print_load();
    double t2 = time_mc(a, st, dy, &o, n, 2, 0), c2 = last_cpu;
    printf("Monte Carlo, %d samples (markers, static, anthropometry), 2 threads: %.3f s wall, "
           "%.3f s CPU (%.2f ms CPU per sample; goal <= 1 s wall on 2 cores)\n",
           n, t2, c2, 1e3 * c2 / n);
    double tf = time_mc(a, st, dy, &o, n, 2, 1), cf = last_cpu;
    printf("same with the samples smoothed at the nominal's cut-offs (fixed_smoothing, not "
           "calibrated): %.3f s wall, %.3f s CPU (%.2f ms CPU per sample)\n",
           tf, cf, 1e3 * cf / n);
    double tl = time_mc(a, st, dy, &o, n, 2, 2), cl = last_cpu;
    if (tl < 0.0) /* refused (the error above): no time to print */
      printf("the first-order method (AD_UNC_METHOD_LINEAR, --uncertainty-method linear): "
             "refused for this kinematics\n");
    else
      printf("the first-order method (AD_UNC_METHOD_LINEAR, --uncertainty-method linear): "
             "%.3f s wall, %.3f s CPU\n",
             tl, cl);
    double t1 = time_mc(a, st, dy, &o, n, 1, 0), c1 = last_cpu;
    printf("1 thread: %.3f s wall, %.3f s CPU\n", t1, c1);
    print_load();
  }
  ad_analysis_free(a);
  ad_trc_free(st);
  ad_trc_free(dy);
  free(suv);
  free(duv);
  ad_vlab_trial_free(t);
  return 0;
}
