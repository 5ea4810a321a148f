/* mc_samples.c — the Monte Carlo engine of the uncertainty stage: one
 * sample = the two trials perturbed by the sources' noise (and a draw of
 * the segment parameters), analysed again; its deviations from the nominal
 * summed per frame and series, its peaks kept. Samples are split into
 * contiguous blocks, one per thread (C11 threads); each thread owns copies
 * of the two trials and its own sums, which are added in block order, so a
 * seed and a thread count give identical sums.
 *
 * Pipeline position: the uncertainty stage (monte_carlo.c calls it).
 */
#include "unc_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>


AdTrc *ad_unc_trc_clone(const AdTrc *t)
{
  AdTrc *c = ad_trc_new(t->n_frames, t->n_markers, t->rate_hz);
  if (!c)
    return NULL;
  c->camera_rate_hz = t->camera_rate_hz;
  for (size_t m = 0; m < t->n_markers; m++)
    if (ad_trc_set_name(c, m, t->names[m]) != AD_OK) {
      ad_trc_free(c);
      return NULL;
    }
  memcpy(c->frame, t->frame, sizeof *t->frame * t->n_frames);
  memcpy(c->time_s, t->time_s, sizeof *t->time_s * t->n_frames);
  memcpy(c->valid, t->valid, t->n_frames * t->n_markers);
  return c;
}

/* work = orig + N(0, sigma²) on every present coordinate (sigma 0: copy),
 * the draws ad_rng_gauss's in a batch (mc_draws.c: the same stream and
 * transform, to rounding); draw holds 3 × orig's frames × markers.
 * (Marsaglia's polar method instead of Box–Muller saved 3 % of a sample's
 * instructions, but a new random stream moved the coverage tests' figures
 * by up to 2.8 points, README "Uncertainty": kept as is. So did the
 * ziggurat, 3.2 → 1.0 M instructions per sample: the sideways reach's
 * T10z1 at 1 mm, on the bar, fell to 89.7 % linearised and 90.0 % whole,
 * below it; README "Uncertainty".) */
static void perturb(AdTrc *work, const AdTrc *orig, double sigma, AdRng *rng, double *draw)
{
  size_t n = orig->n_frames * orig->n_markers, nd = 0;
  const double *x = orig->xyz_m;
  double *y = work->xyz_m;
  if (!(sigma > 0.0)) {
    memcpy(y, x, sizeof(double) * 3 * n);
    return;
  }
  for (size_t i = 0; i < n; i++)
    if (orig->valid[i])
      nd += (size_t)isfinite(x[3 * i]) + (size_t)isfinite(x[3 * i + 1]) +
            (size_t)isfinite(x[3 * i + 2]);
  ad_unc_gauss_fill(draw, nd, rng);
  const double *d = draw;
  for (size_t i = 0; i < n; i++) {
    int ok = orig->valid[i];
    for (size_t c = 3 * i; c < 3 * i + 3; c++)
      y[c] = ok && isfinite(x[c]) ? x[c] + sigma * *d++ : x[c];
  }
}

int ad_unc_marker_cutoffs(double out[27], const double *cut, const AdTrc *trc,
                          const AdProtocol *p)
{
  for (int k = 0; k < 9; k++) {
    int m = ad_trc_find(trc, p->name[AD_MK_DYNAMIC + k]);
    for (int c = 0; c < 3; c++) {
      double fc = m >= 0 ? cut[(size_t)m * 3 + (size_t)c] : (double)NAN;
      if (!(fc > 0.0 && fc < 0.4 * trc->rate_hz))
        return 0;
      out[3 * k + c] = fc;
    }
  }
  return 1;
}

int ad_unc_sums_alloc(AdUncSums *s, size_t n)
{
  s->s1 = calloc(n * NS + 1, sizeof(double));
  s->s2 = calloc(n * NS + 1, sizeof(double));
  s->n = calloc(n + 1, sizeof(int));
  return s->s1 && s->s2 && s->n;
}

void ad_unc_sums_free(AdUncSums *s)
{
  free(s->s1);
  free(s->s2);
  free(s->n);
  s->s1 = s->s2 = NULL;
  s->n = NULL;
}

/* The NS series of valid frame f of a, as ad_unc_series_value gives them
 * one by one (the same doubles; one pass per frame instead of 2 NS calls). */
static void series_row(double v[NS], const AdAnalysis *a, size_t f)
{
  const double *tq = a->torque + f * AD_NTORQUE, *ang = a->angle + f * AD_N_JOINT_ANGLES;
  const AdJointMoments *m = &a->moments[f];
  for (int k = 0; k < 7; k++)
    v[AD_UNC_SERIES_TORQUE + k] = tq[k];
  v[AD_UNC_SERIES_MOMENT + 0] = m->shoulder_flexion;
  v[AD_UNC_SERIES_MOMENT + 1] = m->shoulder_abduction;
  v[AD_UNC_SERIES_MOMENT + 2] = m->shoulder_int_rotation;
  v[AD_UNC_SERIES_MOMENT + 3] = m->elbow_flexion;
  v[AD_UNC_SERIES_MOMENT + 4] = m->elbow_pronation;
  v[AD_UNC_SERIES_MOMENT + 5] = m->wrist_flexion;
  v[AD_UNC_SERIES_MOMENT + 6] = m->wrist_radial_dev;
  for (int k = 0; k < 7; k++)
    v[AD_UNC_SERIES_ANGLE + k] = ang[k];
  v[AD_UNC_SERIES_HAND_SPEED] = a->hand_speed[f];
}

/* One sample's deviations into b's sums, its peaks and workspace volume
 * into peak (AD_UNC_STRIDE values). */
static void add_sample(AdUncBlock *b, const AdAnalysis *a, double *peak, int i)
{
  /* With b->hulls the points are kept and the volume made later, on all
   * threads (unc_pool.c; here the first block's thread made all of them). */
  int hull = b->want_volume && i < AD_UNC_HULL_SAMPLES;
  if (hull && b->hulls)
    ad_unc_hulls_keep(b->hulls, a, b->hull_frames, i);
  peak[2 * NS] = hull && !b->hulls ? ad_unc_workspace_volume(a, b->hull_frames) : (double)NAN;
  const AdAnalysis *nom = b->nominal;
  for (int k = 0; k < NS; k++) {
    peak[2 * k] = -HUGE_VAL;
    peak[2 * k + 1] = HUGE_VAL;
  }
  for (size_t f = 0; f < nom->n_frames && f < a->n_frames; f++) {
    if (!a->valid[f])
      continue;
    double v[NS];
    series_row(v, a, f);
    for (int k = 0; k < NS; k++) {
      peak[2 * k] = fmax(peak[2 * k], v[k]);
      peak[2 * k + 1] = fmin(peak[2 * k + 1], v[k]);
    }
    if (!nom->valid[f])
      continue;
    const double *vn = b->nom_rows + f * NS;
    double *s1 = b->sums.s1 + f * NS, *s2 = b->sums.s2 + f * NS;
    for (int k = 0; k < NS; k++) {
      double d = v[k] - vn[k];
      s1[k] += d;
      s2[k] += d * d;
    }
    b->sums.n[f]++;
  }
}

static int run_block(void *arg)
{
  AdUncBlock *b = arg;
  size_t n = b->nominal->n_frames;
  AdTrc *st = ad_unc_trc_clone(b->st), *dy = ad_unc_trc_clone(b->dy);
  size_t nd = 3 * (b->st->n_frames * b->st->n_markers > b->dy->n_frames * b->dy->n_markers
                       ? b->st->n_frames * b->st->n_markers
                       : b->dy->n_frames * b->dy->n_markers);
  double *draw = malloc(sizeof(double) * (nd + 1));
  if (!st || !dy || !draw || !ad_unc_sums_alloc(&b->sums, n)) {
    b->status = AD_ERR_NOMEM;
    ad_trc_free(st);
    ad_trc_free(dy);
    free(draw);
    return 0;
  }
  AdUnc2DWork *w2 = b->two_d ? ad_unc_2d_work_new(b->two_d) : NULL;
  if (b->two_d && !w2) {
    b->status = AD_ERR_NOMEM;
    ad_trc_free(st);
    ad_trc_free(dy);
    free(draw);
    return 0;
  }
  AdAnalysisOptions o = *b->aopt;
  /* One smoothing workspace for the block's samples (all of the trial's
   * length): the knots' basis and the GCV grid's band factors are worked
   * out once, not per sample (smooth.h; the same results). Without it each
   * analysis makes its own (never the caller's: the threads run at once). */
  AdSmoother *sw = ad_smoother_new(b->dy->n_frames);
  o.smooth.workspace = sw;
  /* With fixed_smoothing: the nominal's smoothing per marker coordinate,
   * not a GCV search per sample (uncertainty.h: faster, not calibrated). */
  if (o.smooth.method == AD_SMOOTH_SPLINE_GCV && b->uopt->fixed_smoothing)
    o.smooth.marker_cutoff_hz = b->marker_cut;
  /* With rts_nominal_levels: the nominal's RTS noise levels, no likelihood
   * search per sample (rts_levels.c). */
  o.smooth.rts_levels = b->rts_levels;
  /* The pronation step's base (pronation_base.c): the thread's own probe,
   * since the step writes its cut-off into it. */
  AdPronationProbe probe = {NULL, NULL, NULL, NAN, b->pron_add};
  if (b->pron_add && (b->sources & AD_UNC_MARKERS))
    o.smooth.pronation_probe = &probe;
  /* With pilot slots, the samples one slot after another (i % n_slots):
   * a thread's linear passes then read one pilot's gains (2.2 MB on a 10 s
   * trial) for many samples in a row, not 16 pilots' in turn. Each sample
   * is as it was (its draws seeded by i, its peaks at i); only the order
   * in which the sums add up changes (rounding). */
  int ns = b->n_rts_slots > 1 && (b->sources & AD_UNC_MARKERS) ? b->n_rts_slots : 1;
  for (int s = 0; s < ns; s++)
    for (int i = b->i0 + ((s - b->i0 % ns) % ns + ns) % ns; i < b->i1; i += ns) {
      AdRng rng;
      ad_rng_seed(&rng, b->uopt->seed ^ (b->stream + 0x9e3779b97f4a7c15ull * (uint64_t)(i + 1)));
      double *peak = b->peaks + (size_t)(i - b->i0) * AD_UNC_STRIDE;
      if (w2) {
        if (!ad_unc_2d_sample(st, dy, w2, b->two_d, b->base_uv, b->sources, &rng)) {
          b->n_failed++;
          for (int k = 0; k < AD_UNC_STRIDE; k++)
            peak[k] = NAN;
          continue;
        }
      } else {
        if (b->sources & AD_UNC_MARKERS)
          perturb(dy, b->dy_base, b->sigma, &rng, draw);
        else
          perturb(dy, b->dy, 0.0, &rng, draw);
        perturb(st, b->st, b->sources & AD_UNC_STATIC ? b->sigma_s : 0.0, &rng, draw);
      }
      /* rts_nominal_levels 3: the linear pass on the nominal's fits and a
       * pilot sample's gains (rts_levels.c, rts_gains.c). The pilots' gains
       * carry the marker noise's per-frame noise choice, so a run without
       * the markers source (the sensitivity table's) takes the nominal's
       * gains, and one that leaves the kinematics' input as it is (the
       * anthropometry alone) the whole kinematics with the nominal's levels,
       * which reproduce the nominal's to the bit (the angles' share 0). */
      o.smooth.rts_gains = !(b->sources & AD_UNC_MARKERS)
                               ? (b->sources & AD_UNC_STATIC ? b->rts_gains : NULL)
                           : b->n_rts_slots ? b->rts_slots[i % b->n_rts_slots]
                                            : b->rts_gains;
      AdAnthroPerturb ap;
      o.anthro_perturb = NULL;
      if (b->sources & AD_UNC_ANTHROPOMETRY) {
        ad_anthro_perturb_draw(&ap, &b->uopt->spread, &rng);
        o.anthro_perturb = &ap;
      }
      AdAnalysis *a = NULL;
      if (ad_analysis_run(&a, st, dy, &o, NULL) != AD_OK) {
        b->n_failed++;
        for (int k = 0; k < AD_UNC_STRIDE; k++)
          peak[k] = NAN;
        continue;
      }
      add_sample(b, a, peak, i);
      ad_analysis_free(a);
      b->n_done++;
    }
  ad_smoother_free(sw);
  ad_unc_2d_work_free(w2);
  ad_trc_free(st);
  ad_trc_free(dy);
  free(draw);
  return 0;
}

/* Runs n samples of `sources` in n_threads blocks; the totals land in
 * total (allocated here) and peaks (n × NS × 2, caller's). */
AdStatus ad_unc_run_mc(AdUncSums *total, double *peaks, int *n_done, int *n_failed, AdUncBlock proto,
                       int n, int n_threads)
{
  size_t nf = proto.nominal->n_frames;
  if (n_threads > n)
    n_threads = n;
  AdUncBlock *b = calloc((size_t)n_threads, sizeof *b);
  thrd_t *th = calloc((size_t)n_threads, sizeof *th);
  int *started = calloc((size_t)n_threads, sizeof *started);
  /* the nominal's series, once for all samples (series_row of each valid frame) */
  double *rows = malloc(sizeof(double) * (nf * NS + 1));
  AdStatus status =
      b && th && started && rows && ad_unc_sums_alloc(total, nf) ? AD_OK : AD_ERR_NOMEM;
  for (size_t f = 0; rows && f < nf; f++)
    if (proto.nominal->valid[f])
      series_row(rows + f * NS, proto.nominal, f);
  for (int t = 0; status == AD_OK && t < n_threads; t++) {
    b[t] = proto;
    b[t].nom_rows = rows;
    b[t].i0 = (int)((long)n * t / n_threads);
    b[t].i1 = (int)((long)n * (t + 1) / n_threads);
    b[t].peaks = peaks + (size_t)b[t].i0 * AD_UNC_STRIDE;
    /* The first block runs on this thread (and alone when threads fail). */
    if (t > 0)
      started[t] = thrd_create(&th[t], run_block, &b[t]) == thrd_success;
  }
  if (status == AD_OK)
    run_block(&b[0]);
  for (int t = 1; status == AD_OK && t < n_threads; t++) {
    if (started[t])
      thrd_join(th[t], NULL);
    else
      run_block(&b[t]);
  }
  *n_done = *n_failed = 0;
  for (int t = 0; status == AD_OK && t < n_threads; t++) {
    if (b[t].status != AD_OK) {
      status = b[t].status;
      break;
    }
    for (size_t i = 0; i < nf * NS; i++) {
      total->s1[i] += b[t].sums.s1[i];
      total->s2[i] += b[t].sums.s2[i];
    }
    for (size_t f = 0; f < nf; f++)
      total->n[f] += b[t].sums.n[f];
    *n_done += b[t].n_done;
    *n_failed += b[t].n_failed;
  }
  for (int t = 0; b && t < n_threads; t++)
    ad_unc_sums_free(&b[t].sums);
  free(b);
  free(th);
  free(started);
  free(rows);
  return status;
}

double ad_unc_sums_var(const AdUncSums *s, size_t f, int k)
{
  int n = s->n[f];
  if (n < 2)
    return NAN;
  double m = s->s1[f * NS + (size_t)k] / n;
  return fmax((s->s2[f * NS + (size_t)k] - n * m * m) / (n - 1), 0.0);
}
