/* The linearised RTS samples (issue 16; AdUncOptions.rts_nominal_levels
 * 3, core/src/kinematics/rts_gains.c and rts_gains_fit.c) against the
 * whole RTS analysis, on the virtual lab's lift at 1 mm:
 *  1. the data analysed again with its own recorded gains and fits (the
 *     linear pass, no covariance recursion) gives the nominal's torques:
 *     the filter is linear in its measurements when its levels and
 *     covariances are fixed, so the two differ by rounding and the fit's
 *     tolerance only;
 *  2. another noise realisation analysed by the linear pass against the
 *     whole analysis with the same levels and per-frame noise: the
 *     difference (the sample's own covariances and Jacobians left out) is
 *     a small part of the realisation's own change;
 *  3. the bands: the same Monte Carlo draws (seed) run whole (mode 1, the
 *     default before) and linearised (mode 3, the default): each torque's
 *     band SD (RMS over the frames) within AD_BAR of the whole one's. This
 *     is partly calibrated by construction: the linearised band's variance
 *     is scaled by the pilots' ratio (rts_levels.c), an estimate of the
 *     same quantity on another stream (review5); so
 *  4. the pilots' ratios themselves against an independent measure: 96
 *     other draws (their own stream) analysed both whole and as linear
 *     samples on the pilots' gains; per torque the variance summed over
 *     the frames, whole ÷ linear (AD_RATIO_BAR, AD_RATIO_SHARE below).
 * ARMDYN_UNC_QUICK=1 (the sanitizer runs): 3 runs 12 samples each and 8
 * draws in part 4, no bar on the ratios (printed). */
#include "ad_test.h"
#include "motion_lab.h"
#include "unc_internal.h"
#include "unc_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Part 3's bar on the band SD ratio, linearised over whole: measured
 * 0.959–1.000 with 40 samples (T10y1 the lowest) with 16 pilots and their
 * whole ÷ linear variance ratio (rts_levels.c); 0.934 (T10y1) with 8
 * pilots and no ratio, which fails here (the pilots give the spread of
 * the per-frame noise choice, not its tie to each sample's own noise).
 * With 200 samples and seeds 3–5 (ARMDYN_UNC_RTS_LINEAR_SAMPLES,
 * ARMDYN_UNC_RTS_LINEAR_SEED) 0.980–1.031 against 0.949–1.000 before
 * (README "Uncertainty"). */
#define AD_BAR 0.06
/* Part 4's bars: each torque's pilots' variance ratio (16 draws) within
 * AD_RATIO_BAR of the ratio measured on 96 other draws (off by up to 0.150
 * at seed 3, 0.179 over seeds 3–8: the ratio is heavy-tailed, a few draws
 * near a stop carry it); and the sum over the torques of ln ratio at least
 * AD_RATIO_SHARE of the measure's (which is 0.165–0.702 over seeds 3–8,
 * at least AD_RATIO_SEEN here): 0.63 at seed 3, 0.18–2.2 over seeds 3–8.
 * Forced to 1 the sum is 0 and fails the second; doubled (clamped to
 * 1.25) T32z2 is 0.24 off its 1.008 and fails the first. */
#define AD_RATIO_BAR 0.2
#define AD_RATIO_SHARE 0.15
#define AD_RATIO_SEEN 0.1

static int quick;

/* RMS over the valid frames of torque j of a − b (b NULL: of a's own). */
static double torque_rms(const AdAnalysis *a, const AdAnalysis *b, int j)
{
  double ss = 0.0;
  size_t n = 0;
  for (size_t f = 0; f < a->n_frames; f++) {
    if (!a->valid[f] || (b && !b->valid[f]))
      continue;
    double d = a->torque[f * AD_NTORQUE + (size_t)j] - (b ? b->torque[f * AD_NTORQUE + (size_t)j] : 0.0);
    ss += d * d;
    n++;
  }
  return n ? sqrt(ss / (double)n) : (double)NAN;
}

/* An analysis of (st, dy) with levels lv and gains g (either may be NULL). */
static AdAnalysis *run_with(const AdTrc *st, const AdTrc *dy, AdRtsLevels *lv, AdRtsGains *g)
{
  AdAnalysisOptions o = unc_analysis_options();
  o.path = AD_KIN_RTS;
  o.smooth.rts_levels = lv;
  o.smooth.rts_gains = g;
  AdAnalysis *a = NULL;
  AdError err;
  AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
  return a;
}

static void test_linear_pass(void)
{
  AdVlabSubject s;
  AdVlabTrial *t = unc_trial_new(&s, 0);
  AdTrc *st = NULL, *dy = NULL, *st2 = NULL, *dy2 = NULL;
  if (t) {
    unc_realisation(&st, &dy, t, 0, 1e-3, 0);
    unc_realisation(&st2, &dy2, t, 0, 1e-3, 1);
  }
  AD_CHECK(st && dy && st2 && dy2);
  AdAnalysisOptions o = unc_analysis_options();
  o.path = AD_KIN_RTS;
  AdRtsLevels lv = {0, {0}, {0}, {0}, NULL, 0}, lv2 = {0, {0}, {0}, {0}, NULL, 0};
  AdRtsGains *g = ad_rts_gains_new();
  int ok = st && dy && g && ad_unc_rts_levels(&lv, st, dy, 360, &o, 3, g);
  AD_CHECK_MSG(ok && ad_rts_gains_frames(g) == 360, "the gains were not recorded");
  /* The same levels with the per-frame noise (mode 2), for part 2. */
  ok = ok && ad_unc_rts_levels(&lv2, st, dy, 360, &o, 2, NULL);
  AD_CHECK(ok);
  if (ok) {
    AdAnalysis *nom = run_with(st, dy, NULL, NULL);
    AdAnalysis *lin = run_with(st, dy, &lv, g);
    AdAnalysis *lin2 = run_with(st2, dy2, &lv, g);
    AdAnalysis *full2 = run_with(st2, dy2, &lv2, NULL);
    for (int j = 0; nom && lin && lin2 && full2 && j < 7; j++) {
      double size = torque_rms(nom, NULL, j);
      double d1 = torque_rms(lin, nom, j);
      double chg = torque_rms(full2, nom, j), d2 = torque_rms(lin2, full2, j);
      printf("%s: RMS %.4f N.m; 1. linear pass on the data - nominal %.2e; 2. realisation 1: "
             "linear - whole %.2e against its change %.4f (%.1f %%)\n",
             unc_tnames[j], size, d1, d2, chg, 100.0 * d2 / chg);
      /* 1: rounding and the fits' tolerance (0.1 of a fit's SD); measured ≤ 8.4e-4. */
      AD_CHECK_MSG(d1 <= 3e-3 * chg, "%s: the linear pass on the data is %.2e from the nominal",
                   unc_tnames[j], d1);
      /* 2: measured 2.3–5.7 %. */
      AD_CHECK_MSG(d2 <= 0.08 * chg, "%s: linear %.2e from whole against a change of %.4f",
                   unc_tnames[j], d2, chg);
    }
    AD_CHECK(nom && lin && lin2 && full2);
    ad_analysis_free(nom);
    ad_analysis_free(lin);
    ad_analysis_free(lin2);
    ad_analysis_free(full2);
  }
  free(lv2.qw);
  ad_rts_gains_free(g);
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_trc_free(st2);
  ad_trc_free(dy2);
  ad_vlab_trial_free(t);
}

/* RMS over the valid frames of torque j's band SD. */
static double band_sd(const AdUncResult *r, const AdAnalysis *a, int j)
{
  double ss = 0.0;
  size_t n = 0;
  for (size_t f = 0; f < a->n_frames; f++) {
    double v = r->sd[f * AD_UNC_N_SERIES + AD_UNC_SERIES_TORQUE + (size_t)j];
    if (!a->valid[f] || !isfinite(v))
      continue;
    ss += v * v;
    n++;
  }
  return n ? sqrt(ss / (double)n) : (double)NAN;
}

/* Part 4: the pilots' variance ratios (ad_unc_rts_slots) against the same
 * ratio measured on n other draws, each analysed whole (the nominal's
 * levels, its own per-frame noise) and as a linear sample on the pilots'
 * gains; out[k] the measure of torque k, ratio[k] the pilots'. */
static int ratios(double ratio[7], double out[7], const AdTrc *st, const AdTrc *dy,
                  const AdAnalysis *a, int n, uint64_t seed)
{
  AdAnalysisOptions o = unc_analysis_options();
  o.path = AD_KIN_RTS;
  AdUncOptions u = ad_unc_default_options();
  u.seed = seed;
  AdTrc *base = ad_unc_trc_clone(dy);
  AdRtsLevels lv = {0, {0}, {0}, {0}, NULL, 0};
  AdRtsGains *g = ad_rts_gains_new(), *slots[AD_UNC_RTS_SLOTS];
  int ok = base && g;
  if (ok)
    memcpy(base->xyz_m, dy->xyz_m, sizeof(double) * 3 * dy->n_frames * dy->n_markers);
  ok = ok && ad_unc_model_base(base, a, NULL, dy, &o, 1e-3) &&
       ad_unc_rts_levels(&lv, st, dy, a->n_frames, &o, 3, g);
  AdUncBlock proto = {.nominal = a, .st = st, .dy = dy, .dy_base = base, .aopt = &o, .uopt = &u,
                      .sources = AD_UNC_MARKERS | AD_UNC_STATIC, .sigma = 1e-3, .sigma_s = 1e-3,
                      .rts_levels = &lv, .rts_gains = g};
  double r[AD_UNC_N_SERIES];
  int made = ok ? ad_unc_rts_slots(slots, r, &proto, 2) : 0;
  ok = ok && made == AD_UNC_RTS_SLOTS;
  AdUncSums whole = {NULL, NULL, NULL}, lin = {NULL, NULL, NULL};
  double *peaks = malloc(sizeof(double) * (size_t)n * AD_UNC_STRIDE);
  int done = 0, failed = 0;
  proto.stream = 0x7e57ull << 40; /* neither the band's nor the pilots' */
  proto.rts_slots = slots;
  proto.n_rts_slots = made;
  ok = ok && peaks && ad_unc_run_mc(&lin, peaks, &done, &failed, proto, n, 2) == AD_OK &&
       failed == 0;
  proto.rts_gains = NULL;
  proto.rts_slots = NULL;
  proto.n_rts_slots = 0;
  ok = ok && ad_unc_run_mc(&whole, peaks, &done, &failed, proto, n, 2) == AD_OK && failed == 0;
  for (int j = 0; ok && j < 7; j++) {
    int k = AD_UNC_SERIES_TORQUE + j;
    double vw = 0.0, vl = 0.0;
    for (size_t f = 0; f < a->n_frames; f++) {
      double w = ad_unc_sums_var(&whole, f, k), l = ad_unc_sums_var(&lin, f, k);
      if (isfinite(w) && isfinite(l))
        vw += w, vl += l;
    }
    ratio[j] = r[k];
    out[j] = vw / vl;
  }
  ad_unc_sums_free(&whole);
  ad_unc_sums_free(&lin);
  free(peaks);
  for (int i = 0; i < made; i++)
    ad_rts_gains_free(slots[i]);
  ad_rts_gains_free(g);
  ad_trc_free(base);
  return ok;
}

/* Part 4 on part 3's data (st, dy) and its analysis a. */
static void check_ratios(const AdTrc *st, const AdTrc *dy, const AdAnalysis *a)
{
  const char *ns = getenv("ARMDYN_UNC_RTS_RATIO_SAMPLES"), *sd = getenv("ARMDYN_UNC_RTS_LINEAR_SEED");
  int n = ns && atoi(ns) >= 2 ? atoi(ns) : quick ? 8 : 96;
  double ratio[7], meas[7];
  int ok = a && ratios(ratio, meas, st, dy, a, n, sd ? (uint64_t)atoi(sd) : 3);
  AD_CHECK_MSG(ok, "the ratios were not made");
  double worst = 0.0, lr = 0.0, lm = 0.0;
  for (int j = 0; ok && j < 7; j++) {
    printf("%s: the pilots' variance ratio %.3f, measured on %d other draws %.3f\n",
           unc_tnames[j], ratio[j], n, meas[j]);
    worst = fmax(worst, fabs(ratio[j] - meas[j]));
    lr += log(ratio[j]);
    lm += log(meas[j]);
    AD_CHECK_MSG(quick || fabs(ratio[j] - meas[j]) <= AD_RATIO_BAR,
                 "%s: the pilots' ratio %.3f against %.3f measured", unc_tnames[j], ratio[j],
                 meas[j]);
  }
  printf("worst ratio off the measure: %.3f (bar %.2f); sum of ln ratio: the pilots' %.3f, the "
         "measure's %.3f (share %.2f, bar %.2f%s)\n",
         worst, AD_RATIO_BAR, lr, lm, lr / lm, AD_RATIO_SHARE, quick ? ", not held" : "");
  AD_CHECK_MSG(quick || lm >= AD_RATIO_SEEN, "the measure shows no loss (sum of ln %.3f)", lm);
  AD_CHECK_MSG(quick || lr >= AD_RATIO_SHARE * lm,
               "the pilots' ratios (sum of ln %.3f) miss the measured loss (%.3f)", lr, lm);
}

static void test_bands(void)
{
  AdVlabSubject s;
  AdVlabTrial *t = unc_trial_new(&s, 0);
  AdTrc *st = NULL, *dy = NULL;
  if (t)
    unc_realisation(&st, &dy, t, 0, 1e-3, 2);
  AD_CHECK(st && dy);
  AdAnalysis *a = st && dy ? run_with(st, dy, NULL, NULL) : NULL;
  AdUncResult *r[2] = {NULL, NULL};
  for (int k = 0; a && k < 2; k++) {
    AdAnalysisOptions o = unc_analysis_options();
    o.path = AD_KIN_RTS;
    AdUncOptions u = ad_unc_default_options();
    const char *ns = getenv("ARMDYN_UNC_RTS_LINEAR_SAMPLES"), *sd = getenv("ARMDYN_UNC_RTS_LINEAR_SEED");
    u.n_samples = ns && atoi(ns) >= 2 ? atoi(ns) : quick ? 12 : 40;
    u.sensitivity_samples = 0;
    u.sources = AD_UNC_MARKERS | AD_UNC_STATIC; /* the anthropometry would hide them */
    u.seed = sd ? (uint64_t)atoi(sd) : 3;
    u.rts_nominal_levels = k ? 3 : 1;
    AdError err;
    AD_CHECK_MSG(ad_unc_run(&r[k], a, st, dy, &o, &u, &err) == AD_OK, "%s", err.message);
  }
  double worst = 0.0;
  for (int j = 0; r[0] && r[1] && j < 7; j++) {
    double w = band_sd(r[0], a, j), l = band_sd(r[1], a, j);
    printf("%s: band SD whole %.4f, linearised %.4f N.m (ratio %.3f)\n", unc_tnames[j], w, l,
           l / w);
    worst = fmax(worst, fabs(l / w - 1.0));
    AD_CHECK_MSG(quick || fabs(l / w - 1.0) <= AD_BAR, "%s: linearised band SD %.4f against %.4f",
                 unc_tnames[j], l, w);
  }
  printf("worst band SD ratio off 1: %.3f (bar %.2f%s)\n", worst, AD_BAR, quick ? ", not held" : "");
  AD_CHECK(r[0] && r[1]);
  ad_unc_free(r[0]);
  ad_unc_free(r[1]);
  if (a)
    check_ratios(st, dy, a);
  ad_analysis_free(a);
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_vlab_trial_free(t);
}

int main(void)
{
  const char *q = getenv("ARMDYN_UNC_QUICK");
  quick = q && *q && *q != '0';
  AD_TEST_RUN(test_linear_pass);
  AD_TEST_RUN(test_bands);
  return ad_test_finish();
}
