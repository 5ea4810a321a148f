/* eom_forces.c — the known generalised forces of eq. 28: weight Fw
 * (eq. 10–11) and quadratic-velocity forces Fc (eq. 7–9) (eom.h). */
#include "armdyn/eom.h"

void ad_eom_weight(double out[AD_NQ], const AdModel *m)
{
  AD_ASSERT(out && m);
  for (int i = 0; i < AD_N_BODIES; i++) {
    ad_q_set_pos(out, i, ad_v3_scale(m->gravity, m->body[i].mass));
    ad_q_set_eul(out, i, ad_quat(0.0, 0.0, 0.0, 0.0));
  }
}

void ad_eom_quadratic_velocity(double out[AD_NQ], const AdModel *m, const double q[AD_NQ],
                               const double qd[AD_NQ])
{
  AD_ASSERT(out && m && q && qd);
  for (int i = 0; i < AD_N_BODIES; i++) {
    const AdBodyParams *b = &m->body[i];
    /* eq. 7 with Ġ = G(ė) (REFERENCE §0.1): 8 Ġᵀ J Ġ e */
    AdMat34 Gd = ad_quat_G(ad_q_eul(qd, i));
    AdVec3 v = ad_mat34_mul(&Gd, ad_q_eul(q, i));
    AdVec3 Jv = ad_v3(8.0 * b->Jxx * v.x, 8.0 * b->Jyy * v.y, 8.0 * b->Jzz * v.z);
    ad_q_set_pos(out, i, ad_v3(0.0, 0.0, 0.0));
    ad_q_set_eul(out, i, ad_mat34_tmul(&Gd, Jv));
  }
}
