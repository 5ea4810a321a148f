/* rts_bias.c — the smoothing-bias term of the uncertainty bands for the
 * joint-space (RTS) kinematics. The bootstrap (smoothing_bias.c) shows a
 * smoother's bias as b1 = E[A(Sy + e)] − A(Sy): (S − I)S·x for a linear
 * smoother S. That is λ(λ − 1)·x at a frequency of gain λ: the RTS
 * smoother (white noise on the 5th derivative, a gain 1/(1 + (f/fc)¹⁰))
 * keeps what lies below its cut-off and removes what lies above, so where
 * a movement starts or stops — where the truth has content near and above
 * the cut-off — λ is 0 to 1/2 and b1 shows almost nothing of the bias
 * (lift, 1 mm, T10y1: a true bias of 0.03–0.044 N·m at the starts and
 * stops against a band SD of 0.013–0.02; README "Uncertainty").
 *
 * Here the bias is read from the data: a less-smoothed analysis of the
 * data less the nominal. Less smoothing without a handle on the smoother's
 * noise levels: the data's markers y are drawn towards the nominal's
 * estimate of them, Sy (the model's markers at the nominal pose,
 * model_base.c), y_c = Sy + c (y − Sy) with 0 < c < 1. The measured noise
 * is then c σ, so the likelihood (rts_noise.c) chooses every coordinate's
 * cut-off higher by itself (per coordinate, with its local levels; lift at
 * 1 mm, c = 0.15: the highest 1.8 → 2.7–2.95 Hz, the lowest 0.2 → 0.2–0.34);
 * c is 0.05 (AD_UNC_RTS_SHRINK; from video 0.02, AD_UNC_RTS_SHRINK_2D),
 * or 0.15 mm / σ above 3 mm of noise (the
 * noise left at most AD_UNC_RTS_LEFT_M), and for
 * a smoother S_c of higher cut-off (S_c S ≈ S)
 *     d = (A(y_c) − A(y)) / c ≈ (S_c − S) y = (S_c − S) x + (S_c − S) e,
 * the part of the nominal's bias that S_c keeps, plus noise. The noise's
 * variance per frame and series is measured on AD_UNC_RTS_DRAWS draws
 * z = Sy + e (the band's own noise draws, marker noise only) as the spread
 * of the same d(z) (with Sz the model's markers at z's own pose), pooled
 * over ±RTS_BIAS_NOISE_HALF frames (as bias_noise.c). The bias term is
 * d² pooled over ±AD_UNC_RTS_HALF_S seconds less that variance, at least 0,
 * added to the band's variance in quadrature (monte_carlo.c), beside the
 * bootstrap's own term (λ = 1: no second level; without the bootstrap's
 * term the lift covered 2–5 points less). Cost: 1 + 2 × AD_UNC_RTS_DRAWS analyses per run,
 * the draws' on the run's threads (about 0.8 G instructions on a 10 s trial,
 * a twentieth of 1000 samples; summed in draw order, so the same bits on
 * any number of threads).
 * Measured on the virtual lab (core-unc-coverage, 16 realisations, 60
 * samples; README "Uncertainty"): lift at 1 mm 84.7–96.0 % → 91.3–97.1 %
 * of frames inside (T10y1's band SD 0.023 → 0.030 N·m against an RMS
 * error of 0.028), reach 87.0–92.7 → 90.7–94.3 %; the random motions'
 * bands 0–19 % wider (median 9 %). At 3 mm the lift and the reaches
 * under-cover on the test's 16 realisations (down to 86.6 %) but not over
 * 64 (90.9 % worst since d² is pooled over ±0.75 s; 88.0 % with ±10 frames).
 *
 * Pipeline position: helper of the uncertainty stage (monte_carlo.c).
 */
#include "unc_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Frames either side over which the noise variance is pooled. */
#define RTS_BIAS_NOISE_HALF 15

/* out = mb + c (y − mb) on every present coordinate of y (y elsewhere). */
static void shrink(AdTrc *out, const AdTrc *y, const AdTrc *mb, double c)
{
  size_t n = y->n_frames * y->n_markers;
  for (size_t i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) {
      double v = y->xyz_m[i * 3 + (size_t)k], b = mb->xyz_m[i * 3 + (size_t)k];
      out->xyz_m[i * 3 + (size_t)k] =
          y->valid[i] && isfinite(v) && isfinite(b) ? b + c * (v - b) : v;
    }
}

/* d (nf × NS) = (A(y_c) − a) / c, y_c the shrunken y about mb (NaN where
 * either has no value); returns 0 (d unset) when the analysis failed. */
static int shrunk_diff(double *d, const AdUncBlock *proto, const AdTrc *st, const AdAnalysis *a,
                       const AdTrc *y, const AdTrc *mb, AdTrc *work, double c, size_t nf)
{
  AdAnalysis *ac = NULL;
  shrink(work, y, mb, c);
  int ok = ad_analysis_run(&ac, st, work, proto->aopt, NULL) == AD_OK;
  for (size_t f = 0; ok && f < nf; f++) {
    int both = f < ac->n_frames && f < a->n_frames && ac->valid[f] && a->valid[f];
    for (int k = 0; k < NS; k++)
      d[f * NS + (size_t)k] =
          both ? (ad_unc_series_value(ac, f, k) - ad_unc_series_value(a, f, k)) / c : (double)NAN;
  }
  ad_analysis_free(ac);
  return ok;
}

/* One task of the bias term: j −1 the data's d (into rb->dd), j ≥ 0
 * draw j's (into its own row of rb->dall; rb->ok[j] 1 when it could be
 * analysed), so that the sums below are made in draw order whatever the
 * threads (unc_pool.c). Each task has its own options: a smoothing
 * workspace is not shared between threads (smooth.h; the same results
 * without one). */
static void bias_task(void *arg, int j)
{
  AdUncRtsBias *rb = arg;
  AdAnalysisOptions o = *rb->proto->aopt;
  o.smooth.workspace = NULL;
  AdUncBlock pb = *rb->proto;
  pb.aopt = &o;
  const AdUncBlock *proto = &pb;
  const AdTrc *ref = proto->dy;
  size_t n = ref->n_frames, nf = rb->nf;
  AdTrc *work = ad_unc_trc_clone(ref);
  if (j < 0) {
    rb->have = work && shrunk_diff(rb->dd, proto, proto->st, proto->nominal, ref, rb->base, work,
                                   rb->c, nf);
    rb->status[0] = work ? AD_OK : AD_ERR_NOMEM;
    ad_trc_free(work);
    return;
  }
  AdTrc *st = ad_unc_trc_clone(proto->st), *dy = ad_unc_trc_clone(ref);
  AdTrc *mbz = ad_unc_trc_clone(ref);
  AdUnc2DWork *w2 = proto->two_d ? ad_unc_2d_work_new(proto->two_d) : NULL;
  AdStatus status = st && dy && mbz && work && (!proto->two_d || w2) ? AD_OK : AD_ERR_NOMEM;
  rb->ok[j] = 0;
  AdAnalysis *az = NULL;
  if (status == AD_OK &&
      ad_unc_noise_draw(st, dy, w2, proto, rb->base,
                        0x3c6ef372fe94f82bull + 0x9e3779b97f4a7c15ull * (uint64_t)(j + 1)) &&
      ad_analysis_run(&az, st, dy, proto->aopt, NULL) == AD_OK) {
    memcpy(mbz->xyz_m, dy->xyz_m, sizeof(double) * 3 * n * ref->n_markers);
    rb->ok[j] = ad_unc_model_base(mbz, az, NULL, dy, proto->aopt, proto->sigma) &&
                shrunk_diff(rb->dall + (size_t)j * nf * NS, proto, st, az, dy, mbz, work, rb->c,
                            nf);
  }
  ad_analysis_free(az);
  rb->status[j + 1] = status;
  ad_unc_2d_work_free(w2);
  ad_trc_free(st);
  ad_trc_free(dy);
  ad_trc_free(mbz);
  ad_trc_free(work);
}

AdStatus ad_unc_rts_bias_begin(AdUncRtsBias *rb, const AdUncBlock *proto, const AdTrc *base,
                               size_t nf)
{
  memset(rb, 0, sizeof *rb);
  rb->proto = proto;
  rb->base = base;
  rb->nf = nf;
  /* The noise left in y_c at most AD_UNC_RTS_LEFT_M (c = 0.05 up to 3 mm;
   * from video 0.02, up to 7.5 mm). */
  double shrink = proto->two_d ? AD_UNC_RTS_SHRINK_2D : AD_UNC_RTS_SHRINK;
  rb->c = proto->sigma > AD_UNC_RTS_LEFT_M / shrink ? AD_UNC_RTS_LEFT_M / proto->sigma : shrink;
  rb->dall = malloc(sizeof(double) * ((size_t)AD_UNC_RTS_DRAWS * nf * NS + 1));
  rb->dd = malloc(sizeof(double) * (nf * NS + 1));
  if (!rb->dall || !rb->dd) {
    free(rb->dall);
    free(rb->dd);
    rb->dall = rb->dd = NULL;
    return AD_ERR_NOMEM;
  }
  return AD_OK;
}

int ad_unc_rts_bias_tasks(AdUncTask *t, AdUncRtsBias *rb)
{
  for (int j = -1; j < AD_UNC_RTS_DRAWS; j++)
    t[j + 1] = (AdUncTask){bias_task, rb, j};
  return AD_UNC_RTS_DRAWS + 1;
}

AdStatus ad_unc_rts_bias(double *b2, const AdUncBlock *proto, const AdTrc *base, size_t nf)
{
  AdUncRtsBias rb;
  AdStatus status = ad_unc_rts_bias_begin(&rb, proto, base, nf);
  if (status != AD_OK)
    return status;
  AdUncTask t[AD_UNC_RTS_DRAWS + 1];
  ad_unc_pool_run(t, ad_unc_rts_bias_tasks(t, &rb), proto->uopt->n_threads);
  return ad_unc_rts_bias_end(b2, &rb);
}

AdStatus ad_unc_rts_bias_end(double *b2, AdUncRtsBias *rb)
{
  size_t nf = rb->nf;
  const AdTrc *ref = rb->proto->dy;
  const int m = AD_UNC_RTS_DRAWS;
  const int half = ref->rate_hz > 0.0 ? (int)lround(AD_UNC_RTS_HALF_S * ref->rate_hz) : 45;
  double *dall = rb->dall;
  const double *dd = rb->dd;
  const int *ok = rb->ok;
  double *s1 = calloc(nf * NS + 1, sizeof(double)), *s2 = calloc(nf * NS + 1, sizeof(double));
  int *cnt = calloc(nf * NS + 1, sizeof(int));
  AdStatus status = s1 && s2 && cnt ? AD_OK : AD_ERR_NOMEM;
  for (size_t i = 0; i < nf * NS; i++)
    b2[i] = 0.0;
  for (int j = 0; j <= m; j++)
    if (rb->status[j] != AD_OK)
      status = rb->status[j];
  int have = rb->have;
  int n_ok = 0;
  for (int j = 0; have && status == AD_OK && j < m; j++) {
    const double *d = dall + (size_t)j * nf * NS;
    n_ok += ok[j];
    for (size_t i = 0; ok[j] && i < nf * NS; i++)
      if (isfinite(d[i])) {
        s1[i] += d[i];
        s2[i] += d[i] * d[i];
        cnt[i]++;
      }
  }
  /* The noise's variance per frame, pooled over ±RTS_BIAS_NOISE_HALF
   * frames (into s1); then the data's d² pooled over ±half frames less it.
   * No term when fewer than 2 draws could be analysed (the noise in d² not
   * known). */
  have = have && status == AD_OK && n_ok >= 2;
  if (have)
    ad_unc_pooled_var(s1, dall, s1, s2, cnt, nf, RTS_BIAS_NOISE_HALF);
  for (size_t f = 0; have && f < nf; f++)
    for (int k = 0; k < NS; k++) {
      double acc = 0.0;
      int used = 0;
      size_t f0 = f > (size_t)half ? f - (size_t)half : 0;
      for (size_t g = f0; g < nf && g <= f + (size_t)half; g++) {
        double x = dd[g * NS + (size_t)k];
        if (isfinite(x)) {
          acc += x * x;
          used++;
        }
      }
      /* (none where no draw near the frame could be analysed: the noise
       * in d² is not known there, and d² alone would be 1/c² × it) */
      if (used > 0 && isfinite(s1[f * NS + (size_t)k]))
        b2[f * NS + (size_t)k] = fmax(acc / used - s1[f * NS + (size_t)k], 0.0);
    }
  free(rb->dall);
  free(rb->dd);
  rb->dall = rb->dd = NULL;
  free(s1);
  free(s2);
  free(cnt);
  return status;
}
