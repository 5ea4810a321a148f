/* bench-digitiser.c — figures of the digitiser (issue 12), not a test.
 *
 * 1. Clicks per marker-frame to digitise the demo store's static trial
 *    (16 markers) and dynamic trial (second session: videos only, 9
 *    markers × 240 frames) with tracking (BENCH_TRIAL=static|dynamic: one
 *    of them; BENCH_NO_CLUSTERS=1: without the rigid clusters):
 *    a simulated technician clicks every marker in both views of frame 1,
 *    holds them (H: each marker's still run carried, ad-digitiser-still.h),
 *    tracks forward (T), and at the first frame where a marker stopped
 *    accepts the position to review (Enter, which carries its still run)
 *    when it is within 1.5 px of the reference, clicks the reference
 *    otherwise (then H once in that frame), marks it occluded (O) where
 *    the reference says the arm hides it; at a gap that follows a point
 *    it tracks on from that point (T) and clicks only where that leaves
 *    the gap; until every marker-frame is settled.
 *    BENCH_TECHNICIAN=gaps: the technician of the last session, who uses H
 *    and T from a point in the static trial only and in the dynamic trial
 *    clicks at each gap (only Enter carries there). BENCH_NO_STILL=1: the
 *    gaps technician without Enter's still run (the digitiser before issue
 *    12's static fix). BENCH_CLICK_ERROR="1-2": every click 1–2 px off the
 *    reference, snapped as in the window (bench-digitiser-tech.c).
 *    Reference: the first session's digitised points of the same videos
 *    (the virtual lab's truth + 0.5 px noise).
 *    Goal ≤ 0.02 clicks per marker-frame.
 * 2. Frame step latency with both views at 1080p and the CPU time of
 *    each stage of a step (bench-digitiser-step.c; needs a display, e.g.
 *    xvfb-run). Goal ≤ 16 ms.
 *
 * usage: bench-digitiser [clicks|latency|all]   (under xvfb-run for part 2)
 */
#include "config.h"

#include "ad-digitiser-geometry.h"
#include "ad-digitiser-model.h"
#include "ad-digitiser-screen.h"
#include "ad-digitiser-still.h"
#include "ad-digitiser-track.h"
#include "ad-step-screen.h"
#include "bench-digitiser.h"
#include "ad-video-view.h"
#include "armdyn-db.h"

#include "armdyn/media.h"

#include <dirent.h>
#include <glib/gstdio.h>
#include <gtk/gtk.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define MAX_MK 16 /* the static trial: all 16 markers of the default protocol */
static int N_MK = 9; /* markers of the trial being digitised */

typedef struct {
  AdDigitiserModel *m;
  GError *error;
} Ctx;

static gboolean on_chunk(const AdDigEdit *edits, gsize n, int reached, gpointer user)
{
  (void)reached;
  Ctx *x = user;
  return ad_digitiser_model_apply(x->m, edits, n, &x->error);
}

static GHashTable *load_ref(AdDb *db, gint64 trial, const gint64 cam[2])
{
  GHashTable *h = g_hash_table_new_full(g_int64_hash, g_int64_equal, g_free, g_free);
  for (int c = 0; c < 2; c++) {
    GArray *pts = ad_points_get(db, trial, cam[c], NULL);
    for (guint i = 0; pts && i < pts->len; i++) {
      AdPoint *p = g_new(AdPoint, 1);
      *p = g_array_index(pts, AdPoint, i);
      gint64 *key = g_new(gint64, 1);
      *key = ((gint64)c * 64 + p->marker_index) * 100000 + p->frame;
      g_hash_table_insert(h, key, p);
    }
    if (pts)
      g_array_unref(pts);
  }
  return h;
}

static const AdPoint *ref_at(GHashTable *h, int c, int k, int f)
{
  gint64 key = ((gint64)c * 64 + k) * 100000 + f;
  return g_hash_table_lookup(h, &key);
}

static gboolean hidden(const AdPoint *r)
{
  return !r || r->occluded || r->source == AD_POINT_PREDICTED;
}

static int per_marker[2][MAX_MK]; /* clicks on long gaps, by camera and marker */
/* The review of positions the tracker offered, by camera and marker. */
static struct {
  int enters, clicks, deletes, carried;
} review[2][MAX_MK];

#define MAX_GAP 10 /* frames of a gap the smoothing stage fills */

/* The visible-marker gap starting at frame f of (c, k): its length. */
static int gap_length(AdDigitiserModel *m, GHashTable *ref, int c, int k, int f, int nf)
{
  int g = f;
  while (g < nf && ad_digitiser_model_get(m, c, k, g)->state == AD_DIG_EMPTY &&
         !hidden(ref_at(ref, c, k, g)))
    g++;
  return g - f;
}

static int first_long_gap(AdDigitiserModel *m, GHashTable *ref, int nf)
{
  for (int f = 0; f < nf; f++)
    for (int c = 0; c < 2; c++)
      for (int k = 0; k < N_MK; k++) {
        gboolean starts = f == 0 || ad_digitiser_model_get(m, c, k, f - 1)->state != AD_DIG_EMPTY ||
                          hidden(ref_at(ref, c, k, f - 1));
        if (starts && gap_length(m, ref, c, k, f, nf) > MAX_GAP)
          return f;
      }
  return -1;
}

/* Enter on the point of (c, k) at frame f: its still run carried
 * (ad-digitiser-still.h). Returns the frames carried. */
static double carry_wall_s, carry_cpu_s; /* time spent in the still runs */

static int carry(AdDigitiserModel *m, AdFrameCache *cache, int off, int c, int k, int f)
{
  gint64 w0 = g_get_monotonic_time();
  clock_t c0 = clock();
  const AdDigCell *cell = ad_digitiser_model_get(m, c, k, f);
  GArray *ed = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
  int n = ad_dig_still_carry(m, cache, off, c, k, f, 1, cell->u_px, cell->v_px, ed, NULL);
  ad_digitiser_model_apply(m, (AdDigEdit *)(void *)ed->data, ed->len, NULL);
  g_array_unref(ed);
  carry_wall_s += (double)(g_get_monotonic_time() - w0) / 1e6;
  carry_cpu_s += (double)(clock() - c0) / CLOCKS_PER_SEC;
  return MAX(n, 0);
}

/* H at frame f: every marker placed there (clicked, tracked, accepted),
 * in both cameras, carried over its still run. */
static void hold(AdDigitiserModel *m, AdFrameCache *const *cache, const int *offs, int f)
{
  for (int c = 0; c < 2; c++)
    for (int k = 0; k < N_MK; k++) {
      guint8 st = ad_digitiser_model_get(m, c, k, f)->state;
      if (st == AD_DIG_MANUAL || st == AD_DIG_TRACKED || st == AD_DIG_PREDICTED)
        review[c][k].carried += carry(m, cache[c], offs[c], c, k, f);
    }
}

/* Some long gap starting at frame f follows a placed point at f − 1. */
static gboolean placed_before(AdDigitiserModel *m, GHashTable *ref, int f, int nf)
{
  for (int c = 0; c < 2; c++)
    for (int k = 0; k < N_MK; k++) {
      guint8 st = ad_digitiser_model_get(m, c, k, f - 1)->state;
      if ((st == AD_DIG_MANUAL || st == AD_DIG_TRACKED || st == AD_DIG_PREDICTED) &&
          ad_digitiser_model_get(m, c, k, f)->state == AD_DIG_EMPTY &&
          gap_length(m, ref, c, k, f, nf) > MAX_GAP)
        return TRUE;
    }
  return FALSE;
}

/* Clicks every visible marker without a position in frame f (where the
 * technician's hand puts it: bench-digitiser-tech.c); with `with_hold`
 * the clicks are followed by H (counted in *holds). */
static void click_gaps(AdDigitiserModel *m, GHashTable *ref, int f, int *clicks,
                       AdFrameCache *const *cache, const int *offs, gboolean with_hold, int *holds)
{
  GArray *ed = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
  for (int c = 0; c < 2; c++)
    for (int k = 0; k < N_MK; k++) {
      const AdPoint *r = ref_at(ref, c, k, f);
      if (ad_digitiser_model_get(m, c, k, f)->state != AD_DIG_EMPTY || hidden(r))
        continue;
      AdDigEdit e = {c, k, f, {AD_DIG_MANUAL, r->u_px, r->v_px}};
      bench_tech_click(m, cache[c], offs[c], c, k, f, r->u_px, r->v_px, &e.cell.u_px,
                       &e.cell.v_px);
      ad_digitiser_model_apply(m, &e, 1, NULL); /* one click after the other */
      g_array_append_val(ed, e);
      (*clicks)++;
      per_marker[c][k]++;
    }
  if (with_hold && ed->len > 0) {
    (*holds)++;
    hold(m, cache, offs, f);
  }
  g_array_unref(ed);
}

static int digitise_trial(AdDb *db, const AdTrial *ref_trial, const AdTrial *trial,
                          const gint64 c1[2], const gint64 c2[2], int n_mk, const char *what);

static int clicks_per_marker_frame(const char *dir, gboolean run)
{
  g_autofree char *path = g_build_filename(dir, "demo.db", NULL);
  GError *error = NULL;
  gint64 t0 = g_get_monotonic_time();
  if (!ad_db_create_demo(path, &error)) {
    fprintf(stderr, "bench-digitiser: demo: %s\n", error->message);
    return 1;
  }
  printf("demo store made in %.1f s\n", (double)(g_get_monotonic_time() - t0) / 1e6);
  if (!run)
    return 0;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &error);
  /* Session 1 (digitised) and session 2 (videos only) of the first patient:
   * trial 0 static (16 markers), trial 1 dynamic (9). */
  GPtrArray *tr1 = ad_trial_list(db, 1, NULL), *tr2 = ad_trial_list(db, 2, NULL);
  GPtrArray *cams1 = ad_camera_list(db, 1, NULL), *cams2 = ad_camera_list(db, 2, NULL);
  gint64 c1[2] = {((AdCamera *)cams1->pdata[0])->id, ((AdCamera *)cams1->pdata[1])->id};
  gint64 c2[2] = {((AdCamera *)cams2->pdata[0])->id, ((AdCamera *)cams2->pdata[1])->id};
  const char *which = g_getenv("BENCH_TRIAL"); /* static, dynamic; unset: both */
  int rc = 0;
  if (!which || strcmp(which, "static") == 0)
    rc = digitise_trial(db, tr1->pdata[0], tr2->pdata[0], c1, c2, MAX_MK, "static");
  if (rc == 0 && (!which || strcmp(which, "dynamic") == 0))
    rc = digitise_trial(db, tr1->pdata[1], tr2->pdata[1], c1, c2, 9, "dynamic");
  g_ptr_array_unref(tr1);
  g_ptr_array_unref(tr2);
  g_ptr_array_unref(cams1);
  g_ptr_array_unref(cams2);
  ad_db_close(db);
  return rc;
}

static int digitise_trial(AdDb *db, const AdTrial *ref_trial, const AdTrial *trial,
                          const gint64 c1[2], const gint64 c2[2], int n_mk, const char *what)
{
  GError *error = NULL;
  N_MK = n_mk;
  memset(per_marker, 0, sizeof per_marker);
  memset(review, 0, sizeof review);
  carry_wall_s = carry_cpu_s = 0;
  GHashTable *ref = load_ref(db, ref_trial->id, c1);
  /* UA1 … HA3 are store indices 0 … 8 of the default protocol, SHO … MC5 9 … 15. */
  static const char *const labels[MAX_MK] = {"UA1", "UA2", "UA3", "FA1", "FA2", "FA3",
                                             "HA1", "HA2", "HA3", "SHO", "ELL", "ELM",
                                             "WRR", "WRU", "MC2", "MC5"};
  int index[MAX_MK];
  for (int k = 0; k < N_MK; k++)
    index[k] = k;
  gboolean clusters = g_getenv("BENCH_NO_CLUSTERS") == NULL;
  int nf = trial->frame_count;
  AdDigitiserModel *m = ad_digitiser_model_new(db, trial->id, c2, N_MK, index, nf, &error);
  const char *paths[2];
  int offs[2];
  for (int c = 0; c < 2; c++) {
    const AdTrialVideo *v = &g_array_index(trial->videos, AdTrialVideo, c);
    paths[c] = v->video_path;
    offs[c] = v->sync_offset_frames;
  }
  /* The cameras as calibrated in session 1 (same cameras, same videos). */
  AdDltCamera dlt[2];
  gboolean stereo = g_getenv("BENCH_MONO") == NULL && ad_dig_load_cameras(db, c1, dlt, NULL);
  gboolean still = g_getenv("BENCH_NO_STILL") == NULL;
  /* H, and T from a point a gap follows (README); the gaps technician
   * clicks at each gap of a dynamic trial instead. */
  gboolean gaps_tech = g_strcmp0(g_getenv("BENCH_TECHNICIAN"), "gaps") == 0 || !still;
  gboolean hold_keys = still && (!gaps_tech || strcmp(what, "static") == 0);
  bench_tech_init();
  AdFrameCache *cache[2] = {NULL, NULL};
  for (int c = 0; c < 2; c++) {
    AdFrameCacheOptions co = ad_frame_cache_default_options();
    AdError aerr;
    if (ad_frame_cache_open(paths[c], &co, &cache[c], &aerr) != AD_OK) {
      fprintf(stderr, "bench-digitiser: %s: %s\n", paths[c], aerr.message);
      return 1;
    }
  }
  printf("Enter carries a still run: %s\n", still ? "yes" : "no (BENCH_NO_STILL)");
  printf("tracking with %s\n", stereo ? "stereo (both cameras calibrated)" : "each camera alone");
  if (stereo) {
    AdDigTrackJob *probe = ad_dig_track_job_new(m, paths, offs, 0, 1, NULL);
    printf("cameras stepped %s\n", probe->pair ? "together (pair stepper; ARMDYN_DIG_PAIR)"
                                               : "one after the other (ARMDYN_DIG_PAIR=0)");
    ad_dig_track_job_free(probe);
  }
  printf("technician: %s\n", hold_keys ? "H and T from accepted points (default)"
                                       : "clicks at each gap (BENCH_TECHNICIAN=gaps)");
  bench_tech_describe();
  bench_why_reset();
  if (stereo) {
    AdDigTrackJob *probe = ad_dig_track_job_new(m, paths, offs, 0, 1, NULL);
    printf("offered at a stop: %s\n", probe->offers ? "the cluster's / fitted position (default)"
                                                     : "the tracker's (ARMDYN_DIG_OFFER=0)");
    ad_dig_track_job_free(probe);
  }
  printf("review clicks (camera, marker, frame: why the tracker stopped or was unsure; "
         "what was offered, its distance to the reference):\n");
  int clicks = 0, enters = 0, holds = 0, deletes = 0, runs = 0;
  double err2 = 0;
  int n_err = 0, n_off = 0;
  int frame = 0, gaps = 0;
  gint64 busy = 0;
  /* Frame 1: every visible marker clicked in both views. */
  click_gaps(m, ref, 0, &clicks, cache, offs, hold_keys, &holds);
  for (;;) {
    Ctx x = {m, NULL};
    gint64 a = g_get_monotonic_time();
    ad_digitiser_model_begin_step(m);
    AdDigTrackJob *job = ad_dig_track_job_new(m, paths, offs, frame, 1, NULL);
    if (clusters)
      ad_dig_track_job_set_markers(job, labels, NULL);
    if (stereo)
      ad_dig_track_job_set_cameras(job, dlt);
    job->offer_func = bench_why_offer;
    runs++;
    if (g_getenv("BENCH_DEBUG"))
      fprintf(stderr, "RUN from frame %d\n", frame + 1);
    if (ad_dig_track_run_sync(job, on_chunk, &x, NULL, &error) < 0) {
      fprintf(stderr, "bench-digitiser: tracking: %s\n", error->message);
      return 1;
    }
    ad_digitiser_model_end_step(m);
    busy += g_get_monotonic_time() - a;
    /* Review (U from one to the next): Enter when the position is right,
     * else a click; Delete where the arm hides the marker. Enter also
     * carries the marker's still run (ad-digitiser-still.h) unless
     * BENCH_NO_STILL is set; each edit is applied at once, so a frame the
     * run carried is not reviewed again. */
    int held = -1;
    for (int f = 0; f < nf; f++)
      for (int c = 0; c < 2; c++)
        for (int k = 0; k < N_MK; k++) {
          const AdDigCell *cell = ad_digitiser_model_get(m, c, k, f);
          if (cell->state != AD_DIG_UNCERTAIN)
            continue;
          const AdPoint *r = ref_at(ref, c, k, f);
          GArray *ed = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
          AdDigEdit e = {c, k, f, {AD_DIG_EMPTY, NAN, NAN}};
          double du = cell->u_px - (r ? r->u_px : 0), dv = cell->v_px - (r ? r->v_px : 0);
          if (hidden(r)) {
            deletes++;
            review[c][k].deletes++;
          } else if (hypot(du, dv) < 1.5) {
            e.cell = (AdDigCell){AD_DIG_TRACKED, cell->u_px, cell->v_px};
            enters++;
            review[c][k].enters++;
          } else {
            e.cell = (AdDigCell){AD_DIG_MANUAL, r->u_px, r->v_px};
            bench_tech_click(m, cache[c], offs[c], c, k, f, r->u_px, r->v_px, &e.cell.u_px,
                             &e.cell.v_px);
            clicks++;
            review[c][k].clicks++;
            bench_why_click(c, k, f, r->u_px, r->v_px, labels);
          }
          if (g_getenv("BENCH_DEBUG")) /* each review: camera, slot, frame, distance, what */
            fprintf(stderr, "REVIEW c%d k%d f%d %.2f px -> %s\n", c, k, f + 1, hypot(du, dv),
                    e.cell.state == AD_DIG_MANUAL    ? "click"
                    : e.cell.state == AD_DIG_TRACKED ? "enter"
                                                     : "delete");
          g_array_append_val(ed, e);
          ad_digitiser_model_apply(m, (AdDigEdit *)(void *)ed->data, ed->len, NULL);
          g_array_unref(ed);
          /* Enter carries what it accepted; after a click, H (once a
           * frame) carries every marker placed in the frame. */
          if (still && e.cell.state == AD_DIG_TRACKED)
            review[c][k].carried += carry(m, cache[c], offs[c], c, k, f);
          if (hold_keys && e.cell.state == AD_DIG_MANUAL) {
            holds += held != f;
            held = f;
            hold(m, cache, offs, f);
          }
        }
    /* The first frame that starts a gap longer than the smoothing fills
     * while the marker is visible: clicked there, then tracked on. */
    int next = first_long_gap(m, ref, nf);
    if (next < 0)
      break;
    /* A gap right after a point (a still run carried up to it, a position
     * accepted): T from that point first, a click only if that fails. */
    if (hold_keys && next > 0 && next - 1 != frame && placed_before(m, ref, next, nf)) {
      frame = next - 1;
      continue;
    }
    click_gaps(m, ref, next, &clicks, cache, offs, hold_keys, &holds);
    frame = next;
  }
  for (int c = 0; c < 2; c++)
    for (int k = 0; k < N_MK; k++)
      for (int f = 0; f < nf; f++)
        gaps += ad_digitiser_model_get(m, c, k, f)->state == AD_DIG_EMPTY &&
                !hidden(ref_at(ref, c, k, f));
  for (int c = 0; c < 2; c++)
    for (int k = 0; k < N_MK; k++)
      for (int f = 0; f < nf; f++) {
        const AdDigCell *cell = ad_digitiser_model_get(m, c, k, f);
        const AdPoint *r = ref_at(ref, c, k, f);
        if (cell->state == AD_DIG_TRACKED && !hidden(r)) {
          double d2 = pow(cell->u_px - r->u_px, 2) + pow(cell->v_px - r->v_px, 2);
          err2 += d2;
          n_err++;
          n_off += d2 > 9.0;
          if (d2 > 9.0)
            printf("  %.1f px off: camera %d %s frame %d\n", sqrt(d2), c + 1, labels[k], f + 1);
        }
      }
  int mf = N_MK * nf;
  printf("demo %s trial (%s): %d markers x %d frames = %d marker-frames (both views)\n", what,
         clusters ? "rigid clusters" : "no clusters", N_MK, nf, mf);
  printf("clicks %d (%.4f per marker-frame, goal <= 0.02), Enter %d, H %d, Delete %d, "
         "tracking runs %d\n",
         clicks, (double)clicks / mf, enters, holds, deletes, runs);
  printf("visible marker-frames left as short gaps (<= %d frames, filled by smoothing): %d\n",
         MAX_GAP, gaps);
  printf("clicks at long gaps by marker (camera 1 / camera 2):");
  for (int k = 0; k < N_MK; k++)
    printf(" %d/%d", per_marker[0][k], per_marker[1][k]);
  printf("\n");
  printf("review by marker (camera: Enter/click/Delete/carried frames):\n");
  for (int k = 0; k < N_MK; k++)
    printf("  %s  cam 1: %d/%d/%d/%d  cam 2: %d/%d/%d/%d  long-gap clicks %d/%d\n", labels[k],
           review[0][k].enters, review[0][k].clicks, review[0][k].deletes, review[0][k].carried,
           review[1][k].enters, review[1][k].clicks, review[1][k].deletes, review[1][k].carried,
           per_marker[0][k], per_marker[1][k]);
  printf("still runs (H, Enter): %.2f s wall, %.2f s CPU of this process, stores included\n",
         carry_wall_s, carry_cpu_s);
  printf("tracked points %d, RMS distance to the reference %.2f px, %d more than 3 px off; "
         "tracking time %.1f s\n",
         n_err, n_err ? sqrt(err2 / n_err) : 0.0, n_off, (double)busy / 1e6);
  ad_digitiser_model_free(m);
  for (int c = 0; c < 2; c++)
    ad_frame_cache_free(cache[c]);
  g_hash_table_unref(ref);
  return 0;
}

int main(int argc, char **argv)
{
  const char *what = argc > 1 ? argv[1] : "all";
  g_autofree char *dir = g_dir_make_tmp("bench-digitiser-XXXXXX", NULL);
  /* latency alone: the step part makes the demo store it needs */
  int rc = strcmp(what, "latency") == 0 ? 0 : clicks_per_marker_frame(dir, TRUE);
  if (rc == 0 && strcmp(what, "clicks") != 0)
    rc = bench_digitiser_step(dir);
  printf("(files in %s)\n", dir);
  return rc;
}
