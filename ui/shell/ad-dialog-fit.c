/* ad-dialog-fit.c — windows and file choosers kept within the screen (see
 * the header): an emission hook on every widget's "map" picks the
 * toplevel windows (not menus, popovers or tooltips), and each is fitted
 * to its monitor's work area once the main loop is idle, after GTK gave
 * it its own size on mapping.
 */
#include "config.h"

#include "ad-dialog-fit.h"

/* Measured on the X window, which holds the client-side decorations'
 * borders that gtk_window_get_size leaves out (the main window's 1120 ×
 * 768 px are a 1130 × 778 px window); moved by the same difference. */
void ad_window_fit_area(GtkWindow *w, const GdkRectangle *area)
{
  GdkWindow *gw = gtk_widget_get_window(GTK_WIDGET(w));
  if (!gw)
    return;
  int ox, oy, width, height;
  gdk_window_get_origin(gw, &ox, &oy);
  int xw = gdk_window_get_width(gw), xh = gdk_window_get_height(gw);
  gtk_window_get_size(w, &width, &height);
  int ew = MAX(0, xw - area->width), eh = MAX(0, xh - area->height);
  int tx = CLAMP(ox, area->x, area->x + area->width - (xw - ew));
  int ty = CLAMP(oy, area->y, area->y + area->height - (xh - eh));
  if (ew > 0 || eh > 0)
    gtk_window_resize(w, MAX(1, width - ew), MAX(1, height - eh));
  if (tx != ox || ty != oy) {
    int x, y;
    gtk_window_get_position(w, &x, &y);
    gtk_window_move(w, x + tx - ox, y + ty - oy);
  }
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
  if (GTK_IS_WINDOW(o) && gtk_window_get_window_type(GTK_WINDOW(o)) == GTK_WINDOW_TOPLEVEL)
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
