/* chain.c — the arm as a kinematic chain whose shoulder is a free
 * orientation (Euler parameters) instead of three Cardan angles: pose,
 * marker Jacobian, velocities and accelerations (kin_internal.h).
 *
 * Pipeline position: the parametrisation in which the consistent path
 * (consistent.c) fits the model to the smoothed markers and projects their
 * velocities and accelerations. The elbow and wrist follow
 * forward_kinematics.h exactly (R_arm_forearm = Rot_y(−flexion) ·
 * Rot_z(π/2 − α) · Rot_x(pronation), R_forearm_hand = Rot_y(−flexion) ·
 * Rot_z(deviation)), so g12 · f22 = cos α and g23 · h33 = 0 hold by
 * construction; the shoulder has no Cardan sequence, hence no gimbal lock
 * at 90° of abduction (the tests compare everything with ad_fk_solve).
 *
 * Velocities (ground): Ω1 = ω1, Ω2 = Ω1 + θ̇3 a3 + θ̇4 a4,
 * Ω3 = Ω2 + θ̇5 a5 + θ̇6 a6, with a3 = −y1, a4 = x2, a5 = −y2, a6 = z3
 * (each fixed in the body named, so ȧ = Ω_body × a); accelerations
 * Ω̇2 = ω̇1 + θ̈3 a3 + θ̇3 Ω1 × a3 + θ̈4 a4 + θ̇4 Ω2 × a4 and likewise for
 * the hand; a point p of body s with proximal joint P:
 * ṗ = Ṗ + Ω × (p − P), p̈ = P̈ + Ω̇ × (p − P) + Ω × (Ω × (p − P)).
 */
#include "kin_internal.h"
#include "rts_taylor.h"

#include <math.h>

/* p ⊗ (c, s e_k): p turned by the angle 2 atan2(s, c) about its own axis
 * k (the product with an elementary quaternion, written out). */
static AdQuat mul_elem(AdQuat p, int k, double c, double s)
{
  double p0 = p.e[0], x = p.e[1], y = p.e[2], z = p.e[3];
  switch (k) {
  case 0:
    return ad_quat(c * p0 - s * x, c * x + s * p0, c * y + s * z, c * z - s * y);
  case 1:
    return ad_quat(c * p0 - s * y, c * x - s * z, c * y + s * p0, c * z + s * x);
  default:
    return ad_quat(c * p0 - s * z, c * x + s * y, c * y - s * x, c * z + s * p0);
  }
}

static AdQuat turn(AdQuat p, int k, double th)
{
  return mul_elem(p, k, cos(0.5 * th), sin(0.5 * th));
}

static inline AdVec3 marker_body(const AdModel *m, const AdStaticTrial *st, int s, int k)
{
  return ad_v3_add(st->marker_anat[s][k], ad_v3(m->body[s].a, 0, 0));
}

AdVec3 kin_marker_body(const AdModel *m, const AdStaticTrial *st, int s, int k)
{
  return marker_body(m, st, s, k);
}

/* cos and sin of (π/2 − α)/2, the fixed turn of the forearm's frame, for
 * the last α asked on this thread (the values turn() would compute: the
 * per-frame pose is evaluated about 4 times per frame with one α). */
static void carrying_turn(double alpha, double *c, double *s)
{
  static _Thread_local double last_alpha = NAN, last_c, last_s;
  if (!(alpha == last_alpha)) {
    double th = AD_PI / 2 - alpha;
    last_c = cos(0.5 * th);
    last_s = sin(0.5 * th);
    last_alpha = alpha;
  }
  *c = last_c;
  *s = last_s;
}

static RTS_ALWAYS_INLINE void pose_body(KinPose *p, const AdModel *m, AdQuat e1,
                                        const double th[4], const KinTurns *use, KinTurns *t)
{
  p->e[0] = e1;
  AdQuat e2;
  double c2, s2, c3, s3;
  if (use) {
    /* The same e1, th[0], th[2], th[3] as when use was filled: the same bits. */
    e2 = use->e2;
    c2 = use->c2, s2 = use->s2, c3 = use->c3, s3 = use->s3;
  } else {
    e2 = turn(e1, 1, -th[0]);
    double ca, sa;
    carrying_turn(m->alpha, &ca, &sa);
    e2 = mul_elem(e2, 2, ca, sa);
    c2 = cos(0.5 * -th[2]), s2 = sin(0.5 * -th[2]);
    c3 = cos(0.5 * th[3]), s3 = sin(0.5 * th[3]);
    if (t) {
      t->e2 = e2;
      t->c2 = c2, t->s2 = s2, t->c3 = c3, t->s3 = s3;
    }
  }
  p->e[1] = turn(e2, 0, th[1]);
  p->e[2] = mul_elem(mul_elem(p->e[1], 1, c2, s2), 2, c3, s3);
  const AdVec3 prox[3] = {m->shoulder_arm, m->elbow_forearm, m->wrist_hand};
  const AdVec3 dist[3] = {m->elbow_arm, m->wrist_forearm, ad_v3(-m->body[2].b, 0, 0)};
  p->joint[0] = m->shoulder_centre;
  for (int s = 0; s < 3; s++) {
    p->R[s] = ad_quat_to_rot(p->e[s]);
    p->com[s] = ad_v3_sub(p->joint[s], ad_m3_mul_v(p->R[s], prox[s]));
    p->joint[s + 1] = ad_v3_add(p->com[s], ad_m3_mul_v(p->R[s], dist[s]));
  }
  p->axis[0] = ad_v3(1, 0, 0);
  p->axis[1] = ad_v3(0, 1, 0);
  p->axis[2] = ad_v3(0, 0, 1);
  p->axis[3] = ad_v3_scale(ad_m3_col(p->R[0], 1), -1.0);
  p->axis[4] = ad_m3_col(p->R[1], 0);
  p->axis[5] = ad_v3_scale(ad_m3_col(p->R[1], 1), -1.0);
  p->axis[6] = ad_m3_col(p->R[2], 2);
}

void kin_pose_turns(KinPose *p, const AdModel *m, AdQuat e1, const double th[4],
                    const KinTurns *use, KinTurns *t)
{
  pose_body(p, m, e1, th, use, t);
}

void kin_pose(KinPose *p, const AdModel *m, AdQuat e1, const double th[4])
{
  kin_pose_turns(p, m, e1, th, NULL, NULL);
}

/* The joint centre (index into KinPose.joint) each velocity coordinate
 * turns about. */
static const int centre_of[KIN_NV] = {0, 0, 0, 1, 1, 2, 2};

/* The 3 markers of segment s (ncol: the coordinates it moves with, 3, 5
 * or 7) into pred and, if jac is not NULL, their rows of the Jacobian.
 * Always inlined with constant s, ncol and jac's nullness (kin_markers), so
 * that the loops unroll and the branches go (issue 9's ≤ 2 ms; the same
 * operations on the same numbers, so the same bits). */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void segment_markers(AdVec3 *pred, double *jac, const KinPose *p, const AdModel *m,
                                   const AdStaticTrial *st, int s, int ncol)
{
  for (int k = 0; k < 3; k++) {
    int i = 3 * s + k;
    AdVec3 x = ad_v3_add(p->com[s], ad_m3_mul_v(p->R[s], marker_body(m, st, s, k)));
    pred[i] = x;
    if (!jac)
      continue;
    /* A marker moves with the coordinates of its segment and the proximal
     * ones; the shoulder's 3 axes are the ground axes (e_j × r written out). */
    double *r0 = jac + 3 * i * KIN_NV, *r1 = r0 + KIN_NV, *r2 = r1 + KIN_NV;
    AdVec3 r = ad_v3_sub(x, p->joint[0]);
    r0[0] = 0.0, r1[0] = -r.z, r2[0] = r.y;
    r0[1] = r.z, r1[1] = 0.0, r2[1] = -r.x;
    r0[2] = -r.y, r1[2] = r.x, r2[2] = 0.0;
    for (int j = 3; j < KIN_NV; j++) {
      AdVec3 c = j < ncol ? ad_v3_cross(p->axis[j], ad_v3_sub(x, p->joint[centre_of[j]]))
                          : ad_v3(0, 0, 0);
      r0[j] = c.x;
      r1[j] = c.y;
      r2[j] = c.z;
    }
  }
}

static RTS_ALWAYS_INLINE void markers_body(AdVec3 pred[AD_N_DYN_MARKERS], double *jac,
                                           const KinPose *p, const AdModel *m,
                                           const AdStaticTrial *st)
{
  if (jac) {
    segment_markers(pred, jac, p, m, st, 0, 3);
    segment_markers(pred, jac, p, m, st, 1, 5);
    segment_markers(pred, jac, p, m, st, 2, KIN_NV);
  } else {
    segment_markers(pred, NULL, p, m, st, 0, 3);
    segment_markers(pred, NULL, p, m, st, 1, 5);
    segment_markers(pred, NULL, p, m, st, 2, KIN_NV);
  }
}

void kin_markers(AdVec3 pred[AD_N_DYN_MARKERS], double *jac, const KinPose *p, const AdModel *m,
                 const AdStaticTrial *st)
{
  markers_body(pred, jac, p, m, st);
}

#if RTS_AVX2
RTS_TARGET_AVX2 static void pose_markers_avx2(KinPose *p, AdVec3 pred[AD_N_DYN_MARKERS],
                                              double *jac, const AdModel *m,
                                              const AdStaticTrial *st, AdQuat e1,
                                              const double th[4])
{
  pose_body(p, m, e1, th, NULL, NULL);
  markers_body(pred, jac, p, m, st);
}
#endif

void kin_pose_markers(KinPose *p, AdVec3 pred[AD_N_DYN_MARKERS], double *jac, const AdModel *m,
                      const AdStaticTrial *st, AdQuat e1, const double th[4], int wide)
{
#if RTS_AVX2
  if (wide) {
    pose_markers_avx2(p, pred, jac, m, st, e1, th);
    return;
  }
#endif
  (void)wide;
  pose_body(p, m, e1, th, NULL, NULL);
  markers_body(pred, jac, p, m, st);
}

/* Velocity and acceleration of point x of body s whose proximal joint P
 * moves with pv, pa. Always inlined: its eight vectors by value went
 * through the stack at every call (15 per frame and motion). */
#if defined(__GNUC__)
__attribute__((always_inline))
#endif
static inline void point_motion(AdVec3 *xv, AdVec3 *xa, AdVec3 x, AdVec3 P, AdVec3 pv, AdVec3 pa,
                         AdVec3 w, AdVec3 wd)
{
  AdVec3 r = ad_v3_sub(x, P), wr = ad_v3_cross(w, r);
  *xv = ad_v3_add(pv, wr);
  *xa = ad_v3_add(pa, ad_v3_add(ad_v3_cross(wd, r), ad_v3_cross(w, wr)));
}

static RTS_ALWAYS_INLINE void motion_body(KinMotion *mo, AdVec3 *mvel, AdVec3 *macc,
                                          const AdVec3 *mpos, double *q, double *qd,
                                          double *qdd, const KinPose *p, const AdModel *m,
                                          const AdStaticTrial *st, const double v[KIN_NV],
                                          const double vd[KIN_NV])
{
  const AdVec3 *a = p->axis;
  mo->w[0] = ad_v3(v[0], v[1], v[2]);
  mo->wd[0] = ad_v3(vd[0], vd[1], vd[2]);
  for (int s = 1; s < 3; s++) {
    int j = 2 * s + 1; /* the two coordinates of the joint proximal to body s */
    AdVec3 w_mid = ad_v3_add(mo->w[s - 1], ad_v3_scale(a[j], v[j]));
    mo->w[s] = ad_v3_add(w_mid, ad_v3_scale(a[j + 1], v[j + 1]));
    /* a_j is fixed in body s − 1, a_{j+1} in body s. */
    AdVec3 wd = ad_v3_add(mo->wd[s - 1], ad_v3_scale(a[j], vd[j]));
    wd = ad_v3_add(wd, ad_v3_scale(ad_v3_cross(mo->w[s - 1], a[j]), v[j]));
    wd = ad_v3_add(wd, ad_v3_scale(a[j + 1], vd[j + 1]));
    mo->wd[s] = ad_v3_add(wd, ad_v3_scale(ad_v3_cross(mo->w[s], a[j + 1]), v[j + 1]));
  }
  mo->jv[0] = mo->ja[0] = ad_v3(0, 0, 0);
  for (int s = 0; s < 3; s++)
    point_motion(&mo->jv[s + 1], &mo->ja[s + 1], p->joint[s + 1], p->joint[s], mo->jv[s],
                 mo->ja[s], mo->w[s], mo->wd[s]);
  if (mvel && macc)
    for (int i = 0; i < AD_N_DYN_MARKERS; i++) {
      int s = i / 3;
      AdVec3 x = mpos ? mpos[i]
                      : ad_v3_add(p->com[s], ad_m3_mul_v(p->R[s], marker_body(m, st, s, i % 3)));
      point_motion(&mvel[i], &macc[i], x, p->joint[s], mo->jv[s], mo->ja[s], mo->w[s], mo->wd[s]);
    }
  if (q && qd && qdd)
    for (int s = 0; s < 3; s++) {
      AdVec3 cv, ca;
      point_motion(&cv, &ca, p->com[s], p->joint[s], mo->jv[s], mo->ja[s], mo->w[s], mo->wd[s]);
      AdVec3 wb = ad_m3_tmul_v(p->R[s], mo->w[s]), wdb = ad_m3_tmul_v(p->R[s], mo->wd[s]);
      ad_q_set_pos(q, s, p->com[s]);
      ad_q_set_pos(qd, s, cv);
      ad_q_set_pos(qdd, s, ca);
      ad_q_set_eul(q, s, p->e[s]);
      ad_q_set_eul(qd, s, ad_quat_rate_from_omega_body(p->e[s], wb));
      ad_q_set_eul(qdd, s, ad_quat_accel_from_body(p->e[s], wb, wdb));
    }
}

void kin_motion(KinMotion *mo, AdVec3 *mvel, AdVec3 *macc, const AdVec3 *mpos, double *q,
                double *qd, double *qdd, const KinPose *p, const AdModel *m,
                const AdStaticTrial *st, const double v[KIN_NV], const double vd[KIN_NV])
{
  motion_body(mo, mvel, macc, mpos, q, qd, qdd, p, m, st, v, vd);
}

static RTS_ALWAYS_INLINE void output_body(KinPose *p, AdVec3 pred[AD_N_DYN_MARKERS],
                                          KinMotion *mo, double *q, double *qd, double *qdd,
                                          const AdModel *m, const AdStaticTrial *st,
                                          const KinState *x, const KinTurns *t)
{
  pose_body(p, m, x->e1, x->th, t, NULL);
  markers_body(pred, NULL, p, m, st);
  motion_body(mo, NULL, NULL, NULL, q, qd, qdd, p, m, st, x->v, x->vd);
}

#if RTS_AVX2
RTS_TARGET_AVX2 static void output_avx2(KinPose *p, AdVec3 pred[AD_N_DYN_MARKERS], KinMotion *mo,
                                        double *q, double *qd, double *qdd, const AdModel *m,
                                        const AdStaticTrial *st, const KinState *x,
                                        const KinTurns *t)
{
  output_body(p, pred, mo, q, qd, qdd, m, st, x, t);
}
#endif

void kin_pose_output(KinPose *p, AdVec3 pred[AD_N_DYN_MARKERS], KinMotion *mo, double *q,
                     double *qd, double *qdd, const AdModel *m, const AdStaticTrial *st,
                     const KinState *x, const KinTurns *t, int wide)
{
#if RTS_AVX2
  if (wide) {
    output_avx2(p, pred, mo, q, qd, qdd, m, st, x, t);
    return;
  }
#endif
  (void)wide;
  output_body(p, pred, mo, q, qd, qdd, m, st, x, t);
}
