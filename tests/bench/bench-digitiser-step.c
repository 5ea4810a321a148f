/* bench-digitiser-step.c — part 2 of bench-digitiser (issue 12): the frame
 * step with both views at 1080p, and where its time goes. Not a test.
 *
 * Two 1920 × 1080 H.264 videos are written (GOP 60, 2 B-frames), added as
 * a trial of the demo store, opened in the Digitiser screen of a 1600 ×
 * 1000 window; the screen is stepped frame by frame at two paces (a key
 * press every 100 ms, a held key's repeat every 16 ms), then jumps to
 * every frame in a scattered order (random access), once the intra
 * proxies are made (ARMDYN_VIDEO_PROXY=0: without them). A step's latency runs
 * from ad_digitiser_screen_set_frame() until the window has painted both
 * new frames and the X server has processed the painting (an XSync round
 * trip after the frame clock's after-paint). Beside the wall time, CPU
 * time is given per stage, so that the figures do not just follow the
 * machine's load:
 *   screen   the screen's own work in set_frame (overlays, marker list,
 *            timeline strips, review line), main thread
 *   layout   the frame clock's layout phase (size negotiation)
 *   views    both video views' draw handlers (cairo paint of the frames)
 *   timeline the timeline's draw, list the marker list's draw
 *   paint    the rest of the paint phase (other widgets, the flush to X)
 *            (frame clock phases: "update" → "layout" → "paint", whose
 *            handlers here run after GTK's own)
 *   main     all of the main thread's CPU in the step
 *   workers  the process's other threads (decode, convert, read-ahead)
 *   X        the X server's CPU (Xvfb), read from /proc
 * A step's wall time is also split: until both views had shown their
 * frame (read and converted in the workers), until the window painted
 * them (before the XSync), and the rest (the X server).
 * BENCH_STEP_DIR=DIR: keep the videos (and the demo store) there and
 * reuse them on the next run; BENCH_STEP_PACES=0: the random jumps only.
 * After the random jumps, the two paces again through the proxies. */
#include "config.h"

#include "ad-digitiser-private.h"
#include "ad-step-screen.h"
#include "bench-digitiser.h"
#include "armdyn-db.h"

#include "armdyn/media.h"

#include <dirent.h>
#include <glib/gstdio.h>
#include <gtk/gtk.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

enum { ST_SCREEN, ST_LAYOUT, ST_VIEWS, ST_TIMELINE, ST_LIST, ST_PAINT, ST_MAIN, ST_WORKERS, ST_X,
       N_ST };
static const char *const st_name[N_ST] = {"screen", "layout", "views", "timeline", "list",
                                          "paint",  "main",   "workers", "X"};

static double thread_ms(void)
{
  struct timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return (double)t.tv_sec * 1e3 + (double)t.tv_nsec / 1e6;
}

static double process_ms(void)
{
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec * 1e3 + (double)t.tv_nsec / 1e6;
}

#define GOP 60 /* frames from one key frame to the next in the videos written */

typedef struct {
  double v[N_ST];
} StepCpu;

static double acc[N_ST];    /* this step's CPU per stage, ms */
static double mark_draw[3]; /* a draw handler's start */
static double mark_layout, mark_paint;
static int shown_count, painted_after_shown;
static gint64 wall_cycle; /* the frame clock's first cycle after both frames came */
static gint64 wall_shown; /* both views had their frame (the second frame-shown) */

static gboolean on_draw_before(GtkWidget *w, cairo_t *cr, gpointer which)
{
  (void)w;
  (void)cr;
  mark_draw[GPOINTER_TO_INT(which)] = thread_ms();
  return FALSE;
}

static gboolean on_draw_after(GtkWidget *w, cairo_t *cr, gpointer which)
{
  (void)w;
  (void)cr;
  int i = GPOINTER_TO_INT(which);
  acc[i == 0 ? ST_VIEWS : i == 1 ? ST_TIMELINE : ST_LIST] += thread_ms() - mark_draw[i];
  return FALSE;
}

/* The frame clock's handlers run after GTK's own (connected when the window
 * was realised): "before-paint" (emitted on every cycle) marks the start of
 * the update and layout phases, "layout" (when asked for) their end and the
 * paint's start, "paint" the paint's end. */
static void on_before_paint(GdkFrameClock *c, gpointer d)
{
  (void)c;
  (void)d;
  mark_layout = thread_ms();
  if (shown_count >= 2 && wall_cycle == 0)
    wall_cycle = g_get_monotonic_time();
}

static void on_layout(GdkFrameClock *c, gpointer d)
{
  (void)c;
  (void)d;
  mark_paint = thread_ms();
  if (mark_layout > 0)
    acc[ST_LAYOUT] += mark_paint - mark_layout;
  mark_layout = 0;
}

static void on_paint(GdkFrameClock *c, gpointer d)
{
  (void)c;
  (void)d;
  if (mark_paint > 0)
    acc[ST_PAINT] += thread_ms() - mark_paint;
  else if (mark_layout > 0)
    acc[ST_PAINT] += thread_ms() - mark_layout;
  mark_paint = mark_layout = 0;
  if (shown_count >= 2 && wall_cycle > 0)
    painted_after_shown = 1;
}

static void on_shown(AdVideoView *v, gint64 index, gpointer data)
{
  (void)v;
  (void)index;
  (void)data;
  if (++shown_count == 2)
    wall_shown = g_get_monotonic_time();
}

static gboolean wake(gpointer data)
{
  (void)data;
  return G_SOURCE_CONTINUE;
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

/* The median and the worst of column s of per[m][N_ST]. */
static void median_max(const StepCpu *per, int m, int s, double *med, double *max)
{
  double *v = g_new(double, (gsize)m);
  for (int i = 0; i < m; i++)
    v[i] = per[i].v[s];
  qsort(v, (size_t)m, sizeof *v, cmp_double);
  *med = v[m / 2];
  *max = v[m - 1];
  g_free(v);
}

typedef struct {
  double wall_ms, wait_ms; /* until painted and processed; until the clock's first cycle */
  double shown_ms, paint_ms; /* until both frames were shown; until painted (before the XSync) */
  int served;              /* both views had the frame: shown at once */
  StepCpu cpu;
} Step;

/* Shows frame f and measures it (see the top of the file). */
static Step measure_step(AdDigitiserScreen *screen, GdkDisplay *display, int f, long xpid)
{
  Step st = {0};
  memset(acc, 0, sizeof acc);
  shown_count = 0;
  painted_after_shown = 0;
  wall_cycle = wall_shown = 0;
  double main0 = thread_ms(), proc0 = process_ms(), x0 = bench_pid_cpu_ms(xpid);
  gint64 a = g_get_monotonic_time();
  ad_digitiser_screen_set_frame(screen, f);
  acc[ST_SCREEN] = thread_ms() - main0;
  st.served = shown_count == 2;
  guint guard = g_timeout_add(2000, wake, NULL); /* the loop wakes up even if nothing comes */
  while (!painted_after_shown && g_get_monotonic_time() - a < 5 * G_USEC_PER_SEC)
    g_main_context_iteration(NULL, TRUE);
  g_source_remove(guard);
  st.paint_ms = (double)(g_get_monotonic_time() - a) / 1000.0;
  gdk_display_sync(display);
  st.wall_ms = (double)(g_get_monotonic_time() - a) / 1000.0;
  acc[ST_MAIN] = thread_ms() - main0;
  acc[ST_WORKERS] = process_ms() - proc0 - acc[ST_MAIN];
  acc[ST_X] = bench_pid_cpu_ms(xpid) - x0;
  acc[ST_PAINT] -= acc[ST_VIEWS] + acc[ST_TIMELINE] + acc[ST_LIST];
  st.wait_ms = wall_cycle > 0 ? (double)(wall_cycle - a) / 1000.0 : 0;
  st.shown_ms = wall_shown > 0 ? (double)(wall_shown - a) / 1000.0 : 0;
  memcpy(st.cpu.v, acc, sizeof acc);
  return st;
}

/* Median, 90th and worst of the m steps' wall time; CPU per stage. */
static void report(const Step *steps, int m, gboolean xfound)
{
  double *ms = g_new(double, (gsize)m), *wait = g_new(double, (gsize)m);
  double *shown = g_new(double, (gsize)m), *paint = g_new(double, (gsize)m);
  StepCpu *per = g_new(StepCpu, (gsize)m);
  double xsum = 0;
  for (int i = 0; i < m; i++) {
    ms[i] = steps[i].wall_ms;
    wait[i] = steps[i].wait_ms;
    shown[i] = steps[i].shown_ms;
    paint[i] = steps[i].paint_ms;
    per[i] = steps[i].cpu;
    xsum += per[i].v[ST_X];
  }
  qsort(ms, (size_t)m, sizeof *ms, cmp_double);
  qsort(wait, (size_t)m, sizeof *wait, cmp_double);
  qsort(shown, (size_t)m, sizeof *shown, cmp_double);
  qsort(paint, (size_t)m, sizeof *paint, cmp_double);
  printf("  wall: median %.1f ms, 90th %.1f ms, max %.1f ms; of which the wait for the frame "
         "clock's first cycle with both frames: median %.1f, 90th %.1f, max %.1f ms\n",
         ms[m / 2], ms[(m * 9) / 10], ms[m - 1], wait[m / 2], wait[(m * 9) / 10], wait[m - 1]);
  printf("  until both frames were shown (read, converted): median %.1f, 90th %.1f, max %.1f ms; "
         "until painted (before the XSync): median %.1f, 90th %.1f, max %.1f ms\n",
         shown[m / 2], shown[(m * 9) / 10], shown[m - 1], paint[m / 2], paint[(m * 9) / 10],
         paint[m - 1]);
  printf("  CPU per step, ms, median / worst:");
  for (int s = 0; s < N_ST; s++) {
    double med, max;
    median_max(per, m, s, &med, &max);
    printf("%s %s %.2f / %.2f", s ? "," : "", st_name[s], med, max);
  }
  printf("\n");
  double me, mx, we, wx;
  median_max(per, m, ST_MAIN, &me, &mx);
  median_max(per, m, ST_WORKERS, &we, &wx);
  printf("  main thread CPU: median %.2f ms, worst %.2f ms; X server %.2f ms per step on "
         "average%s; workers median %.1f ms, worst %.1f ms\n",
         me, mx, xsum / m, xfound ? "" : " (not found: not counted)", we, wx);
  g_free(per);
  g_free(ms);
  g_free(wait);
  g_free(shown);
  g_free(paint);
}

static void run_pace(AdDigitiserScreen *screen, GdkDisplay *display, int n, int pace_ms,
                     long xpid, gboolean proxied)
{
  ad_digitiser_screen_set_frame(screen, 0);
  spin_for(1.0);
  Step *steps = g_new0(Step, (gsize)n);
  int m = 0, served = 0;
  for (int f = 1; f < n; f++) {
    steps[m] = measure_step(screen, display, f, xpid);
    served += steps[m++].served;
    spin_for(pace_ms / 1000.0);
  }
  printf("frame step, 1920x1080, both views, a step every %d ms%s (%d steps; goal <= 16 ms); "
         "shown at once from the read-ahead: %d of %d\n",
         pace_ms, proxied ? " through the intra proxies" : "", m, served, m);
  report(steps, m, xpid > 0);
  g_free(steps);
}

/* Random access: every frame once, in an order where each is far from the
 * one before (so not read ahead), a jump every 300 ms; by the frame's
 * position in its group of pictures (GOP frames from the key frame). */
static void run_random(AdDigitiserScreen *screen, GdkDisplay *display, int n, int gop,
                       long xpid, const char *what)
{
  Step *steps = g_new0(Step, (gsize)n);
  int m = 0, served = 0;
  enum { N_BUCKETS = 4 };
  double worst[N_BUCKETS] = {0}, worst_cpu = 0;
  for (int i = 0; i < n; i++) {
    int f = (int)(((long)i * 37 + 11) % n); /* 37 is prime to n = 90: a permutation */
    Step st = measure_step(screen, display, f, xpid);
    served += st.served;
    int b = (f % gop) * N_BUCKETS / gop;
    worst[b] = MAX(worst[b], st.wall_ms);
    worst_cpu = MAX(worst_cpu, st.cpu.v[ST_MAIN] + st.cpu.v[ST_WORKERS]);
    steps[m++] = st;
    spin_for(0.3);
  }
  printf("random access, 1920x1080, both views, %s (%d jumps, GOP %d; goal <= 50 ms); shown "
         "at once: %d of %d\n",
         what, m, gop, served, m);
  report(steps, m, xpid > 0);
  printf("  worst wall by position in the GOP:");
  for (int b = 0; b < N_BUCKETS; b++)
    printf(" %d-%d: %.1f ms", b * gop / N_BUCKETS, (b + 1) * gop / N_BUCKETS - 1, worst[b]);
  printf("; worst CPU of the process (main + workers) %.1f ms\n", worst_cpu);
  g_free(steps);
}

int bench_digitiser_step(const char *dir)
{
  if (!gtk_init_check(NULL, NULL)) {
    printf("frame step latency: skipped (no display; run under xvfb-run)\n");
    return 0;
  }
  const int n = 90;
  const char *keep = g_getenv("BENCH_STEP_DIR");
  if (keep && *keep) {
    g_mkdir_with_parents(keep, 0700);
    dir = keep;
  }
  g_autofree char *v1 = g_build_filename(dir, "hd1.mp4", NULL);
  g_autofree char *v2 = g_build_filename(dir, "hd2.mp4", NULL);
  g_autofree char *pristine = g_build_filename(dir, "demo.db", NULL);
  g_autofree char *path = g_build_filename(dir, "step.db", NULL);
  GError *error = NULL;
  if (!bench_write_hd_video(v1, n, 0, GOP) || !bench_write_hd_video(v2, n, 77, GOP))
    return 1;
  if (!g_file_test(pristine, G_FILE_TEST_EXISTS) && !ad_db_create_demo(pristine, &error)) {
    fprintf(stderr, "bench-digitiser: demo: %s\n", error->message);
    return 1;
  }
  /* a fresh copy of the demo store each run: the trial is added to it */
  g_autofree char *bytes = NULL;
  gsize len = 0;
  if (!g_file_get_contents(pristine, &bytes, &len, &error) ||
      !g_file_set_contents(path, bytes, (gssize)len, &error)) {
    fprintf(stderr, "bench-digitiser: %s\n", error->message);
    return 1;
  }
  AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &error);
  if (!db) {
    fprintf(stderr, "bench-digitiser: %s\n", error->message);
    return 1;
  }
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
  AdDigitiserScreen *ds = AD_DIGITISER_SCREEN(screen);
  if (id <= 0 || !ad_step_screen_load(AD_STEP_SCREEN(screen), db, 2, &error) ||
      !ad_digitiser_screen_open_trial(ds, id, &error)) {
    fprintf(stderr, "bench-digitiser: %s\n", error ? error->message : "no trial");
    return 1;
  }
  for (int c = 0; c < 2; c++) {
    GtkWidget *v = ad_digitiser_screen_get_view(ds, c);
    g_signal_connect(v, "frame-shown", G_CALLBACK(on_shown), NULL);
    g_signal_connect(v, "draw", G_CALLBACK(on_draw_before), GINT_TO_POINTER(0));
    g_signal_connect_after(v, "draw", G_CALLBACK(on_draw_after), GINT_TO_POINTER(0));
  }
  g_signal_connect(ds->timeline, "draw", G_CALLBACK(on_draw_before), GINT_TO_POINTER(1));
  g_signal_connect_after(ds->timeline, "draw", G_CALLBACK(on_draw_after), GINT_TO_POINTER(1));
  g_signal_connect(ds->marker_list, "draw", G_CALLBACK(on_draw_before), GINT_TO_POINTER(2));
  g_signal_connect_after(ds->marker_list, "draw", G_CALLBACK(on_draw_after), GINT_TO_POINTER(2));
  GdkFrameClock *clock = gtk_widget_get_frame_clock(win);
  g_signal_connect(clock, "before-paint", G_CALLBACK(on_before_paint), NULL);
  g_signal_connect(clock, "layout", G_CALLBACK(on_layout), NULL);
  g_signal_connect(clock, "paint", G_CALLBACK(on_paint), NULL);
  spin_for(3.0);
  long xpid = bench_xvfb_pid();
  static const int pace_ms[] = {100, 16}; /* a key press at a time; a held key's repeat */
  GdkDisplay *display = gtk_widget_get_display(win);
  /* BENCH_STEP_PACES=0: the random jumps only */
  gboolean paces = g_strcmp0(g_getenv("BENCH_STEP_PACES"), "0") != 0;
  for (gsize pi = 0; paces && pi < G_N_ELEMENTS(pace_ms); pi++)
    run_pace(ds, display, n, pace_ms[pi], xpid, FALSE);
  /* Random jumps, once the intra proxies are made (nice 19; at most 3 min). */
  gint64 t0 = g_get_monotonic_time();
  AdFrameSource *src[2];
  for (int c = 0; c < 2; c++)
    src[c] = ad_video_view_get_source(AD_VIDEO_VIEW(ad_digitiser_screen_get_view(ds, c)));
  while (!(ad_frame_source_has_proxy(src[0]) && ad_frame_source_has_proxy(src[1])) &&
         g_get_monotonic_time() - t0 < 180 * G_USEC_PER_SEC)
    spin_for(0.1);
  gboolean proxied = ad_frame_source_has_proxy(src[0]) && ad_frame_source_has_proxy(src[1]);
  g_autofree char *what = proxied ? g_strdup_printf("through the intra proxies (made %.0f s "
                                                    "after the paces)",
                                                    (double)(g_get_monotonic_time() - t0) / 1e6)
                                  : g_strdup("without a proxy");
  run_random(ds, display, n, GOP, xpid, what);
  /* The paces again, through the proxies (the usual case after the first
   * minute of a trial); BENCH_STEP_PACES=0 leaves them out too. */
  for (gsize pi = 0; paces && proxied && pi < G_N_ELEMENTS(pace_ms); pi++)
    run_pace(ds, display, n, pace_ms[pi], xpid, TRUE);
  g_autofree char *load = NULL;
  if (g_file_get_contents("/proc/loadavg", &load, NULL, NULL))
    printf("load average (1, 5, 15 min) after the run: %.14s\n", load);
  gtk_widget_destroy(win);
  ad_trial_free(t);
  ad_marker_protocol_free(p);
  g_ptr_array_unref(cams);
  ad_db_close(db);
  return 0;
}
