/* The static trial's part of the bands on many static trials (issue 16).
 * The static trial averages its 30 frames, so its error is one draw of a
 * few dozen numbers per trial: core-unc-coverage's 16 realisations pin its
 * true SD only to about ±18 %, too loosely for the 3 mm conditions (README
 * "Uncertainty"). Here the static source is tested alone, on K = 128
 * static trials about ONE dynamic trial, at a fraction of the coverage
 * test's cost per realisation (one analysis each, not 80):
 *   - the truth of the static part: A(noisy dynamic, static trial k) −
 *     A(noisy dynamic, TRUE static trial), per frame and torque (the
 *     split of bench-unc-cause);
 *   - the band: the static source alone (AD_UNC_STATIC, M = 30 samples)
 *     about J = 4 of the K analyses; their variances
 *     pooled per frame stand for every trial's band, scaled by each
 *     trial's own σ_s (the static trial's frame-to-frame scatter,
 *     ad_unc_static_scatter, which the samples' noise is: the static
 *     part is linear in it at these noise levels).
 * Checked per component, on the lift, the forward and the sideways reach
 * at 3 mm (RTS or the analysis' default path, unc_test.h): the true static
 * error lies within the 95 % band in 90–98.5 % of the frames × trials (as
 * core-unc-coverage's bars, at most one outside 90–98 %), and the band's
 * RMS SD is within a factor 1.25 of the static part's RMS error (0.8–1.25;
 * 128 trials give that error to about ±6–9 %, the 4 × 30 samples the
 * band's to about ±6 %). Measured (RTS): 93.3 / 95.7 / 98.2 % (worst low /
 * median / worst high), 20 of 21 within 90–98 %, ratio 0.96–1.18 (the
 * 98.2 % and the 1.18 are the sideways reach's T10x1, whose first 128
 * trials err little: 0.0089 N·m, 0.0092 over 256, where it covers 95.7 %
 * with a ratio of 1.00).
 * A band made too narrow fails: ARMDYN_UNC_STATIC_SCALE=0.5 gives the
 * samples half the static noise (65.5–74.8 %, all 21 fail; with 0.75
 * 82.9–92.3 %, 20 fail). 2.6 s CPU.
 * ARMDYN_UNC_QUICK=1 (the sanitizer run: memory, not calibration) runs
 * the lift only, on 8 trials, one band of 10 samples, and checks no bar. */
#include "ad_test.h"
#include "armdyn/uncertainty.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"
#include "unc_internal.h"
#include "unc_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static int quick;
/* Every component's coverage and band SD ÷ RMS error, for the summary. */
static double all_cov[3 * 7], all_ratio[3 * 7];
static int n_all;
static double noise_scale = 1.0;
/* ARMDYN_UNC_STATIC_KJM=K,J,M: K static trials, J bands of M samples;
 * ARMDYN_UNC_STATIC_ONLY=m: motion m only (0, 1, 2);
 * ARMDYN_UNC_STATIC_SIGMA=mm the noise (3). */
static int n_k = 128, n_j = 4, n_m = 30;

static void run_case(const char *label, int motion, double sigma_m)
{
  int K = quick ? 8 : n_k, J = quick ? 1 : n_j, M = quick ? 10 : n_m;
  AdVlabSubject s;
  AdError err;
  AdVlabTrial *t = unc_trial_new(&s, motion);
  if (!t)
    return;
  size_t nf = t->n_frames, nn = nf * 7;
  AdTrc *st_r = NULL, *dy = NULL;
  unc_realisation(&st_r, &dy, t, motion, sigma_m, 0);
  AdRng rng0;
  ad_rng_seed(&rng0, 1u);
  AdTrc *st0 = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, 0.0, &rng0, 60.0);
  AdAnalysisOptions o = unc_analysis_options();
  AdAnalysis *a0 = NULL;
  if (J > K)
    J = K;
  double *err_k = malloc(sizeof(double) * (nn * (size_t)K + 1));
  double *sd2 = calloc(nn + 1, sizeof(double));
  double *scale = malloc(sizeof(double) * ((size_t)K + 1));
  int *nsd = calloc(nn + 1, sizeof(int));
  AD_CHECK(st_r && dy && st0 && err_k && sd2 && scale && nsd);
  if (st0 && dy)
    AD_CHECK_MSG(ad_analysis_run(&a0, st0, dy, &o, &err) == AD_OK, "%s", err.message);
  double sig_j = 0.0;
  int n_bands = 0;
  for (int k = 0; a0 && err_k && sd2 && scale && nsd && k < K; k++) {
    AdRng rs;
    ad_rng_seed(&rs, 5000u + (unsigned)motion * 131u + (unsigned)(sigma_m * 1e4) * 17u +
                         (unsigned)k);
    AdTrc *st = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, sigma_m, &rs, 60.0);
    AdAnalysis *a = NULL;
    for (size_t i = 0; i < nn; i++)
      err_k[(size_t)k * nn + i] = NAN;
    scale[k] = st ? ad_unc_static_scatter(st, &o.protocol) : (double)NAN;
    if (st)
      AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
    for (size_t f = 0; a && f < nf && f < a->n_frames && f < a0->n_frames; f++)
      for (int j = 0; a->valid[f] && a0->valid[f] && j < 7; j++)
        err_k[(size_t)k * nn + f * 7 + (size_t)j] =
            a->torque[f * AD_NTORQUE + (size_t)j] - a0->torque[f * AD_NTORQUE + (size_t)j];
    if (a && k < J) {
      AdUncOptions u = ad_unc_default_options();
      u.n_samples = M;
      u.seed = 7 + (uint64_t)k;
      u.sources = AD_UNC_STATIC;
      u.static_noise_m = noise_scale * scale[k];
      u.rts_nominal_levels = unc_rts_levels(u.rts_nominal_levels);
      AdUncResult *r = NULL;
      AD_CHECK_MSG(ad_unc_run(&r, a, st, dy, &o, &u, &err) == AD_OK, "%s", err.message);
      for (size_t f = 0; r && f < nf && f < a->n_frames; f++)
        for (int j = 0; j < 7; j++) {
          double sd = r->sd[f * AD_UNC_N_SERIES + (size_t)(AD_UNC_SERIES_TORQUE + j)];
          if (isfinite(sd)) {
            sd2[f * 7 + (size_t)j] += sd * sd;
            nsd[f * 7 + (size_t)j]++;
          }
        }
      if (r) {
        sig_j += scale[k];
        n_bands++;
      }
      ad_unc_free(r);
    }
    ad_analysis_free(a);
    ad_trc_free(st);
  }
  /* Each trial's band: the J bands' pooled variance at the J trials'
   * mean σ_s, scaled to the trial's own σ_s. */
  sig_j = n_bands > 0 ? sig_j / n_bands : (double)NAN;
  AD_CHECK_MSG(sig_j > 0.0, "%s: no band of the static source", label);
  double z = ad_unc_band_z(ad_unc_default_options().level);
  printf("%-9s %.0f mm, %d static trials, %d bands of %d samples: coverage %% / RMS error / "
         "band SD (N.m)",
         label, sigma_m * 1e3, K, J, M);
  for (int j = 0; a0 && err_k && sd2 && scale && nsd && j < 7; j++) {
    int in = 0, n = 0, unbanded = 0;
    double e2 = 0.0, s2 = 0.0;
    for (int k = 0; k < K; k++)
      for (size_t f = 0; f < nf; f++) {
        size_t i = f * 7 + (size_t)j;
        double e = err_k[(size_t)k * nn + i];
        if (!isfinite(e) || !isfinite(scale[k]) || !(sig_j > 0.0))
          continue;
        if (nsd[i] == 0) { /* a frame with a true error but no band */
          unbanded++;
          continue;
        }
        double sd = sqrt(sd2[i] / nsd[i]) * scale[k] / sig_j;
        in += fabs(e) <= z * sd;
        n++;
        e2 += e * e;
        s2 += sd * sd;
      }
    double cov = n > 0 ? 100.0 * in / n : 0.0;
    double ratio = e2 > 0.0 ? sqrt(s2 / e2) : (double)NAN;
    printf("  %s %.1f/%.4f/%.4f", unc_tnames[j], cov, n > 0 ? sqrt(e2 / n) : (double)NAN,
           n > 0 ? sqrt(s2 / n) : (double)NAN);
    AD_CHECK_MSG(n > 0, "%s: no frame of %s analysed", label, unc_tnames[j]);
    AD_CHECK_MSG(unbanded == 0, "%s: %d frames of %s with an error and no band", label,
                 unbanded, unc_tnames[j]);
    if (n_all < 3 * 7) {
      all_cov[n_all] = cov;
      all_ratio[n_all++] = ratio;
    }
    if (quick)
      continue;
    AD_CHECK_MSG(cov >= 90.0 && cov <= 98.5, "%s %.0f mm: static part %s coverage %.1f %%",
                 label, sigma_m * 1e3, unc_tnames[j], cov);
    AD_CHECK_MSG(ratio >= 0.8 && ratio <= 1.25,
                 "%s %.0f mm: static part %s band SD / RMS error %.2f", label, sigma_m * 1e3,
                 unc_tnames[j], ratio);
  }
  printf("\n");
  free(err_k);
  free(sd2);
  free(scale);
  free(nsd);
  ad_analysis_free(a0);
  ad_trc_free(st0);
  ad_trc_free(st_r);
  ad_trc_free(dy);
  ad_vlab_trial_free(t);
}

static void test_static_part(void)
{
  printf("kinematics: %s\n", unc_path() == AD_KIN_RTS ? "rts" : "consistent");
  const char *only = getenv("ARMDYN_UNC_STATIC_ONLY");
  const char *sg = getenv("ARMDYN_UNC_STATIC_SIGMA");
  double sigma = sg && atof(sg) > 0.0 ? atof(sg) * 1e-3 : 3e-3;
  static const char *const names[3] = {"lift", "reach", "sideways"};
  for (int m = 0; m < (quick ? 1 : 3); m++)
    if (!only || atoi(only) == m)
      run_case(names[m], m, sigma);
  if (n_all == 0)
    return;
  int within = 0;
  for (int i = 0; i < n_all; i++)
    within += all_cov[i] >= 90.0 && all_cov[i] <= 98.0;
  qsort(all_cov, (size_t)n_all, sizeof all_cov[0], unc_cmp_double);
  qsort(all_ratio, (size_t)n_all, sizeof all_ratio[0], unc_cmp_double);
  printf("static part over %d components: worst low %.1f %%, median %.1f %%, worst high %.1f %%, "
         "%d within 90-98 %%; band SD / RMS error %.2f-%.2f (median %.2f)\n",
         n_all, all_cov[0], all_cov[n_all / 2], all_cov[n_all - 1], within, all_ratio[0],
         all_ratio[n_all - 1], all_ratio[n_all / 2]);
  /* As core-unc-coverage: at most one component outside 90–98 %. */
  AD_CHECK_MSG(quick || within >= n_all - 1, "only %d of %d within 90-98 %%", within, n_all);
}

int main(void)
{
  const char *q = getenv("ARMDYN_UNC_QUICK");
  quick = q && *q && *q != '0';
  const char *sc = getenv("ARMDYN_UNC_STATIC_SCALE");
  if (sc && atof(sc) > 0.0 && atof(sc) < 10.0)
    noise_scale = atof(sc);
  const char *kj = getenv("ARMDYN_UNC_STATIC_KJM");
  if (kj && (sscanf(kj, "%d,%d,%d", &n_k, &n_j, &n_m) != 3 || n_k < 2 || n_k > 4096 ||
             n_j < 1 || n_m < 2)) {
    fprintf(stderr, "test-core-unc-static: bad ARMDYN_UNC_STATIC_KJM=%s\n", kj);
    return 2;
  }
  if (noise_scale != 1.0)
    printf("the samples' static noise scaled by %.2f\n", noise_scale);
  AD_TEST_RUN(test_static_part);
  return ad_test_finish();
}
