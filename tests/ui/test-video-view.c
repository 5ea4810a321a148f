/* test-video-view.c — the video view widget (ui/widgets/ad-video-view.c)
 * under Xvfb: frames arrive from the worker and are the source's pixels,
 * the pixel convention on the screen (image pixel (i, j) covers
 * u ∈ [i, i + 1), v ∈ [j, j + 1), so at 2× zoom widget pixel (2i + 1, 2j + 1)
 * shows source pixel (i, j)), clicks reported in full-resolution image
 * pixels at several zooms and pans, zoom about the cursor keeps the point
 * under it, fast frame requests end on the last one asked, a frame that
 * fails is named (the frame before not left under the message), dragging
 * a point, and the overlay colours (Okabe–Ito)
 * drawn where the points are; frames read ahead in the direction of the
 * step and kept (stepping back and forth reads nothing again); a source
 * that scales itself (as the video source does) is read at the view's
 * size when zoomed out, held steps come from its read-ahead, and the full
 * frame is read only when asked for or zoomed in. Truth: the synthetic source's formula and
 * the geometry of the zoom, never output captured from the widget.
 * Writes video-view.png. */
#include "config.h"

#include "ad-video-view.h"
#include "ad-video-view-private.h" /* the reduced copy after a zoom */
#include "ad_test.h"
#include "ui-test-util.h"
#include "video-view-test-util.h"

#include <gtk/gtk.h>
#include <math.h>

#define W 320
#define H 200
#define N_FRAMES 60

/* Source pixel (i, j) of frame k: a pattern no transform leaves alone. */
static guint32 pattern(long k, int i, int j)
{
  guint r = (guint)(i * 7 + k * 3) & 0xff, g = (guint)(j * 5 + k) & 0xff,
        b = (guint)((i ^ j) + 11 * k) & 0xff;
  return (r << 16) | (g << 8) | b;
}

static gboolean synth_read(gpointer impl, long k, guint8 *rgb24, int stride, GError **error)
{
  if (k == 13) {
    g_set_error(error, G_IO_ERROR, G_IO_ERROR_FAILED, "synth: frame %ld does not decode", k);
    return FALSE;
  }
  vv_test_fill(rgb24, stride, W, H, k, pattern);
  return TRUE;
}

static const AdFrameSourceFuncs synth_funcs = {synth_read, NULL, NULL};

static cairo_surface_t *draw_widget(GtkWidget *w)
{
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24,
                                                  gtk_widget_get_allocated_width(w),
                                                  gtk_widget_get_allocated_height(w));
  cairo_t *cr = cairo_create(s);
  gtk_widget_draw(w, cr);
  cairo_destroy(cr);
  return s;
}

typedef struct {
  int clicks, drags, releases;
  double u, v;
  guint button;
  gboolean take;
} Seen;

static void on_clicked(AdVideoView *v, double u, double vv, guint button, GdkModifierType m,
                       Seen *seen)
{
  seen->clicks++;
  seen->u = u;
  seen->v = vv;
  seen->button = button;
}

static gboolean on_pressed(AdVideoView *v, double u, double vv, guint b, GdkModifierType m,
                           Seen *seen)
{
  return seen->take;
}

static void on_dragged(AdVideoView *v, double u, double vv, Seen *seen)
{
  seen->drags++;
  seen->u = u;
  seen->v = vv;
}

static void on_released(AdVideoView *v, double u, double vv, Seen *seen)
{
  seen->releases++;
  seen->u = u;
  seen->v = vv;
}

static void send_button(GtkWidget *w, GdkEventType type, double x, double y, guint button)
{
  GdkEvent *e = gdk_event_new(type);
  e->button.window = g_object_ref(gtk_widget_get_window(w));
  e->button.x = x;
  e->button.y = y;
  e->button.button = button;
  e->button.time = GDK_CURRENT_TIME;
  gdk_event_set_device(e, gdk_seat_get_pointer(gdk_display_get_default_seat(
                              gtk_widget_get_display(w))));
  gtk_widget_event(w, e);
  gdk_event_free(e);
}

static void send_motion(GtkWidget *w, double x, double y)
{
  GdkEvent *e = gdk_event_new(GDK_MOTION_NOTIFY);
  e->motion.window = g_object_ref(gtk_widget_get_window(w));
  e->motion.x = x;
  e->motion.y = y;
  gdk_event_set_device(e, gdk_seat_get_pointer(gdk_display_get_default_seat(
                              gtk_widget_get_display(w))));
  gtk_widget_event(w, e);
  gdk_event_free(e);
}

static void send_scroll(GtkWidget *w, double x, double y, GdkScrollDirection dir)
{
  GdkEvent *e = gdk_event_new(GDK_SCROLL);
  e->scroll.window = g_object_ref(gtk_widget_get_window(w));
  e->scroll.x = x;
  e->scroll.y = y;
  e->scroll.direction = dir;
  gdk_event_set_device(e, gdk_seat_get_pointer(gdk_display_get_default_seat(
                              gtk_widget_get_display(w))));
  gtk_widget_event(w, e);
  gdk_event_free(e);
}

static void test_video_view(void)
{
  g_autoptr(AdFrameSource) src =
      ad_frame_source_new(W, H, N_FRAMES, 30.0, "synth", &synth_funcs, NULL);
  GtkWidget *w = NULL;
  GtkWidget *win = vv_test_window(2 * W, 2 * H, &w);
  AdVideoView *v = AD_VIDEO_VIEW(w);
  Seen seen = {0};
  g_signal_connect(w, "image-clicked", G_CALLBACK(on_clicked), &seen);
  g_signal_connect(w, "image-pressed", G_CALLBACK(on_pressed), &seen);
  g_signal_connect(w, "image-dragged", G_CALLBACK(on_dragged), &seen);
  g_signal_connect(w, "image-released", G_CALLBACK(on_released), &seen);
  ui_test_spin_for(0.3);
  AD_CHECK(gtk_widget_get_allocated_width(w) == 2 * W);
  AD_CHECK(gtk_widget_get_allocated_height(w) == 2 * H);

  /* Frame 0 arrives from the worker; fitted at exactly 2×. */
  ad_video_view_set_source(v, src);
  AD_CHECK(vv_test_wait_frame(v, 0, 5.0));
  AD_CHECK_ABS(ad_video_view_get_scale(v), 2.0, 1e-12);
  ad_video_view_set_frame(v, 7);
  AD_CHECK(vv_test_wait_frame(v, 7, 5.0));
  cairo_surface_t *frame = ad_video_view_get_frame_surface(v);
  AD_CHECK(frame && cairo_image_surface_get_width(frame) == W);
  int bad = 0;
  for (int j = 0; j < H; j += 7)
    for (int i = 0; i < W; i += 5)
      bad += vv_test_pixel(frame, i, j) != pattern(7, i, j);
  AD_CHECK_MSG(bad == 0, "%d pixels of frame 7 differ from the source", bad);

  /* On the screen: source pixel (i, j) is widget pixels [2i, 2i + 2). */
  cairo_surface_t *shot = draw_widget(w);
  bad = 0;
  for (int j = 3; j < H; j += 17)
    for (int i = 3; i < W; i += 13)
      bad += vv_test_pixel(shot, 2 * i + 1, 2 * j + 1) != pattern(7, i, j);
  AD_CHECK_MSG(bad == 0, "%d screen pixels do not show their source pixel", bad);
  cairo_surface_destroy(shot);

  /* A click at widget (x, y) is image ((x − ox)/s, (y − oy)/s): at 2× with
   * no offset, widget (1, 1) is the centre of the first pixel (0.5, 0.5). */
  const double clicks[][2] = {{1.0, 1.0}, {201.0, 99.0}, {639.0, 399.0}, {320.5, 0.25}};
  for (size_t k = 0; k < G_N_ELEMENTS(clicks); k++) {
    seen.clicks = 0;
    send_button(w, GDK_BUTTON_PRESS, clicks[k][0], clicks[k][1], 1);
    send_button(w, GDK_BUTTON_RELEASE, clicks[k][0], clicks[k][1], 1);
    AD_CHECK(seen.clicks == 1);
    AD_CHECK_ABS(seen.u, clicks[k][0] / 2.0, 1e-9);
    AD_CHECK_ABS(seen.v, clicks[k][1] / 2.0, 1e-9);
  }

  /* Wheel zoom about the cursor: the image point under it stays there,
   * then a click elsewhere maps with the new scale and offset. */
  const double at[][2] = {{100.0, 50.0}, {600.0, 380.0}, {3.0, 390.0}};
  for (size_t k = 0; k < G_N_ELEMENTS(at); k++) {
    double u0, v0, x, y;
    ad_video_view_widget_to_image(v, at[k][0], at[k][1], &u0, &v0);
    double s0 = ad_video_view_get_scale(v);
    send_scroll(w, at[k][0], at[k][1], GDK_SCROLL_UP);
    AD_CHECK_ABS(ad_video_view_get_scale(v), s0 * 1.25, 1e-9);
    ad_video_view_image_to_widget(v, u0, v0, &x, &y);
    AD_CHECK_ABS(x, at[k][0], 1e-9);
    AD_CHECK_ABS(y, at[k][1], 1e-9);
    /* Independent check: after zooming by f about c, a widget point p
     * shows the image point u0 + (p − c) / (s0 f). */
    seen.clicks = 0;
    send_button(w, GDK_BUTTON_PRESS, at[k][0] + 20, at[k][1] - 10, 1);
    send_button(w, GDK_BUTTON_RELEASE, at[k][0] + 20, at[k][1] - 10, 1);
    AD_CHECK(seen.clicks == 1);
    AD_CHECK_ABS(seen.u, u0 + 20 / (s0 * 1.25), 1e-9);
    AD_CHECK_ABS(seen.v, v0 - 10 / (s0 * 1.25), 1e-9);
  }

  /* Middle-button pan moves the picture by the drag, no click. */
  {
    double u0, v0, x, y;
    ad_video_view_widget_to_image(v, 300, 200, &u0, &v0);
    seen.clicks = 0;
    send_button(w, GDK_BUTTON_PRESS, 300, 200, 2);
    send_motion(w, 340, 170);
    send_button(w, GDK_BUTTON_RELEASE, 340, 170, 2);
    AD_CHECK(seen.clicks == 0);
    ad_video_view_image_to_widget(v, u0, v0, &x, &y);
    AD_CHECK_ABS(x, 340, 1e-9);
    AD_CHECK_ABS(y, 170, 1e-9);
  }
  ad_video_view_fit(v);
  AD_CHECK_ABS(ad_video_view_get_scale(v), 2.0, 1e-12);

  /* A press the caller takes drags: dragged/released in image px. */
  seen.take = TRUE;
  seen.clicks = seen.drags = seen.releases = 0;
  send_button(w, GDK_BUTTON_PRESS, 100, 100, 1);
  send_motion(w, 110, 104);
  send_motion(w, 130, 90);
  send_button(w, GDK_BUTTON_RELEASE, 130, 90, 1);
  AD_CHECK(seen.clicks == 0 && seen.drags == 2 && seen.releases == 1);
  AD_CHECK_ABS(seen.u, 65.0, 1e-9);
  AD_CHECK_ABS(seen.v, 45.0, 1e-9);
  seen.take = FALSE;

  /* Frames asked faster than they decode: the last one asked is shown. */
  for (long k = 20; k < N_FRAMES; k++)
    ad_video_view_set_frame(v, k);
  AD_CHECK(vv_test_wait_frame(v, N_FRAMES - 1, 5.0));
  ui_test_spin_for(0.1);
  AD_CHECK(ad_video_view_get_shown_frame(v) == N_FRAMES - 1);

  /* A frame that does not decode: no frame shown, the next one comes. */
  ad_video_view_set_frame(v, 13);
  ui_test_spin_for(0.3);
  AD_CHECK(ad_video_view_get_shown_frame(v) == -1);
  /* …and the frame before is not left on the screen under the message */
  AD_CHECK(ad_video_view_get_frame_surface(v) == NULL);
  shot = draw_widget(w);
  guint32 under = vv_test_pixel(shot, 101, 81); /* image pixel (50, 40) at 2× */
  AD_CHECK_MSG(under != pattern(N_FRAMES - 1, 50, 40), "frame %d still drawn after frame 13 "
               "failed", N_FRAMES - 1);
  cairo_surface_destroy(shot);
  ad_video_view_set_frame(v, 14);
  AD_CHECK(vv_test_wait_frame(v, 14, 5.0));

  /* Overlays: drawn at their image position in their state's colour;
   * find_point finds them within the radius, never a predicted one. */
  ad_video_view_clear_overlays(v);
  ad_video_view_set_loupe(v, FALSE);
  guint a = ad_video_view_add_point(v, 50.5, 40.5, AD_MARK_MANUAL, "UA1", TRUE);
  guint b = ad_video_view_add_point(v, 200.5, 150.5, AD_MARK_TRACKED, NULL, FALSE);
  ad_video_view_add_point(v, 120.5, 60.5, AD_MARK_PREDICTED, NULL, FALSE);
  const double line[] = {0, 0, 320, 200};
  ad_video_view_add_polyline(v, line, 2, AD_LINE_EPIPOLAR);
  AD_CHECK(a == 0 && b == 1);
  AD_CHECK(ad_video_view_find_point(v, 52.0, 41.0, 8.0) == 0);
  AD_CHECK(ad_video_view_find_point(v, 200.0, 152.0, 8.0) == 1);
  AD_CHECK(ad_video_view_find_point(v, 120.5, 60.5, 8.0) == -1);
  AD_CHECK(ad_video_view_find_point(v, 80.0, 80.0, 8.0) == -1);
  shot = draw_widget(w);
  double blue[3], green[3];
  ad_mark_state_rgb(AD_MARK_MANUAL, blue);
  ad_mark_state_rgb(AD_MARK_TRACKED, green);
  AD_CHECK(fabs(blue[0] - 0.0) < 1e-9 && fabs(blue[1] - 0x72 / 255.0) < 1e-9); /* Okabe–Ito */
  guint32 pa = vv_test_pixel(shot, 101, 81), pb = vv_test_pixel(shot, 401, 301);
  AD_CHECK_MSG(pa == 0x0072B2, "manual point drawn as %06x", pa);
  AD_CHECK_MSG(pb == 0x009E73, "tracked point drawn as %06x", pb);
  const char *dir = g_getenv("ARTEFACTS");
  if (dir) {
    g_autofree char *png = g_build_filename(dir, "video-view.png", NULL);
    cairo_surface_write_to_png(shot, png);
  }
  cairo_surface_destroy(shot);

  /* Labelled markers a few pixels apart (UA1–UA3, FA1–FA3 on an arm): each
   * label where it covers no other label and no marker (they were all
   * drawn up and to the right, stacked unreadably). Clusters of 2, 3 and
   * 4, tight and looser. */
  for (int n_pts = 2; n_pts <= 4; n_pts++)
    for (int gap = 3; gap <= 9; gap += 6) {
      ad_video_view_clear_overlays(v);
      static const char *const names[4] = {"UA1", "UA2", "UA3", "FA1"};
      double xy[4][2];
      for (int k = 0; k < n_pts; k++) {
        xy[k][0] = 150.5 + gap * 0.5 * k, xy[k][1] = 100.5 + gap * 0.5 * (k % 2) + gap * 0.3 * k;
        ad_video_view_add_point(v, xy[k][0], xy[k][1], AD_MARK_MANUAL, names[k], FALSE);
      }
      cairo_surface_t *crowd = draw_widget(w);
      cairo_surface_destroy(crowd);
      double box[4][4], mx[4], my[4];
      int drawn = 0, meets = 0, covers = 0;
      for (int k = 0; k < n_pts; k++) {
        drawn += ad_video_view_get_label_box(v, (guint)k, box[k]);
        ad_video_view_image_to_widget(v, xy[k][0], xy[k][1], &mx[k], &my[k]);
      }
      for (int a1 = 0; a1 < n_pts; a1++) {
        for (int b1 = a1 + 1; b1 < n_pts; b1++)
          meets += box[a1][0] < box[b1][2] && box[b1][0] < box[a1][2] &&
                   box[a1][1] < box[b1][3] && box[b1][1] < box[a1][3];
        for (int b1 = 0; b1 < n_pts; b1++) /* the marker's disc, radius 5 px */
          covers += mx[b1] + 5 > box[a1][0] && mx[b1] - 5 < box[a1][2] &&
                    my[b1] + 5 > box[a1][1] && my[b1] - 5 < box[a1][3];
      }
      AD_CHECK_MSG(drawn == n_pts, "%d of %d labels drawn", drawn, n_pts);
      AD_CHECK_MSG(meets == 0 && covers == 0,
                   "%d markers %d image px apart: %d labels overlap, %d cover a marker", n_pts,
                   gap, meets, covers);
    }
  ad_video_view_clear_overlays(v);

  /* The static trial's 16 markers at the default zoom (look6's tour: the
   * subject small in the frame, every label over another): two columns of
   * 8, 7 and 10 screen px apart, in the middle of the view, the current one (highlighted) at the top, in the
   * middle, at the bottom. No label covers another or a marker; the
   * current marker's label is always drawn; more than half are (beside their
   * marker or, further out, with a line to it); the rest are left out —
   * the marker list names every marker. */
  for (int cur = 0; cur < 16; cur += 7)
    for (int gap = 7; gap <= 10; gap += 3) {
      ad_video_view_clear_overlays(v);
      static const char *const names16[16] = {"UA1", "UA2", "UA3", "FA1", "FA2", "FA3",
                                              "HA1", "HA2", "HA3", "SHO", "ELL", "ELM",
                                              "WRR", "WRU", "MC2", "MC5"};
      double xy[16][2], mx[16], my[16], box[16][4], cu, cv;
      ad_video_view_widget_to_image(v, gtk_widget_get_allocated_width(GTK_WIDGET(v)) / 2.0,
                                    gtk_widget_get_allocated_height(GTK_WIDGET(v)) / 2.0, &cu,
                                    &cv);
      double sc = ad_video_view_get_scale(v); /* screen px per image px */
      for (int k = 0; k < 16; k++) {
        xy[k][0] = cu + ((k % 2) * gap * 0.8) / sc, xy[k][1] = cv + ((k / 2) - 4) * gap / sc;
        ad_video_view_add_point(v, xy[k][0], xy[k][1], AD_MARK_MANUAL, names16[k], k == cur);
      }
      cairo_surface_t *crowd = draw_widget(w);
      if (cur == 7 && gap == 7 && g_getenv("ARTEFACTS")) {
        g_autofree char *png = g_build_filename(g_getenv("ARTEFACTS"), "video-labels.png", NULL);
        cairo_surface_write_to_png(crowd, png);
      }
      cairo_surface_destroy(crowd);
      int drawn = 0, meets = 0, covers = 0;
      gboolean shown[16];
      for (int k = 0; k < 16; k++) {
        shown[k] = ad_video_view_get_label_box(v, (guint)k, box[k]);
        drawn += shown[k];
        ad_video_view_image_to_widget(v, xy[k][0], xy[k][1], &mx[k], &my[k]);
      }
      for (int a1 = 0; a1 < 16; a1++) {
        if (!shown[a1])
          continue;
        for (int b1 = a1 + 1; b1 < 16; b1++)
          meets += shown[b1] && box[a1][0] < box[b1][2] && box[b1][0] < box[a1][2] &&
                   box[a1][1] < box[b1][3] && box[b1][1] < box[a1][3];
        for (int b1 = 0; b1 < 16; b1++)
          covers += mx[b1] + 5 > box[a1][0] && mx[b1] - 5 < box[a1][2] &&
                    my[b1] + 5 > box[a1][1] && my[b1] - 5 < box[a1][3];
      }
      printf("# 16 markers %d px apart, current %s: %d labels drawn, %d overlaps, %d over a "
             "marker\n", gap, names16[cur], drawn, meets, covers);
      AD_CHECK_MSG(shown[cur], "the current marker's label (%s) is not drawn", names16[cur]);
      AD_CHECK_MSG(meets == 0 && covers == 0,
                   "16 markers %d px apart: %d labels overlap, %d cover a marker", gap, meets,
                   covers);
      AD_CHECK_MSG(drawn > 8, "only %d of 16 labels drawn", drawn);
    }
  ad_video_view_clear_overlays(v);

  /* A new source starts again at its frame 0. */
  ad_video_view_set_source(v, NULL);
  AD_CHECK(ad_video_view_get_shown_frame(v) == -1);
  ad_video_view_set_source(v, src);
  AD_CHECK(vv_test_wait_frame(v, 0, 5.0));
  gtk_widget_destroy(win);
  ui_test_spin_for(0.1);
}

/* ---- kept frames and read-ahead in the step direction ----------------- */

static gint reads[N_FRAMES]; /* reads of each frame by the counting source */

static gboolean counting_read(gpointer impl, long k, guint8 *rgb24, int stride, GError **error)
{
  g_atomic_int_inc(&reads[k]);
  return synth_read(impl, k == 13 ? 12 : k, rgb24, stride, error);
}

static const AdFrameSourceFuncs counting_funcs = {counting_read, NULL, NULL};

static int total_reads(void)
{
  int n = 0;
  for (int k = 0; k < N_FRAMES; k++)
    n += g_atomic_int_get(&reads[k]);
  return n;
}

/* Waits for the view's worker to go quiet (no read for 0.3 s). */
static void settle(void)
{
  int before;
  do {
    before = total_reads();
    ui_test_spin_for(0.3);
  } while (total_reads() != before);
}

/* Shows frame k and checks that its pixels are frame k's. */
static gboolean show_checked(AdVideoView *v, long k)
{
  ad_video_view_set_frame(v, k);
  if (!vv_test_wait_frame(v, k, 5.0))
    return FALSE;
  cairo_surface_t *f = ad_video_view_get_frame_surface(v);
  return f && vv_test_pixel(f, 17, 9) == pattern(k, 17, 9) &&
         vv_test_pixel(f, W - 3, H - 2) == pattern(k, W - 3, H - 2);
}

/* Stepping either way reads the next two frames in that direction ahead
 * (before they are asked for), every frame is read once, and stepping back
 * and forth over recent frames reads nothing more: a step is a draw. The
 * pictures shown are always the frames asked for. */
static void test_kept_frames(void)
{
  g_autoptr(AdFrameSource) src =
      ad_frame_source_new(W, H, N_FRAMES, 30.0, "counting", &counting_funcs, NULL);
  GtkWidget *w = NULL;
  GtkWidget *win = vv_test_window(W, H, &w);
  AdVideoView *v = AD_VIDEO_VIEW(w);
  ui_test_spin_for(0.2);
  ad_video_view_set_source(v, src);
  AD_CHECK(vv_test_wait_frame(v, 0, 5.0));
  AD_CHECK(show_checked(v, 30));
  settle();
  /* Forward from 30: 31 and 32 read ahead. */
  AD_CHECK_MSG(g_atomic_int_get(&reads[31]) == 1 && g_atomic_int_get(&reads[32]) == 1 &&
                   g_atomic_int_get(&reads[33]) == 0,
               "after frame 30: frames 31, 32, 33 read %d, %d, %d times", reads[31], reads[32],
               reads[33]);
  /* Backward from 30: 29 and 28 read ahead once the step shows the
   * direction. */
  AD_CHECK(show_checked(v, 29));
  settle();
  AD_CHECK_MSG(g_atomic_int_get(&reads[28]) == 1 && g_atomic_int_get(&reads[27]) == 1 &&
                   g_atomic_int_get(&reads[26]) == 0,
               "stepping back to 29: frames 28, 27, 26 read %d, %d, %d times", reads[28],
               reads[27], reads[26]);
  for (long k = 28; k >= 20; k--) {
    AD_CHECK_MSG(show_checked(v, k), "frame %ld stepping back", k);
    settle();
  }
  int bad = 0;
  for (int k = 19; k <= 32; k++)
    bad += g_atomic_int_get(&reads[k]) != 1;
  AD_CHECK_MSG(bad == 0, "%d of frames 19-32 were not read exactly once", bad);
  /* Back and forth over the frames just shown: nothing read. */
  int before = total_reads();
  for (int i = 0; i < 10; i++) {
    AD_CHECK(show_checked(v, 21));
    AD_CHECK(show_checked(v, 20));
  }
  settle();
  AD_CHECK_MSG(total_reads() == before, "back and forth over kept frames read %d frames",
               total_reads() - before);
  /* A jump shows the frame asked for, and reads ahead from there. */
  AD_CHECK(show_checked(v, 50));
  settle();
  AD_CHECK(g_atomic_int_get(&reads[51]) == 1 && g_atomic_int_get(&reads[52]) == 1);
  /* Zoomed out: once the zoom settles, the frame shown is reduced again
   * to the new scale (drawn as a copy, not by scaling the full frame), and
   * the kept frame has that copy too. */
  ad_video_view_zoom_at(v, 0.6, W / 2.0, H / 2.0);
  double z = ad_video_view_get_scale(v);
  AD_CHECK(z < 1.0);
  ui_test_spin_for(0.5);
  AD_CHECK_MSG(v->scaled && v->scaled_scale == z &&
                   cairo_image_surface_get_width(v->scaled) == (int)ceil(W * z),
               "zoomed to %.3f: the frame shown has %s", z,
               v->scaled ? "a copy at another scale" : "no reduced copy");
  long here = ad_video_view_get_shown_frame(v);
  AD_CHECK(show_checked(v, here + 1));
  AD_CHECK(show_checked(v, here));
  AD_CHECK(v->scaled && v->scaled_scale == z);
  ad_video_view_fit(v);
  /* The ends of the video: nothing beyond them is asked for. */
  AD_CHECK(show_checked(v, N_FRAMES - 1));
  AD_CHECK(show_checked(v, 0));
  settle();
  AD_CHECK(show_checked(v, 1));
  gtk_widget_destroy(win);
  ui_test_spin_for(0.1);
}

/* ---- a source that scales itself (the video source's way) ------------- */

static gint full_reads[N_FRAMES], scaled_reads[N_FRAMES];

static gboolean scaling_full(gpointer impl, long k, guint8 *rgb24, int stride, GError **error)
{
  g_atomic_int_inc(&full_reads[k]);
  return synth_read(impl, k, rgb24, stride, error);
}

/* Pixel (x, y) of a w × h reading is the source pixel it covers the
 * centre of: the formula, so the truth needs no scaler. */
static gboolean scaling_read(gpointer impl, long k, guint8 *rgb24, int stride, int w, int h,
                             GError **error)
{
  g_atomic_int_inc(&scaled_reads[k]);
  for (int y = 0; y < h; y++) {
    guint32 *row = (guint32 *)(void *)(rgb24 + (gsize)y * (gsize)stride);
    for (int x = 0; x < w; x++)
      row[x] = 0xff000000u | pattern(k, (int)((x + 0.5) * W / w), (int)((y + 0.5) * H / h));
  }
  return TRUE;
}

static const AdFrameSourceFuncs scaling_funcs = {scaling_full, NULL, scaling_read};

/* The reduced frame shown is frame k's, read at the view's size. */
static gboolean reduced_is(AdVideoView *v, long k)
{
  if (!v->scaled || v->scaled_scale != ad_video_view_get_scale(v))
    return FALSE;
  int w = cairo_image_surface_get_width(v->scaled), h = cairo_image_surface_get_height(v->scaled);
  int x = w / 3, y = h / 2;
  return w == (int)ceil(W * v->scaled_scale) &&
         vv_test_pixel(v->scaled, x, y) ==
             pattern(k, (int)((x + 0.5) * W / w), (int)((y + 0.5) * H / h));
}

/* Zoomed out, a held step is served from the frames the view read ahead
 * at its own size (each read once, before it was asked for), and the
 * full-resolution frame is never read — until it is asked for (snapping),
 * or the view is zoomed in. */
static void test_scaling_source(void)
{
  g_autoptr(AdFrameSource) src =
      ad_frame_source_new(W, H, N_FRAMES, 30.0, "scaling", &scaling_funcs, NULL);
  AD_CHECK(ad_frame_source_can_scale(src));
  GtkWidget *w = NULL;
  GtkWidget *win = vv_test_window(W / 2, H / 2, &w);
  AdVideoView *v = AD_VIDEO_VIEW(w);
  ui_test_spin_for(0.2);
  ad_video_view_set_source(v, src);
  AD_CHECK(ad_video_view_get_scale(v) < 1.0);
  AD_CHECK(vv_test_wait_frame(v, 0, 5.0));
  int not_ahead = 0, wrong = 0;
  for (long k = 1; k <= 12; k++) {
    ui_test_spin_for(0.12); /* a key repeat */
    not_ahead += g_atomic_int_get(&scaled_reads[k]) != 1;
    ad_video_view_set_frame(v, k);
    wrong += !vv_test_wait_frame(v, k, 5.0) || !reduced_is(v, k);
  }
  AD_CHECK_MSG(wrong == 0, "%d held steps did not show their own frame reduced", wrong);
  AD_CHECK_MSG(not_ahead == 0, "%d held steps were not read ahead exactly once", not_ahead);
  int full = 0;
  for (int k = 0; k < N_FRAMES; k++)
    full += g_atomic_int_get(&full_reads[k]);
  AD_CHECK_MSG(full == 0 && v->frame == NULL, "zoomed out, %d full frames were read", full);
  /* Asked for (a click's snap): the full frame shown, read then, once. */
  cairo_surface_t *f = ad_video_view_get_frame_surface(v);
  AD_CHECK(f && cairo_image_surface_get_width(f) == W &&
           vv_test_pixel(f, 17, 9) == pattern(12, 17, 9));
  AD_CHECK(g_atomic_int_get(&full_reads[12]) == 1);
  AD_CHECK(ad_video_view_get_frame_surface(v) == f && g_atomic_int_get(&full_reads[12]) == 1);
  /* Stepping back and forth over the kept frames reads nothing. */
  ui_test_spin_for(0.3);
  int before = 0;
  for (int k = 0; k < N_FRAMES; k++)
    before += g_atomic_int_get(&scaled_reads[k]) + g_atomic_int_get(&full_reads[k]);
  ad_video_view_set_frame(v, 11);
  AD_CHECK(vv_test_wait_frame(v, 11, 5.0) && reduced_is(v, 11));
  ad_video_view_set_frame(v, 12);
  AD_CHECK(vv_test_wait_frame(v, 12, 5.0) && reduced_is(v, 12));
  int after = 0;
  for (int k = 0; k < N_FRAMES; k++)
    after += g_atomic_int_get(&scaled_reads[k]) + g_atomic_int_get(&full_reads[k]);
  AD_CHECK_MSG(after == before, "back and forth over kept frames read %d frames", after - before);
  /* Zoomed in: the steps read full frames, the source's pixels. */
  ad_video_view_zoom_at(v, 4.0, W / 2.0, H / 2.0);
  AD_CHECK(ad_video_view_get_scale(v) >= 1.0);
  ad_video_view_set_frame(v, 30);
  AD_CHECK(vv_test_wait_frame(v, 30, 5.0));
  f = ad_video_view_get_frame_surface(v);
  AD_CHECK(g_atomic_int_get(&full_reads[30]) == 1 && f &&
           vv_test_pixel(f, W - 3, H - 2) == pattern(30, W - 3, H - 2));
  gtk_widget_destroy(win);
  ui_test_spin_for(0.1);
}

/* ---- a random jump with the loupe up: the reduced frame first ---------- */

static gint slow_full_reads[N_FRAMES], slow_full_on_main;

/* A full read that takes 0.3 s (a 1080p decode on a busy machine). */
static gboolean slow_full(gpointer impl, long k, guint8 *rgb24, int stride, GError **error)
{
  if (g_main_context_is_owner(g_main_context_default()))
    g_atomic_int_inc(&slow_full_on_main);
  g_usleep(300000);
  g_atomic_int_inc(&slow_full_reads[k]);
  return synth_read(impl, k, rgb24, stride, error);
}

static const AdFrameSourceFuncs slow_funcs = {slow_full, NULL, scaling_read};

/* Zoomed out with the loupe up and the pointer over the view, a jump to a
 * frame not kept shows its reduced frame at once (no wait for the slow
 * full frame), and the full frame the loupe shows arrives after it, read
 * in the worker, never on the main thread while the view draws. */
static void test_loupe_after_jump(void)
{
  g_autoptr(AdFrameSource) src =
      ad_frame_source_new(W, H, N_FRAMES, 30.0, "slow", &slow_funcs, NULL);
  GtkWidget *w = NULL;
  GtkWidget *win = vv_test_window(W / 2, H / 2, &w);
  AdVideoView *v = AD_VIDEO_VIEW(w);
  ui_test_spin_for(0.2);
  ad_video_view_set_source(v, src);
  ad_video_view_set_loupe(v, TRUE);
  v->pointer_in = TRUE; /* as after an enter-notify over the view */
  v->px = W / 4.0, v->py = H / 4.0;
  AD_CHECK(ad_video_view_get_scale(v) < 1.0);
  AD_CHECK(vv_test_wait_frame(v, 0, 5.0));
  ui_test_spin_for(1.5); /* frame 0's full frame and the read-ahead settle */
  int early = 0, wrong = 0, late = 0;
  const long jumps[] = {40, 9, 25};
  for (gsize i = 0; i < G_N_ELEMENTS(jumps); i++) {
    long k = jumps[i];
    gint64 t0 = g_get_monotonic_time();
    ad_video_view_set_frame(v, k);
    wrong += !vv_test_wait_frame(v, k, 5.0) || !reduced_is(v, k);
    /* shown before the 0.3 s full read could have ended, without it */
    early += (g_get_monotonic_time() - t0) < 250000 && v->frame == NULL;
    gtk_widget_queue_draw(w); /* drawn meanwhile: must not read it here */
    gint64 end = g_get_monotonic_time() + 5 * G_USEC_PER_SEC;
    while (!v->frame && g_get_monotonic_time() < end)
      if (!g_main_context_iteration(NULL, FALSE))
        g_usleep(1000);
    late += v->frame && ad_video_view_get_shown_frame(v) == k &&
            vv_test_pixel(v->frame, 17, 9) == pattern(k, 17, 9) &&
            g_atomic_int_get(&slow_full_reads[k]) == 1;
    ui_test_spin_for(0.8); /* the read-ahead around it */
  }
  printf("  loupe up, 3 jumps: %d shown reduced before the full frame, %d with the full frame "
         "after, %d wrong; full reads on the main thread %d\n",
         early, late, wrong, g_atomic_int_get(&slow_full_on_main));
  AD_CHECK_MSG(wrong == 0 && early == 3 && late == 3, "early %d late %d wrong %d", early, late,
               wrong);
  AD_CHECK_MSG(g_atomic_int_get(&slow_full_on_main) == 0, "%d full reads on the main thread",
               g_atomic_int_get(&slow_full_on_main));
  gtk_widget_destroy(win);
  ui_test_spin_for(0.1);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  gtk_test_init(&argc, &argv, NULL);
  AD_TEST_RUN(test_video_view);
  AD_TEST_RUN(test_kept_frames);
  AD_TEST_RUN(test_scaling_source);
  AD_TEST_RUN(test_loupe_after_jump);
  return ad_test_finish();
}
