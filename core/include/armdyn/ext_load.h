/* ext_load.h — a known external load on one body of the arm (a force and a
 * moment at a point of it, and/or a point mass held there) and eq. 30 with
 * that load.
 *
 * Pipeline position: inverse dynamics (invdyn.h). Used by the analysis to
 * model an object held in the hand (AdAnalysisOptions.hand_load) and by the
 * car-control demand (controls.h): the joint torques that hold the hand at
 * a control and push on it.
 *
 * Generalised force of a force f (ground frame, N) applied at the body
 * point s' (body frame, m, from the CoM) and of a moment n (ground, N·m),
 * from virtual work [derived, REFERENCE §4 notation]: the point moves by
 * δr + A (δπ' × s') with δπ' = 2 G δe, so
 *     f · δP + n · A δπ' = f · δr + (s̃' Aᵀ f + Aᵀ n) · 2 G δe,
 * i.e.  Q_r += f,   Q_p += 2 Gᵀ (s̃' Aᵀ f + Aᵀ n)
 * (the body's "2 Gᵀ n'" rule of eom.h with n' the load's moment about the
 * CoM in body coordinates). It enters eq. 30 on the right-hand side:
 *     [R  Ψqᵀ] {T; −λ} = M q̈ − Fw − Fc − Q_load.
 * A point mass m_l held at s' is the force f = m_l (g − a_P), a_P the
 * point's acceleration from q, q̇, q̈ (a_P = r̈ + A (ω̇' × s' + ω' × (ω' ×
 * s')), ω' = 2 G ė, ω̇' = 2 G ë): its weight and its inertia, with no
 * rotational inertia of its own.
 *
 * Implementation: since M is block diagonal and invertible on the range of
 * Q_load (Q_p ⊥ e), M⁻¹ Q_load is explicit (Δr̈ = f/m, Δë = ½ Gᵀ J⁻¹ n'),
 * and eq. 30 is solved by either solver of invdyn.h at q̈ − M⁻¹ Q_load: the
 * very same linear system, no second factorisation.
 *
 * Pure, allocation-free, thread-safe.
 */
#ifndef ARMDYN_EXT_LOAD_H
#define ARMDYN_EXT_LOAD_H

#include "armdyn/invdyn.h"
#include "armdyn/model.h"
#include "armdyn/status.h"
#include "armdyn/vec.h"

typedef struct {
  int body;          /* AD_BODY_* the load acts on (default AD_BODY_HAND) */
  AdVec3 offset_m;   /* m, body frame: the point of application measured from the
                        body's distal point (−b, 0, 0) — for the hand, its end mid(MC2, MC5),
                        the point whose path the analysis reports; (0, 0, 0) = that point */
  AdVec3 force_N;    /* N, ground frame: force applied TO the body */
  AdVec3 moment_Nm;  /* N·m, ground frame: pure moment applied to the body */
  double mass_kg;    /* kg, ≥ 0: a point mass held at the point (weight + inertia) */
} AdExtLoad;

/* No load, on the hand, at its end. */
AdExtLoad ad_ext_load_none(void);

/* 1 when the load is not zero (a force, moment or mass). */
int ad_ext_load_active(const AdExtLoad *load);

/* The load mirrored through the sagittal plane (Y → −Y), for a left arm
 * analysed as a right one: force and offset Y negated; the moment, an axial
 * vector, becomes (−n_x, n_y, −n_z). */
AdExtLoad ad_ext_load_mirrored(const AdExtLoad *load);

/* The body point of application, m, body frame from the CoM. */
AdVec3 ad_ext_load_point(const AdModel *m, const AdExtLoad *load);

/* Q_load of the header comment: Q[21] (model.h layout) overwritten. qd and
 * qdd are needed only for a point mass (may be NULL when mass_kg = 0). */
void ad_ext_load_generalised(double Q[AD_NQ], const AdModel *m, const double q[AD_NQ],
                             const double qd[AD_NQ], const double qdd[AD_NQ],
                             const AdExtLoad *load);

/* Eq. 30 with the load: as ad_invdyn_frame() (same statuses; also
 * AD_ERR_BAD_INPUT for a non-finite load, a negative mass or a bad body
 * index). The torques and λ are those that move the arm as given WHILE the
 * load acts, so ad_joint_moments() of the result gives the clinical
 * moments including the load. load NULL = no load. */
AdStatus ad_invdyn_load_frame(AdInvdynResult *out, const AdModel *m, AdInvdynWork *w,
                              AdInvdynSolver solver, const double q[AD_NQ],
                              const double qd[AD_NQ], const double qdd[AD_NQ],
                              const AdExtLoad *load, AdError *err);

#endif
