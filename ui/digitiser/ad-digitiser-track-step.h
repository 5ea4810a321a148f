/* ad-digitiser-track-step.h — internal to the digitiser's tracking run
 * (ad-digitiser-track.c): one frame's step and what its points become
 * (ad-digitiser-track-step.c). */
#ifndef AD_DIGITISER_TRACK_STEP_H
#define AD_DIGITISER_TRACK_STEP_H

#include "ad-digitiser-track.h"

#include "armdyn/media.h"
#include "armdyn/track.h"

G_BEGIN_DECLS

static inline gsize ad_dig_cell_i(const AdDigTrackJob *j, int c, int k, int f)
{
  return ((gsize)c * (gsize)j->n_markers + (gsize)k) * (gsize)j->n_frames + (gsize)f;
}

/* A stored point: a run never replaces one (it fills forward or backward
 * up to the points already there; a click after a stop is kept). */
static inline gboolean ad_dig_stored_cell(guint8 s)
{
  return s != AD_DIG_EMPTY && s != AD_DIG_UNCERTAIN;
}

/* Camera c's points of trial frame f (out: n_markers; other: the other
 * camera's, NULL: none; img: the frame) into edits: stored, for review,
 * or a gap; a marker that stops is dropped from the tracker t and from
 * `active` (n_active counts the active markers left). */
void ad_dig_track_take_points(const AdDigTrackJob *j, int c, int f, const AdImage8 *img,
                              const AdTrackPoint *out, const AdTrackPoint *other, AdTracker *t,
                              gboolean *active, double *last_uv, GArray *edits, int *n_active);

/* Trial frame f of both cameras stepped together (ad_tracker_pair_step),
 * then ad_dig_track_take_points for each camera stepped; see the .c.
 * out: 2 × n_markers. FALSE with err. */
gboolean ad_dig_track_pair_frame(AdDigTrackJob *j, AdTrackerPair *pair, AdFrameCache *const *cache,
                                 AdImage8 *const *img, int f, AdTrackPoint *out,
                                 AdTracker *const *tr, gboolean *active, double *last_uv,
                                 GArray *edits, int *n_active, AdError *err);

G_END_DECLS
#endif
