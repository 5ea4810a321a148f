/* bench_speed_check.c — issues 9 and 16: the numbers a speed-up must not
 * change. Writes every double of two analyses (the virtual lab's random
 * motions of bench-kinematics and bench-uncertainty: torques, angles, hand
 * path and speed, clinical moments, q, q̇, q̈, residuals) and of a seeded
 * Monte Carlo (60 samples on 2 threads, sensitivity 24: bands, peaks,
 * workspace volume, shares) in C99 hex ("%a"), one value a line, to the
 * file given. Two builds' files are compared with cmp (bit-identical) or
 * line by line for the largest relative difference.
 * Not a test: it prints figures. Run: build/tests/bench/bench-speed-check OUT.txt */
#include "armdyn/analysis.h"
#include "armdyn/uncertainty.h"
#include "armdyn/vlab_trial.h"
#include "bench_dump.h"
#include "motion_lab.h"

#include <stdio.h>
#include <stdlib.h>

int main(int argc, char **argv)
{
  if (argc != 2) {
    fprintf(stderr, "usage: bench-speed-check OUT.txt\n");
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
  for (int trial = 0; trial < 2; trial++) {
    AdMotion mo;
    AdVlabTrial *t = NULL;
    if (ad_motion_random(&mo, trial ? 7 : 3, 10.0, &err) != AD_OK ||
        ad_vlab_trial_new(&t, &s, &mo, 60.0, 600, 30, &err) != AD_OK) {
      fprintf(stderr, "bench-speed-check: %s\n", err.message);
      return 1;
    }
    AdRng rng;
    AdTrc *st, *dy;
    if (trial == 0) {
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
      ad_rng_seed(&rng, 5);
      st = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, 1e-3, &rng, 60.0);
      dy = ml_trc_3d(t->markers, 600, 9, AD_MK_DYNAMIC, 1e-3, &rng, 60.0);
    }
    AdAnalysisOptions opt = ad_analysis_default_options();
    opt.mass_kg = 65.0;
    opt.height_m = 1.74;
    for (int path = 0; path < 2; path++) {
      opt.path = path ? AD_KIN_RAW : AD_KIN_CONSISTENT;
      AdAnalysis *a = NULL;
      if (!st || !dy || ad_analysis_run(&a, st, dy, &opt, &err) != AD_OK) {
        fprintf(stderr, "bench-speed-check: %s\n", st && dy ? err.message : "out of memory");
        return 1;
      }
      fprintf(o, "## trial %d path %d\n", trial, path);
      bd_dump_analysis(o, a, 1);
      if (path == 0) {
        AdUncOptions u = ad_unc_default_options();
        u.n_samples = 60;
        u.sensitivity_samples = 24;
        u.n_threads = 2;
        AdUncResult *r = NULL;
        if (ad_unc_run(&r, a, st, dy, &opt, &u, &err) != AD_OK) {
          fprintf(stderr, "bench-speed-check: %s\n", err.message);
          return 1;
        }
        size_t nb = r->n_frames * AD_UNC_N_SERIES;
        bd_dump(o, "unc_lo", r->lo, nb);
        bd_dump(o, "unc_hi", r->hi, nb);
        bd_dump(o, "unc_sd", r->sd, nb);
        bd_dump(o, "unc_peak_max", (const double *)r->peak_max, 3 * AD_UNC_N_SERIES);
        bd_dump(o, "unc_peak_min", (const double *)r->peak_min, 3 * AD_UNC_N_SERIES);
        bd_dump(o, "unc_volume", (const double *)&r->workspace_volume, 3);
        bd_dump(o, "unc_share", &r->share[0][0], AD_UNC_N_SOURCES * AD_UNC_N_SERIES);
        double nm[2] = {r->marker_noise_m, r->static_noise_m};
        bd_dump(o, "unc_noise", nm, 2);
        ad_unc_free(r);
      }
      ad_analysis_free(a);
    }
    ad_trc_free(st);
    ad_trc_free(dy);
    ad_vlab_trial_free(t);
  }
  fclose(o);
  printf("bench-speed-check: written %s\n", argv[1]);
  return 0;
}
