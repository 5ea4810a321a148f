/* raw.c — the paper's direct kinematics path: smoothed markers → segment
 * poses, angular velocities and accelerations → q, q̇, q̈ (kinematics.h).
 *
 * Pipeline position: the "raw" alternative between the marker trial and
 * inverse dynamics (eq. 30); the markers are smoothed by marker_smoothing.c. It does not enforce Ψ(q) = 0: the shoulder,
 * elbow and wrist points of adjacent segments only coincide as well as the
 * markers say.
 */
#include "armdyn/euler.h"
#include "armdyn/kinematics.h"
#include "armdyn/linalg.h"
#include "armdyn/pose.h"
#include "kin_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* x = I⁻¹ b for the symmetric positive definite 3×3 I (non-collinear
 * markers); 0 when it is not. */
static int solve3(AdVec3 *x, AdMat3 im, AdVec3 b)
{
  double a[9], v[3] = {b.x, b.y, b.z};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      a[3 * i + j] = im.m[i][j];
  if (ad_la_spd_solve(a, 3, v, 1) != AD_OK)
    return 0;
  *x = ad_v3(v[0], v[1], v[2]);
  return 1;
}

static AdVec3 mean3(const AdVec3 p[3])
{
  return ad_v3_scale(ad_v3_add(ad_v3_add(p[0], p[1]), p[2]), 1.0 / 3.0);
}

static void set_nan_frame(AdTrialKinematics *out, size_t f)
{
  for (int j = 0; j < AD_NQ; j++)
    out->q[f * AD_NQ + j] = out->qd[f * AD_NQ + j] = out->qdd[f * AD_NQ + j] = NAN;
  out->valid[f] = 0;
}

AdStatus ad_kinematics_raw(AdTrialKinematics *out, const AdModel *m, const AdStaticTrial *st,
                           const AdMarkerTrial *mt, const AdSmoothOptions *smooth,
                           AdError *err)
{
  AD_ASSERT(out && m && st && mt && smooth && out->n_frames == mt->n_frames);
  size_t n = mt->n_frames;
  KinMarkers km;
  AdStatus status = kin_smooth_markers(&km, out, mt, smooth, err);
  if (status != AD_OK)
    return status;
  const double *ss = km.pos, *sv = km.vel, *sa = km.acc;
  const unsigned char *val = km.valid;
  AdQuat prev[3] = {ad_quat_identity(), ad_quat_identity(), ad_quat_identity()};
  int have_prev[3] = {0, 0, 0};
  for (size_t f = 0; f < n; f++) {
    int ok = 1;
    for (int s = 0; s < 3 && ok; s++) {
      AdVec3 b[3], v[3], a[3];
      for (int k = 0; k < 3; k++) {
        int mk = 3 * s + k;
        for (int c = 0; c < 3; c++)
          ok &= val[(size_t)(3 * mk + c) * n + f];
        if (!ok)
          break;
        size_t i0 = (size_t)(3 * mk) * n + f, i1 = i0 + n, i2 = i1 + n;
        b[k] = ad_v3(ss[i0], ss[i1], ss[i2]);
        v[k] = ad_v3(sv[i0], sv[i1], sv[i2]);
        a[k] = ad_v3(sa[i0], sa[i1], sa[i2]);
      }
      if (!ok)
        break;
      AdRigidFit fit;
      if (ad_pose_rigid_fit(&fit, st->marker[s], b, NULL, 3, AD_POSE_MIN_SPREAD_M, NULL) != AD_OK) {
        ok = 0;
        break;
      }
      AdVec3 bc = mean3(b), vc = mean3(v), ac = mean3(a);
      AdMat3 im = {{{0}}};
      AdVec3 hv = ad_v3(0, 0, 0);
      AdVec3 r[3];
      for (int k = 0; k < 3; k++) {
        r[k] = ad_v3_sub(b[k], bc);
        double rr = ad_v3_dot(r[k], r[k]);
        double rv[3] = {r[k].x, r[k].y, r[k].z};
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++)
            im.m[i][j] += (i == j ? rr : 0.0) - rv[i] * rv[j];
        hv = ad_v3_add(hv, ad_v3_cross(r[k], ad_v3_sub(v[k], vc)));
      }
      AdVec3 omega, omegad;
      if (!solve3(&omega, im, hv)) {
        ok = 0;
        break;
      }
      AdVec3 ha = ad_v3(0, 0, 0);
      for (int k = 0; k < 3; k++) {
        AdVec3 centripetal = ad_v3_cross(omega, ad_v3_cross(omega, r[k]));
        ha = ad_v3_add(ha, ad_v3_cross(r[k], ad_v3_sub(ad_v3_sub(a[k], ac), centripetal)));
      }
      solve3(&omegad, im, ha);
      /* Body frame = fitted motion of the static anatomical frame. */
      AdMat3 A = ad_m3_mul(fit.R, st->R_ground_anat[s]);
      AdVec3 x_axis = ad_m3_col(st->R_ground_anat[s], 0);
      AdVec3 com_static = ad_v3_sub(st->joint[s], ad_v3_scale(x_axis, m->body[s].a));
      AdVec3 st_centroid = mean3(st->marker[s]);
      AdVec3 rho = ad_m3_mul_v(fit.R, ad_v3_sub(com_static, st_centroid));
      AdVec3 rc = ad_v3_add(bc, rho);
      AdVec3 rcd = ad_v3_add(vc, ad_v3_cross(omega, rho));
      AdVec3 rcdd = ad_v3_add(ad_v3_add(ac, ad_v3_cross(omegad, rho)),
                              ad_v3_cross(omega, ad_v3_cross(omega, rho)));
      AdQuat e = ad_quat_from_rot(A);
      if (have_prev[s])
        e = ad_quat_continuous(prev[s], e);
      prev[s] = e;
      have_prev[s] = 1;
      AdVec3 wb = ad_m3_tmul_v(A, omega), wdb = ad_m3_tmul_v(A, omegad);
      double *q = out->q + f * AD_NQ, *qd = out->qd + f * AD_NQ, *qdd = out->qdd + f * AD_NQ;
      ad_q_set_pos(q, s, rc);
      ad_q_set_pos(qd, s, rcd);
      ad_q_set_pos(qdd, s, rcdd);
      ad_q_set_eul(q, s, e);
      ad_q_set_eul(qd, s, ad_quat_rate_from_omega_body(e, wb));
      ad_q_set_eul(qdd, s, ad_quat_accel_from_body(e, wb, wdb));
      out->residual_m[f * 3 + (size_t)s] = fit.rms_m;
    }
    if (ok) {
      out->valid[f] = 1;
    } else {
      set_nan_frame(out, f);
      for (int s = 0; s < 3; s++)
        out->residual_m[f * 3 + (size_t)s] = NAN;
    }
  }
  kin_markers_free(&km);
  return AD_OK;
}
