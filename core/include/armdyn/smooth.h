/* smooth.h — smoothing and differentiation of sampled trajectories.
 *
 * Pipeline position: after 3D reconstruction (marker coordinates) or after
 * the per-frame joint-angle fit (angles), before segment poses and inverse
 * dynamics. One signal at a time: a scalar sampled at a constant rate, with
 * some samples possibly missing (gaps).
 *
 * Smoothers:
 *  - cubic smoothing spline in Reinsch's form (Green & Silverman 1994), or
 *    the quintic one (Woltring 1986) in a B-spline basis, the smoothing
 *    parameter chosen by generalised cross-validation (Craven & Wahba 1979)
 *    with the O(n) band-inverse trace of Hutchinson & de Hoog (1985) — the
 *    local minimum of the GCV score on a grid of 20 α reached downhill
 *    from a 4 Hz cut-off (smooth.c) —, or derived from a cut-off frequency;
 *  - 4th-order zero-lag Butterworth low-pass (2nd order, forward and
 *    backward, Winter 2009), cut-off corrected by 0.802, ends padded.
 *
 * Cut-off convention (every smoother): the frequency where the gain of the
 * whole smoother is 1/√2 (−3 dB). For the spline of order 2M the gain is
 * H(f) = 1/(1 + α T (2πf)^(2M)) (T the sample interval, α the weight of
 * ∫(g⁽ᴹ⁾)² against the unweighted residual sum of squares), so
 * α = (√2 − 1) / (T (2π fc)^(2M)) (REFERENCE §2, −3 dB form); for the
 * cubic (M = 2) α = (√2 − 1) / (T (2π fc)⁴).
 *
 * Gaps: runs of at most max_gap_frames missing samples between present
 * samples are filled by the smoother itself (the spline is fitted on the
 * present samples only and evaluated in the gap; the Butterworth path first
 * interpolates the gap with a natural cubic spline). Longer gaps split the
 * signal into independent runs: their frames are excluded (valid = 0), and
 * nothing is invented across them. Missing samples before the first or
 * after the last present sample are excluded too.
 *
 * Thread-safety: an AdSmoother is a per-thread workspace; the functions
 * keep no state elsewhere.
 */
#ifndef ARMDYN_SMOOTH_H
#define ARMDYN_SMOOTH_H

#include <stddef.h>

#include "armdyn/status.h"

typedef enum {
  AD_SMOOTH_SPLINE_GCV = 0, /* spline, smoothing chosen by GCV (the default) */
  AD_SMOOTH_SPLINE_CUTOFF,  /* spline, smoothing from cutoff_hz */
  AD_SMOOTH_BUTTERWORTH     /* 4th-order zero-lag Butterworth at cutoff_hz */
} AdSmoothMethod;

typedef struct AdSmoother AdSmoother;

typedef struct {
  AdSmoothMethod method;
  int spline_m;       /* spline half-order: 2 cubic (Reinsch form), 3 quintic
                         (Woltring's choice for accelerations; B-spline form) */
  double cutoff_hz;   /* Hz, −3 dB cut-off for SPLINE_CUTOFF and BUTTERWORTH;
                         must be > 0 and below 0.4 × the sample rate */
  int max_gap_frames; /* longest run of missing samples that is filled, frames (≥ 0) */
  int min_run_frames; /* runs of present samples shorter than this are excluded (≥ 4) */
  AdSmoother *workspace; /* NULL (the default), or a workspace of the caller's
                            (not owned) that the kinematics (kinematics.h)
                            smooth the markers in instead of one of their own,
                            when it holds the trial: a caller analysing many
                            trials of one length (the Monte Carlo's samples)
                            then re-uses what does not depend on the data (the
                            knots' basis, the GCV grid's band factors and
                            traces). The results are the same to the bit. One
                            thread at a time. */
  const double *marker_cutoff_hz; /* NULL (the default), or the 27 cut-offs
                            (Hz, −3 dB) of the 9 dynamic markers' coordinates
                            (marker k, coordinate c at 3k + c) at which the
                            kinematics (kinematics.h) smooth them instead of
                            choosing each by GCV: the Monte Carlo's samples
                            keep the nominal analysis's choice (uncertainty.h).
                            Read by the kinematics only; ad_smooth and
                            ad_smooth_many ignore it. */
  struct AdPronationProbe *pronation_probe; /* NULL (the default), or what the
                            consistent kinematics' pronation step records and
                            takes (kinematics.h): the first-order bands'
                            (uncertainty.h) view into it. Read by the
                            consistent kinematics only. */
  struct AdRtsLevels *rts_levels; /* NULL (the default), or the RTS kinematics'
                            noise levels (kinematics.h, AdRtsLevels): with
                            have = 0 the RTS kinematics records its choice in
                            it, with have = 1 it takes them instead of its
                            likelihood search (the Monte Carlo's samples,
                            uncertainty.h rts_nominal_levels). Read by the
                            RTS kinematics only, with GCV smoothing only. */
  struct AdRtsGains *rts_gains; /* NULL (the default), or the RTS filter's gains
                            (kinematics.h, AdRtsGains) beside rts_levels:
                            recorded with them, or taken (the linear pass
                            only) when they are given with their qw. */
} AdSmoothOptions;

/* GCV quintic spline, cut-off 15 Hz for the fixed methods (the paper's
 * value), gaps up to 10 frames filled, runs shorter than 8 frames excluded. */
AdSmoothOptions ad_smooth_default_options(void);

/* What a call did. For GCV, cutoff_hz is the effective cut-off the chosen
 * α corresponds to (of the longest run when there are several). */
typedef struct {
  double cutoff_hz;  /* Hz, −3 dB, effective (GCV) or as requested */
  double alpha;      /* spline smoothing weight α, s^(2M−1) (so that α∫(g⁽ᴹ⁾)²
                        has the unit² of the residuals), 0 for the Butterworth */
  double dof;        /* spline: equivalent degrees of freedom tr(A) of the
                        longest run (GCV: interpolated from the grid points
                        around the chosen α, within 1 %); Butterworth: 0 */
  int n_runs;        /* runs of present samples that were smoothed */
  int n_filled;      /* missing frames filled across short gaps */
  int n_excluded;    /* frames left invalid (long gaps, ends, short runs) */
} AdSmoothReport;

/* A workspace for signals of up to n_max samples (n_max ≥ 4). NULL when
 * out of memory. Free with ad_smoother_free (NULL accepted).
 * ad_smoother_capacity: its n_max. */
AdSmoother *ad_smoother_new(size_t n_max);
void ad_smoother_free(AdSmoother *w);
size_t ad_smoother_capacity(const AdSmoother *w);

/* Smooths the signal y (n samples at rate_hz, any unit u) and
 * differentiates it.
 *   present: n flags (1 = sample measured, 0 = missing) or NULL for all
 *            present; a present sample must be finite.
 *   s, sd, sdd: n values each (u, u/s, u/s²); sd and sdd may be NULL.
 *   valid: n flags or NULL; 1 where the outputs are estimates, 0 where the
 *          frame is excluded — there s, sd, sdd are NaN (never plausible
 *          numbers), so check valid.
 *   rep: may be NULL.
 * Statuses: AD_ERR_BAD_INPUT (non-finite present sample — err->frame names
 * it —, bad options or rate, n > n_max), AD_ERR_DEGENERATE (no run long
 * enough to smooth), AD_ERR_SINGULAR (a factorisation failed). */
AdStatus ad_smooth(AdSmoother *w, const AdSmoothOptions *opt, double rate_hz, size_t n,
                   const double *y, const unsigned char *present, double *s, double *sd,
                   double *sdd, unsigned char *valid, AdSmoothReport *rep, AdError *err);

/* The runs ad_smooth cuts a signal into (the one place they are cut; the
 * RTS path counts its bridged samples with it): the run that starts at the
 * first present sample at or after frame f, gaps of at most max_gap_frames
 * bridged; present[k * stride] flags frame k (NULL: all present). Returns 0
 * when no present sample is left, else 1 with the run's first and last
 * present frame and its number of present samples. A run is smoothed (its
 * missing samples filled) when ad_smooth_run_kept. */
int ad_smooth_next_run(const unsigned char *present, size_t stride, size_t n, size_t f,
                       int max_gap_frames, size_t *first, size_t *last, size_t *n_present);
static inline int ad_smooth_run_kept(const AdSmoothOptions *opt, size_t first, size_t last,
                                     size_t n_present)
{
  return last - first + 1 >= (size_t)opt->min_run_frames && n_present >= 4;
}

/* Several signals sampled alike — the same present flags, e.g. the three
 * coordinates of a marker or the 7 joint angles — in one call: y, s, sd,
 * sdd are n_sig × n row-major (signal-major), present and valid n flags
 * shared by all signals, rep NULL or n_sig reports. Same statuses as
 * ad_smooth (err->frame names a non-finite sample). For the splines the
 * band factorisations and traces, which depend on the knots and α only,
 * are computed once for all signals. Each signal gets its own GCV choice. */
AdStatus ad_smooth_many(AdSmoother *w, const AdSmoothOptions *opt, double rate_hz, size_t n,
                        size_t n_sig, const double *y, const unsigned char *present, double *s,
                        double *sd, double *sdd, unsigned char *valid, AdSmoothReport *rep,
                        AdError *err);

/* ad_smooth_many with the spline's weight of each signal fixed by its own
 * cut-off, cutoff_hz[sig] (n_sig values, Hz, −3 dB; each above 0 and below
 * 0.4 × the rate), instead of GCV's choice or opt->cutoff_hz: the method
 * must be a spline (SPLINE_GCV or SPLINE_CUTOFF). No GCV search, so the
 * cost is one band factorisation and solve per signal; the reports' dof
 * is NaN (no trace is computed). Same statuses. */
AdStatus ad_smooth_many_at(AdSmoother *w, const AdSmoothOptions *opt, const double *cutoff_hz,
                           double rate_hz, size_t n, size_t n_sig, const double *y,
                           const unsigned char *present, double *s, double *sd, double *sdd,
                           unsigned char *valid, AdSmoothReport *rep, AdError *err);

/* The α of the spline of order 2m (m = 2 cubic, 3 quintic) for a −3 dB
 * cut-off fc_hz at sample interval dt_s, and back: the gain is
 * 1/(1 + α T (2πf)^(2m)), so α = (√2 − 1) / (T (2π fc)^(2m)). */
double ad_spline_alpha_from_cutoff(int m, double fc_hz, double dt_s);
double ad_spline_cutoff_from_alpha(int m, double alpha, double dt_s);

/* Reinsch cubic smoothing spline on knots t (n ≥ 3, strictly increasing, s)
 * with data y: minimises Σ (y_i − g(t_i))² + α ∫ g''² (α ≥ 0; α = 0 is the
 * natural interpolating spline). Outputs g (n knot values) and gam (n
 * second derivatives at the knots, gam[0] = gam[n−1] = 0). When trace is
 * non-NULL it receives tr(I − A), A the hat matrix (Hutchinson–de Hoog,
 * O(n)). Uses w's buffers (n ≤ n_max). AD_ERR_SINGULAR if the band
 * Cholesky fails. */
AdStatus ad_spline_fit(AdSmoother *w, size_t n, const double *t, const double *y, double alpha,
                       double *g, double *gam, double *trace);

/* General-order natural smoothing spline of order 2m (m = 2 cubic, m = 3
 * quintic) on the same data: minimises Σ (y_i − s(t_i))² + α ∫ (s⁽ᵐ⁾)², in
 * a B-spline basis of degree 2m − 1 with knots at the data (the minimiser
 * is the natural spline, which that space contains). g receives the n
 * fitted values, trace (may be NULL) tr(I − A). The fit stays in w until
 * the next fit: ad_spline_eval_bspline evaluates it. n ≥ m + 1, α > 0
 * (α = 0 leaves the basis underdetermined: AD_ERR_SINGULAR).
 * AD_ERR_SINGULAR if the band Cholesky fails. */
AdStatus ad_spline_fit_bspline(AdSmoother *w, int m, size_t n, const double *t, const double *y,
                               double alpha, double *g, double *trace);

/* Value, first and second derivative at x (t0 ≤ x ≤ t_{n−1}) of the last
 * ad_spline_fit_bspline fit held in w. d and dd may be NULL. */
void ad_spline_eval_bspline(const AdSmoother *w, double x, double *v, double *d, double *dd);

/* Value, first and second derivative at x of the spline (t, g, gam) of
 * ad_spline_fit; x outside [t0, t_{n−1}] is extrapolated linearly, as a
 * natural spline is. d and dd may be NULL. */
void ad_spline_eval(size_t n, const double *t, const double *g, const double *gam, double x,
                    double *v, double *d, double *dd);

/* 4th-order zero-lag Butterworth low-pass of x (n ≥ 2 samples at rate_hz)
 * into y (n), −3 dB at fc_hz (0 < fc_hz < 0.4 rate_hz): the 2nd-order
 * section designed at fc/0.802 runs forward and backward over x padded at
 * each end by pad samples reflected through the end value. yd, ydd (may
 * be NULL) receive the central-difference derivatives of the filtered
 * signal (u/s, u/s²), computed on the padded signal so the ends are
 * central differences too. Uses w's buffers (n + 2·pad ≤ 3 n_max).
 * AD_ERR_BAD_INPUT for a bad cut-off. */
AdStatus ad_butterworth(AdSmoother *w, size_t n, const double *x, double rate_hz, double fc_hz,
                        double *y, double *yd, double *ydd);

#endif
