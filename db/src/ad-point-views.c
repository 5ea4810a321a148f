/* ad-point-views.c — the cameras that see each marker of a trial in each
 * frame (ad-point-views.h). */
#include "ad-point-views.h"

#include "ad-points.h"

#include <string.h>

/* The place of marker_index in the protocol's markers, or -1. */
static int place_of(const AdMarkerProtocol *p, int marker_index)
{
  for (guint i = 0; i < p->markers->len; i++)
    if (g_array_index(p->markers, AdProtocolMarker, i).index == marker_index)
      return (int)i;
  return -1;
}

gboolean ad_point_views_count(AdDb *db, gint64 trial_id, const gint64 *camera_ids,
                              guint n_cameras, const AdMarkerProtocol *protocol, int n_frames,
                              int *two, gboolean *any, GError **error)
{
  g_return_val_if_fail(protocol != NULL && two != NULL, FALSE);
  gsize nm = protocol->markers->len, nf = (gsize)MAX(n_frames, 0);
  memset(two, 0, nm * sizeof *two);
  if (any)
    memset(any, 0, nm * sizeof *any);
  /* cameras per (marker's place, frame) */
  g_autofree guint8 *views = g_new0(guint8, nm * nf + 1);
  for (guint c = 0; c < n_cameras; c++) {
    g_autoptr(GArray) pts = ad_points_get(db, trial_id, camera_ids[c], error);
    if (!pts)
      return FALSE;
    for (guint i = 0; i < pts->len; i++) {
      const AdPoint *q = &g_array_index(pts, AdPoint, i);
      int m = q->occluded || q->uncertain ? -1 : place_of(protocol, q->marker_index);
      if (m < 0 || q->frame < 0 || (gsize)q->frame >= nf)
        continue;
      guint8 *n = &views[(gsize)m * nf + (gsize)q->frame];
      if (*n < G_MAXUINT8)
        (*n)++;
    }
  }
  for (gsize m = 0; m < nm; m++)
    for (gsize f = 0; f < nf; f++) {
      two[m] += views[m * nf + f] >= 2;
      if (any && views[m * nf + f] > 0)
        any[m] = TRUE;
    }
  return TRUE;
}
