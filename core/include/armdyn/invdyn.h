/* invdyn.h — inverse dynamics of the arm: paper eq. 30 per frame,
 *   [R  Ψqᵀ] {T; −λ} = M q̈ − Fw − Fc,
 * solved for the 7 joint-torque components T and the 14 multipliers λ.
 *
 * Pipeline position: the last core stage of an analysis; it takes q, q̇, q̈
 * (kinematics/, or a K.csv file through kinematics_csv.h) and the model
 * (model.h), and feeds joint_moments.h, the metrics and the reports.
 *
 * Two solvers give the same numbers (tested to ≤ 1e-10 relative):
 *  - AD_SOLVER_DENSE, the reference: assembles the 21×21 matrix (eom.h,
 *    constraints.h) and solves it with LAPACK's LU (dgetrf/dgecon/dgetrs).
 *    rcond is LAPACK's reciprocal 1-norm condition number of the 21×21.
 *  - AD_SOLVER_FAST: the same linear system eliminated body by body from
 *    the hand inwards. Each body's translational rows give its proximal
 *    spherical reaction; premultiplying its 4 Euler-parameter rows by
 *    [G; eᵀ] splits them into 3 torque-space equations (unknowns: the two
 *    proximal torque components and the angle-constraint multiplier, a
 *    3×3 system; for the arm, T10 directly) and one equation along e that
 *    gives the normalisation multiplier. No LAPACK, no allocation. rcond
 *    is the smaller reciprocal 1-norm condition number of the elbow and
 *    wrist 3×3 blocks with unit-norm columns (a dimensionless geometric
 *    measure, ≈ 0.36 |cos(wrist flexion)| near the singularity below).
 * The one singular geometry of eq. 30 with the dot form: wrist flexion at
 * ±90°, where the axis h23 (forearm z) of T32z2 is perpendicular to the
 * hand's h33, so T32z2 and the wrist angle-constraint moment act along the
 * same direction (the elbow block never degenerates: its axes stay α
 * apart). The two rcond values are different quantities; `near_singular`
 * is set by each solver against its own threshold below, both calibrated
 * (tests/core/dynamics/test_invdyn.c) to the same geometry: wrist flexion
 * within ≈ 0.6° of ±90°, where |cos| < 0.01 and errors in the data are
 * amplified ≈ 100× in T32z2: such frames must be flagged, not plotted.
 *
 * Outputs (AdInvdynResult):
 *  torque[7], N·m, eq. 27 order [T10x1, T10y1, T10z1, T12y1, T21x2, T32y2,
 *   T32z2] with the signs of eqs. 14–24 (DESIGN §3): T10 = moment on the
 *   arm from the trunk in arm coordinates; T12y1 acts +g12 on the arm and
 *   −g12 on the forearm; T21x2 +f22 on the forearm, −f22 on the arm;
 *   T32y2, T32z2 +g23, +h23 (forearm axes) on the forearm, − on the hand.
 *  lambda[14], in the Ψ order of constraints.h:
 *   [0..2]  force on the arm from the trunk at the shoulder, N, ground;
 *   [3..5]  force on the forearm from the arm at the elbow, N, ground;
 *   [6]     elbow angle multiplier, N·m: the constraint moment on the
 *           forearm is λ6 g12 × f22 (ground vectors);
 *   [7..9]  force on the hand from the forearm at the wrist, N, ground;
 *   [10]    wrist angle multiplier, N·m: moment on the hand λ10 g23 × h33;
 *   [11..13] normalisation multipliers of bodies 1..3 (N·m; with the full
 *           Euler-parameter Jacobians used here they include the e-parts of
 *           the joint terms, see the tests for the ω'ᵀJω' identity).
 *
 * Inputs are used as given (no normalisation), so the paper's "direct
 * substitution" of measured data (its §6.5) is reproduced; q, q̇, q̈ must be
 * finite and each |e_i| within AD_INVDYN_EULER_NORM_TOL of 1.
 * The model and inputs are read-only; all writes go to `out` and the
 * caller's workspace, so threads need one workspace each.
 */
#ifndef ARMDYN_INVDYN_H
#define ARMDYN_INVDYN_H

#include <stddef.h>

#include "armdyn/constraints.h"
#include "armdyn/model.h"

typedef enum {
  AD_SOLVER_FAST = 0,  /* block elimination (for analyses; the CLI defaults to dense) */
  AD_SOLVER_DENSE = 1  /* 21×21 LAPACK LU, the reference */
} AdInvdynSolver;

/* Largest accepted | |e_i| − 1 | of the input Euler parameters. */
#define AD_INVDYN_EULER_NORM_TOL 1e-3

/* near_singular thresholds on rcond (see the header comment). */
#define AD_INVDYN_RCOND_MIN_DENSE 2e-3
#define AD_INVDYN_RCOND_MIN_FAST 3.6e-3

typedef struct {
  double torque[AD_NTORQUE]; /* N·m, eq. 27 order (above) */
  double lambda[AD_NCONS];   /* Ψ order (above) */
  double rcond;              /* solver's reciprocal condition number (above) */
  int near_singular;         /* 1 when rcond < the solver's threshold */
} AdInvdynResult;

/* Per-thread scratch of the dense solver (the fast one needs none but
 * takes the same argument). Plain storage: declare one (it is ≈ 5 kB) or
 * allocate it; no init or free needed. */
typedef struct {
  double a[AD_NQ * AD_NQ];          /* [R Ψqᵀ], then its LU factors */
  double jac[AD_NCONS * AD_NQ];     /* Ψq */
  double r[AD_NQ * AD_NTORQUE];     /* R */
  double rhs[AD_NQ];                /* M q̈ − Fw − Fc, then {T; −λ} */
  double tmp[AD_NQ];
  int ipiv[AD_NQ];
} AdInvdynWork;

/* One frame. q, qd, qdd: 21 each (q layout of model.h). Returns AD_OK;
 * AD_ERR_BAD_INPUT (err names the coordinate) for a non-finite input or
 * Euler parameters far from unit length; AD_ERR_SINGULAR when the system
 * is exactly singular (out is then zeroed, near_singular = 1, rcond = 0).
 * err may be NULL. */
AdStatus ad_invdyn_frame(AdInvdynResult *out, const AdModel *m, AdInvdynWork *w,
                         AdInvdynSolver solver, const double q[AD_NQ], const double qd[AD_NQ],
                         const double qdd[AD_NQ], AdError *err);

/* A whole trial of n frames: q, qd, qdd are n×21 row-major, out has n
 * entries. Stops at the first failing frame, returning its status with
 * err->frame set (0-based) and the frame named in the message. */
AdStatus ad_invdyn_trial(AdInvdynResult *out, const AdModel *m, AdInvdynSolver solver, size_t n,
                         const double *q, const double *qd, const double *qdd, AdError *err);

/* "fast" / "dense" ⇄ AdInvdynSolver. Parse returns AD_ERR_BAD_INPUT for
 * anything else. */
const char *ad_invdyn_solver_name(AdInvdynSolver solver);
AdStatus ad_invdyn_solver_parse(const char *name, AdInvdynSolver *solver);

/* Joint reaction forces from a result, N, ground frame, each the force the
 * proximal segment (the trunk for the shoulder) exerts on the distal one:
 * force[0] shoulder (on the arm), [1] elbow (on the forearm), [2] wrist
 * (on the hand). */
void ad_invdyn_reactions(AdVec3 force[3], const AdInvdynResult *r);

/* Internal entry points (same contract as ad_invdyn_frame without the
 * input checks), exposed for the benchmark and the solver tests. */
AdStatus ad_invdyn_solve_dense(AdInvdynResult *out, const AdModel *m, AdInvdynWork *w,
                               const double q[AD_NQ], const double qd[AD_NQ],
                               const double qdd[AD_NQ]);
AdStatus ad_invdyn_solve_fast(AdInvdynResult *out, const AdModel *m, const double q[AD_NQ],
                              const double qd[AD_NQ], const double qdd[AD_NQ]);

#endif
