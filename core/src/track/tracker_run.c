/* tracker_run.c — a whole tracking run over a frame range through
 * callbacks (track.h), for callers without their own loop, and the names
 * of the track states as T.csv spells them. */
#include <stdlib.h>
#include <string.h>

#include "armdyn/track.h"

const char *ad_track_state_name(AdTrackState state)
{
  switch (state) {
  case AD_TRACK_TRACKED: return "tracked";
  case AD_TRACK_UNCERTAIN: return "uncertain";
  case AD_TRACK_LOST: return "lost";
  }
  return "lost";
}

int ad_track_state_from_name(const char *name)
{
  if (!name)
    return -1;
  if (strcmp(name, "tracked") == 0)
    return AD_TRACK_TRACKED;
  if (strcmp(name, "uncertain") == 0)
    return AD_TRACK_UNCERTAIN;
  if (strcmp(name, "lost") == 0)
    return AD_TRACK_LOST;
  return -1;
}

AdStatus ad_tracker_run(AdTracker *t, long from, long to, const AdTrackerRun *run, AdError *err)
{
  if (!t || !run || !run->get_frame || !run->result)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "A tracking run needs frames and a result callback.");
  if (from < 0 || to < 0)
    return ad_error_set(err, AD_ERR_BAD_INPUT, "Tracking frames %ld … %ld are not ≥ 0.", from, to);
  size_t n = ad_tracker_n_markers(t);
  AdTrackPoint *pts = malloc(n * sizeof *pts);
  double *ouv = malloc(2 * n * sizeof *ouv);
  if (!pts || !ouv) {
    free(pts);
    free(ouv);
    return ad_error_set(err, AD_ERR_NOMEM, "Out of memory for a tracking run.");
  }
  long dir = to >= from ? 1 : -1;
  AdStatus st = AD_OK;
  for (long f = from; st == AD_OK; f += dir) {
    if (run->cancelled && run->cancelled(run->user)) {
      st = ad_error_set(err, AD_ERR_RANGE, "Tracking was cancelled at frame %ld.", f);
      break;
    }
    const AdImage8 *img = NULL;
    st = run->get_frame(run->user, f, &img, err);
    if (st == AD_OK && run->seeds)
      st = run->seeds(run->user, t, f, err);
    if (st != AD_OK)
      break;
    int have_other = run->other && run->other(run->user, f, ouv);
    st = ad_tracker_step(t, img, f, have_other ? ouv : NULL, pts, err);
    if (st == AD_OK)
      st = run->result(run->user, f, pts, err);
    if (f == to)
      break;
  }
  free(pts);
  free(ouv);
  return st;
}
