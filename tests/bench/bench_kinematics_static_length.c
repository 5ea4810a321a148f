/* bench_kinematics_static_length.c — the experiment --static of the
 * benchmark bench-kinematics-matrix-cells (issue 9): how the static trial's
 * length sets the arm frame's error and the worst torque errors. The
 * matrix's 10 s lift and reaches (motions 20–22), clusters of 2, 3 and
 * 5 cm, are measured with static trials of 15 to 600 frames at 60 Hz
 * (0.25–10 s), through the cameras with 0.5, 1 and 2 px of noise, or as 3D
 * markers with 1 and 3 mm of isotropic noise on the static trial as well as
 * the dynamic one. The calibration and the dynamic trial of each draw are
 * the same for every length (their own seeds), so the rows differ only by
 * the static trial. Printed per noise and length: the static trial's arm
 * frame error about the arm's long axis (median and largest |x|, degrees)
 * and the largest torque error over motions, clusters and draws (in % of
 * the component's own range and of its joint's net moment, joint_metric.h),
 * for T10y1 and for the worst component. It chose AD_STATIC_MIN_S. */
#include "bench_kinematics_matrix_cells.h"

#include "armdyn/analysis.h"
#include "joint_metric.h"
#include "motion_lab.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The static trial's anatomical arm frame against the truth: rotation
 * about the arm's long axis (x of the small-angle rotation vector), deg. */
static double arm_frame_x_deg(const AdAnalysis *a, const AdVlabTrial *t)
{
  AdJointState js;
  memset(&js, 0, sizeof js);
  memcpy(js.angle, t->subject.static_angle, sizeof js.angle);
  AdFkResult fk;
  ad_fk_solve(&t->subject.model, &js, &fk, NULL);
  AdMat3 r = ad_m3_mul(ad_m3_transpose(fk.R[0]), a->static_trial.R_ground_anat[0]);
  return 180.0 / AD_PI * 0.5 * (r.m[2][1] - r.m[1][2]);
}

/* t's static pose held for n frames (every frame the same exact markers). */
static AdVec3 *static_frames(const AdVlabTrial *t, size_t n)
{
  AdVec3 *sm = malloc(sizeof(AdVec3) * n * AD_MK_N_ROLES);
  for (size_t i = 0; sm && i < n; i++)
    memcpy(sm + i * AD_MK_N_ROLES, t->static_markers, sizeof(AdVec3) * AD_MK_N_ROLES);
  return sm;
}

static int cmpd(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

void mc_static_experiment(int draws)
{
  static const size_t lens[8] = {15, 30, 60, 90, 120, 180, 300, 600};
  static const double px[5] = {0.5, 1.0, 2.0, 0.0, 0.0}, mm[5] = {0, 0, 0, 1e-3, 3e-3};
  static const char *const nname[5] = {"0.5 px", "1 px", "2 px", "1 mm", "3 mm"};
  static const int mk[3] = {20, 21, 22};
  static const double radii[3] = {0.02, 0.03, 0.05};
  printf("# static trial length (10 s lift and reaches, clusters 2/3/5 cm, %d draws each; "
         "static noisy like the dynamic trial)\n\n"
         "| noise | static frames | s | arm frame x median / max deg | T10y1 worst own | "
         "T10y1 worst joint | worst own (component) | worst joint (component) |\n"
         "|---|---|---|---|---|---|---|---|\n",
         draws);
  int ncase = 3 * 3 * draws;
  double *ax = malloc(sizeof(double) * (size_t)ncase);
  AdVlabTrial *trials[3][3];
  for (int mi = 0; mi < 3; mi++)
    for (int ri = 0; ri < 3; ri++) {
      AdVlabSubject s;
      mc_subject(&s, radii[ri]);
      trials[mi][ri] = mc_trial(&s, mk[mi], 10.0, 0.0);
    }
  for (int ni = 0; ax && ni < 5; ni++)
    for (int li = 0; li < 8; li++) {
      double own[7] = {0}, jnt[7] = {0};
      int nax = 0;
      for (int mi = 0; mi < 3; mi++)
        for (int ri = 0; ri < 3; ri++)
          for (int d = 0; d < draws; d++) {
            const AdVlabTrial *t = trials[mi][ri];
            if (!t)
              continue;
            uint64_t seed = 5000u + (uint64_t)(ni * 1000 + mi * 100 + ri * 10 + d);
            AdRng rcal, rdyn, rst;
            ad_rng_seed(&rcal, seed);
            ad_rng_seed(&rdyn, seed + 77777u);
            ad_rng_seed(&rst, seed + 55555u);
            AdVec3 *sm = static_frames(t, lens[li]);
            AdTrc *st = NULL, *dy = NULL;
            if (px[ni] > 0.0) {
              AdVlabCamera cams[2];
              AdDltCamera dlt[2];
              ml_cameras(cams);
              ml_calibrate(dlt, cams, px[ni], &rcal);
              st = sm ? ml_reconstruct(sm, lens[li], AD_MK_N_ROLES, 0, dlt, cams, px[ni], &rst,
                                       60.0, NULL)
                      : NULL;
              dy = ml_reconstruct(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, dlt, cams, px[ni],
                                  &rdyn, 60.0, NULL);
            } else {
              st = sm ? ml_trc_3d(sm, lens[li], AD_MK_N_ROLES, 0, mm[ni], &rst, 60.0) : NULL;
              dy = ml_trc_3d(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, mm[ni], &rdyn, 60.0);
            }
            free(sm);
            AdAnalysisOptions o = ad_analysis_default_options();
            o.mass_kg = 65.0;
            o.height_m = 1.74;
            o.anthropometry = AD_ANTHRO_PAPER;
            AdAnalysis *a = NULL;
            double p1[7], p2[7];
            if (st && dy && ad_analysis_run(&a, st, dy, &o, NULL) == AD_OK) {
              ml_torque_error(p1, a, t);
              jm_torque_error(p2, a, t);
              ax[nax++] = fabs(arm_frame_x_deg(a, t));
              ad_analysis_free(a);
            } else
              for (int j = 0; j < 7; j++)
                p1[j] = p2[j] = HUGE_VAL;
            for (int j = 0; j < 7; j++) {
              own[j] = fmax(own[j], p1[j]);
              jnt[j] = fmax(jnt[j], p2[j]);
            }
            ad_trc_free(st);
            ad_trc_free(dy);
          }
      int jo = 0, jj = 0;
      for (int j = 1; j < 7; j++) {
        jo = own[j] > own[jo] ? j : jo;
        jj = jnt[j] > jnt[jj] ? j : jj;
      }
      qsort(ax, (size_t)nax, sizeof *ax, cmpd);
      printf("| %s | %zu | %.2f | %.2f / %.2f | %.2f | %.2f | %.2f (%s) | %.2f (%s) |\n",
             nname[ni], lens[li], (double)lens[li] / 60.0, nax ? ax[nax / 2] : (double)NAN,
             nax ? ax[nax - 1] : (double)NAN, own[1], jnt[1], own[jo], mc_tnames[jo], jnt[jj],
             mc_tnames[jj]);
      fflush(stdout);
    }
  for (int mi = 0; mi < 3; mi++)
    for (int ri = 0; ri < 3; ri++)
      ad_vlab_trial_free(trials[mi][ri]);
  free(ax);
}
