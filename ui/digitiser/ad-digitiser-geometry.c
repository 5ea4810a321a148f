/* ad-digitiser-geometry.c — cameras, ray gap and prediction for the
 * digitiser (see the header). */
#include "config.h"

#include "ad-digitiser-geometry.h"

#include "armdyn/track.h"
#include "armdyn/vec.h"

#include <math.h>
#include <string.h>

gboolean ad_dig_load_cameras(AdDb *db, const gint64 camera_id[2], AdDltCamera cams[2],
                             GError **error)
{
  for (int c = 0; c < 2; c++) {
    GError *local = NULL;
    AdCalibration *k = ad_calibration_latest(db, camera_id[c], &local);
    if (!k) {
      if (!g_error_matches(local, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND))
        g_propagate_error(error, local);
      else
        g_clear_error(&local);
      return FALSE;
    }
    memset(&cams[c], 0, sizeof cams[c]);
    memcpy(cams[c].L, k->dlt, sizeof cams[c].L);
    for (int j = 0; j < 5; j++)
      cams[c].dist[j] = k->n_params == 16 ? k->dlt[11 + j] : 0.0;
    ad_calibration_free(k);
  }
  return TRUE;
}

static AdVec3 cross(AdVec3 a, AdVec3 b)
{
  return ad_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

static double dot(AdVec3 a, AdVec3 b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

/* Direction of the ray of camera `cam` through corrected pixel (u, v):
 * the intersection of the planes (L1 − u L9) X + (L2 − u L10) Y +
 * (L3 − u L11) Z = u − L4 and its v counterpart. */
static AdVec3 ray_direction(const AdDltCamera *cam, double u, double v)
{
  const double *L = cam->L;
  AdVec3 n1 = ad_v3(L[0] - u * L[8], L[1] - u * L[9], L[2] - u * L[10]);
  AdVec3 n2 = ad_v3(L[4] - v * L[8], L[5] - v * L[9], L[6] - v * L[10]);
  return cross(n1, n2);
}

int ad_dig_residual_level(double gap_mm)
{
  return !isfinite(gap_mm) || gap_mm <= 5.0 ? 0 : gap_mm <= 10.0 ? 1 : 2;
}

double ad_dig_ray_gap_mm(const AdDltCamera cams[2], const double uv[4])
{
  for (int i = 0; i < 4; i++)
    if (!isfinite(uv[i]))
      return NAN;
  AdVec3 c[2], d[2];
  for (int k = 0; k < 2; k++) {
    double uc, vc;
    ad_dlt_correct(&cams[k], uv[2 * k], uv[2 * k + 1], &uc, &vc);
    if (ad_dlt_camera_centre(&cams[k], &c[k]) != AD_OK)
      return NAN;
    d[k] = ray_direction(&cams[k], uc, vc);
  }
  AdVec3 n = cross(d[0], d[1]);
  double nn = sqrt(dot(n, n)), la = sqrt(dot(d[0], d[0])), lb = sqrt(dot(d[1], d[1]));
  if (!(nn > 1e-9 * la * lb))
    return NAN;
  AdVec3 b = ad_v3(c[1].x - c[0].x, c[1].y - c[0].y, c[1].z - c[0].z);
  return fabs(dot(b, n)) / nn * 1000.0;
}

static gboolean position(const AdDigitiserModel *m, int c, int k, int f, double *u, double *v)
{
  const AdDigCell *cell = ad_digitiser_model_get(m, c, k, f);
  if (cell->state == AD_DIG_UNCERTAIN || !ad_dig_cell_has_position(cell))
    return FALSE;
  *u = cell->u_px;
  *v = cell->v_px;
  return TRUE;
}

gboolean ad_dig_predict(const AdDigitiserModel *m, int camera, int marker, int frame,
                        int direction, double *u_px, double *v_px)
{
  int d = direction >= 0 ? 1 : -1;
  double u1, v1, u2, v2;
  if (!position(m, camera, marker, frame - d, &u1, &v1))
    return FALSE;
  if (position(m, camera, marker, frame - 2 * d, &u2, &v2)) {
    *u_px = 2 * u1 - u2;
    *v_px = 2 * v1 - v2;
  } else {
    *u_px = u1;
    *v_px = v1;
  }
  return TRUE;
}

#define SNAP_MAX_BLOBS 16
#define SNAP_SEARCH_PX 25.0 /* px: blobs whose centre may be this far (radius ≤ 20 + slack) */
#define SNAP_SETTLE 4       /* re-measurements of the ball from its own pixel, at most */

/* The blob nearest (u, v) among those found around it within radius_px
 * whose centre lies within their radius + slack_px of it, or FALSE. */
static gboolean nearest_blob(const AdImage8 *grey, double u, double v, double radius_px,
                             double slack_px, AdBlob *out)
{
  AdBlobOptions opt = ad_blob_default_options();
  AdBlob b[SNAP_MAX_BLOBS];
  size_t nb = 0;
  if (ad_blob_find(b, SNAP_MAX_BLOBS, &nb, grey, u, v, radius_px, &opt, NULL) != AD_OK)
    return FALSE;
  const AdBlob *best = NULL;
  double best_d = INFINITY;
  for (size_t i = 0; i < nb && i < SNAP_MAX_BLOBS; i++) {
    double d = hypot(b[i].u_px - u, b[i].v_px - v);
    if (d <= b[i].radius_px + slack_px && d < best_d)
      best = &b[i], best_d = d;
  }
  if (best)
    *out = *best;
  return best != NULL;
}

gboolean ad_dig_snap_blob(const AdImage8 *grey, double slack_px, const double *taken_uv,
                          int n_taken, double *u_px, double *v_px)
{
  if (!grey || !u_px || !v_px || !isfinite(*u_px) || !isfinite(*v_px))
    return FALSE;
  AdBlob best;
  if (!nearest_blob(grey, *u_px, *v_px, SNAP_SEARCH_PX + slack_px, slack_px, &best))
    return FALSE;
  /* The ball measured again from the centre of the pixel its centre lies
   * in, until that pixel stays: the detection's region (and with it its
   * threshold, blob.c) then no longer follows the click or the zoom, so a
   * ball gives one point wherever on it the technician clicks (the demo's
   * SHO in camera 2 gave two points 0.02 px apart; a ball beside a dark
   * wall in test digitiser-snap another point for 287 of 851 clicks). */
  double pu = NAN, pv = NAN; /* the pixel measured from before (cu, cv) */
  for (int i = 0; i < SNAP_SETTLE; i++) {
    double cu = floor(best.u_px) + 0.5, cv = floor(best.v_px) + 0.5;
    AdBlob again;
    if (!nearest_blob(grey, cu, cv, SNAP_SEARCH_PX, 0.5, &again))
      break; /* (not seen from there: the click's measure stays) */
    double au = floor(again.u_px) + 0.5, av = floor(again.v_px) + 0.5;
    if (au == pu && av == pv) {
      /* Two pixels that measure each other (a centre near a pixel corner):
       * the measure from the first of them in row order, whichever of the
       * two the click reached first (best was measured from (pu, pv)). */
      if (cv < pv || (cv == pv && cu < pu))
        best = again;
      break;
    }
    best = again;
    if (au == cu && av == cv)
      break;
    pu = cu, pv = cv;
  }
  if (best.quality < AD_DIG_SNAP_MIN_QUALITY)
    return FALSE;
  for (int i = 0; taken_uv && i < n_taken; i++) {
    double tu = taken_uv[2 * i], tv = taken_uv[2 * i + 1];
    if (isfinite(tu) && isfinite(tv) &&
        hypot(tu - best.u_px, tv - best.v_px) <= best.radius_px + 1.0)
      return FALSE;
  }
  *u_px = best.u_px;
  *v_px = best.v_px;
  return TRUE;
}

double *ad_dig_taken_points(const AdDigitiserModel *m, int c, int k, int f, int *n_taken)
{
  int nk = ad_digitiser_model_n_markers(m), n = 0;
  double *t = g_new(double, 2 * (gsize)MAX(1, nk));
  for (int k2 = 0; f >= 0 && f < ad_digitiser_model_n_frames(m) && k2 < nk; k2++) {
    const AdDigCell *o = ad_digitiser_model_get(m, c, k2, f);
    if (k2 != k && o->state != AD_DIG_UNCERTAIN && ad_dig_cell_has_position(o)) {
      t[2 * n] = o->u_px;
      t[2 * n + 1] = o->v_px;
      n++;
    }
  }
  *n_taken = n;
  return t;
}
