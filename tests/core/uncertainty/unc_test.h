/* unc_test.h — the trial set-up the uncertainty coverage tests share
 * (test_unc_coverage.c: 3D markers; test_unc_2d.c: two calibrated
 * cameras): the virtual-lab subject and its motion, the simulated trial,
 * the analysis options of the paper's subject, and the count of frames
 * where a true series lies inside its band. Header-only test support
 * (static functions), not part of the product. */
#ifndef ARMDYN_TESTS_UNC_TEST_H
#define ARMDYN_TESTS_UNC_TEST_H

#include "ad_test.h"
#include "armdyn/analysis.h"
#include "armdyn/euler.h"
#include "armdyn/model.h"
#include "armdyn/uncertainty.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The torque components' names, in the order of the analysis' series. */
static const char *const unc_tnames[7] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                          "T21x2", "T32y2", "T32z2"};

/* The default subject and a 6 s motion: 0 lift, 1 reach (forward), 2 the
 * sideways reach to 90° of abduction (motion_lab.h, as core-kinematics-
 * chain's: rest 0.6 s, move 2.1 s, hold 0.6 s, back, rest), else random with
 * that seed; simulated at 60 Hz (360 frames, 30 static frames). Returns
 * NULL (the failure checked) when the motion or the simulation fails. */
static inline AdVlabTrial *unc_trial_new(AdVlabSubject *s, int motion)
{
  ad_vlab_subject_default(s, ad_v3(0.3, 0.5, 0.9));
  AdMotion mo;
  AdError err;
  if (motion == 0)
    AD_CHECK(ad_motion_lift(&mo, s->model.alpha, 6.0, &err) == AD_OK);
  else if (motion == 2)
    ml_motion_sideways(&mo, 6.0, 0.6, 2.1, 0.6);
  else if (motion == 1)
    AD_CHECK(ad_motion_reach(&mo, &s->model,
                             ad_v3_add(s->model.shoulder_centre, ad_v3(0.40, 0.05, -0.12)), 6.0,
                             &err) == AD_OK);
  else
    AD_CHECK(ad_motion_random(&mo, (unsigned)motion, 6.0, &err) == AD_OK);
  AdVlabTrial *t = NULL;
  AD_CHECK_MSG(ad_vlab_trial_new(&t, s, &mo, 60.0, 360, 30, &err) == AD_OK, "%s", err.message);
  return t;
}

/* Realisation rep of t (motion m) at sigma_m per coordinate, as the
 * coverage tests draw it: the static trial's 30 frames, then the dynamic
 * trial's 360, from one stream seeded by the condition and rep. Both
 * NULL-checked by the caller; freed with ad_trc_free. */
static inline void unc_realisation(AdTrc **st, AdTrc **dy, const AdVlabTrial *t, int motion,
                                   double sigma_m, int rep)
{
  AdRng rng;
  ad_rng_seed(&rng, 1000u + (unsigned)motion * 97u + (unsigned)(sigma_m * 1e4) * 13u +
                        (unsigned)rep);
  *st = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, sigma_m, &rng, 60.0);
  *dy = ml_trc_3d(t->markers, 360, 9, AD_MK_DYNAMIC, sigma_m, &rng, 60.0);
}

/* The benches' conditions: run(label, motion, σ, n_rep) on lift, reach,
 * the sideways reach, random 7 and random 11 at 1 and 3 mm, or on the
 * motion only ("m") and the noise level sigma_mm ("mm") names (NULL: all). */
static inline void unc_each_condition(const char *only, const char *sigma_mm, int n_rep,
                                      void (*run)(const char *, int, double, int))
{
  static const double sig[2] = {1e-3, 3e-3};
  static const char *const names[5] = {"lift", "reach", "sideways", "random 7", "random 11"};
  static const int motions[5] = {0, 1, 2, 7, 11};
  for (int m = 0; m < 5; m++)
    for (int k = 0; k < 2; k++)
      if ((!only || atoi(only) == motions[m]) &&
          (!sigma_mm || fabs(atof(sigma_mm) * 1e-3 - sig[k]) < 1e-6))
        run(names[m], motions[m], sig[k], n_rep);
}

/* The kinematics path the tests and benches run: the analysis' default,
 * or ARMDYN_UNC_PATH=consistent|rts to measure the other one. */
static inline AdKinPath unc_path(void)
{
  const char *v = getenv("ARMDYN_UNC_PATH");
  if (v && strcmp(v, "rts") == 0)
    return AD_KIN_RTS;
  if (v && strcmp(v, "consistent") == 0)
    return AD_KIN_CONSISTENT;
  return ad_analysis_default_options().path;
}

/* AdUncOptions.rts_nominal_levels for the tests and benches: the
 * default's, or ARMDYN_UNC_RTS_LEVELS=0|1|2|3 to measure another one. */
static inline int unc_rts_levels(int dflt)
{
  const char *v = getenv("ARMDYN_UNC_RTS_LEVELS");
  return v && v[0] >= '0' && v[0] <= '3' && !v[1] ? v[0] - '0' : dflt;
}

/* The analysis options of the virtual-lab subject (65 kg, 1.74 m, the
 * paper's anthropometry), on unc_path(). */
static inline AdAnalysisOptions unc_analysis_options(void)
{
  AdAnalysisOptions o = ad_analysis_default_options();
  o.path = unc_path();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  return o;
}

/* Counts the valid frames where the truth (7 per frame) lies in the bands
 * of series base … base + 6. */
static inline void unc_coverage(int in[7], int n[7], const AdUncResult *u, const AdAnalysis *a,
                                const double *truth, int base)
{
  for (int j = 0; j < 7; j++)
    for (size_t f = 0; f < a->n_frames; f++) {
      if (!a->valid[f])
        continue;
      size_t i = f * AD_UNC_N_SERIES + (size_t)(base + j);
      double v = truth[f * 7 + (size_t)j];
      in[j] += u->lo[i] <= v && v <= u->hi[i];
      n[j]++;
    }
}

/* The video set-up of test_unc_2d.c and bench-uncertainty's 2D mode: u2
 * (zeroed here) gets both cameras calibrated from the 1 m cube (cube,
 * AD_VLAB_CUBE_POINTS points) clicked with noise_px into clicks, which it
 * points to. Returns 0 when a camera's clicks or calibration fail (the
 * caller checks). */
static inline int unc_2d_calibrate(AdUnc2D *u2, double clicks[2][2 * AD_VLAB_CUBE_POINTS],
                                   const AdVec3 *cube, const AdVlabCamera cams[2],
                                   double noise_px, AdRng *rng)
{
  memset(u2, 0, sizeof *u2);
  u2->n_cams = 2;
  u2->dlt_options = ad_dlt_default_options();
  for (int c = 0; c < 2; c++) {
    if (ad_vlab_observe(&cams[c], cube, AD_VLAB_CUBE_POINTS, noise_px, rng, clicks[c]) !=
            AD_VLAB_CUBE_POINTS ||
        ad_dlt_calibrate(&u2->cams[c], NULL, NULL, cube, clicks[c], AD_VLAB_CUBE_POINTS,
                         &u2->dlt_options, NULL) != AD_OK)
      return 0;
    u2->ctrl_X[c] = cube;
    u2->ctrl_uv[c] = clicks[c];
    u2->n_ctrl[c] = AD_VLAB_CUBE_POINTS;
  }
  return 1;
}

/* The true hand end at frame f of t, as the analysis defines it (hand CoM
 * + A3 (−b3, 0, 0), analysis.c), from the exact q and qd: its position
 * (the trial's frame, m) and speed (m/s). */
static inline AdVec3 unc_true_hand(const AdVlabTrial *t, size_t f, double *speed)
{
  const double *q = t->q + f * 21, *qd = t->qd + f * 21;
  AdQuat e3 = ad_q_eul(q, AD_BODY_HAND);
  ad_quat_normalize(&e3);
  AdVec3 lever =
      ad_m3_mul_v(ad_quat_to_rot(e3), ad_v3(-t->subject.model.body[AD_BODY_HAND].b, 0, 0));
  AdVec3 omega = ad_quat_omega_ground(e3, ad_q_eul(qd, AD_BODY_HAND));
  *speed = ad_v3_norm(ad_v3_add(ad_q_pos(qd, AD_BODY_HAND), ad_v3_cross(omega, lever)));
  return ad_v3_add(ad_q_pos(q, AD_BODY_HAND), lever);
}

/* Per frame and torque component, over a condition's realisations: the
 * nominal's error (sum, sum of squares) and the band's variance, for the
 * true bias (the mean error) against the band's width. */
typedef struct {
  double *e1, *e2, *sd2;
  int *n;
  size_t n_frames;
} UncErrSums;

/* 0 when out of memory (then every call below does nothing). */
static inline int unc_err_init(UncErrSums *s, size_t n_frames)
{
  s->n_frames = n_frames;
  s->e1 = calloc(n_frames * 7 + 1, sizeof(double));
  s->e2 = calloc(n_frames * 7 + 1, sizeof(double));
  s->sd2 = calloc(n_frames * 7 + 1, sizeof(double));
  s->n = calloc(n_frames * 7 + 1, sizeof(int));
  return s->e1 && s->e2 && s->sd2 && s->n;
}

/* Adds realisation a (its bands u) against the true torques truth. */
static inline void unc_err_add(UncErrSums *s, const AdUncResult *u, const AdAnalysis *a,
                               const double *truth)
{
  for (size_t f = 0; s->e1 && s->e2 && s->sd2 && s->n && f < a->n_frames && f < s->n_frames; f++)
    for (int j = 0; a->valid[f] && j < 7; j++) {
      size_t q = f * 7 + (size_t)j;
      double e = a->torque[f * AD_NTORQUE + (size_t)j] - truth[q];
      double sd = u->sd[f * AD_UNC_N_SERIES + (size_t)(AD_UNC_SERIES_TORQUE + j)];
      s->e1[q] += e;
      s->e2[q] += e * e;
      s->sd2[q] += sd * sd;
      s->n[q]++;
    }
}

/* Prints per component the true bias (RMS over frames of the mean error,
 * less that mean's own scatter), the RMS error and the band's RMS SD, N·m:
 * the band is calibrated when the last two agree. Frees s. */
static inline void unc_err_print_free(UncErrSums *s)
{
  printf(" true bias / RMS error / band SD (N.m)");
  for (int j = 0; s->e1 && s->e2 && s->sd2 && s->n && j < 7; j++) {
    double b2 = 0.0, mse = 0.0, v2 = 0.0;
    int m = 0;
    for (size_t f = 0; f < s->n_frames; f++) {
      size_t q = f * 7 + (size_t)j;
      int c = s->n[q];
      if (c < 2)
        continue;
      double mu = s->e1[q] / c, var = (s->e2[q] - c * mu * mu) / (c - 1);
      b2 += mu * mu - var / c;
      mse += s->e2[q] / c;
      v2 += s->sd2[q] / c;
      m++;
    }
    if (m > 0)
      printf(" %s %.4f/%.4f/%.4f", unc_tnames[j], sqrt(fmax(b2 / m, 0.0)), sqrt(mse / m),
             sqrt(v2 / m));
  }
  printf("\n");
  free(s->e1);
  free(s->e2);
  free(s->sd2);
  free(s->n);
}

/* The peaks' and the workspace volume's coverage: how often the truth lies
 * in its band (in of n), and in units of the band's SD s = (hi − lo) / 2z
 * (z of the default 95 %) the nominal's error outwards e = sign ×
 * (value − truth) (sign +1 for a largest value, −1 for a smallest, so that
 * e > 0 is a peak beyond the true one; sum e/s, sum (e/s)²) and the band
 * centre's c = sign × ((lo + hi)/2 − truth) (sum c/s, sum (c/s)²): bias
 * against spread. */
typedef struct {
  int in, n;
  double e1, e2, c1, c2;
} UncPeakTally;

static inline void unc_peak_tally(UncPeakTally *t, const AdUncScalar *b, double truth,
                                  double sign)
{
  if (!isfinite(truth) || !isfinite(b->lo) || !isfinite(b->hi))
    return;
  double s = (b->hi - b->lo) / (2.0 * 1.959964), e = sign * (b->value - truth);
  double c = sign * (0.5 * (b->lo + b->hi) - truth);
  t->in += b->lo <= truth && truth <= b->hi;
  t->n++;
  if (s > 0.0) {
    t->e1 += e / s;
    t->e2 += e * e / (s * s);
    t->c1 += c / s;
    t->c2 += c * c / (s * s);
  }
}

/* Adds u's tally to t. */
static inline void unc_peak_add(UncPeakTally *t, const UncPeakTally *u)
{
  t->in += u->in;
  t->n += u->n;
  t->e1 += u->e1;
  t->e2 += u->e2;
  t->c1 += u->c1;
  t->c2 += u->c2;
}

/* Prints "name in% (mean and RMS of e/s, of c/s)". */
static inline void unc_peak_print(const char *name, const UncPeakTally *t)
{
  int n = t->n > 0 ? t->n : 1;
  printf(" %s %.1f %% of %d (e/s %+.2f rms %.2f, centre %+.2f rms %.2f)", name,
         100.0 * t->in / n, t->n, t->e1 / n, sqrt(t->e2 / n), t->c1 / n, sqrt(t->c2 / n));
}

/* qsort's order of doubles, ascending. */
static inline int unc_cmp_double(const void *x, const void *y)
{
  double a = *(const double *)x, b = *(const double *)y;
  return (a > b) - (a < b);
}

#endif
