/* ad-point-views.c — the cameras that see each marker in each frame
 * (ad-point-views.h). A marker is reconstructed in a frame only where two
 * cameras see it (core reconstruct/trial.c), and a static marker never
 * seen so makes the analysis fail (core pose/static_trial.c). */
#include "config.h"

#include "ad-point-views.h"

void ad_point_views_add(guint8 *views, int n_index, int n_frames, const GArray *points)
{
  for (guint i = 0; points && i < points->len; i++) {
    const AdPoint *p = &g_array_index(points, AdPoint, i);
    if (p->occluded || p->uncertain || p->marker_index < 0 || p->marker_index >= n_index ||
        p->frame < 0 || p->frame >= n_frames)
      continue;
    guint8 *c = &views[(gsize)p->marker_index * (gsize)n_frames + (gsize)p->frame];
    if (*c < G_MAXUINT8)
      (*c)++;
  }
}

int ad_point_views_in_two(const guint8 *views, int n_frames, int marker_index, gboolean *any)
{
  const guint8 *row = views + (gsize)marker_index * (gsize)n_frames;
  int two = 0;
  gboolean seen = FALSE;
  for (int f = 0; f < n_frames; f++) {
    two += row[f] >= 2;
    seen |= row[f] > 0;
  }
  if (any)
    *any = seen;
  return two;
}
