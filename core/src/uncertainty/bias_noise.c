/* bias_noise.c — the data's own noise in the smoothing-bias estimate of
 * the uncertainty bands. The bootstrap shows the bias as
 * b1 = E[A(Sy + e)] − A(Sy) (smoothing_bias.c); for a linear smoother
 * that is (S − I)S·y, and y = x + e holds the measurement noise, so b1
 * carries (S − I)S·e besides the bias (S − I)S·x. Squared, that noise adds
 * its variance to the band as if it were bias: on motions whose true bias
 * is small (the random motions) the bands were ≈ 1.3× too wide. Its
 * variance per frame and series is measured here on m draws z = Sy + e
 * (the band's own sampler, marker noise only): d(z) = A(S²z) − A(Sz), with
 * S the data's smoothing held fixed (GCV's cut-off per coordinate), is
 * (S − I)S·z, whose spread over the draws is that of (S − I)S·e. The
 * variance is pooled over ±AD_UNC_NOISE_HALF frames (it changes slowly
 * along a trial: the pipeline's Jacobian), so a few draws suffice.
 *
 * Pipeline position: helper of the uncertainty stage (monte_carlo.c).
 */
#include "unc_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Frames either side over which the noise variance is pooled. */
#define AD_UNC_NOISE_HALF 15

/* Each dynamic coordinate of t with a cut-off in cut (n_markers × 3, NaN =
 * left as is) smoothed at that cut-off, in place. */
static void smooth_fixed(AdTrc *t, const double *cut, const AdSmoothOptions *smooth, AdSmoother *w,
                         double *y, double *s, unsigned char *present, unsigned char *valid)
{
  size_t n = t->n_frames;
  for (size_t m = 0; m < t->n_markers; m++)
    for (int c = 0; c < 3; c++) {
      AdSmoothOptions o = *smooth;
      if (o.method == AD_SMOOTH_SPLINE_GCV)
        o.method = AD_SMOOTH_SPLINE_CUTOFF;
      o.cutoff_hz = cut[m * 3 + (size_t)c];
      if (!(o.cutoff_hz > 0.0 && o.cutoff_hz < 0.4 * t->rate_hz))
        continue;
      for (size_t f = 0; f < n; f++) {
        size_t i = f * t->n_markers + m;
        present[f] = t->valid[i] && isfinite(t->xyz_m[i * 3 + (size_t)c]);
        y[f] = present[f] ? t->xyz_m[i * 3 + (size_t)c] : 0.0;
      }
      if (ad_smooth(w, &o, t->rate_hz, n, y, present, s, NULL, NULL, valid, NULL, NULL) != AD_OK)
        continue;
      for (size_t f = 0; f < n; f++)
        if (present[f] && valid[f])
          t->xyz_m[(f * t->n_markers + m) * 3 + (size_t)c] = s[f];
    }
}

/* d (nf × NS) = A(S²z) − A(Sz) for the draw z in dy (smoothed in place);
 * 0 when an analysis failed. */
static int draw_diff(double *d, const AdUncBlock *proto, AdTrc *dy, const double *cut,
                     AdSmoother *w, double *y, double *s, unsigned char *pr, unsigned char *va,
                     size_t nf)
{
  AdAnalysis *a1 = NULL, *a2 = NULL;
  smooth_fixed(dy, cut, &proto->aopt->smooth, w, y, s, pr, va);
  int ok = ad_analysis_run(&a1, proto->st, dy, proto->aopt, NULL) == AD_OK;
  smooth_fixed(dy, cut, &proto->aopt->smooth, w, y, s, pr, va);
  ok = ok && ad_analysis_run(&a2, proto->st, dy, proto->aopt, NULL) == AD_OK;
  for (size_t f = 0; ok && f < nf; f++)
    for (int k = 0; k < NS; k++)
      d[f * NS + (size_t)k] =
          f < a1->n_frames && f < a2->n_frames
              ? ad_unc_series_value(a2, f, k) - ad_unc_series_value(a1, f, k)
              : (double)NAN;
  ad_analysis_free(a1);
  ad_analysis_free(a2);
  return ok;
}

int ad_unc_noise_draw(AdTrc *st, AdTrc *dy, AdUnc2DWork *w2, const AdUncBlock *proto,
                      const AdTrc *base, uint64_t stream)
{
  AdRng rng;
  ad_rng_seed(&rng, proto->uopt->seed ^ stream);
  if (w2)
    return ad_unc_2d_sample(st, dy, w2, proto->two_d, proto->base_uv, AD_UNC_MARKERS, &rng);
  const AdTrc *ref = proto->dy;
  memcpy(st->xyz_m, proto->st->xyz_m, sizeof(double) * 3 * st->n_frames * st->n_markers);
  size_t nc = ref->n_frames * ref->n_markers;
  for (size_t i = 0; i < nc; i++)
    for (int c = 0; c < 3; c++) {
      double v = base->xyz_m[i * 3 + (size_t)c];
      dy->xyz_m[i * 3 + (size_t)c] =
          ref->valid[i] && isfinite(v) ? v + proto->sigma * ad_rng_gauss(&rng) : v;
    }
  return 1;
}

void ad_unc_pooled_var(double *nv, double *tmp, const double *s1, const double *s2, const int *cnt,
                       size_t nf, int half)
{
  for (size_t i = 0; i < nf * NS; i++)
    tmp[i] = cnt[i] >= 2 ? fmax((s2[i] - s1[i] * s1[i] / cnt[i]) / (cnt[i] - 1), 0.0)
                         : (double)NAN;
  for (size_t f = 0; f < nf; f++)
    for (int k = 0; k < NS; k++) {
      double acc = 0.0;
      int used = 0;
      size_t f0 = f > (size_t)half ? f - (size_t)half : 0;
      for (size_t g = f0; g < nf && g <= f + (size_t)half; g++)
        if (isfinite(tmp[g * NS + (size_t)k])) {
          acc += tmp[g * NS + (size_t)k];
          used++;
        }
      nv[f * NS + (size_t)k] = used > 0 ? acc / used : (double)NAN;
    }
}

AdStatus ad_unc_bias_noise(double *nv, const AdUncBlock *proto, const double *cut, int m,
                           size_t nf)
{
  const AdTrc *ref = proto->dy;
  size_t n = ref->n_frames;
  AdTrc *st = ad_unc_trc_clone(proto->st), *dy = ad_unc_trc_clone(ref);
  AdSmoother *w = ad_smoother_new(n < 4 ? 4 : n);
  double *y = malloc(sizeof(double) * (n + 1)), *s = malloc(sizeof(double) * (n + 1));
  unsigned char *pr = malloc(n + 1), *va = malloc(n + 1);
  double *d = malloc(sizeof(double) * (nf * NS + 1));
  double *s1 = calloc(nf * NS + 1, sizeof(double)), *s2 = calloc(nf * NS + 1, sizeof(double));
  int *cnt = calloc(nf * NS + 1, sizeof(int));
  AdUnc2DWork *w2 = proto->two_d ? ad_unc_2d_work_new(proto->two_d) : NULL;
  AdStatus status = st && dy && w && y && s && pr && va && d && s1 && s2 && cnt &&
                            (!proto->two_d || w2)
                        ? AD_OK
                        : AD_ERR_NOMEM;
  for (size_t i = 0; i < nf * NS; i++)
    nv[i] = 0.0;
  for (int j = 0; status == AD_OK && j < m; j++) {
    if (!ad_unc_noise_draw(st, dy, w2, proto, proto->dy_base,
                           0x6a09e667f3bcc909ull + 0x9e3779b97f4a7c15ull * (uint64_t)(j + 1)))
      continue;
    AdUncBlock b = *proto;
    b.st = st;
    if (!draw_diff(d, &b, dy, cut, w, y, s, pr, va, nf))
      continue;
    for (size_t i = 0; i < nf * NS; i++)
      if (isfinite(d[i])) {
        s1[i] += d[i];
        s2[i] += d[i] * d[i];
        cnt[i]++;
      }
  }
  /* Per frame: the draws' variance; pooled over the window. */
  if (status == AD_OK) {
    ad_unc_pooled_var(nv, d, s1, s2, cnt, nf, AD_UNC_NOISE_HALF);
    for (size_t i = 0; i < nf * NS; i++)
      if (!isfinite(nv[i]))
        nv[i] = 0.0; /* no draw near the frame: no noise taken off there */
  }
  ad_unc_2d_work_free(w2);
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_smoother_free(w);
  free(y);
  free(s);
  free(pr);
  free(va);
  free(d);
  free(s1);
  free(s2);
  free(cnt);
  return status;
}
