/* ext_load.c — a known external load (force, moment, point mass) on one
 * body, and eq. 30 with it (ext_load.h has the derivation).
 *
 * Pipeline position: inverse dynamics; called by the analysis (a load held
 * in the hand) and by the car-control demand.
 *
 * Eq. 30 with the load reads [R Ψqᵀ]{T; −λ} = M q̈ − Fw − Fc − Q_load. M is
 * block diagonal: the translational block m I and the rotational block
 * 4 Gᵀ J G; Q_load's rotational part 2 Gᵀ n' lies in the range of Gᵀ, where
 * 4 Gᵀ J G (Gᵀ J⁻¹ n' / (2|e|²)) = 2 Gᵀ n' (G Gᵀ = |e|² I). So
 * M q̈' = M q̈ − Q_load with q̈' = q̈ − (f/m, Gᵀ J⁻¹ n' / (2|e|²)) on the
 * loaded body, and either solver of invdyn.h is called with q̈'.
 */
#include "armdyn/ext_load.h"

#include <string.h>

AdExtLoad ad_ext_load_none(void)
{
  AdExtLoad l;
  memset(&l, 0, sizeof l);
  l.body = AD_BODY_HAND;
  return l;
}

int ad_ext_load_active(const AdExtLoad *load)
{
  if (!load)
    return 0;
  return load->mass_kg != 0.0 || ad_v3_norm(load->force_N) != 0.0 ||
         ad_v3_norm(load->moment_Nm) != 0.0;
}

AdExtLoad ad_ext_load_mirrored(const AdExtLoad *load)
{
  AdExtLoad l = *load;
  l.force_N.y = -l.force_N.y;
  /* An axial vector under the reflection diag(1, −1, 1): det · M n. */
  l.moment_Nm = ad_v3(-l.moment_Nm.x, l.moment_Nm.y, -l.moment_Nm.z);
  /* The offset is in the body frame, which mirroring maps onto the right
   * arm's frame with y medial on both sides: it keeps its components. */
  return l;
}

AdVec3 ad_ext_load_point(const AdModel *m, const AdExtLoad *load)
{
  return ad_v3_add(ad_v3(-m->body[load->body].b, 0.0, 0.0), load->offset_m);
}

/* The total force (N, ground) and moment about the CoM (N·m, body frame)
 * of the load on its body at this state. */
static void load_wrench(AdVec3 *f, AdVec3 *n_body, const AdModel *m, const double q[AD_NQ],
                        const double qd[AD_NQ], const double qdd[AD_NQ], const AdExtLoad *load)
{
  int b = load->body;
  AdQuat e = ad_q_eul(q, b);
  AdMat3 A = ad_quat_to_rot(e);
  AdVec3 s = ad_ext_load_point(m, load);
  AdVec3 force = load->force_N;
  if (load->mass_kg > 0.0) {
    /* a_P = r̈ + A (ω̇' × s' + ω' × (ω' × s')), ω' = 2 G ė, ω̇' = 2 G ë. */
    AdVec3 w = ad_quat_omega_body(e, ad_q_eul(qd, b));
    AdVec3 wd = ad_quat_omegadot_body(e, ad_q_eul(qdd, b));
    AdVec3 rel = ad_v3_add(ad_v3_cross(wd, s), ad_v3_cross(w, ad_v3_cross(w, s)));
    AdVec3 acc = ad_v3_add(ad_q_pos(qdd, b), ad_m3_mul_v(A, rel));
    force = ad_v3_add(force, ad_v3_scale(ad_v3_sub(m->gravity, acc), load->mass_kg));
  }
  *f = force;
  *n_body = ad_v3_add(ad_v3_cross(s, ad_m3_tmul_v(A, force)), ad_m3_tmul_v(A, load->moment_Nm));
}

void ad_ext_load_generalised(double Q[AD_NQ], const AdModel *m, const double q[AD_NQ],
                             const double qd[AD_NQ], const double qdd[AD_NQ],
                             const AdExtLoad *load)
{
  memset(Q, 0, sizeof(double) * AD_NQ);
  if (!ad_ext_load_active(load))
    return;
  AdVec3 f, n;
  load_wrench(&f, &n, m, q, qd, qdd, load);
  int b = load->body;
  ad_q_set_pos(Q, b, f);
  AdMat34 G = ad_quat_G(ad_q_eul(q, b));
  AdQuat qp = ad_mat34_tmul(&G, ad_v3_scale(n, 2.0));
  ad_q_set_eul(Q, b, qp);
}

static int load_finite(const AdExtLoad *l)
{
  return ad_v3_isfinite(l->offset_m) && ad_v3_isfinite(l->force_N) &&
         ad_v3_isfinite(l->moment_Nm) && isfinite(l->mass_kg);
}

AdStatus ad_invdyn_load_frame(AdInvdynResult *out, const AdModel *m, AdInvdynWork *w,
                              AdInvdynSolver solver, const double q[AD_NQ],
                              const double qd[AD_NQ], const double qdd[AD_NQ],
                              const AdExtLoad *load, AdError *err)
{
  if (!ad_ext_load_active(load))
    return ad_invdyn_frame(out, m, w, solver, q, qd, qdd, err);
  if (load->body < 0 || load->body >= AD_N_BODIES)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "external load: body %d is not 0, 1 or 2",
                        load->body);
  if (!load_finite(load) || load->mass_kg < 0.0)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "external load: force, moment, point or mass not finite or negative mass");
  for (int i = 0; i < AD_NQ; i++)
    if (!isfinite(q[i]) || !isfinite(qd[i]) || !isfinite(qdd[i]))
      return ad_invdyn_frame(out, m, w, solver, q, qd, qdd, err); /* its message */
  AdVec3 f, n;
  load_wrench(&f, &n, m, q, qd, qdd, load);
  int b = load->body;
  const AdBodyParams *bp = &m->body[b];
  double qdd2[AD_NQ];
  memcpy(qdd2, qdd, sizeof qdd2);
  ad_q_set_pos(qdd2, b, ad_v3_sub(ad_q_pos(qdd, b), ad_v3_scale(f, 1.0 / bp->mass)));
  AdQuat e = ad_q_eul(q, b);
  double e2 = ad_quat_dot(e, e);
  AdVec3 jn = ad_v3(n.x / bp->Jxx, n.y / bp->Jyy, n.z / bp->Jzz);
  AdMat34 G = ad_quat_G(e);
  AdQuat de = ad_mat34_tmul(&G, ad_v3_scale(jn, 1.0 / (2.0 * e2)));
  AdQuat edd = ad_q_eul(qdd, b);
  for (int k = 0; k < 4; k++)
    edd.e[k] -= de.e[k];
  ad_q_set_eul(qdd2, b, edd);
  return ad_invdyn_frame(out, m, w, solver, q, qd, qdd2, err);
}
