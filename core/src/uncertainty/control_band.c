/* control_band.c — the band of a car control's demand / capacity
 * (issue 16): the capacity's spread from the trial's peak-moment bands,
 * the demand's from seeded draws of the anthropometry, combined in log
 * space (uncertainty.h, ad_control_band, has the definitions).
 *
 * Pipeline position: after the uncertainty run and the control's
 * evaluation (control_demand.c); read by the summary and the report.
 *
 * log r = log|demand| − log capacity, so to first order sd(log r)² =
 * (sd_d / |d|)² + (sd_c / c)² for independent errors (the delta method).
 */
#include "unc_internal.h"

#include <math.h>
#include <string.h>

/* The model m with its segment parameters drawn from p: the joint points
 * follow the new CoMs (ad_model_init), the axes are m's. */
static AdStatus perturbed_model(AdModel *out, const AdModel *m, const AdAnthroPerturb *p,
                                AdError *err)
{
  AdBodyParams body[AD_N_BODIES];
  memcpy(body, m->body, sizeof body);
  ad_anthro_perturb_apply(body, p);
  AdStatus st = ad_model_init(out, body, m->alpha, m->gravity, m->shoulder_centre, err);
  if (st != AD_OK)
    return st;
  out->g12 = m->g12;
  out->f22 = m->f22;
  out->g23 = m->g23;
  out->h23 = m->h23;
  out->h33 = m->h33;
  return ad_model_validate(out, err);
}

/* sd / |demand| of each clinical moment over n draws (seeded by uopt). */
static AdStatus demand_spread(double rel_sd[AD_N_MOMENTS], int *n_used, const AdControlDemand *d,
                              const AdModel *m, const AdControl *c, const AdControlOptions *opt,
                              const AdUncOptions *uopt, int n, AdError *err)
{
  double s1[AD_N_MOMENTS] = {0}, s2[AD_N_MOMENTS] = {0};
  AdRng rng;
  /* A stream of its own: not the samples' (seed, i) streams. */
  ad_rng_seed(&rng, uopt->seed ^ 0x636f6e74726f6cULL);
  /* The draws keep the segment lengths, so the posture is d's: only the
   * static demand at it is evaluated again (not the posture iteration). */
  AdVec3 f, nm;
  ad_control_hand_load(&f, &nm, c, opt);
  int used = 0;
  for (int i = 0; i < n; i++) {
    AdAnthroPerturb p;
    ad_anthro_perturb_draw(&p, &uopt->spread, &rng);
    AdModel pm;
    double torque[AD_NTORQUE], dem[AD_N_MOMENTS];
    if (perturbed_model(&pm, m, &p, NULL) != AD_OK ||
        ad_control_static_demand(torque, dem, &pm, d->angle_rad, f, nm, NULL) != AD_OK)
      continue;
    for (int k = 0; k < AD_N_MOMENTS; k++) {
      s1[k] += dem[k];
      s2[k] += dem[k] * dem[k];
    }
    used++;
  }
  *n_used = used;
  if (used < 2)
    return ad_error_set(err, AD_ERR_BAD_INPUT,
                        "control %s: fewer than 2 of %d anthropometric draws gave a demand",
                        c->name, n);
  for (int k = 0; k < AD_N_MOMENTS; k++) {
    double var = fmax((s2[k] - s1[k] * s1[k] / used) / (used - 1), 0.0);
    rel_sd[k] = sqrt(var) / fabs(d->demand_Nm[k]);
  }
  return AD_OK;
}

/* Band of ratio k: sdem the demand's relative sd, cap_lo and cap_hi the
 * ends of the trial's peak band in the demand's direction, N·m. The peak
 * band need not be symmetric about the capacity (peak_bands.c): each side
 * of the ratio's band takes the capacity's relative sd on its own side,
 * (cap_hi − cap) / (z cap) for the lower end, (cap − cap_lo) / (z cap) for
 * the upper (the same sd on both sides for a symmetric band, as before). */
static AdUncScalar ratio_band(const AdControlDemand *d, int k, double sdem, double cap_lo,
                              double cap_hi, const AdControlOptions *opt, double z)
{
  double v = d->capacity_ratio[k], cap = d->capacity_Nm[k];
  AdUncScalar o = {v, (double)NAN, (double)NAN};
  if (isnan(v) || !isfinite(cap_lo) || !isfinite(cap_hi))
    return o;
  if (isinf(v)) {
    /* Never produced: only the peak's upper end can bring it down. */
    o.lo = cap_hi >= opt->min_demand_Nm ? fabs(d->demand_Nm[k]) / cap_hi : (double)INFINITY;
    o.hi = INFINITY;
    return o;
  }
  if (!isfinite(sdem))
    return o;
  double s_up = (cap_hi - cap) / (z * cap), s_dn = (cap - cap_lo) / (z * cap);
  o.lo = v * exp(-z * hypot(s_up, sdem));
  o.hi = cap_lo < opt->min_demand_Nm ? (double)INFINITY : v * exp(z * hypot(s_dn, sdem));
  return o;
}

AdStatus ad_control_band(AdControlBand *out, const AdControlDemand *d, const AdModel *m,
                         const AdControl *c, const AdControlOptions *opt,
                         const AdUncResult *r, const AdUncOptions *uopt, int n_draws,
                         AdError *err)
{
  memset(out, 0, sizeof *out);
  double z = ad_unc_band_z(uopt->level);
  if (r->sources & AD_UNC_ANTHROPOMETRY) {
    if (n_draws < 2)
      return ad_error_set(err, AD_ERR_BAD_INPUT, "control band: %d draws (at least 2)", n_draws);
    AdStatus st = demand_spread(out->demand_rel_sd, &out->n_draws, d, m, c, opt, uopt, n_draws,
                                err);
    if (st != AD_OK)
      return st;
  }
  for (int k = 0; k < AD_N_MOMENTS; k++) {
    int pos = d->demand_Nm[k] >= 0;
    const AdUncScalar *peak = pos ? &r->peak_max[AD_UNC_SERIES_MOMENT + k]
                                  : &r->peak_min[AD_UNC_SERIES_MOMENT + k];
    /* the peak band's ends in the demand's direction */
    double cap_hi = pos ? peak->hi : -peak->lo, cap_lo = pos ? peak->lo : -peak->hi;
    double sd = (peak->hi - peak->lo) / (2.0 * z), cap = d->capacity_Nm[k];
    out->capacity_rel_sd[k] = cap > 0.0 ? sd / cap : (double)NAN;
    out->ratio[k] = ratio_band(d, k, out->demand_rel_sd[k], cap_lo, cap_hi, opt, z);
  }
  out->limiting = (AdUncScalar){d->limiting_ratio, (double)NAN, (double)NAN};
  if (d->limiting >= 0)
    out->limiting = out->ratio[d->limiting];
  return AD_OK;
}
