/* ad-digitiser-parts.c — an offered position refined on the image (see the
 * header). Where a marker's ball is merged with a neighbour's, the blob's
 * centre is neither; the offer from the cluster (ad-digitiser-rigid.c) is
 * good to 1–2 px. Discs of the markers' radii fitted jointly to the merged
 * blob, started at the offer and at the neighbours' points, give each ball
 * its own centre — when the marker's ball is there to be seen: its fitted
 * contrast must be at least MIN_AMPLITUDE of its neighbours', the fit good
 * (MIN_QUALITY) and no disc moved far (MAX_MOVE_PX, MAX_MATE_MOVE_PX).
 * Where no neighbour shares the blob, the cluster's position may go onto
 * the clean round ball of the marker's size it lies on (ad_dig_parts_snap),
 * unless another marker's point lies on that ball. */
#include "config.h"

#include "ad-digitiser-parts.h"

#include "armdyn/track.h"

#include <math.h>

#define MAX_PARTS 3
#define NEAR_PX 1.5          /* px between two balls' edges for them to be fitted together */
#define MIN_QUALITY 0.6      /* ad_blob_fit_parts' quality (0.71 on the demo's merged hand balls) */
#define MIN_AMPLITUDE 0.5    /* the marker's fitted contrast over its neighbours' (smallest) */
#define MAX_MOVE_PX 2.0      /* px, largest move of the marker from the offer */
#define MAX_MATE_MOVE_PX 1.0 /* px, largest move of a neighbour from its point */
#define SNAP_SEARCH_PX 4.0   /* px around the offer searched for the ball it lies on */
#define SNAP_MIN_QUALITY 0.8 /* a clean round ball (AdBlob quality) */
#define SNAP_MAX_SIZE 1.3    /* its radius over the marker's: one ball, not two merged */

/* The ball radius of marker m in camera c: its blob's this frame when it
 * was matched alone, else the median of its cluster mates' so matched. */
static double ball_radius(const AdDigTrackJob *j, const AdImage8 *img,
                          const AdTrackPoint *const all[2], AdDigKnownFunc known, int c, int f,
                          int m)
{
  const AdTrackPoint *pts = all[c];
  const unsigned alone = AD_TRACK_FLAG_SHARED | AD_TRACK_FLAG_AMBIGUOUS | AD_TRACK_FLAG_QUALITY;
  if (pts && pts[m].state == AD_TRACK_TRACKED && !(pts[m].flags & alone) &&
      isfinite(pts[m].radius_px))
    return pts[m].radius_px;
  double r[8];
  int n = 0;
  for (int i = 0; pts && j->cluster && i < j->n_markers && n < 8; i++)
    if (i != m && j->cluster[i] >= 0 && j->cluster[i] == j->cluster[m] &&
        pts[i].state == AD_TRACK_TRACKED && !(pts[i].flags & alone) && isfinite(pts[i].radius_px))
      r[n++] = pts[i].radius_px;
  for (int i = 0; j->cluster && i < j->n_markers && n < 8; i++) {
    double uv[2];
    AdBlob b;
    int found = 0;
    if (n > 0 || i == m || j->cluster[i] < 0 || j->cluster[i] != j->cluster[m] || !known ||
        !known(j, all, c, i, f, uv))
      continue;
    AdBlobOptions bo = ad_tracker_options_for_frame(img->width, img->height).blob;
    if (ad_blob_snap(&b, &found, img, uv[0], uv[1], 1.0, &bo, NULL) == AD_OK && found &&
        b.quality >= SNAP_MIN_QUALITY)
      r[n++] = b.radius_px; /* a mate's clean ball in this image */
  }
  if (n == 0)
    return NAN;
  for (int a = 1; a < n; a++) /* insertion sort: n ≤ 8 */
    for (int b = a; b > 0 && r[b] < r[b - 1]; b--) {
      double t = r[b];
      r[b] = r[b - 1];
      r[b - 1] = t;
    }
  return n % 2 ? r[n / 2] : 0.5 * (r[n / 2 - 1] + r[n / 2]);
}

gboolean ad_dig_parts_refine(const AdDigTrackJob *j, const AdImage8 *img,
                             const AdTrackPoint *const pts[2], AdDigKnownFunc known, int c, int k,
                             int f, double *u, double *v)
{
  if (!img || !isfinite(*u) || !isfinite(*v))
    return FALSE;
  AdBlobPart part[MAX_PARTS];
  double start[MAX_PARTS][2];
  part[0] = (AdBlobPart){*u, *v, ball_radius(j, img, pts, known, c, f, k), 0};
  if (!isfinite(part[0].radius_px))
    return FALSE;
  size_t n = 1;
  for (int m = 0; m < j->n_markers && n < MAX_PARTS; m++) {
    double uv[2];
    if (m == k || !known(j, pts, c, m, f, uv))
      continue;
    double r = ball_radius(j, img, pts, known, c, f, m);
    if (!isfinite(r) || hypot(uv[0] - *u, uv[1] - *v) > part[0].radius_px + r + NEAR_PX)
      continue;
    part[n] = (AdBlobPart){uv[0], uv[1], r, 0};
    start[n][0] = uv[0];
    start[n][1] = uv[1];
    n++;
  }
  if (n < 2)
    return FALSE; /* no neighbour: nothing merged to take apart */
  AdTrackerOptions o = ad_tracker_options_for_frame(img->width, img->height);
  double q = 0;
  AdStatus st = ad_blob_fit_parts(part, n, &q, img, o.blob.polarity, NULL);
  if (st != AD_OK || q < MIN_QUALITY)
    return FALSE;
  if (!isfinite(part[0].u_px) || hypot(part[0].u_px - *u, part[0].v_px - *v) > MAX_MOVE_PX)
    return FALSE;
  for (size_t i = 1; i < n; i++)
    if (hypot(part[i].u_px - start[i][0], part[i].v_px - start[i][1]) > MAX_MATE_MOVE_PX ||
        part[0].amplitude < MIN_AMPLITUDE * part[i].amplitude)
      return FALSE;
  *u = part[0].u_px;
  *v = part[0].v_px;
  return TRUE;
}

gboolean ad_dig_parts_snap(const AdDigTrackJob *j, const AdImage8 *img,
                           const AdTrackPoint *const pts[2], AdDigKnownFunc known, int c, int k,
                           int f, double *u, double *v)
{
  if (!img || !isfinite(*u) || !isfinite(*v))
    return FALSE;
  AdBlobOptions bo = ad_tracker_options_for_frame(img->width, img->height).blob;
  AdBlob b[4];
  size_t nb = 0;
  if (ad_blob_find(b, G_N_ELEMENTS(b), &nb, img, *u, *v, SNAP_SEARCH_PX, &bo, NULL) != AD_OK)
    return FALSE;
  double r_own = ball_radius(j, img, pts, known, c, f, k);
  const AdBlob *best = NULL;
  for (size_t i = 0; i < nb && i < G_N_ELEMENTS(b); i++)
    if (hypot(b[i].u_px - *u, b[i].v_px - *v) <= b[i].radius_px &&
        (!best || hypot(b[i].u_px - *u, b[i].v_px - *v) < hypot(best->u_px - *u, best->v_px - *v)))
      best = &b[i];
  if (!best || best->quality < SNAP_MIN_QUALITY ||
      (isfinite(r_own) && best->radius_px > SNAP_MAX_SIZE * r_own))
    return FALSE;
  for (int m = 0; m < j->n_markers; m++) {
    double uv[2];
    if (m != k && known(j, pts, c, m, f, uv) &&
        hypot(uv[0] - best->u_px, uv[1] - best->v_px) <= best->radius_px + 1.0)
      return FALSE; /* another marker's ball, or two merged */
  }
  *u = best->u_px;
  *v = best->v_px;
  return TRUE;
}
