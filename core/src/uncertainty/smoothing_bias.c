/* smoothing_bias.c — the smoothing-bias estimate of the uncertainty
 * bands: the bootstrap world's truth (the analysis of the noise-free
 * smoothed markers) and the smoother's gain λ per series from a second
 * bootstrap level (samples of the markers smoothed twice), so that the
 * band holds the bias of heavily smoothed signals too (kinematics weights
 * its acceleration projection by cut-off⁻⁵, so the lowest cut-offs, with
 * the smallest λ, dominate the torques).
 *
 * Pipeline position: helpers of the uncertainty stage (monte_carlo.c).
 */
#include "unc_internal.h"

#include <math.h>
#include <stdlib.h>

/* The smoothed dynamic markers of t seen by the nominal cameras (2D): the
 * base the pixel noise is added to (n_dyn_uv doubles, malloc'ed). */
double *ad_unc_project_base(const AdUnc2DCtx *ctx, const AdTrc *t)
{
  size_t nm = t->n_markers, nc = ctx->in->n_cams;
  double *uv = malloc(sizeof(double) * (ctx->n_dyn_uv + 1));
  for (size_t i = 0; uv && i < ctx->n_dyn_uv / 2; i++) {
    size_t c = i % nc, fm = i / nc;
    const double *o = ctx->in->dynamic_uv + 2 * i;
    double *b = uv + 2 * i;
    b[0] = o[0];
    b[1] = o[1];
    if (fm < t->n_frames * nm && t->valid[fm] && isfinite(o[0]) && isfinite(o[1]))
      ad_dlt_project(&ctx->in->cams[c], ad_trc_point(t, fm / nm, fm % nm), &b[0], &b[1]);
  }
  return uv;
}

/* d = A(base) − nominal per frame and series (NaN where either has no
 * value): the bootstrap world's truth, the analysis of the noise-free
 * base, against which its samples' mean shows the smoothing's bias. */
AdStatus ad_unc_base_shift(double *d, double *volume, const AdUncBlock *proto, const AdTrc *base,
                           size_t nf)
{
  AdAnalysis *a = NULL;
  AdAnalysisOptions o = *proto->aopt;
  AdPronationProbe probe = {NULL, NULL, NULL, NAN, proto->pron_add};
  if (proto->pron_add)
    o.smooth.pronation_probe = &probe;
  AdStatus st = ad_analysis_run(&a, proto->st, base, &o, NULL);
  for (size_t f = 0; f < nf; f++)
    for (int k = 0; k < NS; k++)
      d[f * NS + (size_t)k] = st == AD_OK && f < a->n_frames && a->valid[f]
                                  ? ad_unc_series_value(a, f, k) -
                                        ad_unc_series_value(proto->nominal, f, k)
                                  : (double)NAN;
  if (volume)
    *volume = st == AD_OK ? ad_unc_workspace_volume(a, proto->hull_frames) : (double)NAN;
  ad_analysis_free(a);
  return st == AD_ERR_NOMEM ? st : AD_OK;
}

/* How much of the smoothing's bias the bootstrap shows, per series. The
 * samples' mean shift from their own truth, b1 = E[A(Sy + e)] − A(Sy), is
 * for a linear smoother of gain λ at a frequency λ(λ − 1)·x where the
 * nominal's bias is (λ − 1)·x: the base Sy has already lost what S takes
 * away, so a strongly smoothed signal (the weighted acceleration
 * projection leans on the lowest cut-offs, whose λ is small) shows little
 * of its bias. A second level, b2 = E[A(S²y + e)] − A(S²y), is λ²(λ − 1)·x,
 * so λ = Σ b1·b2 / Σ b1² over the frames (b1's Monte Carlo variance taken
 * out of Σ b1²), and b1 / λ estimates the bias. Kept within [1/2, 1]: at
 * most a twofold correction, none when the levels disagree in sign. The
 * second level runs n/4 samples (8 to 50) of the marker noise only (a
 * mean, not a spread, is needed; λ is one number per series). */
AdStatus ad_unc_bias_gain(double lam[NS], const AdUncSums *lvl1, const double *d1, AdUncBlock proto,
                          AdTrc *base2, int n2, int n_threads, size_t nf)
{
  for (int k = 0; k < NS; k++)
    lam[k] = 1.0;
  /* The second level's pixel base: base2 through the nominal cameras. The
   * context itself is shared (it is the head of mc_2d.c's larger private
   * struct, so it must never be copied by value). */
  double *base2_uv = NULL;
  if (proto.two_d) {
    base2_uv = ad_unc_project_base(proto.two_d, base2);
    if (!base2_uv)
      return AD_ERR_NOMEM;
    proto.base_uv = base2_uv;
  }
  double *peaks2 = malloc(sizeof(double) * ((size_t)n2 * AD_UNC_STRIDE + 1));
  double *d2 = malloc(sizeof(double) * (nf * NS + 1));
  AdUncSums lvl2 = {NULL, NULL, NULL};
  int done = 0, failed = 0;
  proto.dy_base = base2;
  proto.pron_add = proto.pron_add2;
  proto.sources = AD_UNC_MARKERS;
  proto.stream = 0x2545f4914f6cdd1dull;
  AdStatus st = peaks2 && d2 ? ad_unc_base_shift(d2, NULL, &proto, base2, nf) : AD_ERR_NOMEM;
  if (st == AD_OK)
    st = ad_unc_run_mc(&lvl2, peaks2, &done, &failed, proto, n2, n_threads);
  for (int k = 0; st == AD_OK && done >= 2 && k < NS; k++) {
    double num = 0.0, den = 0.0;
    for (size_t f = 0; f < nf; f++) {
      size_t i = f * NS + (size_t)k;
      if (lvl1->n[f] < 2 || lvl2.n[f] < 2)
        continue;
      /* Each level's mean shift from its own base's analysis; b1's Monte
       * Carlo variance v/n is in b1² (b2's noise is independent of b1). */
      double b1 = lvl1->s1[i] / lvl1->n[f] - d1[i], b2 = lvl2.s1[i] / lvl2.n[f] - d2[i];
      double mc = ad_unc_sums_var(lvl1, f, k) / lvl1->n[f];
      if (!isfinite(b1) || !isfinite(b2) || !isfinite(mc))
        continue;
      num += b1 * b2;
      den += b1 * b1 - mc;
    }
    /* At most a twofold correction (λ ≥ 1/2); none when the levels
     * disagree in sign (noise). */
    if (den > 0.0 && num > 0.0)
      lam[k] = fmin(fmax(num / den, 0.5), 1.0);
  }
  free(base2_uv);
  ad_unc_sums_free(&lvl2);
  free(peaks2);
  free(d2);
  return st;
}
