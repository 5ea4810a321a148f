/* test-report-zoom.c — the report preview's zoom (look11: at 1366 px the
 * Report step's preview is about 450 px wide, its text cannot be read, and
 * there was no zoom). The Report screen alone in a window of the size the
 * Session level gives it on a 1366 × 768 screen (1034 × 650 px).
 *
 * The truth is the preview's own pixels: the sheet is the only pure white
 * in it (drawn into an image surface, the whole drawing area, scrolled-off
 * parts included), so its width in px, against A4's 595.28 pt, is the
 * scale shown:
 *  - whole page (the default): the sheet fits the preview's height;
 *  - fit width: the sheet fills the preview's width but for its margins,
 *    at least 1 px a point (9 pt text at 9 px or more), and the page
 *    scrolls (the scroller's range is the sheet's height);
 *  - 100 %: 595.28 pt at the screen's resolution (1/72 in a point);
 *  - + and − on the preview step the zoom, the menu follows; zoomed, the
 *    wheel scrolls the page instead of turning it, and a new page is shown
 *    from its top.
 */
#include "config.h"

#include "ad-report-screen.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"

#include <gtk/gtk.h>
#include <math.h>

#define A4_W_PT 595.28
#define A4_H_PT 841.89

/* The pure-white sheet's extent in the drawing area (px); FALSE when none. */
static gboolean sheet(GtkWidget *pv, int *width, int *height)
{
  int w = gtk_widget_get_allocated_width(pv), h = gtk_widget_get_allocated_height(pv);
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t *cr = cairo_create(s);
  gtk_widget_draw(pv, cr);
  cairo_destroy(cr);
  cairo_surface_flush(s);
  const unsigned char *px = cairo_image_surface_get_data(s);
  int stride = cairo_image_surface_get_stride(s);
  int x0 = w, x1 = -1, y0 = h, y1 = -1;
  for (int y = 0; y < h; y++)
    for (int x = 0; x < w; x++) {
      guint32 p = *(const guint32 *)(const void *)(px + y * stride + 4 * x);
      if ((p & 0xffffff) != 0xffffff)
        continue;
      x0 = MIN(x0, x), x1 = MAX(x1, x), y0 = MIN(y0, y), y1 = MAX(y1, y);
    }
  cairo_surface_destroy(s);
  *width = x1 - x0 + 1;
  *height = y1 - y0 + 1;
  return x1 >= 0;
}

static void key(GtkWidget *w, guint keyval)
{
  GdkEvent *e = gdk_event_new(GDK_KEY_PRESS);
  e->key.window = g_object_ref(gtk_widget_get_window(w));
  e->key.keyval = keyval;
  gboolean handled = FALSE;
  g_signal_emit_by_name(w, "key-press-event", &e->key, &handled);
  AD_CHECK_MSG(handled, "key %s not handled", gdk_keyval_name(keyval));
  gdk_event_free(e);
}

static gboolean scroll_down(GtkWidget *w)
{
  GdkEvent *ev = gdk_event_new(GDK_SCROLL);
  ev->scroll.window = g_object_ref(gtk_widget_get_window(w));
  ev->scroll.direction = GDK_SCROLL_DOWN;
  gboolean handled = gtk_widget_event(w, ev);
  gdk_event_free(ev);
  return handled;
}

int main(int argc, char **argv)
{
  if (!ui_test_have_display())
    return 77;
  ui_test_gtk_init(argv[0]);
  (void)argc;
  g_autofree char *tmp = g_dir_make_tmp("armdyn-report-zoom-XXXXXX", NULL);
  g_autofree char *path = g_build_filename(tmp, "z.db", NULL);
  g_autoptr(GError) error = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  AD_CHECK(db != NULL);
  if (!db)
    return ad_test_finish();
  gint64 patient = ui_test_add_patient(db, "Zoom Test", "1970-01-01", AD_SEX_FEMALE, 60, 1.65,
                                       NULL);
  gint64 session = ui_test_add_session(db, patient, "2026-12-01", NULL);
  gint64 trial = ui_test_add_trial(db, session, AD_TRIAL_DYNAMIC, "reach", 60, 60, NULL);
  AD_CHECK_MSG(trial > 0 && ui_test_add_analysis(db, trial, "--test\n", 60, 60, &error) > 0,
               "trial %" G_GINT64_FORMAT ": %s", trial, error ? error->message : "");
  g_clear_error(&error);

  GtkWidget *screen = ad_report_screen_new();
  GtkWidget *win = ui_test_window_with(screen, 1034, 650);
  AD_CHECK(ad_step_screen_load(AD_STEP_SCREEN(screen), db, session, &error));
  ui_test_spin_for(0.4);
  AdReportScreen *rs = AD_REPORT_SCREEN(screen);
  guint pages = ad_report_screen_get_n_pages(rs);
  AD_CHECK_MSG(pages >= 2, "%u pages", pages);
  GtkWidget *pv = ui_test_find_by_name(screen, "Report preview");
  GtkWidget *sw = pv ? gtk_widget_get_ancestor(pv, GTK_TYPE_SCROLLED_WINDOW) : NULL;
  GtkWidget *menu = ui_test_find_by_name(screen, "Zoom of the report preview");
  AD_CHECK_MSG(pv && sw && menu && GTK_IS_COMBO_BOX(menu), "preview %p, scroller %p, zoom %p",
               (void *)pv, (void *)sw, (void *)menu);
  if (!pv || !sw || !menu)
    return ad_test_finish();
  int view_w = gtk_widget_get_allocated_width(sw), view_h = gtk_widget_get_allocated_height(sw);
  int w, h;

  /* Whole page: in view, as small as look11 saw it. */
  AD_CHECK(ad_report_screen_get_zoom(rs) == AD_REPORT_ZOOM_PAGE);
  AD_CHECK(sheet(pv, &w, &h));
  printf("whole page: sheet %d × %d px in a %d × %d px preview (%.2f px/pt)\n", w, h, view_w,
         view_h, w / A4_W_PT);
  AD_CHECK_MSG(h <= view_h && w < view_w / 1.4, "whole page: %d × %d px in %d × %d", w, h,
               view_w, view_h);

  /* + : fit width. */
  key(pv, GDK_KEY_plus);
  ui_test_spin_for(0.4);
  AD_CHECK(ad_report_screen_get_zoom(rs) == AD_REPORT_ZOOM_WIDTH);
  AD_CHECK(g_strcmp0(gtk_combo_box_get_active_id(GTK_COMBO_BOX(menu)), "width") == 0);
  view_w = gtk_widget_get_allocated_width(pv);
  AD_CHECK(sheet(pv, &w, &h));
  GtkAdjustment *va = gtk_scrolled_window_get_vadjustment(GTK_SCROLLED_WINDOW(sw));
  double range = gtk_adjustment_get_upper(va), page = gtk_adjustment_get_page_size(va);
  printf("fit width: sheet %d × %d px in %d px (%.2f px/pt); scrolls %.0f px of %.0f\n", w, h,
         view_w, w / A4_W_PT, range - page, range);
  AD_CHECK_MSG(w >= view_w - 40 && w <= view_w, "fit width: %d px in %d", w, view_w);
  AD_CHECK_MSG(w / A4_W_PT >= 1.0, "fit width: %.2f px a point", w / A4_W_PT);
  AD_CHECK_MSG(fabs(h - w * A4_H_PT / A4_W_PT) <= 3, "fit width: %d px high, want %.0f", h,
               w * A4_H_PT / A4_W_PT);
  AD_CHECK_MSG(range >= h && range - page > view_h / 2, "fit width: scrolls %.0f of %.0f px",
               range - page, range);
  /* The wheel scrolls (the scroller's), the page stays. */
  ad_report_screen_set_page(rs, 0);
  AD_CHECK_MSG(!scroll_down(pv) && ad_report_screen_get_page(rs) == 0,
               "fit width: the wheel turned the page");
  /* A new page from its top. */
  gtk_adjustment_set_value(va, 300);
  ad_report_screen_set_page(rs, 1);
  AD_CHECK_MSG(gtk_adjustment_get_value(va) == 0, "page 2 shown from %.0f px",
               gtk_adjustment_get_value(va));

  /* + : 100 %, the printed size at the screen's resolution. */
  key(pv, GDK_KEY_plus);
  ui_test_spin_for(0.4);
  AD_CHECK(ad_report_screen_get_zoom(rs) == AD_REPORT_ZOOM_ACTUAL);
  AD_CHECK(g_strcmp0(gtk_combo_box_get_active_id(GTK_COMBO_BOX(menu)), "actual") == 0);
  double dpi = gdk_screen_get_resolution(gtk_widget_get_screen(pv));
  dpi = dpi > 0 ? dpi : 96.0;
  AD_CHECK(sheet(pv, &w, &h));
  printf("100 %%: sheet %d × %d px at %.0f dpi (want %.1f px wide)\n", w, h, dpi,
         A4_W_PT * dpi / 72);
  AD_CHECK_MSG(fabs(w - A4_W_PT * dpi / 72) <= 2, "100 %%: %d px wide, want %.1f", w,
               A4_W_PT * dpi / 72);
  key(pv, GDK_KEY_plus); /* the largest stays */
  AD_CHECK(ad_report_screen_get_zoom(rs) == AD_REPORT_ZOOM_ACTUAL);

  /* − − : whole page again, the wheel turns pages. */
  key(pv, GDK_KEY_minus);
  key(pv, GDK_KEY_minus);
  ui_test_spin_for(0.4);
  AD_CHECK(ad_report_screen_get_zoom(rs) == AD_REPORT_ZOOM_PAGE);
  AD_CHECK(g_strcmp0(gtk_combo_box_get_active_id(GTK_COMBO_BOX(menu)), "page") == 0);
  AD_CHECK(sheet(pv, &w, &h));
  AD_CHECK_MSG(h <= gtk_widget_get_allocated_height(sw), "whole page again: %d px high", h);
  ad_report_screen_set_page(rs, 0);
  AD_CHECK(scroll_down(pv) && ad_report_screen_get_page(rs) == 1);
  /* The menu sets it too. */
  gtk_combo_box_set_active_id(GTK_COMBO_BOX(menu), "width");
  AD_CHECK(ad_report_screen_get_zoom(rs) == AD_REPORT_ZOOM_WIDTH);

  gtk_widget_destroy(win);
  ad_db_close(db);
  ui_test_remove_tree(tmp);
  return ad_test_finish();
}
