/* invdyn_fast.c — eq. 30 solved by block elimination, body by body from
 * the hand inwards (invdyn.h). It solves exactly the dense system (same
 * R, same full Euler-parameter Jacobians, same e as given), only in an
 * order that needs 3×3 solves instead of a 21×21 LU.
 *
 * For body i the 4 Euler-parameter rows of eq. 30 read
 *   Σ_c 2 G_iᵀ n_c T_c − Σ_k (∂Ψ_k/∂e_i)ᵀ λ_k = 4 G_iᵀ J_i G_i ë_i − Fc_i,
 * and since G_i G_iᵀ = |e_i|² I and G_i e_i = 0, premultiplying by G_i
 * leaves 3 equations without the normalisation multiplier, and by e_iᵀ one
 * equation that gives it; the constraint columns then become moments of
 * the joint forces, 2 s' × Aᵀλ (proj_point). The translational rows give the spherical
 * reactions: λw = m3 (r̈3 − g), λe = m2 (r̈2 − g) + λw, λs = m1 (r̈1 − g) + λe.
 * Also compiled for AVX2 (armdyn/simd.h: without FMA, the same bits),
 * chosen at run time (issue 9, README "Speed, ninth round").
 */
#include "armdyn/invdyn.h"
#include "armdyn/simd.h"

#include <string.h>

static inline double max3(double a, double b, double c)
{
  double m = a > b ? a : b;
  return m > c ? m : c;
}

/* Solves the 3×3 system with columns c0, c1, c2 for x (Cramer's rule on
 * columns, fine for 3×3) and returns the reciprocal 1-norm condition number
 * of the column-normalised matrix, 0 when singular. */
#if defined(__GNUC__)
__attribute__((always_inline)) /* its four vectors by value went through the stack */
#endif
static inline double solve3(double x[3], AdVec3 c0, AdVec3 c1, AdVec3 c2, AdVec3 b)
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
  double an = max3(fabs(u0.x) + fabs(u0.y) + fabs(u0.z), fabs(u1.x) + fabs(u1.y) + fabs(u1.z),
                   fabs(u2.x) + fabs(u2.y) + fabs(u2.z));
  /* inverse = rows s0, s1, s2 / dn; 1-norm = largest column sum */
  double c[3] = {fabs(s0.x) + fabs(s1.x) + fabs(s2.x), fabs(s0.y) + fabs(s1.y) + fabs(s2.y),
                 fabs(s0.z) + fabs(s1.z) + fabs(s2.z)};
  double inv = max3(c[0], c[1], c[2]) / fabs(dn);
  return 1.0 / (an * inv);
}

/* Projections of a constraint column B(e, s')ᵀ x (eq. 30's Ψqᵀ for a body
 * point s' and a ground vector x): G B(e, s')ᵀ x = 2 s' × (A(e)ᵀ x), the
 * body-frame moment of x applied at s' (twice), and eᵀ B(e, s')ᵀ x =
 * 2 (A(e) s') · x. Both sides are homogeneous quadratics in e, so the
 * identities hold for any e, unit or not (tested in test_euler.c). */
typedef struct {
  AdVec3 g; /* G Bᵀ x */
  double e; /* eᵀ Bᵀ x */
} Proj;

#if defined(__GNUC__)
__attribute__((always_inline)) /* else not inlined into solve_avx2 */
#endif
static inline Proj proj_point(const AdMat3 *A, AdVec3 s, AdVec3 x)
{
  Proj p = {ad_v3_scale(ad_v3_cross(s, ad_m3_tmul_v(*A, x)), 2.0),
            2.0 * ad_v3_dot(ad_m3_mul_v(*A, s), x)};
  return p;
}

/* G and eᵀ projections of the rotational right-hand side
 * 4 Gᵀ J G ë − 8 Ġᵀ J Ġ e with Ġ = G(ė) and Ġ e = −G ė. */
#if defined(__GNUC__)
__attribute__((always_inline)) /* else not inlined into solve_avx2 */
#endif
static inline Proj proj_rhs(const AdBodyParams *b, const AdMat34 *G, double n2, AdQuat ed,
                            AdQuat edd)
{
  AdVec3 a = ad_mat34_mul(G, edd), v = ad_mat34_mul(G, ed);
  AdVec3 Jv = ad_v3(b->Jxx * v.x, b->Jyy * v.y, b->Jzz * v.z);
  AdMat34 Gd = ad_quat_G(ed);
  AdQuat t = ad_mat34_tmul(&Gd, Jv); /* −Ġᵀ J Ġ e = Ġᵀ J v */
  AdVec3 gt = ad_mat34_mul(G, t);
  Proj p = {ad_v3_add(ad_v3_scale(ad_v3(b->Jxx * a.x, b->Jyy * a.y, b->Jzz * a.z), 4.0 * n2),
                      ad_v3_scale(gt, 8.0)),
            -8.0 * ad_v3_dot(v, Jv)};
  return p;
}

#if defined(__GNUC__)
__attribute__((always_inline)) /* once in each version below */
#endif
static inline AdStatus solve_body(AdInvdynResult *out, const AdModel *m, const double q[AD_NQ],
                                  const double qd[AD_NQ], const double qdd[AD_NQ])
{
  AdMat3 A[3];
  AdMat34 G[3];
  Proj b[3];
  double n2[3];
  for (int i = 0; i < 3; i++) {
    AdQuat e = ad_q_eul(q, i);
    A[i] = ad_quat_to_rot(e);
    G[i] = ad_quat_G(e);
    n2[i] = ad_quat_dot(e, e);
    b[i] = proj_rhs(&m->body[i], &G[i], n2[i], ad_q_eul(qd, i), ad_q_eul(qdd, i));
  }
  double *T = out->torque, *lam = out->lambda;
  double x[3];

  /* hand: λw, then T32y2, T32z2, λb; then λn3 */
  AdVec3 lw = ad_v3_scale(ad_v3_sub(ad_q_pos(qdd, 2), m->gravity), m->body[2].mass);
  AdVec3 g23 = ad_m3_mul_v(A[1], m->g23), h23 = ad_m3_mul_v(A[1], m->h23);
  AdVec3 h33 = ad_m3_mul_v(A[2], m->h33);
  Proj k3 = proj_point(&A[2], m->wrist_hand, lw);
  Proj d3 = proj_point(&A[2], m->h33, g23);
  double rc_w = solve3(x, ad_v3_scale(ad_m3_tmul_v(A[2], g23), -2.0 * n2[2]),
                       ad_v3_scale(ad_m3_tmul_v(A[2], h23), -2.0 * n2[2]),
                       ad_v3_scale(d3.g, -1.0), ad_v3_sub(b[2].g, k3.g));
  T[5] = x[0];
  T[6] = x[1];
  double lb = x[2];
  double ln3 = -((b[2].e - k3.e) + lb * d3.e) / (2.0 * n2[2]);

  /* forearm: λe, then T12y1, T21x2, λa; then λn2. K2: the known columns. */
  AdVec3 le = ad_v3_add(ad_v3_scale(ad_v3_sub(ad_q_pos(qdd, 1), m->gravity), m->body[1].mass), lw);
  AdVec3 g12 = ad_m3_mul_v(A[0], m->g12), f22 = ad_m3_mul_v(A[1], m->f22);
  Proj pe = proj_point(&A[1], m->elbow_forearm, le);
  Proj pw = proj_point(&A[1], m->wrist_forearm, lw);
  Proj pb = proj_point(&A[1], m->g23, h33);
  AdVec3 K2 = ad_v3_scale(ad_v3_add(ad_v3_scale(m->g23, T[5]), ad_v3_scale(m->h23, T[6])), 2.0 * n2[1]);
  K2 = ad_v3_add(K2, ad_v3_sub(ad_v3_sub(pe.g, pw.g), ad_v3_scale(pb.g, lb)));
  double K2e = pe.e - pw.e - lb * pb.e;
  Proj d2 = proj_point(&A[1], m->f22, g12);
  double rc_e = solve3(x, ad_v3_scale(ad_m3_tmul_v(A[1], g12), -2.0 * n2[1]),
                       ad_v3_scale(m->f22, 2.0 * n2[1]), ad_v3_scale(d2.g, -1.0),
                       ad_v3_sub(b[1].g, K2));
  T[3] = x[0];
  T[4] = x[1];
  double la = x[2];
  double ln2 = -((b[1].e - K2e) + la * d2.e) / (2.0 * n2[1]);

  /* arm: λs, then T10 directly; then λn1 */
  AdVec3 ls = ad_v3_add(ad_v3_scale(ad_v3_sub(ad_q_pos(qdd, 0), m->gravity), m->body[0].mass), le);
  AdVec3 t1 = ad_v3_sub(ad_v3_scale(m->g12, T[3]), ad_v3_scale(ad_m3_tmul_v(A[0], f22), T[4]));
  Proj ps = proj_point(&A[0], m->shoulder_arm, ls);
  Proj pe1 = proj_point(&A[0], m->elbow_arm, le);
  Proj pa = proj_point(&A[0], m->g12, f22);
  AdVec3 K1 = ad_v3_add(ad_v3_scale(t1, 2.0 * n2[0]),
                        ad_v3_sub(ad_v3_sub(ps.g, pe1.g), ad_v3_scale(pa.g, la)));
  double K1e = ps.e - pe1.e - la * pa.e;
  AdVec3 t10 = ad_v3_scale(ad_v3_sub(b[0].g, K1), 1.0 / (2.0 * n2[0]));
  T[0] = t10.x;
  T[1] = t10.y;
  T[2] = t10.z;
  double ln1 = -(b[0].e - K1e) / (2.0 * n2[0]);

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

  double rc = rc_w < rc_e ? rc_w : rc_e;
  out->rcond = rc;
  out->near_singular = !(rc >= AD_INVDYN_RCOND_MIN_FAST);
  if (rc == 0.0) {
    memset(out, 0, sizeof *out);
    out->near_singular = 1;
    return AD_ERR_SINGULAR;
  }
  return AD_OK;
}

#if AD_AVX2
AD_TARGET_AVX2 static AdStatus solve_avx2(AdInvdynResult *out, const AdModel *m,
                                          const double q[AD_NQ], const double qd[AD_NQ],
                                          const double qdd[AD_NQ])
{
  return solve_body(out, m, q, qd, qdd);
}
#endif

AdStatus ad_invdyn_solve_fast(AdInvdynResult *out, const AdModel *m, const double q[AD_NQ],
                              const double qd[AD_NQ], const double qdd[AD_NQ])
{
  AD_ASSERT(out && m && q && qd && qdd);
#if AD_AVX2
  if (ad_avx2())
    return solve_avx2(out, m, q, qd, qdd);
#endif
  return solve_body(out, m, q, qd, qdd);
}
