/* bench_kinematics_matrix_experiments.c — the experiments of the benchmark
 * bench-kinematics-matrix-cells (issue 9) on the accuracy matrix's 2 s and
 * 10 s point-to-point trials: --ends (1 s of rest added at each end),
 * --cutoffs (fixed smoothing bandwidths instead of GCV: what an oracle
 * choosing the bandwidth could reach), --spread (median and largest error
 * over many noise draws). bench_kinematics_matrix_cells.c holds the main
 * program and the trials. Not a test: it prints figures. */
#include "bench_kinematics_matrix_cells.h"

#include "armdyn/analysis.h"
#include "joint_metric.h"
#include "motion_lab.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static AdVlabTrial *make_trial(const AdVlabSubject *s, int k, double dur)
{
  return mc_trial(s, k, dur, 0.0);
}

/* (d) the ends: the matrix's 2 s point-to-point trials against the same
 * motion recorded with 1 s of rest before and after it, 0.5 px, 3 cm
 * clusters, the error (N·m, RMS over the motion's frames 0.5–1.5 s) as the
 * mean over `draws` noise draws. */
void mc_ends_experiment(int draws)
{
  printf("# the ends: 2 s trials vs the same motion with 1 s of rest added at each end "
         "(0.5 px, 3 cm, mean RMS error over %d draws, N m, frames 0.5-1.5 s of the motion)\n",
         draws);
  static const int mk[3] = {20, 21, 22};
  for (int mi = 0; mi < 3; mi++) {
    double sum[2][7] = {{0}};
    for (int pi = 0; pi < 2; pi++) {
      AdVlabSubject s;
      mc_subject(&s, 0.03);
      double pad = pi ? 1.0 : 0.0;
      AdVlabTrial *t = mc_trial(&s, mk[mi], 2.0, pad);
      if (!t)
        continue;
      size_t f0 = (size_t)((0.5 + pad) * 60.0 + 0.5), f1 = (size_t)((1.5 + pad) * 60.0 + 0.5);
      for (int d = 0; d < draws; d++) {
        AdRng rng;
        ad_rng_seed(&rng, 77u + (uint64_t)(d * 31 + mi * 7));
        AdTrc *st, *dy;
        ml_measure(&st, &dy, t, 0.5, 0.0, &rng);
        AdAnalysisOptions o = ad_analysis_default_options();
        o.mass_kg = 65.0;
        o.height_m = 1.74;
        o.anthropometry = AD_ANTHRO_PAPER;
        AdAnalysis *a = NULL;
        if (st && dy && ad_analysis_run(&a, st, dy, &o, NULL) == AD_OK) {
          for (int j = 0; j < 7; j++) {
            double ss = 0.0;
            for (size_t f = f0; f <= f1; f++) {
              double e = a->valid[f] ? a->torque[f * 7 + (size_t)j] - t->torque[f * 7 + (size_t)j]
                                     : HUGE_VAL;
              ss += e * e;
            }
            sum[pi][j] += sqrt(ss / (double)(f1 - f0 + 1)) / draws;
          }
          ad_analysis_free(a);
        }
        ad_trc_free(st);
        ad_trc_free(dy);
      }
      ad_vlab_trial_free(t);
    }
    printf("  motion %d:", mk[mi]);
    for (int j = 0; j < 7; j++)
      printf(" %s %.4f -> %.4f (x%.2f)", mc_tnames[j], sum[0][j], sum[1][j], sum[1][j] / sum[0][j]);
    printf("\n");
  }
}

/* The 2 s point-to-point trials (0.5 px, 3 cm) analysed with fixed
 * smoothing cut-offs instead of GCV, default and raw paths: mean over
 * `draws` draws of the error in % of each component's own range. The best
 * row per component is what an oracle that knew the truth could reach by
 * choosing the bandwidth. */
void mc_cutoff_experiment(int draws)
{
  static const double fc[9] = {0.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0};
  static const int mk[3] = {20, 21, 22};
  static const AdKinPath pth[2] = {AD_KIN_CONSISTENT, AD_KIN_RAW};
  printf("# fixed cut-offs on the 2 s point-to-point trials (0.5 px, 3 cm clusters, mean of "
         "%d draws, %% of own range; cut-off 0 = GCV)\n",
         draws);
  for (int mi = 0; mi < 3; mi++) {
    AdVlabSubject s;
    mc_subject(&s, 0.03);
    AdVlabTrial *t = make_trial(&s, mk[mi], 2.0);
    if (!t)
      continue;
    double best[7];
    for (int j = 0; j < 7; j++)
      best[j] = HUGE_VAL;
    printf("\n## motion %d\n\n| path | cut-off Hz |", mk[mi]);
    for (int j = 0; j < 7; j++)
      printf(" %s |", mc_tnames[j]);
    printf("\n|---|---|---|---|---|---|---|---|---|\n");
    for (int p = 0; p < 2; p++)
      for (int c = 0; c < 9; c++) {
        double sum[7] = {0};
        for (int d = 0; d < draws; d++) {
          AdRng rng;
          ad_rng_seed(&rng, 91u + (uint64_t)(d * 29 + mi * 5));
          AdTrc *st, *dy;
          ml_measure(&st, &dy, t, 0.5, 0.0, &rng);
          AdAnalysisOptions o = ad_analysis_default_options();
          o.mass_kg = 65.0;
          o.height_m = 1.74;
          o.anthropometry = AD_ANTHRO_PAPER;
          o.path = pth[p];
          if (fc[c] > 0.0) {
            o.smooth.method = AD_SMOOTH_SPLINE_CUTOFF;
            o.smooth.cutoff_hz = fc[c];
          }
          AdAnalysis *a = NULL;
          double pct[7];
          if (st && dy && ad_analysis_run(&a, st, dy, &o, NULL) == AD_OK) {
            ml_torque_error(pct, a, t);
            ad_analysis_free(a);
          } else
            for (int j = 0; j < 7; j++)
              pct[j] = HUGE_VAL;
          for (int j = 0; j < 7; j++)
            sum[j] += pct[j] / draws;
          ad_trc_free(st);
          ad_trc_free(dy);
        }
        printf("| %s | %.0f |", p ? "raw" : "default", fc[c]);
        for (int j = 0; j < 7; j++) {
          printf(" %.2f |", sum[j]);
          best[j] = fmin(best[j], sum[j]);
        }
        printf("\n");
      }
    printf("| best of the rows | |");
    for (int j = 0; j < 7; j++)
      printf(" %.2f |", best[j]);
    printf("\n");
    ad_vlab_trial_free(t);
  }
}

static int cmpd(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* How typical a single draw of the matrix is: the lift and the two
 * reaches, 3 cm clusters, both lengths, 0.5 px, `draws` independent draws;
 * per component the median and the largest error over the draws, both
 * measures. */
void mc_spread_experiment(int draws)
{
  printf("# spread over %d draws (0.5 px, 3 cm clusters): median / max, own range | joint\n",
         draws);
  static const int mk[3] = {20, 21, 22};
  double *own = malloc(sizeof(double) * (size_t)draws * 7);
  double *jnt = malloc(sizeof(double) * (size_t)draws * 7);
  for (int mi = 0; own && jnt && mi < 3; mi++)
    for (int li = 0; li < 2; li++) {
      AdVlabSubject s;
      mc_subject(&s, 0.03);
      AdVlabTrial *t = make_trial(&s, mk[mi], li ? 10.0 : 2.0);
      if (!t)
        continue;
      for (int d = 0; d < draws; d++) {
        AdRng rng;
        ad_rng_seed(&rng, 4242u + (uint64_t)(d * 37 + mi * 11 + li * 5));
        AdTrc *st, *dy;
        ml_measure(&st, &dy, t, 0.5, 0.0, &rng);
        AdAnalysisOptions o = ad_analysis_default_options();
        o.mass_kg = 65.0;
        o.height_m = 1.74;
        o.anthropometry = AD_ANTHRO_PAPER;
        AdAnalysis *a = NULL;
        double p1[7], p2[7];
        if (st && dy && ad_analysis_run(&a, st, dy, &o, NULL) == AD_OK) {
          ml_torque_error(p1, a, t);
          if (!jm_torque_error(p2, a, t))
            for (int j = 0; j < 7; j++)
              p2[j] = HUGE_VAL;
          ad_analysis_free(a);
        } else
          for (int j = 0; j < 7; j++)
            p1[j] = p2[j] = HUGE_VAL;
        for (int j = 0; j < 7; j++) {
          own[(size_t)j * (size_t)draws + (size_t)d] = p1[j];
          jnt[(size_t)j * (size_t)draws + (size_t)d] = p2[j];
        }
        ad_trc_free(st);
        ad_trc_free(dy);
      }
      printf("  motion %d, %2.0f s:", mk[mi], li ? 10.0 : 2.0);
      for (int j = 0; j < 7; j++) {
        qsort(own + (size_t)j * (size_t)draws, (size_t)draws, sizeof(double), cmpd);
        qsort(jnt + (size_t)j * (size_t)draws, (size_t)draws, sizeof(double), cmpd);
        printf(" %s %.2f/%.2f | %.2f/%.2f;", mc_tnames[j], own[(size_t)j * (size_t)draws + (size_t)draws / 2],
               own[(size_t)j * (size_t)draws + (size_t)draws - 1],
               jnt[(size_t)j * (size_t)draws + (size_t)draws / 2],
               jnt[(size_t)j * (size_t)draws + (size_t)draws - 1]);
      }
      printf("\n");
      ad_vlab_trial_free(t);
    }
  free(own);
  free(jnt);
}
