/* analysis.h — one whole analysis of a dynamic trial: static trial →
 * subject model → kinematics (rts, consistent or raw) → inverse dynamics
 * (eq. 30) → derived kinematics (joint angles, hand position and speed).
 *
 * Pipeline position: the headless "Analysis" step of the workflow (DESIGN
 * §1 step 6) after 3D reconstruction; `armdyn-cli analyse`, the GUI and the
 * benchmarks call it. Everything it computes lands in one AdAnalysis owned
 * by the caller; the inputs are read-only, so several analyses can run on
 * different threads.
 *
 * Conventions:
 *  - subject model: anthropometry (anthropometry.h) from mass, height, sex
 *    and the segment lengths measured in the static trial; α measured in
 *    the static trial; g = 9.81 m/s² along −Z; shoulder centre = the
 *    analysis origin (protocol.h), and with the moving shoulder (the
 *    default) the dynamic trial's shoulder marker r_S(t) (moving_base.h).
 *  - lab axes: opt->axes rotate both TRC blocks and the hand load into
 *    ArmDyn's lab frame first (lab_axes.h); lab-frame outputs (hand,
 *    shoulder) are rotated back into the user's axes.
 *  - torques: eq. 27 components (invdyn.h) about the segments' anatomical
 *    axes. For a left arm the trial is mirrored (Y → −Y) and analysed as a
 *    right arm, so every torque component and joint angle keeps its
 *    anatomical meaning (e.g. elbow flexion positive on both sides);
 *    positions (the hand) are mirrored back into the lab frame.
 *  - joint angles: forward_kinematics.h (shoulder flexion, abduction,
 *    internal rotation; elbow flexion; pronation; wrist flexion, ulnar
 *    deviation; positive in those directions; all 0 with the arm hanging,
 *    elbow extended, palm forward).
 *  - frames: a frame is valid when its kinematics exist (no long gap, a
 *    successful fit) and eq. 30 was solved; near_singular marks the frames
 *    eq. 30 flags (wrist flexion near ±90°). Invalid frames hold NaN and
 *    must not be plotted as numbers.
 */
#ifndef ARMDYN_ANALYSIS_H
#define ARMDYN_ANALYSIS_H

#include <stddef.h>

#include "armdyn/anthro_spread.h"
#include "armdyn/anthropometry.h"
#include "armdyn/exclusions.h"
#include "armdyn/ext_load.h"
#include "armdyn/forward_kinematics.h"
#include "armdyn/hand_load.h"
#include "armdyn/invdyn.h"
#include "armdyn/joint_moments.h"
#include "armdyn/kinematics.h"
#include "armdyn/lab_axes.h"
#include "armdyn/model.h"
#include "armdyn/moving_base.h"
#include "armdyn/protocol.h"
#include "armdyn/shoulder_centre.h"
#include "armdyn/smooth.h"
#include "armdyn/trc.h"

/* The zero of the reported joint angles (issue 10). ANATOMICAL: the
 * model's (forward_kinematics.h: arm hanging, elbow extended, palm
 * forward, with the segments' marker-defined frames). STATIC: the static
 * trial's posture — each angle minus its value there (the static
 * anatomical frames decomposed by ad_fk_angles_from_rotations), wrapped
 * to (−180°, 180°]; torques are unchanged. */
typedef enum { AD_NEUTRAL_ANATOMICAL = 0, AD_NEUTRAL_STATIC } AdNeutral;

typedef struct {
  double mass_kg;              /* body mass, kg */
  double height_m;             /* stature, m */
  AdSex sex;
  AdAnthroMethod anthropometry;/* default Dempster/Winter (matches Table II) */
  AdSide side;                 /* default right */
  AdKinPath path;              /* default rts (issue 9; consistent until 2026-12-17) */
  AdSmoothOptions smooth;      /* default ad_smooth_default_options() (GCV quintic) */
  AdInvdynSolver solver;       /* default fast */
  AdProtocol protocol;         /* default ad_protocol_default() */
  AdExtLoad hand_load;         /* default none: a known load held (ext_load.h), force and
                                  moment in the lab frame (mirrored here for a left arm) */
  AdNeutral neutral;           /* default AD_NEUTRAL_ANATOMICAL: what angle 0 means */
  /* Issue 10 (real marker trials): */
  AdShoulderMode shoulder;     /* default moving (moving_base.h); when the dynamic trial does
                                  not follow the shoulder-centre marker (absent, or never seen
                                  for 8 frames) the shoulder stays fixed (reported) */
  AdLabAxes axes;              /* default +z up, +x forward (lab_axes.h) */
  const AdHandLoad *hand_series; /* default NULL; a measured load in the hand (hand_load.h),
                                  borrowed, on top of hand_load */
  double from_s, to_s;         /* time window of the dynamic trial, s (default −∞, +∞): only
                                  its frames with from_s ≤ t ≤ to_s are analysed */
  const AdAnthroPerturb *anthro_perturb; /* default NULL; a Monte Carlo draw applied to the
                                  segment parameters (uncertainty.h) */
} AdAnalysisOptions;

/* Issue 9: the shortest static trial, s, below which the analysis warns
 * (AdAnalysis.static_short). The static trial's noise turns the arm's
 * anatomical frame about its long axis, and that error leaks the large
 * abduction moment into flexion; bench-kinematics-matrix-cells --static
 * measured it against the static trial's length (README, accuracy). */
#define AD_STATIC_MIN_S 2.0

/* Defaults above; mass_kg and height_m are 0 and must be set. */
AdAnalysisOptions ad_analysis_default_options(void);

typedef struct {
  size_t n_frames;
  double rate_hz;            /* Hz, of the dynamic trial */
  double *time_s;            /* n_frames, s, the dynamic TRC's Time column */
  AdModel model;             /* the subject model used */
  AdStaticTrial static_trial;/* what the static trial measured */
  AdTrialKinematics *kin;    /* q, q̇, q̈ (and angles for the consistent path) */
  AdInvdynResult *id;        /* n_frames: eq. 30 per frame (zeroed where invalid) */
  double *torque;            /* n_frames × 7, N·m, eq. 27 order; NaN where invalid */
  double *angle;             /* n_frames × 7 joint angles, rad; NaN where invalid */
  AdVec3 *hand_lab;          /* n_frames: hand end mid(MC2, MC5), m, lab frame */
  double *hand_speed;        /* n_frames: its speed, m/s */
  unsigned char *valid;      /* n_frames: 1 when torque and angles are estimates */
  unsigned char *near_singular; /* n_frames: eq. 30 flagged the frame */
  AdJointMoments *moments;   /* n_frames: clinical net joint moments (joint_moments.h), N·m;
                                zeroed where invalid */
  int n_valid;               /* frames with valid = 1 */
  size_t n_rejected;         /* segment-frames of collinear markers set missing (kinematics.h) */
  AdProtocol protocol;       /* the protocol used (marker names for the exclusions) */
  AdSegCheck *seg_check;     /* n_frames × 3: each segment's marker check (segment_check.h) */
  AdExclusion *exclusions;   /* n_exclusions stretches of excluded frames and their causes
                                (exclusions.h), frame order */
  size_t n_exclusions;
  double static_angle[AD_N_JOINT_ANGLES]; /* rad: the static posture's joint angles (model
                                zero); subtracted from angle with AD_NEUTRAL_STATIC */
  AdNeutral neutral;         /* the zero of angle */
  double *thorax_angle;      /* n_frames × 3 or NULL (no thorax markers in the protocol): the
                                shoulder's flexion, abduction, rotation relative to the thorax
                                (thorax_angles.c), rad, principal values; NaN where invalid */
  double static_thorax_angle[3]; /* rad: those of the static posture */
  AdScoreResult score;       /* protocol shoulder_method score: the SCoRE fit whose centre_child
                                is the static trial's shoulder centre (zeroed otherwise) */
  /* Issue 10: */
  AdShoulderMode shoulder;   /* the model used (fixed when no shoulder marker, see below) */
  int shoulder_marker_missing; /* moving asked, the dynamic trial does not follow the shoulder
                                  marker (see AdAnalysisOptions.shoulder) */
  AdVec3 *shoulder_lab;      /* n_frames: shoulder centre r_S, m, lab frame (NaN where the
                                frame is not valid) */
  double *shoulder_speed;    /* n_frames: |ṙ_S|, m/s */
  double shoulder_excursion_m; /* largest distance of r_S from the static centre (valid frames) */
  size_t n_shoulder_missing; /* frames excluded because the shoulder marker was missing */
  size_t first_frame;        /* dynamic TRC row of frame 0 (the --from window) */
  double arm_from_up_deg;    /* static arm axis from up, deg (lab_axes.h) */
  int arm_not_hanging;       /* arm_from_up_deg > AD_LAB_HANG_MAX_DEG: warn */
  int medial_wrong;          /* the medial directions contradict the side: warn */
  size_t n_load_outside;     /* valid frames outside the hand-load file's time span (no load) */
  double static_s;           /* s: the static trial's frames averaged ÷ its frame rate */
  int static_short;          /* static_s < AD_STATIC_MIN_S: warn (the arm frame is less sure) */
  AdKinPath path;            /* the kinematics used (the options'), for the stored record */
} AdAnalysis;

/* thorax_angles.c: fills a->thorax_angle when the protocol has the thorax
 * markers (nothing otherwise). Errors name the trial and marker. */
AdStatus ad_analysis_thorax_angles(AdAnalysis *a, const AdTrc *static_trc,
                                   const AdTrc *dynamic_trc, AdError *err);

/* neutral.c: fills a->static_angle from a->static_trial and, for
 * AD_NEUTRAL_STATIC, makes a->angle (and a->thorax_angle) relative to it. AD_ERR_DEGENERATE when
 * the static posture is at a gimbal singularity of the decomposition. */
AdStatus ad_analysis_set_neutral(AdAnalysis *a, AdNeutral neutral, AdError *err);

void ad_analysis_free(AdAnalysis *a);

/* Runs the analysis. On success *out owns the result (ad_analysis_free).
 * Errors (err names the marker, frame or reason): AD_ERR_BAD_INPUT (bad
 * options, a marker missing from a file, mismatched names), AD_ERR_DEGENERATE
 * (collinear markers in the static trial, nothing to smooth or fit),
 * AD_ERR_NOMEM. A frame that cannot be analysed is not an error: it is
 * excluded (valid 0). */
AdStatus ad_analysis_run(AdAnalysis **out, const AdTrc *static_trc, const AdTrc *dynamic_trc,
                         const AdAnalysisOptions *opt, AdError *err);

#endif
