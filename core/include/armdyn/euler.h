/* euler.h — Euler parameters (unit quaternions) and Haug's G, E matrices.
 *
 * Pipeline position: the orientation layer under everything in dynamics/
 * (model, constraints, eq. 30) and under pose/ and kinematics/, which turn
 * marker frames into Euler parameters and their derivatives.
 *
 * Conventions (DESIGN §3, REFERENCE §4):
 *   e = (e0, e1, e2, e3), e0 the scalar part, ê = (e1, e2, e3);
 *   A(e) = (e0² − ê·ê) I + 2 ê êᵀ + 2 e0 [ê×] maps body coordinates to
 *   ground (A = R_ground_body);
 *   G(e) = [−ê | e0 I − [ê×]],  E(e) = [−ê | e0 I + [ê×]]  (3×4), A = E Gᵀ;
 *   ω' = 2 G ė (body frame), ω = 2 E ė (ground), ė = ½ Gᵀ ω',
 *   ë = ½ Gᵀ ω̇' − ¼ |ω'|² e, ω̇' = 2 G ë (because G(ė) ė = 0);
 *   Ġ = G(ė): G is linear in e (REFERENCE §0.1; the paper's eq. 8 is the
 *   transposed identity Ġᵀ = ½ (Gᵀ ω̃' − e ω'ᵀ)).
 * All functions are pure (no state, thread-safe); the small ones used in
 * the per-frame inner loops are inline here. A(e), G, E are evaluated
 * for the e given, unit or not: callers that need a rotation normalise first.
 */
#ifndef ARMDYN_EULER_H
#define ARMDYN_EULER_H

#include "armdyn/status.h"
#include "armdyn/vec.h"

/* Euler parameters: e[0] = e0 (scalar), e[1..3] = ê. Dimensionless. */
typedef struct {
  double e[4];
} AdQuat;

/* A 3×4 matrix, row-major: m[row][col] (G, E, B below). */
typedef struct {
  double m[3][4];
} AdMat34;

static inline AdQuat ad_quat(double e0, double e1, double e2, double e3)
{
  AdQuat q = {{e0, e1, e2, e3}};
  return q;
}
static inline AdQuat ad_quat_identity(void) { return ad_quat(1.0, 0.0, 0.0, 0.0); }
static inline double ad_quat_dot(AdQuat a, AdQuat b)
{
  return a.e[0] * b.e[0] + a.e[1] * b.e[1] + a.e[2] * b.e[2] + a.e[3] * b.e[3];
}
static inline double ad_quat_norm(AdQuat a) { return sqrt(ad_quat_dot(a, a)); }
static inline AdQuat ad_quat_scale(AdQuat a, double s)
{
  return ad_quat(a.e[0] * s, a.e[1] * s, a.e[2] * s, a.e[3] * s);
}
static inline AdQuat ad_quat_add(AdQuat a, AdQuat b)
{
  return ad_quat(a.e[0] + b.e[0], a.e[1] + b.e[1], a.e[2] + b.e[2], a.e[3] + b.e[3]);
}
static inline int ad_quat_isfinite(AdQuat a)
{
  return isfinite(a.e[0]) && isfinite(a.e[1]) && isfinite(a.e[2]) && isfinite(a.e[3]);
}
/* The vector part ê. */
static inline AdVec3 ad_quat_vec(AdQuat a) { return ad_v3(a.e[1], a.e[2], a.e[3]); }
/* The unit quaternion of the rotation vector d (angle |d| about d/|d|). */
static inline AdQuat ad_quat_from_rotvec(AdVec3 d)
{
  double th = ad_v3_norm(d);
  if (th < 1e-300)
    return ad_quat_identity();
  AdVec3 u = ad_v3_scale(d, sin(0.5 * th) / th);
  return ad_quat(cos(0.5 * th), u.x, u.y, u.z);
}
/* The rotation vector of the unit quaternion q (the shorter way round). */
static inline AdVec3 ad_quat_log(AdQuat q)
{
  if (q.e[0] < 0.0)
    q = ad_quat_scale(q, -1.0);
  AdVec3 u = ad_quat_vec(q);
  double sn = ad_v3_norm(u);
  return sn > 0.0 ? ad_v3_scale(u, 2.0 * atan2(sn, q.e[0]) / sn) : ad_v3(0, 0, 0);
}

/* Scales *e to unit length. AD_ERR_BAD_INPUT (e unchanged) when e is not
 * finite or its norm is below 1e-12. (Inline, as the two below: the
 * per-frame fit calls them thousands of times per trial.) */
static inline AdStatus ad_quat_normalize(AdQuat *e)
{
  AD_ASSERT(e);
  double n = ad_quat_norm(*e);
  if (!isfinite(n) || n < 1e-12)
    return AD_ERR_BAD_INPUT;
  *e = ad_quat_scale(*e, 1.0 / n);
  return AD_OK;
}

/* Rotation by `angle` (rad) about `axis` (any non-zero length; it is
 * normalised): e = (cos(angle/2), sin(angle/2) axis/|axis|). */
AdQuat ad_quat_from_axis_angle(AdVec3 axis, double angle);

/* Product p ⊗ q such that A(p ⊗ q) = A(p) A(q). */
static inline AdQuat ad_quat_mul(AdQuat p, AdQuat q)
{
  AdVec3 pv = ad_quat_vec(p), qv = ad_quat_vec(q);
  double s = p.e[0] * q.e[0] - ad_v3_dot(pv, qv);
  AdVec3 v = ad_v3_add(ad_v3_add(ad_v3_scale(qv, p.e[0]), ad_v3_scale(pv, q.e[0])),
                       ad_v3_cross(pv, qv));
  return ad_quat(s, v.x, v.y, v.z);
}

/* Conjugate (e0, −ê): A(conj e) = A(e)ᵀ for unit e. */
static inline AdQuat ad_quat_conj(AdQuat e) { return ad_quat(e.e[0], -e.e[1], -e.e[2], -e.e[3]); }

/* A(e) = E Gᵀ, body → ground. For a non-unit e this is |e|² times a
 * rotation (no normalisation is done). */
static inline AdMat3 ad_quat_to_rot(AdQuat q)
{
  double e0 = q.e[0], e1 = q.e[1], e2 = q.e[2], e3 = q.e[3];
  double d = e0 * e0 - e1 * e1 - e2 * e2 - e3 * e3;
  AdMat3 A = {{{d + 2 * e1 * e1, 2 * (e1 * e2 - e0 * e3), 2 * (e1 * e3 + e0 * e2)},
               {2 * (e1 * e2 + e0 * e3), d + 2 * e2 * e2, 2 * (e2 * e3 - e0 * e1)},
               {2 * (e1 * e3 - e0 * e2), 2 * (e2 * e3 + e0 * e1), d + 2 * e3 * e3}}};
  return A;
}

/* Euler parameters of the rotation matrix R (body → ground) by Shepperd's
 * method: the largest of tr R, R00, R11, R22 picks the stable formula, so
 * the result stays accurate up to and at 180°. The result is unit length
 * with e0 ≥ 0. R is assumed orthonormal (for a noisy matrix the result is
 * that of its nearby rotation only approximately). */
AdQuat ad_quat_from_rot(AdMat3 R);

/* Returns e or −e, whichever is closer to prev (e · prev ≥ 0): keeps
 * successive frames of a trial on one sign before smoothing. */
AdQuat ad_quat_continuous(AdQuat prev, AdQuat e);

/* G(e) = [−ê | e0 I − [ê×]] and E(e) = [−ê | e0 I + [ê×]]. Both are linear
 * in e, so G(ė) is Ġ and E(ė) is Ė. */
static inline AdMat34 ad_quat_G(AdQuat q)
{
  double e0 = q.e[0], e1 = q.e[1], e2 = q.e[2], e3 = q.e[3];
  AdMat34 G = {{{-e1, e0, e3, -e2}, {-e2, -e3, e0, e1}, {-e3, e2, -e1, e0}}};
  return G;
}
static inline AdMat34 ad_quat_E(AdQuat q)
{
  double e0 = q.e[0], e1 = q.e[1], e2 = q.e[2], e3 = q.e[3];
  AdMat34 E = {{{-e1, e0, -e3, e2}, {-e2, e3, e0, -e1}, {-e3, -e2, e1, e0}}};
  return E;
}

/* M x (3×4 times 4-vector) and Mᵀ v (4×3 times 3-vector). */
static inline AdVec3 ad_mat34_mul(const AdMat34 *M, AdQuat x)
{
  double r[3];
  for (int i = 0; i < 3; i++)
    r[i] = M->m[i][0] * x.e[0] + M->m[i][1] * x.e[1] + M->m[i][2] * x.e[2] + M->m[i][3] * x.e[3];
  return ad_v3(r[0], r[1], r[2]);
}
static inline AdQuat ad_mat34_tmul(const AdMat34 *M, AdVec3 v)
{
  AdQuat r;
  for (int j = 0; j < 4; j++)
    r.e[j] = M->m[0][j] * v.x + M->m[1][j] * v.y + M->m[2][j] * v.z;
  return r;
}

/* ω' = 2 G(e) ė: angular velocity in body coordinates, rad/s. */
AdVec3 ad_quat_omega_body(AdQuat e, AdQuat ed);
/* ω = 2 E(e) ė: angular velocity in ground coordinates, rad/s. */
AdVec3 ad_quat_omega_ground(AdQuat e, AdQuat ed);
/* ω̇' = 2 G(e) ë: angular acceleration in body coordinates, rad/s². */
AdVec3 ad_quat_omegadot_body(AdQuat e, AdQuat edd);
/* ė = ½ Gᵀ(e) ω' (1/s); e should be unit length. (Inline, as the next:
 * three calls per frame of every analysis' output.) */
static inline AdQuat ad_quat_rate_from_omega_body(AdQuat e, AdVec3 omega_body)
{
  AdMat34 G = ad_quat_G(e);
  return ad_quat_scale(ad_mat34_tmul(&G, omega_body), 0.5);
}
/* ë = ½ Gᵀ(e) ω̇' − ¼ |ω'|² e (1/s²); e should be unit length. */
static inline AdQuat ad_quat_accel_from_body(AdQuat e, AdVec3 omega_body, AdVec3 omegadot_body)
{
  AdMat34 G = ad_quat_G(e);
  AdQuat a = ad_quat_scale(ad_mat34_tmul(&G, omegadot_body), 0.5);
  return ad_quat_add(a, ad_quat_scale(e, -0.25 * ad_v3_dot(omega_body, omega_body)));
}

/* B(e, s') = ∂(A(e) s')/∂e (3×4), the Jacobian of a body point s' (body
 * coordinates, any unit) in ground: B = 2[(e0 I + [ê×]) s', ê s'ᵀ −
 * (e0 I + [ê×]) [s'×]] (Haug). Linear in e; B(e, s') e = 2 A(e) s'. */
AdMat34 ad_quat_B(AdQuat e, AdVec3 s_body);
/* B(e, s')ᵀ x without forming B. */
static inline AdQuat ad_quat_B_tmul(AdQuat e, AdVec3 s, AdVec3 x)
{
  AdVec3 ev = ad_quat_vec(e);
  double e0 = e.e[0];
  double first = 2.0 * ad_v3_dot(x, ad_v3_add(ad_v3_scale(s, e0), ad_v3_cross(ev, s)));
  /* 2 ((ê·x) s + s × (e0 x − ê × x)) */
  AdVec3 w = ad_v3_sub(ad_v3_scale(x, e0), ad_v3_cross(ev, x));
  AdVec3 rest = ad_v3_scale(ad_v3_add(ad_v3_scale(s, ad_v3_dot(ev, x)), ad_v3_cross(s, w)), 2.0);
  return ad_quat(first, rest.x, rest.y, rest.z);
}

#endif
