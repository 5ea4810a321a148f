/* test_analysis_load.c — AdAnalysisOptions.hand_load through a whole
 * analysis (markers → eq. 30): a virtual subject holds a posture with a
 * 1 kg object in the hand; the shoulder's net moment grows by exactly the
 * moment of the object's weight about the shoulder, −(p − s) × m g (hand
 * calculation from the analysed hand position); a pure moment n of the
 * object changes it by −n; a left arm (the trial
 * mirrored in the lab, the load's force and moment mirrored too) gives
 * the right arm's clinical moments.
 */
#include "ad_test.h"

#include "armdyn/analysis.h"
#include "armdyn/vlab_trial.h"

enum { N = 60 };

static AdTrc *trc_of(const AdVlabSubject *s, size_t n, size_t first, size_t count,
                     const double *angle, int mirror)
{
  AdTrc *t = ad_trc_new(n, count, 60.0);
  AdProtocol p = ad_protocol_default();
  for (size_t k = 0; k < count; k++)
    ad_trc_set_name(t, k, p.name[first + k]);
  for (size_t f = 0; f < n; f++) {
    AdVec3 mk[AD_MK_N_ROLES];
    AD_CHECK(ad_vlab_markers(mk, s, angle + 7 * f, NULL) == AD_OK);
    for (size_t k = 0; k < count; k++) {
      AdVec3 q = mk[first + k];
      if (mirror)
        q.y = -q.y;
      ad_trc_set_point(t, f, k, q);
    }
  }
  return t;
}

static AdAnalysis *analyse(const AdVlabSubject *s, const double *dyn, int left,
                           const AdExtLoad *load)
{
  double st_ang[7];
  for (int j = 0; j < 7; j++)
    st_ang[j] = s->static_angle[j];
  AdTrc *st = trc_of(s, 1, 0, AD_MK_N_ROLES, st_ang, left);
  AdTrc *dy = trc_of(s, N, AD_MK_DYNAMIC, 9, dyn, left);
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  o.anthropometry = AD_ANTHRO_PAPER;
  o.side = left ? AD_SIDE_LEFT : AD_SIDE_RIGHT;
  if (load)
    o.hand_load = *load;
  AdAnalysis *a = NULL;
  AdError err;
  ad_error_clear(&err);
  AD_CHECK_MSG(ad_analysis_run(&a, st, dy, &o, &err) == AD_OK, "%s", err.message);
  ad_trc_free(st);
  ad_trc_free(dy);
  return a;
}

static void test_held_object(void)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  static const double postures[][7] = {{0.9, 0.2, 0.1, 1.0, 0.4, 0.2, 0.05},
                                       {1.4, 0.4, -0.3, 0.5, 1.0, -0.3, -0.1}};
  for (int k = 0; k < 2; k++) {
    double dyn[N * 7];
    for (size_t f = 0; f < N; f++)
      memcpy(dyn + 7 * f, postures[k], sizeof postures[k]);
    AdExtLoad load = ad_ext_load_none();
    load.mass_kg = 1.0;
    AdAnalysis *a0 = analyse(&s, dyn, 0, NULL), *a1 = analyse(&s, dyn, 0, &load);
    if (!a0 || !a1) {
      ad_analysis_free(a0);
      ad_analysis_free(a1);
      continue;
    }
    size_t f = N / 2;
    AD_CHECK(a0->valid[f] && a1->valid[f]);
    AdVec3 sh = ad_static_to_lab(&a1->static_trial, ad_v3(0, 0, 0));
    AdVec3 w = ad_v3(0, 0, -9.81 * 1.0);
    AdVec3 want = ad_v3_scale(ad_v3_cross(ad_v3_sub(a1->hand_lab[f], sh), w), -1.0);
    AdVec3 got = ad_v3_sub(a1->moments[f].net[0], a0->moments[f].net[0]);
    AD_CHECK_ABS(got.x, want.x, 1e-6);
    AD_CHECK_ABS(got.y, want.y, 1e-6);
    AD_CHECK_ABS(got.z, want.z, 1e-6);
    AD_CHECK(ad_v3_norm(want) > 2.0); /* the object matters */
    /* A pure moment n on the hand (e.g. a lever held): the shoulder's net
     * moment balances it, changing by −n. */
    AdExtLoad mo = ad_ext_load_none();
    mo.moment_Nm = ad_v3(0.4, -0.3, 0.2);
    AdAnalysis *a2 = analyse(&s, dyn, 0, &mo);
    if (a2) {
      AdVec3 ds = ad_v3_sub(a2->moments[f].net[0], a0->moments[f].net[0]);
      AD_CHECK_ABS(ds.x, -0.4, 1e-6);
      AD_CHECK_ABS(ds.y, 0.3, 1e-6);
      AD_CHECK_ABS(ds.z, -0.2, 1e-6);
    }
    ad_analysis_free(a2);
    /* Left arm: the mirrored trial with the mirrored load (a weight is
     * its own mirror; a force along Y and a moment change as vectors). */
    AdExtLoad rl = load, ll;
    rl.force_N = ad_v3(3, 4, -5);
    rl.moment_Nm = ad_v3(0.2, 0.1, -0.3);
    ll = rl;
    ll.force_N.y = -ll.force_N.y;
    ll.moment_Nm = ad_v3(-rl.moment_Nm.x, rl.moment_Nm.y, -rl.moment_Nm.z);
    AdAnalysis *ar = analyse(&s, dyn, 0, &rl), *al = analyse(&s, dyn, 1, &ll);
    if (ar && al) {
      const AdJointMoments *r = &ar->moments[f], *l = &al->moments[f];
      double vr[7] = {r->shoulder_flexion, r->shoulder_abduction, r->shoulder_int_rotation,
                      r->elbow_flexion,    r->elbow_pronation,    r->wrist_flexion,
                      r->wrist_radial_dev};
      double vl[7] = {l->shoulder_flexion, l->shoulder_abduction, l->shoulder_int_rotation,
                      l->elbow_flexion,    l->elbow_pronation,    l->wrist_flexion,
                      l->wrist_radial_dev};
      for (int j = 0; j < 7; j++)
        AD_CHECK_ABS(vl[j], vr[j], 1e-6);
      AD_CHECK_ABS(al->hand_lab[f].y, -ar->hand_lab[f].y, 1e-9);
    }
    ad_analysis_free(ar);
    ad_analysis_free(al);
    ad_analysis_free(a0);
    ad_analysis_free(a1);
  }
}

int main(void)
{
  AD_TEST_RUN(test_held_object);
  return ad_test_finish();
}
