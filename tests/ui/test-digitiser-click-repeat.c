/* test-digitiser-click-repeat.c — a click's snap on the Digitiser screen is
 * the same every time, on the frame shown, whatever the frame caches are
 * doing; a click that comes before its frame is refused and said. Against
 * the centres the test drew (a video it writes), not the code's output.
 *
 * One ball (marker UA1) that moves 1.3 px a frame to the right, 2.2 px in
 * radius, beside a dark wall on lit, noisy skin (the wall about 30 % of the
 * snap's search region, as the demo's SHO beside the arm: where the region
 * lies then moves the detection's threshold). 40 frames, both cameras.
 *  - 24 clicks at 5 frames in turn, each after a burst of frame steps that
 *    keeps both views' reads, read-ahead and the frame cache's worker busy,
 *    each 0.2–1.4 px off the ball in another direction, each undone: every
 *    click at a frame stores the same u, v to the last bit, within 0.25 px
 *    of the centre drawn in that frame (a frame 1 off is 1.3 px off). The
 *    old snap followed the click: 7 of the 24 stored another point.
 *  - A click on camera 1's view right after a jump, before the view has
 *    the frame: nothing is stored and the info bar says why (the old code
 *    dropped it without a word); once the frame is shown, the same click is
 *    snapped onto that frame's ball and the message goes.
 */
#include "config.h"

#include "ad-digitiser-private.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"

#include <math.h>
#include <string.h>

#define W 200
#define H 120
#define NF 40
#define R 2.2

static double ball_u(int f) { return 60.37 + 1.3 * f; }
static const double BALL_V = 60.58;

/* The ball beside its wall on noisy skin; the noise is the same in every
 * frame (its generator restarts at each frame's first pixel). */
static double grey(int f, int i, int j, gpointer data)
{
  guint32 *seed = data;
  if (i == 0 && j == 0)
    *seed = 12345;
  *seed = *seed * 1664525u + 1013904223u;
  int wall = (int)ball_u(f) - 20; /* the wall keeps its place beside the ball */
  double g = (i < wall ? 45 : 115 + 0.8 * (i - wall)) + 0.3 * j +
             (double)(*seed >> 24) / 255.0 * 14.0 - 7.0;
  return g + 120 * ui_test_disc_cover(i, j, ball_u(f), BALL_V, R);
}

typedef struct {
  AdDigitiserScreen *ds;
  long want;
} Shown;

/* Camera 1's view shows frame `want` (no sync offset here). */
static gboolean frame_shown(gpointer data)
{
  Shown *s = data;
  AdVideoView *v = AD_VIDEO_VIEW(ad_digitiser_screen_get_view(s->ds, 0));
  return ad_video_view_get_shown_frame(v) == s->want;
}

int main(int argc, char **argv)
{
  gtk_test_init(&argc, &argv, NULL);
  guint32 seed = 0;
  UiTestStaticTrial t;
  gboolean opened = ui_test_static_trial_open(&t, "repeat", W, H, NF, grey, &seed);
  AD_CHECK(opened);
  if (!opened)
    return 1;
  AdDigitiserScreen *ds = t.ds;
  GtkWidget *win = t.win;
  GtkWidget *view = ad_digitiser_screen_get_view(ds, 0);

  /* The same click, again and again, with the caches busy between. */
  static const int frames[5] = {3, 17, 30, 9, 24};
  double first[5][2];
  for (int i = 0; i < 5; i++) /* a frame whose first clicks were not stored compares unequal */
    first[i][0] = first[i][1] = NAN;
  int n_same = 0, n_near = 0, n_clicks = 0;
  double worst = 0;
  for (int n = 0; n < 24; n++) {
    int i = n % 5, f = frames[i];
    for (int s = 1; s <= 6; s++) /* a burst of steps, not waited for */
      ad_digitiser_screen_set_frame(ds, (f + 7 * s) % NF);
    ad_digitiser_screen_set_frame(ds, f);
    Shown sh = {ds, f};
    ui_test_spin_until(frame_shown, &sh, 10);
    ad_dig_set_marker(ds, 0);
    double a = 2.399 * n, off = 0.2 + 0.05 * n; /* another place on the ball each time */
    g_signal_emit_by_name(view, "image-clicked", ball_u(f) + off * cos(a), BALL_V + off * sin(a),
                          1u, 0u);
    const AdDigCell *cell = ad_digitiser_model_get(ds->model, 0, 0, f);
    n_clicks++;
    if (cell->state != AD_DIG_MANUAL)
      continue;
    double d = hypot(cell->u_px - ball_u(f), cell->v_px - BALL_V);
    worst = fmax(worst, d);
    n_near += d <= 0.25;
    if (n < 5)
      first[i][0] = cell->u_px, first[i][1] = cell->v_px;
    n_same += cell->u_px == first[i][0] && cell->v_px == first[i][1];
    ui_test_press_key(win, GDK_KEY_z, GDK_CONTROL_MASK);
    AD_CHECK(ad_digitiser_model_get(ds->model, 0, 0, f)->state == AD_DIG_EMPTY);
  }
  AD_CHECK_MSG(n_same == n_clicks, "the same ball clicked %d times at 5 frames: %d stored the "
               "frame's first point to the last bit", n_clicks, n_same);
  AD_CHECK_MSG(n_near == n_clicks, "%d of %d clicks within 0.25 px of the drawn centre (worst "
               "%.3f px)", n_near, n_clicks, worst);
  printf("%d clicks at 5 frames, caches busy: %d the frame's first point to the last bit, worst "
         "%.3f px from the drawn centre\n", n_clicks, n_same, worst);

  /* A click before its frame is shown: refused, said; then placed. */
  ad_digitiser_screen_set_frame(ds, 12);
  ui_test_spin_until(frame_shown, &(Shown){ds, 12}, 10);
  ad_digitiser_screen_set_frame(ds, 36);
  ad_dig_set_marker(ds, 0);
  gboolean early = ad_video_view_get_shown_frame(AD_VIDEO_VIEW(view)) != 36;
  AD_CHECK_MSG(early, "the premise: frame 37 not on the screen right after the jump");
  g_signal_emit_by_name(view, "image-clicked", ball_u(36) + 0.6, BALL_V - 0.5, 1u, 0u);
  AD_CHECK_MSG(!early || ad_digitiser_model_get(ds->model, 0, 0, 36)->state == AD_DIG_EMPTY,
               "a click before its frame was shown was stored");
  AD_CHECK_MSG(!early || (gtk_widget_get_visible(GTK_WIDGET(ds->info)) &&
                          strstr(gtk_label_get_text(ds->info_label), "still being read")),
               "a click before its frame was shown: the info bar says \"%s\" (%s)",
               gtk_label_get_text(ds->info_label),
               gtk_widget_get_visible(GTK_WIDGET(ds->info)) ? "shown" : "hidden");
  ui_test_spin_until(frame_shown, &(Shown){ds, 36}, 10);
  g_signal_emit_by_name(view, "image-clicked", ball_u(36) + 0.6, BALL_V - 0.5, 1u, 0u);
  const AdDigCell *cell = ad_digitiser_model_get(ds->model, 0, 0, 36);
  AD_CHECK_MSG(cell->state == AD_DIG_MANUAL &&
                   hypot(cell->u_px - ball_u(36), cell->v_px - BALL_V) <= 0.25,
               "the click again once shown: state %d, %.3f px from frame 37's ball", cell->state,
               hypot(cell->u_px - ball_u(36), cell->v_px - BALL_V));
  AD_CHECK_MSG(!gtk_widget_get_visible(GTK_WIDGET(ds->info)), "the message stayed after the click");

  /* A camera whose video has no picture at the trial's frame (a sync offset
   * past its end): the view holds its last frame; the click is refused and
   * the camera named (it used to say "still being read", forever). */
  int keep[2] = {ds->sync_offset[0], ds->sync_offset[1]};
  double u36 = cell->u_px, v36 = cell->v_px;
  ds->sync_offset[0] = ds->sync_offset[1] = 100000;
  g_signal_emit_by_name(view, "image-clicked", ball_u(36) + 1.5, BALL_V + 1.0, 1u, 0u);
  cell = ad_digitiser_model_get(ds->model, 0, 0, 36);
  AD_CHECK_MSG(cell->u_px == u36 && cell->v_px == v36, "a click on a camera with no picture moved "
               "the point");
  AD_CHECK_MSG(strstr(gtk_label_get_text(ds->info_label), "has no picture") != NULL,
               "a click on a camera with no picture at the frame: the info bar says \"%s\"",
               gtk_label_get_text(ds->info_label));
  ds->sync_offset[0] = keep[0], ds->sync_offset[1] = keep[1];

  ui_test_static_trial_close(&t);
  return ad_test_finish();
}
