/* test_rts_unwrap.c — the rts kinematics' per-frame angles unwrapped
 * (rts_measure.c, issue 9). With 2 px of pixel noise through the two
 * cameras and clusters of only 2 cm radius the forearm's fit is poorly
 * held, and a fit now and then lands a whole turn (2π) away on an angle:
 * the same pose, but a 2π step to the filter. Found by
 * bench-kinematics-matrix-cells --rts-spread in its first version (0.5 and
 * 2 px only; 3 of 288 trials at 2 px: the lift's draw 14 and the forward
 * reach's draw 1 are the two used here, 10 s at 60 Hz, seeds 9390 and
 * 8140 with ml_measure at 2 px); before the unwrapping the
 * torque errors were 346 % and 340 % of the joint's net-moment range
 * (joint_metric.h), the default's worst over those trials' 288 draws 12 %.
 * Checked against the virtual lab's truth: every torque within 15 % of its
 * joint's range (measured after: ≤ 8 %), and the output's pronation angle
 * without a step over 1 rad between valid frames. About 0.2 s. */
#include "ad_test.h"
#include "joint_metric.h"
#include "motion_lab.h"

#include "armdyn/motions.h"

static void one(const char *what, int reach, uint64_t seed)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  static const double r2[3] = {0.02, 0.02, 0.02};
  ml_cluster_layout(&s, r2);
  AdMotion mo;
  AdStatus ok = reach ? ad_motion_reach(&mo, &s.model,
                                        ad_v3_add(s.model.shoulder_centre, ad_v3(0.40, 0.05, -0.12)),
                                        10.0, NULL)
                      : ad_motion_lift(&mo, s.model.alpha, 10.0, NULL);
  AdVlabTrial *t = NULL;
  AD_CHECK(ok == AD_OK && ad_vlab_trial_new(&t, &s, &mo, 60.0, 600, 30, NULL) == AD_OK);
  if (!t)
    return;
  AdRng rng;
  ad_rng_seed(&rng, seed);
  AdTrc *st, *dy;
  ml_measure(&st, &dy, t, 2.0, 0.0, &rng);
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  o.path = AD_KIN_RTS;
  AdAnalysis *a = NULL;
  AD_CHECK(st && dy && ad_analysis_run(&a, st, dy, &o, NULL) == AD_OK);
  if (a) {
    double jp[7];
    jm_torque_error(jp, a, t);
    double worst = 0.0, step = 0.0;
    for (int j = 0; j < 7; j++)
      worst = fmax(worst, jp[j]);
    size_t prev = a->n_frames;
    for (size_t f = 0; f < a->n_frames; f++) {
      if (!a->valid[f])
        continue;
      if (prev < a->n_frames)
        step = fmax(step, fabs(a->angle[f * 7 + AD_JA_PRONATION] -
                               a->angle[prev * 7 + AD_JA_PRONATION]));
      prev = f;
    }
    printf("%s: worst torque error %.2f %% of the joint's range, largest pronation step %.3f "
           "rad, %d valid frames\n",
           what, worst, step, a->n_valid);
    AD_CHECK_MSG(worst < 15.0, "%s: worst %.2f %%", what, worst);
    AD_CHECK_MSG(step < 1.0, "%s: pronation step %.3f rad", what, step);
    AD_CHECK_MSG(a->n_valid > 500, "%s: %d valid frames", what, a->n_valid);
    ad_analysis_free(a);
  }
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_vlab_trial_free(t);
}

int main(void)
{
  /* the seeds of --rts-spread's first version: 8000 + 97 d + 31 (2 px) + 11 m + 5 r (2 cm:
   * 0) + 1 (10 s) */
  one("lift, 2 px, 2 cm, 10 s, draw 14", 0, 8000u + 97u * 14u + 31u + 0u + 1u);
  one("forward reach, 2 px, 2 cm, 10 s, draw 1", 1, 8000u + 97u * 1u + 31u + 11u + 1u);
  return ad_test_finish();
}
