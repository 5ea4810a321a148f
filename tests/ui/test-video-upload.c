/* test-video-upload.c — the video view's frames sent to the X server ahead
 * (ui/widgets/ad-video-view-upload.c) under Xvfb: the frame read ahead is
 * copied, while the main loop is idle, into a server surface before it is
 * shown; that surface holds exactly the pixels of the view's copy (read
 * back from the server); the view then draws from it, and what the server
 * paints (the view drawn into a server surface, read back) is the source
 * frame reduced to the view's scale: at half size,
 * each widget pixel is the mean of its 2 × 2 source pixels (the synthetic
 * source's formula, ±1 level for rounding), a frame that is not the one
 * shown or its neighbour would be far off. Independent truth: the formula,
 * and the server's own pixels. After a jump, the frames after it are read
 * ahead only once the window has painted the frame asked for (the times of
 * the source's reads against the frame clock's paints), also when a
 * read-ahead was still being read at the jump (held by the source, the
 * window's updates frozen until it is done). */
#include "config.h"

#include "ad-video-view.h"
#include "ad-video-view-private.h" /* the kept frames and their uploads */
#include "ad_test.h"
#include "ui-test-util.h"
#include "video-view-test-util.h"

#include <gtk/gtk.h>
#include <stdlib.h>
#include <string.h>

#define W 640
#define H 400
#define N_FRAMES 20

/* Source pixel (i, j) of frame k: smooth, so that a 2 × 2 mean is exact
 * to a level, and different from frame to frame. */
static guint32 pattern(long k, int i, int j)
{
  guint r = (guint)(i / 4 + 10 * k) % 200, g = (guint)(j / 3 + 5 * k) % 200,
        b = (guint)((i + j) / 8 + 40) % 200;
  return (r << 16) | (g << 8) | b;
}

static gint64 read_start[N_FRAMES]; /* monotonic µs of each frame's last read, 0 none */
static GMutex read_lock;

static long hold_frame = -1; /* a read of this frame waits until released */
static gboolean hold_released;
static GCond hold_cond;

static gboolean synth_read(gpointer impl, long k, guint8 *rgb24, int stride, GError **error)
{
  if (k >= 0 && k < N_FRAMES)
  {
    g_mutex_lock(&read_lock);
    read_start[k] = g_get_monotonic_time();
    gint64 until = g_get_monotonic_time() + 5 * G_TIME_SPAN_SECOND;
    while (k == hold_frame && !hold_released && g_cond_wait_until(&hold_cond, &read_lock, until))
      ;
    g_mutex_unlock(&read_lock);
  }
  vv_test_fill(rgb24, stride, W, H, k, pattern);
  return TRUE;
}

static const AdFrameSourceFuncs synth_funcs = {synth_read, NULL, NULL};

/* The kept copy at the view's scale of frame k, NULL when none. */
static cairo_surface_t *kept_scaled(AdVideoView *v, long k)
{
  int s = ad_video_view_find_kept(v, k);
  return s >= 0 && v->kept[s].scale == v->scale ? v->kept[s].scaled : NULL;
}

/* An image copy of any surface (read back from the server for an X one). */
static cairo_surface_t *read_back(cairo_surface_t *s, int w, int h)
{
  cairo_surface_t *img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t *cr = cairo_create(img);
  cairo_set_operator(cr, CAIRO_OPERATOR_SOURCE);
  cairo_set_source_surface(cr, s, 0, 0);
  cairo_paint(cr);
  cairo_destroy(cr);
  cairo_surface_flush(img);
  return img;
}

/* Of the view's pixels as the X server paints them (the view drawn into a
 * server surface like its window's, read back; every third pixel), how
 * many are off frame 1 at half size (each the mean of its 2 × 2 source
 * pixels, ±1 level and the mean's rounding), and how many off frame 2 (a
 * control). */
static void count_off(AdVideoView *v, GtkWidget *w, int iw, int ih, long *bad, long *checked,
                      long *bad_other)
{
  *bad = *checked = *bad_other = 0;
  int ww = gtk_widget_get_allocated_width(w), wh = gtk_widget_get_allocated_height(w);
  cairo_surface_t *xs =
      gdk_window_create_similar_surface(gtk_widget_get_window(w), CAIRO_CONTENT_COLOR, ww, wh);
  cairo_t *cr = cairo_create(xs);
  gtk_widget_draw(w, cr);
  cairo_destroy(cr);
  AD_CHECK(cairo_surface_get_type(xs) == CAIRO_SURFACE_TYPE_XLIB);
  cairo_surface_t *img = read_back(xs, ww, wh);
  cairo_surface_destroy(xs);
  for (int y = 2; y < MIN(wh, ih) - 2; y += 3)
    for (int x = 2; x < MIN(ww, iw) - 2; x += 3) {
      int X = (int)(v->ox + 0.5) + x, Y = (int)(v->oy + 0.5) + y;
      if (X < 0 || Y < 0 || X >= ww || Y >= wh)
        continue;
      guint32 px = vv_test_pixel(img, X, Y);
      for (int f = 1; f <= 2; f++) {
        int worst = 0;
        for (int c = 0; c < 3; c++) {
          int sh = 16 - 8 * c, sum = 0;
          for (int dj = 0; dj < 2; dj++)
            for (int di = 0; di < 2; di++)
              sum += (int)(pattern(f, 2 * x + di, 2 * y + dj) >> sh) & 0xff;
          worst = MAX(worst, abs(4 * (int)((px >> sh) & 0xff) - sum));
        }
        if (f == 1)
          *bad += worst > 4 + 2;
        else
          *bad_other += worst > 4 + 2;
      }
      (*checked)++;
    }
  cairo_surface_destroy(img);
}

static gboolean uploaded_1(gpointer data)
{
  AdVideoView *v = data;
  return ad_video_view_uploaded(kept_scaled(v, 1)) != NULL;
}

static void test_upload(void)
{
  g_autoptr(AdFrameSource) src =
      ad_frame_source_new(W, H, N_FRAMES, 30.0, "upload", &synth_funcs, NULL);
  GtkWidget *w = NULL;
  GtkWidget *win = vv_test_window(W / 2, H / 2, &w);
  AdVideoView *v = AD_VIDEO_VIEW(w);
  ui_test_spin_for(0.2);
  ad_video_view_set_source(v, src);
  AD_CHECK(vv_test_wait_frame(v, 0, 5.0));
  AD_CHECK_MSG(v->scale == 0.5, "fitted at %.3f, 0.5 expected", v->scale);
  /* Frame 1 is read ahead, kept at the view's scale, then sent to the
   * server while nothing else happens, before it is asked for. */
  ui_test_spin_until(uploaded_1, v, 5.0);
  cairo_surface_t *img = kept_scaled(v, 1);
  cairo_surface_t *up = ad_video_view_uploaded(img);
  AD_CHECK_MSG(up != NULL, "frame 1 read ahead but not sent to the server (%u uploads)",
               v->n_uploads);
  if (!up)
    goto out;
  AD_CHECK(cairo_surface_get_type(up) == CAIRO_SURFACE_TYPE_XLIB);
  int iw = cairo_image_surface_get_width(img), ih = cairo_image_surface_get_height(img);
  cairo_surface_t *back = read_back(up, iw, ih);
  cairo_surface_flush(img);
  long differ = 0;
  for (int y = 0; y < ih; y++)
    for (int x = 0; x < iw; x++)
      differ += vv_test_pixel(back, x, y) != vv_test_pixel(img, x, y);
  cairo_surface_destroy(back);
  printf("  frame 1 sent ahead: %d x %d, %ld pixels differ from the view's copy\n", iw, ih,
         differ);
  AD_CHECK(differ == 0);
  /* The step shows it from the server's copy: the window's pixels are the
   * frame at half size. */
  guint before = v->n_uploads;
  ad_video_view_set_frame(v, 1);
  AD_CHECK(vv_test_wait_frame(v, 1, 5.0));
  AD_CHECK(ad_video_view_uploaded(v->scaled) == up);
  long bad = 0, checked = 0, bad_other = 0;
  count_off(v, w, iw, ih, &bad, &checked, &bad_other);
  printf("  shown from the server: %ld of %ld pixels off the frame at half size (frame 2's "
         "formula: %ld off); %u uploads since\n",
         bad, checked, bad_other, v->n_uploads - before);
  AD_CHECK(checked > 1000 && bad == 0 && bad_other > checked / 2);
out:
  gtk_widget_destroy(win);
  ui_test_spin_for(0.1);
}

static gint64 painted_at; /* the first paint after the frame was shown */
static long shown_watch = -1;

static void on_after_paint(GdkFrameClock *clock, gpointer data)
{
  AdVideoView *v = data;
  if (painted_at == 0 && ad_video_view_get_shown_frame(v) == shown_watch)
    painted_at = g_get_monotonic_time();
}

static gint64 read_time(long k)
{
  g_mutex_lock(&read_lock);
  gint64 t = read_start[k];
  g_mutex_unlock(&read_lock);
  return t;
}

static gboolean all_read_ahead(long k)
{
  for (long d = 1; d <= READ_AHEAD; d++)
    if (read_time(k + d) == 0)
      return FALSE;
  return TRUE;
}

/* A window whose view shows frame 0 of a synthetic source, settled (its
 * paints done), its frame clock's paints then watched by on_after_paint. */
typedef struct {
  AdFrameSource *src;
  GtkWidget *win;
  AdVideoView *v;
  GdkFrameClock *clock;
  gulong id;
} Watched;

static void watched_open(Watched *t, const char *name)
{
  GtkWidget *w = NULL;
  t->src = ad_frame_source_new(W, H, N_FRAMES, 30.0, name, &synth_funcs, NULL);
  t->win = vv_test_window(W / 2, H / 2, &w);
  t->v = AD_VIDEO_VIEW(w);
  ui_test_spin_for(0.15);
  ad_video_view_set_source(t->v, t->src);
  AD_CHECK(vv_test_wait_frame(t->v, 0, 5.0));
  ui_test_spin_for(0.15);
  t->clock = gtk_widget_get_frame_clock(w);
  t->id = g_signal_connect(t->clock, "after-paint", G_CALLBACK(on_after_paint), t->v);
}

static void watched_close(Watched *t)
{
  g_signal_handler_disconnect(t->clock, t->id);
  gtk_widget_destroy(t->win);
  ui_test_spin_for(0.1);
  ad_frame_source_unref(t->src);
}

/* A jump: the frames after it are read ahead only once the window has
 * painted the frame asked for (they would take the CPU from its paint). */
static void test_ahead_after_paint(void)
{
  Watched t;
  watched_open(&t, "ahead");
  AdVideoView *v = t.v;
  int late = 0, checked = 0;
  for (long k = 10; k <= 16; k += 3) { /* jumps: 10, 13, 16 */
    painted_at = 0;
    shown_watch = k;
    g_mutex_lock(&read_lock);
    for (long d = 1; d <= READ_AHEAD; d++)
      read_start[k + d] = 0;
    g_mutex_unlock(&read_lock);
    ad_video_view_set_frame(v, k);
    AD_CHECK(vv_test_wait_frame(v, k, 5.0));
    /* The read-ahead runs in the source's worker: wait for it (up to 5 s;
     * a fixed 0.15 s was too short on a loaded machine). */
    for (int i = 0; i < 500 && !all_read_ahead(k); i++)
      ui_test_spin_for(0.01);
    for (long d = 1; d <= READ_AHEAD; d++) {
      gint64 at = read_time(k + d);
      AD_CHECK_MSG(at > 0, "frame %ld not read ahead after the jump to %ld", k + d, k);
      late += painted_at > 0 && at > painted_at;
      checked++;
    }
    AD_CHECK_MSG(painted_at > 0, "jump to %ld: no paint seen", k);
  }
  printf("  3 jumps: %d of %d frames read ahead after the frame asked for was painted\n", late,
         checked);
  AD_CHECK(late == checked);
  watched_close(&t);
}

static void release_hold(void)
{
  g_mutex_lock(&read_lock);
  hold_released = TRUE;
  g_cond_broadcast(&hold_cond);
  g_mutex_unlock(&read_lock);
}

/* A jump while a read-ahead is still being read: when that read is done,
 * the next read-ahead still waits for the paint of the frame asked for
 * (the window's updates frozen meanwhile, so that no paint can come). */
static void test_ahead_in_flight(void)
{
  Watched t;
  watched_open(&t, "in flight");
  AdVideoView *v = t.v;
  g_mutex_lock(&read_lock);
  memset(read_start, 0, sizeof read_start);
  hold_frame = 12, hold_released = FALSE; /* the jump to 10 reads 11, then 12 ahead */
  g_mutex_unlock(&read_lock);
  ad_video_view_set_frame(v, 10);
  AD_CHECK(vv_test_wait_frame(v, 10, 5.0));
  for (int i = 0; i < 500 && read_time(12) == 0; i++)
    ui_test_spin_for(0.01);
  AD_CHECK_MSG(read_time(12) > 0, "frame 12 not read ahead after the jump to 10");
  GdkWindow *top = gtk_widget_get_window(t.win);
  gdk_window_freeze_updates(top);
  painted_at = 0;
  shown_watch = 13;
  ad_video_view_set_frame(v, 13); /* read beside the held read-ahead of 12 */
  gboolean shown = vv_test_wait_frame(v, 13, 5.0);
  gint64 shown_at = g_get_monotonic_time(); /* (the fallback's clock starts a little earlier) */
  release_hold();
  /* frame 12's read done and handled (the view's next job decided), then
   * a little more: a read of 14 would have started by now */
  for (int i = 0; i < 500 && (v->bg_loading || ad_video_view_find_kept(v, 12) < 0); i++)
    ui_test_spin_for(0.01);
  AD_CHECK_MSG(!v->bg_loading && ad_video_view_find_kept(v, 12) >= 0, "frame 12 not kept");
  ui_test_spin_for(0.1);
  gint64 early = read_time(14);
  gint64 gap = early - shown_at; /* µs; only the fallback may read 14 unpainted */
  printf("  jump to 13 with frame 12 in flight: 13 %s, frame 14 %s before the paint\n",
         shown ? "shown" : "NOT shown", early ? "read" : "not read");
  AD_CHECK(shown);
  AD_CHECK_MSG(painted_at == 0, "a paint of frame 13 came with the updates frozen");
  AD_CHECK_MSG(early == 0 || gap >= JUMP_WAIT_MS * 800,
               "frame 14 read ahead %.3f s after frame 13 was shown, before its paint",
               gap * 1e-6);
  /* No paint comes (still frozen): the read-ahead starts after
   * JUMP_WAIT_MS all the same, never stalls. */
  for (int i = 0; i < 300 && read_time(14) == 0; i++)
    ui_test_spin_for(0.01);
  gap = read_time(14) - shown_at;
  printf("  no paint: frame 14 read ahead %.2f s after 13 was shown (fallback %d ms)\n", gap * 1e-6,
         JUMP_WAIT_MS);
  AD_CHECK_MSG(read_time(14) > 0 && gap >= JUMP_WAIT_MS * 800 && painted_at == 0,
               "frame 14 not read ahead after the fallback without a paint");
  gdk_window_thaw_updates(top);
  g_mutex_lock(&read_lock);
  hold_frame = -1;
  g_mutex_unlock(&read_lock);
  watched_close(&t);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  gtk_test_init(&argc, &argv, NULL);
  AD_TEST_RUN(test_upload);
  AD_TEST_RUN(test_ahead_after_paint);
  AD_TEST_RUN(test_ahead_in_flight);
  return ad_test_finish();
}
