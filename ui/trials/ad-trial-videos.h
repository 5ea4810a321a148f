/* ad-trial-videos.h — the slow facts about a trial's videos, computed in
 * worker threads (videos are large): what a file holds (frames, rate,
 * size, sound), the frame offset between two cameras from their sound
 * (core sync.h), the SHA-256 of each file (db ad_file_sha256), and whether
 * the videos a trial names are still there and unchanged. No GTK here:
 * the trials screen runs these in GTasks and shows the results. */
#ifndef AD_TRIAL_VIDEOS_H
#define AD_TRIAL_VIDEOS_H

#include "armdyn-db.h"

G_BEGIN_DECLS

typedef struct {
  long n_frames;
  double rate_hz;
  int width_px, height_px;
  gboolean has_audio;
} AdVideoFacts;

/* Opens `path` (media.h) and reads its facts. FALSE with error naming the
 * file and the reason. */
gboolean ad_video_facts_read(const char *path, AdVideoFacts *out, GError **error);

/* The offset d of camera B against camera A from their sound: an event at
 * frame n of A is at frame n − d of B (sync.h). *confidence in [0, 1]
 * (below 0.3: check it by eye). FALSE with error (no sound, silence). */
gboolean ad_video_sync_from_audio(const char *path_a, const char *path_b, double frame_rate_hz,
                                  long *offset_frames, double *confidence, GError **error);

typedef enum {
  AD_VIDEO_OK = 0,   /* there, same SHA-256 */
  AD_VIDEO_MISSING,  /* no file at the path: moved or deleted */
  AD_VIDEO_CHANGED,  /* a file with other content */
  AD_VIDEO_UNHASHED  /* there; the store kept no SHA-256 to compare */
} AdVideoCheck;

/* Checks every video of every trial of `trials` (AdTrial*): returns a new
 * array with one AdVideoCheck per video, trial after trial, in order. */
GArray *ad_trial_videos_check(GPtrArray *trials);

G_END_DECLS

#endif
