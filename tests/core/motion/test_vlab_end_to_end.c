/* End to end in the virtual lab: known motions of the reference arm,
 * markers on its segments, two calibrated cameras, 2D tracks → DLT
 * calibration from the cube views → 3D reconstruction → analysis, against
 * the truth the trial started from: the static trial's α and lengths, the
 * fitted joint angles, the consistent q satisfying Ψ = 0, and the torques
 * (noise-free: within 0.2 % of their range away from the first and last
 * half second, tighter than the 2 %). With 0.5 px noise the figures
 * are printed, the DESIGN §6 goals checked on the lift's in-plane
 * components (the benchmark has the full table). */
#include "ad_test.h"
#include "armdyn/analysis.h"
#include "armdyn/constraints.h"
#include "armdyn/reconstruct.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"

#include <math.h>

static const char *const tnames[7] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                      "T21x2", "T32y2", "T32z2"};

/* bound: % of range for the worst component; comp (7 values, may be
 * NULL): a bound per component as well. */
static void run_case(const char *label, AdMotionKind kind, double noise, AdKinPath path,
                     double bound, const double *comp)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdMotion mo;
  AdError err;
  if (kind == AD_MOTION_LIFT)
    AD_CHECK(ad_motion_lift(&mo, s.model.alpha, 6.0, &err) == AD_OK);
  else if (kind == AD_MOTION_REACH)
    AD_CHECK(ad_motion_reach(&mo, &s.model,
                             ad_v3_add(s.model.shoulder_centre, ad_v3(0.40, 0.05, -0.12)), 6.0,
                             &err) == AD_OK);
  else
    AD_CHECK(ad_motion_random(&mo, 7, 6.0, &err) == AD_OK);
  AdVlabTrial *t = NULL;
  AD_CHECK_MSG(ad_vlab_trial_new(&t, &s, &mo, 60.0, 360, 30, &err) == AD_OK, "%s", err.message);
  if (!t)
    return;
  AdVlabCamera cams[2];
  ml_cameras(cams);
  AdRng rng;
  ad_rng_seed(&rng, 42);
  AdDltCamera dlt[2];
  AD_CHECK(ml_calibrate(dlt, cams, noise, &rng));
  AdTrc *st = ml_reconstruct(t->static_markers, 30, AD_MK_N_ROLES, 0, dlt, cams, noise, &rng,
                             60.0, NULL);
  AdTrc *dy = ml_reconstruct(t->markers, 360, 9, AD_MK_DYNAMIC, dlt, cams, noise, &rng, 60.0,
                             NULL);
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  o.path = path;
  AdAnalysis *a = NULL;
  AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
  if (a) {
    double pct[7], worst = ml_torque_error(pct, a, t);
    printf("%-32s noise %.1f px, cut-offs %4.1f-%4.1f Hz: torque RMS error %% of range", label,
           noise, a->kin->cutoff_min_hz, a->kin->cutoff_max_hz);
    for (int j = 0; j < 7; j++)
      printf(" %s %.2f", tnames[j], pct[j]);
    printf("\n");
    AD_CHECK_MSG(worst < bound, "%s: worst component %.3f %% > %.3f %%", label, worst, bound);
    for (int j = 0; comp && j < 7; j++)
      AD_CHECK_MSG(pct[j] < comp[j], "%s: %s %.3f %% > %.3f %%", label, tnames[j], pct[j],
                   comp[j]);
    if (noise == 0.0) {
      /* The static trial measures the model it came from. */
      AD_CHECK_ABS(a->static_trial.alpha_rad, s.model.alpha, 1e-6);
      for (int g = 0; g < 3; g++)
        AD_CHECK_ABS(a->static_trial.length_m[g], s.model.body[g].a + s.model.body[g].b, 1e-6);
      double ea = 0.0;
      for (size_t f = 0; f < t->n_frames; f++) {
        AD_CHECK(a->valid[f]);
        for (int j = 0; a->valid[f] && j < 7; j++)
          ea = fmax(ea, fabs(a->angle[f * 7 + (size_t)j] - t->angle[f * 7 + (size_t)j]));
      }
      AD_CHECK_MSG(ea < 1e-4, "%s: joint angles off by %g rad", label, ea);
    }
    if (path == AD_KIN_CONSISTENT) {
      /* Whatever the noise: Ψ = 0, Ψq q̇ = 0 and Ψq q̈ = γ hold. */
      double e0 = 0.0, e1 = 0.0, e2 = 0.0;
      for (size_t f = 0; f < t->n_frames; f++) {
        if (!a->valid[f])
          continue;
        const double *q = a->kin->q + f * AD_NQ, *qd = a->kin->qd + f * AD_NQ,
                     *qdd = a->kin->qdd + f * AD_NQ;
        double psi[AD_NCONS], psid[AD_NCONS], gam[AD_NCONS], jac[AD_NCONS * AD_NQ];
        ad_constraints_eval(psi, &a->model, q, AD_ELBOW_DOT);
        ad_constraints_velocity(psid, &a->model, q, qd);
        ad_constraints_gamma(gam, &a->model, q, qd);
        ad_constraints_jacobian(jac, &a->model, q, AD_ELBOW_DOT);
        for (int c = 0; c < AD_NCONS; c++) {
          double acc = -gam[c];
          for (int k = 0; k < AD_NQ; k++)
            acc += jac[c * AD_NQ + k] * qdd[k];
          e0 = fmax(e0, fabs(psi[c]));
          e1 = fmax(e1, fabs(psid[c]));
          e2 = fmax(e2, fabs(acc));
        }
      }
      AD_CHECK_MSG(e0 < 1e-12 && e1 < 1e-11 && e2 < 1e-9,
                   "%s: |Psi| %g, |Psi_q qd| %g, |Psi_q qdd - gamma| %g", label, e0, e1, e2);
    }
    ad_analysis_free(a);
  }
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_vlab_trial_free(t);
}

/* Noise-free the chain is exact up to smoothing and reconstruction
 * rounding: ~0.04 % of range at worst, bounded at 0.2 % (the bar
 * is 2 %). */
static void test_noise_free(void)
{
  run_case("lift, consistent", AD_MOTION_LIFT, 0.0, AD_KIN_CONSISTENT, 0.2, NULL);
  run_case("reach, consistent", AD_MOTION_REACH, 0.0, AD_KIN_CONSISTENT, 0.2, NULL);
  run_case("random, consistent", AD_MOTION_RANDOM, 0.0, AD_KIN_CONSISTENT, 0.2, NULL);
  run_case("lift, raw", AD_MOTION_LIFT, 0.0, AD_KIN_RAW, 0.2, NULL);
}

/* 0.5 px: the default meets DESIGN §6 on the sagittal lift's in-plane
 * components (shoulder and elbow flexion T10y1, T12y1 ≤ 2 %; pronation
 * T21x2 and wrist T32y2 ≤ 5 %); the out-of-plane ones are nearly zero in
 * truth, so only loosely bounded in % of their tiny range. */
static void test_half_pixel(void)
{
  static const double design[7] = {HUGE_VAL, 2.0, HUGE_VAL, 2.0, 5.0, 5.0, HUGE_VAL};
  /* 20 %: the out-of-plane T32z2 of the lift is ~0 in truth; the marker-
   * smoothing default (issue 9) leaves it at ~15 % of its tiny range. */
  run_case("lift, consistent", AD_MOTION_LIFT, 0.5, AD_KIN_CONSISTENT, 20.0, design);
  run_case("lift, raw", AD_MOTION_LIFT, 0.5, AD_KIN_RAW, 60.0, NULL);
}

int main(void)
{
  AD_TEST_RUN(test_noise_free);
  AD_TEST_RUN(test_half_pixel);
  return ad_test_finish();
}
