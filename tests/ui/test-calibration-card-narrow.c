/* test-calibration-card-narrow.c — a calibration card as narrow as on a
 * 1366 px screen (look11: each card about 480 px) cuts none of its words.
 * The Italian card read "Telecamera 1  Nessun…el cubo" before a video was
 * chosen, and the refusal of the other camera's video, shown in the same
 * one-line label of the title row, was cut to its first words.
 *
 * The truth is pango's own: no label the card shows is ellipsized, and
 * the refusal is shown whole, at three widths (460, 480, 520 px).
 */
#include "config.h"
#include "ad-calibration-card.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include <gdk-pixbuf/gdk-pixbuf.h>
#include <gtk/gtk.h>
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

static void test_narrow(const char *cam1, int width)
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
  GtkWidget *why = ui_test_find(card, shown_label_has, "is camera 1's cube video");
  AD_CHECK_MSG(why != NULL, "%d px: the refusal is not shown", width);
  AD_CHECK_MSG(why && strstr(gtk_label_get_text(GTK_LABEL(why)), "Choose camera 2's."),
               "%d px: the refusal does not say what to do", width);
  cut = ui_test_find(card, is_cut_label, NULL);
  AD_CHECK_MSG(cut == NULL, "%d px, refused: '%s' is cut", width,
               cut ? gtk_label_get_text(GTK_LABEL(cut)) : "");
  gtk_widget_destroy(win);
}

int main(int argc, char **argv)
{
  gtk_test_init(&argc, &argv, NULL);
  g_autofree char *tmp = g_dir_make_tmp("armdyn-calnarrow-XXXXXX", NULL);
  AD_CHECK(tmp != NULL);
  if (!tmp)
    return ad_test_finish();
  GdkPixbuf *pb = gdk_pixbuf_new(GDK_COLORSPACE_RGB, FALSE, 8, 64, 48);
  gdk_pixbuf_fill(pb, 0x808080ff);
  g_autofree char *cam1 = g_build_filename(tmp, "cube-cam1.png", NULL);
  AD_CHECK(gdk_pixbuf_save(pb, cam1, "png", NULL, NULL));
  g_object_unref(pb);
  static const int widths[] = {460, 480, 520};
  for (gsize k = 0; k < G_N_ELEMENTS(widths); k++)
    test_narrow(cam1, widths[k]);
  ui_test_remove_tree(tmp);
  return ad_test_finish();
}
