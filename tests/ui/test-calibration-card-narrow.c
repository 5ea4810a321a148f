/* test-calibration-card-narrow.c — a calibration card as narrow as on a
 * 1366 px screen (look11: each card about 480 px) cuts none of its words.
 * The Italian card read "Telecamera 1  Nessun…el cubo" before a video was
 * chosen, and the refusal of the other camera's video, shown in the same
 * one-line label of the title row, was cut to its first words.
 *
 * The truth is pango's own: no label the card shows is ellipsized, and
 * the refusal is shown whole, at three widths (460, 480, 520 px).
 *
 * Then the card's own 640 × 480 cube frame, shown smaller than 1:1 in a
 * card that narrow: a line gives the view's zoom and asks to zoom in (one
 * screen pixel was 2.3 image pixels, and nothing said so: look15's clicks
 * landed 3–6 px off). Zoomed to 1:1 the line goes; a 64 × 48 frame, shown
 * larger than 1:1, never has it.
 *
 * In English and (with --italian) in Italian (look17): the Italian card
 * cut its cube file's name in the title row ("cube-c…1.mp4", beside
 * "Scegli il video del cubo…"); with a video open the button now says
 * "Cambia…".
 */
#include "config.h"
#include "ad-application.h"
#include "ad-calibration-card.h"
#include "ad-video-view.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn/media.h"
#include <gdk-pixbuf/gdk-pixbuf.h>
#include <glib/gi18n.h>
#include <gtk/gtk.h>
#include <math.h>
#include <string.h>

/* A mapped label whose text pango ellipsized (for ui_test_find). */
static gboolean is_cut_label(GtkWidget *w, gconstpointer unused)
{
  (void)unused;
  return GTK_IS_LABEL(w) && gtk_widget_get_mapped(w) &&
         pango_layout_is_ellipsized(gtk_label_get_layout(GTK_LABEL(w)));
}

static gboolean shown_label_has(GtkWidget *w, gconstpointer text)
{
  return GTK_IS_LABEL(w) && gtk_widget_get_mapped(w) &&
         strstr(gtk_label_get_text(GTK_LABEL(w)), text) != NULL;
}

/* The zoom hint's first words ("Shown at ", "Mostrato al "). */
static char *hint_head(void)
{
  const char *f = _("Shown at %d %%: zoom in with the mouse wheel to place each point within a "
                    "pixel.");
  const char *d = strstr(f, "%d");
  return g_strndup(f, d ? (gsize)(d - f) : strlen(f));
}

static gboolean is_video_view(GtkWidget *w, gconstpointer unused)
{
  (void)unused;
  return AD_IS_VIDEO_VIEW(w);
}

typedef struct {
  GtkWidget *card;
  AdVideoView *view;
} Shown;

static gboolean frame_shown(gpointer data)
{
  const Shown *s = data;
  return ad_video_view_get_frame_surface(s->view) != NULL;
}

/* The card's zoom hint for its own cube frame `path`, of `frame_w` px. */
static void check_zoom_hint(GtkWidget *card, const char *path, int width, int frame_w)
{
  AD_CHECK(ad_calibration_card_choose_video(AD_CALIBRATION_CARD(card), path));
  Shown s = {card, AD_VIDEO_VIEW(ui_test_find(card, is_video_view, NULL))};
  AD_CHECK(s.view != NULL);
  if (!s.view)
    return;
  ui_test_spin_until(frame_shown, &s, 10.0);
  ui_test_spin_for(0.1);
  double scale = ad_video_view_get_scale(s.view);
  g_autofree char *head = hint_head();
  GtkWidget *hint = ui_test_find(card, shown_label_has, head);
  printf("# %d px card, %d px frame: shown at %.2f×, hint %s\n", width, frame_w, scale,
         hint ? "shown" : "not shown");
  if (scale >= 1) {
    AD_CHECK_MSG(hint == NULL, "%d px frame at %.2f×: '%s'", frame_w, scale,
                 hint ? gtk_label_get_text(GTK_LABEL(hint)) : "");
    return;
  }
  g_autofree char *pct = g_strdup_printf("%d %%", (int)lround(100 * scale));
  AD_CHECK_MSG(hint && strstr(gtk_label_get_text(GTK_LABEL(hint)), pct),
               "%d px card, frame at %.2f×: no line says '%s' and to zoom in", width, scale, pct);
  GtkWidget *cut = ui_test_find(card, is_cut_label, NULL);
  AD_CHECK_MSG(cut == NULL, "%d px, zoom hint: '%s' is cut", width,
               cut ? gtk_label_get_text(GTK_LABEL(cut)) : "");
  ad_video_view_zoom_at(s.view, 1.0 / scale, 320, 240);
  ui_test_spin_for(0.1);
  AD_CHECK_MSG(ui_test_find(card, shown_label_has, head) == NULL,
               "%d px card: the zoom hint stays at %.2f×", width, ad_video_view_get_scale(s.view));
}

/* A 64 × 48 clip of `n` grey frames: a recording with the cube in it. */
static gboolean write_clip(const char *path, int n)
{
  AdVideoWriterOptions o = ad_video_writer_default_options();
  o.codec = AD_VIDEO_CODEC_MPEG4;
  AdVideoWriter *w = NULL;
  AdError err;
  if (ad_video_writer_open(path, 64, 48, &o, &w, &err) != AD_OK)
    return FALSE;
  AdImageRGB *img = ad_image_rgb_new(64, 48, 90);
  gboolean ok = TRUE;
  for (int f = 0; ok && f < n; f++)
    ok = ad_video_writer_add_rgb(w, img, &err) == AD_OK;
  ok = ad_video_writer_close(w, &err) == AD_OK && ok;
  ad_video_writer_free(w);
  ad_image_rgb_free(img);
  return ok;
}

static gboolean is_scale_mapped(GtkWidget *w, gconstpointer name)
{
  AtkObject *a = GTK_IS_SCALE(w) ? gtk_widget_get_accessible(w) : NULL;
  return a && g_strcmp0(atk_object_get_name(a), name) == 0 && gtk_widget_get_mapped(w);
}

/* A recording of several frames: the cube frame's slider is shown (its row
 * was shown empty). */
static void check_frame_slider(GtkWidget *card, const char *clip, int width)
{
  AD_CHECK(ad_calibration_card_choose_video(AD_CALIBRATION_CARD(card), clip));
  Shown s = {card, AD_VIDEO_VIEW(ui_test_find(card, is_video_view, NULL))};
  if (!s.view)
    return;
  ui_test_spin_until(frame_shown, &s, 10.0);
  ui_test_spin_for(0.1);
  AD_CHECK_MSG(ui_test_find(card, is_scale_mapped, _("Cube frame")) != NULL,
               "%d px: a 5-frame video, but no Cube frame slider shown", width);
}

static void test_narrow(const char *cam1, const char *cam2, const char *small2,
                        const char *clip2, int width)
{
  GtkWidget *card = ad_calibration_card_new(1); /* camera 2 */
  GtkWidget *win = ui_test_window_with(card, width, 700);
  gtk_widget_set_size_request(win, width, -1);
  ui_test_spin_for(0.3);
  GtkWidget *cut = ui_test_find(card, is_cut_label, NULL);
  AD_CHECK_MSG(cut == NULL, "%d px, no video: '%s' is cut", width,
               cut ? gtk_label_get_text(GTK_LABEL(cut)) : "");

  /* Camera 1's video chosen for camera 2: refused, the reason shown whole. */
  ad_calibration_card_set_other_video(AD_CALIBRATION_CARD(card), cam1);
  AD_CHECK(!ad_calibration_card_choose_video(AD_CALIBRATION_CARD(card), cam1));
  ui_test_spin_for(0.3);
  g_autofree char *base = g_path_get_basename(cam1);
  g_autofree char *says = g_strdup_printf(
      _("%s is camera %d's cube video: each camera needs the video it filmed. Choose "
        "camera %d's."),
      base, 1, 2);
  GtkWidget *why = ui_test_find(card, shown_label_has, says);
  AD_CHECK_MSG(why != NULL, "%d px: the refusal '%s' is not shown whole", width, says);
  cut = ui_test_find(card, is_cut_label, NULL);
  AD_CHECK_MSG(cut == NULL, "%d px, refused: '%s' is cut", width,
               cut ? gtk_label_get_text(GTK_LABEL(cut)) : "");
  check_zoom_hint(card, small2, width, 64);
  check_zoom_hint(card, cam2, width, 640);
  check_frame_slider(card, clip2, width);
  gtk_widget_destroy(win);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  if (argc > 1 && strcmp(argv[1], "--italian") == 0 && !ui_test_italian())
    return 77; /* no Italian catalogue built */
  ui_test_gtk_init(argv[0]);
  ad_application_load_style(); /* the window's fonts: the title row's widths */
  g_autofree char *tmp = g_dir_make_tmp("armdyn-calnarrow-XXXXXX", NULL);
  AD_CHECK(tmp != NULL);
  if (!tmp)
    return ad_test_finish();
  GdkPixbuf *pb = gdk_pixbuf_new(GDK_COLORSPACE_RGB, FALSE, 8, 64, 48);
  gdk_pixbuf_fill(pb, 0x808080ff);
  g_autofree char *cam1 = g_build_filename(tmp, "cube-cam1.png", NULL);
  AD_CHECK(gdk_pixbuf_save(pb, cam1, "png", NULL, NULL));
  g_autofree char *small2 = g_build_filename(tmp, "small-cam2.png", NULL);
  AD_CHECK(gdk_pixbuf_save(pb, small2, "png", NULL, NULL));
  g_object_unref(pb);
  pb = gdk_pixbuf_new(GDK_COLORSPACE_RGB, FALSE, 8, 640, 480);
  gdk_pixbuf_fill(pb, 0x606060ff);
  g_autofree char *cam2 = g_build_filename(tmp, "cube-cam2.png", NULL);
  AD_CHECK(gdk_pixbuf_save(pb, cam2, "png", NULL, NULL));
  g_object_unref(pb);
  g_autofree char *clip2 = g_build_filename(tmp, "session-cam2.mp4", NULL);
  AD_CHECK(write_clip(clip2, 5));
  static const int widths[] = {460, 480, 520};
  for (gsize k = 0; k < G_N_ELEMENTS(widths); k++)
    test_narrow(cam1, cam2, small2, clip2, widths[k]);
  ui_test_remove_tree(tmp);
  return ad_test_finish();
}
