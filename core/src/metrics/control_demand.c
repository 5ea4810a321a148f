/* control_demand.c — one car control for one arm: reachable or not
 * (margin from the workspace hull; and whether the arm's joint ranges
 * could reach it at all), the posture and static demand there,
 * demand / capacity per joint (capacity = the patient's peak moments in
 * the trials) with the limiting joint, and demand as % of norm.
 *
 * Pipeline position: metrics, the last step (controls.h has the
 * definitions); the summary, the results screen and the report read it.
 *
 * Frames: the control's position is in the driver frame (origin midway
 * between the shoulders); the operating shoulder is at y = −w (right arm)
 * or +w (left), so the target relative to it is pos ± (0, w, 0) in lab
 * axes — the frame of the workspace hull. The model works in the analysis
 * frame: mirrored (Y → −Y) for a left arm, the reaction force likewise
 * and the reaction moment as an axial vector (−x, y, −z).
 */
#include "armdyn/controls.h"

#include <math.h>
#include <string.h>

void ad_capacity_clear(AdCapacity *c) { memset(c, 0, sizeof *c); }

void ad_capacity_add(AdCapacity *c, const double *moment, const unsigned char *valid, size_t n)
{
  for (size_t i = 0; i < n; i++) {
    if (valid && !valid[i])
      continue;
    for (int k = 0; k < AD_N_MOMENTS; k++) {
      double v = moment[i * AD_N_MOMENTS + (size_t)k];
      if (!isfinite(v))
        continue;
      if (v > c->pos_Nm[k])
        c->pos_Nm[k] = v;
      if (-v > c->neg_Nm[k])
        c->neg_Nm[k] = -v;
    }
  }
}

void ad_control_hand_load(AdVec3 *force_N, AdVec3 *moment_Nm, const AdControl *c,
                          const AdControlOptions *opt)
{
  AdVec3 f = ad_v3_scale(c->force_N, -1.0), n = ad_v3_scale(c->moment_Nm, -1.0);
  if (opt->side == AD_SIDE_LEFT) {
    f.y = -f.y;
    n = ad_v3(-n.x, n.y, -n.z);
  }
  *force_N = f;
  *moment_Nm = n;
}

AdStatus ad_control_evaluate(AdControlDemand *out, const AdModel *m, const AdControl *c,
                             const AdControlOptions *opt, const AdHull *hull,
                             const AdCapacity *cap, const AdNormTable *norms, AdSex sex,
                             double age_years, AdError *err)
{
  memset(out, 0, sizeof *out);
  out->limiting = -1;
  out->limiting_ratio = out->margin_mm = NAN;
  if (!ad_v3_isfinite(c->pos_m) || !ad_v3_isfinite(c->force_N) || !ad_v3_isfinite(c->moment_Nm))
    return ad_error_set(err, AD_ERR_BAD_INPUT, "control %s: position or force not finite",
                        c->name);
  int left = opt->side == AD_SIDE_LEFT;
  double w = opt->shoulder_half_width_m;
  AdVec3 rel = ad_v3_add(c->pos_m, ad_v3(0, left ? -w : w, 0));
  out->target_m = rel;
  out->distance_m = ad_v3_norm(rel);
  if (hull) {
    out->margin_mm = 1e3 * ad_hull_margin(hull, rel);
    out->reachable = out->margin_mm >= 0.0;
  }
  /* The model's frame. */
  AdVec3 f, n;
  ad_control_hand_load(&f, &n, c, opt);
  if (left)
    rel.y = -rel.y;
  AdVec3 target = ad_v3_add(m->shoulder_centre, rel);
  memcpy(out->angle_rad, opt->comfort_rad, sizeof out->angle_rad);
  AdStatus pst = ad_control_posture(out->angle_rad, &out->posture_error_m, m, target, opt);
  out->in_arm_range = pst == AD_OK && out->posture_error_m <= opt->arm_reach_tol_m;
  AdStatus st = ad_control_static_demand(out->torque_Nm, out->demand_Nm, m, out->angle_rad, f, n,
                                         err);
  if (st != AD_OK)
    return st;
  for (int k = 0; k < AD_N_MOMENTS; k++) {
    double d = out->demand_Nm[k];
    out->capacity_Nm[k] = cap ? (d >= 0 ? cap->pos_Nm[k] : cap->neg_Nm[k]) : (double)NAN;
    out->capacity_ratio[k] = NAN;
    if (cap && fabs(d) >= opt->min_demand_Nm)
      /* A capacity below the counting floor was never really produced. */
      out->capacity_ratio[k] = out->capacity_Nm[k] >= opt->min_demand_Nm
                                   ? fabs(d) / out->capacity_Nm[k]
                                   : (double)INFINITY;
    AdNormValue nv;
    ad_norms_lookup(&nv, norms, k, d >= 0 ? 1 : -1, sex, age_years);
    out->percent_of_norm[k] = ad_norms_percent(d, &nv);
    double r = out->capacity_ratio[k];
    /* Among moments never produced (∞), the largest demand limits. */
    int worse = out->limiting < 0 || r > out->limiting_ratio ||
                (isinf(r) && isinf(out->limiting_ratio) &&
                 fabs(d) > fabs(out->demand_Nm[out->limiting]));
    if (!isnan(r) && worse) {
      out->limiting = k;
      out->limiting_ratio = r;
    }
  }
  if (pst != AD_OK)
    return ad_error_set(err, pst, "control %s: the posture iteration did not settle", c->name);
  return AD_OK;
}
