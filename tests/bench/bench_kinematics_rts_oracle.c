/* bench_kinematics_rts_oracle.c — the experiment --rts-oracle of the
 * benchmark bench-kinematics-matrix-cells (issue 9): can any choice of the
 * rts smoother's bandwidth beat the default on the matrix's point-to-point
 * cells where rts's worst case is worse? The lift and the two reaches (2 s
 * and 10 s, clusters of 2, 3 and 5 cm) are measured with the matrix's own
 * seeds at 0.5, 1 and 2 px and analysed by the default (GCV), by rts with
 * its maximum-likelihood noise, and by rts with one fixed cut-off for every
 * coordinate (2–16 Hz). The oracle row takes, per condition and component,
 * the best fixed cut-off (it knows the truth). Printed per noise: the worst
 * over the conditions of each, in % of the joint's net moment range
 * (joint_metric.h) and of the component's own range. --rts-spread [draws]:
 * the same conditions over many noise draws (own seeds), default against
 * rts at the matrix's 5 noise models: per component, the largest over
 * conditions of the median over draws
 * and of the largest draw, and in how many condition-components rts's
 * median is above the default's — whether the matrix's single draw per
 * condition decides its worst cells. */
#include "bench_kinematics_matrix_cells.h"

#include "armdyn/analysis.h"
#include "joint_metric.h"
#include "motion_lab.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int run(double own[7], double jnt[7], const AdVlabTrial *t, const AdTrc *st,
               const AdTrc *dy, AdKinPath path, double fc)
{
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  o.path = path;
  if (fc > 0.0) {
    o.smooth.method = AD_SMOOTH_SPLINE_CUTOFF;
    o.smooth.cutoff_hz = fc;
  }
  AdAnalysis *a = NULL;
  if (ad_analysis_run(&a, st, dy, &o, NULL) != AD_OK) {
    for (int j = 0; j < 7; j++)
      own[j] = jnt[j] = HUGE_VAL;
    return 0;
  }
  ml_torque_error(own, a, t);
  jm_torque_error(jnt, a, t);
  ad_analysis_free(a);
  return 1;
}

void mc_rts_oracle_experiment(void)
{
  static const double fcs[8] = {2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 11.0, 16.0};
  static const double px[3] = {0.5, 1.0, 2.0};
  static const double radii[3] = {0.02, 0.03, 0.05};
  static const int mk[3] = {20, 21, 22};
  static const char *const rows[4] = {"default (GCV)", "rts (ML)", "rts, best fixed cut-off",
                                      "default, best fixed cut-off"};
  printf("# rts oracle: worst over the lift and reaches (2 s, 10 s; 2/3/5 cm; matrix seeds) of "
         "the joint measure | own range, %%\n");
  for (int ni = 0; ni < 3; ni++) {
    double wj[4][7] = {{0}}, wo[4][7] = {{0}};
    for (int mi = 0; mi < 3; mi++)
      for (int ri = 0; ri < 3; ri++)
        for (int li = 0; li < 2; li++) {
          AdVlabSubject s;
          mc_subject(&s, radii[ri]);
          AdVlabTrial *t = mc_trial(&s, mk[mi], li ? 10.0 : 2.0, 0.0);
          if (!t)
            continue;
          AdRng rng;
          ad_rng_seed(&rng, 1000u + (uint64_t)(100 * ni + 10 * ri + li) + (uint64_t)mk[mi] * 7919u);
          AdTrc *st, *dy;
          ml_measure(&st, &dy, t, px[ni], 0.0, &rng);
          double o[7], jn[7], bo[2][7], bj[2][7];
          for (int j = 0; j < 7; j++)
            bo[0][j] = bj[0][j] = bo[1][j] = bj[1][j] = HUGE_VAL;
          for (int p = 0; p < 2; p++) {
            run(o, jn, t, st, dy, p ? AD_KIN_RTS : AD_KIN_CONSISTENT, 0.0);
            for (int j = 0; j < 7; j++) {
              wo[p][j] = fmax(wo[p][j], o[j]);
              wj[p][j] = fmax(wj[p][j], jn[j]);
            }
            for (int c = 0; c < 8; c++) {
              run(o, jn, t, st, dy, p ? AD_KIN_CONSISTENT : AD_KIN_RTS, fcs[c]);
              for (int j = 0; j < 7; j++) {
                bo[p][j] = fmin(bo[p][j], o[j]);
                bj[p][j] = fmin(bj[p][j], jn[j]);
              }
            }
          }
          for (int p = 0; p < 2; p++)
            for (int j = 0; j < 7; j++) {
              wo[2 + p][j] = fmax(wo[2 + p][j], bo[p][j]);
              wj[2 + p][j] = fmax(wj[2 + p][j], bj[p][j]);
            }
          ad_trc_free(st);
          ad_trc_free(dy);
          ad_vlab_trial_free(t);
        }
    printf("\n## %.1f px\n\n| path | T10x1 | T10y1 | T10z1 | T12y1 | T21x2 | T32y2 | T32z2 |\n"
           "|---|---|---|---|---|---|---|---|\n",
           px[ni]);
    for (int r = 0; r < 4; r++) {
      printf("| %s |", rows[r]);
      for (int j = 0; j < 7; j++)
        printf(" %.2f / %.2f |", wj[r][j], wo[r][j]);
      printf("\n");
    }
    fflush(stdout);
  }
}

static int cmpd(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

void mc_rts_spread_experiment(int draws)
{
  /* the matrix's noise models: pixel noise through the cameras, or 3D noise on the dynamic
   * markers (static exact) */
  static const double px[5] = {0.5, 1.0, 2.0, 0.0, 0.0}, mm[5] = {0, 0, 0, 1.0, 3.0};
  static const char *const nname[5] = {"0.5 px", "1 px", "2 px", "1 mm", "3 mm"};
  static const double radii[3] = {0.02, 0.03, 0.05};
  static const int mk[3] = {20, 21, 22};
  printf("# default vs rts over %d draws: lift and reaches (2 s, 10 s; 2/3/5 cm), joint "
         "measure %%\n",
         draws);
  double *e = malloc(sizeof(double) * (size_t)draws * 2 * 7);
  for (int ni = 0; e && ni < 5; ni++) {
    double wmed[2][7] = {{0}}, wmax[2][7] = {{0}};
    int above = 0, cells = 0;
    for (int mi = 0; mi < 3; mi++)
      for (int ri = 0; ri < 3; ri++)
        for (int li = 0; li < 2; li++) {
          AdVlabSubject s;
          mc_subject(&s, radii[ri]);
          AdVlabTrial *t = mc_trial(&s, mk[mi], li ? 10.0 : 2.0, 0.0);
          if (!t)
            continue;
          for (int d = 0; d < draws; d++) {
            AdRng rng;
            ad_rng_seed(&rng, 8000u + (uint64_t)(d * 97 + ni * 31 + mi * 11 + ri * 5 + li));
            AdTrc *st, *dy;
            ml_measure(&st, &dy, t, px[ni], mm[ni] * 1e-3, &rng);
            for (int p = 0; p < 2; p++) {
              double o[7], jn[7];
              run(o, jn, t, st, dy, p ? AD_KIN_RTS : AD_KIN_CONSISTENT, 0.0);
              for (int j = 0; j < 7; j++)
                e[((size_t)p * 7 + (size_t)j) * (size_t)draws + (size_t)d] = jn[j];
              /* a draw 3 × the noise level's bar or more: name it */
              double big = 0.0;
              for (int j = 0; j < 7; j++)
                big = fmax(big, jn[j]);
              if (big > (px[ni] > 0.0 ? 30.0 * px[ni] : 10.0 * mm[ni]))
                fprintf(stderr, "%s %s: motion %d, %.0f cm, %.0f s, draw %d: worst %.1f %%\n",
                        p ? "rts" : "default", nname[ni], mk[mi], radii[ri] * 100,
                        li ? 10.0 : 2.0, d, big);
            }
            ad_trc_free(st);
            ad_trc_free(dy);
          }
          for (int j = 0; j < 7; j++) {
            double med[2];
            for (int p = 0; p < 2; p++) {
              double *col = e + ((size_t)p * 7 + (size_t)j) * (size_t)draws;
              qsort(col, (size_t)draws, sizeof *col, cmpd);
              med[p] = col[draws / 2];
              wmed[p][j] = fmax(wmed[p][j], med[p]);
              wmax[p][j] = fmax(wmax[p][j], col[draws - 1]);
            }
            above += med[1] > med[0];
            cells++;
          }
          ad_vlab_trial_free(t);
        }
    printf("\n## %s: rts's median above the default's in %d of %d condition-components\n\n"
           "| path | stat | T10x1 | T10y1 | T10z1 | T12y1 | T21x2 | T32y2 | T32z2 |\n"
           "|---|---|---|---|---|---|---|---|---|\n",
           nname[ni], above, cells);
    for (int p = 0; p < 2; p++)
      for (int k = 0; k < 2; k++) {
        printf("| %s | %s |", p ? "rts" : "default",
               k ? "worst largest draw" : "worst median over draws");
        for (int j = 0; j < 7; j++)
          printf(" %.2f |", k ? wmax[p][j] : wmed[p][j]);
        printf("\n");
      }
    fflush(stdout);
  }
  free(e);
}
