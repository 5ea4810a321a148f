/* bench_kinematics.c — the time of the analysis from 3D markers: the
 * default (rts since 2026-12-17), the consistent path and the raw path
 * (issue 9; DESIGN §6 asks ≤ 2 ms for a 10 s, 60 Hz trial so that issue
 * 16's 1000 Monte Carlo samples fit in a second), and of the consistent
 * path's largest stage, the GCV smoothing of the 27 marker coordinates.
 *
 * The trial: the virtual lab's random 3D motion (seed 3), 10 s at 60 Hz,
 * markers seen by the two 640×480 cameras with 0.5 px noise and
 * reconstructed once; the timed part starts from the two TRC files'
 * contents (static and dynamic), as `armdyn-cli analyse` does after
 * reading them. CPU time of the process, best of 60 (the machine is
 * shared), and its page faults (the median over the runs); the DESIGN §6
 * figure is the default analysis with the default options on
 * bench-uncertainty's 1 mm trial, warm, then on fresh memory
 * (malloc_trim before each) and the process' first (cold).
 * `--profile [rts|consistent|raw|noisy]` runs only that analysis (the
 * default without a word) 20 times, for valgrind --tool=callgrind
 * (instruction counts are repeatable).
 * Not a test: it prints figures. Run: build/tests/bench/bench-kinematics
 * [--profile [rts|consistent|raw|noisy]] (noisy: the DESIGN §6 figure's). */
#include "armdyn/analysis.h"
#include "armdyn/smooth.h"
#include "armdyn/vlab_trial.h"
#include "bench_speed_trial.h"
#include "motion_lab.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/resource.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

/* Page faults of the process so far (fresh pages from the kernel). */
static long page_faults(void)
{
  struct rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

/* The process' first analysis (cold: every page fresh), CPU s and faults. */
static double first_s = -1.0;
static long first_faults;
/* The last time_analysis_with's page faults per analysis (median). */
static long last_faults;

static int cmp_long(const void *a, const void *b)
{
  long x = *(const long *)a, y = *(const long *)b;
  return (x > y) - (x < y);
}

/* anthro: 1 the paper's anthropometry (bs_options), 0 the default's;
 * trim: malloc_trim(0) before each analysis (glibc: the heap's free memory
 * given back to the kernel, so the analysis' memory comes as fresh pages:
 * the worst a long-running process meets). Best CPU time of reps. */
static double time_analysis_with(const AdTrc *st, const AdTrc *dy, AdKinPath path, int anthro,
                                 int trim, int reps)
{
  AdAnalysisOptions o = bs_options(path);
  if (!anthro)
    o.anthropometry = ad_analysis_default_options().anthropometry;
  double best = HUGE_VAL;
  long *faults = malloc(sizeof(long) * (size_t)reps);
  for (int r = 0; r < reps; r++) {
    AdAnalysis *a = NULL;
    AdError err;
#if defined(__GLIBC__)
    if (trim)
      malloc_trim(0);
#endif
    long f0 = page_faults();
    double t0 = bs_cpu_s();
    AdStatus s = ad_analysis_run(&a, st, dy, &o, &err);
    double t1 = bs_cpu_s();
    if (faults)
      faults[r] = page_faults() - f0;
    if (s != AD_OK) {
      fprintf(stderr, "analysis failed: %s\n", err.message);
      free(faults);
      return NAN;
    }
    ad_analysis_free(a);
    if (first_s < 0.0)
      first_s = t1 - t0, first_faults = faults ? faults[r] : -1;
    best = fmin(best, t1 - t0);
  }
  if (faults) {
    qsort(faults, (size_t)reps, sizeof *faults, cmp_long);
    last_faults = faults[reps / 2];
  }
  free(faults);
  return best;
}

static double time_analysis(const AdTrc *st, const AdTrc *dy, AdKinPath path, int reps)
{
  return time_analysis_with(st, dy, path, 1, 0, reps);
}

/* The 27 marker coordinates of dy smoothed as the default does. */
static double time_marker_smoothing(const AdTrc *dy, int reps)
{
  size_t n = dy->n_frames, ns = 27;
  double *y = malloc(sizeof(double) * ns * n * 4);
  AdSmoother *w = ad_smoother_new(n);
  if (!y || !w) {
    free(y);
    ad_smoother_free(w);
    return NAN;
  }
  for (size_t f = 0; f < n; f++)
    for (size_t k = 0; k < 9; k++) {
      const double *p = dy->xyz_m + (f * dy->n_markers + k) * 3;
      for (size_t c = 0; c < 3; c++)
        y[(3 * k + c) * n + f] = p[c];
    }
  AdSmoothOptions so = ad_smooth_default_options();
  double best = HUGE_VAL;
  for (int r = 0; r < reps; r++) {
    double t0 = bs_cpu_s();
    ad_smooth_many(w, &so, dy->rate_hz, n, ns, y, NULL, y + ns * n, y + 2 * ns * n,
                   y + 3 * ns * n, NULL, NULL, NULL);
    best = fmin(best, bs_cpu_s() - t0);
  }
  free(y);
  ad_smoother_free(w);
  return best;
}

int main(int argc, char **argv)
{
  int profile = argc > 1 && strcmp(argv[1], "--profile") == 0;
  AdVlabTrial *t, *tn;
  AdTrc *st, *dy, *stn, *dyn;
  if (!bs_trial(&t, &st, &dy))
    return 1;
  if (!bs_trial_noisy(&tn, &stn, &dyn)) {
    ad_trc_free(st);
    ad_trc_free(dy);
    ad_vlab_trial_free(t);
    return 1;
  }
  if (profile) {
    AdKinPath p = ad_analysis_default_options().path;
    /* --profile noisy: the default analysis of the noisy trial (below). */
    if (argc > 2 && strcmp(argv[2], "noisy") == 0)
      time_analysis_with(stn, dyn, p, 0, 0, 20);
    else {
      if (argc > 2)
        p = strcmp(argv[2], "rts") == 0   ? AD_KIN_RTS
            : strcmp(argv[2], "raw") == 0 ? AD_KIN_RAW
                                          : AD_KIN_CONSISTENT;
      time_analysis(st, dy, p, 20);
    }
  } else {
    /* DESIGN §6's bar as a user meets it: the default options throughout
     * (the default anthropometry too) on bench-uncertainty's trial, 1 mm of
     * 3D marker noise on the static and dynamic markers; timed first, so
     * that the process' first analysis is this one. The next lines keep
     * the paper's anthropometry and the 0.5 px trial, for comparison with
     * earlier rounds. */
    double honest = time_analysis_with(stn, dyn, AD_KIN_RTS, 0, 0, 60);
    long honest_faults = last_faults;
    printf("# kinematics timing, 10 s at 60 Hz from 3D markers, CPU ms, best of 60\n");
    printf("default analysis (rts): %.3f ms (goal <= 2 ms)\n",
           1e3 * time_analysis(st, dy, AD_KIN_RTS, 60));
    double tc = time_analysis(st, dy, AD_KIN_CONSISTENT, 60);
    printf("consistent path analysis: %.3f ms, %ld page faults (median)\n", 1e3 * tc,
           last_faults);
    printf("  of which GCV smoothing of the 27 marker coordinates: %.3f ms\n",
           1e3 * time_marker_smoothing(dy, 60));
    double tr = time_analysis(st, dy, AD_KIN_RAW, 60);
    printf("raw path analysis: %.3f ms, %ld page faults (median)\n", 1e3 * tr, last_faults);
    printf("default analysis, the paper's anthropometry, 1 mm trial: %.3f ms\n",
           1e3 * time_analysis_with(stn, dyn, AD_KIN_RTS, 1, 0, 60));
    printf("default analysis, default options, 0.5 px trial: %.3f ms\n",
           1e3 * time_analysis_with(st, dy, AD_KIN_RTS, 0, 0, 60));
    printf("default analysis, default options, 1 mm trial (DESIGN 6's figure): %.3f ms, "
           "%ld page faults (median) (goal <= 2 ms)\n",
           1e3 * honest, honest_faults);
    double trimmed = time_analysis_with(stn, dyn, AD_KIN_RTS, 0, 1, 20);
    printf("  the same on fresh memory (malloc_trim before each, best of 20): %.3f ms, "
           "%ld page faults (median)\n",
           1e3 * trimmed, last_faults);
    printf("  the process' first analysis (cold): %.3f ms, %ld page faults\n", 1e3 * first_s,
           first_faults);
  }
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_vlab_trial_free(t);
  ad_trc_free(stn);
  ad_trc_free(dyn);
  ad_vlab_trial_free(tn);
  return 0;
}
