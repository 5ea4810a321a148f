/* bench-unc-bias — is the RTS bands' missing part at 3 mm the smoothing's
 * bias, and how well does the bias term (core/src/uncertainty/rts_bias.c)
 * read it from the data? (issue 16). On the coverage test's virtual-lab
 * trials (unc_test.h; the same seeds), with the EXACT static trial (the
 * markers' part alone): per realisation the nominal's error, the exact
 * dynamic markers analysed at the nominal's RTS levels (the smoothing's
 * bias with no noise in it) and the bias term; printed per torque
 * component (RMS over frames): the true bias (the nominal's mean error
 * over the realisations, its scatter taken out), the smoothing bias, the
 * RMS of their difference (what the noise adds: the nonlinear part), the
 * true SD, the term (root of its mean square over the realisations) and
 * its scatter over the realisations.
 * A benchmark, not a test: it prints figures (README "Uncertainty").
 * ARMDYN_UNC_BIAS_ONLY=m one motion (0 lift, 1 reach, 2 sideways, 7, 11),
 * ARMDYN_UNC_BIAS_SIGMA=mm one noise level, ARMDYN_UNC_BIAS_REPS=n
 * realisations (16); ARMDYN_UNC_PATH as unc_test.h (the term is RTS's). */
#include "ad_test.h"
#include "armdyn/uncertainty.h"
#include "armdyn/vlab_trial.h"
#include "motion_lab.h"
#include "unc_internal.h"
#include "unc_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void clean_bias(const char *label, int motion, double sigma_m, int n_rep)
{
  AdVlabSubject s;
  AdError err;
  AdVlabTrial *t = unc_trial_new(&s, motion);
  if (!t)
    return;
  size_t nn = t->n_frames * 7;
  double *es = calloc(nn + 1, sizeof(double)), *e2 = calloc(nn + 1, sizeof(double));
  double *cs = calloc(nn + 1, sizeof(double));
  int *cn = calloc(nn + 1, sizeof(int));
  /* the bias term: sums of b2, of its root and of that's square */
  double *rs = calloc(nn + 1, sizeof(double)), *rq = calloc(nn + 1, sizeof(double));
  double *rq2 = calloc(nn + 1, sizeof(double));
  int *rn = calloc(nn + 1, sizeof(int));
  for (int rep = 0; es && e2 && cs && cn && rs && rq && rq2 && rn && rep < n_rep; rep++) {
    AdRng rng0;
    ad_rng_seed(&rng0, 1u);
    AdTrc *st, *dy;
    unc_realisation(&st, &dy, t, motion, sigma_m, rep);
    AdTrc *st0 = ml_trc_3d(t->static_markers, 30, AD_MK_N_ROLES, 0, 0.0, &rng0, 60.0);
    AdTrc *x = ml_trc_3d(t->markers, 360, 9, AD_MK_DYNAMIC, 0.0, &rng0, 60.0);
    AdAnalysisOptions o = unc_analysis_options();
    AdRtsLevels lv = {0, {0}, {0}, {0}, NULL, 0};
    o.smooth.rts_levels = &lv;
    AdAnalysis *a = NULL, *ac = NULL;
    AD_CHECK_MSG(ad_analysis_run(&a, st0, dy, &o, &err) == AD_OK, "%s", err.message);
    if (a && lv.have)
      AD_CHECK_MSG(ad_analysis_run(&ac, st0, x, &o, &err) == AD_OK, "%s", err.message);
    /* the RTS bias term of this realisation (rts_bias.c, about the model's
     * markers at the nominal pose; the true σ) */
    o.smooth.rts_levels = NULL;
    AdUncOptions u = ad_unc_default_options();
    u.seed = 7 + (uint64_t)rep;
    AdUncBlock proto;
    memset(&proto, 0, sizeof proto);
    AdTrc *mb = ad_unc_trc_clone(dy);
    double *rb = malloc(sizeof(double) * (t->n_frames * AD_UNC_N_SERIES + 1));
    int have_rb = 0;
    if (a && mb && rb) {
      memcpy(mb->xyz_m, dy->xyz_m, sizeof(double) * 3 * dy->n_frames * dy->n_markers);
      proto.nominal = a, proto.st = st0, proto.dy = dy, proto.dy_base = mb;
      proto.aopt = &o, proto.uopt = &u, proto.sigma = sigma_m, proto.sigma_s = sigma_m;
      have_rb = ad_unc_model_base(mb, a, NULL, dy, &o, sigma_m) &&
                ad_unc_rts_bias(rb, &proto, mb, t->n_frames) == AD_OK;
    }
    for (size_t f = 0; ac && f < t->n_frames; f++)
      for (int j = 0; a->valid[f] && ac->valid[f] && j < 7; j++) {
        size_t i = f * 7 + (size_t)j;
        double e = a->torque[f * AD_NTORQUE + (size_t)j] - t->torque[i];
        es[i] += e;
        e2[i] += e * e;
        cs[i] += ac->torque[f * AD_NTORQUE + (size_t)j] - t->torque[i];
        cn[i]++;
        double r = have_rb ? rb[f * AD_UNC_N_SERIES + (size_t)(AD_UNC_SERIES_TORQUE + j)] : (double)NAN;
        if (isfinite(r)) {
          rs[i] += r;
          rq[i] += sqrt(r);
          rq2[i] += r;
          rn[i]++;
        }
      }
    ad_trc_free(mb);
    free(rb);
    ad_analysis_free(a);
    ad_analysis_free(ac);
    ad_trc_free(st);
    ad_trc_free(st0);
    ad_trc_free(dy);
    ad_trc_free(x);
  }
  printf("%-9s %.0f mm markers: true bias / smoothing bias / their difference / true SD / "
         "bias term (RMS of its mean square) / its scatter over the realisations (N.m)",
         label, sigma_m * 1e3);
  for (int j = 0; es && e2 && cs && cn && rs && rq && rq2 && rn && j < 7; j++) {
    double b2 = 0.0, c2 = 0.0, d2 = 0.0, v = 0.0, t2 = 0.0, tv = 0.0;
    int nf = 0;
    for (size_t f = 0; f < t->n_frames; f++) {
      size_t i = f * 7 + (size_t)j;
      int c = cn[i];
      if (c < 2)
        continue;
      double m = es[i] / c, var = (e2[i] - c * m * m) / (c - 1), mc = cs[i] / c;
      b2 += m * m - var / c;
      c2 += mc * mc;
      d2 += (m - mc) * (m - mc) - var / c;
      v += var;
      if (rn[i] > 1) {
        double mq = rq[i] / rn[i];
        t2 += rs[i] / rn[i];
        tv += (rq2[i] - rn[i] * mq * mq) / (rn[i] - 1);
      }
      nf++;
    }
    if (nf > 0)
      printf("  %s %.4f/%.4f/%.4f/%.4f/%.4f/%.4f", unc_tnames[j], sqrt(fmax(b2 / nf, 0.0)),
             sqrt(c2 / nf), sqrt(fmax(d2 / nf, 0.0)), sqrt(v / nf), sqrt(t2 / nf),
             sqrt(fmax(tv / nf, 0.0)));
  }
  printf("\n");
  free(rs);
  free(rq);
  free(rq2);
  free(rn);
  free(es);
  free(e2);
  free(cs);
  free(cn);
  ad_vlab_trial_free(t);
}

int main(void)
{
  int n_rep = 16;
  const char *e = getenv("ARMDYN_UNC_BIAS_REPS");
  if (e && atoi(e) > 1)
    n_rep = atoi(e);
  printf("%d realisations per condition\n", n_rep);
  unc_each_condition(getenv("ARMDYN_UNC_BIAS_ONLY"), getenv("ARMDYN_UNC_BIAS_SIGMA"), n_rep,
                     clean_bias);
  return ad_test_finish();
}
