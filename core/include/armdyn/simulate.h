/* simulate.h — forward dynamics of the arm model: given the 7 joint torques
 * (eq. 27 order and signs), integrate the motion.
 *
 * Pipeline position: the virtual lab's second source of ground truth
 * (DESIGN §3c): torques → q, q̇, q̈ → (markers, cameras …) → the analysis,
 * whose torques must come back. It uses exactly the terms of eq. 30
 * (eom.h, constraints.h), solved the other way round: per evaluation
 *
 *   [ M   Ψqᵀ ] [ q̈ ]   [ Fw + Fc + R T ]
 *   [ Ψq  0   ] [ λ  ] = [ γ             ]      (35×35, LU with pivoting)
 *
 * (eq. 29: R T − Ψqᵀ λ = M q̈ − Fw − Fc, so λ is the same multiplier that
 * eq. 30 returns). The integrator solves it by a Schur complement: adding
 * e eᵀ ë = −e ėᵀė (the normalisation rows of Ψq q̈ = γ) to the Euler-
 * parameter rows makes the block-diagonal M̃ = M + diag(0, e eᵀ) invertible
 * in closed form, then (Ψq M̃⁻¹ Ψqᵀ) λ = Ψq M̃⁻¹ Q − γ (14×14) and
 * q̈ = M̃⁻¹ (Q − Ψqᵀ λ) — about 3× cheaper than the dense 35×35 LU, which
 * stays as the reference it is tested against. Integration: classical fixed-step Runge–Kutta 4 on
 * (q, q̇). Stabilisation: coordinate projection after every step (not
 * Baumgarte) — q is moved back onto Ψ(q) = 0 by minimum-norm Gauss–Newton
 * steps Δq = −Ψqᵀ (Ψq Ψqᵀ)⁻¹ Ψ, then q̇ onto Ψq q̇ = 0 the same way. This
 * keeps the drift at rounding level without tuning; each sample reports
 * the drift left and the size of the corrections made since the previous
 * sample, so a too-large step shows up.
 *
 * Threads: a run uses only its arguments and stack storage (no
 * allocation); several runs may proceed in parallel on a shared model.
 */
#ifndef ARMDYN_SIMULATE_H
#define ARMDYN_SIMULATE_H

#include <stddef.h>

#include "armdyn/model.h"
#include "armdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Torques at time t (s) and state q, q̇ (21 each): torque[7], N·m, eq. 27
 * order. Return AD_OK, or any status to stop the run (it is passed on). */
typedef AdStatus (*AdSimTorqueFn)(void *user, double t, const double q[AD_NQ],
                                  const double qd[AD_NQ], double torque[AD_NTORQUE]);

typedef struct {
  double step;           /* s, RK4 step (> 0); lowered so that it divides the sample interval */
  AdSimTorqueFn torque;  /* torque callback, or NULL */
  void *user;            /* passed to `torque` */
  /* Used when torque == NULL: n_table samples × 7 (N·m, row-major) at
   * table_rate_hz from t0, interpolated linearly and held beyond the ends.
   * Both NULL: zero torques (a passive arm). */
  const double *torque_table;
  size_t n_table;
  double table_rate_hz;
  int project;           /* 1: coordinate projection after each step (default); 0: none */
} AdSimOptions;

/* step 1e-3 s, no torques, projection on. */
AdSimOptions ad_sim_default_options(void);

typedef struct {
  double t;                  /* s */
  double q[AD_NQ];           /* generalised coordinates (model.h layout) */
  double qd[AD_NQ];          /* their rates */
  double qdd[AD_NQ];         /* their accelerations, from the forward solve at (t, q, q̇) */
  double torque[AD_NTORQUE]; /* N·m, the torques applied at t */
  double lambda[AD_NCONS];   /* Lagrange multipliers at t (eq. 29 sign) */
  double drift_pos;          /* max |Ψ_k(q)| (m or dimensionless) */
  double drift_vel;          /* max |(Ψq q̇)_k| */
  double correction;         /* max |Δq| of the projections since the previous sample */
  double kinetic;            /* J, ½ q̇ᵀ M q̇ */
  double potential;          /* J, −Σ m_i g · r_i (zero at the ground origin) */
} AdSimSample;

/* Integrates model `m` from (t0, q0, qd0) and writes n_samples samples at
 * sample_rate_hz into out (caller-owned, n_samples entries); out[0] is the
 * initial state after projection. q0, qd0 must be consistent to 1e-6
 * (|Ψ|, |Ψq q̇|) — ad_fk_solve() gives such a state from joint angles.
 * Returns AD_OK; AD_ERR_BAD_INPUT for bad options, a non-finite or
 * inconsistent initial state, or a non-finite torque (the message names
 * the time); AD_ERR_SINGULAR when the augmented matrix cannot be
 * factorised; AD_ERR_NO_CONVERGE when the projection fails or the state
 * stops being finite (the message names the time). On error the samples
 * before the failure are valid, *n_done (may be NULL) says how many. */
AdStatus ad_sim_run(const AdModel *m, const AdSimOptions *opt, double t0, const double q0[AD_NQ],
                    const double qd0[AD_NQ], double sample_rate_hz, size_t n_samples,
                    AdSimSample *out, size_t *n_done, AdError *err);

/* One forward-dynamics evaluation by the dense 35×35 LU (the reference):
 * q̈ and λ at (q, q̇) under torques T.
 * qdd[21], lambda[14] (may be NULL). AD_ERR_SINGULAR when the augmented
 * matrix is singular; rcond (may be NULL) receives its reciprocal
 * condition number. */
AdStatus ad_sim_accelerations(double qdd[AD_NQ], double lambda[AD_NCONS], double *rcond,
                              const AdModel *m, const double q[AD_NQ], const double qd[AD_NQ],
                              const double torque[AD_NTORQUE]);

/* The same q̈ and λ by the Schur complement described above (what the
 * integrator uses). AD_ERR_SINGULAR when Ψq M̃⁻¹ Ψqᵀ is singular. */
AdStatus ad_sim_accelerations_schur(double qdd[AD_NQ], double lambda[AD_NCONS], const AdModel *m,
                                    const double q[AD_NQ], const double qd[AD_NQ],
                                    const double torque[AD_NTORQUE]);

#ifdef __cplusplus
}
#endif
#endif
