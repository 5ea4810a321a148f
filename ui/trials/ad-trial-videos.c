/* ad-trial-videos.c — video facts, sound sync, checks (see the header);
 * called from worker threads only. */
#include "config.h"

#include "ad-trial-videos.h"

#include "armdyn/media.h"
#include "armdyn/sync.h"

#include <gio/gio.h>
#include <glib/gi18n.h>
#include <math.h>
#include <stdlib.h>

gboolean ad_video_facts_read(const char *path, AdVideoFacts *out, GError **error)
{
  AdVideo *v = NULL;
  AdError err;
  AdVideoOptions opt = ad_video_default_options();
  if (ad_video_open(path, &opt, &v, &err) != AD_OK) {
    g_set_error(error, G_IO_ERROR, G_IO_ERROR_FAILED, "%s", err.message);
    return FALSE;
  }
  const AdVideoInfo *info = ad_video_info(v);
  out->n_frames = info->n_frames;
  out->rate_hz = info->rate_hz;
  out->width_px = info->width;
  out->height_px = info->height;
  out->has_audio = info->has_audio;
  ad_video_free(v);
  return TRUE;
}

/* The sound of `path`; *lead_s: how long before frame 0 its first sample
 * is (s; negative when the sound starts after frame 0). */
static float *read_audio(const char *path, long *n, int *rate, double *lead_s, GError **error)
{
  AdVideo *v = NULL;
  AdError err;
  AdVideoOptions opt = ad_video_default_options();
  float *samples = NULL;
  double start = 0.0;
  if (ad_video_open(path, &opt, &v, &err) != AD_OK ||
      ad_video_read_audio(v, &samples, n, rate, &start, &err) != AD_OK) {
    g_set_error(error, G_IO_ERROR, G_IO_ERROR_FAILED, "%s", err.message);
    ad_video_free(v);
    return NULL;
  }
  *lead_s = ad_video_info(v)->start_time_s - start;
  ad_video_free(v);
  return samples;
}

gboolean ad_video_sync_from_audio(const char *path_a, const char *path_b, double frame_rate_hz,
                                  long *offset_frames, double *confidence, GError **error)
{
  long na = 0, nb = 0;
  int ra = 0, rb = 0;
  double lead_a = 0.0, lead_b = 0.0;
  float *a = read_audio(path_a, &na, &ra, &lead_a, error);
  if (!a)
    return FALSE;
  float *b = read_audio(path_b, &nb, &rb, &lead_b, error);
  if (!b) {
    free(a);
    return FALSE;
  }
  AdSyncResult r;
  AdError err;
  AdSyncOptions opt = ad_sync_default_options();
  AdStatus st = ad_sync_audio(&r, a, (size_t)na, ra, b, (size_t)nb, rb, frame_rate_hz, &opt, &err);
  free(a);
  free(b);
  if (st != AD_OK) {
    g_set_error(error, G_IO_ERROR, G_IO_ERROR_FAILED, "%s", err.message);
    return FALSE;
  }
  /* sync.h's times are from each sound's first sample; the offset is
   * between the videos' frames: event time from frame 0 = t − lead. */
  double d_s = r.offset_s - lead_a + lead_b;
  *offset_frames = lround(d_s * frame_rate_hz);
  *confidence = r.confidence;
  g_debug("sound sync: %.4f s between the sounds, leads %.4f s and %.4f s: %ld frames",
          r.offset_s, lead_a, lead_b, *offset_frames);
  return TRUE;
}

GArray *ad_trial_videos_check(GPtrArray *trials)
{
  GArray *out = g_array_new(FALSE, FALSE, sizeof(AdVideoCheck));
  for (guint i = 0; i < trials->len; i++) {
    const AdTrial *t = trials->pdata[i];
    for (guint k = 0; t->videos && k < t->videos->len; k++) {
      const AdTrialVideo *v = &g_array_index(t->videos, AdTrialVideo, k);
      AdVideoCheck c = AD_VIDEO_OK;
      if (!g_file_test(v->video_path, G_FILE_TEST_IS_REGULAR)) {
        c = AD_VIDEO_MISSING;
      } else if (!v->video_sha256) {
        c = AD_VIDEO_UNHASHED;
      } else {
        g_autofree char *sha = ad_file_sha256(v->video_path, NULL);
        c = sha && g_ascii_strcasecmp(sha, v->video_sha256) == 0 ? AD_VIDEO_OK : AD_VIDEO_CHANGED;
      }
      g_array_append_val(out, c);
    }
  }
  return out;
}
