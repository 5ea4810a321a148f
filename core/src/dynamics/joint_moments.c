/* joint_moments.c — clinical net joint moments on the distal segments from
 * T and λ of eq. 30 (joint_moments.h gives every sign). */
#include "armdyn/joint_moments.h"

void ad_joint_moments(AdJointMoments *out, const AdModel *m, const double q[AD_NQ],
                      const AdInvdynResult *r)
{
  AD_ASSERT(out && m && q && r);
  AdMat3 A[AD_N_BODIES];
  for (int i = 0; i < AD_N_BODIES; i++) {
    AdQuat e = ad_q_eul(q, i);
    if (ad_quat_normalize(&e) != AD_OK)
      e = ad_quat_identity();
    A[i] = ad_quat_to_rot(e);
  }
  const double *T = r->torque;
  AdVec3 x1 = ad_m3_col(A[0], 0), y1 = ad_m3_col(A[0], 1), z1 = ad_m3_col(A[0], 2);
  AdVec3 g12 = ad_m3_mul_v(A[0], m->g12), f22 = ad_m3_mul_v(A[1], m->f22);
  AdVec3 g23 = ad_m3_mul_v(A[1], m->g23), h23 = ad_m3_mul_v(A[1], m->h23);
  AdVec3 h33 = ad_m3_mul_v(A[2], m->h33);

  AdVec3 Ms = ad_m3_mul_v(A[0], ad_v3(T[0], T[1], T[2]));
  AdVec3 Me = ad_v3_add(ad_v3_add(ad_v3_scale(g12, -T[3]), ad_v3_scale(f22, T[4])),
                        ad_v3_scale(ad_v3_cross(g12, f22), r->lambda[AD_CONS_ELBOW_ANGLE]));
  AdVec3 Mw = ad_v3_add(ad_v3_add(ad_v3_scale(g23, -T[5]), ad_v3_scale(h23, -T[6])),
                        ad_v3_scale(ad_v3_cross(g23, h33), r->lambda[AD_CONS_WRIST_ANGLE]));
  out->net[0] = Ms;
  out->net[1] = Me;
  out->net[2] = Mw;
  out->shoulder_flexion = -ad_v3_dot(Ms, y1);
  out->shoulder_abduction = ad_v3_dot(Ms, z1);
  out->shoulder_int_rotation = ad_v3_dot(Ms, x1);
  out->elbow_flexion = -ad_v3_dot(Me, g12);
  out->elbow_pronation = ad_v3_dot(Me, f22);
  out->wrist_flexion = -ad_v3_dot(Mw, g23);
  out->wrist_radial_dev = ad_v3_dot(Mw, h33);
}
