/* test_static_length.c — the analysis's warning on a short static trial
 * (issue 9, AdAnalysis.static_s and static_short, analysis.h).
 *  1. The static trial's length is its frames averaged ÷ its frame rate,
 *     by hand: 30 frames at 60 Hz are 0.5 s (warned), 119 at 60 Hz are
 *     1.983 s (warned), 120 at 60 Hz and 100 at 50 Hz are 2 s (not
 *     warned), 150 at 100 Hz are 1.5 s (warned), 600 at 120 Hz 5 s (not).
 *  2. Frames where a marker is missing are not averaged: 150 frames at
 *     60 Hz with the lateral epicondyle missing from the first 90 are 1 s
 *     (warned); with it missing from 20 of them 2.17 s (not warned).
 *  3. Why it warns (virtual lab, exact dynamic trial, 2 mm of isotropic
 *     noise on the static markers, 32 draws): the arm frame's RMS turn
 *     about its long axis with a 30-frame static trial is about twice
 *     (√(120/30)) that of a 120-frame one; the check asks > 1.4×. */
#include "motion_lab.h"

#include "armdyn/analysis.h"
#include "armdyn/motions.h"

#include <stdio.h>

static int failures;

static void check(int ok, const char *what, double got, double want)
{
  if (!ok) {
    fprintf(stderr, "FAIL %s: got %.15g, want %.15g\n", what, got, want);
    failures++;
  }
}

/* t's static pose for n frames at rate_hz with sigma_m of noise; role
 * `gap` (or −1) missing from frames [0, n_gap). */
static AdTrc *static_trc(const AdVlabTrial *t, size_t n, double rate_hz, double sigma_m,
                         AdRng *rng, int gap, size_t n_gap)
{
  AdVec3 *sm = malloc(sizeof(AdVec3) * n * AD_MK_N_ROLES);
  if (!sm)
    return NULL;
  for (size_t i = 0; i < n; i++)
    memcpy(sm + i * AD_MK_N_ROLES, t->static_markers, sizeof(AdVec3) * AD_MK_N_ROLES);
  AdTrc *trc = ml_trc_3d(sm, n, AD_MK_N_ROLES, 0, sigma_m, rng, rate_hz);
  free(sm);
  for (size_t f = 0; trc && gap >= 0 && f < n_gap; f++)
    ad_trc_set_missing(trc, f, (size_t)gap);
  return trc;
}

static AdAnalysis *analyse(const AdVlabTrial *t, const AdTrc *st)
{
  AdTrc *dy = ml_trc_3d(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, 0.0, NULL, 60.0);
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  AdAnalysis *a = NULL;
  AdError err;
  ad_error_clear(&err);
  if (!st || !dy || ad_analysis_run(&a, st, dy, &o, &err) != AD_OK) {
    fprintf(stderr, "FAIL: analysis: %s\n", err.message);
    failures++;
    a = NULL;
  }
  ad_trc_free(dy);
  return a;
}

static void length_case(const AdVlabTrial *t, size_t n, double rate, int gap, size_t n_gap,
                        double want_s)
{
  AdTrc *st = static_trc(t, n, rate, 0.0, NULL, gap, n_gap);
  AdAnalysis *a = analyse(t, st);
  ad_trc_free(st);
  if (!a)
    return;
  char what[128];
  snprintf(what, sizeof what, "%zu static frames at %g Hz, %zu missing: length (s)", n, rate,
           n_gap);
  check(fabs(a->static_s - want_s) < 1e-12, what, a->static_s, want_s);
  snprintf(what, sizeof what, "%zu static frames at %g Hz, %zu missing: warned", n, rate, n_gap);
  check(a->static_short == (want_s < 2.0), what, a->static_short, want_s < 2.0);
  ad_analysis_free(a);
}

/* RMS over draws of the static arm frame's turn about its long axis, deg. */
static double arm_turn_rms(const AdVlabTrial *t, size_t n_static, int draws)
{
  AdJointState js;
  memset(&js, 0, sizeof js);
  memcpy(js.angle, t->subject.static_angle, sizeof js.angle);
  AdFkResult fk;
  ad_fk_solve(&t->subject.model, &js, &fk, NULL);
  double ss = 0.0;
  for (int d = 0; d < draws; d++) {
    AdRng rng;
    ad_rng_seed(&rng, 900u + (uint64_t)d);
    AdTrc *st = static_trc(t, n_static, 60.0, 2e-3, &rng, -1, 0);
    AdProtocol p = ad_protocol_default();
    AdStaticTrial sr;
    AdStatus ok = st ? ad_static_trial_build(&sr, st, &p, AD_SIDE_RIGHT, NULL) : AD_ERR_NOMEM;
    ad_trc_free(st);
    if (ok != AD_OK)
      return NAN;
    AdMat3 r = ad_m3_mul(ad_m3_transpose(fk.R[0]), sr.R_ground_anat[0]);
    double x = 180.0 / AD_PI * 0.5 * (r.m[2][1] - r.m[1][2]);
    ss += x * x;
  }
  return sqrt(ss / draws);
}

int main(void)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdMotion mo;
  AdVlabTrial *t = NULL;
  if (ad_motion_lift(&mo, s.model.alpha, 0.5, NULL) != AD_OK ||
      ad_vlab_trial_new(&t, &s, &mo, 60.0, 30, 1, NULL) != AD_OK) {
    fprintf(stderr, "FAIL: no virtual-lab trial\n");
    return 1;
  }
  length_case(t, 30, 60.0, -1, 0, 0.5);
  length_case(t, 119, 60.0, -1, 0, 119.0 / 60.0);
  length_case(t, 120, 60.0, -1, 0, 2.0);
  length_case(t, 100, 50.0, -1, 0, 2.0);
  length_case(t, 150, 100.0, -1, 0, 1.5);
  length_case(t, 600, 120.0, -1, 0, 5.0);
  length_case(t, 150, 60.0, AD_MK_ELBOW_LAT, 90, 1.0);
  length_case(t, 150, 60.0, AD_MK_ELBOW_LAT, 20, 130.0 / 60.0);
  double short_rms = arm_turn_rms(t, 30, 32), long_rms = arm_turn_rms(t, 120, 32);
  printf("arm frame turn about its axis, RMS of 32 draws (2 mm static noise): 30 frames %.3f°, "
         "120 frames %.3f° (x%.2f)\n",
         short_rms, long_rms, short_rms / long_rms);
  check(short_rms > 1.4 * long_rms, "30-frame static's arm turn over the 120-frame one's",
        short_rms / long_rms, 2.0);
  ad_vlab_trial_free(t);
  if (failures)
    return 1;
  printf("static trial length: ok\n");
  return 0;
}
