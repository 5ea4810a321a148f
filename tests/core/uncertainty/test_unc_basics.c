/* The uncertainty stage's parts against independent numbers:
 *  - the anthropometric spread: the data file equals the compiled-in table,
 *    and its figures equal the sample SDs computed by hand from the
 *    published values; bad files are refused naming the line;
 *  - a draw applied to segment parameters: lengths kept, mass and inertia
 *    scaled as stated;
 *  - the Monte Carlo of the anthropometric source on a held posture
 *    (elbow at 90°, no marker noise) against the linear propagation of the
 *    spreads through the static moment about the elbow, g Σ m_i d_i;
 *  - reproducibility from the seed, thread count, source lists;
 *  - the samples' fixed smoothing (the kinematics' marker_cutoff_hz). */
#include "ad_test.h"
#include "armdyn/uncertainty.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"
#include "unc_test.h"

#include <math.h>
#include <stdio.h>

static void test_spread_table(void)
{
  AdAnthroSpread d = ad_anthro_spread_default(), f;
  AdError err;
  AD_CHECK_MSG(ad_anthro_spread_read(&f, AD_DATA_DIR "/anthropometry/spread.csv", &err) == AD_OK,
               "%s", err.message);
  for (int g = 0; g < 3; g++) {
    AD_CHECK_ABS(f.mass_rel_sd[g], d.mass_rel_sd[g], 1e-15);
    AD_CHECK_ABS(f.com_sd[g], d.com_sd[g], 1e-15);
    AD_CHECK_ABS(f.rg_rel_sd[g], d.rg_rel_sd[g], 1e-15);
  }
  /* By hand (sample SD, n − 1) from the values in the file. */
  AD_CHECK_ABS(d.mass_rel_sd[0], 0.0889643, 1e-6);
  AD_CHECK_ABS(d.mass_rel_sd[1], 0.0972350, 1e-6);
  AD_CHECK_ABS(d.mass_rel_sd[2], 0.0966934, 1e-6);
  AD_CHECK_ABS(d.com_sd[0], 0.0363444, 1e-6);
  AD_CHECK_ABS(d.com_sd[1], 0.0245851, 1e-6);
  AD_CHECK_ABS(d.com_sd[2], 0.0219393, 1e-6);
  AD_CHECK_ABS(d.rg_rel_sd[0], 0.1181007, 1e-6);
  AD_CHECK_ABS(d.rg_rel_sd[1], 0.0893688, 1e-6);
  /* The hand's: pooled RMS of the other two. */
  AD_CHECK_ABS(d.rg_rel_sd[2], sqrt((0.1181007 * 0.1181007 + 0.0893688 * 0.0893688) / 2), 1e-6);
  AD_CHECK(d.n_values[0][0] == 6 && d.n_values[2][1] == 3 && d.n_values[2][2] == 1);

  const char *bad = "segment,parameter,source,value\nupper_arm,mass,x,0.03\nelbow,mass,x,0.02\n";
  FILE *fp = fopen("unc-bad-spread.csv", "w");
  AD_CHECK(fp != NULL);
  if (fp) {
    fputs(bad, fp);
    fclose(fp);
    AD_CHECK(ad_anthro_spread_read(&f, "unc-bad-spread.csv", &err) == AD_ERR_PARSE);
    AD_CHECK_MSG(strstr(err.message, "unc-bad-spread.csv:3") && strstr(err.message, "elbow"),
                 "%s", err.message);
    remove("unc-bad-spread.csv");
  }
}

static void test_perturb_apply(void)
{
  AdSegmentParams seg[3] = {{1.85, 0.13, 0.17, 1e-3, 1.4e-2, 1.4e-2},
                            {1.05, 0.12, 0.16, 5e-4, 6.9e-3, 6.9e-3},
                            {0.39, 0.05, 0.05, 1e-4, 2.1e-4, 2.1e-4}};
  AdSegmentParams p[3];
  memcpy(p, seg, sizeof p);
  AdAnthroPerturb d = {{1.1, 0.9, 1.0}, {0.02, -0.01, 0.0}, {1.05, 1.0, 0.8}};
  ad_anthro_perturb_apply(p, &d);
  for (int g = 0; g < 3; g++) {
    double len = seg[g].a + seg[g].b;
    AD_CHECK_ABS(p[g].a + p[g].b, len, 1e-15);
    AD_CHECK_ABS(p[g].a, seg[g].a + d.com_shift[g] * len, 1e-15);
    AD_CHECK_ABS(p[g].mass, seg[g].mass * d.mass_factor[g], 1e-15);
    double k = d.mass_factor[g] * d.rg_factor[g] * d.rg_factor[g];
    AD_CHECK_ABS(p[g].Jyy, seg[g].Jyy * k, 1e-15);
    AD_CHECK_ABS(p[g].Jxx, seg[g].Jxx * k, 1e-15);
  }
}

static void test_sources_parse(void)
{
  unsigned b = 0;
  AdError err;
  AD_CHECK(ad_unc_sources_parse("markers,static", &b, &err) == AD_OK);
  AD_CHECK(b == (AD_UNC_MARKERS | AD_UNC_STATIC));
  AD_CHECK(ad_unc_sources_parse("anthropometry", &b, &err) == AD_OK && b == AD_UNC_ANTHROPOMETRY);
  AD_CHECK(ad_unc_sources_parse("markers,wind", &b, &err) == AD_ERR_BAD_INPUT);
  AD_CHECK_MSG(strstr(err.message, "'wind'") != NULL, "%s", err.message);
  AD_CHECK(ad_unc_sources_parse("", &b, &err) == AD_ERR_BAD_INPUT);
}

/* Static and dynamic TRCs of the default subject holding `angle`. */
static void held_pose(AdTrc **st, AdTrc **dy, AdVlabSubject *s, const double angle[7],
                      size_t n_frames, double sigma, AdRng *rng)
{
  ad_vlab_subject_default(s, ad_v3(0.3, 0.5, 0.9));
  AdVec3 m16[AD_MK_N_ROLES], held[AD_MK_N_ROLES];
  AD_CHECK(ad_vlab_markers(m16, s, s->static_angle, NULL) == AD_OK);
  AD_CHECK(ad_vlab_markers(held, s, angle, NULL) == AD_OK);
  AdVec3 *sp = malloc(sizeof(AdVec3) * 30 * AD_MK_N_ROLES), *dp = malloc(sizeof(AdVec3) * n_frames * 9);
  for (size_t f = 0; f < 30; f++)
    memcpy(sp + f * AD_MK_N_ROLES, m16, sizeof m16);
  for (size_t f = 0; f < n_frames; f++)
    memcpy(dp + f * 9, held + AD_MK_DYNAMIC, sizeof(AdVec3) * 9);
  *st = ml_trc_3d(sp, 30, AD_MK_N_ROLES, 0, sigma, rng, 60.0);
  *dy = ml_trc_3d(dp, n_frames, 9, AD_MK_DYNAMIC, sigma, rng, 60.0);
  free(sp);
  free(dp);
}

static AdAnalysisOptions paper_options(void)
{
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  return o;
}

static void test_anthropometry_against_linear(void)
{
  static const double angle[7] = {0, 0, 0, AD_PI / 2, 0, 0, 0};
  AdVlabSubject s;
  AdTrc *st = NULL, *dy = NULL;
  held_pose(&st, &dy, &s, angle, 60, 0.0, NULL);
  AdAnalysisOptions o = paper_options();
  AdAnalysis *a = NULL;
  AdError err;
  AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
  AdUncOptions u = ad_unc_default_options();
  u.n_samples = 400;
  u.sources = AD_UNC_ANTHROPOMETRY;
  u.marker_noise_m = 1e-4;
  AdUncResult *r = NULL;
  if (a)
    AD_CHECK_MSG(ad_unc_run(&r, a, st, dy, &o, &u, &err) == AD_OK, "%s", err.message);
  if (r) {
    /* Forearm and hand CoMs lie on one line through the elbow, so the
     * moment about the flexion axis is proportional to m2 a2 + m3 (L2 + a3);
     * its relative variance to first order, with a truncated (±3σ) normal's
     * variance factor 0.97330. */
    const AdAnthroSpread *sp = &u.spread;
    double m2 = a->model.body[1].mass, a2 = a->model.body[1].a,
           L2 = a2 + a->model.body[1].b, m3 = a->model.body[2].mass,
           a3 = a->model.body[2].a, L3 = a3 + a->model.body[2].b;
    double mom = m2 * a2 + m3 * (L2 + a3);
    double var = pow(m2 * a2 * sp->mass_rel_sd[1], 2) + pow(m2 * L2 * sp->com_sd[1], 2) +
                 pow(m3 * (L2 + a3) * sp->mass_rel_sd[2], 2) + pow(m3 * L3 * sp->com_sd[2], 2);
    double rel_lin = sqrt(0.97330 * var) / mom;
    size_t f = 30;
    double v = ad_unc_series_value(a, f, AD_UNC_SERIES_MOMENT + 3);
    double rel_mc = r->sd[f * AD_UNC_N_SERIES + AD_UNC_SERIES_MOMENT + 3] / fabs(v);
    printf("held elbow 90 deg: flexion moment %.3f N m, relative sd Monte Carlo %.4f, linear %.4f\n",
           v, rel_mc, rel_lin);
    AD_CHECK_REL(rel_mc, rel_lin, 0.08, 0.0);
    ad_unc_free(r);
  }
  ad_analysis_free(a);
  ad_trc_free(st);
  ad_trc_free(dy);
}

static void test_reproducible_and_sensitivity(void)
{
  static const double angle[7] = {0.3, 0.2, 0.1, 1.2, 0.2, 0.1, 0.0};
  AdVlabSubject s;
  AdTrc *st = NULL, *dy = NULL;
  AdRng rng;
  ad_rng_seed(&rng, 3);
  held_pose(&st, &dy, &s, angle, 90, 2e-3, &rng);
  AdAnalysisOptions o = paper_options();
  AdAnalysis *a = NULL;
  AdError err;
  AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
  AdUncOptions u = ad_unc_default_options();
  u.n_samples = 24;
  u.seed = 11;
  u.sensitivity_samples = 12;
  AdUncResult *r1 = NULL, *r2 = NULL, *r3 = NULL, *r4 = NULL;
  if (a) {
    AD_CHECK(ad_unc_run(&r1, a, st, dy, &o, &u, &err) == AD_OK);
    AD_CHECK(ad_unc_run(&r2, a, st, dy, &o, &u, &err) == AD_OK);
    u.n_threads = 1;
    AD_CHECK(ad_unc_run(&r3, a, st, dy, &o, &u, &err) == AD_OK);
    u.seed = 12;
    AD_CHECK(ad_unc_run(&r4, a, st, dy, &o, &u, &err) == AD_OK);
    u.sources |= AD_UNC_CALIBRATION;
    AdUncResult *rc = NULL;
    AD_CHECK(ad_unc_run(&rc, a, st, dy, &o, &u, &err) == AD_ERR_BAD_INPUT && rc == NULL);
    AD_CHECK_MSG(strstr(err.message, "calibration") != NULL, "%s", err.message);
  }
  if (r1 && r2 && r3 && r4) {
    int same = 1, close = 1, differ = 0;
    for (size_t i = 0; i < a->n_frames * AD_UNC_N_SERIES; i++) {
      if (!isfinite(r1->lo[i]))
        continue;
      same &= r1->lo[i] == r2->lo[i] && r1->hi[i] == r2->hi[i];
      close &= fabs(r1->hi[i] - r3->hi[i]) <= 1e-9 * (fabs(r1->hi[i]) + 1e-9);
      differ |= r1->hi[i] != r4->hi[i];
    }
    AD_CHECK_MSG(same, "same seed, same threads: bands differ");
    AD_CHECK_MSG(close, "1 and 2 threads: bands differ beyond rounding");
    AD_CHECK_MSG(differ, "another seed gave the same bands");
    AD_CHECK_REL(r1->marker_noise_m, 2e-3, 0.25, 0.0);
    /* Every band holds the nominal value; shares sum to 1. */
    for (int k = 0; k < AD_UNC_N_SERIES; k++) {
      double v = ad_unc_series_value(a, 45, k);
      size_t i = 45 * AD_UNC_N_SERIES + (size_t)k;
      AD_CHECK(r1->lo[i] <= v && v <= r1->hi[i]);
      double sum = 0.0;
      for (int q = 0; q < AD_UNC_N_SOURCES; q++)
        if (isfinite(r1->share[q][k]))
          sum += r1->share[q][k];
      AD_CHECK_ABS(sum, 1.0, 1e-12);
      AD_CHECK(r1->dominant[k] >= 0 && r1->dominant[k] != 1);
      AD_CHECK(isnan(r1->share[1][k]));
      AD_CHECK(r1->peak_max[k].lo <= r1->peak_max[k].value &&
               r1->peak_max[k].value <= r1->peak_max[k].hi);
    }
    /* The arm is held still, so the hand's speed is noise about 0 m/s: its
     * band, a magnitude's, never goes below 0 (a symmetric band would). */
    int speed_nonneg = 1, speed_at_zero = 0;
    for (size_t f = 0; f < a->n_frames; f++) {
      double lo = r1->lo[f * AD_UNC_N_SERIES + AD_UNC_SERIES_HAND_SPEED];
      if (isfinite(lo)) {
        speed_nonneg &= lo >= 0.0;
        speed_at_zero += lo == 0.0;
      }
    }
    AD_CHECK_MSG(speed_nonneg, "a hand speed band goes below 0 m/s");
    AD_CHECK_MSG(speed_at_zero > 0, "no hand speed band reaches 0 m/s on a held arm");
    /* Joint angles do not depend on the segments' masses. */
    for (int k = AD_UNC_SERIES_ANGLE; k < AD_UNC_SERIES_HAND_SPEED; k++)
      AD_CHECK_ABS(r1->share[3][k], 0.0, 1e-12);
  }
  ad_unc_free(r1);
  ad_unc_free(r2);
  ad_unc_free(r3);
  ad_unc_free(r4);
  ad_analysis_free(a);
  ad_trc_free(st);
  ad_trc_free(dy);
}

/* The samples' fixed smoothing (AdUncOptions.fixed_smoothing, off by
 * default: not calibrated, README): the kinematics honour
 * AdSmoothOptions.marker_cutoff_hz — 27 cut-offs of 6 Hz give the analysis
 * at the single 6 Hz cut-off (another code path: one factorisation for
 * every coordinate) to rounding, one coordinate at 3 Hz changes it — and
 * bands with it come out no wider than with GCV in every sample (they
 * leave out the spread of the GCV choice) and not far narrower. */
static int median_cmp(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static void test_fixed_smoothing(void)
{
  AdVlabSubject s;
  AdVlabTrial *t = unc_trial_new(&s, 0);
  if (!t)
    return;
  AdRng rng;
  ad_rng_seed(&rng, 21);
  AdTrc *st = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, 1e-3, &rng, 60.0);
  AdTrc *dy = ml_trc_3d(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, 1e-3, &rng, 60.0);
  /* Per-coordinate marker cut-offs: the marker-smoothing paths' (the rts
   * default smooths joint coordinates, not markers). */
  AdAnalysisOptions o = unc_analysis_options();
  o.path = AD_KIN_CONSISTENT;
  o.smooth.method = AD_SMOOTH_SPLINE_CUTOFF;
  o.smooth.cutoff_hz = 6.0;
  double fc[27];
  for (int i = 0; i < 27; i++)
    fc[i] = 6.0;
  AdAnalysisOptions o2 = o;
  o2.smooth.marker_cutoff_hz = fc;
  AdAnalysis *a1 = NULL, *a2 = NULL, *a3 = NULL;
  AdError err;
  AD_CHECK_MSG(ad_analysis_run(&a1, st, dy, &o, &err) == AD_OK, "%s", err.message);
  AD_CHECK_MSG(ad_analysis_run(&a2, st, dy, &o2, &err) == AD_OK, "%s", err.message);
  fc[4] = 3.0; /* the second marker's y */
  AD_CHECK_MSG(ad_analysis_run(&a3, st, dy, &o2, &err) == AD_OK, "%s", err.message);
  if (a1 && a2 && a3) {
    double d12 = 0.0, d13 = 0.0, scale = 0.0;
    for (size_t i = 0; i < a1->n_frames * AD_NTORQUE; i++)
      if (a1->valid[i / AD_NTORQUE]) {
        d12 = fmax(d12, fabs(a1->torque[i] - a2->torque[i]));
        d13 = fmax(d13, fabs(a1->torque[i] - a3->torque[i]));
        scale = fmax(scale, fabs(a1->torque[i]));
      }
    AD_CHECK_MSG(d12 <= 1e-9 * scale, "27 x 6 Hz against 6 Hz: %g N m", d12);
    AD_CHECK_MSG(d13 > 1e-4 * scale, "one coordinate at 3 Hz changed nothing (%g N m)", d13);
  }
  ad_analysis_free(a1);
  ad_analysis_free(a2);
  ad_analysis_free(a3);
  /* The bands (GCV, the default smoothing), markers source only. */
  o = unc_analysis_options();
  o.path = AD_KIN_CONSISTENT;
  AdAnalysis *a = NULL;
  AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
  AdUncOptions u = ad_unc_default_options();
  u.n_samples = 30;
  u.sources = AD_UNC_MARKERS;
  AdUncResult *rg = NULL, *rf = NULL;
  if (a) {
    AD_CHECK(ad_unc_run(&rg, a, st, dy, &o, &u, &err) == AD_OK);
    u.fixed_smoothing = 1;
    AD_CHECK(ad_unc_run(&rf, a, st, dy, &o, &u, &err) == AD_OK);
  }
  if (rg && rf) {
    for (int k = 0; k < AD_NTORQUE; k++) {
      double ratio[400];
      size_t m = 0;
      for (size_t f = 0; f < a->n_frames && m < 400; f++) {
        size_t i = f * AD_UNC_N_SERIES + (size_t)k;
        if (isfinite(rg->sd[i]) && isfinite(rf->sd[i]) && rg->sd[i] > 0.0)
          ratio[m++] = rf->sd[i] / rg->sd[i];
      }
      AD_CHECK(m > 100);
      if (m == 0)
        continue;
      qsort(ratio, m, sizeof *ratio, median_cmp);
      double med = ratio[m / 2];
      AD_CHECK_MSG(med > 0.5 && med < 1.05, "%s: median band SD fixed / GCV %.3f", unc_tnames[k],
                   med);
    }
  }
  ad_unc_free(rg);
  ad_unc_free(rf);
  ad_analysis_free(a);
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_vlab_trial_free(t);
}

/* ad_unc_run_2d refuses what it cannot use, naming it. */
static void test_2d_input_errors(void)
{
  static const double angle[7] = {0.3, 0.2, 0.1, 1.2, 0.2, 0.1, 0.0};
  AdVlabSubject s;
  AdTrc *st = NULL, *dy = NULL;
  held_pose(&st, &dy, &s, angle, 30, 0.0, NULL);
  AdAnalysisOptions o = paper_options();
  AdAnalysis *a = NULL;
  AdError err;
  AD_CHECK(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK);
  AdUnc2D u2;
  memset(&u2, 0, sizeof u2);
  AdVec3 X[5] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  double uv[10] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  AdUncOptions u = ad_unc_default_options();
  u.n_samples = 4;
  AdUncResult *r = NULL;
  u2.n_cams = 1;
  if (a) {
    AD_CHECK(ad_unc_run_2d(&r, a, st, dy, &u2, &o, &u, &err) == AD_ERR_BAD_INPUT && !r);
    AD_CHECK_MSG(strstr(err.message, "1 cameras") != NULL, "%s", err.message);
    u2.n_cams = 2;
    for (int c = 0; c < 2; c++) {
      u2.ctrl_X[c] = X;
      u2.ctrl_uv[c] = uv;
      u2.n_ctrl[c] = 5;
    }
    AD_CHECK(ad_unc_run_2d(&r, a, st, dy, &u2, &o, &u, &err) == AD_ERR_BAD_INPUT && !r);
    AD_CHECK_MSG(strstr(err.message, "camera 1 has 5 control points") != NULL, "%s",
                 err.message);
  }
  ad_analysis_free(a);
  ad_trc_free(st);
  ad_trc_free(dy);
}

int main(void)
{
  AD_TEST_RUN(test_2d_input_errors);
  AD_TEST_RUN(test_spread_table);
  AD_TEST_RUN(test_perturb_apply);
  AD_TEST_RUN(test_sources_parse);
  AD_TEST_RUN(test_anthropometry_against_linear);
  AD_TEST_RUN(test_reproducible_and_sensitivity);
  AD_TEST_RUN(test_fixed_smoothing);
  return ad_test_finish();
}
