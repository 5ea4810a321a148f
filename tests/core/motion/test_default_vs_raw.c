/* The default (consistent) kinematics against the paper's raw path on
 * trials made as an outside reviewer makes them (issue 9): marker clusters
 * at 25/55/80 % of each segment (radius 5, 4, 2 cm), isotropic Gaussian 3D
 * noise on the dynamic markers, noise-free static trial, a 6 s motion at
 * 60 Hz; torque RMS error in % of each component's true range, first and
 * last 0.5 s left out, against the truth of eq. 30 on the exact motion.
 * The default must not lose to raw by more than 10 % on any component.
 * Conditions: a sum-of-sines motion whose shoulder is not parametrised by
 * ArmDyn's Cardan angles (like the reviewer's motion A, at 1 and 3 mm),
 * one of ArmDyn's own random motions and the paper's lift (1 mm).
 * Suite `slow` too (about a second; the valgrind run may skip it). */
#include "ad_test.h"
#include "motion_lab.h"

static const char *const tnames[7] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                      "T21x2", "T32y2", "T32z2"};

static void check(const char *label, const AdVlabTrial *t, double sigma_m, uint64_t noise_seed)
{
  AdRng rng;
  ad_rng_seed(&rng, noise_seed);
  AdTrc *st = ml_trc_3d(t->static_markers, t->n_static, AD_MK_N_ROLES, 0, 0.0, &rng, 60.0);
  AdTrc *dy = ml_trc_3d(t->markers, t->n_frames, 9, AD_MK_DYNAMIC, sigma_m, &rng, 60.0);
  double def[7], raw[7];
  AD_CHECK(st && dy);
  AD_CHECK(ml_analyse(def, t, st, dy, AD_KIN_CONSISTENT));
  AD_CHECK(ml_analyse(raw, t, st, dy, AD_KIN_RAW));
  printf("%-28s %.0f mm  default/raw:", label, sigma_m * 1e3);
  for (int j = 0; j < 7; j++)
    printf(" %s %.2f/%.2f", tnames[j], def[j], raw[j]);
  printf("\n");
  for (int j = 0; j < 7; j++)
    AD_CHECK_MSG(def[j] <= 1.1 * raw[j], "%s, %.0f mm: %s default %.3f %% > 1.1 x raw %.3f %%",
                 label, sigma_m * 1e3, tnames[j], def[j], raw[j]);
  ad_trc_free(st);
  ad_trc_free(dy);
}

static void subject(AdVlabSubject *s)
{
  static const double radius[3] = {0.05, 0.04, 0.02};
  ad_vlab_subject_default(s, ad_v3(0.3, 0.5, 0.9));
  ml_cluster_layout(s, radius);
}

static void test_reviewer_motion(void)
{
  AdVlabSubject s;
  subject(&s);
  MlForeign g;
  ml_foreign_make(&g, &s, 3, 6.0);
  AdVlabTrial *t = ml_foreign_trial(&s, &g, 60.0, 360);
  AD_CHECK(t != NULL);
  if (!t)
    return;
  check("rotation-vector shoulder", t, 0.001, 103);
  check("rotation-vector shoulder", t, 0.003, 103);
  ad_vlab_trial_free(t);
}

static void test_own_motions(void)
{
  AdVlabSubject s;
  subject(&s);
  AdMotion mo;
  AdError err;
  AdVlabTrial *t = NULL;
  AD_CHECK(ad_motion_random(&mo, 1, 6.0, &err) == AD_OK);
  AD_CHECK(ad_vlab_trial_new(&t, &s, &mo, 60.0, 360, 30, &err) == AD_OK);
  if (t)
    check("Cardan random motion", t, 0.001, 101);
  ad_vlab_trial_free(t);
  t = NULL;
  AD_CHECK(ad_motion_lift(&mo, s.model.alpha, 6.0, &err) == AD_OK);
  AD_CHECK(ad_vlab_trial_new(&t, &s, &mo, 60.0, 360, 30, &err) == AD_OK);
  if (t)
    check("lift-and-lower", t, 0.001, 102);
  ad_vlab_trial_free(t);
}

int main(void)
{
  AD_TEST_RUN(test_reviewer_motion);
  AD_TEST_RUN(test_own_motions);
  return ad_test_finish();
}
