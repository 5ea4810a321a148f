/* forward_kinematics.c — joint angles → consistent q, q̇, q̈ of the three
 * bodies, and body orientations → joint angles (see forward_kinematics.h
 * for the angle conventions).
 *
 * Pipeline position: virtual lab and consistent kinematics, upstream of
 * eq. 30. The constraints it satisfies by construction are those of
 * constraints.h: spherical shoulder, elbow (spherical + g12·f22 = cos α),
 * cardan wrist (spherical + g23·h33 = 0), unit Euler parameters.
 *
 * Each body's orientation is a chain of elementary rotations about axes
 * fixed in the moving frame. For one step R = Rot(u, θ) after a frame
 * with body angular velocity ω'₋ and acceleration ω̇'₋:
 *   ω'  = Rᵀ ω'₋ + u θ̇,
 *   ω̇' = Rᵀ ω̇'₋ + (Rᵀ ω'₋) × u θ̇ + u θ̈,
 * (since d/dt Rᵀ v = Rᵀ v̇ + (Rᵀ v) × u θ̇), and the Euler parameters are
 * the product e ⊗ (cos θ/2, u sin θ/2). Points: a body point s' has
 * ground velocity ω × (A s') and acceleration ω̇ × (A s') + ω × (ω × A s'),
 * with ω = A ω', ω̇ = A ω̇'.
 */
#include "armdyn/forward_kinematics.h"

#include "armdyn/euler.h"

#include <math.h>
#include <string.h>

static AdVec3 axis_vec(int k) { return ad_v3(k == 0, k == 1, k == 2); }

/* Rot(axis k, θ)ᵀ v: v rotated by −θ about coordinate axis k. */
static AdVec3 rot_t(int k, double th, AdVec3 v)
{
  double c = cos(th), s = sin(th);
  switch (k) {
  case 0: return ad_v3(v.x, c * v.y + s * v.z, -s * v.y + c * v.z);
  case 1: return ad_v3(c * v.x - s * v.z, v.y, s * v.x + c * v.z);
  default: return ad_v3(c * v.x + s * v.y, -s * v.x + c * v.y, v.z);
  }
}

/* State of a frame along the chain. */
typedef struct {
  AdQuat e;
  AdVec3 w;  /* ω', body frame */
  AdVec3 wd; /* ω̇', body frame */
} Frame;

/* One elementary rotation about body axis k by θ (rate θd, accel θdd). */
static void chain_step(Frame *f, int k, double th, double thd, double thdd)
{
  AdVec3 u = axis_vec(k);
  AdVec3 wt = rot_t(k, th, f->w);
  f->w = ad_v3_add(wt, ad_v3_scale(u, thd));
  f->wd = ad_v3_add(ad_v3_add(rot_t(k, th, f->wd), ad_v3_scale(ad_v3_cross(wt, u), thd)),
                    ad_v3_scale(u, thdd));
  AdQuat r = ad_quat(cos(0.5 * th), 0.0, 0.0, 0.0);
  r.e[1 + k] = sin(0.5 * th);
  f->e = ad_quat_mul(f->e, r);
}

/* Body chains. Signs make each angle positive in its clinical direction. */
static void chain_arm(Frame *f, const AdJointState *js)
{
  const double *a = js->angle, *r = js->rate, *c = js->accel;
  Frame g = {ad_quat_identity(), {0, 0, 0}, {0, 0, 0}};
  /* Rest Rot_Y(−π/2) and flexion about −y share the axis. */
  chain_step(&g, 1, -AD_PI / 2 - a[0], -r[0], -c[0]);
  chain_step(&g, 2, a[1], r[1], c[1]);
  chain_step(&g, 0, a[2], r[2], c[2]);
  *f = g;
}

static void chain_forearm(Frame *f, const AdJointState *js, double valgus)
{
  const double *a = js->angle, *r = js->rate, *c = js->accel;
  chain_step(f, 1, -a[3], -r[3], -c[3]);
  chain_step(f, 2, AD_PI / 2 - valgus, 0.0, 0.0);
  chain_step(f, 0, a[4], r[4], c[4]);
}

static void chain_hand(Frame *f, const AdJointState *js)
{
  const double *a = js->angle, *r = js->rate, *c = js->accel;
  chain_step(f, 1, -a[5], -r[5], -c[5]);
  chain_step(f, 2, a[6], r[6], c[6]);
}

static const char *const angle_names[AD_N_JOINT_ANGLES] = {
  "shoulder flexion", "shoulder abduction", "shoulder rotation", "elbow flexion",
  "pronation", "wrist flexion", "wrist radial deviation",
};

const char *ad_fk_angle_name(int j)
{
  return j >= 0 && j < AD_N_JOINT_ANGLES ? angle_names[j] : NULL;
}

/* Writes body i's orientation block of q, q̇, q̈ and its rotation. */
static void store_body(AdFkResult *out, int i, const Frame *f)
{
  ad_q_set_eul(out->q, i, f->e);
  ad_q_set_eul(out->qd, i, ad_quat_rate_from_omega_body(f->e, f->w));
  ad_q_set_eul(out->qdd, i, ad_quat_accel_from_body(f->e, f->w, f->wd));
  out->R[i] = ad_quat_to_rot(f->e);
  out->omega[i] = f->w;
  out->omega_dot[i] = f->wd;
}

/* Moves from a known point p (vel v, acc a) of body i by the body vector s'. */
static void transport(const AdFkResult *out, int i, AdVec3 s_body, AdVec3 p, AdVec3 v, AdVec3 a,
                      AdVec3 *pn, AdVec3 *vn, AdVec3 *an)
{
  AdVec3 s = ad_m3_mul_v(out->R[i], s_body);
  AdVec3 w = ad_m3_mul_v(out->R[i], out->omega[i]);
  AdVec3 wd = ad_m3_mul_v(out->R[i], out->omega_dot[i]);
  AdVec3 ws = ad_v3_cross(w, s);
  *pn = ad_v3_add(p, s);
  *vn = ad_v3_add(v, ws);
  *an = ad_v3_add(a, ad_v3_add(ad_v3_cross(wd, s), ad_v3_cross(w, ws)));
}

static void store_com(AdFkResult *out, int i, AdVec3 p, AdVec3 v, AdVec3 a)
{
  ad_q_set_pos(out->q, i, p);
  ad_q_set_pos(out->qd, i, v);
  ad_q_set_pos(out->qdd, i, a);
}

static int same_axis(AdVec3 a, AdVec3 b) { return ad_v3_norm(ad_v3_sub(a, b)) < 1e-9; }

AdStatus ad_fk_solve(const AdModel *m, const AdJointState *js, AdFkResult *out, AdError *err)
{
  AD_ASSERT(m && js && out);
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++)
    if (!isfinite(js->angle[j]) || !isfinite(js->rate[j]) || !isfinite(js->accel[j]))
      return ad_error_set(err, AD_ERR_BAD_INPUT,
                          "forward kinematics: %s angle, rate or acceleration is not finite",
                          angle_names[j]);
  if (!same_axis(m->g12, ad_v3(0, 1, 0)) || !same_axis(m->f22, ad_v3(1, 0, 0)) ||
      !same_axis(m->g23, ad_v3(0, 1, 0)) || !same_axis(m->h33, ad_v3(0, 0, 1)))
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "forward kinematics: the joint axes are not those of DESIGN §3 "
                        "(g12 = arm y, f22 = forearm x, g23 = forearm y, h33 = hand z)");
  Frame f;
  chain_arm(&f, js);
  store_body(out, 0, &f);
  chain_forearm(&f, js, m->alpha);
  store_body(out, 1, &f);
  chain_hand(&f, js);
  store_body(out, 2, &f);

  /* Along the chain: shoulder → arm CoM → elbow → forearm CoM → wrist →
   * hand CoM → hand end, each step a body vector. */
  const AdVec3 prox[3] = {m->shoulder_arm, m->elbow_forearm, m->wrist_hand};
  const AdVec3 dist[3] = {m->elbow_arm, m->wrist_forearm, ad_v3(-m->body[2].b, 0, 0)};
  AdVec3 zero = ad_v3(0, 0, 0);
  AdVec3 p = m->shoulder_centre, v = zero, a = zero, c, cv, ca;
  out->point[AD_FK_SHOULDER] = p;
  out->point_vel[AD_FK_SHOULDER] = v;
  out->point_acc[AD_FK_SHOULDER] = a;
  for (int i = 0; i < 3; i++) {
    transport(out, i, ad_v3_scale(prox[i], -1.0), p, v, a, &c, &cv, &ca);
    store_com(out, i, c, cv, ca);
    transport(out, i, dist[i], c, cv, ca, &p, &v, &a);
    out->point[i + 1] = p;
    out->point_vel[i + 1] = v;
    out->point_acc[i + 1] = a;
  }
  return AD_OK;
}

AdStatus ad_fk_jacobian(const AdModel *m, const double angle[AD_N_JOINT_ANGLES],
                        double dq[AD_NQ * AD_N_JOINT_ANGLES],
                        double domega[3][3 * AD_N_JOINT_ANGLES], AdError *err)
{
  AD_ASSERT(m && angle && dq);
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++) {
    /* Velocities are linear in the rates: a unit rate of angle j gives column j. */
    AdJointState js;
    memset(&js, 0, sizeof js);
    memcpy(js.angle, angle, sizeof js.angle);
    js.rate[j] = 1.0;
    AdFkResult r;
    AdStatus st = ad_fk_solve(m, &js, &r, err);
    if (st != AD_OK)
      return st;
    for (int i = 0; i < AD_NQ; i++)
      dq[i * AD_N_JOINT_ANGLES + j] = r.qd[i];
    if (domega)
      for (int b = 0; b < 3; b++) {
        domega[b][0 * AD_N_JOINT_ANGLES + j] = r.omega[b].x;
        domega[b][1 * AD_N_JOINT_ANGLES + j] = r.omega[b].y;
        domega[b][2 * AD_N_JOINT_ANGLES + j] = r.omega[b].z;
      }
  }
  return AD_OK;
}

/* Intrinsic y–z–x Cardan angles of M = Rot_y(a) Rot_z(b) Rot_x(c):
 * M x̂ = (cos a cos b, sin b, −sin a cos b), ŷᵀ M = (sin b, cos b cos c, −cos b sin c). */
static int cardan_yzx(AdMat3 M, double *a, double *b, double *c)
{
  double cb = hypot(M.m[1][1], M.m[1][2]);
  *b = atan2(M.m[1][0], cb);
  if (cb < 1e-9)
    return -1;
  *a = atan2(-M.m[2][0], M.m[0][0]);
  *c = atan2(-M.m[1][2], M.m[1][1]);
  return 0;
}

static int is_rotation(AdMat3 R)
{
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      if (!isfinite(R.m[i][j]))
        return 0;
  AdMat3 P = ad_m3_mul(ad_m3_transpose(R), R);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      if (fabs(P.m[i][j] - (i == j)) > 1e-6)
        return 0;
  double det = ad_v3_dot(ad_m3_col(R, 0), ad_v3_cross(ad_m3_col(R, 1), ad_m3_col(R, 2)));
  return det > 0.0;
}

AdStatus ad_fk_angles_from_rotations(const AdMat3 R[3], double valgus_rad,
                                     double angle[AD_N_JOINT_ANGLES], double off[2], AdError *err)
{
  AD_ASSERT(R && angle);
  static const char *const body_names[3] = {"arm", "forearm", "hand"};
  for (int i = 0; i < 3; i++)
    if (!is_rotation(R[i]))
      return ad_error_set(err, AD_ERR_BAD_INPUT,
                          "joint angles: the %s orientation is not a rotation matrix",
                          body_names[i]);
  if (!isfinite(valgus_rad))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "joint angles: valgus angle is not finite");
  /* Arm relative to rest: Rot_Y(−π/2)ᵀ R1 = Rot_y(−flex) Rot_z(abd) Rot_x(rot). */
  AdMat3 rest = {{{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}}; /* Rot_Y(−π/2) */
  double a, b, c;
  if (cardan_yzx(ad_m3_mul(ad_m3_transpose(rest), R[0]), &a, &b, &c) != 0)
    return ad_error_set(err, AD_ERR_DEGENERATE,
                        "joint angles: shoulder abduction at ±90° (gimbal singularity)");
  angle[0] = -a;
  angle[1] = b;
  angle[2] = c;
  if (cardan_yzx(ad_m3_mul(ad_m3_transpose(R[0]), R[1]), &a, &b, &c) != 0)
    return ad_error_set(err, AD_ERR_DEGENERATE,
                        "joint angles: forearm axis along the elbow flexion axis");
  angle[3] = -a;
  angle[4] = c;
  double off0 = b - (AD_PI / 2 - valgus_rad);
  double cw;
  if (cardan_yzx(ad_m3_mul(ad_m3_transpose(R[1]), R[2]), &a, &b, &cw) != 0)
    return ad_error_set(err, AD_ERR_DEGENERATE,
                        "joint angles: hand axis along the wrist flexion axis");
  angle[5] = -a;
  angle[6] = b;
  if (off) {
    off[0] = off0;
    off[1] = cw;
  }
  return AD_OK;
}

AdStatus ad_fk_angles_from_q(const double q[21], double valgus_rad,
                             double angle[AD_N_JOINT_ANGLES], double off[2], AdError *err)
{
  AD_ASSERT(q && angle);
  AdMat3 R[3];
  for (int i = 0; i < 3; i++) {
    AdQuat e = ad_q_eul(q, i);
    if (ad_quat_normalize(&e) != AD_OK)
      return ad_error_set(err, AD_ERR_BAD_INPUT,
                          "joint angles: Euler parameters of body %d are zero or not finite", i + 1);
    R[i] = ad_quat_to_rot(e);
  }
  return ad_fk_angles_from_rotations(R, valgus_rad, angle, off, err);
}
