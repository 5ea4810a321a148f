/* controls.h — can this arm work this car's controls? A data library of
 * controls (position relative to the driver's shoulders for a seat
 * setting, the force or moment they need), and per control: reachable or
 * not (margin from the workspace hull), the posture at the control
 * (inverse kinematics with a comfortable-posture prior), the DEMAND (joint
 * moments to hold the hand there, static, and apply the control's force:
 * eq. 30 with an external load, ext_load.h) and demand / capacity per
 * joint with the limiting joint named.
 *
 * Pipeline position: metrics, after the analysis and the workspace
 * (workspace.h); read by the summary, the results screen and the report.
 *
 * Data (the CSV files of data/controls/; REFERENCE §7; one row per control):
 *   name,label,x_mm,y_mm,z_mm,force_N,dir_x,dir_y,dir_z,moment_Nm,axis_x,axis_y,axis_z,
 *   estimate,source
 *  name       stable key (JSON), [a-z0-9_]
 *  label      English description for people
 *  x, y, z    mm, DRIVER FRAME: origin at the midpoint between the two
 *             shoulder centres, x forward, y to the driver's left, z up
 *             (the lab axes of DESIGN §3 with the driver as the subject)
 *  force_N    magnitude of the force the HAND APPLIES to the control, N
 *  dir_*      its direction (driver frame; normalised on reading)
 *  moment_Nm  magnitude of a twisting moment the hand applies (a key), N·m,
 *  axis_*     about this axis (0 and 0 0 0 when none)
 *  estimate   1 when the figure is an estimate (no published value), 0 given by the source
 *  source     where the figures come from (REFERENCE §7 …)
 *  arm        optional column: "right" or "left" when the control is for
 *             that hand only (the steering grips at 2 and 10 o'clock),
 *             empty or absent for either hand. A control for the arm not
 *             analysed is not scored: it was not measured (the method
 *             mirrors a left arm for the computation, DESIGN §3, not one
 *             arm's reach onto the other's controls).
 * The hand receives the opposite force and moment; the grip point is the
 * hand end (mid(MC2, MC5)). Lines starting with '#' are comments.
 *
 * Posture [documented]: the 7 angles θ minimising
 *   |p(θ) − target|² / σ_p² + Σ_j ((θ_j − θc_j) / σ_j)²
 * (Gauss–Newton with a Levenberg–Marquardt damping, analytic Jacobians of
 * forward_kinematics.h), σ_p = 1 mm, comfortable posture θc and widths σ_j
 * in AdControlOptions (default: shoulder flexion 40°, abduction 20°,
 * internal rotation 0°, elbow flexion 60°, pronation 80° (near the thumb-up
 * neutral; 0 = palm forward), wrist 0°, 0°;
 * σ 60°, 45°, 45°, 60°, 60°, 30°, 20°), angles held within the joint
 * ranges of the options. posture_error_m > 1 mm means the arm of this
 * model cannot put its hand there.
 *
 * Demand: eq. 30 at (q(θ), q̇ = 0, q̈ = 0) with the control's reaction on
 * the hand, ad_joint_moments() of the result: the clinical moments needed
 * (AD_MOM_* order, signed). Capacity per moment and direction: the
 * patient's peak moments in the trials (AdCapacity; what they PRODUCED,
 * a lower bound of their strength). capacity_ratio[k] = |demand_k| /
 * capacity in the demand's direction (∞ when the patient never produced a
 * moment in that direction — less than min_demand_Nm, 0.05 N·m; NaN when
 * the demand itself is below 0.05 N·m, which is not counted); the limiting
 * joint is the moment of largest ratio (among several ∞, the largest
 * demand).
 */
#ifndef ARMDYN_CONTROLS_H
#define ARMDYN_CONTROLS_H

#include <stddef.h>

#include "armdyn/metrics.h"
#include "armdyn/model.h"
#include "armdyn/norms.h"
#include "armdyn/protocol.h"
#include "armdyn/status.h"
#include "armdyn/workspace.h"

#define AD_CONTROL_NAME 48
#define AD_CONTROL_TEXT 256

typedef struct {
  char name[AD_CONTROL_NAME];
  char label[AD_CONTROL_TEXT];
  AdVec3 pos_m;       /* m, driver frame (above) */
  AdVec3 force_N;     /* N, driver frame: force the hand applies (magnitude × unit dir) */
  AdVec3 moment_Nm;   /* N·m, driver frame: moment the hand applies */
  int estimate;
  char source[AD_CONTROL_TEXT];
  int arm;            /* AD_SIDE_RIGHT or AD_SIDE_LEFT: for that hand only; -1 either hand */
  long line;          /* line of the file it came from */
} AdControl;

/* Owned by the caller: ad_controls_read → ad_controls_free. */
typedef struct {
  size_t n;
  AdControl *control;
} AdControlTable;

/* AD_ERR_IO naming the file; AD_ERR_PARSE naming file, line and column
 * (missing column, not a number, zero direction with a force, duplicate
 * name); AD_ERR_NOMEM. */
AdStatus ad_controls_read(AdControlTable **out, const char *path, AdError *err);
void ad_controls_free(AdControlTable *t); /* NULL accepted */

/* 1 when control c can be scored for the arm analysed (c is for that hand
 * or for either), 0 when it is for the other hand: not measured. */
int ad_control_for_side(const AdControl *c, AdSide side);

typedef struct {
  AdSide side;                 /* the arm analysed (default right) */
  double shoulder_half_width_m;/* m, driver centreline to each shoulder centre (0.18) */
  double comfort_rad[AD_N_JOINT_ANGLES]; /* θc, rad */
  double sigma_rad[AD_N_JOINT_ANGLES];   /* σ_j, rad */
  double lower_rad[AD_N_JOINT_ANGLES];   /* joint ranges, rad */
  double upper_rad[AD_N_JOINT_ANGLES];
  double sigma_pos_m;          /* σ_p, m (0.001) */
  double min_demand_Nm;        /* demands below are not counted (0.05) */
  double arm_reach_tol_m;      /* m: a posture within the joint ranges that puts the hand end
                                  this close to the control counts as in the arm's range (0.01) */
} AdControlOptions;

AdControlOptions ad_control_default_options(void);

/* What the patient produced: the largest positive and the largest
 * negative value of each clinical moment over the trials (N·m, both ≥ 0
 * as magnitudes; 0 when never produced in that direction). */
typedef struct {
  double pos_Nm[AD_N_MOMENTS];
  double neg_Nm[AD_N_MOMENTS];
} AdCapacity;

/* Zero capacity. */
void ad_capacity_clear(AdCapacity *c);
/* Adds a trial's moments (n × 7, AD_MOM_*; valid may be NULL). */
void ad_capacity_add(AdCapacity *c, const double *moment, const unsigned char *valid, size_t n);

typedef struct {
  AdVec3 target_m;             /* m, shoulder-relative, lab axes (the workspace frame) */
  double distance_m;           /* m, |target_m| */
  int reachable;               /* 1 when margin_mm ≥ 0 (inside the workspace hull) */
  int in_arm_range;            /* 1 when a posture within the joint ranges puts the hand end
                                  within opt->arm_reach_tol_m of it: the arm could reach it
                                  (shoulder fixed), whether or not the trials went there. A
                                  control outside the hull but in the arm's range was not
                                  shown reached — record a reach towards it — rather than
                                  out of reach */
  double margin_mm;            /* mm, ad_hull_margin × 1000: > 0 inside; NaN without a hull */
  double angle_rad[AD_N_JOINT_ANGLES]; /* the posture at the control */
  double posture_error_m;      /* m, |p(θ) − target| */
  double torque_Nm[AD_NTORQUE];/* eq. 27 torques of the demand */
  double demand_Nm[AD_N_MOMENTS];   /* clinical moments needed (signed) */
  double capacity_Nm[AD_N_MOMENTS]; /* capacity in the demand's direction (≥ 0) */
  double capacity_ratio[AD_N_MOMENTS]; /* |demand| / capacity (see above) */
  double percent_of_norm[AD_N_MOMENTS];/* 100 |demand| / norm, NaN when no norm */
  int limiting;                /* AD_MOM_* of the largest ratio, −1 when none counted */
  double limiting_ratio;       /* that ratio (NaN when none) */
} AdControlDemand;

/* One control for a subject model m (the analysis's model: shoulder at
 * its shoulder_centre, analysis frame, mirrored for a left arm — the
 * control is mirrored accordingly). hull (shoulder-relative, lab axes;
 * may be NULL: margin NaN, reachable 0), cap and norms (may be NULL:
 * ratios / percentages NaN), sex and age for the norms.
 * AD_ERR_BAD_INPUT for a non-finite control; AD_ERR_NO_CONVERGE when the
 * posture iteration fails (out still holds the best posture found).
 * Thread-safe. */
AdStatus ad_control_evaluate(AdControlDemand *out, const AdModel *m, const AdControl *c,
                             const AdControlOptions *opt, const AdHull *hull,
                             const AdCapacity *cap, const AdNormTable *norms, AdSex sex,
                             double age_years, AdError *err);

/* The posture alone: θ (in: start, e.g. opt->comfort_rad; out: solution)
 * putting the hand end at target (m, the model's frame: analysis frame,
 * relative to nothing — absolute, so add m->shoulder_centre), with the
 * prior of opt. *error_m (may be NULL) = final |p(θ) − target|. */
AdStatus ad_control_posture(double angle[AD_N_JOINT_ANGLES], double *error_m, const AdModel *m,
                            AdVec3 target, const AdControlOptions *opt);

/* The load control c puts on the hand, in the subject model's frame (the
 * opposite of what the hand applies; mirrored for a left arm, opt->side):
 * what ad_control_evaluate hands to ad_control_static_demand. */
void ad_control_hand_load(AdVec3 *force_N, AdVec3 *moment_Nm, const AdControl *c,
                          const AdControlOptions *opt);

/* Static demand at posture θ with load applied to the hand end (ground
 * = the model's frame): torque[7] (eq. 27) and clinical moments[7]. */
AdStatus ad_control_static_demand(double torque[AD_NTORQUE], double moment[AD_N_MOMENTS],
                                  const AdModel *m, const double angle[AD_N_JOINT_ANGLES],
                                  AdVec3 hand_force_N, AdVec3 hand_moment_Nm, AdError *err);

#endif
