/* test-digitiser-review-way.c — U (next to review) going round again to
 * the trial's first position to review, then Enter: the accepted point's
 * still run is carried forward, the way U reviews (ad_dig_next_review), on
 * the Digitiser screen with a video the test draws, against the centre it
 * drew (not the code's own output).
 *
 * One still ball (marker UA1) in both cameras' 40 frames; stored: its
 * click at frame 1; left for review (as a tracking run leaves them): its
 * position at frames 6 and 26 of camera 1. The frame shown is 31; U goes
 * round to frame 6; Enter accepts it and carries it over frames 7–40 (the
 * position to review at 26 carried too), each within 0.3 px of the drawn
 * centre, frames 2–5 left empty. In camera 2 (click at frame 40, to review
 * at 16 and 35), Shift+U from frame 1 goes round to frame 35 and Enter
 * carries backward over frames 6–34 (camera 2 holds points at 4 and 5),
 * none of 36–39. Enter on frame 6's position to review in camera 1 does
 * not also accept camera 2's ring there (its points at frames 4 and 5
 * predict one): the ring was 4–6 px off HA2 in the demo's dynamic trial.
 * A click 2.5 px beside a free ball is snapped onto its centre; Shift+click
 * places it where clicked. On the code before, U going
 * round moved the screen back (frame 31 → 6) and Enter carried backward:
 * frames 2–5, nothing after frame 6 (the e2e-whole technician pressed Home
 * before each such U); it accepted camera 2's ring with the position to
 * review, and snapped every click.
 */
#include "config.h"

#include "ad-digitiser-private.h"
#include "ad-step-screen.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"

#include "armdyn/media.h"

#include <glib/gstdio.h>
#include <math.h>

#define W 160
#define H 120
#define NF 40
static const double BALL[2] = {60.3, 50.6};

static double grey(int f, int i, int j, gpointer data)
{
  (void)f, (void)data;
  return 40 + 190 * ui_test_disc_cover(i, j, BALL[0], BALL[1], 3.0);
}

static gboolean frame_shown(gpointer view)
{
  return ad_video_view_get_shown_frame(AD_VIDEO_VIEW(view)) == 2 &&
         ad_video_view_get_frame_surface(AD_VIDEO_VIEW(view)) != NULL;
}

static gboolean job_done(gpointer data)
{
  return ((AdDigitiserScreen *)data)->track_cancel == NULL;
}

/* The screen's marker 0 in camera c: frames carried (tracked) in [a, b],
 * the worst distance to the drawn centre, the frames in [e0, e1] not empty. */
static void count_cells(AdDigitiserModel *m, int c, int a, int b, int e0, int e1, int *carried,
                        double *worst, int *filled)
{
  *carried = *filled = 0;
  *worst = 0;
  for (int f = a; f <= b; f++) {
    const AdDigCell *cell = ad_digitiser_model_get(m, c, 0, f);
    if (cell->state == AD_DIG_TRACKED) {
      (*carried)++;
      *worst = fmax(*worst, hypot(cell->u_px - BALL[0], cell->v_px - BALL[1]));
    }
  }
  for (int f = e0; f <= e1; f++)
    *filled += ad_digitiser_model_get(m, c, 0, f)->state != AD_DIG_EMPTY;
}

/* Stores marker 0's click in camera c at frame `click` and its two
 * positions to review. */
static void seed(AdDigitiserScreen *ds, int c, int click, int r1, int r2)
{
  AdDigEdit e[3] = {{c, 0, click, {AD_DIG_MANUAL, BALL[0], BALL[1]}},
                    {c, 0, r1, {AD_DIG_UNCERTAIN, BALL[0] + 0.4, BALL[1] - 0.3}},
                    {c, 0, r2, {AD_DIG_UNCERTAIN, BALL[0] - 0.3, BALL[1] + 0.4}}};
  AD_CHECK(ad_digitiser_model_apply(ds->model, e, 3, NULL));
}

int main(int argc, char **argv)
{
  gtk_test_init(&argc, &argv, NULL);
  UiTestStaticTrial t;
  gboolean opened = ui_test_static_trial_open(&t, "way", W, H, NF, grey, NULL);
  AD_CHECK(opened);
  if (!opened)
    return 1;
  AdDigitiserScreen *ds = t.ds;
  GtkWidget *win = t.win;

  /* U round again (frame 31 → 6), Enter: carried forward; camera 2 has
   * marker 0's points at frames 4 and 5 (its ring at frame 6). */
  seed(ds, 0, 0, 5, 25);
  AdDigEdit ring[2] = {{1, 0, 3, {AD_DIG_MANUAL, BALL[0], BALL[1]}},
                       {1, 0, 4, {AD_DIG_MANUAL, BALL[0], BALL[1]}}};
  AD_CHECK(ad_digitiser_model_apply(ds->model, ring, 2, NULL));
  ad_digitiser_screen_set_frame(ds, 30);
  ui_test_press_key(win, GDK_KEY_u, 0);
  AD_CHECK_MSG(ad_digitiser_screen_get_frame(ds) == 5, "U from frame 31 showed frame %d",
               ad_digitiser_screen_get_frame(ds) + 1);
  ui_test_press_key(win, GDK_KEY_Return, 0);
  ui_test_spin_until(job_done, ds, 20);
  int carried, filled;
  double worst;
  count_cells(ds->model, 0, 6, NF - 1, 1, 4, &carried, &worst, &filled);
  AD_CHECK_MSG(ad_digitiser_model_get(ds->model, 0, 0, 5)->state == AD_DIG_TRACKED,
               "frame 6 not accepted");
  AD_CHECK_MSG(carried == NF - 6 && worst <= 0.3,
               "U round again, Enter: %d of frames 7-40 carried (want %d), worst %.3f px", carried,
               NF - 6, worst);
  AD_CHECK_MSG(filled == 0, "U round again, Enter: %d of frames 2-5 carried backward", filled);
  AD_CHECK_MSG(ad_digitiser_model_get(ds->model, 1, 0, 5)->state == AD_DIG_EMPTY,
               "Enter on a position to review also accepted camera 2's ring (state %d)",
               ad_digitiser_model_get(ds->model, 1, 0, 5)->state);

  /* Camera 2: Shift+U round again (frame 1 → 35, forward in frames),
   * Enter: carried backward. */
  seed(ds, 1, NF - 1, 15, 34);
  ad_digitiser_screen_set_frame(ds, 0);
  ui_test_press_key(win, GDK_KEY_u, GDK_SHIFT_MASK);
  AD_CHECK_MSG(ad_digitiser_screen_get_frame(ds) == 34, "Shift+U from frame 1 showed frame %d",
               ad_digitiser_screen_get_frame(ds) + 1);
  ui_test_press_key(win, GDK_KEY_Return, 0);
  ui_test_spin_until(job_done, ds, 20);
  count_cells(ds->model, 1, 5, 33, 35, NF - 2, &carried, &worst, &filled);
  AD_CHECK_MSG(carried == 29 && worst <= 0.3,
               "Shift+U round again, Enter: %d of frames 6-34 carried (want 29), worst %.3f px",
               carried, worst);
  AD_CHECK_MSG(filled == 0, "Shift+U round again, Enter: %d of frames 36-39 carried forward",
               filled);

  /* A click 2.5 px beside the free ball at frame 3 (camera 1, marker UA2):
   * snapped onto its centre; undone; Shift+click: where clicked. */
  ad_digitiser_screen_set_frame(ds, 2);
  ad_dig_set_marker(ds, 1);
  GtkWidget *view = ad_digitiser_screen_get_view(ds, 0);
  ui_test_spin_until(frame_shown, view, 10);
  const AdDigCell *cell = ad_digitiser_model_get(ds->model, 0, 1, 2);
  g_signal_emit_by_name(view, "image-clicked", BALL[0] + 2.5, BALL[1], 1u, 0u);
  AD_CHECK_MSG(cell->state == AD_DIG_MANUAL &&
                   hypot(cell->u_px - BALL[0], cell->v_px - BALL[1]) <= 0.3,
               "click beside the ball: state %d at %.2f px from its centre", cell->state,
               hypot(cell->u_px - BALL[0], cell->v_px - BALL[1]));
  ui_test_press_key(win, GDK_KEY_z, GDK_CONTROL_MASK);
  ad_dig_set_marker(ds, 1);
  AD_CHECK(cell->state == AD_DIG_EMPTY);
  g_signal_emit_by_name(view, "image-clicked", BALL[0] + 2.5, BALL[1], 1u,
                        (guint)GDK_SHIFT_MASK);
  AD_CHECK_MSG(cell->state == AD_DIG_MANUAL && fabs(cell->u_px - BALL[0] - 2.5) < 1e-9 &&
                   fabs(cell->v_px - BALL[1]) < 1e-9,
               "Shift+click beside the ball: state %d at (%.3f, %.3f), clicked at (%.3f, %.3f)",
               cell->state, cell->u_px, cell->v_px, BALL[0] + 2.5, BALL[1]);

  ui_test_static_trial_close(&t);
  return ad_test_finish();
}
