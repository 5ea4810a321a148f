/* ad-digitiser-track.c — the digitiser's tracking run (see the header):
 * one AdTracker per camera stepped over the trial's frames in a worker,
 * results handed to the main thread in chunks. */
#include "config.h"

#include "ad-digitiser-track.h"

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
/* Uncertain frames that stop a marker: it may have taken the wrong blob. */
#define STOP_FLAGS                                                                             \
  ((unsigned)(AD_TRACK_FLAG_AMBIGUOUS | AD_TRACK_FLAG_SHARED | AD_TRACK_FLAG_JUMP |            \
              AD_TRACK_FLAG_EPIPOLAR))

static gsize cell_i(const AdDigTrackJob *j, int c, int k, int f)
{
  return ((gsize)c * (gsize)j->n_markers + (gsize)k) * (gsize)j->n_frames + (gsize)f;
}

/* A stored point: a run never replaces one (it fills forward or backward
 * up to the points already there; a click after a stop is kept). */
static gboolean stored_cell(guint8 s)
{
  return s != AD_DIG_EMPTY && s != AD_DIG_UNCERTAIN;
}

/* How close a tracked point must be to another marker's stored point to
 * be on it: the same blob's centre, found by this run and by the one that
 * stored it (in the demo's dynamic trial every such stop was within 0.16
 * px). */
#define ON_MATE_PX 0.5

/* 1 when (u, v) lies on another marker's stored point in frame f of camera
 * c (within ON_MATE_PX): the tracker took the blob a marker outside this
 * run (its cell was stored) was found on, which it does not know — the
 * demo's dynamic trial: HA3 tracked alone onto HA1's ball, HA3's own not
 * seen beside it, 3.1–4.1 px off for 21 frames without this stop. A clean
 * ball merely near another marker's point (a hidden marker placed beside
 * it, 1.7 px away) is the marker's own and does not stop it; the stop at
 * every point within 2 px did, and made the same 19 stops in the demo.
 * Stopping only on a blob the size of two balls (radius ≥ 1.3 × the
 * marker's own) kept 2 of the 19 and brought the 21 wrong points back:
 * the blob HA3 was taken onto is one ball, HA1's. */
static int on_stored_mate(const AdDigTrackJob *j, int c, int k, int f, double u, double v)
{
  for (int k2 = 0; k2 < j->n_markers; k2++) {
    const float *p = &j->stored_uv[2 * cell_i(j, c, k2, f)];
    if (k2 != k && isfinite(p[0]) && hypot(u - (double)p[0], v - (double)p[1]) < ON_MATE_PX)
      return k2;
  }
  return -1;
}

/* The position offered for review at such a stop: the marker's last
 * position (its seed or last tracked point, `last`) moved as the mate's
 * stored point moved from the frame before (the marker riding the ball it
 * is hidden by or merged with: HA3 beside HA1), else the tracker's. */
static void ride_mate(const AdDigTrackJob *j, int c, int k2, int f, const double *last,
                      double *u, double *v)
{
  int prev = f - j->direction;
  if (prev < 0 || prev >= j->n_frames || !isfinite(last[0]))
    return;
  const float *a = &j->stored_uv[2 * cell_i(j, c, k2, prev)];
  const float *b = &j->stored_uv[2 * cell_i(j, c, k2, f)];
  if (!isfinite(a[0]) || !isfinite(b[0]))
    return;
  *u = last[0] + ((double)b[0] - (double)a[0]);
  *v = last[1] + ((double)b[1] - (double)a[1]);
}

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
  j->seed_uv = g_new(double, (gsize)N_CAMS * (gsize)j->n_markers * 2);
  j->state = g_new(guint8, (gsize)N_CAMS * (gsize)j->n_markers * (gsize)j->n_frames);
  j->stored_uv = g_new(float, (gsize)N_CAMS * (gsize)j->n_markers * (gsize)j->n_frames * 2);
  for (int c = 0; c < N_CAMS; c++) {
    j->video_path[c] = g_strdup(video_path[c]);
    j->sync_offset[c] = sync_offset[c];
    for (int k = 0; k < j->n_markers; k++) {
      for (int f = 0; f < j->n_frames; f++) {
        const AdDigCell *cell = ad_digitiser_model_get(m, c, k, f);
        gsize i = cell_i(j, c, k, f);
        j->state[i] = cell->state;
        gboolean has = stored_cell(cell->state) && ad_dig_cell_has_position(cell);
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

/* Camera c's points of trial frame f (out: n_markers) into edits: stored,
 * for review, or a gap; a marker that stops is dropped from the tracker
 * t and from `active` (n_active counts the active markers left). */
static void take_points(const AdDigTrackJob *j, int c, int f, const AdTrackPoint *out,
                        AdTracker *t, gboolean *active, double *last_uv, GArray *edits,
                        int *n_active)
{
  for (int k = 0; f != j->from && k < j->n_markers; k++) {
    if (!active[c * j->n_markers + k])
      continue;
    const AdTrackPoint *p = &out[k];
    guint8 have = j->state[cell_i(j, c, k, f)];
    AdDigEdit e = {c, k, f, {AD_DIG_TRACKED, p->u_px, p->v_px}};
    gboolean stop = FALSE;
    double *last = &last_uv[2 * (c * j->n_markers + k)];
    int mate;
    if (stored_cell(have)) {
      stop = TRUE; /* what is stored is kept: the marker's run ends before it */
    } else if (p->state != AD_TRACK_LOST &&
               (mate = on_stored_mate(j, c, k, f, p->u_px, p->v_px)) >= 0) {
      /* Another marker's stored point: a position to review, and it stops. */
      e.cell = (AdDigCell){AD_DIG_UNCERTAIN, p->u_px, p->v_px};
      ride_mate(j, c, mate, f, last, &e.cell.u_px, &e.cell.v_px);
      g_array_append_val(edits, e);
      stop = TRUE;
    } else if (p->state == AD_TRACK_UNCERTAIN) {
      /* Shown for review, not stored. Found again after a gap, or a
       * blob of changed size or contrast (partly hidden): the marker
       * goes on (the filter is not updated from it); two blobs, a
       * blob shared with another marker, a jump or a blob off the
       * epipolar line may be the wrong blob: the marker stops there. */
      e.cell = (AdDigCell){AD_DIG_UNCERTAIN, p->u_px, p->v_px};
      g_array_append_val(edits, e);
      stop = (p->flags & STOP_FLAGS) != 0;
      last[0] = last[1] = NAN; /* only a confident frame before is ridden from */
    } else if (p->state == AD_TRACK_LOST) {
      last[0] = last[1] = NAN;
      /* A gap (hidden, or no clean blob): nothing stored; the tracker
       * coasts on its prediction until it stops. */
      stop = (p->flags & AD_TRACK_FLAG_STOPPED) != 0;
      if (stop && isfinite(p->predicted_u_px) && isfinite(p->predicted_v_px)) {
        e.cell = (AdDigCell){AD_DIG_UNCERTAIN, p->predicted_u_px, p->predicted_v_px};
        g_array_append_val(edits, e);
      }
    } else {
      g_array_append_val(edits, e);
      last[0] = p->u_px;
      last[1] = p->v_px;
    }
    if (stop) {
      active[c * j->n_markers + k] = FALSE;
      ad_tracker_drop(t, (size_t)k);
      (*n_active)--;
    }
  }
}

/* Trial frame f of both cameras stepped together (ad_tracker_pair_step:
 * each camera helped by the other's positions of the same instant, and
 * the joint searches of a segment lost in one view or in both); a camera
 * with no marker left, or whose video has no such frame, is left out
 * (the other is stepped alone). out: 2 × n_markers. FALSE with err. */
static gboolean pair_frame(AdDigTrackJob *j, AdTrackerPair *pair, AdFrameCache *const *cache,
                           AdImage8 *const *img, int f, AdTrackPoint *out, AdTracker *const *tr,
                           gboolean *active, double *last_uv, GArray *edits, int *n_active,
                           AdError *err)
{
  const AdImage8 *frame[N_CAMS] = {NULL, NULL};
  long vf[N_CAMS] = {0, 0};
  for (int c = 0; c < N_CAMS; c++) {
    gboolean any = FALSE;
    for (int k = 0; k < j->n_markers; k++)
      any = any || active[c * j->n_markers + k];
    if (!any)
      continue;
    vf[c] = (long)f + j->sync_offset[c];
    if (vf[c] < 0 || vf[c] >= ad_frame_cache_info(cache[c])->n_frames) {
      for (int k = 0; k < j->n_markers; k++) /* this video has no such frame */
        if (active[c * j->n_markers + k]) {
          active[c * j->n_markers + k] = FALSE;
          (*n_active)--;
        }
      continue;
    }
    if (ad_frame_cache_get_grey(cache[c], vf[c], img[c], err) != AD_OK)
      return FALSE;
    frame[c] = img[c];
  }
  if (!frame[0] && !frame[1])
    return TRUE;
  AdTrackPoint *o[N_CAMS] = {out, out + j->n_markers};
  if (ad_tracker_pair_step(pair, frame, vf, o, err) != AD_OK)
    return FALSE;
  for (int c = 0; c < N_CAMS; c++)
    if (frame[c])
      take_points(j, c, f, o[c], tr[c], active, last_uv, edits, n_active);
  return TRUE;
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
      ok = pair_frame(j, pair, cache, img, f, out, tr, active, last_uv, edits, &n_active, &err);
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
      take_points(j, c, f, out, tr[c], active, last_uv, edits, &n_active);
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
