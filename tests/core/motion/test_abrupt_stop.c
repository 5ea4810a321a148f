/* The default kinematics (rts since issue 9) on a reach that stops dead
 * and holds: the matrix's motions are smooth to every order, and a
 * high-order smoothing prior (rts: white noise on the 5th derivative) may
 * ring or smear at a stop. Shoulder flexion (+45°), elbow flexion (+60°)
 * and pronation (+30°) move together: at rest until 0.8 s, speed rising as
 * a half cosine over 0.35 s, constant for 0.35 s, then falling to zero in
 * T_stop (60 or 100 ms: the elbow decelerates at up to 49 rad/s², a
 * torque spike), held to the end of the 3 s trial. The truth's angles,
 * rates and accelerations are analytic (no differences). Reviewer's
 * layout: clusters of 5, 4, 2 cm at 25/55/80 % of each segment; 1 and 3 mm
 * of 3D noise and 0.5 px through the cameras; mean over 8 noise draws.
 * Checked per torque component, error in % of its true range over the
 * trial: (a) around the stop (frames within 0.25 s of its middle) the
 * default within stop_pct of the truth (exact markers 2 %, measured
 * ≤ 1.53; with noise 20 %, measured ≤ 15.5) and within near × raw's mean
 * error there; (b) over the trial (0.5 s from either end) within whole ×
 * the better of raw and consistent. Both at the bar, 1.1 ×.
 * Measured 2026-12-17 with rts's process noise varying over the trial
 * (rts_local_noise.c): around the stop 0.52–1.02 × raw with noise, over
 * the trial 0.65–0.98 × the better path; exact markers 0.78–0.84 ×
 * (trial 0.80–0.86 ×). With one level per coordinate for the whole trial
 * (before) rts was 0.83–1.46 × raw around the stop and 1.08–1.39 × the
 * better path over the trial: its bandwidth fitted the smooth parts.
 * A smoother that rings, or one made worse, fails (rts with its cut-offs
 * fixed at 3 Hz: 1.67 × raw around the stop). About 0.5 s. */
#include "ad_test.h"
#include "motion_lab.h"

enum { DRAWS = 8, NF = 180 };

static const char *const tnames[7] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                      "T21x2", "T32y2", "T32z2"};

#define T0 0.8  /* s, start */
#define TR 0.35 /* s, speed rising */
#define TC 0.35 /* s, constant speed */

/* Normalised profile at t: position p (s·V), speed v (V), acceleration
 * a (V/s) for a stop lasting td. */
static void profile(double t, double td, double *p, double *v, double *a)
{
  double u = t - T0;
  if (u <= 0.0) {
    *p = *v = *a = 0.0;
  } else if (u < TR) {
    *p = u / 2.0 - TR / (2.0 * AD_PI) * sin(AD_PI * u / TR);
    *v = (1.0 - cos(AD_PI * u / TR)) / 2.0;
    *a = AD_PI / (2.0 * TR) * sin(AD_PI * u / TR);
  } else if (u < TR + TC) {
    *p = TR / 2.0 + (u - TR);
    *v = 1.0;
    *a = 0.0;
  } else if (u < TR + TC + td) {
    double w = u - TR - TC;
    *p = TR / 2.0 + TC + w / 2.0 + td / (2.0 * AD_PI) * sin(AD_PI * w / td);
    *v = (1.0 + cos(AD_PI * w / td)) / 2.0;
    *a = -AD_PI / (2.0 * td) * sin(AD_PI * w / td);
  } else {
    *p = TR / 2.0 + TC + td / 2.0;
    *v = *a = 0.0;
  }
}

static AdVlabTrial *stop_trial(const AdVlabSubject *s, double td)
{
  static const double rest_deg[7] = {20.0, 15.0, 10.0, 30.0, 20.0, 0.0, 5.0};
  static const double move_deg[7] = {45.0, 0.0, 0.0, 60.0, 30.0, 0.0, 0.0};
  AdVlabTrial *t = ml_trial_alloc(s, 60.0, NF);
  if (!t)
    return NULL;
  double dist = TR / 2.0 + TC + td / 2.0;
  AdInvdynWork work;
  for (size_t f = 0; f < NF; f++) {
    double p, v, a;
    profile((double)f / 60.0, td, &p, &v, &a);
    AdJointState js;
    for (int j = 0; j < 7; j++) {
      double speed = move_deg[j] * AD_PI / 180.0 / dist; /* V, rad/s */
      js.angle[j] = rest_deg[j] * AD_PI / 180.0 + speed * p;
      js.rate[j] = speed * v;
      js.accel[j] = speed * a;
    }
    ml_trial_set_frame(t, f, &js, &work);
  }
  return t;
}

/* Errors of one analysis: around the stop (window) and over the trial
 * (ml_torque_error), % of each component's true range. 0 when it failed. */
static int errors(double near[7], double whole[7], const AdVlabTrial *t, const AdTrc *st,
                  const AdTrc *dy, AdKinPath path, double t_mid)
{
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  o.path = path;
  AdAnalysis *a = NULL;
  if (ad_analysis_run(&a, st, dy, &o, NULL) != AD_OK)
    return 0;
  ml_torque_error(whole, a, t);
  double range[7];
  ml_torque_range(range, t);
  for (int j = 0; j < 7; j++) {
    double ss = 0.0;
    int k = 0;
    for (size_t f = 0; f < t->n_frames; f++) {
      if (fabs((double)f / t->rate_hz - t_mid) > 0.25)
        continue;
      double e = a->valid[f] ? a->torque[f * 7 + (size_t)j] - t->torque[f * 7 + (size_t)j]
                             : HUGE_VAL;
      ss += e * e;
      k++;
    }
    near[j] = 100.0 * sqrt(ss / k) / range[j];
  }
  ad_analysis_free(a);
  return 1;
}

static void condition(const AdVlabTrial *t, double td, double px, double sigma_m, uint64_t seed0,
                      double stop_pct, double near_ratio, double whole_ratio)
{
  /* paths: the default, raw, consistent */
  AdKinPath path[3] = {ad_analysis_default_options().path, AD_KIN_RAW, AD_KIN_CONSISTENT};
  double near[3][7] = {{0}}, whole[3][7] = {{0}};
  for (int d = 0; d < DRAWS; d++) {
    AdRng rng;
    ad_rng_seed(&rng, seed0 + (uint64_t)d);
    AdTrc *st, *dy;
    ml_measure(&st, &dy, t, px, sigma_m, &rng);
    AD_CHECK(st && dy);
    for (int p = 0; p < 3 && st && dy; p++) {
      double n[7], w[7];
      AD_CHECK(errors(n, w, t, st, dy, path[p], T0 + TR + TC + td / 2.0));
      for (int j = 0; j < 7; j++) {
        near[p][j] += n[j] / DRAWS;
        whole[p][j] += w[j] / DRAWS;
      }
    }
    ad_trc_free(st);
    ad_trc_free(dy);
  }
  char noise[32];
  if (px > 0.0)
    snprintf(noise, sizeof noise, "%.1f px", px);
  else if (sigma_m > 0.0)
    snprintf(noise, sizeof noise, "%.0f mm", sigma_m * 1e3);
  else
    snprintf(noise, sizeof noise, "exact");
  printf("stop in %3.0f ms, %s, mean of %d: around the stop default/raw/consistent:", td * 1e3,
         noise, DRAWS);
  for (int j = 0; j < 7; j++)
    printf(" %s %.2f/%.2f/%.2f", tnames[j], near[0][j], near[1][j], near[2][j]);
  printf("\n%34s whole trial:", "");
  for (int j = 0; j < 7; j++)
    printf(" %s %.2f/%.2f/%.2f", tnames[j], whole[0][j], whole[1][j], whole[2][j]);
  printf("\n");
  for (int j = 0; j < 7; j++) {
    AD_CHECK_MSG(near[0][j] <= stop_pct, "stop %.0f ms, %s: %s %.2f %% of range near the stop",
                 td * 1e3, noise, tnames[j], near[0][j]);
    AD_CHECK_MSG(near[0][j] <= near_ratio * near[1][j],
                 "stop %.0f ms, %s: %s near the stop default %.2f %% > %.1f x raw %.2f %%",
                 td * 1e3, noise, tnames[j], near[0][j], near_ratio, near[1][j]);
    double better = fmin(whole[1][j], whole[2][j]);
    AD_CHECK_MSG(whole[0][j] <= whole_ratio * better,
                 "stop %.0f ms, %s: %s default %.2f %% > %.1f x better of raw, consistent %.2f %%",
                 td * 1e3, noise, tnames[j], whole[0][j], whole_ratio, better);
  }
}

int main(void)
{
  AdVlabSubject s;
  static const double radius[3] = {0.05, 0.04, 0.02};
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  ml_cluster_layout(&s, radius);
  static const double td[2] = {0.06, 0.10};
  for (int k = 0; k < 2; k++) {
    AdVlabTrial *t = stop_trial(&s, td[k]);
    AD_CHECK(t != NULL);
    if (!t)
      continue;
    condition(t, td[k], 0.0, 0.0, 480u, 2.0, 1.1, 1.1);
    condition(t, td[k], 0.0, 0.001, 500u + 100u * (uint64_t)k, 20.0, 1.1, 1.1);
    condition(t, td[k], 0.0, 0.003, 520u + 100u * (uint64_t)k, 20.0, 1.1, 1.1);
    condition(t, td[k], 0.5, 0.0, 540u + 100u * (uint64_t)k, 20.0, 1.1, 1.1);
    ad_vlab_trial_free(t);
  }
  return ad_test_finish();
}
