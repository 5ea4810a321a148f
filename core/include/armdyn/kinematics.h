/* kinematics.h — from the dynamic markers of a trial to the generalised
 * coordinates q, q̇, q̈ of eq. 30: the paper's direct path ("raw"), the
 * constraint-consistent path, the joint-space Kalman / RTS smoother (the
 * default since issue 9) or the older angle-smoothing path.
 *
 * Pipeline position: after the static trial (protocol.h) and the model
 * (model.h), before inverse dynamics. The marker trial is the dynamic TRC
 * file's 9 dynamic markers in the analysis frame (protocol.h).
 *
 * Raw path (paper §3): each marker coordinate is smoothed and
 * differentiated (smooth.h); per frame each segment's pose is the rigid fit
 * (pose.h) of its smoothed markers to their static positions, its angular
 * velocity and acceleration come from the markers' velocities and
 * accelerations (the momentum analogy, REFERENCE §3: with r_k = b_k − b̄
 * and I_m = Σ (|r_k|² I − r_k r_kᵀ), ω = I_m⁻¹ Σ r_k × (v_k − v̄),
 * ω̇ = I_m⁻¹ Σ r_k × (a_k − ā − ω × (ω × r_k))), then q = (CoM, e) with
 * e kept on one sign from frame to frame, ė = ½ Gᵀ ω', ë = ½ Gᵀ ω̇' −
 * ¼ |ω'|² e (euler.h). Nothing forces Ψ(q) = 0.
 *
 * Consistent path (the default until 2026-12-17; beyond the paper, DESIGN §3a): the marker
 * coordinates are smoothed and differentiated exactly as for the raw path;
 * then per frame the model is fitted to the smoothed markers (Gauss–Newton
 * on the 9 marker distances; the markers sit at fixed body-frame positions
 * measured in the static trial, p' = marker_anat + (a, 0, 0), and move with
 * the model's bodies), and the marker velocities and accelerations are
 * projected into joint space: with v = (ω1, θ̇3..θ̇6) — the arm's angular
 * velocity in ground (the shoulder is parametrised by the arm's Euler
 * parameters, so 90° of abduction is no singularity) and the elbow and
 * wrist angle rates — and J the 27 × 7 marker Jacobian (a marker distal to
 * coordinate j turns about its ground axis a_j through its joint centre
 * P_j: ∂m/∂v_j = a_j × (m − P_j)), J v = ṁ and J v̇ = m̈ − J̇ v in the least-
 * squares sense, the accelerations weighted by each coordinate's GCV
 * cut-off⁻⁴ (its smoothed acceleration noise has variance ∝ fc⁵, and the
 * lowest cut-offs lose signal; equal weights let the fastest markers'
 * noise into the whole chain). Pronation (the forearm's turn about its own axis, which
 * small marker clusters determine worst) is then fitted alone to the
 * measured forearm and hand markers, the rest of the pose held, and
 * smoothed and differentiated as a signal of its own (smooth.h, GCV).
 * q, q̇, q̈ along the chain then satisfy Ψ = 0, Ψq q̇ = 0 and Ψq q̈ = γ to
 * rounding. The first frame (and the first after an excluded
 * one) starts from the SVD poses, later ones from the previous poses
 * extrapolated. theta holds the joint angles
 * of forward_kinematics.h (the shoulder's Cardan angles from the arm's
 * orientation, kept on one branch); theta_d and theta_dd their rates
 * (the shoulder's are NaN within 1e-6 of its gimbal lock).
 *
 * Angle-smoothing path (the default before issue 9, kept for comparison):
 * per frame the 7 joint angles of forward_kinematics.h are fitted to the
 * measured markers by damped Newton iterations (Levenberg–Marquardt on JᵀJ
 * plus the residual-weighted second derivatives); the first frame (and the
 * first after an unfitted one) starts from the angles of the SVD poses
 * (ad_fk_angles_from_rotations), later frames from the previous solution.
 * Frames where a segment has fewer than 3 markers, or the fit fails, are
 * gaps of the angle signals; the angles are then smoothed and
 * differentiated (smooth.h, each angle its own GCV choice) and forward
 * kinematics gives q, q̇, q̈. Measured (issue 9): where a motion's Cardan
 * angles are less smooth than its markers this loses signal the markers
 * keep (shoulder flexion torque up to 1.6× the raw path's error).
 *
 * Every array is caller-visible, row-major, with the sizes stated.
 */
#ifndef ARMDYN_KINEMATICS_H
#define ARMDYN_KINEMATICS_H

#include <stddef.h>

#include "armdyn/model.h"
#include "armdyn/protocol.h"
#include "armdyn/smooth.h"
#include "armdyn/status.h"
#include "armdyn/trc.h"

#define AD_N_DYN_MARKERS 9 /* 3 per segment; segment s, marker k at 3 s + k */

/* A dynamic trial's dynamic markers, analysis frame. Owned by the caller:
 * ad_marker_trial_from_trc / ad_marker_trial_new → ad_marker_trial_free. */
typedef struct {
  size_t n_frames;
  double rate_hz;         /* Hz, > 0 */
  AdVec3 *pos;            /* n_frames × 9, m, analysis frame; unspecified where not present */
  unsigned char *present; /* n_frames × 9, 1 = measured */
  size_t n_rejected;      /* segment-frames whose 3 markers were collinear (< AD_POSE_MIN_SPREAD_M
                             from a line: impossible for markers fixed on a segment) and were
                             therefore set missing by ad_marker_trial_from_trc */
} AdMarkerTrial;

AdMarkerTrial *ad_marker_trial_new(size_t n_frames, double rate_hz);
void ad_marker_trial_free(AdMarkerTrial *mt);

/* Picks the protocol's dynamic markers out of trc and maps them into the
 * analysis frame of st (core/src/pose/marker_trial.c: a segment with more
 * than 3 markers is reduced to its 3 followed ones, segment_check.h). A
 * frame where a segment's 3 markers are collinear
 * is bad data: those 3 markers are set missing there (n_rejected counts
 * them), so the frame becomes a gap — filled if short, excluded if long.
 * AD_ERR_BAD_INPUT naming the marker when the file lacks one (mismatched
 * names between files) or has fewer than 8 frames; AD_ERR_NOMEM. */
AdStatus ad_marker_trial_from_trc(AdMarkerTrial **out, const AdTrc *trc, const AdProtocol *p,
                                  const AdStaticTrial *st, AdError *err);

typedef enum {
  AD_KIN_CONSISTENT = 0,  /* smoothed markers → model fit and joint-space projection (the
                             default until 2026-12-17) */
  AD_KIN_RAW,             /* the paper's path: smoothed markers → segment poses */
  AD_KIN_ANGLE_SMOOTHING, /* joint angles fitted to the raw markers, then smoothed (before
                             issue 9; for comparison) */
  AD_KIN_RTS              /* Kalman filter and RTS smoother in joint space, the markers as
                             measurements (rts_smoother.c); the default (issue 9) */
} AdKinPath;

/* Kinematics of a trial. Owned by the caller (ad_trial_kinematics_new → _free). */
typedef struct {
  size_t n_frames;
  double rate_hz;
  double *q;             /* n_frames × 21 (model.h layout): m, Euler parameters */
  double *qd;            /* n_frames × 21: m/s, 1/s */
  double *qdd;           /* n_frames × 21: m/s², 1/s² */
  double *theta;         /* n_frames × 7 joint angles, rad (consistent and angle smoothing;
                            raw: NaN) */
  double *theta_d;       /* n_frames × 7, rad/s */
  double *theta_dd;      /* n_frames × 7, rad/s² */
  double *residual_m;    /* n_frames × 3: per segment, RMS distance of its markers from
                            the fitted pose (raw: rigid fit of the smoothed markers;
                            consistent: measured markers against the model fitted to the
                            smoothed ones, NaN where one was missing; angle smoothing: model
                            fit of the measured markers), m */
  unsigned char *valid;  /* n_frames: 1 when q, q̇, q̈ are estimates; 0 = excluded frame
                            (long gap, collinear or missing markers, failed fit) —
                            its arrays hold NaN */
  double cutoff_min_hz;  /* Hz, lowest and highest effective cut-off over the smoothed */
  double cutoff_max_hz;  /*     signals (GCV: what it chose; fixed: the one given) */
  int n_filled;          /* sample frames filled across short gaps, all signals: raw,
                            consistent and rts the 27 marker coordinates' (a marker's
                            gap of at most max_gap_frames in a run of its seen frames
                            counts 3 per frame), angle smoothing its 7 angles' */
} AdTrialKinematics;

/* What the consistent path's pronation step (consistent.c step 4) records
 * and takes, through AdSmoothOptions.pronation_probe: the first-order
 * bands (core/src/uncertainty/linear_bands.c) carry the marker noise
 * through that step, which smooths over the whole trial. Each pointer may
 * be NULL; arrays have the trial's n_frames. */
struct AdPronationProbe {
  double *sig_out;        /* out: the per-frame pronation refitted to the measured markers
                             (rad; NaN where not refitted), before its smoothing */
  double *gain_out;       /* out: n_frames × 27, ∂sig/∂(measured dynamic marker k,
                             coordinate c) at 27 f + 3 k + c, rad/m, in the analysis
                             frame (ad_static_to_analysis), the rest of the pose held;
                             0 for the arm's markers and where not refitted */
  const double *sig_in;   /* in: the per-frame pronation smoothed instead of the refit
                             (finite where refitted): a frozen or shifted signal */
  double cutoff_hz;       /* out: the cut-off its smoothing chose (Hz; NaN when none) */
  const double *sig_add;  /* in: added to the refit (rad, where finite) before its smoothing
                             (not with sig_in): the Monte Carlo bands move a sample's
                             pronation base from the refit of the smoothed markers to the
                             data's own smoothed pronation (core/src/uncertainty) */
};
typedef struct AdPronationProbe AdPronationProbe;

AdTrialKinematics *ad_trial_kinematics_new(size_t n_frames, double rate_hz);
void ad_trial_kinematics_free(AdTrialKinematics *k);

/* The raw path (see above): fills out (same n_frames as mt). The model
 * gives a_i (the CoM on the segment axis). Frames where a segment has
 * fewer than 3 markers after gap filling, or collinear ones, are excluded.
 * AD_ERR_BAD_INPUT / AD_ERR_DEGENERATE (from smoothing: no run long
 * enough), AD_ERR_NOMEM. */
AdStatus ad_kinematics_raw(AdTrialKinematics *out, const AdModel *m, const AdStaticTrial *st,
                           const AdMarkerTrial *mt, const AdSmoothOptions *smooth,
                           AdError *err);

/* The consistent path (see above): fills out, including theta, theta_d,
 * theta_dd. The model must be the one of this subject (segment lengths and
 * α of st). Frames where a smoothed marker is missing (long gap) or the fit
 * fails are excluded. Statuses as ad_kinematics_raw; AD_ERR_DEGENERATE when
 * no frame could be fitted. */
AdStatus ad_kinematics_consistent(AdTrialKinematics *out, const AdModel *m,
                                  const AdStaticTrial *st, const AdMarkerTrial *mt,
                                  const AdSmoothOptions *smooth, AdError *err);

/* The angle-smoothing path (see above), same contract as
 * ad_kinematics_consistent. */
AdStatus ad_kinematics_angle_smoothing(AdTrialKinematics *out, const AdModel *m,
                                       const AdStaticTrial *st, const AdMarkerTrial *mt,
                                       const AdSmoothOptions *smooth, AdError *err);

/* The joint-space Kalman / Rauch–Tung–Striebel path (De Groote et al.
 * 2008; core/src/kinematics/rts_smoother.c): per frame the model is fitted
 * to the measured markers, then the 7 joint coordinates (the arm's rotation
 * vector about its mean orientation, the elbow and wrist angles) are
 * filtered and smoothed with a process model of white noise on their 5th
 * derivatives whose level each coordinate takes by maximum likelihood
 * (with a fixed smoothing method, from its cut-off instead). Same contract as ad_kinematics_consistent;
 * cutoff_min_hz / cutoff_max_hz report the coordinates' equivalent
 * cut-offs. */
AdStatus ad_kinematics_rts(AdTrialKinematics *out, const AdModel *m, const AdStaticTrial *st,
                           const AdMarkerTrial *mt, const AdSmoothOptions *smooth, AdError *err);

/* The noise levels the RTS kinematics chose for a trial (rts_smoother.c
 * steps 2 and 3; AdSmoothOptions.rts_levels): per coordinate the process
 * noise q and measurement scale sc (scaled units, rts_internal.h) and the
 * equivalent cut-off fc (Hz); qw, when the caller gives n_frames × 7
 * doubles of its own, the per-frame multipliers of q (rts_local_noise.c).
 * A run that takes them with qw NULL (or another n_frames) works the
 * multipliers out from q and sc itself. */
typedef struct AdRtsLevels {
  int have;              /* 0: to be recorded; 1: q, sc, fc (and qw) hold a choice */
  double q[7], sc[7], fc[7];
  double *qw;            /* NULL or n_frames × 7, the caller's */
  size_t n_frames;
} AdRtsLevels;

/* The RTS kinematics' filter gains for one trial (AdSmoothOptions.rts_gains,
 * core/src/kinematics/rts_gains.c): an empty one (ad_rts_gains_new) is
 * filled by a run that records its levels (AdRtsLevels have = 0); a run
 * given the levels with their qw and a filled one runs only the filter's
 * linear recursion on its own per-frame fits (no covariance recursion, no
 * per-frame noise of its own), when its frames are measured where the
 * recording run's were, else the whole filter. The Monte Carlo's
 * linearised RTS samples (uncertainty.h, rts_nominal_levels 3). */
typedef struct AdRtsGains AdRtsGains;
AdRtsGains *ad_rts_gains_new(void);
/* An empty one whose runs take their per-frame fits from fits (which
 * must outlive it), so that it records only a filter's gains: the gains of
 * a run with its own per-frame noise (a Monte Carlo pilot sample). */
AdRtsGains *ad_rts_gains_new_sharing(const AdRtsGains *fits);
void ad_rts_gains_free(AdRtsGains *g);
/* The recorded trial's frames; 0 when none is recorded (or g NULL). */
size_t ad_rts_gains_frames(const AdRtsGains *g);

/* Largest per-segment RMS marker residual (m) a joint-angle fit may
 * leave: beyond it the fit found a wrong local minimum (or the markers do
 * not belong to this subject) and the frame counts as not fitted. */
#define AD_KIN_MAX_RESIDUAL_M 0.03

/* Fits the 7 joint angles to one frame's markers (the damped Newton of the
 * angle-smoothing path). pos, present: the frame's 9 markers (analysis frame,
 * m) and flags; angle: in = starting guess, out = fit (rad);
 * residual_m: 3 per-segment RMS marker distances (m), may be NULL.
 * AD_ERR_BAD_INPUT when a segment has fewer than 3 markers,
 * AD_ERR_NO_CONVERGE when 50 iterations do not settle or a segment's
 * residual exceeds AD_KIN_MAX_RESIDUAL_M (angle is then unchanged). */
AdStatus ad_kinematics_fit_frame(double angle[7], double residual_m[3], const AdModel *m,
                                 const AdStaticTrial *st, const AdVec3 pos[AD_N_DYN_MARKERS],
                                 const unsigned char present[AD_N_DYN_MARKERS]);

/* The model's 9 marker positions at joint angles `angle` (pred, analysis
 * frame, m) and their Jacobian jac (27 × 7 row-major, m/rad: row 3i + c is
 * coordinate c of marker i), as the fit uses them. AD_ERR_BAD_INPUT for a
 * non-finite angle. */
AdStatus ad_kinematics_marker_jacobian(double jac[27 * 7], AdVec3 pred[AD_N_DYN_MARKERS],
                                       const AdModel *m, const AdStaticTrial *st,
                                       const double angle[7]);

#endif
