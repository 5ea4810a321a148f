/* ad-point-views.h — how many cameras see each marker in each frame of a
 * trial: the count behind "a static marker placed in two cameras" (the
 * session's readiness, ui/shell/ad-session-state.c) and the report's
 * fewest frames of two views (ad-report-quality.c). One place, so the
 * window and the report agree on what counts as seen. GTK-free. */
#ifndef AD_POINT_VIEWS_H
#define AD_POINT_VIEWS_H

#include "ad-points.h"

G_BEGIN_DECLS

/* Adds one camera's points (ad_points_get) to views, n_index × n_frames
 * counts indexed [marker_index × n_frames + frame]: a measured point —
 * not hidden, not uncertain — counts one, up to 255. Points of a marker
 * index outside 0..n_index-1 or a frame outside 0..n_frames-1 are left out. */
void ad_point_views_add(guint8 *views, int n_index, int n_frames, const GArray *points);
/* The frames in which two cameras or more see marker `marker_index`;
 * *any (may be NULL): some camera sees it in some frame. */
int ad_point_views_in_two(const guint8 *views, int n_frames, int marker_index, gboolean *any);

G_END_DECLS

#endif
