/* metrics.h — what a trial says about the arm: movement phases from the
 * hand speed; per phase and for the whole trial the peaks and RMS of every
 * torque component and clinical moment (with their times), joint-angle
 * ranges, joint powers and work; reach speed (peak, movement time, time
 * to peak, number of speed peaks, SPARC smoothness).
 *
 * Pipeline position: after the analysis (analysis.h), before plots and
 * reports. The input is PLAIN ARRAYS (AdMetricsInput), so the same code
 * runs on a fresh AdAnalysis (ad_metrics_input_from_analysis) and on the
 * time series of an analysis stored in the database. Workspace: see
 * workspace.h; normative comparison: norms.h; car controls: controls.h.
 *
 * Orders (the names below are the stable keys of files and JSON):
 *   angles:  forward_kinematics.h AD_JA_* (rad)
 *   moments: joint_moments.h AdJointMoments field order, AD_MOM_* (N·m,
 *            net moments on the distal segment, "flexion +")
 *   torques: eq. 27 order (invdyn.h) T10x1 … T32z2 (N·m)
 *   powers:  AD_POW_* (W): shoulder = M_s · ω_arm (the net moment vector
 *            times the humerus's angular velocity, the trunk fixed); the
 *            elbow and wrist components are moment × angle rate about the
 *            joint axes (joint_moments.h), their sum the joint's power.
 *            Positive = concentric (the moment does positive work).
 *
 * Phases [documented threshold]: the hand is moving where its speed is
 * above  threshold = max(onset_fraction × peak speed, floor_m_s)  (defaults
 * 5 % of the trial's peak and 0.02 m/s). Each maximal run of valid frames
 * above the threshold is a candidate; runs separated by less than
 * merge_gap_s are merged; runs shorter than min_phase_s are dropped. Onset
 * and offset times are interpolated linearly at the threshold crossing
 * (or the run's end frame when it starts or ends at a gap or the trial's
 * end). The PRIMARY phase is the one holding the trial's peak speed; the
 * trial-level reach figures (movement time, time to peak, SPARC…) are
 * those of the primary phase.
 *
 * Speed peaks: local maxima of the speed inside a phase whose prominence
 * (height above the higher of the two minima separating it from its
 * neighbouring higher peaks or the phase ends) is at least
 * peak_prominence_fraction × the phase's peak speed (default 5 %); a
 * smooth single reach has 1.
 *
 * SPARC (Balasubramanian, Melendez-Calderon, Roby-Brami & Burdet 2015,
 * J NeuroEng Rehabil 12:112): the speed of the phase, zero-padded to
 * N = 2^(ceil(log2 n) + pad_level) samples (pad_level 4), FFT magnitude
 * normalised by its value at 0 Hz, V̂(f); the adaptive cut-off f_c is the
 * highest frequency ≤ sparc_fmax_hz (10 Hz) with V̂ ≥ sparc_threshold
 * (0.05) (the curve is taken from 0 Hz to there); then
 *     SPARC = −Σ sqrt( (Δf / f_c)² + (ΔV̂)² )
 * over consecutive spectral lines — the arc length of the normalised
 * spectrum, negative, closer to 0 = smoother; dimensionless and
 * independent of the movement's amplitude and duration.
 *
 * Invalid frames (valid = 0, or a NaN in the signal used) are skipped: a
 * statistic never spans them with made-up numbers; rates (angle rates,
 * speed from positions) use differences only between valid neighbours.
 *
 * All functions are pure and thread-safe; outputs go to caller-owned
 * structs and buffers; nothing here allocates except ad_metrics_trial
 * (one scratch buffer, freed before it returns).
 */
#ifndef ARMDYN_METRICS_H
#define ARMDYN_METRICS_H

#include <stddef.h>

#include "armdyn/analysis.h"
#include "armdyn/forward_kinematics.h"
#include "armdyn/joint_moments.h"
#include "armdyn/status.h"
#include "armdyn/vec.h"

/* Clinical moments, AdJointMoments field order. */
enum {
  AD_MOM_SHOULDER_FLEXION = 0,
  AD_MOM_SHOULDER_ABDUCTION,
  AD_MOM_SHOULDER_INT_ROTATION,
  AD_MOM_ELBOW_FLEXION,
  AD_MOM_ELBOW_PRONATION,
  AD_MOM_WRIST_FLEXION,
  AD_MOM_WRIST_RADIAL_DEV,
  AD_N_MOMENTS
};

/* Joint powers. */
enum {
  AD_POW_SHOULDER = 0,   /* M_s · ω_arm */
  AD_POW_ELBOW_FLEXION,  /* elbow_flexion × elbow flexion rate */
  AD_POW_PRONATION,      /* elbow_pronation × pronation rate */
  AD_POW_WRIST_FLEXION,  /* wrist_flexion × wrist flexion rate */
  AD_POW_WRIST_DEVIATION,/* wrist_radial_dev × radial deviation rate */
  AD_N_POWERS
};

#define AD_METRICS_MAX_PHASES 32

/* Stable names: "shoulder_flexion" … (moments, the JSON/CSV keys),
 * "T10x1" … (torques), "shoulder_flexion" … "wrist_deviation" (angles,
 * as the store's series), "shoulder" "elbow_flexion" "pronation"
 * "wrist_flexion" "wrist_deviation" (powers). NULL for an index out of
 * range. */
const char *ad_moment_name(int k);
const char *ad_torque_name(int k);
const char *ad_angle_name(int k);
const char *ad_power_name(int k);
/* Index of a moment name, or −1. */
int ad_moment_index(const char *name);

/* A trial as plain arrays (all row-major, borrowed, not copied). Every
 * pointer but time_s may be NULL when the signal is absent: the
 * statistics that need it are then NaN. */
typedef struct {
  size_t n_frames;
  const double *time_s;        /* n, s, strictly increasing */
  const unsigned char *valid;  /* n, 1 = frame analysed; NULL = all valid */
  const double *angle;         /* n × 7, rad, AD_JA_* order */
  const double *angle_rate;    /* n × 7, rad/s; NULL = central differences of angle */
  const double *moment;        /* n × 7, N·m, AD_MOM_* order */
  const double *torque;        /* n × 7, N·m, eq. 27 order */
  const AdVec3 *hand;          /* n, m, lab frame: hand end mid(MC2, MC5) */
  const double *hand_speed;    /* n, m/s; NULL = central differences of hand */
  AdVec3 shoulder;             /* m, lab frame: the shoulder centre (workspace origin) */
} AdMetricsInput;

/* Fills in from an analysis. moment_buf: caller's n_frames × 7 doubles
 * (AdJointMoments are copied into it; NaN where invalid) — in keeps
 * pointers into a and moment_buf, which must outlive it. */
void ad_metrics_input_from_analysis(AdMetricsInput *in, double *moment_buf, const AdAnalysis *a);

typedef struct {
  double onset_fraction;    /* of the trial's peak hand speed (0.05) */
  double floor_m_s;         /* m/s, lowest threshold (0.02) */
  double min_phase_s;       /* s, shortest phase kept (0.10) */
  double merge_gap_s;       /* s, runs closer than this are one phase (0.10) */
  double peak_prominence_fraction; /* of the phase's peak speed (0.05) */
  double sparc_fmax_hz;     /* Hz (10) */
  double sparc_threshold;   /* normalised magnitude (0.05) */
  int sparc_pad_level;      /* zero-padding level (4) */
} AdMetricsOptions;

AdMetricsOptions ad_metrics_default_options(void);

/* Statistics of one signal over a set of frames (NaN and n = 0 when none
 * is usable). */
typedef struct {
  size_t n;        /* frames used */
  double max;      /* largest value, and when (s) */
  double t_max_s;
  double min;      /* smallest value, and when */
  double t_min_s;
  double peak;     /* the value of largest magnitude (signed: max or min), and when */
  double t_peak_s;
  double rms;      /* root mean square over the frames */
  double mean;
} AdSignalStats;

/* Statistics of x[k·stride] for frames first..last (inclusive) where
 * valid (NULL = all) and x is finite. */
void ad_signal_stats(AdSignalStats *out, const double *time_s, const double *x, size_t stride,
                     const unsigned char *valid, size_t first, size_t last);

/* One movement phase, or the whole trial. */
typedef struct {
  size_t first, last;       /* frame indices, inclusive */
  double start_s, end_s;    /* s: onset and offset (interpolated), or the trial's ends */
  double duration_s;        /* end_s − start_s: the movement time */
  double peak_speed_m_s;    /* m/s */
  double t_peak_speed_s;    /* s, trial time */
  double time_to_peak_s;    /* t_peak_speed_s − start_s */
  double path_length_m;     /* m, ∫ speed dt over valid frames */
  double mean_speed_m_s;    /* path_length_m / duration_s */
  int n_speed_peaks;        /* see the header comment */
  double sparc;             /* dimensionless, ≤ 0; NaN when < 8 valid samples */
  AdSignalStats torque[AD_NTORQUE];
  AdSignalStats moment[AD_N_MOMENTS];
  AdSignalStats angle[AD_N_JOINT_ANGLES]; /* rad; range = max − min */
  AdSignalStats power[AD_N_POWERS];       /* W */
  double work_pos_J[AD_N_POWERS];  /* J, ∫ max(P, 0) dt (trapezoid, valid neighbours only) */
  double work_neg_J[AD_N_POWERS];  /* J, ∫ min(P, 0) dt (≤ 0) */
  double work_net_J[AD_N_POWERS];  /* J, their sum */
} AdPhaseMetrics;

typedef struct {
  size_t n_frames, n_valid;
  double speed_threshold_m_s;  /* the threshold used for the phases */
  AdPhaseMetrics trial;        /* the whole trial (first valid .. last valid frame) */
  size_t n_phases;             /* movement phases found (≤ AD_METRICS_MAX_PHASES) */
  int primary;                 /* index of the phase holding the peak speed, −1 if none */
  AdPhaseMetrics phase[AD_METRICS_MAX_PHASES];
  /* The primary phase's reach figures (NaN when there is no phase). */
  double peak_hand_speed_m_s;
  double t_peak_hand_speed_s;
  double movement_time_s;
  double time_to_peak_speed_s;
  int n_speed_peaks;
  double sparc;
} AdTrialMetrics;

/* Everything above for one trial. AD_ERR_BAD_INPUT (err names the frame)
 * when time_s is missing, not finite or not increasing, or n_frames < 2;
 * AD_ERR_NOMEM. A trial without any valid frame is not an error: the
 * figures are NaN and n_phases 0. */
AdStatus ad_metrics_trial(AdTrialMetrics *out, const AdMetricsInput *in,
                          const AdMetricsOptions *opt, AdError *err);

/* Pieces ad_metrics_trial() is made of, usable alone. */

/* Hand speed from positions: speed[n] (m/s) by central differences between
 * valid neighbours (one-sided at a run's ends), NaN where not valid or
 * isolated. */
void ad_metrics_hand_speed(double *speed, const double *time_s, const AdVec3 *hand,
                           const unsigned char *valid, size_t n);

/* Angle rates rate[n × 7] (rad/s) by central differences, as above; a
 * difference is taken modulo 2π (principal-value angles may jump by 2π). */
void ad_metrics_angle_rates(double *rate, const double *time_s, const double *angle,
                            const unsigned char *valid, size_t n);

/* Joint powers power[n × AD_N_POWERS] (W) from moments (n × 7), angles and
 * their rates (n × 7 each; AD_MOM_* / AD_JA_* orders); NaN where any input
 * is NaN or the frame is invalid. */
void ad_metrics_joint_power(double *power, const double *moment, const double *angle,
                            const double *angle_rate, const unsigned char *valid, size_t n);

/* Body angular velocity of the humerus ω' (arm frame, rad/s) from the
 * shoulder angles and rates (forward_kinematics.h's y–z–x Cardan
 * sequence): the factor of the shoulder power. */
AdVec3 ad_metrics_arm_omega(const double angle[AD_N_JOINT_ANGLES],
                            const double rate[AD_N_JOINT_ANGLES]);

/* Movement phases: up to `cap` phases written to phase[] (first, last,
 * start_s, end_s only), their number returned; *threshold (may be NULL)
 * receives the threshold used. speed NaN = not valid. */
size_t ad_metrics_phases(AdPhaseMetrics *phase, size_t cap, double *threshold,
                         const double *time_s, const double *speed, size_t n,
                         const AdMetricsOptions *opt);

/* Number of speed peaks of speed[first..last] (header comment). */
int ad_metrics_speed_peaks(const double *speed, size_t first, size_t last,
                           double prominence_fraction);

/* SPARC of a speed profile sampled at rate_hz (n samples, all finite).
 * work: caller scratch of at least ad_sparc_work_size(n, pad_level) doubles. NaN when
 * n < 8 or the profile is all zero. */
size_t ad_sparc_work_size(size_t n, int pad_level);
double ad_sparc(const double *speed, size_t n, double rate_hz, double fmax_hz,
                double threshold, int pad_level, double *work);

#endif
