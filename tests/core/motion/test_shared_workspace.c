/* AdSmoothOptions.workspace (smooth.h; issues 9 and 16): analyses that
 * smooth in a workspace kept by the caller — the Monte Carlo's samples —
 * must give the same numbers, to the bit, as analyses that make their own,
 * whatever the workspace smoothed before: trials of other lengths, with
 * gaps (markers smoothed in groups), both kinematics paths, GCV, a fixed
 * cut-off and the cubic spline, and a workspace too small for the trial
 * (then not used). The truth is the analysis with a fresh workspace, which
 * shares nothing with the runs before it. */
#include "ad_test.h"
#include "armdyn/analysis.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"

#include <string.h>

enum { N_TRIALS = 3 };

typedef struct {
  AdTrc *st, *dy;
} Trial;

static Trial make_trial(uint64_t motion_seed, double seconds, int gap)
{
  AdVlabSubject s;
  ad_vlab_subject_default(&s, ad_v3(0.3, 0.5, 0.9));
  AdMotion mo;
  AdError err;
  AdVlabTrial *t = NULL;
  size_t n = (size_t)(seconds * 60.0 + 0.5);
  AD_CHECK(ad_motion_random(&mo, motion_seed, seconds, &err) == AD_OK);
  AD_CHECK(ad_vlab_trial_new(&t, &s, &mo, 60.0, n, 30, &err) == AD_OK);
  AdRng rng;
  ad_rng_seed(&rng, motion_seed + 100);
  Trial tr = {ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, 1e-3, &rng, 60.0),
              ml_trc_3d(t->markers, n, 9, AD_MK_DYNAMIC, 1e-3, &rng, 60.0)};
  AD_CHECK(tr.st && tr.dy);
  /* A 5-frame gap in one forearm marker: its coordinates are smoothed in
   * a group of their own (marker_smoothing.c) and the gap is filled. */
  for (size_t f = 100; gap && f < 105; f++)
    tr.dy->valid[f * tr.dy->n_markers + 4] = 0;
  ad_vlab_trial_free(t);
  return tr;
}

/* Every per-frame number of a and b the same bits (NaN included). */
static int same_analysis(const AdAnalysis *a, const AdAnalysis *b)
{
  size_t n = a->n_frames;
  if (b->n_frames != n)
    return 0;
  return memcmp(a->torque, b->torque, sizeof(double) * n * AD_NTORQUE) == 0 &&
         memcmp(a->angle, b->angle, sizeof(double) * n * AD_N_JOINT_ANGLES) == 0 &&
         memcmp(a->hand_speed, b->hand_speed, sizeof(double) * n) == 0 &&
         memcmp(a->hand_lab, b->hand_lab, sizeof(AdVec3) * n) == 0 &&
         memcmp(a->kin->q, b->kin->q, sizeof(double) * n * AD_NQ) == 0 &&
         memcmp(a->kin->qd, b->kin->qd, sizeof(double) * n * AD_NQ) == 0 &&
         memcmp(a->kin->qdd, b->kin->qdd, sizeof(double) * n * AD_NQ) == 0 &&
         memcmp(a->kin->residual_m, b->kin->residual_m, sizeof(double) * 3 * n) == 0 &&
         memcmp(a->valid, b->valid, n) == 0 && a->kin->cutoff_min_hz == b->kin->cutoff_min_hz &&
         a->kin->cutoff_max_hz == b->kin->cutoff_max_hz && a->kin->n_filled == b->kin->n_filled;
}

static AdAnalysis *analyse(const Trial *t, AdAnalysisOptions o, AdSmoother *w)
{
  o.smooth.workspace = w;
  AdAnalysis *a = NULL;
  AdError err;
  AdStatus s = ad_analysis_run(&a, t->st, t->dy, &o, &err);
  AD_CHECK_MSG(s == AD_OK, "analysis: %s", err.message);
  return a;
}

static void check_config(const Trial tr[N_TRIALS], AdAnalysisOptions o, const char *what)
{
  AdAnalysis *ref[N_TRIALS];
  for (int i = 0; i < N_TRIALS; i++)
    ref[i] = analyse(&tr[i], o, NULL);
  AdSmoother *w = ad_smoother_new(400), *tiny = ad_smoother_new(50);
  AD_CHECK(w && tiny);
  AD_CHECK(ad_smoother_capacity(w) == 400 && ad_smoother_capacity(NULL) == 0);
  /* Each trial twice, in an order that changes the knots between runs. */
  static const int order[] = {0, 1, 2, 0, 1};
  for (size_t k = 0; k < sizeof order / sizeof order[0]; k++) {
    int i = order[k];
    AdAnalysis *a = analyse(&tr[i], o, w);
    AD_CHECK_MSG(same_analysis(a, ref[i]), "%s: trial %d (run %zu) differs with a shared workspace",
                 what, i, k);
    ad_analysis_free(a);
    if (k >= N_TRIALS)
      continue;
    a = analyse(&tr[i], o, tiny);
    AD_CHECK_MSG(same_analysis(a, ref[i]), "%s: trial %d differs with a too small workspace", what,
                 i);
    ad_analysis_free(a);
  }
  ad_smoother_free(w);
  ad_smoother_free(tiny);
  for (int i = 0; i < N_TRIALS; i++)
    ad_analysis_free(ref[i]);
}

static void test_shared_workspace(void)
{
  /* 6 s, 4 s, and 6 s with a gap (other knots in the gap's group). */
  Trial tr[N_TRIALS] = {make_trial(3, 6.0, 0), make_trial(5, 4.0, 0), make_trial(3, 6.0, 1)};
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  check_config(tr, o, "default (consistent, GCV quintic)");
  AdAnalysisOptions raw = o;
  raw.path = AD_KIN_RAW;
  check_config(tr, raw, "raw");
  AdAnalysisOptions fixed = o;
  fixed.smooth.method = AD_SMOOTH_SPLINE_CUTOFF;
  fixed.smooth.cutoff_hz = 6.0;
  check_config(tr, fixed, "fixed 6 Hz");
  AdAnalysisOptions cubic = o;
  cubic.smooth.spline_m = 2;
  check_config(tr, cubic, "cubic GCV");
  for (int i = 0; i < N_TRIALS; i++) {
    ad_trc_free(tr[i].st);
    ad_trc_free(tr[i].dy);
  }
}

int main(void)
{
  AD_TEST_RUN(test_shared_workspace);
  return ad_test_finish();
}
