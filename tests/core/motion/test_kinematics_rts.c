/* The joint-space Kalman / RTS kinematics (`--kinematics rts`, issue 9)
 * against the virtual lab's truth: a 6 s sum-of-sines motion whose
 * shoulder is not parametrised by ArmDyn's Cardan angles (like the issue's
 * motion A; clusters of 5, 4, 2 cm at 25/55/80 % of each segment) with
 * 1 mm of isotropic 3D noise, and one of ArmDyn's random motions with
 * 0.5 px of pixel noise through the two cameras. Checked, frames 0.5 s or
 * more from either end: the elbow flexion and pronation accelerations θ̈
 * (RMS error in % of the RMS of the truth's, the truth's by central second
 * differences of its exact angles — O(h²) ≈ 0.1 % at these frequencies)
 * and the 7 torques (RMS error in % of each component's true range).
 * Bounds: torques within 1.5 % of range, accelerations within 12 % of RMS
 * (measured: at most 0.87 % and 7.6 %; the consistent default has 0.31–
 * 1.19 % on the same trials). Exact markers: within 0.05 % and 0.5 %.
 * Then that it can fail: with the process noise set far too low or far too
 * high (an equivalent cut-off of 0.3 Hz or 20 Hz through `--cutoff`,
 * instead of the maximum likelihood's 1.3–3.4 Hz) the same bounds must not
 * hold. Last, gaps: short ones bridged within the bounds, a long one
 * excluded. Given noise levels (AdRtsLevels) reproduce the run that
 * chose them. About 0.3 s. */
#include "ad_test.h"
#include "motion_lab.h"

/* Bounds with noise: torques (% of range), elbow and pronation
 * accelerations (% of RMS). */
#define TQ_PCT 1.5
#define ACC_PCT 12.0

static const char *const tnames[7] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                      "T21x2", "T32y2", "T32z2"};

/* Torque errors pct and the elbow flexion and pronation acceleration
 * errors acc (% of the truth's RMS) of one rts analysis. */
static int analyse(double pct[7], double acc[2], double fc[2], const AdVlabTrial *t,
                   const AdTrc *st, const AdTrc *dy, double fixed_fc_hz)
{
  AdAnalysisOptions o = ml_options(AD_KIN_RTS);
  if (fixed_fc_hz > 0.0) {
    o.smooth.method = AD_SMOOTH_SPLINE_CUTOFF;
    o.smooth.cutoff_hz = fixed_fc_hz;
  }
  AdAnalysis *a = NULL;
  AdError err;
  if (ad_analysis_run(&a, st, dy, &o, &err) != AD_OK) {
    fprintf(stderr, "analysis: %s\n", err.message);
    return 0;
  }
  ml_torque_error(pct, a, t);
  fc[0] = a->kin->cutoff_min_hz;
  fc[1] = a->kin->cutoff_max_hz;
  double h = 1.0 / t->rate_hz, t_end = (double)(t->n_frames - 1) * h;
  for (int c = 0; c < 2; c++) {
    int j = c == 0 ? AD_JA_ELBOW_FLEXION : AD_JA_PRONATION;
    double se = 0.0, st2 = 0.0;
    for (size_t f = 1; f + 1 < t->n_frames; f++) {
      double tt = (double)f * h;
      if (tt < 0.5 || tt > t_end - 0.5)
        continue;
      const double *ang = t->angle;
      double truth = (ang[(f + 1) * 7 + (size_t)j] - 2.0 * ang[f * 7 + (size_t)j] +
                      ang[(f - 1) * 7 + (size_t)j]) / (h * h);
      double e = a->kin->valid[f] ? a->kin->theta_dd[f * 7 + (size_t)j] - truth : HUGE_VAL;
      se += e * e;
      st2 += truth * truth;
    }
    acc[c] = st2 > 0.0 ? 100.0 * sqrt(se / st2) : (double)NAN; /* NaN: the joint does not move */
  }
  ad_analysis_free(a);
  return 1;
}

/* Removes marker k (all markers when k < 0) of frames [f0, f1) of dy. */
static void make_gap(AdTrc *dy, long k, size_t f0, size_t f1)
{
  for (size_t f = f0; f < f1 && f < dy->n_frames; f++)
    for (size_t i = 0; i < dy->n_markers; i++)
      if (k < 0 || (size_t)k == i) {
        dy->valid[f * dy->n_markers + i] = 0;
        for (int c = 0; c < 3; c++)
          dy->xyz_m[(f * dy->n_markers + i) * 3 + (size_t)c] = NAN;
      }
}

/* Gaps: one marker missing for 6 frames and every marker for 4 (both
 * bridged by the model: the frames stay valid and within the bounds),
 * every marker for 30 frames (longer than --max-gap's 10: excluded), and
 * one hand marker for 60 frames (the other 8 are fitted: the frames stay
 * valid and within the bounds; before, they had no measurement and were
 * excluded as a gap). */
static void test_gaps(const AdVlabTrial *t)
{
  AdRng rng;
  ad_rng_seed(&rng, 104);
  AdTrc *st = ml_trc_3d(t->static_markers, t->n_static, AD_MK_N_ROLES, 0, 0.0, &rng, 60.0);
  AdTrc *dy = ml_trc_3d(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, 0.001, &rng, 60.0);
  AD_CHECK(st && dy);
  if (!st || !dy)
    return;
  make_gap(dy, 4, 100, 106);
  make_gap(dy, -1, 150, 154);
  make_gap(dy, -1, 250, 280);
  make_gap(dy, 7, 180, 240); /* one hand marker for 60 frames */
  AdAnalysisOptions o = ml_options(AD_KIN_RTS);
  AdAnalysis *a = NULL;
  AD_CHECK(ad_analysis_run(&a, st, dy, &o, NULL) == AD_OK);
  if (a) {
    int bridged = 1, excluded = 1;
    double worst = 0.0;
    for (size_t f = 100; f < 154; f++)
      bridged &= a->valid[f] != 0;
    for (size_t f = 250; f < 280; f++)
      excluded &= a->valid[f] == 0;
    int seen = 1;
    for (size_t f = 180; f < 240; f++)
      seen &= a->valid[f] != 0;
    AD_CHECK_MSG(seen, "frames with one marker missing for 60 frames were not analysed");
    AD_CHECK_MSG(bridged, "a short gap was not bridged");
    AD_CHECK_MSG(excluded, "a 30-frame gap was not excluded");
    for (int j = 0; j < 7; j++) {
      double lo = HUGE_VAL, hi = -HUGE_VAL, ss = 0.0;
      for (size_t f = 0; f < t->n_frames; f++) {
        lo = fmin(lo, t->torque[f * 7 + (size_t)j]);
        hi = fmax(hi, t->torque[f * 7 + (size_t)j]);
      }
      for (size_t f = 100; f < 154; f++) {
        double e = a->torque[f * 7 + (size_t)j] - t->torque[f * 7 + (size_t)j];
        ss += e * e;
      }
      worst = fmax(worst, 100.0 * sqrt(ss / 54.0) / (hi - lo));
    }
    printf("gaps: frames 100-153 (two short gaps) worst torque error %.2f %% of range\n", worst);
    AD_CHECK_MSG(worst <= TQ_PCT, "around the short gaps: %.2f %% of range > %.1f %%", worst,
                 TQ_PCT);
    double worst1 = 0.0;
    for (int j = 0; j < 7; j++) {
      double lo = HUGE_VAL, hi = -HUGE_VAL, ss = 0.0;
      for (size_t f = 0; f < t->n_frames; f++) {
        lo = fmin(lo, t->torque[f * 7 + (size_t)j]);
        hi = fmax(hi, t->torque[f * 7 + (size_t)j]);
      }
      for (size_t f = 180; f < 240; f++) {
        double e = a->torque[f * 7 + (size_t)j] - t->torque[f * 7 + (size_t)j];
        ss += e * e;
      }
      double v = 100.0 * sqrt(ss / 60.0) / (hi - lo);
      if (!(v <= worst1)) /* NaN (a frame left out) included */
        worst1 = v;
    }
    printf("gaps: frames 180-239 (hand marker 2 missing) worst torque error %.2f %% of range\n",
           worst1);
    AD_CHECK_MSG(worst1 <= TQ_PCT, "one marker missing: %.2f %% of range > %.1f %%", worst1,
                 TQ_PCT);
    /* n_filled (kinematics.h): the marker samples bridged across gaps of at most max_gap
     * frames, by hand 3 × 6 (marker 4) + 27 × 4 (every marker); the 30- and 60-frame gaps are
     * longer. The consistent path's count of the same trial is the same. */
    AD_CHECK(o.smooth.max_gap_frames >= 6 && o.smooth.max_gap_frames < 30);
    int hand = 3 * 6 + 27 * 4;
    AdAnalysisOptions oc = ml_options(AD_KIN_CONSISTENT);
    AdAnalysis *c = NULL;
    AD_CHECK(ad_analysis_run(&c, st, dy, &oc, NULL) == AD_OK);
    printf("gaps: filled samples rts %d, consistent %d, by hand %d\n", a->kin->n_filled,
           c ? c->kin->n_filled : -1, hand);
    AD_CHECK_MSG(a->kin->n_filled == hand, "rts: %d filled, %d by hand", a->kin->n_filled, hand);
    AD_CHECK_MSG(c && c->kin->n_filled == hand, "consistent: %d filled, %d by hand",
                 c ? c->kin->n_filled : -1, hand);
    ad_analysis_free(c);
  }
  ad_analysis_free(a);
  ad_trc_free(st);
  ad_trc_free(dy);
}

/* One condition: pixel noise px through the cameras when px > 0, else 3D
 * noise sigma_m. Bounds: torques tq_pct (% of range), accelerations
 * acc_pct (% of RMS). Returns 1 when every bound holds. */
static int condition(const char *label, const AdVlabTrial *t, double px, double sigma_m,
                     uint64_t seed, double fixed_fc_hz, double tq_pct, double acc_pct, int expect)
{
  AdRng rng;
  ad_rng_seed(&rng, seed);
  AdTrc *st, *dy;
  ml_measure(&st, &dy, t, px, sigma_m, &rng);
  AD_CHECK(st && dy);
  double pct[7] = {0}, acc[2] = {0}, fc[2] = {0};
  int ran = st && dy && analyse(pct, acc, fc, t, st, dy, fixed_fc_hz);
  AD_CHECK(ran);
  int ok = ran;
  char fixed[32] = "";
  if (fixed_fc_hz > 0.0)
    snprintf(fixed, sizeof fixed, "fixed %.1f Hz, ", fixed_fc_hz);
  printf("%-26s %s%s:", label, fixed, px > 0.0 ? "0.5 px" : sigma_m > 0.0 ? "1 mm" : "exact");
  for (int j = 0; j < 7; j++) {
    printf(" %s %.2f", tnames[j], pct[j]);
    ok &= pct[j] <= tq_pct;
    if (expect)
      AD_CHECK_MSG(pct[j] <= tq_pct, "%s: %s %.2f %% of range > %.1f %%", label, tnames[j],
                   pct[j], tq_pct);
  }
  printf("; elbow, pronation accel %.1f %.1f %% of RMS (nan: no motion); cut-offs %.1f-%.1f Hz\n", acc[0],
         acc[1], fc[0], fc[1]);
  double ref[7];
  for (int p = 0; p < 2 && st && dy && fixed_fc_hz == 0.0; p++)
    if (ml_analyse(ref, t, st, dy, p ? AD_KIN_RAW : AD_KIN_CONSISTENT)) {
      printf("%-26s (%s):", "", p ? "raw" : "consistent");
      for (int j = 0; j < 7; j++)
        printf(" %s %.2f", tnames[j], ref[j]);
      printf("\n");
    }
  for (int c = 0; c < 2; c++) {
    if (isnan(acc[c]))
      continue;
    ok &= acc[c] <= acc_pct;
    if (expect)
      AD_CHECK_MSG(acc[c] <= acc_pct, "%s: %s acceleration %.2f %% of RMS > %.1f %%", label,
                   c ? "pronation" : "elbow flexion", acc[c], acc_pct);
  }
  ad_trc_free(st);
  ad_trc_free(dy);
  return ok;
}

/* The arm turning 240° about its long axis (shoulder rotation −120° →
 * +120° in 1.2 s after 0.6 s at rest, then held to the end of the 6 s
 * trial; the other joints as in the lift): the trial's mean orientation is
 * near the end of the turn, so the first frames are more than 180° from it
 * and a rotation vector taken the shorter way round would jump by 2π
 * there. 1 mm of 3D noise; the same bounds as the other motions (checked
 * before the unwrapped rotation vector: 27–155 % of range). */
static void test_wide_turn(const AdVlabSubject *s)
{
  AdMotion mo;
  AdVlabTrial *t = NULL;
  AD_CHECK(ad_motion_lift(&mo, s->model.alpha, 6.0, NULL) == AD_OK);
  mo.t_start = 0.6;
  mo.t_move = 1.2;
  mo.t_hold = 10.0;
  mo.rest[AD_JA_SHOULDER_ROTATION] = -120.0 * AD_PI / 180.0;
  mo.target[AD_JA_SHOULDER_ROTATION] = 120.0 * AD_PI / 180.0;
  AD_CHECK(ad_vlab_trial_new(&t, s, &mo, 60.0, 360, 30, NULL) == AD_OK);
  if (t)
    condition("240 deg arm rotation", t, 0.0, 0.001, 105, 0.0, TQ_PCT, ACC_PCT, 1);
  ad_vlab_trial_free(t);
}

/* Given noise levels (AdSmoothOptions.rts_levels, issue 16: the Monte
 * Carlo's samples take the nominal's): levels recorded by one run and
 * given back to a run on the same data reproduce it to the bit, with the
 * per-frame noise given (qw) and worked out again (qw NULL); levels
 * recorded on the same motion with 4 mm of noise, given to the 1 mm data,
 * change its torques (the levels are used, not chosen again) and its
 * reported cut-offs are theirs; with a fixed cut-off nothing is recorded. */
static int rts_run(AdAnalysis **a, const AdTrc *st, const AdTrc *dy, AdRtsLevels *lv,
                   double fixed_fc_hz)
{
  AdAnalysisOptions o = ml_options(AD_KIN_RTS);
  o.smooth.rts_levels = lv;
  if (fixed_fc_hz > 0.0) {
    o.smooth.method = AD_SMOOTH_SPLINE_CUTOFF;
    o.smooth.cutoff_hz = fixed_fc_hz;
  }
  return ad_analysis_run(a, st, dy, &o, NULL) == AD_OK;
}

static double max_torque_diff(const AdAnalysis *x, const AdAnalysis *y)
{
  double d = 0.0;
  for (size_t i = 0; i < x->n_frames * AD_NTORQUE; i++)
    if (x->valid[i / AD_NTORQUE] != y->valid[i / AD_NTORQUE])
      return HUGE_VAL;
    else if (x->valid[i / AD_NTORQUE])
      d = fmax(d, fabs(x->torque[i] - y->torque[i]));
  return d;
}

static void test_given_levels(const AdVlabTrial *t)
{
  AdRng rng;
  ad_rng_seed(&rng, 107);
  AdTrc *st, *dy, *st4, *dy4;
  ml_measure(&st, &dy, t, 0.0, 0.001, &rng);
  ml_measure(&st4, &dy4, t, 0.0, 0.004, &rng);
  AD_CHECK(st && dy && st4 && dy4);
  if (!st || !dy || !st4 || !dy4)
    goto done;
  size_t n = dy->n_frames;
  double *qw = malloc(sizeof(double) * 7 * n);
  AdRtsLevels lv = {0, {0}, {0}, {0}, qw, n}, lv4 = {0, {0}, {0}, {0}, NULL, 0};
  AdAnalysis *a0 = NULL, *a1 = NULL, *a2 = NULL, *a4 = NULL, *af = NULL;
  AD_CHECK(qw && rts_run(&a0, st, dy, NULL, 0.0) && rts_run(&a1, st, dy, &lv, 0.0));
  AD_CHECK(lv.have == 1);
  if (a0 && a1) /* recording changes nothing */
    AD_CHECK_MSG(max_torque_diff(a0, a1) == 0.0, "recording: %g N m", max_torque_diff(a0, a1));
  AD_CHECK(rts_run(&a2, st, dy, &lv, 0.0));
  if (a0 && a2)
    AD_CHECK_MSG(max_torque_diff(a0, a2) == 0.0, "given with qw: %g N m", max_torque_diff(a0, a2));
  ad_analysis_free(a2);
  a2 = NULL;
  lv.qw = NULL;
  AD_CHECK(rts_run(&a2, st, dy, &lv, 0.0));
  if (a0 && a2)
    AD_CHECK_MSG(max_torque_diff(a0, a2) == 0.0, "given, qw worked out: %g N m",
                 max_torque_diff(a0, a2));
  AD_CHECK(rts_run(&af, st4, dy4, &lv4, 0.0) && lv4.have == 1);
  ad_analysis_free(af);
  af = NULL;
  AD_CHECK(rts_run(&a4, st, dy, &lv4, 0.0));
  if (a0 && a4) {
    double lo = HUGE_VAL, hi = 0.0;
    for (int j = 0; j < 7; j++)
      lo = fmin(lo, lv4.fc[j]), hi = fmax(hi, lv4.fc[j]);
    printf("given levels: the 1 mm data's cut-offs %.2f-%.2f Hz, the 4 mm data's %.2f-%.2f Hz, "
           "torques moved by up to %.3f N m\n",
           a0->kin->cutoff_min_hz, a0->kin->cutoff_max_hz, lo, hi, max_torque_diff(a0, a4));
    AD_CHECK(a4->kin->cutoff_min_hz == lo && a4->kin->cutoff_max_hz == hi);
    AD_CHECK(hi < a0->kin->cutoff_max_hz);
    AD_CHECK(max_torque_diff(a0, a4) > 1e-3);
  }
  AdRtsLevels lvf = {0, {0}, {0}, {0}, NULL, 0};
  AD_CHECK(rts_run(&af, st, dy, &lvf, 3.0) && lvf.have == 0);
  ad_analysis_free(a0);
  ad_analysis_free(a1);
  ad_analysis_free(a2);
  ad_analysis_free(a4);
  ad_analysis_free(af);
  free(qw);
done:
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_trc_free(st4);
  ad_trc_free(dy4);
}

int main(void)
{
  AdVlabSubject s;
  static const double radius[3] = {0.05, 0.04, 0.02};
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  ml_cluster_layout(&s, radius);
  MlForeign g;
  ml_foreign_make(&g, &s, 3, 6.0);
  AdVlabTrial *a = ml_foreign_trial(&s, &g, 60.0, 360);
  AdMotion mo;
  AdVlabTrial *b = NULL;
  AD_CHECK(a != NULL);
  AD_CHECK(ad_motion_random(&mo, 1, 6.0, NULL) == AD_OK);
  AD_CHECK(ad_vlab_trial_new(&b, &s, &mo, 60.0, 360, 30, NULL) == AD_OK);
  if (a && b) {
    condition("rotation-vector shoulder", a, 0.0, 0.001, 103, 0.0, TQ_PCT, ACC_PCT, 1);
    condition("Cardan random motion", b, 0.5, 0.0, 101, 0.0, TQ_PCT, ACC_PCT, 1);
    AD_CHECK(!condition("rotation-vector shoulder", a, 0.0, 0.001, 103, 0.3, TQ_PCT, ACC_PCT, 0));
    AD_CHECK(!condition("rotation-vector shoulder", a, 0.0, 0.001, 103, 20.0, TQ_PCT, ACC_PCT, 0));
    condition("noise-free", a, 0.0, 0.0, 103, 0.0, 0.05, 0.5, 1);
    test_gaps(a);
    test_given_levels(a);
  }
  test_wide_turn(&s);
  ad_vlab_trial_free(a);
  ad_vlab_trial_free(b);
  return ad_test_finish();
}
