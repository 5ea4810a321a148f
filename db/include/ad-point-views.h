/* ad-point-views.h — how many cameras see each marker of a trial in each
 * frame: the one count behind "a static marker placed in two cameras" (the
 * session's readiness, ui/shell/ad-session-state.c) and the report's
 * fewest frames of two views (ui/render/ad-report-quality.c), so that the
 * window and the report agree on what counts as seen. A marker is
 * reconstructed in a frame only where two cameras see it (core
 * reconstruct/trial.c), and a static marker never seen so makes the
 * analysis fail (core pose/static_trial.c). */
#ifndef AD_POINT_VIEWS_H
#define AD_POINT_VIEWS_H

#include "ad-db.h"
#include "ad-protocol.h"

G_BEGIN_DECLS

/* For each marker of `protocol` (by its place in protocol->markers, not
 * its marker index: a protocol's indices need not run 0, 1, 2…), two[i]:
 * the frames 0..n_frames-1 of trial_id in which two or more of the
 * n_cameras cameras hold a measured point of it — not hidden, not
 * uncertain, as reconstruction reads them (ad_points_get) — and any[i]
 * (any may be NULL): some camera holds one in some frame. Points of a
 * marker not in the protocol or outside the frames are left out. FALSE
 * with the store's error. */
gboolean ad_point_views_count(AdDb *db, gint64 trial_id, const gint64 *camera_ids,
                              guint n_cameras, const AdMarkerProtocol *protocol, int n_frames,
                              int *two, gboolean *any, GError **error);

G_END_DECLS

#endif
