/* test-trials.c — the trials screen and the Add Trial dialog (ui/trials/)
 * on the demo store's real videos, under Xvfb: every video unchanged
 * after opening; a moved video and a changed one named as such; a trial
 * added from two clips written here with a clap 7 frames apart — SHA-256
 * equal to GLib's checksum of the file read here, the offset found from
 * the sound equal to those 7 frames, the frame range it allows, the
 * stored offsets, the session's cameras made with the clips' size; and
 * the demo's own static videos give, from their sound, the offset the
 * demo filmed them with. Writes trials.png (and trial-dialog.png). */
#include "config.h"

#include "ad-step-screen.h"
#include "ad-sync-event-dialog.h"
#include "ad-trial-dialog.h"
#include "ad-trials-screen.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"
#include "demo_store.h"

#include "armdyn/media.h"

#include <glib/gi18n.h>
#include <glib/gstdio.h>
#include <locale.h>
#include <string.h>
#include <gtk/gtk.h>
#include <math.h>

#define CLIP_FRAMES 120
#define CLIP_DELAY 7 /* camera 2 starts 7 frames after camera 1 */

/* A 64 × 48 clip at 60 Hz with a mono 48 kHz sound: silence with a little
 * hiss and one hand clap (a 5 ms decaying burst) at `clap_s`; frame
 * `flash_frame` (-1: none) is white, the rest dark grey (a flash). Returns TRUE
 * when written. */
static gboolean write_clip(const char *path, double clap_s, int flash_frame, guint32 seed)
{
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.rate_hz = 60.0;
  o.codec = AD_VIDEO_CODEC_MPEG4;
  o.audio_rate_hz = 48000;
  AdVideoWriter *w = NULL;
  AdError err;
  if (ad_video_writer_open(path, 64, 48, &o, &w, &err) != AD_OK) {
    fprintf(stderr, "%s\n", err.message);
    return FALSE;
  }
  AdImageRGB *img = ad_image_rgb_new(64, 48, 40);
  long n = CLIP_FRAMES * 800; /* 48000 / 60 samples a frame */
  float *snd = g_new0(float, n);
  GRand *rng = g_rand_new_with_seed(seed);
  for (long i = 0; i < n; i++) {
    double t = (double)i / 48000.0, dt = t - clap_s;
    snd[i] = (float)(0.002 * g_rand_double_range(rng, -1, 1));
    if (dt >= 0 && dt < 0.03)
      snd[i] += (float)(0.8 * exp(-dt / 0.005) * g_rand_double_range(rng, -1, 1));
  }
  g_rand_free(rng);
  gboolean ok = TRUE;
  AdImageRGB *white = ad_image_rgb_new(64, 48, 255);
  for (int f = 0; ok && f < CLIP_FRAMES; f++) {
    img->pixels[3 * (f % (64 * 48))] = 255; /* frames differ */
    ok = ad_video_writer_add_rgb(w, f == flash_frame ? white : img, &err) == AD_OK &&
         ad_video_writer_add_audio(w, snd + f * 800, 800, &err) == AD_OK;
  }
  ok = ok && ad_video_writer_close(w, &err) == AD_OK;
  ad_video_writer_free(w);
  ad_image_rgb_free(img);
  ad_image_rgb_free(white);
  g_free(snd);
  return ok;
}

static gboolean not_checking(gpointer s)
{
  return !ad_trials_screen_is_checking(s);
}

static gboolean can_add(gpointer d)
{
  return ad_trial_dialog_can_add(d);
}

static gboolean cannot_add(gpointer d)
{
  return !ad_trial_dialog_can_add(d);
}

static gboolean gone(gpointer p)
{
  return *(gpointer *)p == NULL;
}

static char *sha_of(const char *path)
{
  gchar *data = NULL;
  gsize n = 0;
  if (!g_file_get_contents(path, &data, &n, NULL))
    return NULL;
  char *s = g_compute_checksum_for_data(G_CHECKSUM_SHA256, (const guchar *)data, n);
  g_free(data);
  return s;
}

static const char *shot_suffix = ""; /* "-it" in Italian */

static void shot(GtkWidget *w, const char *name)
{
  const char *dir = g_getenv("ARTEFACTS");
  if (!dir)
    return;
  g_autofree char *stem = g_strndup(name, strlen(name) - 4); /* without ".png" */
  g_autofree char *named = g_strconcat(stem, shot_suffix, ".png", NULL);
  name = named;
  gint64 end = g_get_monotonic_time() + G_USEC_PER_SEC / 3;
  while (g_get_monotonic_time() < end)
    if (!g_main_context_iteration(NULL, FALSE))
      g_usleep(1000);
  int ww = gtk_widget_get_allocated_width(w), hh = gtk_widget_get_allocated_height(w);
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, ww, hh);
  cairo_t *cr = cairo_create(s);
  gtk_widget_draw(w, cr);
  cairo_destroy(cr);
  g_autofree char *png = g_build_filename(dir, name, NULL);
  cairo_surface_write_to_png(s, png);
  cairo_surface_destroy(s);
}

static gboolean event_ready(gpointer d)
{
  return ad_sync_event_dialog_is_ready(d);
}

typedef struct {
  AdVideoView *view;
  long frame;
} Shown;

static gboolean frame_shown(gpointer p)
{
  Shown *s = p;
  return ad_video_view_get_shown_frame(s->view) == s->frame;
}

/* The mean grey of the picture a view shows. */
static double mean_grey(AdVideoView *view)
{
  cairo_surface_t *s = ad_video_view_get_frame_surface(view);
  if (!s)
    return -1;
  cairo_surface_flush(s);
  const guint8 *px = cairo_image_surface_get_data(s);
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  int stride = cairo_image_surface_get_stride(s);
  double sum = 0;
  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++) {
      guint32 v = *(const guint32 *)(const void *)(px + (gsize)j * (gsize)stride + 4 * (gsize)i);
      sum += ((v >> 16) & 0xff) + ((v >> 8) & 0xff) + (v & 0xff);
    }
  return sum / (3.0 * w * h);
}

/* As a technician: opens Mark an Event…, steps each camera's view through
 * its frames to the white one, and presses Use This Offset. Returns the
 * offset the Add Trial dialog then shows (-999 when something failed). */
static int mark_flash(AdTrialDialog *dlg, const char *png)
{
  GtkWidget *ev = ad_trial_dialog_mark_event(dlg);
  AD_CHECK(ev != NULL);
  if (!ev)
    return -999;
  AdSyncEventDialog *sd = AD_SYNC_EVENT_DIALOG(ev);
  ui_test_spin_until(event_ready, sd, 60);
  AD_CHECK(ad_sync_event_dialog_is_ready(sd));
  long flash[2] = {-1, -1};
  for (int c = 0; c < 2; c++) {
    double best = -1;
    Shown sh = {ad_sync_event_dialog_get_view(sd, c), 0};
    for (long f = 0; f < CLIP_FRAMES; f++) {
      ad_sync_event_dialog_set_frame(sd, c, f);
      sh.frame = f;
      ui_test_spin_until(frame_shown, &sh, 10);
      AD_CHECK_MSG(ad_video_view_get_shown_frame(sh.view) == f, "camera %d: frame %ld not shown",
                   c + 1, f);
      double g = mean_grey(sh.view);
      if (g > best) {
        best = g;
        flash[c] = f;
      }
    }
    AD_CHECK_MSG(best > 200, "camera %d: the brightest frame has a mean grey of %.0f", c + 1,
                 best);
    ad_sync_event_dialog_set_frame(sd, c, flash[c]);
    sh.frame = flash[c];
    ui_test_spin_until(frame_shown, &sh, 10);
  }
  AD_CHECK(ad_sync_event_dialog_get_offset(sd) == (int)(flash[0] - flash[1]));
  shot(ev, png);
  gpointer alive = ev;
  g_object_add_weak_pointer(G_OBJECT(ev), &alive);
  gtk_dialog_response(GTK_DIALOG(ev), GTK_RESPONSE_ACCEPT);
  ui_test_spin_until(gone, &alive, 10);
  AD_CHECK(alive == NULL);
  int d, first, last;
  ad_trial_dialog_get_values(dlg, &d, &first, &last);
  return d;
}

static gboolean is_button_labelled(GtkWidget *w, gconstpointer text)
{
  return GTK_IS_BUTTON(w) && g_strcmp0(gtk_button_get_label(GTK_BUTTON(w)), text) == 0;
}

static gboolean label_starts(GtkWidget *w, gconstpointer text)
{
  return GTK_IS_LABEL(w) && gtk_widget_get_visible(w) &&
         g_str_has_prefix(gtk_label_get_text(GTK_LABEL(w)), text);
}

typedef struct {
  GtkWidget *dialog;
  const char *text;
} RefusalWait;

static gboolean spin_positive(gpointer w)
{
  return gtk_spin_button_get_value_as_int(w) > 0;
}

typedef struct {
  GtkWidget *spin;
  int value;
} SpinWait;

static gboolean spin_is(gpointer p)
{
  const SpinWait *w = p;
  return gtk_spin_button_get_value_as_int(GTK_SPIN_BUTTON(w->spin)) == w->value;
}

static gboolean refusal_shown(gpointer p)
{
  const RefusalWait *w = p;
  return ui_test_find(w->dialog, label_starts, w->text) != NULL;
}

/* As a technician: shows camera 1's frame `frame` on the Add Trial
 * dialog's preview (its frame number) and waits until both views show it
 * (camera 2's at frame − offset, when it has that frame). TRUE when shown. */
static gboolean previews_open(gpointer dlg)
{
  for (int c = 0; c < 2; c++)
    if (!ad_video_view_get_source(ad_trial_dialog_get_preview(dlg, c)))
      return FALSE;
  return TRUE;
}

static gboolean preview_at(GtkWidget *dlg, long frame)
{
  GtkWidget *spin = ui_test_find_typed(dlg, GTK_TYPE_SPIN_BUTTON, _("Camera 1 frame"));
  if (!spin)
    return FALSE;
  ui_test_spin_until(previews_open, dlg, 30); /* opened in workers */
  gtk_spin_button_set_value(GTK_SPIN_BUTTON(spin), (double)frame);
  int d, first, last;
  ad_trial_dialog_get_values(AD_TRIAL_DIALOG(dlg), &d, &first, &last);
  Shown s1 = {ad_trial_dialog_get_preview(AD_TRIAL_DIALOG(dlg), 0), frame};
  Shown s2 = {ad_trial_dialog_get_preview(AD_TRIAL_DIALOG(dlg), 1), frame - d};
  ui_test_spin_until(frame_shown, &s1, 10);
  if (s2.frame < 0) /* before camera 2's first frame */
    return frame_shown(&s1);
  ui_test_spin_until(frame_shown, &s2, 10);
  return frame_shown(&s1) && frame_shown(&s2);
}

/* Presses the dialog's button labelled `mnemonic`; FALSE when there is none. */
static gboolean press(GtkWidget *dlg, const char *mnemonic)
{
  GtkWidget *b = ui_test_find(dlg, is_button_labelled, mnemonic);
  if (!b || !gtk_widget_is_sensitive(b))
    return FALSE;
  gtk_button_clicked(GTK_BUTTON(b));
  return TRUE;
}

static void test_trials(void)
{
  g_autofree char *tmp = g_dir_make_tmp("armdyn-trials-XXXXXX", NULL);
  g_autofree char *path = g_build_filename(tmp, "demo.db", NULL);
  GError *error = NULL;
  AD_CHECK(ad_test_demo_store(path, &error)); /* the build's template, copied */
  g_autoptr(AdDb) db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &error);
  AD_CHECK(db != NULL);
  if (!db)
    return;
  /* Session 2 (the walkthrough): trials with videos only. */
  g_autoptr(GPtrArray) trials = ad_trial_list(db, 2, &error);
  AD_CHECK(trials && trials->len == 2);
  const AdTrial *dyn = NULL;
  for (guint i = 0; trials && i < trials->len; i++)
    if (((AdTrial *)trials->pdata[i])->kind == AD_TRIAL_DYNAMIC)
      dyn = trials->pdata[i];
  AD_CHECK(dyn && dyn->videos && dyn->videos->len == 2);
  if (!dyn)
    return;
  g_autofree char *v1 = g_strdup(g_array_index(dyn->videos, AdTrialVideo, 0).video_path);
  g_autofree char *v2 = g_strdup(g_array_index(dyn->videos, AdTrialVideo, 1).video_path);

  GtkWidget *win = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  gtk_window_set_default_size(GTK_WINDOW(win), 900, 600);
  GtkWidget *w = ad_trials_screen_new(AD_TRIAL_DYNAMIC);
  AdTrialsScreen *screen = AD_TRIALS_SCREEN(w);
  gtk_container_add(GTK_CONTAINER(win), w);
  gtk_widget_show_all(win);
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(w), db, 2, &error));
  ui_test_spin_until(not_checking, screen, 60);
  g_autofree char *none = ad_trials_screen_get_problems(screen);
  AD_CHECK_MSG(g_strcmp0(none, "") == 0, "problems on a fresh demo: %s", none);
  shot(win, "trials.png");
  {
    /* The video choosers open where the session's videos are (they opened
     * on GTK's Recent list), and camera 2's beside camera 1's choice. */
    GtkWidget *dv = ad_trial_dialog_new(NULL, db, 2, AD_TRIAL_DYNAMIC);
    g_autofree char *t1 = g_strdup_printf(_("Video of camera %d"), 1);
    g_autofree char *t2 = g_strdup_printf(_("Video of camera %d"), 2);
    GtkWidget *b1 = ui_test_find_typed(dv, GTK_TYPE_FILE_CHOOSER_BUTTON, t1);
    GtkWidget *b2 = ui_test_find_typed(dv, GTK_TYPE_FILE_CHOOSER_BUTTON, t2);
    AD_CHECK(b1 && b2);
    g_autofree char *want = g_path_get_dirname(v1);
    g_autofree char *got = b1 ? gtk_file_chooser_get_current_folder(GTK_FILE_CHOOSER(b1)) : NULL;
    AD_CHECK_MSG(g_strcmp0(got, want) == 0, "camera 1's chooser opens in %s, not %s", got, want);
    g_autofree char *elsewhere = g_build_filename(tmp, "other-cam1.mp4", NULL);
    AD_CHECK(g_file_set_contents(elsewhere, "", 0, NULL));
    ad_trial_dialog_set_video(AD_TRIAL_DIALOG(dv), 0, elsewhere);
    g_autofree char *got2 = b2 ? gtk_file_chooser_get_current_folder(GTK_FILE_CHOOSER(b2)) : NULL;
    AD_CHECK_MSG(g_strcmp0(got2, tmp) == 0, "camera 2's chooser opens in %s, not %s", got2, tmp);
    gtk_widget_destroy(dv);
    ui_test_spin_for(0.2);
  }

  {
    /* The folder holds the cube videos and the trials' side by side. A
     * camera's own cube video is taken (one recording of the cube and the
     * trials), but while the trial's frames include the cube's frame Add
     * stays insensitive and the status line says why; leaving the cube's
     * frame out makes Add possible. The OTHER camera's cube video, or one
     * video for both cameras, is refused in the line under the camera. */
    g_autoptr(GPtrArray) cams1 = ad_camera_list(db, 1, NULL);
    g_autoptr(AdCalibration) k1 =
        cams1 && cams1->len > 0 ? ad_calibration_latest(db, ((AdCamera *)cams1->pdata[0])->id, NULL)
                                : NULL;
    AD_CHECK(k1 && k1->image_path && ((AdCamera *)cams1->pdata[0])->camera_index == 0);
    GtkWidget *dv = ad_trial_dialog_new(NULL, db, 1, AD_TRIAL_STATIC);
    g_autofree char *cube_base = k1 ? g_path_get_basename(k1->image_path) : NULL;
    int cube_frame = k1 ? MAX(k1->image_frame, 0) : 0;
    ad_trial_dialog_set_video(AD_TRIAL_DIALOG(dv), 0, k1 ? k1->image_path : NULL);
    ad_trial_dialog_set_video(AD_TRIAL_DIALOG(dv), 1, v2);
    GtkWidget *first = ui_test_find_typed(dv, GTK_TYPE_SPIN_BUTTON, _("First frame"));
    GtkWidget *last = ui_test_find_typed(dv, GTK_TYPE_SPIN_BUTTON, _("Last frame"));
    AD_CHECK(first && last);
    if (last)
      ui_test_spin_until(spin_positive, last, 30); /* both videos read: the range offered */
    g_autofree char *also = g_strdup_printf(
        _("%s is also camera %d's cube video, which shows the cube at its frame %d: set First "
          "and Last frame (%d–%d) to this trial's part of the recording."),
        cube_base, 1, cube_frame, 0,
        last ? gtk_spin_button_get_value_as_int(GTK_SPIN_BUTTON(last)) : 0);
    RefusalWait rw = {dv, also};
    ui_test_spin_until(refusal_shown, &rw, 30);
    AD_CHECK_MSG(refusal_shown(&rw), "no '%s…' in the dialog", also);
    AD_CHECK(!ad_trial_dialog_can_add(AD_TRIAL_DIALOG(dv)));
    /* the trial's first frame chosen on the preview, after the cube's */
    gtk_widget_show(dv);
    AD_CHECK_MSG(preview_at(dv, cube_frame + 1), "preview: frame %d not shown", cube_frame + 1);
    AD_CHECK_MSG(press(dv, _("Set as _First")), "no Set as First to press");
    ui_test_spin_until(can_add, dv, 10);
    int d0 = -1, f0 = -1, l0 = -1;
    ad_trial_dialog_get_values(AD_TRIAL_DIALOG(dv), &d0, &f0, &l0);
    AD_CHECK_MSG(f0 == cube_frame + 1, "Set as First at frame %d gave First %d", cube_frame + 1,
                 f0);
    AD_CHECK_MSG(ad_trial_dialog_can_add(AD_TRIAL_DIALOG(dv)),
                 "the cube's frame %d left out, yet Add is not possible", cube_frame);
    AD_CHECK(!refusal_shown(&rw));
    /* the other camera's cube video: refused */
    g_autofree char *cube_says = g_strdup_printf(
        _("%s is camera %d's cube video (Calibration): choose the video of this trial."),
        cube_base, 1);
    ad_trial_dialog_set_video(AD_TRIAL_DIALOG(dv), 0, v1);
    ad_trial_dialog_set_video(AD_TRIAL_DIALOG(dv), 1, k1 ? k1->image_path : NULL);
    rw.text = cube_says;
    ui_test_spin_until(refusal_shown, &rw, 30);
    AD_CHECK_MSG(refusal_shown(&rw), "no '%s…' under camera 2", cube_says);
    ui_test_spin_for(0.3);
    AD_CHECK(!ad_trial_dialog_can_add(AD_TRIAL_DIALOG(dv)));
    ad_trial_dialog_set_video(AD_TRIAL_DIALOG(dv), 1, v2);
    g_autofree char *v2_base = g_path_get_basename(v2);
    g_autofree char *too =
        g_strdup_printf(_("%s is camera %d's video too: each camera needs the video it filmed."),
                        v2_base, 2);
    ad_trial_dialog_set_video(AD_TRIAL_DIALOG(dv), 0, v2);
    rw.text = too;
    ui_test_spin_until(refusal_shown, &rw, 30);
    AD_CHECK_MSG(refusal_shown(&rw), "no '%s…' under camera 1", too);
    ui_test_spin_for(0.3);
    AD_CHECK(!ad_trial_dialog_can_add(AD_TRIAL_DIALOG(dv)));
    /* Camera 2 chosen the same as camera 1: refused too; then camera 1's
     * own video: both are accepted (camera 2 need not be chosen again). */
    ad_trial_dialog_set_video(AD_TRIAL_DIALOG(dv), 1, v2);
    g_autofree char *too1 =
        g_strdup_printf(_("%s is camera %d's video too: each camera needs the video it filmed."),
                        v2_base, 1);
    rw.text = too1;
    ui_test_spin_until(refusal_shown, &rw, 30);
    AD_CHECK_MSG(refusal_shown(&rw), "no '%s…' under camera 2", too1);
    ad_trial_dialog_set_video(AD_TRIAL_DIALOG(dv), 0, v1);
    ui_test_spin_until(can_add, dv, 30);
    AD_CHECK(ad_trial_dialog_can_add(AD_TRIAL_DIALOG(dv)));
    /* Camera 2's own cube video, camera 2 starting 5 frames later: its
     * cube frame c2 is camera 1's c2 + 5, which First and Last must leave
     * out at either end (a wrong sign of the shift puts it at c2 − 5). */
    g_autoptr(GPtrArray) cams = ad_camera_list(db, 1, NULL);
    g_autoptr(AdCalibration) k2 =
        cams && cams->len > 1 ? ad_calibration_latest(db, ((AdCamera *)cams->pdata[1])->id, NULL)
                              : NULL;
    AD_CHECK(k2 && k2->image_path && ((AdCamera *)cams->pdata[1])->camera_index == 1);
    const int shift = 5;
    int at = (k2 ? MAX(k2->image_frame, 0) : 0) + shift; /* in camera 1's frames */
    if (first) /* from the range's start again */
      gtk_spin_button_set_value(GTK_SPIN_BUTTON(first), 0);
    ad_trial_dialog_set_video(AD_TRIAL_DIALOG(dv), 1, k2 ? k2->image_path : NULL);
    GtkWidget *offset = ui_test_find_typed(dv, GTK_TYPE_SPIN_BUTTON, _("Camera 2 offset in frames"));
    AD_CHECK(offset != NULL);
    if (offset)
      gtk_spin_button_set_value(GTK_SPIN_BUTTON(offset), shift);
    SpinWait read2 = {first, shift}; /* camera 2's video read: the range offered from 5 */
    if (first)
      ui_test_spin_until(spin_is, &read2, 30);
    ui_test_spin_until(cannot_add, dv, 5); /* the whole range holds the cube */
    int d, lo, hi;
    ad_trial_dialog_get_values(AD_TRIAL_DIALOG(dv), &d, &lo, &hi);
    AD_CHECK_MSG(d == shift && lo == shift && hi > at + 1, "offset %d, frames %d–%d", d, lo, hi);
    /* {first, last, Add possible} */
    const int ends[][3] = {{lo, hi, 0},     {at, hi, 0},     {at + 1, hi, 1},
                           {lo, at, 0},     {lo, at - 1, 1}, {at - 1, at + 1, 0},
                           {at + 2, hi, 1}, {lo, at - 2, 1}};
    for (size_t i = 0; first && last && i < G_N_ELEMENTS(ends); i++) {
      gtk_spin_button_set_value(GTK_SPIN_BUTTON(first), lo);
      gtk_spin_button_set_value(GTK_SPIN_BUTTON(last), ends[i][1]);
      gtk_spin_button_set_value(GTK_SPIN_BUTTON(first), ends[i][0]);
      ui_test_spin_for(0.02);
      gboolean can = ad_trial_dialog_can_add(AD_TRIAL_DIALOG(dv));
      AD_CHECK_MSG(can == ends[i][2], "camera 2's cube at camera 1's frame %d, frames %d–%d: Add "
                   "%s", at, ends[i][0], ends[i][1], can ? "possible" : "not possible");
    }
    gtk_widget_destroy(dv);
    ui_test_spin_for(0.2);
  }

  /* Two clips for a new trial: the clap at camera 1's frame 40 is at
   * camera 2's frame 40 − 7 (camera 2 started 7 frames later). */
  g_autofree char *c1 = g_build_filename(tmp, "new-cam1.mp4", NULL);
  g_autofree char *c2 = g_build_filename(tmp, "new-cam2.mp4", NULL);
  AD_CHECK(write_clip(c1, 40.0 / 60.0, 40, 1));
  AD_CHECK(write_clip(c2, (40.0 - CLIP_DELAY) / 60.0, 40 - CLIP_DELAY, 2));
  g_autofree char *moved = g_strconcat(v1, ".moved", NULL);
  AD_CHECK(g_rename(v1, moved) == 0);
  FILE *f = fopen(v2, "ab");
  AD_CHECK(f && fputc(0, f) == 0 && fclose(f) == 0);
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(w), db, 2, &error));
  ui_test_spin_until(not_checking, screen, 60);
  g_autofree char *found = ad_trials_screen_get_problems(screen);
  g_autofree char *expect = g_strdup_printf("%s|camera 1|missing\n%s|camera 2|changed\n",
                                            dyn->label ? dyn->label : "",
                                            dyn->label ? dyn->label : "");
  AD_CHECK_MSG(g_strcmp0(found, expect) == 0, "found '%s', expected '%s'", found, expect);
  shot(win, "trials-problems.png");

  /* Add a trial from the two clips to session 3 (no cameras yet); the
   * offset from the sound. */
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(w), db, 3, &error));
  ui_test_spin_until(not_checking, screen, 60);
  g_autoptr(GPtrArray) before = ad_trial_list(db, 3, &error);
  g_autoptr(GPtrArray) cams_before = ad_camera_list(db, 3, &error);
  AD_CHECK(before && cams_before && cams_before->len == 0);
  GtkWidget *dlg = ad_trials_screen_add_trial(screen);
  gpointer alive = dlg;
  g_object_add_weak_pointer(G_OBJECT(dlg), &alive);
  ad_trial_dialog_set_video(AD_TRIAL_DIALOG(dlg), 0, c1);
  ad_trial_dialog_set_video(AD_TRIAL_DIALOG(dlg), 1, c2);
  ui_test_spin_until(can_add, dlg, 60);
  AD_CHECK(ad_trial_dialog_can_add(AD_TRIAL_DIALOG(dlg)));
  /* Marking the flash in both views gives the offset the clips were made
   * with (the dialog's offset was 0 until then). */
  int d0 = -1, f0, l0;
  ad_trial_dialog_get_values(AD_TRIAL_DIALOG(dlg), &d0, &f0, &l0);
  AD_CHECK_MSG(d0 == 0, "offset before any sync %d", d0);
  /* Nothing set the offset yet: the dialog says so and Find from the Sound
   * is the button to press (a technician left the 0 and added the trial). */
  GtkWidget *sync_b = ui_test_find(dlg, is_button_labelled, _("Find from the _Sound"));
  const char *unsynced = _("Not synchronised yet: press Find from the Sound (both "
                            "videos have sound), or Mark an Event… in both videos.");
  g_autofree char *unsynced_head = g_strndup(unsynced, strcspn(unsynced, ":"));
  GtkWidget *hint = ui_test_find(dlg, label_starts, unsynced_head);
  AD_CHECK_MSG(hint != NULL, "no 'Not synchronised yet' line before any sync");
  AD_CHECK(sync_b && gtk_style_context_has_class(gtk_widget_get_style_context(sync_b),
                                                  "suggested-action"));
  int by_event = mark_flash(AD_TRIAL_DIALOG(dlg), "sync-event.png");
  AD_CHECK_MSG(by_event == CLIP_DELAY, "offset from the flash marked in both views %d, the "
               "clips were made %d apart", by_event, CLIP_DELAY);
  ad_trial_dialog_sync_from_sound(AD_TRIAL_DIALOG(dlg));
  ui_test_spin_until(can_add, dlg, 60);
  int d, first, last;
  ad_trial_dialog_get_values(AD_TRIAL_DIALOG(dlg), &d, &first, &last);
  AD_CHECK_MSG(d == CLIP_DELAY, "offset from the sound %d, the clips were made %d apart", d,
               CLIP_DELAY);
  AD_CHECK_MSG(!ui_test_find(dlg, label_starts, _("Not synchronised yet")),
               "still 'Not synchronised yet' after the sync");
  AD_CHECK(sync_b && !gtk_style_context_has_class(gtk_widget_get_style_context(sync_b),
                                                   "suggested-action"));
  shot(dlg, "trial-dialog.png");
  ad_trial_dialog_add(AD_TRIAL_DIALOG(dlg));
  ui_test_spin_until(gone, &alive, 60);
  AD_CHECK(alive == NULL);
  g_autoptr(GPtrArray) after = ad_trial_list(db, 3, &error);
  AD_CHECK(after && before && after->len == before->len + 1);
  if (after && before && after->len == before->len + 1) {
    const AdTrial *t = after->pdata[after->len - 1];
    AD_CHECK(t->kind == AD_TRIAL_DYNAMIC && t->videos && t->videos->len == 2);
    AD_CHECK(t->frame_count == last - first + 1 && t->frame_count > 0);
    g_autofree char *s1 = sha_of(c1), *s2 = sha_of(c2);
    const AdTrialVideo *a = &g_array_index(t->videos, AdTrialVideo, 0);
    const AdTrialVideo *b = &g_array_index(t->videos, AdTrialVideo, 1);
    AD_CHECK(g_strcmp0(a->video_sha256, s1) == 0 && g_strcmp0(b->video_sha256, s2) == 0);
    AD_CHECK(a->sync_offset_frames == first && b->sync_offset_frames == first - CLIP_DELAY);
    /* Camera 2 has CLIP_FRAMES − 7 frames after camera 1's frame 7: the
     * range offered is camera 1's frames 7 … 119. */
    AD_CHECK_MSG(first == CLIP_DELAY && last == CLIP_FRAMES - 1, "frames %d to %d", first, last);
    g_autoptr(GPtrArray) cams = ad_camera_list(db, 3, &error);
    AD_CHECK(cams && cams->len == 2);
    for (guint i = 0; cams && i < cams->len; i++) {
      const AdCamera *cam = cams->pdata[i];
      AD_CHECK(cam->width_px == 64 && cam->height_px == 48);
      AD_CHECK(cam->id == a->camera_id || cam->id == b->camera_id);
    }
  }
  /* The demo's own static videos: the offset from their sound is the one
   * the demo filmed (the difference of the stored sync offsets). */
  const AdTrial *st = NULL;
  for (guint i = 0; trials && i < trials->len; i++)
    if (((AdTrial *)trials->pdata[i])->kind == AD_TRIAL_STATIC)
      st = trials->pdata[i];
  AD_CHECK(st && st->videos && st->videos->len == 2);
  if (st && st->videos && st->videos->len == 2) {
    const AdTrialVideo *s1 = &g_array_index(st->videos, AdTrialVideo, 0);
    const AdTrialVideo *s2 = &g_array_index(st->videos, AdTrialVideo, 1);
    GtkWidget *d2 = ad_trials_screen_add_trial(screen);
    ad_trial_dialog_set_video(AD_TRIAL_DIALOG(d2), 0, s1->video_path);
    ad_trial_dialog_set_video(AD_TRIAL_DIALOG(d2), 1, s2->video_path);
    ui_test_spin_until(can_add, d2, 60);
    ad_trial_dialog_sync_from_sound(AD_TRIAL_DIALOG(d2));
    ui_test_spin_until(can_add, d2, 60);
    int dd, f2, l2;
    ad_trial_dialog_get_values(AD_TRIAL_DIALOG(d2), &dd, &f2, &l2);
    int demo_d = s1->sync_offset_frames - s2->sync_offset_frames;
    AD_CHECK_MSG(dd == demo_d, "demo static videos: %d from the sound, filmed %d", dd, demo_d);
    gtk_widget_destroy(d2);
  }
  /* Drag and drop: a file dropped on a camera's card goes to that camera
   * (swapped here: the flash is then 7 frames EARLIER in camera 2's
   * video), two dropped together fill camera 1 and camera 2 in order;
   * what is not a local file is refused. */
  g_autofree char *u1 = g_filename_to_uri(c1, NULL, NULL);
  g_autofree char *u2 = g_filename_to_uri(c2, NULL, NULL);
  GtkWidget *d3 = ad_trials_screen_add_trial(screen);
  int nat_w0 = 0; /* the width it opens with, before any video */
  gtk_widget_get_preferred_width(d3, NULL, &nat_w0);
  const char *remote[] = {"https://example.invalid/cam1.mp4", NULL};
  AD_CHECK(ad_trial_dialog_drop_uris(AD_TRIAL_DIALOG(d3), 0, remote) == 0);
  const char *one2[] = {u2, NULL}, *one1[] = {u1, NULL};
  AD_CHECK(ad_trial_dialog_drop_uris(AD_TRIAL_DIALOG(d3), 0, one2) == 1);
  AD_CHECK(ad_trial_dialog_drop_uris(AD_TRIAL_DIALOG(d3), 1, one1) == 1);
  ui_test_spin_until(can_add, d3, 60);
  AD_CHECK(ad_trial_dialog_can_add(AD_TRIAL_DIALOG(d3)));
  int swapped = mark_flash(AD_TRIAL_DIALOG(d3), "sync-event-swapped.png");
  AD_CHECK_MSG(swapped == -CLIP_DELAY, "dropped swapped: offset %d, expected %d", swapped,
               -CLIP_DELAY);
  const char *both[] = {u1, u2, NULL};
  AD_CHECK(ad_trial_dialog_drop_uris(AD_TRIAL_DIALOG(d3), 1, both) == 2);
  ui_test_spin_until(can_add, d3, 60);
  int back = mark_flash(AD_TRIAL_DIALOG(d3), "sync-event-dropped.png");
  AD_CHECK_MSG(back == CLIP_DELAY, "two dropped: offset %d, expected %d", back, CLIP_DELAY);
  /* The preview shows one instant in both views: the flash, written at
   * camera 1's frame 40 and camera 2's 33, is white in both at camera 1's
   * frame 40 and in neither at 41; Set as Last there ends the trial. */
  for (long fr = 40; fr <= 41; fr++) {
    AD_CHECK_MSG(preview_at(d3, fr), "preview: camera 1's frame %ld not shown in both", fr);
    for (int c = 0; c < 2; c++) {
      double g = mean_grey(ad_trial_dialog_get_preview(AD_TRIAL_DIALOG(d3), c));
      AD_CHECK_MSG(fr == 40 ? g > 200 : g < 100,
                   "preview at camera 1's frame %ld: camera %d's mean grey %.0f", fr, c + 1, g);
    }
  }
  AD_CHECK(press(d3, _("Set as _Last")));
  AD_CHECK(preview_at(d3, 20) && press(d3, _("Set as _First")));
  int d3d, d3f, d3l;
  ad_trial_dialog_get_values(AD_TRIAL_DIALOG(d3), &d3d, &d3f, &d3l);
  AD_CHECK_MSG(d3f == 20 && d3l == 41, "Set as First at 20, as Last at 41: frames %d–%d", d3f,
               d3l);
  /* before camera 2's first frame (camera 1's 7): not a trial frame */
  AD_CHECK(preview_at(d3, CLIP_DELAY - 1));
  AD_CHECK(!press(d3, _("Set as _First")));
  /* The preview's lines do not make it wider than it opened (look17: 1000
   * → 1166 px in Italian, the line beside Set as Last unwrapped): camera 2
   * not recording yet, stopped, and the long line of a doubtful sync. */
  for (int k = 0; k < 3; k++) {
    if (k == 2) {
      g_autofree char *doubt = g_strdup_printf(
          _("Found from the sound: %ld frames, but the confidence is low (%.0f %%): check it on "
            "a clear event in both videos"), -190L, 19.0);
      g_autofree char *marked =
          g_strdup_printf(_("Offset %d frames, from the event marked in both views."), back);
      GtkWidget *sync = ui_test_find(d3, label_starts, marked);
      AD_CHECK_MSG(sync != NULL, "no sync line after the event marked");
      if (sync)
        gtk_label_set_text(GTK_LABEL(sync), doubt);
    }
    AD_CHECK(preview_at(d3, k == 1 ? CLIP_FRAMES - 1 : CLIP_DELAY - 1));
    int nat_w = 0;
    gtk_widget_get_preferred_width(d3, NULL, &nat_w);
    AD_CHECK_MSG(nat_w <= nat_w0, "Add Trial widens from %d to %d px (%s)", nat_w0, nat_w,
                 k == 0 ? "camera 2 not recording yet" : k == 1 ? "camera 2 stopped"
                                                        : "a doubtful sync");
  }
  /* it fits a 768 px screen with its header bar */
  int min_h = 0;
  gtk_widget_get_preferred_height(d3, &min_h, NULL);
  AD_CHECK_MSG(min_h <= 700, "Add Trial is at least %d px tall", min_h);
  shot(d3, "trial-dialog-preview.png");
  gtk_widget_destroy(d3);
  gtk_widget_destroy(win);
  g_rename(moved, v1);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  if (argc > 1 && strcmp(argv[1], "--italian") == 0) {
    /* The same in Italian, for the screenshots (name-it.png). */
    if (!ui_test_italian())
      return 77;
    shot_suffix = "-it";
  }
  ui_test_gtk_init(argv[0]);
  AD_TEST_RUN(test_trials);
  return ad_test_finish();
}
