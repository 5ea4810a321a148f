/* unc_internal.h — private helpers of core/src/uncertainty. */
#ifndef ARMDYN_UNC_INTERNAL_H
#define ARMDYN_UNC_INTERNAL_H

#include "armdyn/uncertainty.h"

#include <threads.h>

/* Smooths every dynamic marker coordinate of trc as the analysis does and
 * returns the pooled residual σ (uncertainty.h); when smoothed is not NULL
 * (a copy of trc) its present, smoothed samples are replaced by the
 * smoothed values: the base the Monte Carlo adds its noise to; when twice
 * is not NULL (another copy) they are smoothed once more with the same
 * smoothing (GCV's cut-off per coordinate kept): the base of the bias
 * correction's second level (monte_carlo.c); when cutoff_hz is not NULL
 * (n_markers × 3) it gets each smoothed coordinate's cut-off (NaN for the
 * others). */
AdStatus ad_unc_smooth_markers(double *sigma_m, AdTrc *smoothed, AdTrc *twice, double *cutoff_hz,
                               const AdTrc *trc, const AdProtocol *p, const AdSmoothOptions *smooth,
                               AdError *err);

#define NS AD_UNC_N_SERIES
/* Doubles kept per sample: each series' largest and smallest value, then
 * the hand path's workspace volume (m³). */
#define AD_UNC_STRIDE (NS * 2 + 1)

/* AdUncSums of the deviations from the nominal, per frame and series. */
typedef struct {
  double *s1, *s2; /* n_frames × NS */
  int *n;          /* n_frames: samples that had the frame */
} AdUncSums;

/* What 2D samples are drawn from (mc_2d.c). */
typedef struct {
  const AdUnc2D *in;
  double sigma_px[AD_UNC_MAX_CAMS];  /* digitisation noise used, px */
  double sigma_cal[AD_UNC_MAX_CAMS]; /* calibration clicks' noise, px (fit residual) */
  double *base_ctrl_uv[AD_UNC_MAX_CAMS]; /* control points through the nominal cameras */
  double *base_dyn_uv;   /* the smoothed dynamic markers through the nominal cameras */
  size_t n_static_uv, n_dyn_uv; /* doubles in the static and dynamic observations */
} AdUnc2DCtx;

typedef struct AdUnc2DWork AdUnc2DWork; /* a thread's buffers for 2D samples */
AdUnc2DWork *ad_unc_2d_work_new(const AdUnc2DCtx *ctx);
void ad_unc_2d_work_free(AdUnc2DWork *w);
/* One sample's trials (st, dy: clones of the nominal's, overwritten) from
 * perturbed observations and, with the calibration source, re-drawn
 * cameras. 0 when a calibration fails (the sample is left out). */
int ad_unc_2d_sample(AdTrc *st, AdTrc *dy, AdUnc2DWork *w, const AdUnc2DCtx *ctx,
                     const double *base_uv, unsigned sources, AdRng *rng);

/* The band run's hull points: sample i's hand at the frames used (valid,
 * and among hull_frames) at pts + i × cap, their count n[i] (−1: none
 * kept, the sample failed); the volumes go to peaks (AD_UNC_STRIDE per
 * sample, at 2 NS). */
typedef struct AdUncHulls {
  AdVec3 *pts;
  int *n;
  size_t cap;
  double *peaks;
} AdUncHulls;

/* unc_pool.c: n independent tasks (each run(arg, j) once, writing its
 * own outputs only) on up to n_threads threads, this one among them. */
typedef struct {
  void (*run)(void *arg, int j);
  void *arg;
  int j;
} AdUncTask;
#define AD_UNC_POOL_THREADS 64
void ad_unc_pool_run(const AdUncTask *tasks, int n, int n_threads);

typedef struct {
  const AdAnalysis *nominal;
  const AdTrc *st, *dy;   /* what the samples perturb */
  const AdTrc *dy_base;   /* the smoothed dynamic markers (markers source) */
  const AdUnc2DCtx *two_d; /* NULL for 3D input */
  const double *base_uv;  /* 2D: the markers source's pixel base; NULL = two_d->base_dyn_uv */
  const unsigned char *hull_frames; /* frames for the workspace hull, NULL = all */
  struct AdUncHulls *hulls; /* want_volume: where the samples' hull points are kept for
                              ad_unc_hull_tasks (the volume left NaN); NULL = the volume
                              made in the sample */
  int want_volume;        /* the band's run: its first AD_UNC_HULL_SAMPLES build the hull */
  const double *marker_cut; /* the nominal's 27 marker cut-offs (kinematics order) at which
                               the samples are smoothed with fixed_smoothing
                               (AdSmoothOptions.marker_cutoff_hz); NULL = GCV per sample */
  struct AdRtsLevels *rts_levels; /* the nominal's RTS noise levels (have = 1, only read)
                               the samples take (AdUncOptions.rts_nominal_levels); NULL =
                               chosen per sample */
  struct AdRtsGains *rts_gains; /* with them (rts_nominal_levels 3): the nominal's filter
                               gains, the samples' linear pass (rts_gains.c); NULL = none */
  struct AdRtsGains *const *rts_slots; /* n_rts_slots pilot samples' gains (rts_levels.c):
                               sample i takes slot i % n_rts_slots; NULL = rts_gains */
  int n_rts_slots;
  const double *pron_add;  /* n_frames: the pronation base's offset, added to every
                              sample's refit (pronation_base.c); NULL = none */
  const double *pron_add2; /* the same for the bias estimate's second level (base2) */
  const AdAnalysisOptions *aopt;
  const AdUncOptions *uopt;
  unsigned sources;
  uint64_t stream;       /* added to the seed: one stream family per run */
  double sigma, sigma_s; /* m */
  int i0, i1;            /* samples of this block */
  AdUncSums sums;
  const double *nom_rows; /* the nominal's NS series per valid frame (ad_unc_run_mc) */
  double *peaks;         /* (i1 − i0) × AD_UNC_STRIDE, NaN when the sample failed */
  int n_done, n_failed;
  AdStatus status;       /* AD_ERR_NOMEM only */
} AdUncBlock;

/* Samples whose workspace volume is computed (the first ones of a run;
 * the others' is NaN): the hull was 9 % of a sample's instructions, and
 * 200 samples give the volume's spread to ≈ 5 %. */
#define AD_UNC_HULL_SAMPLES 200

/* The 27 cut-offs of cut (n_markers × 3 of trc, ad_unc_smooth_markers) in
 * the kinematics' order (dynamic marker k, coordinate c at 3k + c); 0 when
 * a marker is missing or has no valid cut-off. */
/* The RTS noise levels of the nominal analysis (rts_levels.c) into lv for
 * rts_nominal_levels 1, 2 or 3 (2: lv->qw allocated here, free it; 3: as 1, and the
 * filter's gains and fits recorded into gains, which may be NULL); 0 when
 * they are not to be used (option off, another path or smoothing, the
 * analysis failed or out of memory). */
int ad_unc_rts_levels(struct AdRtsLevels *lv, const AdTrc *static_trc, const AdTrc *dynamic_trc,
                      size_t n_frames, const AdAnalysisOptions *aopt, int mode,
                      struct AdRtsGains *gains);

/* Pilot samples for the linearised RTS (rts_nominal_levels 3; rts_levels.c):
 * up to AD_UNC_RTS_SLOTS full samples of proto (its rts_levels and
 * rts_gains set), each choosing its own per-frame noise, whose filter
 * gains go into slots (new, sharing proto's fits; free them with
 * ad_rts_gains_free), and per series the ratio of their variance to that
 * of the same draws as linear samples (1 where not measured; at most
 * AD_UNC_RTS_RATIO_MAX either way). Returns how many were recorded (0: none). */
#define AD_UNC_RTS_SLOTS 16
#define AD_UNC_RTS_RATIO_MAX 1.25
int ad_unc_rts_slots(struct AdRtsGains *slots[AD_UNC_RTS_SLOTS], double ratio[NS],
                     const AdUncBlock *proto, int n_threads);

int ad_unc_marker_cutoffs(double out[27], const double *cut, const AdTrc *trc,
                          const AdProtocol *p);

/* A copy of t's names, frames, times and flags (coordinates unset). */
AdTrc *ad_unc_trc_clone(const AdTrc *t);
/* n normal draws into out: those of n ad_rng_gauss(rng) calls in a row, to
 * rounding, and rng left as they leave it (its spare too; mc_draws.c). */
void ad_unc_gauss_fill(double *out, size_t n, AdRng *rng);
/* Box–Muller on n pairs (n % 4 == 0): c[i] = √(−2 ln u1[i]) cos(2π u2[i]),
 * s[i] the same with sin, u1 in (0, 1], u2 in [0, 1) (mc_draws.c). */
void ad_unc_box_muller(double *c, double *s, const double *u1, const double *u2, size_t n);
int ad_unc_sums_alloc(AdUncSums *s, size_t n_frames);
/* Frees and sets the pointers NULL. */
void ad_unc_sums_free(AdUncSums *s);
/* The samples' variance of series k at frame f; NaN below 2 samples. */
double ad_unc_sums_var(const AdUncSums *s, size_t f, int k);
/* Runs n samples of proto.sources on n_threads blocks: their sums into
 * total (allocated here, ad_unc_sums_free), their peaks into peaks
 * (n × AD_UNC_STRIDE, caller's). AD_ERR_NOMEM only. */
AdStatus ad_unc_run_mc(AdUncSums *total, double *peaks, int *n_done, int *n_failed, AdUncBlock proto,
                       int n, int n_threads);

/* Volume of the convex hull of a's valid hand positions (m³) at the
 * frames of `frames` (NULL: all); NaN when there is none (fewer than 4
 * points, all on a plane). */
double ad_unc_workspace_volume(const AdAnalysis *a, const unsigned char *frames);
/* The hull points kept (AdUncBlock.hulls; h->n all −1 on return of
 * _new, NULL when out of memory) made into each sample's volume, one task
 * per sample kept (written to t, at most AD_UNC_HULL_SAMPLES of them;
 * their count returned): the same volume as ad_unc_workspace_volume in
 * the sample gives (unc_series.c). */
AdUncHulls *ad_unc_hulls_new(const AdAnalysis *nominal, const unsigned char *frames,
                             double *peaks);
void ad_unc_hulls_free(AdUncHulls *h);
void ad_unc_hulls_keep(AdUncHulls *h, const AdAnalysis *a, const unsigned char *frames, int i);
int ad_unc_hull_tasks(AdUncTask *t, AdUncHulls *h);

/* The frames whose nominal hand position lies within depth_m of the
 * surface of the nominal hull (n_frames flags, malloc'ed): the only ones
 * that can span a sample's hull when the samples move the hand by much
 * less than depth_m. NULL when there is no hull or out of memory. */
unsigned char *ad_unc_hull_frames(const AdAnalysis *a, double depth_m);

/* The smoothed dynamic markers of t seen by the nominal cameras (2D): the
 * base the pixel noise is added to (ctx->n_dyn_uv doubles, malloc'ed;
 * NULL when out of memory). */
double *ad_unc_project_base(const AdUnc2DCtx *ctx, const AdTrc *t);
/* d = A(base) − nominal per frame and series (n_frames × NS; NaN where
 * either has no value), and (volume not NULL) A(base)'s workspace volume
 * at proto->hull_frames (NaN when it fails). AD_ERR_NOMEM only. */
AdStatus ad_unc_base_shift(double *d, double *volume, const AdUncBlock *proto, const AdTrc *base,
                           size_t nf);
/* lam (NS values in [1/2, 1]): the gain with which the bootstrap shows the
 * smoothing's bias, from lvl1 (the band's samples) with d1 its base shift,
 * and a second level of n2 marker samples of base2 (the markers smoothed
 * twice; none for the RTS base, rts_bias.c). AD_ERR_NOMEM only. */
AdStatus ad_unc_bias_gain(double lam[NS], const AdUncSums *lvl1, const double *d1,
                          AdUncBlock proto, AdTrc *base2, int n2, int n_threads, size_t nf);

/* Draws of the marker noise that measure the data's own noise in the bias
 * estimate (bias_noise.c; pooled over 31 frames, so 8 suffice: 16 gave the
 * same coverage to 0.1 %). */
#define AD_UNC_NOISE_DRAWS 8

/* nv (nf × NS): the variance that the data's own noise puts into the
 * bootstrap's bias estimate b1, per frame and series, from m draws of the
 * marker noise about proto->dy_base smoothed at the fixed cut-offs cut
 * (n_markers × 3, ad_unc_smooth_markers) (bias_noise.c). AD_ERR_NOMEM only. */
AdStatus ad_unc_bias_noise(double *nv, const AdUncBlock *proto, const double *cut, int m,
                           size_t nf);

/* One draw of the marker noise alone for the bias estimates (bias_noise.c,
 * rts_bias.c): dy = base + N(0, σ²) per present coordinate and st the
 * data's static trial (3D input), or from pixels about proto's pixel base
 * (w2, 2D input); the stream is xor'ed with the seed. 0 when a 2D sample
 * fails. */
int ad_unc_noise_draw(AdTrc *st, AdTrc *dy, AdUnc2DWork *w2, const AdUncBlock *proto,
                      const AdTrc *base, uint64_t stream);
/* nv (nf × NS) = the draws' variance per frame and series (sums s1, s2 of
 * cnt draws; NaN below 2) averaged over ±half frames (NaN where none); tmp:
 * nf × NS scratch. */
void ad_unc_pooled_var(double *nv, double *tmp, const double *s1, const double *s2, const int *cnt,
                       size_t nf, int half);

/* Smoothed-noise draws per marker for the linear method's covariance. */
#define AD_UNC_LINEAR_DRAWS 400

/* var (nf × NS): the first-order variance of every series under the
 * markers source of σ = proto->sigma about the data proto->dy, the
 * markers smoothed at the nominal's cut-offs cut (n_markers × 3,
 * ad_unc_smooth_markers) (linear_bands.c); NaN where a step's analysis
 * has no value. AD_ERR_BAD_INPUT for Butterworth smoothing,
 * AD_ERR_DEGENERATE when a step's analysis fails, AD_ERR_NOMEM. */
AdStatus ad_unc_linear_marker_var(double *var, const AdUncBlock *proto, const double *cut,
                                  int n_draws, size_t nf, AdError *err);

/* The pronation step's bootstrap base (pronation_base.c): add1 (n_frames of
 * proto->dy) = the data's refitted pronation smoothed at its own cut-off
 * less the refit of base (the smoothed markers), add2 = that smoothed
 * twice less the refit of base2; NaN where either is missing. 0 (arrays
 * unset) when the kinematics has no pronation step, smoothing is not GCV,
 * an analysis fails or out of memory. */
int ad_unc_pronation_base(double *add1, double *add2, const AdUncBlock *proto, const AdTrc *base,
                          const AdTrc *base2);

/* The RTS kinematics' bootstrap base (model_base.c): base (a copy of the
 * smoothed markers of dy) gets, at every valid frame of nom, the model's 9
 * dynamic markers at the joint angles theta (n_frames × 7; NULL = nom's)
 * in dy's frame. 0 when that fails or the measured markers lie further
 * than 3 σ_m (+ 1 mm) RMS from them (base then partly overwritten: the
 * caller drops it). */
int ad_unc_model_base(AdTrc *base, const AdAnalysis *nom, const double *theta, const AdTrc *dy,
                      const AdAnalysisOptions *aopt, double sigma_m);

/* The RTS bias term's less-smoothed analysis (rts_bias.c): the data's
 * markers drawn towards the model's by this factor, the draws that
 * measure its noise, and the frames either side over which its square is
 * pooled. 0.05 since 2026-12-18 (was 0.15): at 1 mm the sideways reach's
 * T10z1 covered 89.3 % over 64 realisations, its bias at the hold's stop
 * and start (0.022 N·m against a band SD of 0.015, bench-unc-cause) read
 * only in part by the less-smoothed analysis; 0.1, 0.07, 0.05: 89.8, 90.0,
 * 90.1 %, and the other 1 mm conditions keep 91.3 % or more, random 7
 * 97.8 % at most; the price: the 1 mm bands up to 18 % wider, most where
 * they were wide already (README "Uncertainty"). Before (lift at 1 mm, worst
 * component unpooled): 0.3 89.8 %, 0.15 91.3 %. */
#define AD_UNC_RTS_SHRINK 0.05
/* ... from video (ad_unc_run_2d) 0.02: the lift's shoulder flexion T10y1
 * at 1 px covered 89.6 % over 60 realisations, its misses at the lift's
 * stop at and start from its top (2.0–2.5 s 68 %, 3.5–4.0 s 74 %; 89–98 %
 * elsewhere), a bias the less-smoothed analysis reads only in part; 0.02:
 * 90.4 % (those two phases 71 and 77 %, the band SD of T10y1 about 9 %
 * wider), all 21 lift components 90.4–97.1 %, random 7's list 93.3–97.9 %
 * (93.1–98.0 % with 0.05); README "Uncertainty". */
#define AD_UNC_RTS_SHRINK_2D 0.02
/* ... and the noise left in the shrunken markers at most 0.15 mm: above
 * 3 mm of marker noise the shrink is 0.15 mm / σ, so the less-smoothed
 * analysis' cut-offs stay as high as at 3 mm (with a shrink of 0.15, from
 * 1 mm: lift and reach at 3 mm, worst / median: 87.6 / 89.5 → 88.0 / 90.2 %
 * and 85.4 / 87.2 → 86.9 / 89.2 %; a noise left of 0.08 or 0.05 mm no
 * better: README "Uncertainty"). */
#define AD_UNC_RTS_LEFT_M 0.15e-3
#define AD_UNC_RTS_DRAWS 8
/* ... and its square pooled over ±0.75 s (45 frames at 60 Hz; was ±10
 * frames): the term is right on average but scatters between noise
 * realisations as much as it is large (lift at 3 mm, T10y1: 0.074 ± 0.049
 * against a true smoothing bias of 0.052 N·m, bench-unc-bias), and
 * the wider pooling takes some of that scatter out (± 0.041). Over 64
 * realisations the lift, reach and sideways reach at 3 mm then cover
 * 91.2, 90.9 and 91.0 % worst (before 89.0, 90.3, 88.0; README
 * "Uncertainty"; ±0.5 s and ±1 s measured too). */
#define AD_UNC_RTS_HALF_S 0.75

/* b2 (nf × NS): the RTS kinematics' smoothing-bias term (rts_bias.c): the
 * squared difference of a less-smoothed analysis of the data (its markers
 * drawn towards base, the model's markers at the nominal pose) and the
 * nominal, pooled over ±AD_UNC_RTS_HALF_S, less the variance the
 * marker noise puts into it (AD_UNC_RTS_DRAWS draws about base), at least
 * 0; 0 everywhere when the analysis or all but one draw fail. AD_ERR_NOMEM
 * only. */
AdStatus ad_unc_rts_bias(double *b2, const AdUncBlock *proto, const AdTrc *base, size_t nf);
/* The same in parts, so that its 1 + AD_UNC_RTS_DRAWS analyses share a
 * pool with other tasks (unc_pool.c): begin (AD_ERR_NOMEM only), the
 * tasks (written to t, their count returned), then end (b2 as above;
 * frees rb's buffers; call it whenever begin succeeded). */
typedef struct {
  const AdUncBlock *proto;
  const AdTrc *base;
  size_t nf;
  double c, *dall, *dd;
  int have, ok[AD_UNC_RTS_DRAWS];
  AdStatus status[AD_UNC_RTS_DRAWS + 1];
} AdUncRtsBias;
AdStatus ad_unc_rts_bias_begin(AdUncRtsBias *rb, const AdUncBlock *proto, const AdTrc *base,
                               size_t nf);
int ad_unc_rts_bias_tasks(AdUncTask *t, AdUncRtsBias *rb);
AdStatus ad_unc_rts_bias_end(double *b2, AdUncRtsBias *rb);

/* unc_fixed.c: the RTS levels' analysis (ad_unc_rts_levels) started on
 * a thread of its own (n_threads ≥ 2; else run by the join), and its
 * result (ad_unc_rts_levels' return) when joined; join once or more
 * before lv or gains are read or freed. */
typedef struct {
  struct AdRtsLevels *lv;
  const AdTrc *st, *dy;
  size_t nf;
  AdAnalysisOptions aopt;
  int mode;
  struct AdRtsGains *gains;
  int ok, started, joined;
  thrd_t th;
} AdUncLevelsJob;
void ad_unc_levels_start(AdUncLevelsJob *j, struct AdRtsLevels *lv, const AdTrc *st,
                         const AdTrc *dy, size_t nf, const AdAnalysisOptions *aopt, int mode,
                         struct AdRtsGains *gains, int n_threads);
int ad_unc_levels_join(AdUncLevelsJob *j);
/* The terms after the band's samples, as one pool of tasks on
 * proto->uopt->n_threads threads: d1 and the base's workspace volume
 * base_volume (ad_unc_base_shift; d1 NULL: not made, base_volume left
 * as it is), rb2 (ad_unc_rts_bias; NULL: not made) and the hulls' volumes
 * (hulls NULL: none). AD_ERR_NOMEM only. */
AdStatus ad_unc_fixed_terms(double *d1, double *base_volume, double *rb2, AdUncHulls *hulls,
                            const AdUncBlock *proto, const AdTrc *base, size_t nf);

/* unc_options.c: z of the two-sided band of coverage level (Φ(z) =
 * (1 + level) / 2); σ_s, the pooled scatter of the static trial's protocol
 * markers about their means (0 below 3 frames); the options' check
 * (AD_ERR_BAD_INPUT naming what is wrong; two_d: 2D input). */
double ad_unc_band_z(double level);
double ad_unc_static_scatter(const AdTrc *t, const AdProtocol *p);
AdStatus ad_unc_check_options(const AdUncOptions *u, int two_d, AdError *err);

/* What the peak bands take from the per-frame bands (peak_bands.c): with
 * the markers source, d1 = A(base) − nominal per frame and series (nf ×
 * NS, the bootstrap world's truth), fbias the smoothing-bias variance that
 * the per-frame band adds to its spread (nf × NS; read where r->sd is
 * finite), sums the band's samples (their deviations from the nominal),
 * base_volume A(base)'s workspace volume (m³); NULL / NaN without (no
 * bias correction). */
typedef struct {
  const double *d1, *fbias;
  const AdUncSums *sums;
  double base_volume;
} AdUncPeakTerms;

/* peak_bands.c: r's peak and workspace-volume bands from the band run's
 * records peaks (AD_UNC_STRIDE per sample) at z, each series' peaks'
 * spread scaled by ratio[k] (linearised samples' variance ratio,
 * rts_levels.c; NULL: 1; the volume's is not scaled), bias-corrected with
 * pt (above). */
void ad_unc_peak_bands(AdUncResult *r, const AdAnalysis *nominal, const double *peaks,
                       const double *ratio, const AdUncOptions *uopt,
                       const unsigned char *hull_frames, const AdUncPeakTerms *pt, double z);
/* unc_summary.c: r's sensitivity table
 * from n_sens samples of each of proto's sources alone (the markers' spread
 * scaled by ratio as the bands' when they run linearised; none below 2;
 * AD_ERR_NOMEM only). */
AdStatus ad_unc_sensitivity(AdUncResult *r, AdUncBlock proto, double *peaks, int n_sens,
                            const double *ratio, AdError *err);

/* ad_unc_run, and ad_unc_run_2d with ctx (ad_unc_run_2d fills it). */
AdStatus ad_unc_run_impl(AdUncResult **out, const AdAnalysis *nominal, const AdTrc *static_trc,
                         const AdTrc *dynamic_trc, const AdAnalysisOptions *aopt,
                         const AdUncOptions *uopt, AdUnc2DCtx *ctx, AdError *err);

#endif
