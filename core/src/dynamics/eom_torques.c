/* eom_torques.c — the 21×7 matrix R of eq. 12–25: the generalised forces
 * of the seven joint-torque components (eom.h; signs of eqs. 14–24). */
#include "armdyn/eom.h"

#include <string.h>

/* n[col][body]: body-frame torque (per unit torque component) that column
 * col applies to each body; R's column is then 2 G_bodyᵀ n (eq. 13). */
static void torque_axes(AdVec3 n[AD_NTORQUE][AD_N_BODIES], const AdModel *m, const double q[AD_NQ])
{
  AdMat3 A[AD_N_BODIES];
  for (int i = 0; i < AD_N_BODIES; i++)
    A[i] = ad_quat_to_rot(ad_q_eul(q, i));
  AdVec3 z = ad_v3(0.0, 0.0, 0.0);
  for (int c = 0; c < AD_NTORQUE; c++)
    for (int i = 0; i < AD_N_BODIES; i++)
      n[c][i] = z;
  /* eq. 14–16: T10 on the arm, arm axes f11, g11, h11 */
  n[0][0] = ad_v3(1.0, 0.0, 0.0);
  n[1][0] = ad_v3(0.0, 1.0, 0.0);
  n[2][0] = ad_v3(0.0, 0.0, 1.0);
  /* eq. 17, 19: T12y1 along +g12 on the arm, −g12 on the forearm */
  n[3][0] = m->g12;
  n[3][1] = ad_v3_scale(ad_m3_tmul_v(A[1], ad_m3_mul_v(A[0], m->g12)), -1.0);
  /* eq. 18, 20: T21x2 along +f22 on the forearm, −f22 on the arm */
  n[4][0] = ad_v3_scale(ad_m3_tmul_v(A[0], ad_m3_mul_v(A[1], m->f22)), -1.0);
  n[4][1] = m->f22;
  /* eq. 21–24: T32y2, T32z2 along +g23, +h23 on the forearm, − on the hand */
  n[5][1] = m->g23;
  n[5][2] = ad_v3_scale(ad_m3_tmul_v(A[2], ad_m3_mul_v(A[1], m->g23)), -1.0);
  n[6][1] = m->h23;
  n[6][2] = ad_v3_scale(ad_m3_tmul_v(A[2], ad_m3_mul_v(A[1], m->h23)), -1.0);
}

void ad_eom_torque_matrix(double r[AD_NQ * AD_NTORQUE], const AdModel *m, const double q[AD_NQ])
{
  AD_ASSERT(r && m && q);
  memset(r, 0, sizeof(double) * AD_NQ * AD_NTORQUE);
  AdVec3 n[AD_NTORQUE][AD_N_BODIES];
  torque_axes(n, m, q);
  for (int i = 0; i < AD_N_BODIES; i++) {
    AdMat34 G = ad_quat_G(ad_q_eul(q, i));
    for (int c = 0; c < AD_NTORQUE; c++) {
      AdQuat f = ad_mat34_tmul(&G, n[c][i]);
      for (int k = 0; k < 4; k++)
        r[(AD_Q_EUL(i) + k) * AD_NTORQUE + c] = 2.0 * f.e[k];
    }
  }
}

void ad_eom_torque_force(double out[AD_NQ], const AdModel *m, const double q[AD_NQ],
                         const double torque[AD_NTORQUE])
{
  AD_ASSERT(out && m && q && torque);
  AdVec3 n[AD_NTORQUE][AD_N_BODIES];
  torque_axes(n, m, q);
  for (int i = 0; i < AD_N_BODIES; i++) {
    AdVec3 t = ad_v3(0.0, 0.0, 0.0);
    for (int c = 0; c < AD_NTORQUE; c++)
      t = ad_v3_add(t, ad_v3_scale(n[c][i], torque[c]));
    AdMat34 G = ad_quat_G(ad_q_eul(q, i));
    ad_q_set_pos(out, i, ad_v3(0.0, 0.0, 0.0));
    ad_q_set_eul(out, i, ad_quat_scale(ad_mat34_tmul(&G, t), 2.0));
  }
}
