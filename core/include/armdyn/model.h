/* model.h — the three-body arm model as data (DESIGN §3, paper §4–5).
 *
 * Pipeline position: built once (from anthropometry/ and the static trial,
 * or ad_model_paper()), then read by constraints, eq. 30, the simulator and
 * the consistent-kinematics fitter. An AdModel is plain data, owned by the
 * caller, immutable after ad_model_init() and shareable between threads.
 *
 * Bodies: 0 = arm (upper arm, the paper's body 1), 1 = forearm (body 2),
 * 2 = hand (body 3). Body frame: origin at the centre of mass; x (f) along
 * the long axis pointing towards the proximal joint; proximal joint at
 * (+a, 0, 0), distal joint at (−b, 0, 0); inertia diag(Jxx, Jyy, Jzz) in
 * that frame. For the arm, y (g) is the elbow flexion axis. Right arm:
 * y points medially, z = x × y (a left arm is mirrored first, DESIGN §4).
 *
 * Generalised coordinates (used by every dynamics function), 21 doubles:
 *   q = [x1 y1 z1 e0_1 e1_1 e2_1 e3_1,  x2 … e3_2,  x3 … e3_3]
 * body i (0-based) starts at 7 i: its CoM position in ground (m), then its
 * Euler parameters (e0 scalar). q̇, q̈ have the same layout (m/s, 1/s; m/s²,
 * 1/s²). AD_Q_POS(i) and AD_Q_EUL(i) give the offsets.
 */
#ifndef ARMDYN_MODEL_H
#define ARMDYN_MODEL_H

#include "armdyn/euler.h"
#include "armdyn/status.h"
#include "armdyn/vec.h"

#define AD_N_BODIES 3
#define AD_NQ 21      /* generalised coordinates */
#define AD_NCONS 14   /* constraints Ψ (see constraints.h) */
#define AD_NTORQUE 7  /* torque components T of eq. 27 */
#define AD_Q_POS(i) (7 * (i))
#define AD_Q_EUL(i) (7 * (i) + 3)

#ifndef AD_PI
#define AD_PI 3.14159265358979323846
#endif

enum { AD_BODY_ARM = 0, AD_BODY_FOREARM = 1, AD_BODY_HAND = 2 };

/* Inertial and geometric parameters of one segment (the paper's Table II
 * row). */
typedef struct {
  double mass;    /* kg, > 0 */
  double a;       /* m, CoM to the proximal joint along +x, > 0 */
  double b;       /* m, CoM to the distal joint along −x, > 0 */
  /* kg·m², principal moments of inertia about the CoM in the body frame;
   * each > 0 and satisfying the triangle inequality. Same field layout as
   * AdSegmentParams of anthropometry.h. */
  double Jxx; /* about the long axis x */
  double Jyy; /* about y (flexion axis) */
  double Jzz; /* about z = x × y */
} AdBodyParams;

typedef struct {
  AdBodyParams body[AD_N_BODIES];

  /* Joint points, m, each in the frame of the body it belongs to. */
  AdVec3 shoulder_arm;  /* arm frame: the arm's point at the shoulder centre, (+a1, 0, 0) */
  AdVec3 elbow_arm;     /* arm frame: (−b1, 0, 0) */
  AdVec3 elbow_forearm; /* forearm frame: (+a2, 0, 0) */
  AdVec3 wrist_forearm; /* forearm frame: (−b2, 0, 0) */
  AdVec3 wrist_hand;    /* hand frame: (+a3, 0, 0) */

  /* Joint axes, unit vectors, each in the frame named. */
  AdVec3 g12;         /* arm frame: elbow flexion axis (arm y) */
  AdVec3 f22;         /* forearm frame: pronation axis (forearm x) */
  AdVec3 g23;         /* forearm frame: wrist flexion axis (forearm y) */
  AdVec3 h23;         /* forearm frame: axis of T32z2 (forearm z), ⊥ g23 */
  AdVec3 h33;         /* hand frame: wrist deviation axis (hand z) */

  double alpha;       /* rad, valgus angle between g12 and f22 (≈ 95°) */
  double cos_alpha;   /* cos(alpha), set by ad_model_init */

  AdVec3 gravity;         /* m/s², ground frame (paper: (0, 0, −9.81)) */
  AdVec3 shoulder_centre; /* m, ground frame, fixed */
} AdModel;

/* Accessors of the q layout (also for q̇, q̈): body i's position block and
 * Euler-parameter block. */
static inline AdVec3 ad_q_pos(const double *q, int i)
{
  return ad_v3(q[AD_Q_POS(i)], q[AD_Q_POS(i) + 1], q[AD_Q_POS(i) + 2]);
}
static inline AdQuat ad_q_eul(const double *q, int i)
{
  const double *p = q + AD_Q_EUL(i);
  return ad_quat(p[0], p[1], p[2], p[3]);
}
static inline void ad_q_set_pos(double *q, int i, AdVec3 r)
{
  q[AD_Q_POS(i)] = r.x;
  q[AD_Q_POS(i) + 1] = r.y;
  q[AD_Q_POS(i) + 2] = r.z;
}
static inline void ad_q_set_eul(double *q, int i, AdQuat e)
{
  for (int k = 0; k < 4; k++)
    q[AD_Q_EUL(i) + k] = e.e[k];
}

/* Builds a model from three segment parameter sets (arm, forearm, hand),
 * the valgus angle alpha (rad), gravity (m/s², ground) and the shoulder
 * centre (m, ground), with the geometry of DESIGN §3: joint points on the
 * body x axes at ±a, ±b; g12 = arm y, f22 = forearm x, g23 = forearm y,
 * h23 = forearm z, h33 = hand z. Callers that measured other axes may edit
 * the fields afterwards and call ad_model_validate() again.
 * AD_ERR_BAD_INPUT (naming the parameter) when validation fails. */
AdStatus ad_model_init(AdModel *m, const AdBodyParams bodies[AD_N_BODIES], double alpha,
                       AdVec3 gravity, AdVec3 shoulder_centre, AdError *err);

/* The paper's model: Table II, α = 95°, g = 9.81 m/s² along −Z, shoulder
 * centre at the ground origin. Never fails. */
void ad_model_paper(AdModel *m);

/* The paper's Table II row of body i (AD_BODY_*). */
AdBodyParams ad_model_paper_body(int i);

/* Checks every field: finite; mass, a, b, inertias > 0; inertia triangle
 * inequality (to 1e-9 relative); axes of unit length (1e-9); g23 ⊥ h23;
 * 0 < alpha < π and cos_alpha = cos(alpha). AD_ERR_BAD_INPUT with the
 * offending field named in err. */
AdStatus ad_model_validate(const AdModel *m, AdError *err);

/* Total mass of the three bodies, kg. */
double ad_model_total_mass(const AdModel *m);

#endif
