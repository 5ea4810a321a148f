/* Conformance: the noise-free example trial of ../shared/data/vectors/
 * arm-trial (static and dynamic TRC of the reference arm, true torques from
 * an independent Newton–Euler) analysed end to end with the paper's
 * anthropometry must reproduce the true torques within a fraction of a
 * percent of their range away from the first and last half second. Both
 * kinematics paths and both spline orders are run; the figures are
 * printed. */
#include "ad_test.h"
#include "armdyn/analysis.h"
#include "armdyn/csv.h"

#include <math.h>

static const char *const names[7] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                     "T21x2", "T32y2", "T32z2"};

/* Worst component's RMS error in % of its true range, frames with
 * 0.5 s ≤ t ≤ T − 0.5 s. pct: 7 per-component figures. */
static double compare(const AdAnalysis *a, const AdCsv *truth, double pct[7], int *n_cmp)
{
  size_t n = ad_csv_n_rows(truth);
  int col[7];
  for (int j = 0; j < 7; j++)
    col[j] = ad_csv_find(truth, names[j]);
  double t_end = a->time_s[a->n_frames - 1], worst = 0.0;
  *n_cmp = 0;
  for (int j = 0; j < 7; j++) {
    double lo = HUGE_VAL, hi = -HUGE_VAL, ss = 0.0;
    int k = 0;
    for (size_t f = 0; f < n && f < a->n_frames; f++) {
      double v;
      ad_csv_double(truth, f, (size_t)col[j], &v, NULL);
      lo = fmin(lo, v);
      hi = fmax(hi, v);
      double t = a->time_s[f];
      if (t < 0.5 || t > t_end - 0.5)
        continue;
      if (!a->valid[f]) {
        ss = HUGE_VAL;
        continue;
      }
      double e = a->torque[f * 7 + (size_t)j] - v;
      ss += e * e;
      k++;
    }
    pct[j] = 100.0 * sqrt(ss / k) / (hi - lo);
    worst = fmax(worst, pct[j]);
    *n_cmp = k;
  }
  return worst;
}

static void test_arm_trial(void)
{
  char sp[1024], dp[1024], tp[1024];
  if (!ad_test_conformance_path(sp, sizeof sp, "vectors/arm-trial/static.trc"))
    exit(AD_TEST_SKIP);
  ad_test_conformance_path(dp, sizeof dp, "vectors/arm-trial/dyn.trc");
  ad_test_conformance_path(tp, sizeof tp, "vectors/arm-trial/truth_torques.csv");
  AdTrc *st = NULL, *dy = NULL;
  AdCsv *truth = NULL;
  AdError err;
  AD_CHECK(ad_trc_read(sp, &st, &err) == AD_OK);
  AD_CHECK(ad_trc_read(dp, &dy, &err) == AD_OK);
  AD_CHECK(ad_csv_read(tp, &truth, &err) == AD_OK);
  if (!st || !dy || !truth)
    return;
  AD_CHECK(ad_csv_n_rows(truth) == dy->n_frames);
  struct {
    const char *name;
    AdKinPath path;
    int m;
    /* % of range, worst component: the trial is noise-free, so the
     * quintic reproduces it to ~3e-4 %, the cubic (its accelerations
     * tied to 0 at the ends) to ~0.08 %. */
    double bound;
  } cases[] = {
      {"consistent, GCV quintic", AD_KIN_CONSISTENT, 3, 0.01},
      {"consistent, GCV cubic", AD_KIN_CONSISTENT, 2, 0.2},
      {"raw, GCV quintic", AD_KIN_RAW, 3, 0.01},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    AdAnalysisOptions o = ad_analysis_default_options();
    o.mass_kg = 65.0;
    o.height_m = 1.74;
    o.anthropometry = AD_ANTHRO_PAPER;
    o.path = cases[c].path;
    o.smooth.spline_m = cases[c].m;
    AdAnalysis *a = NULL;
    AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
    if (!a)
      continue;
    double pct[7];
    int k;
    double worst = compare(a, truth, pct, &k);
    printf("arm-trial, %-24s (cut-offs %.1f-%.1f Hz): RMS error %% of range", cases[c].name,
           a->kin->cutoff_min_hz, a->kin->cutoff_max_hz);
    for (int j = 0; j < 7; j++)
      printf(" %s %.4f", names[j], pct[j]);
    printf(" (%d frames)\n", k);
    AD_CHECK_MSG(worst < cases[c].bound, "%s: worst %.3f %%", cases[c].name, worst);
    AD_CHECK(a->n_valid == (int)a->n_frames);
    ad_analysis_free(a);
  }
  ad_csv_free(truth);
  ad_trc_free(st);
  ad_trc_free(dy);
}

int main(void)
{
  AD_TEST_RUN(test_arm_trial);
  return ad_test_finish();
}
