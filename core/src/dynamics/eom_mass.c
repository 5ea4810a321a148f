/* eom_mass.c — the mass matrix of eq. 5–6 in Euler parameters (eom.h):
 * M_i = diag(m_i I3, 4 G_iᵀ J_i G_i). */
#include "armdyn/eom.h"

#include <string.h>

void ad_eom_mass_matrix(double mass[AD_NQ * AD_NQ], const AdModel *m, const double q[AD_NQ])
{
  AD_ASSERT(mass && m && q);
  memset(mass, 0, sizeof(double) * AD_NQ * AD_NQ);
  for (int i = 0; i < AD_N_BODIES; i++) {
    const AdBodyParams *b = &m->body[i];
    double J[3] = {b->Jxx, b->Jyy, b->Jzz};
    for (int k = 0; k < 3; k++)
      mass[(AD_Q_POS(i) + k) * AD_NQ + AD_Q_POS(i) + k] = b->mass;
    AdMat34 G = ad_quat_G(ad_q_eul(q, i));
    for (int r = 0; r < 4; r++)
      for (int c = 0; c < 4; c++) {
        double s = 0.0;
        for (int k = 0; k < 3; k++)
          s += G.m[k][r] * J[k] * G.m[k][c];
        mass[(AD_Q_EUL(i) + r) * AD_NQ + AD_Q_EUL(i) + c] = 4.0 * s;
      }
  }
}

void ad_eom_mass_times(double out[AD_NQ], const AdModel *m, const double q[AD_NQ],
                       const double qdd[AD_NQ])
{
  AD_ASSERT(out && m && q && qdd);
  for (int i = 0; i < AD_N_BODIES; i++) {
    const AdBodyParams *b = &m->body[i];
    ad_q_set_pos(out, i, ad_v3_scale(ad_q_pos(qdd, i), b->mass));
    AdMat34 G = ad_quat_G(ad_q_eul(q, i));
    AdVec3 w = ad_mat34_mul(&G, ad_q_eul(qdd, i)); /* G ë */
    AdVec3 Jw = ad_v3(4.0 * b->Jxx * w.x, 4.0 * b->Jyy * w.y, 4.0 * b->Jzz * w.z);
    ad_q_set_eul(out, i, ad_mat34_tmul(&G, Jw));
  }
}
