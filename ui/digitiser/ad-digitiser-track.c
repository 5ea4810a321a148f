/* ad-digitiser-track.c — the digitiser's tracking run (see the header):
 * one AdTracker per camera stepped over the trial's frames in a worker,
 * results handed to the main thread in chunks (what a frame's points
 * become: ad-digitiser-track-step.c). */
#include "config.h"

#include "ad-digitiser-track.h"
#include "ad-digitiser-track-step.h"
#include "ad-digitiser-rigid.h"

#include "armdyn/media.h"
#include "armdyn/track.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

#define N_CAMS 2
/* The pair stepper by default (ARMDYN_DIG_PAIR unset): on the demo store
 * (bench-digitiser clicks) it took the dynamic trial from 63 to 51 clicks
 * (noisy technician 69 / 67 / 60 → 55 / 51 / 49), static 35 either way,
 * 0 points > 3 px off in every run. */
#define DIG_PAIR_DEFAULT TRUE
/* Both cameras stepped together (the pair stepper) or one after the other:
 * ARMDYN_DIG_PAIR=1 / 0, read once (the bench measures both). */
static gboolean pair_default(void)
{
  static gsize once = 0;
  static gboolean on = FALSE;
  if (g_once_init_enter(&once)) {
    const char *e = g_getenv("ARMDYN_DIG_PAIR");
    on = e ? g_strcmp0(e, "0") != 0 : DIG_PAIR_DEFAULT;
    g_once_init_leave(&once, 1);
  }
  return on;
}

/* The cluster's / fitted positions offered at a stop (ad-digitiser-track-
 * step.c) unless ARMDYN_DIG_OFFER=0 (the bench measures both), read once. */
static gboolean offers_default(void)
{
  static gsize once = 0;
  static gboolean on = TRUE;
  if (g_once_init_enter(&once)) {
    on = g_strcmp0(g_getenv("ARMDYN_DIG_OFFER"), "0") != 0;
    g_once_init_leave(&once, 1);
  }
  return on;
}

AdDigTrackJob *ad_dig_track_job_new(const AdDigitiserModel *m, const char *const video_path[2],
                                    const int sync_offset[2], int from, int direction,
                                    const gboolean *which)
{
  AdDigTrackJob *j = g_new0(AdDigTrackJob, 1);
  j->n_frames = ad_digitiser_model_n_frames(m);
  j->n_markers = ad_digitiser_model_n_markers(m);
  j->from = CLAMP(from, 0, j->n_frames - 1);
  j->direction = direction >= 0 ? 1 : -1;
  j->pair = pair_default();
  j->offers = offers_default();
  j->seed_uv = g_new(double, (gsize)N_CAMS * (gsize)j->n_markers * 2);
  j->state = g_new(guint8, (gsize)N_CAMS * (gsize)j->n_markers * (gsize)j->n_frames);
  j->stored_uv = g_new(float, (gsize)N_CAMS * (gsize)j->n_markers * (gsize)j->n_frames * 2);
  for (int c = 0; c < N_CAMS; c++) {
    j->video_path[c] = g_strdup(video_path[c]);
    j->sync_offset[c] = sync_offset[c];
    for (int k = 0; k < j->n_markers; k++) {
      for (int f = 0; f < j->n_frames; f++) {
        const AdDigCell *cell = ad_digitiser_model_get(m, c, k, f);
        gsize i = ad_dig_cell_i(j, c, k, f);
        j->state[i] = cell->state;
        gboolean has = ad_dig_stored_cell(cell->state) && ad_dig_cell_has_position(cell);
        j->stored_uv[2 * i] = has ? (float)cell->u_px : NAN;
        j->stored_uv[2 * i + 1] = has ? (float)cell->v_px : NAN;
      }
      const AdDigCell *cell = ad_digitiser_model_get(m, c, k, j->from);
      gboolean use = (!which || which[k]) && ad_dig_cell_has_position(cell);
      double *s = &j->seed_uv[((gsize)c * (gsize)j->n_markers + (gsize)k) * 2];
      s[0] = use ? cell->u_px : (double)NAN;
      s[1] = use ? cell->v_px : (double)NAN;
    }
  }
  return j;
}

void ad_dig_track_job_set_cameras(AdDigTrackJob *job, const AdDltCamera cams[2])
{
  job->stereo = cams != NULL;
  if (cams)
    memcpy(job->cams, cams, sizeof job->cams);
}

void ad_dig_track_job_set_markers(AdDigTrackJob *job, const char *const *labels,
                                  const AdProtocol *protocol)
{
  g_clear_pointer(&job->cluster, g_free);
  if (!labels)
    return;
  AdProtocol def = ad_protocol_default();
  job->cluster = g_new(int, (gsize)job->n_markers);
  ad_track_clusters_for_names(protocol ? protocol : &def, labels, (size_t)job->n_markers,
                              job->cluster);
}

void ad_dig_track_job_free(AdDigTrackJob *job)
{
  if (!job)
    return;
  g_free(job->cluster);
  for (int c = 0; c < N_CAMS; c++)
    g_free(job->video_path[c]);
  g_free(job->seed_uv);
  g_free(job->state);
  g_free(job->stored_uv);
  g_free(job);
}

int ad_dig_track_job_n_seeded(const AdDigTrackJob *job)
{
  int n = 0;
  for (int k = 0; k < job->n_markers; k++) {
    gboolean any = FALSE;
    for (int c = 0; c < N_CAMS; c++)
      any = any || isfinite(job->seed_uv[((gsize)c * (gsize)job->n_markers + (gsize)k) * 2]);
    n += any;
  }
  return n;
}

/* What the run hands over: a chunk on its way to the main thread. */
typedef struct {
  GArray *edits;
  int reached;
  AdDigTrackChunkFunc func;
  gpointer user;
  GMutex lock;
  GCond cond;
  gboolean done, ok;
} Chunk;

static gboolean chunk_on_main(gpointer data)
{
  Chunk *ch = data;
  gboolean ok = ch->func((const AdDigEdit *)(void *)ch->edits->data, ch->edits->len, ch->reached,
                         ch->user);
  g_mutex_lock(&ch->lock);
  ch->ok = ok;
  ch->done = TRUE;
  g_cond_signal(&ch->cond);
  g_mutex_unlock(&ch->lock);
  return G_SOURCE_REMOVE;
}

/* Hands the edits to chunk(): directly, or on the main thread, waiting
 * until it was saved (so the worker never runs far ahead of the store). */
static gboolean deliver(GArray *edits, int reached, AdDigTrackChunkFunc func, gpointer user,
                        gboolean on_main)
{
  if (!on_main) {
    gboolean ok = func((const AdDigEdit *)(void *)edits->data, edits->len, reached, user);
    g_array_set_size(edits, 0);
    return ok;
  }
  Chunk ch = {edits, reached, func, user, {0}, {0}, FALSE, FALSE};
  g_mutex_init(&ch.lock);
  g_cond_init(&ch.cond);
  g_main_context_invoke(NULL, chunk_on_main, &ch);
  g_mutex_lock(&ch.lock);
  while (!ch.done)
    g_cond_wait(&ch.cond, &ch.lock);
  g_mutex_unlock(&ch.lock);
  g_mutex_clear(&ch.lock);
  g_cond_clear(&ch.cond);
  g_array_set_size(edits, 0);
  return ch.ok;
}

static int run(AdDigTrackJob *j, AdDigTrackChunkFunc func, gpointer user, gboolean on_main,
               GCancellable *cancellable, GError **error)
{
  AdFrameCache *cache[N_CAMS] = {NULL, NULL};
  AdTracker *tr[N_CAMS] = {NULL, NULL};
  AdImage8 *img[N_CAMS] = {NULL, NULL};
  AdTrackPoint *out = g_new(AdTrackPoint, (gsize)N_CAMS * (gsize)j->n_markers);
  AdTrackerPair *pair = NULL;
  double *first_uv = g_new(double, (gsize)j->n_markers * 2); /* n_markers × 2 px */
  /* Each marker's position in the frame before (seed, then tracked): 2 × n_markers × 2 px. */
  double *last_uv = g_new(double, (gsize)N_CAMS * (gsize)j->n_markers * 2);
  for (gsize i = 0; i < (gsize)N_CAMS * (gsize)j->n_markers * 2; i++)
    last_uv[i] = NAN;
  gboolean *active = g_new0(gboolean, (gsize)N_CAMS * (gsize)j->n_markers);
  GArray *edits = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
  AdError err;
  ad_error_clear(&err);
  int reached = j->from, result = -1;
  gboolean ok = TRUE;
  int n_active = 0;
  for (int c = 0; ok && c < N_CAMS; c++) {
    gboolean any = FALSE;
    for (int k = 0; k < j->n_markers; k++)
      any = any || isfinite(j->seed_uv[((gsize)c * (gsize)j->n_markers + (gsize)k) * 2]);
    if (!any)
      continue;
    AdFrameCacheOptions o = ad_frame_cache_default_options();
    o.max_bytes = 64u << 20;
    if (ad_frame_cache_open(j->video_path[c], &o, &cache[c], &err) != AD_OK) {
      g_set_error(error, G_IO_ERROR, G_IO_ERROR_FAILED, "%s", err.message);
      ok = FALSE;
      break;
    }
    const AdVideoInfo *info = ad_frame_cache_info(cache[c]);
    AdTrackerOptions to = ad_tracker_options_for_frame(info->width, info->height);
    tr[c] = ad_tracker_new((size_t)j->n_markers, &to);
    img[c] = ad_image8_new(info->width, info->height, 0);
    if (tr[c] && j->cluster)
      ad_tracker_set_clusters(tr[c], j->cluster, NULL);
    for (int k = 0; k < j->n_markers; k++) {
      const double *s = &j->seed_uv[((gsize)c * (gsize)j->n_markers + (gsize)k) * 2];
      if (isfinite(s[0]) && isfinite(s[1]) &&
          ad_tracker_seed(tr[c], (size_t)k, s[0], s[1], NULL) == AD_OK) {
        active[c * j->n_markers + k] = TRUE;
        last_uv[2 * (c * j->n_markers + k)] = s[0];
        last_uv[2 * (c * j->n_markers + k) + 1] = s[1];
        n_active++;
      }
    }
  }
  if (j->stereo && tr[0] && tr[1] &&
      (ad_tracker_set_stereo(tr[0], &j->cams[0], &j->cams[1], NULL) != AD_OK ||
       ad_tracker_set_stereo(tr[1], &j->cams[1], &j->cams[0], NULL) != AD_OK)) {
    ad_tracker_set_stereo(tr[0], NULL, NULL, NULL);
    ad_tracker_set_stereo(tr[1], NULL, NULL, NULL);
    j->stereo = FALSE;
  }
  if (!(tr[0] && tr[1]))
    j->stereo = FALSE;
  if (j->stereo && j->pair)
    pair = ad_tracker_pair_new(tr[0], tr[1]); /* NULL (out of memory): one after the other */
  j->rigid = ad_dig_rigid_new(j);
  for (int c = 0; j->stereo && c < N_CAMS; c++)
    ad_dig_rigid_teach(j->rigid, tr[c]);
  /* Tests slow a run down to stop the process in the middle of it. */
  const char *delay_env = g_getenv("ARMDYN_DIGITISER_STEP_DELAY_MS");
  gulong delay_us = delay_env ? (gulong)g_ascii_strtoull(delay_env, NULL, 10) * 1000u : 0;
  int since = 0;
  for (int f = j->from; ok && n_active > 0 && f >= 0 && f < j->n_frames; f += j->direction) {
    if (g_cancellable_set_error_if_cancelled(cancellable, error)) {
      ok = FALSE;
      break;
    }
    if (pair) {
      ok = ad_dig_track_pair_frame(j, pair, cache, img, f, out, tr, active, last_uv, edits, &n_active, &err);
      if (!ok)
        g_set_error(error, G_IO_ERROR, G_IO_ERROR_FAILED, "%s", err.message);
    }
    /* With stereo, the camera stepped second gets the first one's
     * positions of this frame; which one goes first alternates. */
    gboolean have_first = FALSE;
    for (int cc = 0; !pair && ok && cc < N_CAMS; cc++) {
      int c = j->stereo ? (cc + f) % N_CAMS : cc;
      if (!tr[c])
        continue;
      gboolean any = FALSE;
      for (int k = 0; k < j->n_markers; k++)
        any = any || active[c * j->n_markers + k];
      if (!any)
        continue;
      long vf = (long)f + j->sync_offset[c];
      const AdVideoInfo *info = ad_frame_cache_info(cache[c]);
      if (vf < 0 || vf >= info->n_frames) { /* this video has no such frame */
        for (int k = 0; k < j->n_markers; k++)
          if (active[c * j->n_markers + k]) {
            active[c * j->n_markers + k] = FALSE;
            n_active--;
          }
        continue;
      }
      if (ad_frame_cache_get_grey(cache[c], vf, img[c], &err) != AD_OK ||
          ad_tracker_step(tr[c], img[c], vf, have_first ? first_uv : NULL, out, &err) != AD_OK) {
        g_set_error(error, G_IO_ERROR, G_IO_ERROR_FAILED, "%s", err.message);
        ok = FALSE;
        break;
      }
      ad_dig_track_take_points(j, c, f, img[c], out, NULL, tr[c], active, last_uv, edits, &n_active);
      /* This camera's confident positions for the other one. */
      for (int k = 0; k < j->n_markers; k++) {
        gboolean sure = out[k].state == AD_TRACK_TRACKED;
        first_uv[2 * k] = sure ? out[k].u_px : (double)NAN;
        first_uv[2 * k + 1] = sure ? out[k].v_px : (double)NAN;
      }
      have_first = j->stereo;
    }
    if (!ok)
      break;
    if (delay_us)
      g_usleep(delay_us);
    reached = f;
    if (++since >= AD_DIG_TRACK_CHUNK) {
      since = 0;
      if (edits->len > 0 && !deliver(edits, reached, func, user, on_main)) {
        g_set_error_literal(error, G_IO_ERROR, G_IO_ERROR_FAILED,
                            _("The tracked points could not be saved."));
        ok = FALSE;
      }
    }
  }
  /* What was tracked before a cancel or an error is kept (and saved). */
  if (edits->len > 0 && !deliver(edits, reached, func, user, on_main) && ok) {
    g_set_error_literal(error, G_IO_ERROR, G_IO_ERROR_FAILED,
                        _("The tracked points could not be saved."));
    ok = FALSE;
  }
  if (ok)
    result = reached;
  ad_tracker_pair_free(pair);
  g_clear_pointer(&j->rigid, ad_dig_rigid_free);
  for (int c = 0; c < N_CAMS; c++) {
    ad_tracker_free(tr[c]);
    ad_image8_free(img[c]);
    ad_frame_cache_free(cache[c]);
  }
  g_array_unref(edits);
  g_free(out);
  g_free(first_uv);
  g_free(last_uv);
  g_free(active);
  return result;
}

typedef struct {
  AdDigTrackJob *job;
  AdDigTrackChunkFunc func;
  gpointer user;
} TaskData;

static void task_data_free(gpointer data)
{
  TaskData *d = data;
  ad_dig_track_job_free(d->job);
  g_free(d);
}

static void task_thread(GTask *task, gpointer source, gpointer data, GCancellable *cancellable)
{
  (void)source;
  TaskData *d = data;
  GError *error = NULL;
  int r = run(d->job, d->func, d->user, TRUE, cancellable, &error);
  if (r < 0)
    g_task_return_error(task, error);
  else
    g_task_return_int(task, r);
}

void ad_dig_track_run_async(AdDigTrackJob *job, AdDigTrackChunkFunc chunk, gpointer user,
                            GCancellable *cancellable, GAsyncReadyCallback done,
                            gpointer done_user)
{
  TaskData *d = g_new(TaskData, 1);
  *d = (TaskData){job, chunk, user};
  GTask *task = g_task_new(NULL, cancellable, done, done_user);
  g_task_set_task_data(task, d, task_data_free);
  g_task_set_return_on_cancel(task, FALSE);
  g_task_run_in_thread(task, task_thread);
  g_object_unref(task);
}

int ad_dig_track_run_sync(AdDigTrackJob *job, AdDigTrackChunkFunc chunk, gpointer user,
                          GCancellable *cancellable, GError **error)
{
  int r = run(job, chunk, user, FALSE, cancellable, error);
  ad_dig_track_job_free(job);
  return r;
}
