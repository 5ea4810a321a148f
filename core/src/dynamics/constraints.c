/* constraints.c — Ψ, Ψq, Ψq q̇ and γ of the arm's joints (constraints.h).
 *
 * The three spherical joints and the two "dot-1" angle constraints are
 * described once in tables and evaluated by the same loops (REFERENCE §4:
 * spherical Φ = r_i + A_i s_i − r_j − A_j s_j with Jacobian [I, B_i, −I, −B_j];
 * dot Φ = a_iᵀ a_j − c with Φ_{e_i} = a_jᵀ B(e_i, a_i')). The paper's
 * elbow joint is a spherical (eq. 1) plus an angle constraint (eq. 2–4,
 * replaced by the dot form, DESIGN §3).
 */
#include "armdyn/constraints.h"

#include <string.h>

typedef struct {
  int row;
  int prox;   /* proximal body, or −1 for the ground (shoulder centre) */
  int dist;   /* distal body */
} SphJoint;

typedef struct {
  int row;
  int bi, bj; /* bodies carrying the two axes */
} DotJoint;

static const SphJoint sph_joints[3] = {
  {AD_CONS_SHOULDER, -1, AD_BODY_ARM},
  {AD_CONS_ELBOW, AD_BODY_ARM, AD_BODY_FOREARM},
  {AD_CONS_WRIST, AD_BODY_FOREARM, AD_BODY_HAND},
};

static const DotJoint dot_joints[2] = {
  {AD_CONS_ELBOW_ANGLE, AD_BODY_ARM, AD_BODY_FOREARM},
  {AD_CONS_WRIST_ANGLE, AD_BODY_FOREARM, AD_BODY_HAND},
};

/* Body-frame points of spherical joint k: on the proximal and distal body. */
static void sph_points(const AdModel *m, int k, AdVec3 *sp, AdVec3 *sd)
{
  switch (k) {
  case 0: *sp = m->shoulder_centre; *sd = m->shoulder_arm; break;
  case 1: *sp = m->elbow_arm; *sd = m->elbow_forearm; break;
  default: *sp = m->wrist_forearm; *sd = m->wrist_hand; break;
  }
}

/* Body-frame axes of dot joint k and the cosine they must make. */
static void dot_axes(const AdModel *m, int k, AdVec3 *a, AdVec3 *b, double *c)
{
  if (k == 0) {
    *a = m->g12; *b = m->f22; *c = m->cos_alpha;
  } else {
    *a = m->g23; *b = m->h33; *c = 0.0;
  }
}

/* The squared form of eq. 2–4 as a function of c = g12 · f22 (header). */
static void squared_form(double c, double alpha, double *phi, double *dphi)
{
  double sa = sin(alpha), ca = cos(alpha);
  double s2 = 1.0 - c * c;
  double s = sqrt(s2);
  double a = ca - sa * c / s, b = sa / s - 1.0;
  double da = -sa / (s2 * s), db = sa * c / (s2 * s);
  *phi = a * a + b * b + 2.0 * a * b * c;
  *dphi = 2.0 * a * da + 2.0 * b * db + 2.0 * c * (da * b + a * db) + 2.0 * a * b;
}

static void put3(double *v, AdVec3 x)
{
  v[0] = x.x;
  v[1] = x.y;
  v[2] = x.z;
}

void ad_constraints_eval(double psi[AD_NCONS], const AdModel *m, const double q[AD_NQ],
                         AdElbowForm form)
{
  AD_ASSERT(psi && m && q);
  AdMat3 A[AD_N_BODIES];
  for (int i = 0; i < AD_N_BODIES; i++)
    A[i] = ad_quat_to_rot(ad_q_eul(q, i));
  for (int k = 0; k < 3; k++) {
    const SphJoint *j = &sph_joints[k];
    AdVec3 sp, sd;
    sph_points(m, k, &sp, &sd);
    AdVec3 pp = j->prox < 0 ? sp : ad_v3_add(ad_q_pos(q, j->prox), ad_m3_mul_v(A[j->prox], sp));
    AdVec3 pd = ad_v3_add(ad_q_pos(q, j->dist), ad_m3_mul_v(A[j->dist], sd));
    put3(psi + j->row, ad_v3_sub(pp, pd));
  }
  for (int k = 0; k < 2; k++) {
    const DotJoint *j = &dot_joints[k];
    AdVec3 a, b;
    double c;
    dot_axes(m, k, &a, &b, &c);
    double d = ad_v3_dot(ad_m3_mul_v(A[j->bi], a), ad_m3_mul_v(A[j->bj], b));
    if (k == 0 && form == AD_ELBOW_SQUARED) {
      double dphi;
      squared_form(d, m->alpha, &psi[j->row], &dphi);
    } else {
      psi[j->row] = d - c;
    }
  }
  for (int i = 0; i < AD_N_BODIES; i++) {
    AdQuat e = ad_q_eul(q, i);
    psi[AD_CONS_NORM + i] = ad_quat_dot(e, e) - 1.0;
  }
}

/* Writes the 3×4 block s·B into jac rows row..row+2, columns of body i's e. */
static void put_B(double *jac, int row, int body, const AdMat34 *B, double s)
{
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 4; c++)
      jac[(row + r) * AD_NQ + AD_Q_EUL(body) + c] = s * B->m[r][c];
}

static void put_row4(double *jac, int row, int body, AdQuat v, double s)
{
  for (int c = 0; c < 4; c++)
    jac[row * AD_NQ + AD_Q_EUL(body) + c] = s * v.e[c];
}

void ad_constraints_jacobian(double jac[AD_NCONS * AD_NQ], const AdModel *m,
                             const double q[AD_NQ], AdElbowForm form)
{
  AD_ASSERT(jac && m && q);
  memset(jac, 0, sizeof(double) * AD_NCONS * AD_NQ);
  AdQuat e[AD_N_BODIES];
  AdMat3 A[AD_N_BODIES];
  for (int i = 0; i < AD_N_BODIES; i++) {
    e[i] = ad_q_eul(q, i);
    A[i] = ad_quat_to_rot(e[i]);
  }
  for (int k = 0; k < 3; k++) {
    const SphJoint *j = &sph_joints[k];
    AdVec3 sp, sd;
    sph_points(m, k, &sp, &sd);
    if (j->prox >= 0) {
      for (int r = 0; r < 3; r++)
        jac[(j->row + r) * AD_NQ + AD_Q_POS(j->prox) + r] = 1.0;
      AdMat34 B = ad_quat_B(e[j->prox], sp);
      put_B(jac, j->row, j->prox, &B, 1.0);
    }
    for (int r = 0; r < 3; r++)
      jac[(j->row + r) * AD_NQ + AD_Q_POS(j->dist) + r] = -1.0;
    AdMat34 B = ad_quat_B(e[j->dist], sd);
    put_B(jac, j->row, j->dist, &B, -1.0);
  }
  for (int k = 0; k < 2; k++) {
    const DotJoint *j = &dot_joints[k];
    AdVec3 a, b;
    double c;
    dot_axes(m, k, &a, &b, &c);
    AdVec3 u = ad_m3_mul_v(A[j->bi], a), v = ad_m3_mul_v(A[j->bj], b);
    double s = 1.0;
    if (k == 0 && form == AD_ELBOW_SQUARED) {
      double phi;
      squared_form(ad_v3_dot(u, v), m->alpha, &phi, &s);
    }
    put_row4(jac, j->row, j->bi, ad_quat_B_tmul(e[j->bi], a, v), s);
    put_row4(jac, j->row, j->bj, ad_quat_B_tmul(e[j->bj], b, u), s);
  }
  for (int i = 0; i < AD_N_BODIES; i++)
    put_row4(jac, AD_CONS_NORM + i, i, e[i], 2.0);
}

/* Dot joint k at (e, ė): body axes a, b, their ground vectors u = A_i a,
 * v = A_j b and rates u̇ = B(e_i, a) ė_i, v̇ = B(e_j, b) ė_j (shared by
 * Ψq q̇ and γ). */
typedef struct {
  AdVec3 a, b, u, v, ud, vd;
} DotRates;

static DotRates dot_rates(const AdModel *m, int k, const AdQuat e[AD_N_BODIES],
                          const AdQuat ed[AD_N_BODIES])
{
  const DotJoint *j = &dot_joints[k];
  DotRates d;
  double c;
  dot_axes(m, k, &d.a, &d.b, &c);
  d.u = ad_m3_mul_v(ad_quat_to_rot(e[j->bi]), d.a);
  d.v = ad_m3_mul_v(ad_quat_to_rot(e[j->bj]), d.b);
  AdMat34 Bi = ad_quat_B(e[j->bi], d.a), Bj = ad_quat_B(e[j->bj], d.b);
  d.ud = ad_mat34_mul(&Bi, ed[j->bi]);
  d.vd = ad_mat34_mul(&Bj, ed[j->bj]);
  return d;
}

void ad_constraints_velocity(double psid[AD_NCONS], const AdModel *m, const double q[AD_NQ],
                             const double qd[AD_NQ])
{
  AD_ASSERT(psid && m && q && qd);
  AdQuat e[AD_N_BODIES], ed[AD_N_BODIES];
  for (int i = 0; i < AD_N_BODIES; i++) {
    e[i] = ad_q_eul(q, i);
    ed[i] = ad_q_eul(qd, i);
  }
  for (int k = 0; k < 3; k++) {
    const SphJoint *j = &sph_joints[k];
    AdVec3 sp, sd;
    sph_points(m, k, &sp, &sd);
    AdVec3 v = ad_v3(0.0, 0.0, 0.0);
    if (j->prox >= 0) {
      AdMat34 B = ad_quat_B(e[j->prox], sp);
      v = ad_v3_add(ad_q_pos(qd, j->prox), ad_mat34_mul(&B, ed[j->prox]));
    }
    AdMat34 B = ad_quat_B(e[j->dist], sd);
    v = ad_v3_sub(v, ad_v3_add(ad_q_pos(qd, j->dist), ad_mat34_mul(&B, ed[j->dist])));
    put3(psid + j->row, v);
  }
  for (int k = 0; k < 2; k++) {
    DotRates d = dot_rates(m, k, e, ed);
    psid[dot_joints[k].row] = ad_v3_dot(d.ud, d.v) + ad_v3_dot(d.u, d.vd);
  }
  for (int i = 0; i < AD_N_BODIES; i++)
    psid[AD_CONS_NORM + i] = 2.0 * ad_quat_dot(e[i], ed[i]);
}

void ad_constraints_gamma(double gamma[AD_NCONS], const AdModel *m, const double q[AD_NQ],
                          const double qd[AD_NQ])
{
  AD_ASSERT(gamma && m && q && qd);
  AdQuat e[AD_N_BODIES], ed[AD_N_BODIES];
  AdMat3 Ad[AD_N_BODIES]; /* A(ė): B(ė, s) ė = 2 A(ė) s since A(e) s is quadratic in e */
  for (int i = 0; i < AD_N_BODIES; i++) {
    e[i] = ad_q_eul(q, i);
    ed[i] = ad_q_eul(qd, i);
    Ad[i] = ad_quat_to_rot(ed[i]);
  }
  for (int k = 0; k < 3; k++) {
    const SphJoint *j = &sph_joints[k];
    AdVec3 sp, sd;
    sph_points(m, k, &sp, &sd);
    /* Ψ̈ = Ψq q̈ + 2 A(ė_p) s_p − 2 A(ė_d) s_d */
    AdVec3 g = ad_v3_scale(ad_m3_mul_v(Ad[j->dist], sd), 2.0);
    if (j->prox >= 0)
      g = ad_v3_sub(g, ad_v3_scale(ad_m3_mul_v(Ad[j->prox], sp), 2.0));
    put3(gamma + j->row, g);
  }
  for (int k = 0; k < 2; k++) {
    const DotJoint *j = &dot_joints[k];
    DotRates d = dot_rates(m, k, e, ed);
    /* (u·v)¨ = ü·v + 2 u̇·v̇ + u·v̈, the q̈-free part of ü being 2 A(ė_i) a */
    gamma[j->row] = -(2.0 * ad_v3_dot(ad_m3_mul_v(Ad[j->bi], d.a), d.v) + 2.0 * ad_v3_dot(d.ud, d.vd) +
                      2.0 * ad_v3_dot(d.u, ad_m3_mul_v(Ad[j->bj], d.b)));
  }
  for (int i = 0; i < AD_N_BODIES; i++)
    gamma[AD_CONS_NORM + i] = -2.0 * ad_quat_dot(ed[i], ed[i]);
}
