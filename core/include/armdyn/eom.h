/* eom.h — the terms of the equations of motion in Euler parameters:
 * mass matrix M (paper eq. 5–6), weight Fw (eq. 10–11), quadratic-velocity
 * forces Fc (eq. 7–9) and the 21×7 torque matrix R (eq. 12–25).
 *
 * Pipeline position: assembled by eq. 30 (invdyn.h) and by the forward
 * simulator, from the model (model.h) and a state q, q̇ (q layout in
 * model.h: body i's CoM position at 7i, its Euler parameters at 7i+3).
 *
 *   M    = diag(M_1, M_2, M_3), M_i = diag(m_i I3, 4 G_iᵀ J_i G_i)   (21×21)
 *   Fw_i = (m_i g, 0_4)                                   (N; g in ground)
 *   Fc_i = (0_3, 8 Ġ_iᵀ J_i Ġ_i e_i) with Ġ_i = G(ė_i)     (REFERENCE §0.1)
 *   R T  : generalised force of the joint torques T (eq. 27 order
 *          [T10x1, T10y1, T10z1, T12y1, T21x2, T32y2, T32z2], N·m), columns
 *          as eqs. 14–24 read one by one (eq. 26 has sign slips; DESIGN §3):
 *     T10x1, T10y1, T10z1: 2 G1ᵀ x1, 2 G1ᵀ y1, 2 G1ᵀ z1 on the arm (arm axes),
 *     T12y1: +2 G1ᵀ g12 on the arm, −2 G2ᵀ A2ᵀ A1 g12 on the forearm,
 *     T21x2: +2 G2ᵀ f22 on the forearm, −2 G1ᵀ A1ᵀ A2 f22 on the arm,
 *     T32y2: +2 G2ᵀ g23 on the forearm, −2 G3ᵀ A3ᵀ A2 g23 on the hand,
 *     T32z2: +2 G2ᵀ h23 on the forearm, −2 G3ᵀ A3ᵀ A2 h23 on the hand.
 *   A torque n' in body coordinates gives the generalised force 2 Gᵀ n'.
 *
 * Everything is evaluated at the e given (A(e) and G(e) are not
 * normalised). Pure, allocation-free, thread-safe; caller-owned row-major
 * arrays, outputs first.
 */
#ifndef ARMDYN_EOM_H
#define ARMDYN_EOM_H

#include "armdyn/model.h"

/* M(q): mass[21×21] row-major, overwritten entirely. kg for the
 * translational blocks, kg·m² for the Euler-parameter blocks. */
void ad_eom_mass_matrix(double mass[AD_NQ * AD_NQ], const AdModel *m, const double q[AD_NQ]);

/* M(q) q̈ without forming M: out[21]. */
void ad_eom_mass_times(double out[AD_NQ], const AdModel *m, const double q[AD_NQ],
                       const double qdd[AD_NQ]);

/* Fw: out[21] (N in the translational rows, 0 in the others). */
void ad_eom_weight(double out[AD_NQ], const AdModel *m);

/* Fc(q, q̇): out[21] (0 in the translational rows). */
void ad_eom_quadratic_velocity(double out[AD_NQ], const AdModel *m, const double q[AD_NQ],
                               const double qd[AD_NQ]);

/* R(q): r[21×7] row-major (r[row * 7 + col]), overwritten entirely. */
void ad_eom_torque_matrix(double r[AD_NQ * AD_NTORQUE], const AdModel *m, const double q[AD_NQ]);

/* R(q) T without forming R: out[21]. torque: 7 components, N·m. */
void ad_eom_torque_force(double out[AD_NQ], const AdModel *m, const double q[AD_NQ],
                         const double torque[AD_NTORQUE]);

#endif
