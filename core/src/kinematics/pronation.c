/* pronation.c — step 4 of the consistent kinematics (consistent.c):
 * pronation once more, in joint space. Per frame it is fitted alone to the
 * measured forearm and hand markers with the rest of the pose held, then
 * smoothed and differentiated as a signal of its own (smooth.h, GCV);
 * frames where that is not possible keep the projected values.
 *
 * AdSmoothOptions.pronation_probe (kinematics.h) records the per-frame
 * refit, its gains with respect to the measured markers and the chosen
 * cut-off, and can smooth a given signal instead (the first-order bands).
 *
 * Pipeline position: after the joint-space fit and projections of the
 * smoothed markers, before q, q̇, q̈ are assembled along the chain.
 *
 * Why: the forearm's turn about its own axis is what the markers determine
 * worst (clusters of a few cm around the axis), and smoothing the markers
 * gives it the cut-off the large motions need. Measured (issue 9): the
 * pronation torque T21x2 error 1.6 → 0.8 % of range on a reviewer-style
 * trial, the other components unchanged; the same for the wrist or elbow
 * angles made the shoulder torques worse.
 */
#include "kin_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void kin_pronation_pass(KinState *x, const unsigned char *ok, KinTurns *turns,
                        unsigned char *have_turns, AdTrialKinematics *out, const AdModel *m,
                        const AdStaticTrial *st, const AdMarkerTrial *mt,
                        const AdSmoothOptions *smooth, AdSmoother *w)
{
  size_t n = mt->n_frames;
  double *sig = calloc(4 * n + 1, sizeof(double));
  unsigned char *flags = calloc(2 * n + 1, 1);
  if (!sig || !flags || !w)
    goto done;
  double *ss = sig + n, *sd = ss + n, *sdd = sd + n;
  unsigned char *pres = flags, *val = flags + n;
  AdPronationProbe *pp = smooth->pronation_probe;
  if (pp)
    pp->cutoff_hz = NAN;
  for (size_t f = 0; f < n; f++) {
    sig[f] = 0.0;
    if (pp && pp->sig_out)
      pp->sig_out[f] = NAN;
    if (pp && pp->gain_out)
      memset(pp->gain_out + 27 * f, 0, sizeof(double) * 27);
    const unsigned char *pr = mt->present + f * AD_N_DYN_MARKERS;
    int all = ok[f];
    for (int i = 3; i < AD_N_DYN_MARKERS; i++)
      all &= pr[i] != 0;
    if (!all)
      continue;
    /* Turning the forearm and hand by δ about the pronation axis a through
     * the elbow E moves marker p to E + Rot(a, δ)(p − E): the δ closest to
     * the measured m is atan2(Σ a · (r⊥ × q⊥), Σ r⊥ · q⊥) with r = p − E,
     * q = m − E and ⊥ the parts across a (a rotation about one axis). */
    const AdVec3 *mk = mt->pos + f * AD_N_DYN_MARKERS;
    double th[4];
    memcpy(th, x[f].th, sizeof th);
    KinPose pose;
    AdVec3 pred[AD_N_DYN_MARKERS];
    kin_pose_turns(&pose, m, x[f].e1, th, NULL, &turns[f]);
    have_turns[f] = 1;
    kin_markers(pred, NULL, &pose, m, st);
    AdVec3 a = pose.axis[4], e = pose.joint[1];
    double sn = 0.0, cs = 0.0;
    for (int i = 3; i < AD_N_DYN_MARKERS; i++) {
      AdVec3 r = ad_v3_sub(pred[i], e), q = ad_v3_sub(mk[i], e);
      r = ad_v3_sub(r, ad_v3_scale(a, ad_v3_dot(a, r)));
      q = ad_v3_sub(q, ad_v3_scale(a, ad_v3_dot(a, q)));
      sn += ad_v3_dot(a, ad_v3_cross(r, q));
      cs += ad_v3_dot(r, q);
    }
    if (!(cs * cs + sn * sn > 0.0))
      continue;
    th[1] += atan2(sn, cs);
    pres[f] = 1;
    sig[f] = th[1];
    if (pp && pp->sig_out)
      pp->sig_out[f] = th[1];
    if (pp && pp->sig_add && isfinite(pp->sig_add[f]))
      sig[f] += pp->sig_add[f];
    /* The probe's gains: ∂ atan2(sn, cs)/∂m_i = (cs (a × r⊥) − sn r⊥) / (sn² + cs²). */
    for (int i = 3; pp && pp->gain_out && i < AD_N_DYN_MARKERS; i++) {
      AdVec3 r = ad_v3_sub(pred[i], e);
      r = ad_v3_sub(r, ad_v3_scale(a, ad_v3_dot(a, r)));
      AdVec3 g = ad_v3_scale(ad_v3_sub(ad_v3_scale(ad_v3_cross(a, r), cs), ad_v3_scale(r, sn)),
                             1.0 / (sn * sn + cs * cs));
      double *o = pp->gain_out + 27 * f + 3 * (size_t)i;
      o[0] = g.x;
      o[1] = g.y;
      o[2] = g.z;
    }
  }
  if (pp && pp->sig_in)
    for (size_t f = 0; f < n; f++) {
      pres[f] = ok[f] && isfinite(pp->sig_in[f]);
      sig[f] = pres[f] ? pp->sig_in[f] : 0.0;
    }
  AdSmoothReport rep;
  if (ad_smooth(w, smooth, mt->rate_hz, n, sig, pres, ss, sd, sdd, val, &rep, NULL) != AD_OK)
    goto done;
  if (pp)
    pp->cutoff_hz = rep.cutoff_hz;
  out->cutoff_min_hz = fmin(out->cutoff_min_hz, rep.cutoff_hz);
  out->cutoff_max_hz = fmax(out->cutoff_max_hz, rep.cutoff_hz);
  for (size_t f = 0; f < n; f++)
    if (ok[f] && val[f]) {
      x[f].th[1] = ss[f];
      x[f].v[4] = sd[f];
      x[f].vd[4] = sdd[f];
    }
done:
  free(sig);
  free(flags);
}

