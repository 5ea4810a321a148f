/* forward_kinematics.h — the 7 joint angles of the arm (with their first
 * and second time derivatives) → generalized coordinates q, q̇, q̈ of the
 * 3 bodies that satisfy the 14 constraints of DESIGN §3 exactly; and the
 * per-frame inverse, body orientations → joint angles.
 *
 * Pipeline position: the virtual lab (known motions → true q, q̇, q̈ → true
 * torques by eq. 30), the demo, the simulator's initial state, and the
 * constraint-consistent kinematics of the motion analysis (angles fitted to
 * markers, then this map).
 *
 * Joint angles (rad), right arm (a left arm is mirrored before), each a
 * rotation of the distal frame about an axis fixed in it, applied in this
 * order, positive as a clinician reads it (the signs of the clinical
 * moments of joint_moments.h; the elbow and wrist moments are about these
 * very axes, the shoulder moments about the arm's current y1, z1, x1, which
 * are the flexion and abduction axes below only at zero abduction and
 * rotation — the flexion axis here is the trunk's, fixed in ground):
 *   0 shoulder flexion      about −y1 (y1 = arm y, medial at rest)
 *   1 shoulder abduction    about +z1 (z1 = x1 × y1, posterior at rest)
 *   2 shoulder int. rotation about +x1 (the humerus, pointing to the shoulder)
 *   3 elbow flexion         about −g12 (= −y1)
 *   4 pronation             about +f22 (= forearm x)
 *   5 wrist flexion         about −g23 (= forearm y)
 *   6 wrist radial deviation about +h33 (= hand z)
 * Shoulder: an intrinsic y–z–x Cardan sequence from the rest pose
 * R_ground_arm = Rot_Y(−90°) (arm hanging along −Z, y1 = +Y, z1 = −X). Its
 * singularity is at abduction ±90° (humerus horizontal to the side), far
 * from the lift-and-lower (abduction 0) and from forward reaches; the
 * virtual-lab motions keep |abduction| ≤ 60°.
 * Elbow: R_arm_forearm = Rot_y(−flexion) · Rot_z(π/2 − α) · Rot_x(pronation),
 * so g12 · f22 = cos α for every angle (the valgus α of the model).
 * Wrist: R_forearm_hand = Rot_y(−flexion) · Rot_z(radial deviation), so
 * g23 · h33 = 0 for every angle. The model must have the DESIGN §3 axes
 * (g12 = arm y, f22 = forearm x, g23 = forearm y, h33 = hand z); joint
 * points are read from the model. All zero: arm hanging, elbow extended
 * (forearm at the carrying angle α − 90° from the arm), palm forward.
 *
 * Velocities and accelerations are analytic: body angular velocities
 * ω'ᵢ and accelerations ω̇'ᵢ along the chain of relative rotations, then
 * ė = ½ Gᵀ ω', ë = ½ Gᵀ ω̇' − ¼ |ω'|² e (Haug; REFERENCE §4), and the CoM
 * positions, velocities and accelerations along the chain of joints.
 * Euler parameters are composed as products of elementary rotations, so they
 * are continuous along a trajectory (no sign flips).
 *
 * Pure functions: thread-safe, no allocation.
 */
#ifndef ARMDYN_FORWARD_KINEMATICS_H
#define ARMDYN_FORWARD_KINEMATICS_H

#include "armdyn/model.h"
#include "armdyn/status.h"
#include "armdyn/vec.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
  AD_JA_SHOULDER_FLEXION = 0,
  AD_JA_SHOULDER_ABDUCTION,
  AD_JA_SHOULDER_ROTATION,
  AD_JA_ELBOW_FLEXION,
  AD_JA_PRONATION,
  AD_JA_WRIST_FLEXION,
  AD_JA_WRIST_DEVIATION,
  AD_N_JOINT_ANGLES
};

/* Joint-space state at one instant. */
typedef struct {
  double angle[AD_N_JOINT_ANGLES]; /* rad, the order above */
  double rate[AD_N_JOINT_ANGLES];  /* rad/s */
  double accel[AD_N_JOINT_ANGLES]; /* rad/s² */
} AdJointState;

/* Points of the chain, in this order. */
enum { AD_FK_SHOULDER = 0, AD_FK_ELBOW, AD_FK_WRIST, AD_FK_HAND_END, AD_FK_N_POINTS };

typedef struct {
  double q[21];   /* per body (arm, forearm, hand): CoM x, y, z (m, ground), e0..e3 */
  double qd[21];  /* time derivative of q: m/s, 1/s */
  double qdd[21]; /* second derivative of q: m/s², 1/s² */
  AdMat3 R[3];          /* R_ground_body of each body */
  AdVec3 omega[3];      /* rad/s, body angular velocity ω' in the body frame */
  AdVec3 omega_dot[3];  /* rad/s², d/dt of ω' (body-frame components) */
  AdVec3 point[AD_FK_N_POINTS];     /* m, ground: shoulder, elbow, wrist, hand end */
  AdVec3 point_vel[AD_FK_N_POINTS]; /* m/s, ground */
  AdVec3 point_acc[AD_FK_N_POINTS]; /* m/s², ground */
} AdFkResult;

/* Forward kinematics of model `m` at joint state `js` into `out`.
 * AD_ERR_BAD_INPUT (naming the joint) when an angle, rate or acceleration is
 * not finite, or when the model's joint axes are not those of DESIGN §3. */
AdStatus ad_fk_solve(const AdModel *m, const AdJointState *js, AdFkResult *out, AdError *err);

/* Jacobians of the pose with respect to the joint angles at `angle`
 * (rad), for fitting angles to markers (the velocities of a unit rate of
 * angle j, exact):
 *   dq[21 × 7] (row-major, dq[i * 7 + j] = ∂q_i/∂angle_j; m/rad, 1/rad),
 *   domega[3][3 × 7] or NULL: body angular velocity ω'_b (body frame) per
 *   unit rate of angle j, domega[b][k * 7 + j] (rad/rad); a body point s'
 *   then moves by ∂(r_b + A_b s')/∂angle_j = dq_pos_b,j + A_b (ω'_bj × s').
 * Same statuses as ad_fk_solve. */
AdStatus ad_fk_jacobian(const AdModel *m, const double angle[AD_N_JOINT_ANGLES],
                        double dq[AD_NQ * AD_N_JOINT_ANGLES],
                        double domega[3][3 * AD_N_JOINT_ANGLES], AdError *err);

/* Joint angles from the three body orientations (R_ground_body, arm,
 * forearm, hand), for a model of valgus `valgus_rad` (α). Angles are the
 * principal values (flexion, rotation and pronation in (−π, π], abduction
 * in [−π/2, π/2]). off (may be NULL) receives the parts of the relative
 * orientations that the joints cannot produce: off[0] = elbow middle
 * Cardan angle − (π/2 − α) (rad), off[1] = wrist third Cardan angle (rad);
 * both are 0 for consistent orientations. AD_ERR_BAD_INPUT for a matrix that
 * is not finite or not a rotation (|RᵀR − I| > 1e-6, det < 0);
 * AD_ERR_DEGENERATE at the shoulder or elbow gimbal singularity
 * (|middle angle| within 1e-9 of π/2). */
AdStatus ad_fk_angles_from_rotations(const AdMat3 R[3], double valgus_rad,
                                     double angle[AD_N_JOINT_ANGLES], double off[2], AdError *err);

/* The same from generalized coordinates q (21, Euler parameters need not be
 * exactly unit: each set is normalised first). */
AdStatus ad_fk_angles_from_q(const double q[21], double valgus_rad,
                             double angle[AD_N_JOINT_ANGLES], double off[2], AdError *err);

/* Name of joint angle j ("shoulder flexion", …), NULL when out of range. */
const char *ad_fk_angle_name(int j);

#ifdef __cplusplus
}
#endif
#endif
