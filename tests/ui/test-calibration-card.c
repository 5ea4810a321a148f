/* test-calibration-card.c — one camera's calibration card (ui/calibration)
 * under Xvfb, for the acceptance review's L3:
 * - the file chooser's guess of this camera's cube video, on folders made
 *   here (the other camera's name with its number changed; else a name
 *   saying this camera, a cube's first; never the other camera's file);
 * - the other camera's video chosen again is refused, with a message
 *   naming the camera, even by another path to the same file;
 * - a hidden "next" point is skipped (the Skip button, the S key, Delete
 *   with nothing selected): it is excluded, unclicked, and the next click
 *   goes to the point after it in the clicking order read off the table.
 */
#include "config.h"

#include "ad-calibration-card.h"
#include "ad-cube-sketch.h"
#include "ad-video-view.h"
#include "ad_test.h"
#include "ui-test-util.h"

#include <glib/gi18n.h>
#include <glib/gstdio.h>
#include <gtk/gtk.h>
#include <math.h>
#include <string.h>

static void touch(const char *dir, const char *name)
{
  g_autofree char *p = g_build_filename(dir, name, NULL);
  AD_CHECK(g_file_set_contents(p, "x", 1, NULL));
}

static void check_guess(const char *dir, int camera, const char *other, const char *want)
{
  g_autofree char *other_path = other ? g_build_filename(dir, other, NULL) : NULL;
  g_autofree char *got = ad_calibration_guess_video(dir, camera, other_path);
  g_autofree char *base = got ? g_path_get_basename(got) : NULL;
  AD_CHECK_MSG(g_strcmp0(base, want) == 0, "camera %d, other %s: guessed %s, want %s",
               camera + 1, other ? other : "(none)", base ? base : "(none)",
               want ? want : "(none)");
}

static void test_guess(const char *tmp)
{
  g_autofree char *a = g_build_filename(tmp, "a", NULL);
  g_mkdir(a, 0700);
  touch(a, "cube-cam1.mp4");
  touch(a, "cube-cam2.mp4");
  touch(a, "dynamic-cam2.mp4");
  touch(a, "static-cam1.mp4");
  touch(a, "cam2-notes.txt");
  check_guess(a, 1, "cube-cam1.mp4", "cube-cam2.mp4");
  check_guess(a, 0, "cube-cam2.mp4", "cube-cam1.mp4");
  check_guess(a, 1, NULL, "cube-cam2.mp4"); /* a cube's before a trial's */
  check_guess(a, 1, "static-cam1.mp4", "cube-cam2.mp4"); /* no twin: a cube's first */
  /* Only camera 1's file there: nothing is preselected for camera 2. */
  g_autofree char *b = g_build_filename(tmp, "b", NULL);
  g_mkdir(b, 0700);
  touch(b, "cube-cam1.mp4");
  touch(b, "readme.txt");
  check_guess(b, 1, "cube-cam1.mp4", NULL);
  check_guess(b, 1, NULL, NULL);
  /* Other spellings; "cam12" is neither camera 1 nor 2. */
  g_autofree char *c = g_build_filename(tmp, "c", NULL);
  g_mkdir(c, 0700);
  touch(c, "Calib_Camera_1.MOV");
  touch(c, "Calib_Camera_2.MOV");
  touch(c, "cam12.mp4");
  check_guess(c, 1, "Calib_Camera_1.MOV", "Calib_Camera_2.MOV");
  check_guess(c, 0, NULL, "Calib_Camera_1.MOV");
  g_autofree char *d = g_build_filename(tmp, "d", NULL);
  g_mkdir(d, 0700);
  touch(d, "cam12.mp4");
  check_guess(d, 0, NULL, NULL);
  check_guess(d, 1, NULL, NULL);
}

static gboolean label_has(GtkWidget *w, gconstpointer text)
{
  return GTK_IS_LABEL(w) && strstr(gtk_label_get_text(GTK_LABEL(w)), text) != NULL;
}

static gboolean button_labelled(GtkWidget *w, gconstpointer text)
{
  return GTK_IS_BUTTON(w) && g_strcmp0(gtk_button_get_label(GTK_BUTTON(w)), text) == 0;
}

static gboolean opened(gpointer card)
{
  return ui_test_find(card, label_has, "Next: point") != NULL;
}

/* The table's rows in order: point index and state. */
static int table_rows(GtkWidget *card, int *point, char state[][16], int max)
{
  GtkTreeView *tv = GTK_TREE_VIEW(ui_test_find_typed(card, GTK_TYPE_TREE_VIEW, NULL));
  GtkTreeModel *m = gtk_tree_view_get_model(tv);
  GtkTreeIter it;
  int n = 0;
  for (gboolean ok = gtk_tree_model_get_iter_first(m, &it); ok && n < max;
       ok = gtk_tree_model_iter_next(m, &it), n++) {
    g_autofree char *st = NULL;
    gtk_tree_model_get(m, &it, 0, &point[n], 5, &st, -1);
    g_strlcpy(state[n], st ? st : "", 16);
  }
  return n;
}

static int next_point(GtkWidget *card)
{
  int point[64];
  char state[64][16];
  int n = table_rows(card, point, state, 64);
  for (int k = 0; k < n; k++)
    if (strcmp(state[k], "next") == 0)
      return point[k];
  return -1;
}

static void send_key(GtkWidget *w, guint keyval)
{
  GdkEvent *e = gdk_event_new(GDK_KEY_PRESS);
  e->key.window = g_object_ref(gtk_widget_get_window(w));
  e->key.keyval = keyval;
  e->key.state = 0;
  gboolean handled = FALSE;
  g_signal_emit_by_name(w, "key-press-event", &e->key, &handled);
  AD_CHECK_MSG(handled, "key %s not handled", gdk_keyval_name(keyval));
  gdk_event_free(e);
}

static void test_card(const char *tmp)
{
  /* Two pictures of a "cube": grey 640 × 480. */
  GdkPixbuf *pb = gdk_pixbuf_new(GDK_COLORSPACE_RGB, FALSE, 8, 640, 480);
  gdk_pixbuf_fill(pb, 0x808080ff);
  g_autofree char *cam1 = g_build_filename(tmp, "cube-cam1.png", NULL);
  g_autofree char *cam2 = g_build_filename(tmp, "cube-cam2.png", NULL);
  AD_CHECK(gdk_pixbuf_save(pb, cam1, "png", NULL, NULL));
  AD_CHECK(gdk_pixbuf_save(pb, cam2, "png", NULL, NULL));
  g_object_unref(pb);

  GtkWidget *win = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  gtk_window_set_default_size(GTK_WINDOW(win), 900, 800);
  GtkWidget *w = ad_calibration_card_new(1); /* camera 2 */
  AdCalibrationCard *card = AD_CALIBRATION_CARD(w);
  gtk_container_add(GTK_CONTAINER(win), w);
  const char *ids[8] = {"1", "2", "3", "4", "5", "6", "7", "8"};
  double xyz[24];
  for (int i = 0; i < 8; i++) {
    xyz[3 * i] = (i & 1) ? 0.5 : 0.0;
    xyz[3 * i + 1] = (i & 2) ? 0.5 : 0.0;
    xyz[3 * i + 2] = (i & 4) ? 0.5 : 0.0;
  }
  ad_calibration_card_set_cube(card, 8, ids, xyz);
  gtk_widget_show_all(win);
  ui_test_spin_for(0.2);

  /* Camera 1's picture, by another path, is refused for camera 2. */
  ad_calibration_card_set_other_video(card, cam1);
  g_autofree char *again = g_build_filename(tmp, ".", "cube-cam1.png", NULL);
  AD_CHECK(!ad_calibration_card_choose_video(card, again));
  AD_CHECK(ad_calibration_card_get_video(card) == NULL);
  AD_CHECK_MSG(ui_test_find(w, label_has, "is camera 1's cube video") != NULL,
               "no message naming camera 1");
  /* Its own is taken. */
  AD_CHECK(ad_calibration_card_choose_video(card, cam2));
  AD_CHECK(g_strcmp0(ad_calibration_card_get_video(card), cam2) == 0);
  ui_test_spin_until(opened, w, 10);
  AD_CHECK(opened(w));

  /* The clicking order, from the table before anything is placed. */
  int order[8];
  char state[8][16];
  AD_CHECK(table_rows(w, order, state, 8) == 8);
  AD_CHECK_MSG(next_point(w) == order[0], "next %d, first in order %d", next_point(w), order[0]);
  /* The cube sketch has a name for a screen reader, and names the next point. */
  GtkWidget *sketch = ui_test_find_typed(w, AD_TYPE_CUBE_SKETCH, NULL);
  AtkObject *sk = sketch ? gtk_widget_get_accessible(sketch) : NULL;
  g_autofree char *want_next = g_strdup_printf("Next: point %s", ids[order[0]]);
  AD_CHECK_MSG(sk && g_strcmp0(atk_object_get_name(sk), "Sketch of the calibration cube") == 0,
               "sketch name: %s", sk ? atk_object_get_name(sk) : "(no sketch)");
  AD_CHECK_MSG(sk && g_strcmp0(atk_object_get_description(sk), want_next) == 0,
               "sketch description: %s", sk ? atk_object_get_description(sk) : "(no sketch)");

  /* Skip the first with the button (the "next" point is hidden). */
  GtkWidget *skip = ui_test_find(w, button_labelled, "Skip");
  AD_CHECK(skip != NULL && gtk_widget_is_sensitive(skip));
  if (!skip)
    return;
  gtk_button_clicked(GTK_BUTTON(skip));
  AD_CHECK(next_point(w) == order[1]);
  /* The second with S, the third with Delete (nothing selected). */
  GtkWidget *view = ui_test_find_typed(w, AD_TYPE_VIDEO_VIEW, NULL);
  AD_CHECK(view != NULL);
  if (!view)
    return;
  send_key(view, GDK_KEY_s);
  AD_CHECK(next_point(w) == order[2]);
  send_key(view, GDK_KEY_Delete);
  AD_CHECK(next_point(w) == order[3]);
  /* A click now places the fourth point, not a skipped one. */
  g_signal_emit_by_name(view, "image-clicked", 123.0, 234.0, (guint)GDK_BUTTON_PRIMARY,
                        (GdkModifierType)0);
  const double *uv = ad_calibration_card_get_clicks(card);
  const gboolean *ex = ad_calibration_card_get_excluded(card);
  for (int k = 0; k < 3; k++)
    AD_CHECK_MSG(ex[order[k]] && isnan(uv[2 * order[k]]), "point %s: excluded %d, u %g",
                 ids[order[k]], ex[order[k]], uv[2 * order[k]]);
  AD_CHECK_MSG(!ex[order[3]] && fabs(uv[2 * order[3]] - 123.0) < 3.5 &&
                   fabs(uv[2 * order[3] + 1] - 234.0) < 3.5,
               "point %s at %g, %g", ids[order[3]], uv[2 * order[3]], uv[2 * order[3] + 1]);
  AD_CHECK(ad_calibration_card_get_n_used(card) == 1);
  AD_CHECK(next_point(w) == order[4]);
  table_rows(w, order, state, 8);
  for (int k = 0; k < 3; k++)
    AD_CHECK(strcmp(state[k], "excluded") == 0);
  AD_CHECK(strcmp(state[3], "placed") == 0);
  gtk_widget_destroy(win);
}

int main(int argc, char **argv)
{
  gtk_test_init(&argc, &argv, NULL);
  g_autofree char *tmp = g_dir_make_tmp("armdyn-calcard-XXXXXX", NULL);
  AD_CHECK(tmp != NULL);
  if (!tmp)
    return ad_test_finish();
  test_guess(tmp);
  test_card(tmp);
  ui_test_remove_tree(tmp);
  return ad_test_finish();
}
