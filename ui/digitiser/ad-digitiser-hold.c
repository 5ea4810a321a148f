/* ad-digitiser-hold.c — the still runs of H and Enter in a worker thread
 * (see the header: why, and where it sits). */
#include "config.h"

#include "ad-digitiser-hold.h"
#include "ad-digitiser-geometry.h"
#include "ad-digitiser-still.h"

#include "armdyn/media.h"

typedef struct {
  int c, k;
  double u_px, v_px;
  guint8 *open;  /* ad_dig_still_open_frames */
  double *taken; /* ad_dig_taken_points: n_taken pairs */
  int n_taken;
  gboolean hand; /* placed by hand: carried on another marker's ball */
} HoldMarker;

struct AdDigHoldJob {
  char *path[2];
  int sync_offset[2];
  int n_frames, from, direction;
  GArray *markers; /* HoldMarker */
  gint done;       /* markers done (atomic) */
};

typedef struct {
  GArray *edits;
  char *warning;
} HoldResult;

static void marker_clear(gpointer p)
{
  g_free(((HoldMarker *)p)->open);
  g_free(((HoldMarker *)p)->taken);
}

AdDigHoldJob *ad_dig_hold_job_new(const AdDigitiserModel *m, const char *const paths[2],
                                  const int sync_offset[2], int from, int direction)
{
  AdDigHoldJob *j = g_new0(AdDigHoldJob, 1);
  for (int c = 0; c < 2; c++) {
    j->path[c] = g_strdup(paths[c]);
    j->sync_offset[c] = sync_offset[c];
  }
  j->n_frames = ad_digitiser_model_n_frames(m);
  j->from = from;
  j->direction = direction;
  j->markers = g_array_new(FALSE, FALSE, sizeof(HoldMarker));
  g_array_set_clear_func(j->markers, marker_clear);
  return j;
}

static void add_marker(AdDigHoldJob *job, const AdDigitiserModel *m, int c, int k, double u_px,
                       double v_px, gboolean hand)
{
  if (c < 0 || c > 1 || !job->path[c])
    return; /* no video: nothing is carried */
  HoldMarker hm = {c, k, u_px, v_px, ad_dig_still_open_frames(m, c, k), NULL, 0, hand};
  hm.taken = ad_dig_taken_points(m, c, k, job->from, &hm.n_taken);
  g_array_append_val(job->markers, hm);
}

void ad_dig_hold_job_add(AdDigHoldJob *job, const AdDigitiserModel *m, int c, int k,
                         double u_px, double v_px)
{
  add_marker(job, m, c, k, u_px, v_px, FALSE);
}

void ad_dig_hold_job_add_by_hand(AdDigHoldJob *job, const AdDigitiserModel *m, int c, int k,
                                 double u_px, double v_px)
{
  add_marker(job, m, c, k, u_px, v_px, TRUE);
}

guint ad_dig_hold_job_n_markers(const AdDigHoldJob *job)
{
  return job->markers->len;
}

double ad_dig_hold_job_progress(AdDigHoldJob *job)
{
  return job->markers->len ? (double)g_atomic_int_get(&job->done) / job->markers->len : 1.0;
}

void ad_dig_hold_job_free(AdDigHoldJob *job)
{
  if (!job)
    return;
  for (int c = 0; c < 2; c++)
    g_free(job->path[c]);
  g_array_unref(job->markers);
  g_free(job);
}

GArray *ad_dig_hold_run_sync(AdDigHoldJob *job, GCancellable *cancel, char **warning,
                             GError **error)
{
  GArray *edits = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
  char *warn = NULL;
  g_atomic_int_set(&job->done, 0);
  /* Camera by camera, markers in the order added: the order of the
   * synchronous H (one video open at a time). */
  for (int c = 0; c < 2; c++) {
    AdFrameCache *cache = NULL;
    gboolean tried = FALSE;
    for (guint i = 0; i < job->markers->len; i++) {
      HoldMarker *hm = &g_array_index(job->markers, HoldMarker, i);
      if (hm->c != c)
        continue;
      if (!tried) {
        tried = TRUE;
        AdFrameCacheOptions co = ad_frame_cache_default_options();
        AdError err;
        if (ad_frame_cache_open(job->path[c], &co, &cache, &err) != AD_OK)
          cache = NULL; /* as before: a video that does not open carries nothing */
      }
      GError *e = NULL;
      if (cache &&
          ad_dig_still_carry_open(hm->open, job->n_frames, cache, job->sync_offset[c], c, hm->k,
                                  job->from, job->direction, hm->u_px, hm->v_px, hm->taken,
                                  hm->n_taken, hm->hand, edits, cancel, &e) < 0) {
        if (g_error_matches(e, G_IO_ERROR, G_IO_ERROR_CANCELLED)) {
          g_propagate_error(error, e);
          ad_frame_cache_free(cache);
          g_free(warn);
          g_array_unref(edits);
          return NULL;
        }
        if (!warn)
          warn = g_strdup(e->message);
        g_error_free(e);
      }
      g_atomic_int_inc(&job->done);
    }
    ad_frame_cache_free(cache);
  }
  if (warning)
    *warning = warn;
  else
    g_free(warn);
  return edits;
}

static void result_free(gpointer p)
{
  HoldResult *r = p;
  if (r->edits)
    g_array_unref(r->edits);
  g_free(r->warning);
  g_free(r);
}

static void task_thread(GTask *task, gpointer source, gpointer data, GCancellable *cancel)
{
  (void)source;
  GError *error = NULL;
  HoldResult *r = g_new0(HoldResult, 1);
  r->edits = ad_dig_hold_run_sync(data, cancel, &r->warning, &error);
  if (!r->edits) {
    result_free(r);
    g_task_return_error(task, error);
  } else
    g_task_return_pointer(task, r, result_free);
}

void ad_dig_hold_run_async(AdDigHoldJob *job, GCancellable *cancel, GAsyncReadyCallback done,
                           gpointer user)
{
  GTask *task = g_task_new(NULL, cancel, done, user);
  g_task_set_task_data(task, job, (GDestroyNotify)ad_dig_hold_job_free);
  g_task_set_return_on_cancel(task, FALSE);
  g_task_run_in_thread(task, task_thread);
  g_object_unref(task);
}

GArray *ad_dig_hold_run_finish(GAsyncResult *res, char **warning, GError **error)
{
  HoldResult *r = g_task_propagate_pointer(G_TASK(res), error);
  if (!r)
    return NULL;
  GArray *edits = g_steal_pointer(&r->edits);
  if (warning)
    *warning = g_steal_pointer(&r->warning);
  result_free(r);
  return edits;
}
