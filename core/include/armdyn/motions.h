/* motions.h — virtual-lab motions: analytic joint-angle trajectories of the
 * reference arm (angles, velocities, accelerations; C² everywhere).
 *
 * Pipeline position: the start of the virtual lab (DESIGN §5). A motion
 * gives the 7 joint angles of forward_kinematics.h at any time; forward
 * kinematics turns them into consistent q, q̇, q̈, eq. 30 into the true
 * torques, and the motion-analysis code puts markers and cameras on them.
 *
 * Three kinds:
 * - lift-and-lower (the paper's §6 trial): rest (arm hanging, elbow
 *   extended) → arm horizontal forward with forearm and hand vertical →
 *   rest, in the sagittal plane; initial = final.
 * - reach: rest → the hand end (distal end of the hand, mid(MC2, MC5))
 *   on a given point, e.g. a steering-wheel rim point → hold → rest.
 * - random: per joint a constant plus a sum of sinusoids drawn from a seed,
 *   inside the joint limits of ad_motion_joint_limits.
 * Point-to-point moves use the minimum-jerk profile s(τ) = 10τ³ − 15τ⁴ + 6τ⁵
 * (zero velocity and acceleration at both ends), so the trajectory is C²
 * across rest, move and hold phases.
 *
 * An AdMotion is plain data, owned by the caller, immutable after set-up
 * and safe to evaluate from several threads.
 */
#ifndef ARMDYN_MOTIONS_H
#define ARMDYN_MOTIONS_H

#include <stddef.h>
#include <stdint.h>

#include "armdyn/forward_kinematics.h"
#include "armdyn/model.h"
#include "armdyn/status.h"
#include "armdyn/vec.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { AD_MOTION_LIFT = 0, AD_MOTION_REACH, AD_MOTION_RANDOM } AdMotionKind;

#define AD_MOTION_MAX_HARMONICS 4

typedef struct {
  AdMotionKind kind;
  double duration;               /* s, the trial length; evaluation is defined for all t */
  /* Point-to-point (lift, reach): rest until t_start, move to `target` in
   * t_move, hold t_hold, move back in t_move, rest until `duration`. */
  double t_start;                /* s */
  double t_move;                 /* s, > 0 */
  double t_hold;                 /* s, ≥ 0 */
  double rest[AD_N_JOINT_ANGLES];   /* rad, angles at rest */
  double target[AD_N_JOINT_ANGLES]; /* rad, angles at the target */
  /* Random: angle_j(t) = centre_j + Σ_k amp_jk sin(2π freq_jk t + phase_jk). */
  int n_harmonics;
  double centre[AD_N_JOINT_ANGLES];                          /* rad */
  double amp[AD_N_JOINT_ANGLES][AD_MOTION_MAX_HARMONICS];    /* rad */
  double freq[AD_N_JOINT_ANGLES][AD_MOTION_MAX_HARMONICS];   /* Hz */
  double phase[AD_N_JOINT_ANGLES][AD_MOTION_MAX_HARMONICS];  /* rad */
} AdMotion;

/* Joint limits (rad) used by the random motion and checked by the reach:
 * well inside the normal ranges of motion, and with the shoulder abduction
 * ≤ 60° so the shoulder sequence stays ≥ 30° from its singularity. */
void ad_motion_joint_limits(double lo[AD_N_JOINT_ANGLES], double hi[AD_N_JOINT_ANGLES]);

/* The paper's lift-and-lower for a model with valgus angle `valgus_rad`
 * (α, rad, model->alpha): shoulder flexion 0 → 90°, elbow flexion
 * 0 → 90°, shoulder rotation 0 → π/2 − α so that the forearm is exactly
 * vertical at the top; pronation and wrist 0. Phases: rest 10 %, up 30 %,
 * hold 20 %, down 30 %, rest 10 % of duration_s (≥ 0.5 s, ≤ 600 s).
 * AD_ERR_BAD_INPUT for a non-finite or out-of-range argument. */
AdStatus ad_motion_lift(AdMotion *m, double valgus_rad, double duration_s, AdError *err);

/* A reach of the hand end to `target` (m, ground frame) and back, for
 * model `model`: rest 10 %, move 35 %, hold 10 %, back 35 %, rest 10 % of
 * duration_s. At the target the forearm is pronated 60°, the wrist is
 * neutral, the shoulder rotation is 0; shoulder flexion, abduction and
 * elbow flexion are solved by Newton iteration. AD_ERR_BAD_INPUT when the
 * target is not finite or out of reach; AD_ERR_NO_CONVERGE when no pose
 * inside the joint limits reaches it. */
AdStatus ad_motion_reach(AdMotion *m, const AdModel *model, AdVec3 target, double duration_s,
                         AdError *err);

/* A random smooth 3D motion: per joint 3 sinusoids, frequencies
 * 0.15–1.2 Hz, amplitudes summing to 90 % of the half-range of the joint
 * limits around their mid-point, phases uniform; deterministic for a seed.
 * AD_ERR_BAD_INPUT for a non-finite or non-positive duration. */
AdStatus ad_motion_random(AdMotion *m, uint64_t seed, double duration_s, AdError *err);

/* Joint angles, velocities and accelerations at time t (s). Point-to-point
 * motions hold their rest pose outside [0, duration]. Never fails for a
 * motion made by the functions above; AD_ERR_BAD_INPUT for a non-finite t. */
AdStatus ad_motion_eval(const AdMotion *m, double t, AdJointState *out, AdError *err);

/* Motion name ("lift", "reach", "random"). */
const char *ad_motion_name(AdMotionKind kind);

#ifdef __cplusplus
}
#endif
#endif
