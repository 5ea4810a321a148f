/* arm_truth.h — test-only ground truth for the dynamics tests: consistent
 * q, q̇, q̈ of the arm from joint angles and their rates, built from scratch
 * with its own quaternion algebra on second-order jets (value, first and
 * second time derivative), so nothing here comes from the code under test
 * except the model's parameters.
 *
 * Joint chain (DESIGN §3 geometry, right arm):
 *   arm     = Rx(s0) Ry(s1) Rz(s2)                      (shoulder, spherical)
 *   forearm = arm · Ry(flex) · Rz(90° − α) · Rx(pron)    (elbow: g12 = arm y,
 *             f22 = forearm x, so g12 · f22 = cos α for every flex, pron)
 *   hand    = forearm · Ry(wflex) · Rz(wdev)             (wrist: g23 = forearm
 *             y ⊥ h33 = hand z)
 * Angles in rad; angle k has value th[k], rate thd[k], acceleration thdd[k],
 * order [s0, s1, s2, flex, pron, wflex, wdev].
 */
#ifndef ARM_TRUTH_H
#define ARM_TRUTH_H

#include <math.h>
#include <stdlib.h>

#include "armdyn/model.h"

typedef struct { double v, d, dd; } TJet;
typedef struct { TJet w, x, y, z; } TQuat; /* w scalar */
typedef struct { TJet x, y, z; } TVec;

static inline TJet tj(double v, double d, double dd) { TJet r = {v, d, dd}; return r; }
static inline TJet tj_add(TJet a, TJet b) { return tj(a.v + b.v, a.d + b.d, a.dd + b.dd); }
static inline TJet tj_sub(TJet a, TJet b) { return tj(a.v - b.v, a.d - b.d, a.dd - b.dd); }
static inline TJet tj_mul(TJet a, TJet b)
{
  return tj(a.v * b.v, a.d * b.v + a.v * b.d, a.dd * b.v + 2.0 * a.d * b.d + a.v * b.dd);
}
static inline TJet tj_const(double c) { return tj(c, 0.0, 0.0); }

static inline TQuat tq_mul(TQuat p, TQuat q)
{
  TQuat r;
  r.w = tj_sub(tj_sub(tj_sub(tj_mul(p.w, q.w), tj_mul(p.x, q.x)), tj_mul(p.y, q.y)), tj_mul(p.z, q.z));
  r.x = tj_add(tj_add(tj_mul(p.w, q.x), tj_mul(p.x, q.w)), tj_sub(tj_mul(p.y, q.z), tj_mul(p.z, q.y)));
  r.y = tj_add(tj_add(tj_mul(p.w, q.y), tj_mul(p.y, q.w)), tj_sub(tj_mul(p.z, q.x), tj_mul(p.x, q.z)));
  r.z = tj_add(tj_add(tj_mul(p.w, q.z), tj_mul(p.z, q.w)), tj_sub(tj_mul(p.x, q.y), tj_mul(p.y, q.x)));
  return r;
}

/* Rotation by angle th (a jet) about the fixed unit axis (ux, uy, uz). */
static inline TQuat tq_axis(double ux, double uy, double uz, TJet th)
{
  double h = 0.5 * th.v, hd = 0.5 * th.d, hdd = 0.5 * th.dd;
  TJet c = tj(cos(h), -sin(h) * hd, -cos(h) * hd * hd - sin(h) * hdd);
  TJet s = tj(sin(h), cos(h) * hd, -sin(h) * hd * hd + cos(h) * hdd);
  TQuat q = {c, tj_mul(s, tj_const(ux)), tj_mul(s, tj_const(uy)), tj_mul(s, tj_const(uz))};
  return q;
}

/* q v q* for a constant body vector v. */
static inline TVec tq_rotate(TQuat q, AdVec3 v)
{
  TQuat p = {tj_const(0.0), tj_const(v.x), tj_const(v.y), tj_const(v.z)};
  TQuat c = {q.w, tj_mul(q.x, tj_const(-1.0)), tj_mul(q.y, tj_const(-1.0)), tj_mul(q.z, tj_const(-1.0))};
  TQuat r = tq_mul(tq_mul(q, p), c);
  TVec o = {r.x, r.y, r.z};
  return o;
}

static inline TVec tv_add(TVec a, TVec b) { TVec r = {tj_add(a.x, b.x), tj_add(a.y, b.y), tj_add(a.z, b.z)}; return r; }
static inline TVec tv_sub(TVec a, TVec b) { TVec r = {tj_sub(a.x, b.x), tj_sub(a.y, b.y), tj_sub(a.z, b.z)}; return r; }

static inline void tq_store(double *q, double *qd, double *qdd, int off, TQuat e)
{
  const TJet *c[4] = {&e.w, &e.x, &e.y, &e.z};
  for (int k = 0; k < 4; k++) {
    q[off + k] = c[k]->v;
    qd[off + k] = c[k]->d;
    qdd[off + k] = c[k]->dd;
  }
}
static inline void tv_store(double *q, double *qd, double *qdd, int off, TVec r)
{
  const TJet *c[3] = {&r.x, &r.y, &r.z};
  for (int k = 0; k < 3; k++) {
    q[off + k] = c[k]->v;
    qd[off + k] = c[k]->d;
    qdd[off + k] = c[k]->dd;
  }
}

/* Consistent q, q̇, q̈ (21 each) of model m for the joint angles above. */
static inline void arm_truth(double q[21], double qd[21], double qdd[21], const AdModel *m,
                             const double th[7], const double thd[7], const double thdd[7])
{
  TJet a[7];
  for (int k = 0; k < 7; k++)
    a[k] = tj(th[k], thd[k], thdd[k]);
  TQuat e1 = tq_mul(tq_mul(tq_axis(1, 0, 0, a[0]), tq_axis(0, 1, 0, a[1])), tq_axis(0, 0, 1, a[2]));
  TQuat c = tq_axis(0, 0, 1, tj_const(0.5 * 3.14159265358979323846 - m->alpha));
  TQuat e2 = tq_mul(tq_mul(tq_mul(e1, tq_axis(0, 1, 0, a[3])), c), tq_axis(1, 0, 0, a[4]));
  TQuat e3 = tq_mul(tq_mul(e2, tq_axis(0, 1, 0, a[5])), tq_axis(0, 0, 1, a[6]));
  TVec sc = {tj_const(m->shoulder_centre.x), tj_const(m->shoulder_centre.y), tj_const(m->shoulder_centre.z)};
  TVec r1 = tv_sub(sc, tq_rotate(e1, m->shoulder_arm));
  TVec pe = tv_add(r1, tq_rotate(e1, m->elbow_arm));
  TVec r2 = tv_sub(pe, tq_rotate(e2, m->elbow_forearm));
  TVec pw = tv_add(r2, tq_rotate(e2, m->wrist_forearm));
  TVec r3 = tv_sub(pw, tq_rotate(e3, m->wrist_hand));
  tv_store(q, qd, qdd, 0, r1);
  tq_store(q, qd, qdd, 3, e1);
  tv_store(q, qd, qdd, 7, r2);
  tq_store(q, qd, qdd, 10, e2);
  tv_store(q, qd, qdd, 14, r3);
  tq_store(q, qd, qdd, 17, e3);
}

/* Deterministic uniform numbers in [lo, hi) (a small LCG, seedable). */
static inline double truth_rand(unsigned long *state, double lo, double hi)
{
  *state = *state * 6364136223846793005UL + 1442695040888963407UL;
  return lo + (hi - lo) * (double)(*state >> 11) / 9007199254740992.0;
}

/* Random joint angles (rad), rates (rad/s) and accelerations (rad/s²). */
static inline void truth_random_joints(unsigned long *st, double th[7], double thd[7], double thdd[7])
{
  for (int k = 0; k < 7; k++) {
    th[k] = truth_rand(st, -1.4, 1.4);
    thd[k] = truth_rand(st, -4.0, 4.0);
    thdd[k] = truth_rand(st, -30.0, 30.0);
  }
}

#endif
