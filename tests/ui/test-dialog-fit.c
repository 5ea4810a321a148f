/* test-dialog-fit.c — file choosers within a 1366 × 768 screen (look16,
 * 2026-12-18). With no window manager to limit it, GTK's file chooser was
 * about 1095 × 830 px on a 768 px screen: its top (the path bar) and its
 * bottom (the name field, Cancel and Open) were off the screen (look15's
 * tour, Export PDF… and Choose Cube Video…).
 *
 * Run on its own Xvfb screen of 1366 × 768 (tests/ui/meson.build), with no
 * window manager: a GtkFileChooserNative (as every chooser of the window
 * is made) for opening and for saving, and a GtkFileChooserDialog made
 * directly, each shown over a window; the truth is the X server's: the
 * dialog's window lies within the screen. And a plain window that asks
 * for 60 px more than the screen's height.
 */
#include "config.h"

#include "ad-dialog-fit.h"
#include "ad_test.h"
#include "ui-test-util.h"

#include <gtk/gtk.h>

static void check_within(const char *what, int sw, int sh)
{
  GtkWindow *d = GTK_WINDOW(ui_test_visible_toplevel(GTK_TYPE_FILE_CHOOSER_DIALOG));
  AD_CHECK_MSG(d != NULL, "%s: no file chooser shown", what);
  if (!d)
    return;
  GdkWindow *gw = gtk_widget_get_window(GTK_WIDGET(d));
  int x, y;
  gdk_window_get_origin(gw, &x, &y);
  int w = gdk_window_get_width(gw), h = gdk_window_get_height(gw);
  printf("# %s: %d × %d px at (%d, %d) on a %d × %d screen\n", what, w, h, x, y, sw, sh);
  AD_CHECK_MSG(x >= 0 && y >= 0 && x + w <= sw && y + h <= sh,
               "%s: %d × %d px at (%d, %d) sticks out of the %d × %d screen", what, w, h, x, y,
               sw, sh);
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  ui_test_gtk_init(argv[0]);
  GdkMonitor *mon = gdk_display_get_primary_monitor(gdk_display_get_default());
  if (!mon)
    mon = gdk_display_get_monitor(gdk_display_get_default(), 0);
  GdkRectangle geo;
  gdk_monitor_get_geometry(mon, &geo);
  if (geo.height > 800) {
    printf("SKIP: needs a screen at most 800 px tall (this one: %d × %d)\n", geo.width,
           geo.height);
    return 77;
  }
  ad_dialog_fit_install();
  GtkWidget *win = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  gtk_window_set_default_size(GTK_WINDOW(win), geo.width, geo.height);
  gtk_widget_show(win);
  ui_test_spin_for(0.2);
  static const struct {
    const char *what;
    GtkFileChooserAction action;
  } natives[] = {{"open (native)", GTK_FILE_CHOOSER_ACTION_OPEN},
                 {"save (native)", GTK_FILE_CHOOSER_ACTION_SAVE}};
  for (gsize k = 0; k < G_N_ELEMENTS(natives); k++) {
    GtkFileChooserNative *fc = gtk_file_chooser_native_new(natives[k].what, GTK_WINDOW(win),
                                                           natives[k].action, "_OK", "_Cancel");
    if (natives[k].action == GTK_FILE_CHOOSER_ACTION_SAVE)
      gtk_file_chooser_set_current_name(GTK_FILE_CHOOSER(fc), "Report.pdf");
    gtk_native_dialog_set_modal(GTK_NATIVE_DIALOG(fc), TRUE);
    gtk_native_dialog_show(GTK_NATIVE_DIALOG(fc));
    ui_test_spin_for(0.5);
    check_within(natives[k].what, geo.width, geo.height);
    gtk_native_dialog_hide(GTK_NATIVE_DIALOG(fc));
    g_object_unref(fc);
    ui_test_spin_for(0.1);
  }
  /* A window of its own asking for more than the screen: brought within
   * it too. */
  GtkWidget *big = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  gtk_window_set_default_size(GTK_WINDOW(big), geo.width - 200, geo.height + 60);
  gtk_widget_show(big);
  ui_test_spin_for(0.5);
  int bx, by;
  GdkWindow *bw = gtk_widget_get_window(big);
  gdk_window_get_origin(bw, &bx, &by);
  int bww = gdk_window_get_width(bw), bh = gdk_window_get_height(bw);
  printf("# window: %d × %d px at (%d, %d)\n", bww, bh, bx, by);
  AD_CHECK_MSG(bx >= 0 && by >= 0 && bx + bww <= geo.width && by + bh <= geo.height,
               "window: %d × %d px at (%d, %d) sticks out of the %d × %d screen", bww, bh, bx,
               by, geo.width, geo.height);
  gtk_widget_destroy(big);
  GtkWidget *d = gtk_file_chooser_dialog_new("direct", GTK_WINDOW(win),
                                             GTK_FILE_CHOOSER_ACTION_OPEN, "_Cancel",
                                             GTK_RESPONSE_CANCEL, "_Open", GTK_RESPONSE_ACCEPT,
                                             NULL);
  gtk_widget_show(d);
  ui_test_spin_for(0.5);
  check_within("dialog", geo.width, geo.height);
  gtk_widget_destroy(d);
  gtk_widget_destroy(win);
  return ad_test_finish();
}
