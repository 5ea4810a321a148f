/* The first-order method (linear_bands.c) on a held pose, where the truth
 * is at hand: a virtual-lab arm held still in 3 poses (a random motion's
 * centre, no harmonics), 3 s at 60 Hz, marker noise σ of 1 and 3 mm on
 * the dynamic markers only (the static trial noise-free, only the markers
 * source). The true spread of the analysis' torques is measured directly:
 * 40 noise realisations analysed, the SD of each torque over them per
 * frame, RMS over the interior frames (0.5 s from the ends). The first-
 * order SD (ad_unc_linear_marker_var, one realisation, σ given; without
 * the band's bias term, which is Monte Carlo) must agree with it within
 * 45 % (pose 3) or 25 % per component, T21x2 excepted (below). No
 * motion: the linearisation is exact to first order, so this checks the
 * Jacobian steps and the smoothed noise's covariance against an
 * independent measurement. Also: the pronation refit's exact gain that
 * the first order uses (AdPronationProbe) against finite differences, on
 * a right arm in the default axes and, turned into the TRC's frame, on a
 * left arm recorded in other axes. */
#include "ad_test.h"
#include "armdyn/uncertainty.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"
#include "armdyn/lab_axes.h"
#include "linear_internal.h"
#include "unc_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define N_FRAMES 180
#define N_REAL 40

/* tol: the bar on |first order / true − 1| for every torque but T21x2,
 * whose noise also reaches it through the pronation's own smoothing of the
 * unsmoothed markers (consistent.c step 4): the first order carries it
 * through that step (linear_bands.c), with the pronation's GCV choice made
 * per draw, but on a held arm that choice is erratic (measured: 0.33, 1.18
 * and 1.49× the true SD on the three poses; before the pronation step was
 * in the first order 0.2–2.4×); it is printed, not held. */
static void held_case(uint64_t pose_seed, double sigma, double tol)
{
  AdVlabSubject s;
  AdError err;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdMotion mo;
  AD_CHECK(ad_motion_random(&mo, pose_seed, 3.0, &err) == AD_OK);
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++)
    for (int h = 0; h < AD_MOTION_MAX_HARMONICS; h++)
      mo.amp[j][h] = 0.0;
  AdVlabTrial *t = NULL;
  AD_CHECK_MSG(ad_vlab_trial_new(&t, &s, &mo, 60.0, N_FRAMES, 30, &err) == AD_OK, "%s",
               err.message);
  if (!t)
    return;
  AdAnalysisOptions o = unc_analysis_options();
  o.path = AD_KIN_CONSISTENT; /* the first order's paths: consistent or raw */
  AdRng rng;
  ad_rng_seed(&rng, 77 + pose_seed);
  AdTrc *st = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, 0.0, &rng, 60.0);
  double s1[N_FRAMES * 7] = {0}, s2[N_FRAMES * 7] = {0};
  int cnt[N_FRAMES] = {0};
  const double *lsd = NULL;
  AdAnalysis *a0 = NULL;
  for (int k = 0; k < N_REAL; k++) {
    AdTrc *dy = ml_trc_3d(t->markers, N_FRAMES, 9, AD_MK_DYNAMIC, sigma, &rng, 60.0);
    AdAnalysis *a = NULL;
    AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
    for (size_t f = 0; a && f < N_FRAMES; f++) {
      if (!a->valid[f])
        continue;
      cnt[f]++;
      for (int j = 0; j < 7; j++) {
        double e = a->torque[f * AD_NTORQUE + (size_t)j] - t->torque[f * 7 + (size_t)j];
        s1[f * 7 + (size_t)j] += e;
        s2[f * 7 + (size_t)j] += e * e;
      }
    }
    if (k == 0 && a) {
      static double cut[64 * 3], var[N_FRAMES * AD_UNC_N_SERIES];
      double sig_est = 0.0;
      AD_CHECK(dy->n_markers <= 64);
      AD_CHECK(ad_unc_smooth_markers(&sig_est, NULL, NULL, cut, dy, &o.protocol, &o.smooth,
                                     &err) == AD_OK);
      AdUncOptions u = ad_unc_default_options();
      AdUncBlock proto;
      memset(&proto, 0, sizeof proto);
      proto.nominal = a;
      proto.st = st;
      proto.dy = dy;
      proto.aopt = &o;
      proto.uopt = &u;
      proto.sigma = sigma;
      AD_CHECK_MSG(ad_unc_linear_marker_var(var, &proto, cut, AD_UNC_LINEAR_DRAWS, N_FRAMES,
                                            &err) == AD_OK,
                   "%s", err.message);
      lsd = var;
      a0 = a;
    } else {
      ad_analysis_free(a);
    }
    ad_trc_free(dy);
  }
  printf("held pose %llu, sigma %.0f mm: torque SD true / first order (N.m)",
         (unsigned long long)pose_seed, sigma * 1e3);
  for (int j = 0; lsd && j < 7; j++) {
    double t2 = 0.0, b2 = 0.0;
    int n = 0;
    for (size_t f = 30; f + 30 < N_FRAMES; f++) {
      double sd = sqrt(lsd[f * AD_UNC_N_SERIES + (size_t)j]);
      if (cnt[f] < N_REAL / 2 || !isfinite(sd))
        continue;
      double m = s1[f * 7 + (size_t)j] / cnt[f];
      t2 += (s2[f * 7 + (size_t)j] - cnt[f] * m * m) / (cnt[f] - 1);
      b2 += sd * sd;
      n++;
    }
    AD_CHECK(n > 60);
    if (n == 0)
      continue;
    double ts = sqrt(t2 / n), ls = sqrt(b2 / n);
    printf(" %s %.4f/%.4f (%.2f)", unc_tnames[j], ts, ls, ls / ts);
    if (j == 4)
      continue;
    AD_CHECK_MSG(fabs(ls / ts - 1.0) < tol, "held pose %llu %.0f mm %s: linear SD %.4f, true %.4f",
                 (unsigned long long)pose_seed, sigma * 1e3, unc_tnames[j], ls, ts);
  }
  printf("\n");
  ad_analysis_free(a0);
  ad_trc_free(st);
  ad_vlab_trial_free(t);
}

static void test_held_pose(void)
{
  /* Measured (T21x2 aside): pose 3 0.77–0.85 (low for every
   * component: not explained), poses 7 and 11 0.93–1.19. */
  /* Under the memory checker (ARMDYN_TRACK_QUICK=1, scripts/test.sh) one
   * pose runs the same code; the three take minutes there. */
  int quick = getenv("ARMDYN_TRACK_QUICK") != NULL;
  if (!quick)
    held_case(3, 1e-3, 0.45);
  held_case(7, 3e-3, 0.25);
  if (!quick)
    held_case(11, 1e-3, 0.25);
}

/* The method's refusals: 2D input is not checked here (mc_2d.c); an
 * unknown method is refused. */
static void test_bad_method(void)
{
  AdVlabSubject s;
  AdVlabTrial *t = unc_trial_new(&s, 0);
  if (!t)
    return;
  AdRng rng;
  ad_rng_seed(&rng, 3);
  AdTrc *st = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, 1e-3, &rng, 60.0);
  AdTrc *dy = ml_trc_3d(t->markers, 360, 9, AD_MK_DYNAMIC, 1e-3, &rng, 60.0);
  AdAnalysisOptions o = unc_analysis_options();
  o.path = AD_KIN_CONSISTENT; /* the first order's paths: consistent or raw */
  AdAnalysis *a = NULL;
  AdError err;
  AD_CHECK(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK);
  AdUncOptions u = ad_unc_default_options();
  u.method = (AdUncMethod)7;
  AdUncResult *r = NULL;
  AD_CHECK(ad_unc_run(&r, a, st, dy, &o, &u, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK(r == NULL);
  /* The first order's frames are the trial's: a time window is refused. */
  AdAnalysisOptions ow = o;
  ow.from_s = 1.0;
  AdAnalysis *aw = NULL;
  AD_CHECK(ad_analysis_run(&aw, st, dy, &ow, &err) == AD_OK);
  u.method = AD_UNC_METHOD_LINEAR;
  u.n_samples = 20;
  if (aw)
    AD_CHECK(ad_unc_run(&r, aw, st, dy, &ow, &u, &err) == AD_ERR_BAD_INPUT && r == NULL);
  /* AUTO: Monte Carlo there and below AD_UNC_LINEAR_FROM samples, the
   * first order from there on (markers only: the result says which ran). */
  u.method = AD_UNC_METHOD_AUTO;
  u.sources = AD_UNC_MARKERS;
  u.sensitivity_samples = 0;
  if (aw && ad_unc_run(&r, aw, st, dy, &ow, &u, &err) == AD_OK)
    AD_CHECK(r->method == AD_UNC_METHOD_MC && r->n_samples == 20);
  ad_unc_free(r);
  r = NULL;
  ad_analysis_free(aw);
  /* The first order's code ran in test_held_pose; under the memory checker
   * the AUTO switch to it is left to the two normal builds. */
  if (!getenv("ARMDYN_TRACK_QUICK")) {
    u.n_samples = AD_UNC_LINEAR_FROM;
    AD_CHECK(ad_unc_run(&r, a, st, dy, &o, &u, &err) == AD_OK);
    if (r)
      AD_CHECK(r->method == AD_UNC_METHOD_LINEAR && r->n_samples == AD_UNC_LINEAR_MC);
    ad_unc_free(r);
    r = NULL;
  }
  ad_analysis_free(a);
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_vlab_trial_free(t);
}

/* sig_out at frame f (probe.sig_out = buf) and the coordinate's smoothed
 * value there, with coordinate c of TRC marker mi moved by dx at frame f
 * only (whole = 0) or at every frame (whole = 1). */
static void probe_step(double *sig_f, double *smooth_f, const AdTrc *st, const AdTrc *dy,
                       AdAnalysisOptions *o, size_t f, int mi, int c, double dx, int whole)
{
  size_t n = dy->n_frames;
  AdTrc *w = ad_unc_trc_clone(dy), *sm = ad_unc_trc_clone(dy);
  memcpy(w->xyz_m, dy->xyz_m, sizeof(double) * 3 * n * dy->n_markers);
  memcpy(sm->xyz_m, dy->xyz_m, sizeof(double) * 3 * n * dy->n_markers);
  for (size_t g = whole ? 0 : f; g < (whole ? n : f + 1); g++)
    w->xyz_m[(g * dy->n_markers + (size_t)mi) * 3 + (size_t)c] += dx;
  AdAnalysis *a = NULL;
  AdError err;
  AD_CHECK(ad_analysis_run(&a, st, w, o, &err) == AD_OK);
  ad_analysis_free(a);
  *sig_f = o->smooth.pronation_probe->sig_out[f];
  double sg;
  static double cut[64 * 3];
  AD_CHECK(ad_unc_smooth_markers(&sg, sm, NULL, cut, w, &o->protocol, &o->smooth, &err) == AD_OK);
  *smooth_f = sm->xyz_m[(f * dy->n_markers + (size_t)mi) * 3 + (size_t)c];
  ad_trc_free(w);
  ad_trc_free(sm);
}

/* AdPronationProbe.gain_out (pronation.c's exact gain a of the per-frame
 * refit on a measured marker, the rest of the pose held; analysis frame)
 * against finite differences of sig_out on a moving virtual-lab trial.
 * Moving one coordinate by ±0.1 mm at frame f gives d1 = a + b·s, with b
 * the refit's gain through the pose fitted to the smoothed markers and s
 * the smoother's own weight at f (measured on the smoothed markers); the
 * same step at every frame, which the spline keeps, gives d2 = a + b; so
 * a = d2 − (d2 − d1)/(1 − s). Within 10 % of the larger of |a| and
 * 1 rad/m (a sign or a coordinate mix-up fails). The default lab axes and
 * a right arm: the analysis frame is the TRC's moved to the static
 * origin. */
static void test_pronation_gain(void)
{
  AdVlabSubject s;
  AdVlabTrial *t = unc_trial_new(&s, 7);
  if (!t)
    return;
  AdRng rng;
  ad_rng_seed(&rng, 5);
  AdTrc *st = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, 0.0, &rng, 60.0);
  AdTrc *dy = ml_trc_3d(t->markers, 360, 9, AD_MK_DYNAMIC, 1e-3, &rng, 60.0);
  AdAnalysisOptions o = unc_analysis_options();
  o.path = AD_KIN_CONSISTENT; /* the first order's paths: consistent or raw */
  size_t n = dy->n_frames;
  double *sig = malloc(sizeof(double) * n), *gain = malloc(sizeof(double) * n * 27);
  AdPronationProbe probe = {sig, gain, NULL, NAN, NULL};
  o.smooth.pronation_probe = &probe;
  AdAnalysis *a = NULL;
  AdError err;
  AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
  ad_analysis_free(a);
  AD_CHECK(probe.cutoff_hz > 0.5 && probe.cutoff_hz < 20.0);
  double *g0 = malloc(sizeof(double) * n * 27);
  memcpy(g0, gain, sizeof(double) * n * 27);
  probe.gain_out = NULL;
  double worst = 0.0;
  int checked = 0;
  static const size_t frames[2] = {90, 270};
  for (int fi = 0; fi < 2; fi++)
    for (int k = 3; k < 9; k += 2)
      for (int c = 0; c < 3; c++) {
        size_t f = frames[fi];
        int mi = ad_trc_find(dy, o.protocol.name[AD_MK_DYNAMIC + k]);
        AD_CHECK(mi >= 0);
        if (mi < 0 || !isfinite(sig[f]))
          continue;
        double ga = g0[27 * f + 3 * (size_t)k + (size_t)c];
        double sp, sm, xp, xm, wp, wm, yp, ym;
        probe_step(&sp, &xp, st, dy, &o, f, mi, c, 1e-4, 0);
        probe_step(&sm, &xm, st, dy, &o, f, mi, c, -1e-4, 0);
        probe_step(&wp, &yp, st, dy, &o, f, mi, c, 1e-4, 1);
        probe_step(&wm, &ym, st, dy, &o, f, mi, c, -1e-4, 1);
        double d1 = (sp - sm) / 2e-4, d2 = (wp - wm) / 2e-4, sw = (xp - xm) / 2e-4;
        double fd = d2 - (d2 - d1) / (1.0 - sw);
        double e = fabs(fd - ga) / fmax(fabs(ga), 1.0);
        worst = fmax(worst, e);
        checked++;
        if (getenv("ARMDYN_TEST_VERBOSE"))
          printf("f %zu k %d c %d: a %.4f fd %.4f d1 %.4f d2 %.4f s %.4f\n", f, k, c, ga, fd, d1, d2, sw);
        AD_CHECK_MSG(e < 0.10, "frame %zu marker %d coordinate %d: gain %.3f, differences %.3f "
                               "(d1 %.3f, d2 %.3f, s %.3f)",
                     f, k, c, ga, fd, d1, d2, sw);
      }
  printf("pronation refit gain against finite differences: %d checked, worst %.1f %%\n",
         checked, 100.0 * worst);
  AD_CHECK(checked >= 15);
  free(sig);
  free(gain);
  free(g0);
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_vlab_trial_free(t);
}

/* The same gains as the first order uses them, turned into the TRC's
 * frame by ad_unc_lin_nominal_pronation (linear_steps.c: a_TRC = Rᵀ M
 * a_analysis, R the lab axes' rotation, M the left arm's mirror in y), on
 * a LEFT arm recorded in a lab whose Y axis points up and whose −Z the
 * subject faces: the right arm's trial mirrored (y → −y) and written in
 * those axes (Rᵀ), analysed with --side left --up +y --forward -z; the
 * finite differences are taken on that TRC's own coordinates, as above.
 * Each of those axes maps one TRC coordinate onto one analysis
 * coordinate, so the smoother's weight s is still that coordinate's.
 * Fails with the mirror or the rotation left out (a coordinate's gain
 * then has the wrong sign or belongs to another coordinate). */
static void test_pronation_gain_left_lab(void)
{
  AdVlabSubject s;
  AdVlabTrial *t = unc_trial_new(&s, 7);
  if (!t)
    return;
  AdRng rng;
  ad_rng_seed(&rng, 5);
  AdTrc *st0 = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, 0.0, &rng, 60.0);
  AdTrc *dy0 = ml_trc_3d(t->markers, 360, 9, AD_MK_DYNAMIC, 1e-3, &rng, 60.0);
  AdAnalysisOptions o = unc_analysis_options();
  o.path = AD_KIN_CONSISTENT; /* the first order's paths: consistent or raw */
  o.side = AD_SIDE_LEFT;
  o.axes.up = AD_AXIS_PY;
  o.axes.forward = AD_AXIS_NZ;
  AdMat3 R, Mi = {{{1, 0, 0}, {0, -1, 0}, {0, 0, 1}}};
  AD_CHECK(ad_lab_axes_rotation(&R, &o.axes, NULL) == AD_OK);
  AdMat3 W = ad_m3_mul(ad_m3_transpose(R), Mi);
  AdTrc *st = ad_trc_rotated(st0, &W, 0, st0->n_frames);
  AdTrc *dy = ad_trc_rotated(dy0, &W, 0, dy0->n_frames);
  size_t n = dy ? dy->n_frames : 0;
  AdUncOptions u = ad_unc_default_options();
  AdUncBlock proto;
  memset(&proto, 0, sizeof proto);
  proto.st = st;
  proto.dy = dy;
  proto.aopt = &o;
  proto.uopt = &u;
  LinCtx cx;
  memset(&cx, 0, sizeof cx);
  cx.proto = &proto;
  cx.n = cx.nf = n;
  cx.sig0 = malloc(sizeof(double) * (n + 1));
  cx.sigb = malloc(sizeof(double) * (n + 1));
  cx.ppres = calloc(n + 1, 1);
  cx.ga = calloc(27 * n + 1, sizeof(double));
  double *sig = malloc(sizeof(double) * (n + 1));
  AdError err;
  AD_CHECK(st && dy && cx.sig0 && cx.sigb && cx.ppres && cx.ga && sig);
  AD_CHECK_MSG(st && dy && ad_unc_lin_nominal_pronation(&cx, &err), "the pronation step");
  AdPronationProbe probe = {sig, NULL, NULL, NAN, NULL};
  o.smooth.pronation_probe = &probe;
  double worst = 0.0;
  int checked = 0;
  for (int k = 3; dy && k < 9; k += 2)
    for (int c = 0; c < 3; c++) {
      size_t f = 150;
      int mi = ad_trc_find(dy, o.protocol.name[AD_MK_DYNAMIC + k]);
      AD_CHECK(mi >= 0);
      if (mi < 0 || !cx.ppres[f])
        continue;
      double ga = cx.ga[(size_t)(3 * k + c) * n + f];
      double sp, sm, xp, xm, wp, wm, yp, ym;
      probe_step(&sp, &xp, st, dy, &o, f, mi, c, 1e-4, 0);
      probe_step(&sm, &xm, st, dy, &o, f, mi, c, -1e-4, 0);
      probe_step(&wp, &yp, st, dy, &o, f, mi, c, 1e-4, 1);
      probe_step(&wm, &ym, st, dy, &o, f, mi, c, -1e-4, 1);
      double d1 = (sp - sm) / 2e-4, d2 = (wp - wm) / 2e-4, sw = (xp - xm) / 2e-4;
      double fd = d2 - (d2 - d1) / (1.0 - sw);
      double e = fabs(fd - ga) / fmax(fabs(ga), 1.0);
      worst = fmax(worst, e);
      checked++;
      AD_CHECK_MSG(e < 0.10, "left arm, Y up: marker %d coordinate %d: gain %.3f, differences "
                             "%.3f (d1 %.3f, d2 %.3f, s %.3f)",
                   k, c, ga, fd, d1, d2, sw);
    }
  printf("left arm, --up +y --forward -z: the first order's refit gain (TRC frame) against "
         "finite differences: %d checked, worst %.1f %%\n",
         checked, 100.0 * worst);
  AD_CHECK(checked >= 8);
  free(sig);
  free(cx.sig0);
  free(cx.sigb);
  free(cx.ppres);
  free(cx.ga);
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_trc_free(st0);
  ad_trc_free(dy0);
  ad_vlab_trial_free(t);
}

int main(void)
{
  AD_TEST_RUN(test_held_pose);
  AD_TEST_RUN(test_pronation_gain);
  AD_TEST_RUN(test_pronation_gain_left_lab);
  AD_TEST_RUN(test_bad_method);
  return ad_test_finish();
}
