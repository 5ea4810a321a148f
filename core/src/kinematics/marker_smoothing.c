/* marker_smoothing.c — the first stage of both kinematics paths: every
 * coordinate of the 9 dynamic markers smoothed and differentiated
 * (smooth.h), short gaps filled, long ones left invalid (kin_internal.h).
 *
 * Pipeline position: between the marker trial (kinematics.h) and either
 * the segments' rigid fits (raw.c) or the joint-space fit (consistent.c).
 */
#include "kin_internal.h"

#include "armdyn/protocol.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void kin_markers_free(KinMarkers *km)
{
  if (!km)
    return;
  free(km->pos);
  free(km->valid);
  if (km->own_w)
    ad_smoother_free(km->w);
  km->w = NULL;
  km->own_w = 0;
  km->pos = km->vel = km->acc = NULL;
  km->valid = NULL;
}

AdStatus kin_smooth_markers(KinMarkers *out, AdTrialKinematics *kin, const AdMarkerTrial *mt,
                            const AdSmoothOptions *smooth, AdError *err)
{
  size_t n = mt->n_frames;
  memset(out, 0, sizeof *out);
  out->n = n;
  double *ys = malloc(sizeof(double) * KIN_NS * n + 1);
  unsigned char *pres = malloc((size_t)KIN_NS * n + 1);
  out->pos = malloc(sizeof(double) * KIN_NS * n * 3 + 1);
  out->valid = malloc((size_t)KIN_NS * n + 1);
  int own = !(smooth->workspace && ad_smoother_capacity(smooth->workspace) >= n);
  AdSmoother *w = own ? ad_smoother_new(n) : smooth->workspace;
  if (!ys || !pres || !out->pos || !out->valid || !w) {
    free(ys);
    free(pres);
    if (own)
      ad_smoother_free(w);
    kin_markers_free(out);
    return ad_error_set(err, AD_ERR_NOMEM, "out of memory for %zu frames", n);
  }
  out->vel = out->pos + (size_t)KIN_NS * n;
  out->acc = out->vel + (size_t)KIN_NS * n;
  for (int mk = 0; mk < AD_N_DYN_MARKERS; mk++) {
    double *y = ys + (size_t)(3 * mk) * n;
    unsigned char *pr = pres + (size_t)(3 * mk) * n;
    for (size_t f = 0; f < n; f++) {
      AdVec3 p = mt->pos[f * AD_N_DYN_MARKERS + (size_t)mk];
      unsigned char seen = mt->present[f * AD_N_DYN_MARKERS + (size_t)mk];
      pr[f] = pr[f + n] = pr[f + 2 * n] = seen;
      y[f] = seen ? p.x : 0.0;
      y[f + n] = seen ? p.y : 0.0;
      y[f + 2 * n] = seen ? p.z : 0.0;
    }
  }
  /* Markers with the same gaps are smoothed together (shared band
   * factorisations); without gaps that is all 27 coordinates at once. */
  int same = 1;
  for (int mk = 1; mk < AD_N_DYN_MARKERS && same; mk++)
    same = memcmp(pres, pres + (size_t)(3 * mk) * n, n) == 0;
  int groups = same ? 1 : AD_N_DYN_MARKERS, per = KIN_NS / groups;
  AdSmoothReport rep[KIN_NS];
  AdStatus status = AD_OK;
  kin->cutoff_min_hz = HUGE_VAL;
  kin->cutoff_max_hz = 0.0;
  kin->n_filled = 0;
  for (int gi = 0; gi < groups && status == AD_OK; gi++) {
    size_t off = (size_t)(gi * per) * n;
    /* The caller's fixed cut-offs (the Monte Carlo's samples), else GCV. */
    status = smooth->marker_cutoff_hz
                 ? ad_smooth_many_at(w, smooth, smooth->marker_cutoff_hz + gi * per, mt->rate_hz,
                                     n, (size_t)per, ys + off, pres + off, out->pos + off,
                                     out->vel + off, out->acc + off, out->valid + off,
                                     rep + gi * per, err)
                 : ad_smooth_many(w, smooth, mt->rate_hz, n, (size_t)per, ys + off, pres + off,
                                  out->pos + off, out->vel + off, out->acc + off,
                                  out->valid + off, rep + gi * per, err);
    if (status != AD_OK) {
      char why[AD_ERROR_MESSAGE_SIZE];
      snprintf(why, sizeof why, "%s", err ? err->message : ad_status_str(status));
      if (groups > 1)
        ad_error_set(err, status, "%s marker %d: %s", ad_protocol_segment_name(gi / 3), gi % 3 + 1,
                     why);
      else
        ad_error_set(err, status, "markers: %s", why);
      break;
    }
    /* valid is shared by the group: copy it to each signal's slot. */
    for (int k = 1; k < per; k++)
      memcpy(out->valid + off + (size_t)k * n, out->valid + off, n);
    for (int k = 0; k < per; k++) {
      kin->cutoff_min_hz = fmin(kin->cutoff_min_hz, rep[gi * per + k].cutoff_hz);
      kin->cutoff_max_hz = fmax(kin->cutoff_max_hz, rep[gi * per + k].cutoff_hz);
      kin->n_filled += rep[gi * per + k].n_filled;
      out->fc[gi * per + k] = rep[gi * per + k].cutoff_hz;
    }
  }
  out->w = w;
  out->own_w = own;
  free(ys);
  free(pres);
  if (status != AD_OK)
    kin_markers_free(out);
  return status;
}
