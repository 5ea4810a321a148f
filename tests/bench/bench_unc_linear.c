/* The first-order method (AdUncOptions.method = AD_UNC_METHOD_LINEAR,
 * linear_bands.c) against Monte Carlo (issue 16): bench-unc-linear, on the virtual-lab
 * trials of the coverage test (unc_test.h): 3D markers with known noise,
 * the markers and static sources, the noise estimated from the data. Per
 * condition (motion × σ, n_rep noise realisations): the coverage of the
 * TRUE torque by the linear band per component (the bar 90–98 %),
 * and the ratio of the linear band's SD to the Monte Carlo band's SD (60
 * samples, as the coverage test) per component, median and worst over the
 * frames, and both methods' counts within 90–98 %. Also the bands' CPU
 * time. A benchmark, not a test: it prints figures (README "Uncertainty";
 * `ninja -C build benchmarks`; ARMDYN_UNC_LINEAR_REPS realisations per
 * condition, default 8; about 90 s of CPU at 8; ARMDYN_UNC_LINEAR_RAW=1:
 * with the raw kinematics instead; ARMDYN_UNC_LINEAR_ONLY=m: only motion
 * m, 0 lift, 1 reach, 7 or 11; ARMDYN_UNC_LINEAR_FRAMES: one realisation
 * frame by frame, below). */
#include "ad_test.h"
#include "armdyn/uncertainty.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"
#include "unc_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double all_cov[64 * 7], all_cov_mc[64 * 7], all_ratio[64 * 7];
static int n_cov, n_cov_mc, n_ratio, n_rep_env = 8;
static double cpu_mc, cpu_lin;

static double cpu_now(void)
{
  return (double)clock() / CLOCKS_PER_SEC;
}

static void run_case(const char *label, int motion, double sigma_m, int n_rep)
{
  AdVlabSubject s;
  AdError err;
  AdVlabTrial *t = unc_trial_new(&s, motion);
  if (!t)
    return;
  int in[7] = {0}, n[7] = {0}, inm[7] = {0}, nm[7] = {0};
  double *ratio = malloc(sizeof(double) * (t->n_frames * (size_t)n_rep + 1) * 7);
  size_t nr[7] = {0};
  size_t cap = t->n_frames * (size_t)n_rep;
  for (int rep = 0; ratio && rep < n_rep; rep++) {
    AdRng rng;
    ad_rng_seed(&rng, 1000u + (unsigned)motion * 97u + (unsigned)(sigma_m * 1e4) * 13u +
                          (unsigned)rep);
    AdTrc *st = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, sigma_m, &rng, 60.0);
    AdTrc *dy = ml_trc_3d(t->markers, 360, 9, AD_MK_DYNAMIC, sigma_m, &rng, 60.0);
    AdAnalysisOptions o = unc_analysis_options();
    if (getenv("ARMDYN_UNC_LINEAR_RAW")) /* the raw kinematics (no pronation refit) */
      o.path = AD_KIN_RAW;
    AdAnalysis *a = NULL;
    AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
    AdUncOptions u = ad_unc_default_options();
    u.n_samples = 60;
    u.seed = 7 + (uint64_t)rep;
    u.sources = AD_UNC_MARKERS | AD_UNC_STATIC;
    AdUncResult *rm = NULL, *rl = NULL;
    double c0 = cpu_now();
    if (a)
      AD_CHECK_MSG(ad_unc_run(&rm, a, st, dy, &o, &u, &err) == AD_OK, "%s", err.message);
    double c1 = cpu_now();
    u.method = AD_UNC_METHOD_LINEAR;
    if (a)
      AD_CHECK_MSG(ad_unc_run(&rl, a, st, dy, &o, &u, &err) == AD_OK, "%s", err.message);
    cpu_mc += c1 - c0;
    cpu_lin += cpu_now() - c1;
    if (rm && rl) {
      unc_coverage(in, n, rl, a, t->torque, AD_UNC_SERIES_TORQUE);
      unc_coverage(inm, nm, rm, a, t->torque, AD_UNC_SERIES_TORQUE);
      for (size_t f = 0; f < a->n_frames; f++)
        for (int j = 0; a->valid[f] && j < 7; j++) {
          size_t i = f * AD_UNC_N_SERIES + (size_t)j;
          if (rm->sd[i] > 0.0 && isfinite(rl->sd[i]) && nr[j] < cap)
            ratio[(size_t)j * cap + nr[j]++] = rl->sd[i] / rm->sd[i];
        }
    }
    ad_unc_free(rm);
    ad_unc_free(rl);
    ad_analysis_free(a);
    ad_trc_free(st);
    ad_trc_free(dy);
  }
  printf("%-10s %.0f mm: linear coverage %%", label, sigma_m * 1e3);
  for (int j = 0; j < 7; j++) {
    double cov = n[j] > 0 ? 100.0 * in[j] / n[j] : 0.0;
    printf(" %s %.1f (MC %.1f)", unc_tnames[j], cov, nm[j] > 0 ? 100.0 * inm[j] / nm[j] : 0.0);
    all_cov[n_cov++] = cov;
    all_cov_mc[n_cov_mc++] = nm[j] > 0 ? 100.0 * inm[j] / nm[j] : 0.0;
  }
  printf("\n%-10s %.0f mm: SD linear/MC median [5 %%, 95 %%]", label, sigma_m * 1e3);
  for (int j = 0; ratio && j < 7; j++) {
    double *r = ratio + (size_t)j * cap;
    qsort(r, nr[j], sizeof *r, unc_cmp_double);
    if (nr[j] == 0)
      continue;
    double med = r[nr[j] / 2];
    printf(" %s %.2f [%.2f, %.2f]", unc_tnames[j], med, r[nr[j] / 20], r[nr[j] * 19 / 20]);
    all_ratio[n_ratio++] = med;
  }
  printf("\n");
  free(ratio);
  ad_vlab_trial_free(t);
}

static void test_linear_vs_mc(void)
{
  const char *e = getenv("ARMDYN_UNC_LINEAR_REPS");
  if (e && atoi(e) > 0)
    n_rep_env = atoi(e);
  static const double sig[2] = {1e-3, 3e-3};
  static const char *const names[4] = {"lift", "reach", "random 7", "random 11"};
  static const int motions[4] = {0, 1, 7, 11};
  /* ARMDYN_UNC_LINEAR_ONLY=m: only motion m (0 lift, 1 reach, 7, 11). */
  const char *only = getenv("ARMDYN_UNC_LINEAR_ONLY");
  for (int m = 0; m < 4; m++)
    for (int k = 0; k < 2; k++)
      if (!only || atoi(only) == motions[m])
        run_case(names[m], motions[m], sig[k], n_rep_env);
  qsort(all_cov, (size_t)n_cov, sizeof all_cov[0], unc_cmp_double);
  qsort(all_ratio, (size_t)n_ratio, sizeof all_ratio[0], unc_cmp_double);
  qsort(all_cov_mc, (size_t)n_cov_mc, sizeof all_cov_mc[0], unc_cmp_double);
  int within = 0, within_mc = 0;
  for (int i = 0; i < n_cov; i++) {
    within += all_cov[i] >= 90.0 && all_cov[i] <= 98.0;
    within_mc += all_cov_mc[i] >= 90.0 && all_cov_mc[i] <= 98.0;
  }
  printf("MC: %d of %d condition-components within 90-98 %% (worst low %.1f, median %.1f, "
         "worst high %.1f)\n",
         within_mc, n_cov_mc, all_cov_mc[0], all_cov_mc[n_cov_mc / 2], all_cov_mc[n_cov_mc - 1]);
  printf("linear: %d of %d condition-components within 90-98 %% (worst low %.1f, median %.1f, "
         "worst high %.1f); per-component median SD ratio linear/MC: lowest %.2f, median %.2f, "
         "highest %.2f; CPU %.1f s (MC, 60 samples) vs %.1f s (linear)\n",
         within, n_cov, all_cov[0], all_cov[n_cov / 2], all_cov[n_cov - 1], all_ratio[0],
         all_ratio[n_ratio / 2], all_ratio[n_ratio - 1], cpu_mc, cpu_lin);
}

/* ARMDYN_UNC_LINEAR_FRAMES=motion[,sigma_mm[,component]]: one realisation
 * (the first of the coverage test's), every 12th frame: the linear and the
 * Monte Carlo band's SD (1000 samples) and the true error of one torque
 * component (default T21x2) — where and by how much the two differ. */
static void per_frame(const char *spec)
{
  int motion = 11, comp = 4;
  double mm = 1.0;
  sscanf(spec, "%d,%lf,%d", &motion, &mm, &comp);
  double sigma_m = mm * 1e-3;
  AdVlabSubject s;
  AdError err;
  AdVlabTrial *t = unc_trial_new(&s, motion);
  if (!t)
    return;
  AdRng rng;
  ad_rng_seed(&rng, 1000u + (unsigned)motion * 97u + (unsigned)(sigma_m * 1e4) * 13u);
  AdTrc *st = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, sigma_m, &rng, 60.0);
  AdTrc *dy = ml_trc_3d(t->markers, 360, 9, AD_MK_DYNAMIC, sigma_m, &rng, 60.0);
  AdAnalysisOptions o = unc_analysis_options();
  AdAnalysis *a = NULL;
  AdPronationProbe probe = {NULL, NULL, NULL, NAN, NULL};
  o.smooth.pronation_probe = &probe;
  AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
  o.smooth.pronation_probe = NULL;
  if (a)
    printf("cut-offs: all signals %.2f-%.2f Hz, the pronation's %.2f Hz\n", a->kin->cutoff_min_hz,
           a->kin->cutoff_max_hz, probe.cutoff_hz);
  AdUncOptions u = ad_unc_default_options();
  u.n_samples = 1000;
  u.seed = 7;
  u.sources = AD_UNC_MARKERS;
  AdUncResult *rm = NULL, *rl = NULL;
  if (a)
    AD_CHECK_MSG(ad_unc_run(&rm, a, st, dy, &o, &u, &err) == AD_OK, "%s", err.message);
  u.method = AD_UNC_METHOD_LINEAR;
  if (a)
    AD_CHECK_MSG(ad_unc_run(&rl, a, st, dy, &o, &u, &err) == AD_OK, "%s", err.message);
  printf("random %d, %.1f mm, %s, markers source: frame, time s, SD linear, SD MC (1000), "
         "ratio, |true error| (N.m)\n",
         motion, mm, unc_tnames[comp]);
  for (size_t f = 0; rm && rl && f < a->n_frames; f += 12) {
    if (!a->valid[f])
      continue;
    size_t i = f * AD_UNC_N_SERIES + (size_t)(AD_UNC_SERIES_TORQUE + comp);
    size_t j = f * 7 + (size_t)comp;
    printf("%4zu %5.2f %.5f %.5f %5.2f %.5f\n", f, a->time_s[f], rl->sd[i], rm->sd[i],
           rl->sd[i] / rm->sd[i], fabs(a->torque[j] - t->torque[j]));
  }
  ad_unc_free(rm);
  ad_unc_free(rl);
  ad_analysis_free(a);
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_vlab_trial_free(t);
}

int main(void)
{
  const char *pf = getenv("ARMDYN_UNC_LINEAR_FRAMES");
  if (pf) {
    per_frame(pf);
    return ad_test_finish();
  }
  AD_TEST_RUN(test_linear_vs_mc);
  return ad_test_finish();
}
