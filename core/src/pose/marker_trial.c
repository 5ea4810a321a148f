/* marker_trial.c — a dynamic trial's markers, segment by segment: from
 * the TRC file to the 3 followed markers of each segment, with the reason
 * when a segment's pose is unknown in a frame (segment_check.h).
 *
 * Pipeline position: between the dynamic TRC file and the kinematics.
 */
#include "armdyn/pose.h"
#include "armdyn/segment_check.h"
#include "line_spread3.h"

#include <math.h>

/* A segment's markers are bits of AdSegCheck's masks. */
_Static_assert(AD_SEG_MARKERS_MAX <= 32, "AdSegCheck masks hold 32 markers");
_Static_assert(AD_SEG_MARKERS_MAX <= AD_POSE_MAX_WEIGHTED, "the weighted fit takes them all");

AdStatus ad_marker_trial_from_trc(AdMarkerTrial **out, const AdTrc *trc, const AdProtocol *p,
                                  const AdStaticTrial *st, AdError *err)
{
  return ad_marker_trial_checked(out, NULL, trc, p, st, err);
}

/* Markers of segment s: 3 for a static trial filled in by hand before
 * issue 10 (n_seg_markers 0). */
static int seg_count(const AdStaticTrial *st, int s)
{
  return st->n_seg_markers[s] > 3 ? st->n_seg_markers[s] : 3;
}

/* Segment s with exactly 3 markers in frame f: as measured. */
static void pass_three(AdMarkerTrial *mt, AdSegCheck *c, size_t j)
{
  unsigned char *pr = mt->present + j;
  const AdVec3 *p = mt->pos + j;
  if (pr[0] && pr[1] && pr[2] && pose_line_spread3(p[0], p[1], p[2]) < AD_POSE_MIN_SPREAD_M) {
    pr[0] = pr[1] = pr[2] = 0;
    mt->n_rejected++;
    c->code = AD_SEG_COLLINEAR;
  } else if (c->n_seen < 3) {
    c->code = AD_SEG_GAP;
  }
}

/* The error of marker k (m) against fit. */
static double marker_error(const AdRigidFit *fit, AdVec3 ref, AdVec3 obs)
{
  return ad_v3_norm(ad_v3_sub(ad_v3_add(ad_m3_mul_v(fit->R, ref), fit->d), obs));
}

/* Segment s with n > 3 markers in frame f: the weighted rigid fit, with
 * one outlier left out when that explains a poor fit. */
static void fit_many(AdMarkerTrial *mt, AdSegCheck *c, size_t j, const AdStaticTrial *st, int s,
                     const AdVec3 *obs, double *w)
{
  int n = st->n_seg_markers[s];
  const AdVec3 *ref = st->seg_marker[s];
  mt->present[j] = mt->present[j + 1] = mt->present[j + 2] = 0;
  if (c->n_seen < 3) {
    c->code = AD_SEG_GAP;
    return;
  }
  AdRigidFit fit;
  AdStatus status =
      ad_pose_rigid_fit_weighted(&fit, ref, obs, w, (size_t)n, AD_POSE_MIN_SPREAD_M, NULL);
  if (status == AD_ERR_DEGENERATE) {
    mt->n_rejected++;
    c->code = AD_SEG_COLLINEAR;
    return;
  }
  if (status != AD_OK) {
    c->code = AD_SEG_GAP;
    return;
  }
  if (fit.rms_m > AD_POSE_OUTLIER_TRIGGER_M && c->n_seen >= 4) {
    /* Leave each marker out in turn; the best such fit names the outlier
     * when it leaves the others within the trigger and that marker beyond
     * AD_POSE_MAX_RESIDUAL_M. */
    int best = -1;
    AdRigidFit bf = fit;
    for (int k = 0; k < n; k++) {
      if (!(w[k] > 0.0))
        continue;
      w[k] = 0.0;
      AdRigidFit f2;
      if (ad_pose_rigid_fit_weighted(&f2, ref, obs, w, (size_t)n, AD_POSE_MIN_SPREAD_M, NULL) ==
              AD_OK &&
          f2.rms_m < bf.rms_m) {
        bf = f2;
        best = k;
      }
      w[k] = 1.0;
    }
    if (best >= 0 && bf.rms_m <= AD_POSE_OUTLIER_TRIGGER_M &&
        marker_error(&bf, ref[best], obs[best]) > AD_POSE_MAX_RESIDUAL_M) {
      fit = bf;
      c->outlier = UINT32_C(1) << best;
    }
  }
  c->residual_m = fit.rms_m;
  if (fit.rms_m > AD_POSE_MAX_RESIDUAL_M) {
    c->code = AD_SEG_RESIDUAL;
    return;
  }
  for (int k = 0; k < 3; k++) {
    mt->pos[j + (size_t)k] = ad_v3_add(ad_m3_mul_v(fit.R, st->marker[s][k]), fit.d);
    mt->present[j + (size_t)k] = 1;
  }
}

AdStatus ad_marker_trial_checked(AdMarkerTrial **out, AdSegCheck *check, const AdTrc *trc,
                                 const AdProtocol *p, const AdStaticTrial *st, AdError *err)
{
  *out = NULL;
  int idx[3][AD_SEG_MARKERS_MAX];
  static const char *const seg[3] = {"arm", "forearm", "hand"};
  for (int s = 0; s < 3; s++)
    for (int k = 0; k < seg_count(st, s); k++) {
      const char *name = ad_protocol_marker(p, s, k);
      idx[s][k] = ad_trc_find(trc, name);
      if (idx[s][k] < 0)
        return ad_error_set(err, AD_ERR_BAD_INPUT,
                            "dynamic trial: marker %s (%s_%d) of the static trial's protocol is "
                            "not in the file",
                            name, seg[s], k + 1);
    }
  if (trc->n_frames < 8)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "dynamic trial: %zu frames, at least 8 needed",
                        trc->n_frames);
  AdMarkerTrial *mt = ad_marker_trial_new(trc->n_frames, trc->rate_hz);
  if (!mt)
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", trc->n_frames);
  for (size_t f = 0; f < trc->n_frames; f++)
    for (int s = 0; s < 3; s++) {
      int n = seg_count(st, s);
      AdSegCheck c = {AD_SEG_OK, 0, 0, 0, NAN};
      AdVec3 obs[AD_SEG_MARKERS_MAX];
      double w[AD_SEG_MARKERS_MAX];
      size_t j = f * AD_N_DYN_MARKERS + (size_t)(3 * s);
      for (int k = 0; k < n; k++) {
        int seen = ad_trc_is_valid(trc, f, (size_t)idx[s][k]);
        obs[k] = seen ? ad_static_to_analysis(st, ad_trc_point(trc, f, (size_t)idx[s][k]))
                      : ad_v3(0, 0, 0);
        w[k] = seen ? 1.0 : 0.0;
        c.n_seen = (unsigned char)(c.n_seen + seen);
        if (!seen)
          c.missing |= UINT32_C(1) << k;
        if (n == 3) {
          mt->present[j + (size_t)k] = (unsigned char)seen;
          mt->pos[j + (size_t)k] = obs[k];
        }
      }
      if (n == 3)
        pass_three(mt, &c, j);
      else
        fit_many(mt, &c, j, st, s, obs, w);
      if (check)
        check[3 * f + (size_t)s] = c;
    }
  *out = mt;
  return AD_OK;
}
