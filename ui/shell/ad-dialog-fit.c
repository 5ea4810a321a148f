/* ad-dialog-fit.c — file choosers kept within the screen (see the
 * header): an emission hook on every widget's "map" picks the file
 * chooser dialogs, and each is fitted to its monitor's work area once the
 * main loop is idle, after GTK gave it its own size on mapping.
 */
#include "config.h"

#include "ad-dialog-fit.h"

void ad_window_fit_area(GtkWindow *w, const GdkRectangle *area)
{
  int x, y, width, height;
  gtk_window_get_position(w, &x, &y);
  gtk_window_get_size(w, &width, &height);
  int fw = MIN(width, area->width), fh = MIN(height, area->height);
  int fx = CLAMP(x, area->x, area->x + area->width - fw);
  int fy = CLAMP(y, area->y, area->y + area->height - fh);
  if (fw != width || fh != height)
    gtk_window_resize(w, fw, fh);
  if (fx != x || fy != y)
    gtk_window_move(w, fx, fy);
}

static gboolean fit_later(gpointer data)
{
  GtkWidget *w = data;
  GdkWindow *gw = gtk_widget_get_window(w);
  if (gtk_widget_get_mapped(w) && gw) {
    GdkMonitor *m = gdk_display_get_monitor_at_window(gtk_widget_get_display(w), gw);
    GdkRectangle area;
    if (m) {
      gdk_monitor_get_workarea(m, &area);
      ad_window_fit_area(GTK_WINDOW(w), &area);
    }
  }
  g_object_unref(w);
  return G_SOURCE_REMOVE;
}

static gboolean on_any_map(GSignalInvocationHint *hint, guint n, const GValue *values,
                           gpointer data)
{
  (void)hint, (void)data;
  GObject *o = n > 0 ? g_value_get_object(&values[0]) : NULL;
  if (GTK_IS_FILE_CHOOSER_DIALOG(o))
    g_idle_add(fit_later, g_object_ref(o));
  return TRUE; /* stay installed */
}

void ad_dialog_fit_install(void)
{
  static gsize done = 0;
  if (!g_once_init_enter(&done))
    return;
  guint map = g_signal_lookup("map", GTK_TYPE_WIDGET);
  g_signal_add_emission_hook(map, 0, on_any_map, NULL, NULL);
  g_once_init_leave(&done, 1);
}
