/* The RTS kinematics' bootstrap base (core/src/uncertainty/model_base.c,
 * issue 16): the model's 9 dynamic markers at the nominal RTS pose, put
 * back into the trial's own frame, against the virtual lab's TRUE marker
 * paths — on a right arm in the default lab axes and on a left arm
 * recorded in a lab whose Y points up and whose −Z the subject faces (the
 * right arm's trial mirrored and written in those axes), at 1 and 3 mm of
 * noise. The base must lie closer to the truth than the measured markers
 * do (it is a smoothed estimate) and within the noise of the measured
 * ones; a mapping with the lab axes left out or wrong lands decimetres
 * away and must be refused (the function's own check).
 * Each also with the whole arm and its shoulder marker moved by centimetres
 * (the moving shoulder, moving_base.h: the model's markers must follow the
 * shoulder's path). */
#include "ad_test.h"
#include "armdyn/lab_axes.h"
#include "motion_lab.h"
#include "unc_internal.h"
#include "unc_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* RMS per coordinate of a − b over dy's valid frames of the nominal. */
static double rms_diff(const AdTrc *x, const AdTrc *y, const AdAnalysis *a, const AdProtocol *p)
{
  double ss = 0.0;
  size_t n = 0;
  for (size_t f = 0; f < a->n_frames; f++)
    for (int k = 0; a->valid[f] && k < 9; k++) {
      int m = ad_trc_find(x, p->name[AD_MK_DYNAMIC + k]);
      if (m < 0)
        continue;
      AdVec3 d = ad_v3_sub(ad_trc_point(x, f, (size_t)m), ad_trc_point(y, f, (size_t)m));
      ss += ad_v3_dot(d, d);
      n += 3;
    }
  return n ? sqrt(ss / (double)n) : (double)NAN;
}

/* The dynamic trial of t with the whole arm and its shoulder marker SHO
 * (at its static place) moved by d(t) (m): centimetres along all three
 * axes, so that the moving shoulder's path (moving_base.h) matters;
 * sigma_m of noise on every marker (0: exact). */
static AdTrc *moved_trial(const AdVlabTrial *t, double sigma_m, AdRng *rng)
{
  AdTrc *x = ad_trc_new(360, 10, 60.0);
  if (!x)
    return NULL;
  AdProtocol p = ad_protocol_default();
  for (int k = 0; k < 9; k++)
    ad_trc_set_name(x, (size_t)k, p.name[AD_MK_DYNAMIC + k]);
  ad_trc_set_name(x, 9, p.name[AD_MK_SHOULDER]);
  for (size_t f = 0; f < 360; f++) {
    double u = (double)f / 60.0;
    AdVec3 d = ad_v3(0.03 * sin(2.0 * AD_PI * 0.4 * u), 0.02 * sin(2.0 * AD_PI * 0.25 * u + 1.0),
                     0.015 * sin(2.0 * AD_PI * 0.3 * u + 2.0));
    for (size_t k = 0; k < 10; k++) {
      AdVec3 q = ad_v3_add(k < 9 ? t->markers[f * 9 + k] : t->static_markers[AD_MK_SHOULDER], d);
      if (sigma_m > 0.0)
        q = ad_v3_add(q, ad_v3(sigma_m * ad_rng_gauss(rng), sigma_m * ad_rng_gauss(rng),
                               sigma_m * ad_rng_gauss(rng)));
      ad_trc_set_point(x, f, k, q);
    }
  }
  return x;
}

static void run_case(int left, double sigma_m, int moved)
{
  AdVlabSubject s;
  AdVlabTrial *t = unc_trial_new(&s, 7);
  if (!t)
    return;
  AdRng rng;
  ad_rng_seed(&rng, 11u + (unsigned)left);
  AdTrc *st0 = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, 0.0, &rng, 60.0);
  AdTrc *dy0 = moved ? moved_trial(t, sigma_m, &rng)
                     : ml_trc_3d(t->markers, 360, 9, AD_MK_DYNAMIC, sigma_m, &rng, 60.0);
  AdTrc *tr0 = moved ? moved_trial(t, 0.0, &rng)
                     : ml_trc_3d(t->markers, 360, 9, AD_MK_DYNAMIC, 0.0, &rng, 60.0);
  AdAnalysisOptions o = unc_analysis_options();
  o.path = AD_KIN_RTS;
  AdMat3 W = ad_m3_identity();
  if (left) {
    o.side = AD_SIDE_LEFT;
    o.axes.up = AD_AXIS_PY;
    o.axes.forward = AD_AXIS_NZ;
    AdMat3 R, Mi = {{{1, 0, 0}, {0, -1, 0}, {0, 0, 1}}};
    AD_CHECK(ad_lab_axes_rotation(&R, &o.axes, NULL) == AD_OK);
    W = ad_m3_mul(ad_m3_transpose(R), Mi);
  }
  AdTrc *st = st0 ? ad_trc_rotated(st0, &W, 0, st0->n_frames) : NULL;
  AdTrc *dy = dy0 ? ad_trc_rotated(dy0, &W, 0, dy0->n_frames) : NULL;
  AdTrc *truth = tr0 ? ad_trc_rotated(tr0, &W, 0, tr0->n_frames) : NULL;
  AD_CHECK(st && dy && truth);
  AdAnalysis *a = NULL;
  AdError err;
  if (st && dy && truth)
    AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
  if (a && moved)
    AD_CHECK_MSG(a->shoulder == AD_SHOULDER_MOVING && a->shoulder_excursion_m > 0.02,
                 "the shoulder does not move (%.3f m)", a->shoulder_excursion_m);
  AdTrc *base = a ? ad_unc_trc_clone(dy) : NULL;
  if (base) {
    memcpy(base->xyz_m, dy->xyz_m, sizeof(double) * 3 * dy->n_frames * dy->n_markers);
    AD_CHECK_MSG(ad_unc_model_base(base, a, NULL, dy, &o, sigma_m), "%s arm, %.0f mm: refused",
                 left ? "left" : "right", sigma_m * 1e3);
    double to_truth = rms_diff(base, truth, a, &o.protocol);
    double to_data = rms_diff(base, dy, a, &o.protocol);
    double data_truth = rms_diff(dy, truth, a, &o.protocol);
    printf("%s arm%s, %.0f mm: model base to the true markers %.3f mm, to the measured %.3f mm "
           "(measured to true %.3f mm)\n",
           left ? "left, Y up" : "right", moved ? ", shoulder moving" : "", sigma_m * 1e3,
           to_truth * 1e3, to_data * 1e3, data_truth * 1e3);
    /* A smoothed estimate: closer to the truth than the data, by at
     * least a third; the data scatter about it by about σ. */
    AD_CHECK_MSG(to_truth < 0.67 * data_truth, "base to truth %.3f mm", to_truth * 1e3);
    AD_CHECK_REL(to_data, sigma_m, 0.15, 0.0);
    /* The lab axes dropped (left arm) or wrong (right arm) put the
     * markers elsewhere, and the check refuses them. */
    AdAnalysisOptions wrong = o;
    if (left)
      wrong.axes = ad_lab_axes_default();
    else
      wrong.axes.up = AD_AXIS_PY;
    AD_CHECK_MSG(!ad_unc_model_base(base, a, NULL, dy, &wrong, sigma_m),
                 "%s arm: a wrong frame was accepted", left ? "left" : "right");
  }
  ad_trc_free(base);
  ad_analysis_free(a);
  ad_trc_free(st0);
  ad_trc_free(dy0);
  ad_trc_free(tr0);
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_trc_free(truth);
  ad_vlab_trial_free(t);
}

static void test_model_base(void)
{
  for (int left = 0; left < 2; left++)
    for (int moved = 0; moved < 2; moved++) {
      run_case(left, 1e-3, moved);
      run_case(left, 3e-3, moved);
    }
}

int main(void)
{
  AD_TEST_RUN(test_model_base);
  return ad_test_finish();
}
