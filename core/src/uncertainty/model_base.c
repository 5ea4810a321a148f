/* model_base.c — the marker base of the uncertainty bands' bootstrap for
 * the joint-space (RTS) kinematics. The samples are the base plus the
 * marker noise (monte_carlo.c, a parametric bootstrap); the base must be
 * what the analysis makes of the data. For the marker-smoothing paths
 * (consistent, raw) that is the markers smoothed as the analysis smooths
 * them (ad_unc_smooth_markers). The RTS path does not smooth the markers:
 * it fits the model to the measured markers and smooths the joint
 * coordinates (rts_smoother.c), so its estimate of the markers is the
 * model's markers at its smoothed pose. Measured (virtual lab, random 7 at
 * 1 mm, 16 realisations): the analysis of the spline-smoothed markers,
 * the bootstrap world's truth, lay 0.30 N·m RMS from the nominal on T10y1
 * where the nominal's true error is 0.057 (the marker splines' GCV is far
 * from the RTS likelihood's choice), so the smoothing-bias term measured
 * the splines' error, not the RTS's, and the bands were 3–4 × too wide
 * (README "Uncertainty").
 *
 * Here: every valid frame's 9 dynamic markers = the model (ad_kinematics_
 * marker_jacobian) at the nominal's joint angles, moved with the shoulder
 * (moving_base.h), into the trial's frame (lab axes, the TRC's rows of
 * the analysis window); the other markers and frames keep the smoothed
 * values. The model's markers must lie within the data's noise of the
 * measured ones (the check below), else the base is not used.
 *
 * Pipeline position: helper of the uncertainty stage (monte_carlo.c).
 */
#include "unc_internal.h"

#include "armdyn/lab_axes.h"

#include <math.h>
#include <string.h>

int ad_unc_model_base(AdTrc *base, const AdAnalysis *nom, const double *theta, const AdTrc *dy,
                      const AdAnalysisOptions *aopt, double sigma_m)
{
  AdMat3 R;
  if (!theta && nom->kin)
    theta = nom->kin->theta;
  if (ad_lab_axes_rotation(&R, &aopt->axes, NULL) != AD_OK || !theta)
    return 0;
  int rot = !ad_lab_axes_is_default(&aopt->axes);
  size_t first = 0;
  size_t n = ad_trc_window(dy, aopt->from_s, aopt->to_s, &first);
  int mk[AD_N_DYN_MARKERS];
  for (int k = 0; k < AD_N_DYN_MARKERS; k++) {
    mk[k] = ad_trc_find(dy, aopt->protocol.name[AD_MK_DYNAMIC + k]);
    if (mk[k] < 0)
      return 0;
  }
  const AdStaticTrial *st = &nom->static_trial;
  double ss = 0.0;
  size_t cnt = 0;
  for (size_t f = 0; f < n && f < nom->n_frames; f++) {
    if (!nom->valid[f])
      continue;
    double jac[27 * 7];
    AdVec3 pred[AD_N_DYN_MARKERS];
    if (ad_kinematics_marker_jacobian(jac, pred, &nom->model, st,
                                      theta + f * AD_N_JOINT_ANGLES) != AD_OK)
      return 0;
    /* The shoulder centre in the analysis frame (analysis.c writes
     * shoulder_lab = Rᵀ · to_lab(r_S)). */
    AdVec3 rs = nom->shoulder_lab[f];
    if (rot)
      rs = ad_m3_mul_v(R, rs);
    rs = ad_static_to_analysis(st, rs);
    for (int k = 0; k < AD_N_DYN_MARKERS; k++) {
      size_t i = (first + f) * dy->n_markers + (size_t)mk[k];
      if (!dy->valid[i])
        continue;
      AdVec3 p = ad_static_to_lab(st, ad_v3_add(pred[k], rs));
      if (rot)
        p = ad_m3_tmul_v(R, p);
      if (!ad_v3_isfinite(p))
        return 0;
      const double *y = dy->xyz_m + i * 3;
      double d[3] = {p.x - y[0], p.y - y[1], p.z - y[2]};
      if (isfinite(y[0]) && isfinite(y[1]) && isfinite(y[2])) {
        ss += d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        cnt += 3;
      }
      base->xyz_m[i * 3] = p.x;
      base->xyz_m[i * 3 + 1] = p.y;
      base->xyz_m[i * 3 + 2] = p.z;
    }
  }
  /* The measured markers scatter about the model's by the noise (plus the
   * static trial's error): an RMS far beyond σ means the mapping is wrong
   * (another protocol's marker order, a frame mix-up). */
  return cnt > 0 && sqrt(ss / (double)cnt) < 3.0 * sigma_m + 1e-3;
}
