/* euler.c — Euler parameters: A(e), Haug's G and E, rates, Shepperd's
 * conversion (see euler.h for the conventions; REFERENCE §3, §4). */
#include "armdyn/euler.h"

AdQuat ad_quat_from_axis_angle(AdVec3 axis, double angle)
{
  AdVec3 u = ad_v3_unit(axis);
  double s = sin(0.5 * angle);
  return ad_quat(cos(0.5 * angle), s * u.x, s * u.y, s * u.z);
}

AdQuat ad_quat_from_rot(AdMat3 R)
{
  double (*r)[3] = R.m;
  double tr = r[0][0] + r[1][1] + r[2][2];
  AdQuat q;
  /* Shepperd: divide by the largest of 4e0, 4e1, 4e2, 4e3. */
  if (tr >= r[0][0] && tr >= r[1][1] && tr >= r[2][2]) {
    double s = 2.0 * sqrt(1.0 + tr); /* 4 e0 */
    q = ad_quat(0.25 * s, (r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s);
  } else if (r[0][0] >= r[1][1] && r[0][0] >= r[2][2]) {
    double s = 2.0 * sqrt(1.0 + 2.0 * r[0][0] - tr); /* 4 e1 */
    q = ad_quat((r[2][1] - r[1][2]) / s, 0.25 * s, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s);
  } else if (r[1][1] >= r[2][2]) {
    double s = 2.0 * sqrt(1.0 + 2.0 * r[1][1] - tr); /* 4 e2 */
    q = ad_quat((r[0][2] - r[2][0]) / s, (r[0][1] + r[1][0]) / s, 0.25 * s, (r[1][2] + r[2][1]) / s);
  } else {
    double s = 2.0 * sqrt(1.0 + 2.0 * r[2][2] - tr); /* 4 e3 */
    q = ad_quat((r[1][0] - r[0][1]) / s, (r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, 0.25 * s);
  }
  if (q.e[0] < 0.0)
    q = ad_quat_scale(q, -1.0);
  (void)ad_quat_normalize(&q); /* |q| ≈ 1 already; removes rounding drift */
  return q;
}

AdQuat ad_quat_continuous(AdQuat prev, AdQuat e)
{
  return ad_quat_dot(prev, e) < 0.0 ? ad_quat_scale(e, -1.0) : e;
}





AdVec3 ad_quat_omega_body(AdQuat e, AdQuat ed)
{
  AdMat34 G = ad_quat_G(e);
  return ad_v3_scale(ad_mat34_mul(&G, ed), 2.0);
}

AdVec3 ad_quat_omega_ground(AdQuat e, AdQuat ed)
{
  AdMat34 E = ad_quat_E(e);
  return ad_v3_scale(ad_mat34_mul(&E, ed), 2.0);
}

AdVec3 ad_quat_omegadot_body(AdQuat e, AdQuat edd)
{
  return ad_quat_omega_body(e, edd);
}

AdMat34 ad_quat_B(AdQuat e, AdVec3 s)
{
  AdVec3 ev = ad_quat_vec(e);
  double e0 = e.e[0];
  /* first column: 2 (e0 s + ê × s) */
  AdVec3 c0 = ad_v3_scale(ad_v3_add(ad_v3_scale(s, e0), ad_v3_cross(ev, s)), 2.0);
  /* columns 1..3: 2 (ê sᵀ − (e0 I + [ê×]) [s×]) */
  AdMat3 S = ad_m3_skew(s), Ex = ad_m3_skew(ev);
  AdMat3 P = ad_m3_mul(Ex, S);
  AdMat34 B;
  double c[3] = {c0.x, c0.y, c0.z}, ea[3] = {ev.x, ev.y, ev.z}, sa[3] = {s.x, s.y, s.z};
  for (int i = 0; i < 3; i++) {
    B.m[i][0] = c[i];
    for (int j = 0; j < 3; j++)
      B.m[i][j + 1] = 2.0 * (ea[i] * sa[j] - e0 * S.m[i][j] - P.m[i][j]);
  }
  return B;
}

