/* tracker_look.c — what a marker's ball looks like (its running radius,
 * contrast and local background) and whether a match's contrast changed.
 *
 * Where it sits: the outcome (tracker_outcome.c) and the re-lock
 * (tracker_reacquire.c) learn the look from a confident match; the
 * match's QUALITY rule (tracker_match.c, ad_trk_judge) asks
 * ad_trk_contrast_changed.
 *
 * Why the background: a blob's contrast is its peak less its local
 * background (the median of a ring 2 px outside it, blob.c), so a ball
 * that moves in front of something brighter or darker changes its contrast
 * though it is the same ball. Measured on the virtual lab's lift, camera 2:
 * the hand's balls peak at ≈ 250 grey levels throughout, but as the hand
 * comes to rest in front of the skin-grey forearm (background ≈ 158
 * instead of 60–80) their contrast falls from ≈ 155 to ≈ 90. The rule
 * "within 1.5 × of the running contrast" made every such frame UNCERTAIN
 * (QUALITY); the hand was lost in both views and searched for, its
 * predictions 0.6–2 px off, the re-lock taking each ball for a merged one.
 * So a contrast outside the band has not changed when the contrast the
 * blob would have on the marker's running background b̄,
 *     c' = c + s (b − b̄)      (s = +1 bright, −1 dark markers),
 * lies in the band — the same peak on another background — and the blob
 * has the marker's size within LOOK_SIZE. The size bar is tighter than the
 * tracker's own (max_size_change, 1.2): a ball merged with a bright spot
 * beside it also keeps its peak and has that spot in its ring (measured
 * on core-track-tracker's 1080p scene: a crossing ball over a clutter disc,
 * 1.14 × its radius, was followed 2.8 px off, then split 6 px off); a ball
 * dimmed by motion blur or half hidden changes its peak and is caught as
 * before. */
#include <math.h>

#include "tracker_internal.h"

#define LOOK_CONTRAST 1.5 /* the contrast band: [1/x, x] × the running contrast */
#define LOOK_SIZE 1.1     /* a background change explains it within [1/x, x] × the radius */

void ad_trk_look_learn(Marker *m, const AdBlob *b, int restart)
{
  int known = m->contrast_avg > 0 && !restart;
  m->radius_avg = m->radius_avg > 0 ? 0.8 * m->radius_avg + 0.2 * b->radius_px : b->radius_px;
  m->contrast_avg = known ? 0.8 * m->contrast_avg + 0.2 * b->contrast : b->contrast;
  m->background_avg = known ? 0.8 * m->background_avg + 0.2 * b->background : b->background;
  m->contrast_peak = fmax(m->contrast_peak, m->contrast_avg);
}

static int in_band(double c, double c_avg)
{
  return c * LOOK_CONTRAST >= c_avg && c <= LOOK_CONTRAST * c_avg;
}

int ad_trk_contrast_changed(const AdTracker *t, const Marker *m, const AdBlob *b)
{
  double c = m->contrast_avg;
  if (!(c > 0) || in_band(b->contrast, c))
    return 0;
  if (!(m->radius_avg > 0) || b->radius_px > LOOK_SIZE * m->radius_avg ||
      b->radius_px * LOOK_SIZE < m->radius_avg)
    return 1;
  double s = t->o.blob.polarity == AD_BLOB_DARK ? -1.0 : 1.0;
  return !in_band(b->contrast + s * (b->background - m->background_avg), c);
}
