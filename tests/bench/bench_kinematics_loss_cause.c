/* bench_kinematics_loss_cause.c — the experiment --loss-cause [draws] of
 * bench-kinematics-matrix-cells (issue 9): why the default loses, as the
 * mean over noise draws, to the old angle smoothing on the 10 s random
 * motions and to raw on the 2 s forward reach (bench-kinematics-matrix
 * --means). On a Cardan and a rotation-vector random motion (10 s) at
 * 0.5 px and 1 mm, and the 2 s forward reach at 0.5 px, 1 and 3 mm (3 cm
 * clusters, the means' seeds) it analyses each draw with the default at
 * GCV's marker cut-offs, at those cut-offs scaled by 0.5–0.85
 * (AdSmoothOptions.marker_cutoff_hz), at fixed cut-offs common to all
 * markers, and with angle smoothing and rts, and prints the mean error in
 * % of each component's own range with the cut-offs chosen: whether a
 * narrower band on the markers — chosen knowing the truth — reaches what
 * smoothing in joint space reaches. */
#include "bench_kinematics_matrix_cells.h"

#include "armdyn/analysis.h"
#include "armdyn/smooth.h"
#include "motion_lab.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { NVAR = 12 };

/* GCV's cut-off of each of the 27 dynamic marker coordinates of dy. */
static int gcv_cutoffs(double fc[27], const AdTrc *dy, size_t n)
{
  AdSmoother *w = ad_smoother_new(n);
  double *y = malloc(sizeof(double) * 3 * n), *s = malloc(sizeof(double) * 3 * n);
  unsigned char *pres = malloc(n), *val = malloc(n);
  int ok = w && y && s && pres && val;
  AdSmoothOptions o = ad_analysis_default_options().smooth;
  for (int k = 0; ok && k < 9; k++) {
    for (size_t f = 0; f < n; f++) {
      pres[f] = (unsigned char)ad_trc_is_valid(dy, f, (size_t)k);
      AdVec3 p = pres[f] ? ad_trc_point(dy, f, (size_t)k) : ad_v3(0, 0, 0);
      y[f] = p.x;
      y[n + f] = p.y;
      y[2 * n + f] = p.z;
    }
    AdSmoothReport rep[3];
    ok = ad_smooth_many(w, &o, 60.0, n, 3, y, pres, s, NULL, NULL, val, rep, NULL) == AD_OK;
    for (int c = 0; ok && c < 3; c++)
      fc[3 * k + c] = rep[c].cutoff_hz;
  }
  ad_smoother_free(w);
  free(y);
  free(s);
  free(pres);
  free(val);
  return ok;
}

static int cmpd(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

void mc_loss_cause_experiment(int draws)
{
  /* motion, length s, noise index of the matrix (0 = 0.5 px, 3 = 1 mm, 4 = 3 mm) */
  static const struct {
    int k;
    double dur;
    int ni;
  } cs[7] = {{0, 10.0, 0}, {0, 10.0, 3}, {12, 10.0, 0}, {12, 10.0, 3},
             {21, 2.0, 0},  {21, 2.0, 3},  {21, 2.0, 4}};
  static const double px_of[5] = {0.5, 1.0, 2.0, 0.0, 0.0}, mm_of[5] = {0, 0, 0, 1e-3, 3e-3};
  static const char *const nn[5] = {"0.5 px", "1 px", "2 px", "1 mm", "3 mm"};
  static const double scale[4] = {0.85, 0.7, 0.6, 0.5}, fixed[4] = {2.0, 3.0, 4.0, 6.0};
  static const char *const vname[NVAR] = {
      "default (GCV)", "default, GCV x 0.85", "default, GCV x 0.7", "default, GCV x 0.6",
      "default, GCV x 0.5", "default, 2 Hz", "default, 3 Hz", "default, 4 Hz",
      "default, 6 Hz", "raw (GCV)", "angle smoothing (GCV)", "rts (ML)"};
  printf("# why the default loses to angle smoothing on the random motions: mean of %d draws, "
         "%% of own range, 3 cm clusters, static %zu frames\n",
         draws, mc_static_frames);
  for (int ci = 0; ci < 7; ci++) {
        int ni = cs[ci].ni, lix = cs[ci].dur > 5.0;
        AdVlabSubject s;
        mc_subject(&s, 0.03);
        const char *name = "";
        AdVlabTrial *t = mc_matrix_trial(&s, cs[ci].k, cs[ci].dur, &name);
        if (!t)
          continue;
        double sum[NVAR][7] = {{0}}, fcs[27 * 64];
        int nfc = 0, good = 0;
        for (int d = 0; d < draws; d++) {
          /* the seeds of bench-kinematics-matrix --means (ri = 1; lix 1 = 10 s) */
          AdRng rng;
          ad_rng_seed(&rng, 1000u + (uint64_t)(100 * ni + 10 + lix) +
                                (uint64_t)cs[ci].k * 7919u + (uint64_t)d * 1000003u);
          AdTrc *st, *dy;
          ml_measure(&st, &dy, t, px_of[ni], mm_of[ni], &rng);
          double fc[27];
          if (!st || !dy || !gcv_cutoffs(fc, dy, t->n_frames)) {
            ad_trc_free(st);
            ad_trc_free(dy);
            continue;
          }
          for (int c = 0; c < 27 && nfc < 27 * 64; c++)
            fcs[nfc++] = fc[c];
          double pct[NVAR][7];
          int all = 1;
          for (int v = 0; v < NVAR; v++) {
            AdAnalysisOptions o = ad_analysis_default_options();
            o.mass_kg = 65.0;
            o.height_m = 1.74;
            o.anthropometry = AD_ANTHRO_PAPER;
            o.path = v == 9 ? AD_KIN_RAW : v == 10 ? AD_KIN_ANGLE_SMOOTHING
                     : v == 11 ? AD_KIN_RTS : AD_KIN_CONSISTENT;
            double fcv[27];
            if (v >= 1 && v <= 4) {
              for (int c = 0; c < 27; c++)
                fcv[c] = fc[c] * scale[v - 1];
              o.smooth.marker_cutoff_hz = fcv;
            } else if (v >= 5 && v <= 8) {
              o.smooth.method = AD_SMOOTH_SPLINE_CUTOFF;
              o.smooth.cutoff_hz = fixed[v - 5];
            }
            AdAnalysis *a = NULL;
            if (ad_analysis_run(&a, st, dy, &o, NULL) == AD_OK) {
              ml_torque_error(pct[v], a, t);
              ad_analysis_free(a);
            } else
              all = 0;
          }
          ad_trc_free(st);
          ad_trc_free(dy);
          if (!all)
            continue;
          good++;
          for (int v = 0; v < NVAR; v++)
            for (int j = 0; j < 7; j++)
              sum[v][j] += pct[v][j];
        }
        qsort(fcs, (size_t)nfc, sizeof *fcs, cmpd);
        printf("\n## %s (motion %d), %.0f s, %s: %d draws; GCV marker cut-offs min / median / "
               "max %.2f / %.2f / %.2f Hz\n\n| variant |",
               name, cs[ci].k, cs[ci].dur, nn[ni], good,
               nfc ? fcs[0] : (double)NAN, nfc ? fcs[nfc / 2] : (double)NAN,
               nfc ? fcs[nfc - 1] : (double)NAN);
        for (int j = 0; j < 7; j++)
          printf(" %s |", mc_tnames[j]);
        printf("\n|---|---|---|---|---|---|---|---|\n");
        double best[7];
        for (int j = 0; j < 7; j++)
          best[j] = HUGE_VAL;
        for (int v = 0; v < NVAR; v++) {
          printf("| %s |", vname[v]);
          for (int j = 0; j < 7; j++) {
            double m = good ? sum[v][j] / good : (double)NAN;
            printf(" %.3f |", m);
            if (v < 9)
              best[j] = fmin(best[j], m);
          }
          printf("\n");
        }
        printf("| best default row (oracle) |");
        for (int j = 0; j < 7; j++)
          printf(" %.3f |", best[j]);
        printf("\n");
        fflush(stdout);
        ad_vlab_trial_free(t);
  }
}
