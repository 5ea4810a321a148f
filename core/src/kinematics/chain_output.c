/* chain_output.c — step 5 of the consistent kinematics (consistent.c):
 * from a frame's joint-space state (the arm's orientation, the 4 elbow and
 * wrist angles, their rates and accelerations) the model's q, q̇, q̈ along
 * the chain (kin_motion, chain.c), the reported Cardan angles with their
 * rates and accelerations, and the segments' marker residuals.
 *
 * Pipeline position: after the joint-space fit, projections and the
 * pronation step, before inverse dynamics (eq. 30).
 */
#include "kin_internal.h"
#include "rts_taylor.h"

#include "armdyn/forward_kinematics.h"

#include <math.h>
#include <string.h>

/* Cardan shoulder rates and accelerations from the arm's ω, ω̇ (ground):
 * ω = Σ θ̇_j â_j with â0 = −Y, â1 = Rot_Y(−π/2 − θ0) Z, â2 = x1, and
 * ω̇ = Σ θ̈_j â_j + θ̇0 θ̇1 â0 × â1 + θ̇2 ω × â2. NaN at the gimbal lock. */
static void shoulder_rates(double rate[3], double acc[3], const double ang[3], AdMat3 R1,
                           AdVec3 w, AdVec3 wd)
{
  double phi = -AD_PI / 2 - ang[0];
  AdVec3 a0 = ad_v3(0, -1, 0), a1 = ad_v3(sin(phi), 0, cos(phi)), a2 = ad_m3_col(R1, 0);
  double det = ad_v3_dot(a0, ad_v3_cross(a1, a2));
  if (!(fabs(det) > 1e-6)) {
    rate[0] = rate[1] = rate[2] = acc[0] = acc[1] = acc[2] = NAN;
    return;
  }
  AdVec3 c12 = ad_v3_cross(a1, a2), c20 = ad_v3_cross(a2, a0), c01 = ad_v3_cross(a0, a1);
  rate[0] = ad_v3_dot(w, c12) / det;
  rate[1] = ad_v3_dot(w, c20) / det;
  rate[2] = ad_v3_dot(w, c01) / det;
  AdVec3 b = ad_v3_sub(wd, ad_v3_scale(c01, rate[0] * rate[1]));
  b = ad_v3_sub(b, ad_v3_scale(ad_v3_cross(w, a2), rate[2]));
  acc[0] = ad_v3_dot(b, c12) / det;
  acc[1] = ad_v3_dot(b, c20) / det;
  acc[2] = ad_v3_dot(b, c01) / det;
}

/* The Cardan shoulder angles of forward_kinematics.h (flexion, abduction,
 * rotation) of the arm's orientation R1, as ad_fk_angles_from_rotations
 * computes them (Rot_Y(−π/2)ᵀ R1 = Rot_y(−flexion) Rot_z(abduction)
 * Rot_x(rotation)), without the elbow and wrist, which the chain gives
 * directly; 0 at the gimbal lock. */
static int shoulder_cardan(double ang[3], AdMat3 R1)
{
  double(*r)[3] = R1.m;
  double cb = sqrt(r[1][1] * r[1][1] + r[1][2] * r[1][2]);
  if (cb < 1e-9)
    return 0;
  ang[0] = -atan2(r[0][0], r[2][0]);
  ang[1] = atan2(r[1][0], cb);
  ang[2] = atan2(-r[1][2], r[1][1]);
  return 1;
}

void kin_clear_frame(AdTrialKinematics *out, size_t f)
{
  for (int j = 0; j < AD_NQ; j++)
    out->q[f * AD_NQ + (size_t)j] = out->qd[f * AD_NQ + (size_t)j] =
        out->qdd[f * AD_NQ + (size_t)j] = NAN;
  for (int j = 0; j < AD_N_JOINT_ANGLES; j++)
    out->theta[f * 7 + (size_t)j] = out->theta_d[f * 7 + (size_t)j] =
        out->theta_dd[f * 7 + (size_t)j] = NAN;
  for (int s = 0; s < 3; s++)
    out->residual_m[f * 3 + (size_t)s] = NAN;
  out->valid[f] = 0;
}


void kin_emit_frame(AdTrialKinematics *out, size_t f, const KinState *x, double prev_ang[3],
                    int *have_ang, const AdModel *m, const AdStaticTrial *st,
                    const AdMarkerTrial *mt)
{
  kin_emit_frame_turns(out, f, x, NULL, prev_ang, have_ang, m, st, mt);
}

void kin_emit_frame_turns(AdTrialKinematics *out, size_t f, const KinState *x,
                          const KinTurns *t, double prev_ang[3], int *have_ang, const AdModel *m,
                          const AdStaticTrial *st, const AdMarkerTrial *mt)
{
  KinPose pose;
  KinMotion mo;
  AdVec3 pred[AD_N_DYN_MARKERS];
  kin_pose_output(&pose, pred, &mo, out->q + f * AD_NQ, out->qd + f * AD_NQ,
                  out->qdd + f * AD_NQ, m, st, x, t, rts_avx2());
  /* Reported angles: the Cardan shoulder from the arm's orientation, kept
   * on one branch from frame to frame. */
  double ang[3], *th = out->theta + f * 7;
  if (!shoulder_cardan(ang, pose.R[0]))
    memcpy(ang, prev_ang, sizeof(double) * 3); /* exactly at the gimbal lock */
  for (int j = 0; j < 3; j++) {
    /* remainder(d, 2π) is d itself when |d| ≤ π: libm only when it is not. */
    double d = ang[j] - prev_ang[j];
    th[j] = *have_ang ? prev_ang[j] + (fabs(d) <= AD_PI ? d : remainder(d, 2.0 * AD_PI)) : ang[j];
  }
  memcpy(prev_ang, th, sizeof(double) * 3);
  *have_ang = 1;
  shoulder_rates(out->theta_d + f * 7, out->theta_dd + f * 7, th, pose.R[0], mo.w[0], mo.wd[0]);
  for (int j = 0; j < 4; j++) {
    th[3 + j] = x->th[j];
    out->theta_d[f * 7 + 3 + (size_t)j] = x->v[3 + j];
    out->theta_dd[f * 7 + 3 + (size_t)j] = x->vd[3 + j];
  }
  /* Residuals: the measured markers against the model. */
  const AdVec3 *pos = mt->pos + f * AD_N_DYN_MARKERS;
  const unsigned char *pr = mt->present + f * AD_N_DYN_MARKERS;
  for (int s = 0; s < 3; s++) {
    double ss = 0.0;
    int all = 1;
    for (int k = 0; k < 3; k++) {
      int i = 3 * s + k;
      all &= pr[i] != 0;
      AdVec3 e = ad_v3_sub(pos[i], pred[i]);
      ss += ad_v3_dot(e, e);
    }
    out->residual_m[f * 3 + (size_t)s] = all ? sqrt(ss / 3.0) : (double)NAN;
  }
  out->valid[f] = 1;
}
