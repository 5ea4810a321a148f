/* invdyn_fast.c — eq. 30 solved by block elimination, body by body from
 * the hand inwards (invdyn.h). It solves exactly the dense system (same
 * R, same full Euler-parameter Jacobians, same e as given), only in an
 * order that needs 3×3 solves instead of a 21×21 LU.
 *
 * For body i the 4 Euler-parameter rows of eq. 30 read
 *   Σ_c 2 G_iᵀ n_c T_c − Σ_k (∂Ψ_k/∂e_i)ᵀ λ_k = 4 G_iᵀ J_i G_i ë_i − Fc_i,
 * and since G_i G_iᵀ = |e_i|² I and G_i e_i = 0, premultiplying by G_i
 * leaves 3 equations without the normalisation multiplier, and by e_iᵀ one
 * equation that gives it. The translational rows give the spherical
 * reactions: λw = m3 (r̈3 − g), λe = m2 (r̈2 − g) + λw, λs = m1 (r̈1 − g) + λe.
 */
#include "armdyn/invdyn.h"

#include <string.h>

/* Solves the 3×3 system with columns c0, c1, c2 for x (Cramer's rule on
 * columns, fine for 3×3) and returns the reciprocal 1-norm condition number
 * of the column-normalised matrix, 0 when singular. */
static double solve3(double x[3], AdVec3 c0, AdVec3 c1, AdVec3 c2, AdVec3 b)
{
  double det = ad_v3_dot(c0, ad_v3_cross(c1, c2));
  double n0 = ad_v3_norm(c0), n1 = ad_v3_norm(c1), n2 = ad_v3_norm(c2);
  if (det == 0.0 || !isfinite(det) || n0 == 0.0 || n1 == 0.0 || n2 == 0.0) {
    x[0] = x[1] = x[2] = 0.0;
    return 0.0;
  }
  /* rows of the inverse: (c1×c2, c2×c0, c0×c1)/det */
  AdVec3 r0 = ad_v3_cross(c1, c2), r1 = ad_v3_cross(c2, c0), r2 = ad_v3_cross(c0, c1);
  x[0] = ad_v3_dot(r0, b) / det;
  x[1] = ad_v3_dot(r1, b) / det;
  x[2] = ad_v3_dot(r2, b) / det;
  /* condition of the matrix with unit columns: scaling column j by 1/n_j
   * scales inverse row j by n_j */
  double dn = det / (n0 * n1 * n2);
  AdVec3 s0 = ad_v3_scale(r0, 1.0 / (n1 * n2)), s1 = ad_v3_scale(r1, 1.0 / (n0 * n2));
  AdVec3 s2 = ad_v3_scale(r2, 1.0 / (n0 * n1));
  AdVec3 u0 = ad_v3_scale(c0, 1.0 / n0), u1 = ad_v3_scale(c1, 1.0 / n1), u2 = ad_v3_scale(c2, 1.0 / n2);
  double an = fmax(fmax(fabs(u0.x) + fabs(u0.y) + fabs(u0.z), fabs(u1.x) + fabs(u1.y) + fabs(u1.z)),
                   fabs(u2.x) + fabs(u2.y) + fabs(u2.z));
  /* inverse = rows s0, s1, s2 / dn; 1-norm = largest column sum */
  double c[3] = {fabs(s0.x) + fabs(s1.x) + fabs(s2.x), fabs(s0.y) + fabs(s1.y) + fabs(s2.y),
                 fabs(s0.z) + fabs(s1.z) + fabs(s2.z)};
  double inv = fmax(fmax(c[0], c[1]), c[2]) / fabs(dn);
  return 1.0 / (an * inv);
}

/* Rotational right-hand side of body i: 4 Gᵀ J G ë − 8 Ġᵀ J Ġ e (4-vector). */
static AdQuat rot_rhs(const AdBodyParams *b, const AdMat34 *G, AdQuat e, AdQuat ed, AdQuat edd)
{
  AdVec3 a = ad_mat34_mul(G, edd);
  AdVec3 Ja = ad_v3(4.0 * b->Jxx * a.x, 4.0 * b->Jyy * a.y, 4.0 * b->Jzz * a.z);
  AdMat34 Gd = ad_quat_G(ed);
  AdVec3 v = ad_mat34_mul(&Gd, e);
  AdVec3 Jv = ad_v3(8.0 * b->Jxx * v.x, 8.0 * b->Jyy * v.y, 8.0 * b->Jzz * v.z);
  return ad_quat_add(ad_mat34_tmul(G, Ja), ad_quat_scale(ad_mat34_tmul(&Gd, Jv), -1.0));
}

static AdQuat q_sub(AdQuat a, AdQuat b) { return ad_quat_add(a, ad_quat_scale(b, -1.0)); }

AdStatus ad_invdyn_solve_fast(AdInvdynResult *out, const AdModel *m, const double q[AD_NQ],
                              const double qd[AD_NQ], const double qdd[AD_NQ])
{
  AD_ASSERT(out && m && q && qd && qdd);
  AdQuat e[3], ed[3], edd[3];
  AdMat3 A[3];
  AdMat34 G[3];
  AdQuat b[3];
  double n2[3];
  for (int i = 0; i < 3; i++) {
    e[i] = ad_q_eul(q, i);
    ed[i] = ad_q_eul(qd, i);
    edd[i] = ad_q_eul(qdd, i);
    A[i] = ad_quat_to_rot(e[i]);
    G[i] = ad_quat_G(e[i]);
    n2[i] = ad_quat_dot(e[i], e[i]);
    b[i] = rot_rhs(&m->body[i], &G[i], e[i], ed[i], edd[i]);
  }
  double *T = out->torque, *lam = out->lambda;

  /* hand: λw, then T32y2, T32z2, λb; then λn3 */
  AdVec3 lw = ad_v3_scale(ad_v3_sub(ad_q_pos(qdd, 2), m->gravity), m->body[2].mass);
  AdVec3 g23 = ad_m3_mul_v(A[1], m->g23), h23 = ad_m3_mul_v(A[1], m->h23);
  AdVec3 h33 = ad_m3_mul_v(A[2], m->h33);
  AdQuat k3 = ad_quat_B_tmul(e[2], m->wrist_hand, lw);
  AdQuat d3 = ad_quat_B_tmul(e[2], m->h33, g23);
  AdQuat r3 = q_sub(b[2], k3);
  double x[3];
  double rc_w = solve3(x, ad_v3_scale(ad_m3_tmul_v(A[2], g23), -2.0 * n2[2]),
                       ad_v3_scale(ad_m3_tmul_v(A[2], h23), -2.0 * n2[2]),
                       ad_v3_scale(ad_mat34_mul(&G[2], d3), -1.0), ad_mat34_mul(&G[2], r3));
  T[5] = x[0];
  T[6] = x[1];
  double lb = x[2];
  double ln3 = -(ad_quat_dot(e[2], r3) + lb * ad_quat_dot(e[2], d3)) / (2.0 * n2[2]);

  /* forearm: λe, then T12y1, T21x2, λa; then λn2 */
  AdVec3 le = ad_v3_add(ad_v3_scale(ad_v3_sub(ad_q_pos(qdd, 1), m->gravity), m->body[1].mass), lw);
  AdVec3 g12 = ad_m3_mul_v(A[0], m->g12), f22 = ad_m3_mul_v(A[1], m->f22);
  AdQuat K2 = ad_quat_scale(ad_mat34_tmul(&G[1], ad_v3_add(ad_v3_scale(m->g23, T[5]),
                                                             ad_v3_scale(m->h23, T[6]))), 2.0);
  K2 = ad_quat_add(K2, ad_quat_B_tmul(e[1], m->elbow_forearm, le));
  K2 = q_sub(K2, ad_quat_B_tmul(e[1], m->wrist_forearm, lw));
  K2 = q_sub(K2, ad_quat_scale(ad_quat_B_tmul(e[1], m->g23, h33), lb));
  AdQuat d2 = ad_quat_B_tmul(e[1], m->f22, g12);
  AdQuat r2 = q_sub(b[1], K2);
  double rc_e = solve3(x, ad_v3_scale(ad_m3_tmul_v(A[1], g12), -2.0 * n2[1]),
                       ad_v3_scale(m->f22, 2.0 * n2[1]),
                       ad_v3_scale(ad_mat34_mul(&G[1], d2), -1.0), ad_mat34_mul(&G[1], r2));
  T[3] = x[0];
  T[4] = x[1];
  double la = x[2];
  double ln2 = -(ad_quat_dot(e[1], r2) + la * ad_quat_dot(e[1], d2)) / (2.0 * n2[1]);

  /* arm: λs, then T10 directly; then λn1 */
  AdVec3 ls = ad_v3_add(ad_v3_scale(ad_v3_sub(ad_q_pos(qdd, 0), m->gravity), m->body[0].mass), le);
  AdVec3 t1 = ad_v3_sub(ad_v3_scale(m->g12, T[3]), ad_v3_scale(ad_m3_tmul_v(A[0], f22), T[4]));
  AdQuat K1 = ad_quat_scale(ad_mat34_tmul(&G[0], t1), 2.0);
  K1 = ad_quat_add(K1, ad_quat_B_tmul(e[0], m->shoulder_arm, ls));
  K1 = q_sub(K1, ad_quat_B_tmul(e[0], m->elbow_arm, le));
  K1 = q_sub(K1, ad_quat_scale(ad_quat_B_tmul(e[0], m->g12, f22), la));
  AdQuat r1 = q_sub(b[0], K1);
  AdVec3 t10 = ad_v3_scale(ad_mat34_mul(&G[0], r1), 1.0 / (2.0 * n2[0]));
  T[0] = t10.x;
  T[1] = t10.y;
  T[2] = t10.z;
  double ln1 = -ad_quat_dot(e[0], r1) / (2.0 * n2[0]);

  const AdVec3 sph[3] = {ls, le, lw};
  const int rows[3] = {AD_CONS_SHOULDER, AD_CONS_ELBOW, AD_CONS_WRIST};
  for (int k = 0; k < 3; k++) {
    lam[rows[k]] = sph[k].x;
    lam[rows[k] + 1] = sph[k].y;
    lam[rows[k] + 2] = sph[k].z;
  }
  lam[AD_CONS_ELBOW_ANGLE] = la;
  lam[AD_CONS_WRIST_ANGLE] = lb;
  lam[AD_CONS_NORM] = ln1;
  lam[AD_CONS_NORM + 1] = ln2;
  lam[AD_CONS_NORM + 2] = ln3;

  double rc = fmin(rc_w, rc_e);
  out->rcond = rc;
  out->near_singular = !(rc >= AD_INVDYN_RCOND_MIN_FAST);
  if (rc == 0.0) {
    memset(out, 0, sizeof *out);
    out->near_singular = 1;
    return AD_ERR_SINGULAR;
  }
  return AD_OK;
}
