/* rts_gains_fit.c — the per-frame fits of a recorded RTS run (AdRtsGains,
 * rts_gains.c) kept, and another trial's pseudo-measurements fitted from
 * them: the linearised measurement stage of the Monte Carlo's RTS samples
 * (issue 16).
 *
 * Pipeline position: rts_smoother.c step 1, in place of rts_measure.c
 * when the gains are given.
 *
 * A sample's markers differ from the data's by about the noise, so its
 * fit lies within a few noise standard deviations of the recorded one.
 * From the recorded pose, Gauss–Newton with the recorded Jacobian J (the
 * chord; rts_measure.c keeps J the same way once its step is below a
 * standard deviation): step = (JᵀJ)⁻¹ Jᵀ (m − p(pose)), with p the
 * sample's own model (its static trial: the marker offsets, joint centres
 * and axes), until the step is below RTS_GAINS_FIT_REL of the fit's
 * standard deviation, the rule of rts_measure.c. J changes by about the
 * step's angle (0.02–0.06 rad at 1–3 mm over 5 cm lever arms), so the
 * chord contracts by about that much per step. The covariance r, the
 * reference orientation and the noise variance stay the recorded ones
 * (the gains, rts_gains.c, are the recorded ones too).
 */
#include "kin_lsq.h"
#include "rts_gains.h"

#include "armdyn/euler.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int rts_gains_record_fit(AdRtsGains *g, const RtsMeas *z, AdQuat e_ref, double sigma2, long n_fit,
                         const AdModel *m, const AdStaticTrial *st, const AdMarkerTrial *mt)
{
  free(g->fit);
  g->fit = NULL;
  if (!g->n || g->n != mt->n_frames)
    return 0;
  RtsGainsFit *fit = malloc(sizeof *fit * g->n);
  if (!fit)
    return 0;
  for (size_t f = 0; f < g->n; f++) {
    if (!z[f].have)
      continue;
    RtsGainsFit *ft = fit + f;
    ft->e1 = ad_quat_mul(ad_quat_from_rotvec(ad_v3(z[f].z[0], z[f].z[1], z[f].z[2])), e_ref);
    ad_quat_normalize(&ft->e1);
    memcpy(ft->z, z[f].z, sizeof ft->z);
    memcpy(ft->r, z[f].r, sizeof ft->r);
    memcpy(ft->pr, mt->present + f * AD_N_DYN_MARKERS, sizeof ft->pr);
    KinPose p;
    AdVec3 pred[AD_N_DYN_MARKERS];
    kin_pose(&p, m, ft->e1, z[f].z + 3);
    kin_markers(pred, ft->jac, &p, m, st);
    for (int i = 0; i < AD_N_DYN_MARKERS; i++)
      if (!ft->pr[i])
        memset(ft->jac + 3 * i * KIN_NV, 0, sizeof(double) * 3 * KIN_NV);
    double a[KIN_NV * KIN_NV];
    jtj(a, ft->jac);
    for (int i = 0; i < KIN_NV; i++)
      for (int j = i + 1; j < KIN_NV; j++)
        a[i * KIN_NV + j] = a[j * KIN_NV + i];
    if (!chol7(a)) {
      free(fit);
      return 0;
    }
    memcpy(ft->fac, a, sizeof a);
  }
  g->fit = fit;
  g->e_ref = e_ref;
  g->sigma2 = sigma2;
  g->n_fit = n_fit;
  return 1;
}

long rts_gains_measure(RtsMeas *z, AdQuat *e_ref, double *sigma2, const AdRtsGains *g,
                       const AdModel *m, const AdStaticTrial *st, const AdMarkerTrial *mt)
{
  size_t n = mt->n_frames;
  const AdRtsGains *fg = g && g->fits_of ? g->fits_of : g; /* whose fits */
  if (!g || g->n != n || !fg->fit || fg->n != n || !(fg->sigma2 > 0.0))
    return 0;
  for (size_t f = 0; f < n; f++)
    if (g->have[f] != fg->have[f])
      return 0;
  for (size_t f = 0; f < n; f++)
    if (g->have[f] &&
        memcmp(fg->fit[f].pr, mt->present + f * AD_N_DYN_MARKERS, AD_N_DYN_MARKERS) != 0)
      return 0;
  AdQuat ref_c = ad_quat_conj(fg->e_ref);
  /* The fit's standard deviation: the recorded noise over the frame's
   * information, as rts_measure.c's rule takes it (stepᵀ JᵀJ step against
   * the marker variance). */
  double tol = RTS_GAINS_FIT_REL * RTS_GAINS_FIT_REL * fg->sigma2;
  for (size_t f = 0; f < n; f++) {
    z[f].have = g->have[f];
    if (!z[f].have)
      continue;
    const RtsGainsFit *ft = fg->fit + f;
    const AdVec3 *mk = mt->pos + f * AD_N_DYN_MARKERS;
    AdQuat e1 = ft->e1;
    double th[4];
    memcpy(th, ft->z + 3, sizeof th);
    int it = 0;
    for (;; it++) {
      if (it == RTS_GAINS_ITERS)
        return 0; /* the chord does not settle: rts_measure */
      KinPose p;
      AdVec3 pred[AD_N_DYN_MARKERS], res[AD_N_DYN_MARKERS];
      kin_pose(&p, m, e1, th);
      kin_markers(pred, NULL, &p, m, st);
      for (int i = 0; i < AD_N_DYN_MARKERS; i++)
        res[i] = ft->pr[i] ? ad_v3_sub(mk[i], pred[i]) : ad_v3(0, 0, 0);
      double step[KIN_NV], grad[KIN_NV], dec = 0.0;
      jt_mul(step, ft->jac, res);
      memcpy(grad, step, sizeof grad);
      chol7_solve(ft->fac, step);
      for (int j = 0; j < KIN_NV; j++)
        dec += step[j] * grad[j];
      e1 = ad_quat_mul(ad_quat_from_rotvec(ad_v3(step[0], step[1], step[2])), e1);
      ad_quat_normalize(&e1);
      for (int j = 0; j < 4; j++)
        th[j] += step[3 + j];
      if (dec < tol)
        break;
    }
    /* z: the rotation vector of the step from the reference, unwrapped as
     * rts_measure.c does (e1 is on the recorded one's sign, a small step
     * from it, so the angle runs on past 180° with it). */
    AdQuat d = ad_quat_mul(e1, ref_c);
    double sn = sqrt(d.e[1] * d.e[1] + d.e[2] * d.e[2] + d.e[3] * d.e[3]);
    double ang = 2.0 * atan2(sn, d.e[0]), k = sn > 0.0 ? ang / sn : 2.0;
    z[f].z[0] = k * d.e[1], z[f].z[1] = k * d.e[2], z[f].z[2] = k * d.e[3];
    memcpy(z[f].z + 3, th, sizeof th);
    memcpy(z[f].r, ft->r, sizeof ft->r);
  }
  *e_ref = fg->e_ref;
  *sigma2 = fg->sigma2;
  return fg->n_fit;
}
