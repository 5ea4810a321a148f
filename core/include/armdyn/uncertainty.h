/* uncertainty.h — 95 % bands on every torque, clinical moment, joint angle
 * and the hand speed of an analysis, by Monte Carlo over the measurement's
 * sources of error, and which source dominates each result (issue 16).
 *
 * Pipeline position: after the analysis (analysis.h), which it repeats on
 * perturbed inputs. Sources (AD_UNC_*):
 *  - markers: Gaussian noise of standard deviation σ on every coordinate of
 *    the dynamic markers, independent between frames and coordinates. σ is
 *    given (`--marker-noise`) or estimated from the data: each dynamic
 *    marker coordinate is smoothed as the analysis smooths it and σ² =
 *    Σ (y − ŷ)² / Σ tr(I − A), pooled over the 27 signals (and the
 *    shoulder marker's when the dynamic trial follows it; the residual
 *    variance estimate of a linear smoother, Green & Silverman 1994 §3.4;
 *    tr A = the smoother's equivalent degrees of freedom, smooth.h). The
 *    Butterworth filter reports no degrees of freedom (tr A taken as 0),
 *    so there σ is underestimated (1.86 against 2.26 mm on synth's lift).
 *  - static: the same noise on every static-trial frame, σ_s from the
 *    static trial's own frame-to-frame scatter (pooled SD of every marker
 *    coordinate about its mean; the dynamic σ when the static trial has
 *    fewer than 3 frames): the error of the joint centres, axes, α and
 *    segment lengths that the static trial measures.
 *  - anthropometry: segment mass, CoM position and radius of gyration drawn
 *    within the spread of the published tables (anthro_spread.h).
 *  - calibration: the DLT parameters' covariance; needs 2D observations,
 *    so it is not available for 3D (TRC) input (ad_unc_run refuses it).
 *
 * With 2D input (ad_unc_run_2d: the cameras' observations and their
 * calibration) the marker and static sources are digitisation noise in
 * pixels, per camera, added to the observations before reconstruction
 * (σ_px given, by default the calibration's per-coordinate residual
 * σ_cal); the calibration source re-draws each camera's DLT from its fit
 * (a parametric bootstrap of the calibration: the control points'
 * reprojections through the calibrated camera plus N(0, σ_cal²), σ_cal² =
 * Σ residual² / (2 n − p) of its fit, calibrated again), which carries the
 * parameters' covariance to first order and beyond.
 *
 * Every sample i uses its own random stream (seed, i), so the bands are
 * reproducible from the seed, and identical for the same thread count.
 *
 * Marker samples are a parametric bootstrap: noise is added to the
 * smoothed markers (not to the measured ones, which already carry it), so
 * each sample is smoothed as the data were; with the RTS kinematics
 * (AD_KIN_RTS, which smooths joint coordinates, not markers) to the
 * model's markers at the nominal's pose (core/src/uncertainty/model_base.c). Band of a series at a frame:
 * the nominal value ± z·e, centred on the nominal analysis (the estimate
 * reported), z = 1.96 for 95 %, e² = s² + max(b² − s²/n, 0): s the
 * samples' standard deviation there, b their mean shift from the nominal
 * (what one more smoothing does to a signal as curved as the data's: the
 * smoothing bias a spread cannot show), n the samples; likewise for the
 * peaks (largest and smallest value of each series over the valid frames)
 * and the workspace volume (the hand path's convex hull). Sensitivity:
 * each source alone in a smaller Monte Carlo run; its share of a series
 * is its variance summed over the frames over the sum of all sources'
 * (the sources are independent, so variances add).
 *
 * Series order (AD_UNC_N_SERIES = 22): the 7 torques of eq. 27 (N·m), the
 * 7 clinical moments (joint_moments.h order, N·m), the 7 joint angles
 * (rad), the hand speed (m/s).
 */
#ifndef ARMDYN_UNCERTAINTY_H
#define ARMDYN_UNCERTAINTY_H

#include <stddef.h>
#include <stdint.h>

#include "armdyn/analysis.h"
#include "armdyn/anthro_spread.h"
#include "armdyn/controls.h"
#include "armdyn/dlt.h"

enum {
  AD_UNC_MARKERS = 1u << 0,
  AD_UNC_CALIBRATION = 1u << 1,
  AD_UNC_STATIC = 1u << 2,
  AD_UNC_ANTHROPOMETRY = 1u << 3
};
#define AD_UNC_N_SOURCES 4
#define AD_UNC_MAX_CAMS 8 /* cameras of 2D input (ad_unc_run_2d) */
#define AD_UNC_N_SERIES 22
#define AD_UNC_SERIES_TORQUE 0
#define AD_UNC_SERIES_MOMENT 7
#define AD_UNC_SERIES_ANGLE 14
#define AD_UNC_SERIES_HAND_SPEED 21

/* "markers", "calibration", "static", "anthropometry" (source index 0 … 3,
 * bit 1 << index); NULL otherwise. */
const char *ad_unc_source_name(int index);
/* Parses a comma-separated list of those names into bits;
 * AD_ERR_BAD_INPUT naming an unknown one. */
AdStatus ad_unc_sources_parse(const char *list, unsigned *bits, AdError *err);

/* Series k (0 … 21) of analysis a at frame f; NaN where invalid. */
double ad_unc_series_value(const AdAnalysis *a, size_t f, int k);

/* AdUncOptions.method: how the markers source's spread is found. */
typedef enum {
  AD_UNC_METHOD_MC = 0,   /* Monte Carlo: n_samples perturbed analyses (the default) */
  AD_UNC_METHOD_LINEAR,   /* first order (linear_bands.c): 168 analyses with a small step on
                             each marker coordinate and on the pronation step's per-frame
                             signal (consistent.c step 4), and draws of the linearised
                             model's noise (no analysis); the smoothing's bias, the peaks and
                             the other sources from a Monte Carlo run of min(n_samples,
                             AD_UNC_LINEAR_MC) samples. 3D input and spline smoothing only
                             (AD_ERR_BAD_INPUT otherwise). About 2× cheaper than 1000
                             samples; measured (README "Uncertainty", core-unc-coverage
                             linear, pooled over 32 realisations) within 90–98 % on 54 of
                             56 virtual-lab components against Monte Carlo's 55, so not
                             the default */
  AD_UNC_METHOD_AUTO      /* LINEAR where it applies (3D input, the markers source, spline
                             smoothing, the consistent or raw kinematics) and n_samples ≥
                             AD_UNC_LINEAR_FROM (below that the samples cost less than its
                             steps), MC otherwise */
} AdUncMethod;
#define AD_UNC_LINEAR_FROM 500
#define AD_UNC_LINEAR_MC 50

typedef struct {
  int n_samples;           /* Monte Carlo samples, ≥ 2 */
  uint64_t seed;
  unsigned sources;        /* AD_UNC_* bits */
  double marker_noise_m;   /* σ per coordinate of the dynamic markers, m; 0 = estimate */
  double static_noise_m;   /* σ_s per coordinate and static frame, m; 0 = estimate */
  AdAnthroSpread spread;   /* default ad_anthro_spread_default() */
  int n_threads;           /* ≥ 1; default 2 */
  int sensitivity_samples; /* samples per source for the sensitivity table; 0 = none */
  double level;            /* band's coverage, default 0.95 */
  int fixed_smoothing;     /* 0 (default): each sample chooses its marker smoothing by GCV,
                              as the analysis does; 1: the samples smooth each marker
                              coordinate at the nominal's GCV cut-off (no search: 9 % fewer
                              instructions per sample), which leaves out the spread of the
                              GCV choice: measured, the bands then cover the true torque in
                              only 88–90 % of the frames for 4 of 56 virtual-lab components
                              (README "Uncertainty"), so it is not calibrated; where a
                              dynamic marker has no cut-off the samples use GCV */
  AdUncMethod method;      /* AD_UNC_METHOD_MC (default), _LINEAR or _AUTO */
  int rts_nominal_levels;  /* RTS kinematics, 3D input only: 0: each sample chooses its noise
                              levels by likelihood, as the analysis does; 1 (the default
                              2026-12-17 to 18): the samples take the nominal's per-coordinate
                              levels (AdRtsLevels) and work out their per-frame noise, coverage
                              as with 0; 2: also the nominal's per-frame noise, which
                              under-covers the lift at 1 mm (88.9 %; README "Uncertainty", the
                              measurement); 3 (the default): linearised samples (about half
                              the instructions) — each sample's per-frame fits by the chord
                              from the nominal's, and the filter's linear recursion only, on
                              the gains of the nominal's levels with the per-frame noise of
                              one of 16 pilot samples in turn (core/src/kinematics/
                              rts_gains.c), their variance scaled per series by the pilots'
                              whole ÷ linear ratio (rts_levels.c); where a sample's frames or
                              markers differ from the nominal's, or its fit does not settle,
                              or the trial is over 6000 frames, whole samples as 1 */
} AdUncOptions;

AdUncOptions ad_unc_default_options(void);

typedef struct {
  double value, lo, hi;    /* nominal and its band; NaN when unknown */
} AdUncScalar;

typedef struct {
  size_t n_frames;
  int n_samples;               /* samples that ran to the end */
  int n_failed;                /* samples whose analysis failed (left out) */
  AdUncMethod method;          /* what ran: AD_UNC_METHOD_MC or AD_UNC_METHOD_LINEAR (then
                                  n_samples counts its Monte Carlo run's samples) */
  unsigned sources;            /* what was propagated */
  double marker_noise_m;       /* σ used, m */
  int marker_noise_estimated;  /* 1 when σ came from the data */
  double static_noise_m;       /* σ_s used, m */
  double fit_residual_m;       /* RMS segment-fit residual of the nominal analysis, m */
  size_t n_cams;               /* 2D input: cameras; 0 for 3D input */
  double sigma_px[AD_UNC_MAX_CAMS];       /* 2D: digitisation noise used, px */
  double calib_sigma_px[AD_UNC_MAX_CAMS]; /* 2D: calibration fit's residual σ_cal, px */
  double *lo, *hi, *sd;        /* n_frames × 22, row-major; NaN where the nominal frame is
                                  invalid or fewer than 2 samples had it */
  AdUncScalar peak_max[AD_UNC_N_SERIES]; /* largest value over the valid frames */
  AdUncScalar peak_min[AD_UNC_N_SERIES]; /* smallest */
  AdUncScalar workspace_volume;  /* m³: convex hull of the valid hand positions (workspace.h) */
  double share[AD_UNC_N_SOURCES][AD_UNC_N_SERIES]; /* variance share, NaN when not run */
  int dominant[AD_UNC_N_SERIES];  /* source index with the largest share, −1 unknown */
} AdUncResult;

void ad_unc_free(AdUncResult *r);

/* σ of the dynamic markers from the data (see above), m. AD_ERR_BAD_INPUT
 * naming a protocol marker missing from trc, AD_ERR_DEGENERATE when
 * nothing could be smoothed. */
AdStatus ad_unc_estimate_marker_noise(double *sigma_m, const AdTrc *dynamic_trc,
                                      const AdProtocol *p, const AdSmoothOptions *smooth,
                                      AdError *err);

/* Runs the Monte Carlo around `nominal` (ad_analysis_run of the same
 * inputs and options). AD_ERR_BAD_INPUT for bad options or the
 * calibration source with 3D input; AD_ERR_DEGENERATE when fewer than 2
 * samples ran; AD_ERR_NOMEM. */
AdStatus ad_unc_run(AdUncResult **out, const AdAnalysis *nominal, const AdTrc *static_trc,
                    const AdTrc *dynamic_trc, const AdAnalysisOptions *aopt,
                    const AdUncOptions *uopt, AdError *err);

/* 2D input of ad_unc_run_2d (below). */
typedef struct {
  size_t n_cams;
  AdDltCamera cams[AD_UNC_MAX_CAMS];  /* the calibration the nominal analysis used */
  const AdVec3 *ctrl_X[AD_UNC_MAX_CAMS];  /* each camera's control points (m, lab), */
  const double *ctrl_uv[AD_UNC_MAX_CAMS]; /* their clicks (n_ctrl × 2 px, NaN: unused) */
  size_t n_ctrl[AD_UNC_MAX_CAMS];
  AdDltOptions dlt_options;           /* as the calibration was solved */
  double sigma_px[AD_UNC_MAX_CAMS];   /* digitisation noise per coordinate, px; 0 = σ_cal */
  const double *static_uv;   /* static trial: frames × 16 markers × n_cams × 2 (ad_recon_trial) */
  const double *dynamic_uv;  /* dynamic trial: frames × 9 markers × n_cams × 2 */
} AdUnc2D;

/* As ad_unc_run for an analysis whose trials static_trc and dynamic_trc
 * were reconstructed (ad_recon_trial, default options) from in's
 * observations with in's cameras; every source is available.
 * AD_ERR_BAD_INPUT for fewer than 2 or more than AD_UNC_MAX_CAMS cameras
 * or a camera with fewer than 6 control points. */
AdStatus ad_unc_run_2d(AdUncResult **out, const AdAnalysis *nominal, const AdTrc *static_trc,
                       const AdTrc *dynamic_trc, const AdUnc2D *in,
                       const AdAnalysisOptions *aopt, const AdUncOptions *uopt,
                       AdError *err);

/* Band of one evaluated car control's demand / capacity (control_band.c).
 * Capacity: the trial's peak clinical moment in the demand's direction
 * (peak_max of series 7 + k, or −peak_min for a negative demand); its sd =
 * (hi − lo) / 2z of that peak's band, relative to the capacity used.
 * Demand: when r propagated the anthropometric source, n_draws seeded
 * draws of the segment parameters (ad_anthro_perturb_draw/apply on a copy
 * of m's bodies; lengths and axes kept, so d's posture holds) re-evaluate
 * the control's static demand at d's posture (ad_control_static_demand with
 * ad_control_hand_load), sd / |demand| over them; 0 otherwise. The static
 * trial's lengths in the demand are not varied here. Combined in log
 * space as independent (relative sds in quadrature; where a heavier arm
 * raises both the demand and the measured peaks this overstates the
 * spread: conservative): band r·exp(±z·s). The upper end is ∞ when the
 * capacity's lower end is below opt->min_demand_Nm; NaN where the ratio
 * is NaN or the peak's band is unknown. The limiting ratio's band is that
 * of the nominal's limiting joint. */
#define AD_CONTROL_BAND_DRAWS 256
typedef struct {
  AdUncScalar ratio[AD_N_MOMENTS];      /* capacity_ratio[k] and its band */
  AdUncScalar limiting;                 /* limiting_ratio and its band */
  double capacity_rel_sd[AD_N_MOMENTS]; /* sd / capacity; NaN unknown */
  double demand_rel_sd[AD_N_MOMENTS];   /* sd / |demand|; 0 when not propagated */
  int n_draws;                          /* draws behind demand_rel_sd (0: none) */
} AdControlBand;

/* d: ad_control_evaluate of control c with model m, options opt and a
 * capacity; r: the trial's uncertainty run; uopt: its options (level,
 * seed, spread); n_draws ≥ 2 when r->sources has AD_UNC_ANTHROPOMETRY.
 * AD_ERR_BAD_INPUT for too few draws, or when fewer than 2 draws gave a
 * demand. Thread-safe. */
AdStatus ad_control_band(AdControlBand *out, const AdControlDemand *d, const AdModel *m,
                         const AdControl *c, const AdControlOptions *opt,
                         const AdUncResult *r, const AdUncOptions *uopt, int n_draws,
                         AdError *err);

#endif
