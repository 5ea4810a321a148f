/* bench_rts_check.c — issue 9: the numbers a speed-up of the joint-space
 * Kalman / RTS kinematics (`--kinematics rts`, core/src/kinematics/rts_*.c)
 * must not change. Writes every double of five rts analyses (torques,
 * angles, hand path, clinical moments, q, q̇, q̈, cut-offs) in C99 hex
 * ("%a"), one value a line, to the file given: the virtual lab's random
 * motion of bench-kinematics (10 s, 0.5 px through the cameras), another
 * at 1 mm of 3D noise, the same with gaps (a marker missing for 4 frames,
 * filled; another for 30, excluded), the first with a fixed 6 Hz cut-off,
 * and a 2 s lift at 3 mm.
 * `--compare A B` reads two such files and prints, per block, the largest
 * difference relative to the block's largest magnitude (0 when the files
 * are the same to the bit), and exits 1 when a block differs by more than
 * the tolerance given third (default 1e-9) or the files do not match up.
 * Not a test: it prints figures. Run: build/tests/bench/bench-rts-check
 * OUT.txt; build/tests/bench/bench-rts-check --compare OLD.txt NEW.txt [TOL] */
#include "armdyn/analysis.h"
#include "armdyn/vlab_trial.h"
#include "bench_dump.h"
#include "motion_lab.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Block by block: the largest |a − b| over the largest |a| (NaN = NaN). */
static int compare(const char *pa, const char *pb, double tol)
{
  FILE *fa = fopen(pa, "r"), *fb = fopen(pb, "r");
  if (!fa || !fb) {
    perror(!fa ? pa : pb);
    return 2;
  }
  char la[256], lb[256], name[256] = "";
  double dmax = 0.0, amax = 0.0, worst = 0.0;
  long line = 0;
  int rc = 0;
  for (;;) {
    char *ra = fgets(la, sizeof la, fa), *rb = fgets(lb, sizeof lb, fb);
    line++;
    int head = !ra || la[0] == '#';
    if (head && name[0]) {
      double rel = amax > 0.0 ? dmax / amax : dmax;
      printf("%-28s %.3g\n", name, rel);
      worst = fmax(worst, rel);
      if (!(rel <= tol))
        rc = 1;
    }
    if (!ra || !rb) {
      if (ra || rb) {
        fprintf(stderr, "bench-rts-check: %s ends at line %ld\n", ra ? pb : pa, line);
        rc = 2;
      }
      break;
    }
    if (head) {
      if (strcmp(la, lb) != 0) {
        fprintf(stderr, "bench-rts-check: line %ld: \"%.40s\" against \"%.40s\"\n", line, la, lb);
        rc = 2;
        break;
      }
      snprintf(name, sizeof name, "%.*s", (int)strcspn(la + 2, "\n"), la + 2);
      dmax = amax = 0.0;
      continue;
    }
    double a = strtod(la, NULL), b = strtod(lb, NULL);
    if (isnan(a) || isnan(b)) {
      if (isnan(a) != isnan(b))
        dmax = HUGE_VAL;
      continue;
    }
    amax = fmax(amax, fabs(a));
    dmax = fmax(dmax, fabs(a - b));
  }
  printf("largest relative difference: %.3g (tolerance %.3g)\n", worst, tol);
  fclose(fa);
  fclose(fb);
  return rc;
}

/* Marker k of the dynamic trial missing in frames [f0, f1). */
static void drop(AdTrc *dy, size_t k, size_t f0, size_t f1)
{
  for (size_t f = f0; f < f1 && f < dy->n_frames; f++)
    dy->valid[f * dy->n_markers + k] = 0;
}

int main(int argc, char **argv)
{
  if (argc >= 4 && strcmp(argv[1], "--compare") == 0)
    return compare(argv[2], argv[3], argc > 4 ? strtod(argv[4], NULL) : 1e-9);
  if (argc != 2) {
    fprintf(stderr, "usage: bench-rts-check OUT.txt | --compare A.txt B.txt [TOL]\n");
    return 2;
  }
  FILE *o = fopen(argv[1], "w");
  if (!o) {
    perror(argv[1]);
    return 1;
  }
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdError err;
  for (int trial = 0; trial < 5; trial++) {
    AdMotion mo;
    AdVlabTrial *t = NULL;
    AdStatus ms = trial == 4 ? ad_motion_lift(&mo, s.model.alpha, 2.0, &err)
                             : ad_motion_random(&mo, trial == 0 || trial == 3 ? 3 : 7, 10.0, &err);
    size_t nf = trial == 4 ? 120 : 600;
    if (ms != AD_OK || ad_vlab_trial_new(&t, &s, &mo, 60.0, nf, 30, &err) != AD_OK) {
      fprintf(stderr, "bench-rts-check: %s\n", err.message);
      return 1;
    }
    AdRng rng;
    AdTrc *st, *dy;
    if (trial == 0 || trial == 3) {
      AdVlabCamera cams[2];
      AdDltCamera dlt[2];
      ml_cameras(cams);
      ad_rng_seed(&rng, 99);
      ml_calibrate(dlt, cams, 0.5, &rng);
      st = ml_reconstruct(t->static_markers, t->n_static, AD_MK_N_ROLES, 0, dlt, cams, 0.5, &rng,
                          60.0, NULL);
      dy = ml_reconstruct(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, dlt, cams, 0.5, &rng, 60.0,
                          NULL);
    } else {
      double sd = trial == 4 ? 3e-3 : 1e-3;
      ad_rng_seed(&rng, 5);
      st = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, sd, &rng, 60.0);
      dy = ml_trc_3d(t->markers, nf, 9, AD_MK_DYNAMIC, sd, &rng, 60.0);
    }
    if (!st || !dy) {
      fprintf(stderr, "bench-rts-check: out of memory\n");
      return 1;
    }
    if (trial == 2) {
      drop(dy, 4, 200, 204);
      drop(dy, 7, 400, 430);
    }
    AdAnalysisOptions opt = ad_analysis_default_options();
    opt.mass_kg = 65.0;
    opt.height_m = 1.74;
    opt.path = AD_KIN_RTS;
    if (trial == 3) {
      opt.smooth.method = AD_SMOOTH_SPLINE_CUTOFF;
      opt.smooth.cutoff_hz = 6.0;
    }
    AdAnalysis *a = NULL;
    if (ad_analysis_run(&a, st, dy, &opt, &err) != AD_OK) {
      fprintf(stderr, "bench-rts-check: trial %d: %s\n", trial, err.message);
      return 1;
    }
    fprintf(o, "## trial %d\n", trial);
    bd_dump_analysis(o, a, 0);
    ad_analysis_free(a);
    ad_trc_free(st);
    ad_trc_free(dy);
    ad_vlab_trial_free(t);
  }
  fclose(o);
  printf("bench-rts-check: written %s\n", argv[1]);
  return 0;
}
