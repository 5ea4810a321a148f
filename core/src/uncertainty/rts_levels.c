/* rts_levels.c — the nominal analysis' RTS noise levels for the Monte
 * Carlo's samples (AdUncOptions.rts_nominal_levels, issue 16): the RTS
 * kinematics choose each coordinate's process noise and measurement scale
 * by likelihood and then a per-frame process noise (rts_noise.c,
 * rts_local_noise.c), about a third of a sample's instructions; with the
 * option the samples take the nominal's instead (AdRtsLevels). Mode 3
 * also records the nominal's filter gains (AdRtsGains), so that each
 * sample runs only the filter's linear recursion on its own per-frame fits
 * (rts_gains.c: the linearised RTS; with the nominal's per-frame noise, as
 * mode 2).
 *
 * Pipeline position: the uncertainty stage, before the samples
 * (monte_carlo.c); the levels are recorded by one analysis of the data
 * (the nominal's options, so the nominal's choice).
 */
#include "unc_internal.h"

#include <math.h>
#include <stdlib.h>

int ad_unc_rts_levels(AdRtsLevels *lv, const AdTrc *static_trc, const AdTrc *dynamic_trc,
                      size_t n_frames, const AdAnalysisOptions *aopt, int mode,
                      AdRtsGains *gains)
{
  if (mode < 1 || aopt->path != AD_KIN_RTS || aopt->smooth.method != AD_SMOOTH_SPLINE_GCV)
    return 0;
  lv->have = 0;
  lv->qw = NULL;
  lv->n_frames = 0;
  if (mode == 2) {
    lv->qw = malloc(sizeof(double) * (7 * n_frames + 1));
    if (!lv->qw)
      return 0;
    lv->n_frames = n_frames;
  }
  AdAnalysisOptions o = *aopt;
  o.smooth.rts_levels = lv;
  o.smooth.rts_gains = mode >= 3 ? gains : NULL;
  AdAnalysis *a = NULL;
  int ok = ad_analysis_run(&a, static_trc, dynamic_trc, &o, NULL) == AD_OK && lv->have;
  ad_analysis_free(a);
  return ok;
}

/* The pilots: why not the nominal's gains alone. A sample given the
 * nominal's per-frame noise qw loses the spread of that choice (measured
 * with the linear pass and the nominal's qw, 64 realisations: the lift at
 * 1 mm 89.8 / 92.2 / 94.4 %, 5 of 7 within 90–98 %, against 91.3 / 93.4 /
 * 95.0 %, 7 of 7, when each sample chooses its own; README "Uncertainty").
 * So AD_UNC_RTS_SLOTS full samples choose theirs, and the linear samples
 * take their gains in turn: the spread of the choice, not its tie to each
 * sample's own noise. They are samples of the band's draws (their own
 * stream), not counted in it.
 * The tie's part (a sample with more noise near a stop chooses a higher
 * qw there and passes more of it): the pilots' draws are analysed once
 * more as linear samples, each on the next pilot's gains, and ratio[k] is
 * series k's variance over the frames, whole ÷ linear, on the same draws
 * (so the draws' own noise cancels), within 1/AD_UNC_RTS_RATIO_MAX ..
 * AD_UNC_RTS_RATIO_MAX; the band's linear samples' variance is scaled by
 * it (monte_carlo.c). Measured on the lift at 1 mm (200 samples, seeds
 * 3–5, the samples' SD linearised ÷ whole over the 7 torques,
 * core-unc-rts-linear's part 3): 8 pilots without the ratio 0.949–1.000
 * (T10y1 and T12y1 the low ones), with it 0.956–1.016; 16 pilots with it
 * 0.980–1.031 (median 0.999). Cost: 16 whole and 16 linear analyses per
 * run (about 1 G instructions on a 10 s trial). The ratio is noisy (seeds
 * 3–14, against the mean of twelve 96-draw measures: 0.058 RMS, 0.245
 * worst); pooled over the series or shrunk towards the pool it was no
 * better where it matters (0.057 and 0.049 RMS, a band SD 0.5 % closer),
 * so each series keeps its own. README "Uncertainty". */
int ad_unc_rts_slots(AdRtsGains *slots[AD_UNC_RTS_SLOTS], double ratio[NS], const AdUncBlock *proto,
                     int n_threads)
{
  for (int k = 0; k < NS; k++)
    ratio[k] = 1.0;
  if (!proto->rts_gains || !proto->rts_levels)
    return 0;
  size_t nf = proto->nominal->n_frames;
  /* Memory: at most 24 000 frames over all slots (3.7 kB each, 89 MB),
   * and at least 4 slots (so up to 6000 frames, 100 s at 60 Hz; 16 up to
   * 1500 frames). */
  int k = nf > 0 ? (int)(24000 / nf) : 0;
  k = k < AD_UNC_RTS_SLOTS ? k : AD_UNC_RTS_SLOTS;
  if (k < 4)
    return 0;
  AdRtsLevels lv = *proto->rts_levels;
  lv.qw = NULL; /* each pilot works its per-frame noise out */
  lv.n_frames = 0;
  int made = 0;
  for (; made < k; made++)
    if (!(slots[made] = ad_rts_gains_new_sharing(proto->rts_gains)))
      break;
  AdUncBlock b = *proto;
  b.rts_levels = &lv;
  b.rts_slots = slots;
  b.n_rts_slots = made;
  b.want_volume = 0;
  b.hull_frames = NULL;
  b.stream = proto->stream ^ 0x5a17c0ffee000001ull;
  AdUncSums sums = {NULL, NULL, NULL}, lin = {NULL, NULL, NULL};
  double *peaks = malloc(sizeof(double) * ((size_t)(made ? made : 1) * AD_UNC_STRIDE));
  int done = 0, failed = 0;
  int ok = made > 0 && peaks &&
           ad_unc_run_mc(&sums, peaks, &done, &failed, b, made, n_threads) == AD_OK;
  int all = ok && failed == 0;
  for (int i = 0; i < made; i++)
    all = all && ad_rts_gains_frames(slots[i]);
  /* The same draws again as linear samples, each on the next pilot's
   * gains: the ratio of the two spreads (below). */
  if (all && made >= 2) {
    AdRtsGains *rot[AD_UNC_RTS_SLOTS];
    for (int i = 0; i < made; i++)
      rot[i] = slots[(i + 1) % made];
    b.rts_levels = proto->rts_levels;
    b.rts_slots = rot;
    if (ad_unc_run_mc(&lin, peaks, &done, &failed, b, made, n_threads) == AD_OK && failed == 0)
      for (int s = 0; s < NS; s++) {
        double vf = 0.0, vl = 0.0;
        for (size_t f = 0; f < nf; f++) {
          double a = ad_unc_sums_var(&sums, f, s), c = ad_unc_sums_var(&lin, f, s);
          if (isfinite(a) && isfinite(c)) {
            vf += a;
            vl += c;
          }
        }
        if (vl > 0.0 && isfinite(vf / vl))
          ratio[s] = fmin(fmax(vf / vl, 1.0 / AD_UNC_RTS_RATIO_MAX), AD_UNC_RTS_RATIO_MAX);
      }
  }
  ad_unc_sums_free(&sums);
  ad_unc_sums_free(&lin);
  free(peaks);
  /* The recorded ones first. */
  int n = 0;
  for (int i = 0; i < made; i++) {
    if (ok && ad_rts_gains_frames(slots[i]))
      slots[n++] = slots[i];
    else
      ad_rts_gains_free(slots[i]);
  }
  return n;
}
