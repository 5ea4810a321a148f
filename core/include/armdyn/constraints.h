/* constraints.h — the 14 joint constraints Ψ(q) of the arm, their analytic
 * Jacobian Ψq (14×21) and the acceleration right-hand side γ.
 *
 * Pipeline position: used by eq. 30 (Ψqᵀ is the right half of its 21×21
 * matrix), by the forward-dynamics simulator (Ψq q̈ = γ) and by the
 * consistent-kinematics fitter (Ψ = 0, Ψq q̇ = 0, Ψq q̈ = γ).
 *
 * q layout (model.h): q = [x1 y1 z1 e0_1 e1_1 e2_1 e3_1, x2 … e3_2, x3 … e3_3],
 * 21 entries; body i's CoM (m, ground) at 7i, its Euler parameters at 7i+3.
 *
 * Ψ order (14 rows; AD_CONS_* give the first row of each block). Every
 * spherical block is "proximal point − distal point" in ground (m), so its
 * multiplier λ is the force (N, ground) that the proximal body (or the
 * trunk) exerts on the distal body at that joint (see invdyn.h):
 *   0–2   shoulder, spherical:  c − (r1 + A1 s1),   s1 = (+a1, 0, 0) arm
 *   3–5   elbow, spherical:     r1 + A1 p1 − r2 − A2 p2,  p1 = (−b1,0,0), p2 = (+a2,0,0)
 *   6     elbow angle:          (A1 g12) · (A2 f22) − cos α   (dot form, default)
 *                               or the paper's eq. 2–4 squared form (below)
 *   7–9   wrist, spherical:     r2 + A2 w2 − r3 − A3 w3,  w2 = (−b2,0,0), w3 = (+a3,0,0)
 *   10    wrist (cardan) angle: (A2 g23) · (A3 h33)
 *   11–13 normalisations:       e_iᵀ e_i − 1, body i = 1, 2, 3 (Jacobian 2 e_iᵀ)
 *
 * The squared form (paper eq. 2–4): Ψ = |r − g12|², r = Rot(u, α) f22,
 * u = f22 × g12 / |f22 × g12| (ground vectors). For unit vectors it depends
 * on c = g12 · f22 only: Ψ = φ(c) = a² + b² + 2abc with a = cos α − sin α
 * c/√(1−c²), b = sin α/√(1−c²) − 1, and φ(cos α) = φ'(cos α) = 0: its
 * gradient vanishes wherever the constraint holds, so eq. 30 becomes
 * singular (DESIGN §3). It is offered only to show that; AD_ELBOW_SQUARED
 * evaluates φ(c) with c from the (possibly non-unit) A(e) vectors, and its
 * Jacobian row is φ'(c) times the dot-form row (the exact derivative of
 * that definition).
 *
 * All functions are pure, allocation-free and thread-safe; arrays are
 * caller-owned, row-major, outputs first. Euler parameters are used as
 * given (not normalised).
 */
#ifndef ARMDYN_CONSTRAINTS_H
#define ARMDYN_CONSTRAINTS_H

#include "armdyn/model.h"

enum {
  AD_CONS_SHOULDER = 0,
  AD_CONS_ELBOW = 3,
  AD_CONS_ELBOW_ANGLE = 6,
  AD_CONS_WRIST = 7,
  AD_CONS_WRIST_ANGLE = 10,
  AD_CONS_NORM = 11 /* + body index 0..2 */
};

typedef enum {
  AD_ELBOW_DOT = 0,    /* g12 · f22 = cos α (DESIGN §3; use this) */
  AD_ELBOW_SQUARED = 1 /* the paper's eq. 2–4, for demonstration only */
} AdElbowForm;

/* Ψ(q): psi[14] in the order above (m for the spherical rows,
 * dimensionless for the others). */
void ad_constraints_eval(double psi[AD_NCONS], const AdModel *m, const double q[AD_NQ],
                         AdElbowForm form);

/* Ψq = ∂Ψ/∂q: jac[14×21], row-major (jac[r * 21 + c]). Overwrites all of
 * it. Full derivative in the Euler parameters (Haug's B matrices), so it
 * matches finite differences of ad_constraints_eval. */
void ad_constraints_jacobian(double jac[AD_NCONS * AD_NQ], const AdModel *m,
                             const double q[AD_NQ], AdElbowForm form);

/* Ψq q̇ without forming Ψq (dot form): psid[14]; zero for consistent
 * velocities. */
void ad_constraints_velocity(double psid[AD_NCONS], const AdModel *m, const double q[AD_NQ],
                             const double qd[AD_NQ]);

/* γ = −(Ψq q̇)_q q̇ (dot form): gamma[14], so that consistent
 * accelerations satisfy Ψq q̈ = γ. Units: m/s² for spherical rows, 1/s²
 * for the others. */
void ad_constraints_gamma(double gamma[AD_NCONS], const AdModel *m, const double q[AD_NQ],
                          const double qd[AD_NQ]);

#endif
