/* bench-digitiser.c — figures of the digitiser (issue 12), not a test.
 *
 * 1. Clicks per marker-frame to digitise the demo store's static trial
 *    (16 markers) and dynamic trial (second session: videos only, 9
 *    markers × 240 frames) with tracking (BENCH_TRIAL=static|dynamic: one
 *    of them; BENCH_NO_CLUSTERS=1: without the rigid clusters):
 *    a simulated technician clicks every marker in both views of frame 1,
 *    tracks forward (T), and at the first frame where a marker stopped
 *    accepts the position to review (Enter) when it is within 1.5 px of
 *    the reference, clicks the reference otherwise, marks it occluded (O)
 *    where the reference says the arm hides it, and tracks on; until every
 *    marker-frame is settled. Reference: the first session's digitised
 *    points of the same videos (the virtual lab's truth + 0.5 px noise).
 *    Goal ≤ 0.02 clicks per marker-frame.
 * 2. Frame step latency with both views at 1080p (needs a display, e.g.
 *    xvfb-run): two 1920 × 1080 H.264 videos are written, added as a trial,
 *    opened in the Digitiser screen; → is pressed frame by frame and the
 *    time until both views have drawn the new frame is measured. Goal
 *    ≤ 16 ms.
 *
 * usage: bench-digitiser [clicks|latency|all]   (under xvfb-run for part 2)
 */
#include "config.h"

#include "ad-digitiser-geometry.h"
#include "ad-digitiser-model.h"
#include "ad-digitiser-screen.h"
#include "ad-digitiser-track.h"
#include "ad-step-screen.h"
#include "ad-video-view.h"
#include "armdyn-db.h"

#include "armdyn/media.h"

#include <glib/gstdio.h>
#include <gtk/gtk.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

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

/* Clicks every visible marker without a position in frame f. */
static void click_gaps(AdDigitiserModel *m, GHashTable *ref, int f, int nf, int *clicks)
{
  (void)nf;
  GArray *ed = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
  for (int c = 0; c < 2; c++)
    for (int k = 0; k < N_MK; k++) {
      const AdPoint *r = ref_at(ref, c, k, f);
      if (ad_digitiser_model_get(m, c, k, f)->state != AD_DIG_EMPTY || hidden(r))
        continue;
      AdDigEdit e = {c, k, f, {AD_DIG_MANUAL, r->u_px, r->v_px}};
      g_array_append_val(ed, e);
      (*clicks)++;
      per_marker[c][k]++;
    }
  ad_digitiser_model_apply(m, (AdDigEdit *)(void *)ed->data, ed->len, NULL);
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
  printf("tracking with %s\n", stereo ? "stereo (both cameras calibrated)" : "each camera alone");
  int clicks = 0, enters = 0, deletes = 0, runs = 0;
  double err2 = 0;
  int n_err = 0, n_off = 0;
  int frame = 0, gaps = 0;
  gint64 busy = 0;
  /* Frame 1: every visible marker clicked in both views. */
  click_gaps(m, ref, 0, nf, &clicks);
  for (;;) {
    Ctx x = {m, NULL};
    gint64 a = g_get_monotonic_time();
    ad_digitiser_model_begin_step(m);
    AdDigTrackJob *job = ad_dig_track_job_new(m, paths, offs, frame, 1, NULL);
    if (clusters)
      ad_dig_track_job_set_markers(job, labels);
    if (stereo)
      ad_dig_track_job_set_cameras(job, dlt);
    runs++;
    if (ad_dig_track_run_sync(job, on_chunk, &x, NULL, &error) < 0) {
      fprintf(stderr, "bench-digitiser: tracking: %s\n", error->message);
      return 1;
    }
    ad_digitiser_model_end_step(m);
    busy += g_get_monotonic_time() - a;
    /* Review (U from one to the next): Enter when the position is right,
     * else a click; Delete where the arm hides the marker. */
    GArray *ed = g_array_new(FALSE, FALSE, sizeof(AdDigEdit));
    for (int f = 0; f < nf; f++)
      for (int c = 0; c < 2; c++)
        for (int k = 0; k < N_MK; k++) {
          const AdDigCell *cell = ad_digitiser_model_get(m, c, k, f);
          if (cell->state != AD_DIG_UNCERTAIN)
            continue;
          const AdPoint *r = ref_at(ref, c, k, f);
          AdDigEdit e = {c, k, f, {AD_DIG_EMPTY, NAN, NAN}};
          if (hidden(r)) {
            deletes++;
          } else if (hypot(cell->u_px - r->u_px, cell->v_px - r->v_px) < 1.5) {
            e.cell = (AdDigCell){AD_DIG_TRACKED, cell->u_px, cell->v_px};
            enters++;
          } else {
            e.cell = (AdDigCell){AD_DIG_MANUAL, r->u_px, r->v_px};
            clicks++;
          }
          g_array_append_val(ed, e);
        }
    ad_digitiser_model_apply(m, (AdDigEdit *)(void *)ed->data, ed->len, NULL);
    g_array_unref(ed);
    /* The first frame that starts a gap longer than the smoothing fills
     * while the marker is visible: clicked there, then tracked on. */
    int next = first_long_gap(m, ref, nf);
    if (next < 0)
      break;
    click_gaps(m, ref, next, nf, &clicks);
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
        }
      }
  int mf = N_MK * nf;
  printf("demo %s trial (%s): %d markers x %d frames = %d marker-frames (both views)\n", what,
         clusters ? "rigid clusters" : "no clusters", N_MK, nf, mf);
  printf("clicks %d (%.4f per marker-frame, goal <= 0.02), Enter %d, Delete %d, tracking runs %d\n",
         clicks, (double)clicks / mf, enters, deletes, runs);
  printf("visible marker-frames left as short gaps (<= %d frames, filled by smoothing): %d\n",
         MAX_GAP, gaps);
  printf("clicks at long gaps by marker (camera 1 / camera 2):");
  for (int k = 0; k < N_MK; k++)
    printf(" %d/%d", per_marker[0][k], per_marker[1][k]);
  printf("\n");
  printf("tracked points %d, RMS distance to the reference %.2f px, %d more than 3 px off; "
         "tracking time %.1f s\n",
         n_err, n_err ? sqrt(err2 / n_err) : 0.0, n_off, (double)busy / 1e6);
  ad_digitiser_model_free(m);
  g_hash_table_unref(ref);
  return 0;
}

/* ---------------------------------------------------- 1080p step latency */

static gboolean write_video(const char *path, int n, int phase)
{
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.rate_hz = 60;
  AdVideoWriter *w = NULL;
  AdError err;
  if (ad_video_writer_open(path, 1920, 1080, &o, &w, &err) != AD_OK) {
    fprintf(stderr, "bench-digitiser: %s\n", err.message);
    return FALSE;
  }
  AdImageRGB *img = ad_image_rgb_new(1920, 1080, 0);
  for (int f = 0; f < n; f++) {
    for (int j = 0; j < 1080; j++)
      for (int i = 0; i < 1920; i++) {
        unsigned char *p = &img->pixels[((size_t)j * 1920 + (size_t)i) * 3];
        p[0] = (unsigned char)((i + 3 * f + phase) & 0xff);
        p[1] = (unsigned char)((j * 2 + f) & 0xff);
        p[2] = (unsigned char)(((i ^ j) + phase) & 0xff);
      }
    ad_video_writer_add_rgb(w, img, &err);
  }
  ad_video_writer_close(w, &err);
  ad_video_writer_free(w);
  ad_image_rgb_free(img);
  return TRUE;
}

static int shown_count;
static void on_shown(AdVideoView *v, gpointer data)
{
  (void)v;
  (void)data;
  shown_count++;
}

static int cmp_double(const void *a, const void *b)
{
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Runs the main loop for `seconds` (frames read ahead meanwhile). */
static void spin_for(double seconds)
{
  gint64 end = g_get_monotonic_time() + (gint64)(seconds * 1e6);
  while (g_get_monotonic_time() < end)
    if (!g_main_context_iteration(NULL, FALSE))
      g_usleep(1000);
}

static int step_latency(const char *dir)
{
  if (!gtk_init_check(NULL, NULL)) {
    printf("frame step latency: skipped (no display; run under xvfb-run)\n");
    return 0;
  }
  const int n = 90;
  g_autofree char *v1 = g_build_filename(dir, "hd1.mp4", NULL);
  g_autofree char *v2 = g_build_filename(dir, "hd2.mp4", NULL);
  if (!write_video(v1, n, 0) || !write_video(v2, n, 77))
    return 1;
  g_autofree char *path = g_build_filename(dir, "demo.db", NULL);
  GError *error = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &error);
  GPtrArray *cams = ad_camera_list(db, 2, NULL);
  AdMarkerProtocol *p = ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, NULL);
  AdTrial *t = ad_trial_new();
  t->session_id = 2;
  t->kind = AD_TRIAL_STATIC;
  t->label = g_strdup("1080p");
  t->protocol_id = p->id;
  t->frame_rate_hz = 60;
  t->frame_count = n;
  ad_trial_add_video(t, ((AdCamera *)cams->pdata[0])->id, v1, NULL, 0);
  ad_trial_add_video(t, ((AdCamera *)cams->pdata[1])->id, v2, NULL, 0);
  gint64 id = ad_trial_add(db, t, &error);
  GtkWidget *win = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  gtk_window_set_default_size(GTK_WINDOW(win), 1600, 1000);
  GtkWidget *screen = ad_digitiser_screen_new(AD_TRIAL_STATIC);
  gtk_container_add(GTK_CONTAINER(win), screen);
  gtk_widget_show_all(win);
  if (!ad_step_screen_load(AD_STEP_SCREEN(screen), db, 2, &error) ||
      !ad_digitiser_screen_open_trial(AD_DIGITISER_SCREEN(screen), id, &error)) {
    fprintf(stderr, "bench-digitiser: %s\n", error->message);
    return 1;
  }
  for (int c = 0; c < 2; c++)
    g_signal_connect(ad_digitiser_screen_get_view(AD_DIGITISER_SCREEN(screen), c), "frame-shown",
                     G_CALLBACK(on_shown), NULL);
  gint64 end = g_get_monotonic_time() + 3 * G_USEC_PER_SEC;
  while (g_get_monotonic_time() < end)
    g_main_context_iteration(NULL, FALSE);
  static const int pace_ms[] = {100, 16}; /* a key press at a time; a held key's repeat */
  double *ms = g_new(double, (gsize)n);
  for (gsize pi = 0; pi < G_N_ELEMENTS(pace_ms); pi++) {
    ad_digitiser_screen_set_frame(AD_DIGITISER_SCREEN(screen), 0);
    spin_for(1.0);
    int m = 0, served = 0;
    double sync_ms = 0;
    struct timespec cpu0, cpu1;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu0);
    for (int f = 1; f < n; f++) {
      shown_count = 0;
      gint64 a = g_get_monotonic_time();
      ad_digitiser_screen_set_frame(AD_DIGITISER_SCREEN(screen), f);
      sync_ms += (double)(g_get_monotonic_time() - a) / 1000.0;
      served += shown_count == 2; /* both views had it read ahead: shown at once */
      while (shown_count < 2 && g_get_monotonic_time() - a < 2 * G_USEC_PER_SEC)
        g_main_context_iteration(NULL, TRUE);
      /* and the redraw of the window with the new frame */
      while (gtk_events_pending())
        gtk_main_iteration_do(FALSE);
      ms[m++] = (double)(g_get_monotonic_time() - a) / 1000.0;
      spin_for(pace_ms[pi] / 1000.0);
    }
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu1);
    double cpu_ms = ((double)(cpu1.tv_sec - cpu0.tv_sec) * 1e3 +
                     (double)(cpu1.tv_nsec - cpu0.tv_nsec) / 1e6) / m;
    qsort(ms, (size_t)m, sizeof *ms, cmp_double);
    printf("frame step latency, 1920x1080, both views, a step every %d ms (%d steps): median "
           "%.1f ms, 90th %.1f ms, max %.1f ms (goal <= 16 ms); CPU %.1f ms per step\n",
           pace_ms[pi], m, ms[m / 2], ms[(m * 9) / 10], ms[m - 1], cpu_ms);
    printf("  of which the screen's own work on the main thread (overlays, list, timeline): "
           "%.1f ms per step; steps both views showed from their read-ahead at once: %d of %d\n",
           sync_ms / m, served, m);
  }
  g_autofree char *load = NULL;
  if (g_file_get_contents("/proc/loadavg", &load, NULL, NULL))
    printf("load average (1, 5, 15 min) after the run: %.14s\n", load);
  g_free(ms);
  gtk_widget_destroy(win);
  ad_trial_free(t);
  ad_marker_protocol_free(p);
  g_ptr_array_unref(cams);
  ad_db_close(db);
  return 0;
}

int main(int argc, char **argv)
{
  const char *what = argc > 1 ? argv[1] : "all";
  g_autofree char *dir = g_dir_make_tmp("bench-digitiser-XXXXXX", NULL);
  int rc = clicks_per_marker_frame(dir, strcmp(what, "latency") != 0);
  if (rc == 0 && strcmp(what, "clicks") != 0)
    rc = step_latency(dir);
  printf("(files in %s)\n", dir);
  return rc;
}
