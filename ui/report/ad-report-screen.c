/* ad-report-screen.c — the Report step (ad-report-screen.h).
 *
 * The widgets never draw a page themselves: the preview's draw handler,
 * the print operation's draw-page and Export PDF… all call the one report
 * renderer (ad_report_doc_draw_page / ad_report_doc_write_pdf). The
 * document is rebuilt from the store after every save of the
 * recommendations, so the preview shows what will be printed.
 */
#include "config.h"

#include "ad-report-screen-private.h"

#include "ad-report-doc.h"
#include "ad-settings.h"

#include <glib/gi18n.h>

#define SAVE_DELAY_MS 700

static void step_screen_iface_init(AdStepScreenInterface *iface);

G_DEFINE_FINAL_TYPE_WITH_CODE(AdReportScreen, ad_report_screen, GTK_TYPE_BOX,
                              G_IMPLEMENT_INTERFACE(AD_TYPE_STEP_SCREEN, step_screen_iface_init))

GSettings *ad_report_screen_settings(void)
{
  GSettingsSchemaSource *src = g_settings_schema_source_get_default();
  g_autoptr(GSettingsSchema) schema = src ? g_settings_schema_source_lookup(src, APP_ID, TRUE)
                                          : NULL;
  return schema ? g_settings_new(APP_ID) : NULL;
}

/* The workshop of Preferences; empty when the schema is not installed. */
static void header_options(AdReportOptions *opt, gchar **name, gchar **address, gchar **logo)
{
  *name = *address = *logo = NULL;
  g_autoptr(GSettings) s = ad_report_screen_settings();
  if (s) {
    *name = g_settings_get_string(s, AD_SETTINGS_WORKSHOP_NAME);
    *address = g_settings_get_string(s, AD_SETTINGS_WORKSHOP_ADDRESS);
    *logo = g_settings_get_string(s, AD_SETTINGS_WORKSHOP_LOGO);
  }
  opt->workshop_name = *name;
  opt->workshop_address = *address;
  opt->logo_path = *logo;
  opt->printed_at_unix = -1;
}

static void update_controls(AdReportScreen *self)
{
  guint n = self->doc ? ad_report_doc_n_pages(self->doc) : 0;
  if (self->page >= n)
    self->page = n ? n - 1 : 0;
  g_autofree gchar *label = n ? g_strdup_printf(_("Page %u of %u"), self->page + 1, n)
                              : g_strdup("");
  gtk_label_set_text(self->page_label, label);
  gtk_widget_set_sensitive(self->prev_button, n > 0 && self->page > 0);
  gtk_widget_set_sensitive(self->next_button, n > 0 && self->page + 1 < n);
  gtk_widget_set_sensitive(self->print_button, n > 0);
  gtk_widget_set_sensitive(self->export_button, n > 0);
  GString *notes = g_string_new(NULL);
  const GPtrArray *w = self->doc ? ad_report_doc_warnings(self->doc) : NULL;
  for (guint i = 0; w && i < w->len; i++)
    g_string_append_printf(notes, "%s%s", notes->len ? "\n" : "", (const char *)w->pdata[i]);
  gtk_label_set_text(self->notes_label, notes->str);
  gtk_widget_set_visible(GTK_WIDGET(self->notes_label), notes->len > 0);
  g_string_free(notes, TRUE);
  gtk_widget_queue_draw(self->preview);
}

static void rebuild(AdReportScreen *self)
{
  g_clear_pointer(&self->doc, ad_report_doc_free);
  g_clear_pointer(&self->message, g_free);
  if (self->db) {
    AdReportOptions opt;
    g_autofree gchar *name = NULL, *address = NULL, *logo = NULL;
    header_options(&opt, &name, &address, &logo);
    GError *err = NULL;
    self->doc = ad_report_doc_load(self->db, self->session_id, NULL, 0, &opt, &err);
    if (!self->doc) {
      self->message = ad_report_screen_no_report_message(self, err);
      g_error_free(err);
    }
  }
  update_controls(self);
}

void ad_report_screen_set_page(AdReportScreen *self, guint page)
{
  g_return_if_fail(AD_IS_REPORT_SCREEN(self));
  guint n = ad_report_screen_get_n_pages(self), was = self->page;
  self->page = n ? MIN(page, n - 1) : 0;
  if (self->page != was)
    ad_report_preview_top(self); /* a new page is read from its top */
  update_controls(self);
}

static void on_prev(AdReportScreen *self)
{
  if (self->page > 0)
    ad_report_screen_set_page(self, self->page - 1);
}

static void on_next(AdReportScreen *self) { ad_report_screen_set_page(self, self->page + 1); }

static gboolean on_preview_key(GtkWidget *w, GdkEventKey *ev, AdReportScreen *self)
{
  switch (ev->keyval) {
  case GDK_KEY_Page_Up:
  case GDK_KEY_Left:
  case GDK_KEY_Up:
    on_prev(self);
    return TRUE;
  case GDK_KEY_Page_Down:
  case GDK_KEY_Right:
  case GDK_KEY_Down:
    on_next(self);
    return TRUE;
  case GDK_KEY_Home:
    ad_report_screen_set_page(self, 0);
    return TRUE;
  case GDK_KEY_End:
    ad_report_screen_set_page(self, G_MAXUINT);
    return TRUE;
  case GDK_KEY_plus:
  case GDK_KEY_equal:
  case GDK_KEY_KP_Add:
    ad_report_screen_set_zoom(self, MIN(self->zoom + 1, AD_REPORT_ZOOM_ACTUAL));
    return TRUE;
  case GDK_KEY_minus:
  case GDK_KEY_KP_Subtract:
    ad_report_screen_set_zoom(self, self->zoom > 0 ? self->zoom - 1 : AD_REPORT_ZOOM_PAGE);
    return TRUE;
  default:
    return FALSE;
  }
}

static gboolean on_preview_click(GtkWidget *w, GdkEventButton *ev, AdReportScreen *self)
{
  gtk_widget_grab_focus(w);
  return FALSE;
}

/* ---- recommendations ---------------------------------------------------- */

gboolean ad_report_screen_save_now(AdReportScreen *self, GError **error)
{
  g_return_val_if_fail(AD_IS_REPORT_SCREEN(self), FALSE);
  g_clear_handle_id(&self->save_source, g_source_remove);
  if (!self->db)
    return TRUE;
  GtkTextBuffer *buf = gtk_text_view_get_buffer(self->text);
  GtkTextIter a, b;
  gtk_text_buffer_get_bounds(buf, &a, &b);
  g_autofree gchar *text = gtk_text_buffer_get_text(buf, &a, &b, FALSE);
  /* Read the session fresh: only the recommendations change here. */
  g_autoptr(AdSession) s = ad_session_get(self->db, self->session_id, error);
  if (!s)
    return FALSE;
  g_free(s->recommendations);
  s->recommendations = *text ? g_steal_pointer(&text) : NULL;
  if (!ad_session_update(self->db, s, error)) {
    gtk_label_set_text(self->saved_label, _("The recommendations could not be saved"));
    return FALSE;
  }
  gtk_label_set_text(self->saved_label, _("All changes saved"));
  rebuild(self);
  return TRUE;
}

static gboolean save_later(gpointer data)
{
  AdReportScreen *self = data;
  self->save_source = 0;
  g_autoptr(GError) err = NULL;
  if (!ad_report_screen_save_now(self, &err))
    gtk_label_set_text(self->saved_label, err->message);
  return G_SOURCE_REMOVE;
}

static void on_text_changed(GtkTextBuffer *buf, AdReportScreen *self)
{
  if (self->loading || !self->db)
    return;
  gtk_label_set_text(self->saved_label, _("Saving…"));
  g_clear_handle_id(&self->save_source, g_source_remove);
  self->save_source = g_timeout_add(SAVE_DELAY_MS, save_later, self);
}

/* ---- AdStepScreen ------------------------------------------------------- */

static gboolean screen_load(AdStepScreen *screen, AdDb *db, gint64 session_id, GError **error)
{
  AdReportScreen *self = AD_REPORT_SCREEN(screen);
  if (self->db && self->save_source)
    ad_report_screen_save_now(self, NULL);
  g_autoptr(AdSession) s = ad_session_get(db, session_id, error);
  if (!s)
    return FALSE;
  self->db = db;
  if (self->session_id != session_id)
    self->page = 0;
  self->session_id = session_id;
  self->loading = TRUE;
  GtkTextBuffer *buf = gtk_text_view_get_buffer(self->text);
  gtk_text_buffer_set_text(buf, s->recommendations ? s->recommendations : "", -1);
  self->loading = FALSE;
  gtk_label_set_text(self->saved_label, "");
  rebuild(self);
  return TRUE;
}

static void screen_unload(AdStepScreen *screen)
{
  AdReportScreen *self = AD_REPORT_SCREEN(screen);
  if (self->save_source)
    ad_report_screen_save_now(self, NULL);
  self->db = NULL;
  g_clear_pointer(&self->doc, ad_report_doc_free);
  g_clear_pointer(&self->message, g_free);
  update_controls(self);
}

static void step_screen_iface_init(AdStepScreenInterface *iface)
{
  iface->load = screen_load;
  iface->unload = screen_unload;
}

guint ad_report_screen_get_n_pages(AdReportScreen *self)
{
  g_return_val_if_fail(AD_IS_REPORT_SCREEN(self), 0);
  return self->doc ? ad_report_doc_n_pages(self->doc) : 0;
}

guint ad_report_screen_get_page(AdReportScreen *self)
{
  g_return_val_if_fail(AD_IS_REPORT_SCREEN(self), 0);
  return self->page;
}

const char *ad_report_screen_get_message(AdReportScreen *self)
{
  g_return_val_if_fail(AD_IS_REPORT_SCREEN(self), NULL);
  return self->message;
}

static void ad_report_screen_dispose(GObject *object)
{
  AdReportScreen *self = AD_REPORT_SCREEN(object);
  if (self->db)
    screen_unload(AD_STEP_SCREEN(self));
  g_clear_handle_id(&self->save_source, g_source_remove);
  ad_report_preview_dispose(self);
  G_OBJECT_CLASS(ad_report_screen_parent_class)->dispose(object);
}

static void ad_report_screen_class_init(AdReportScreenClass *klass)
{
  G_OBJECT_CLASS(klass)->dispose = ad_report_screen_dispose;
}

static GtkWidget *named(GtkWidget *w, const char *accessible_name)
{
  atk_object_set_name(gtk_widget_get_accessible(w), accessible_name);
  return w;
}

static GtkWidget *build_side(AdReportScreen *self)
{
  GtkWidget *side = gtk_box_new(GTK_ORIENTATION_VERTICAL, 6);
  g_object_set(side, "margin", 12, "width-request", 340, NULL);
  GtkWidget *title = gtk_label_new(NULL);
  g_autofree gchar *t = g_strdup_printf("<b>%s</b>", _("Recommendations"));
  gtk_label_set_markup(GTK_LABEL(title), t);
  gtk_label_set_xalign(GTK_LABEL(title), 0);
  GtkWidget *hint = gtk_label_new(_("Printed at the end of the report, above the signature and "
                                    "date lines; saved with the session as you type."));
  gtk_label_set_line_wrap(GTK_LABEL(hint), TRUE);
  gtk_label_set_xalign(GTK_LABEL(hint), 0);
  gtk_label_set_max_width_chars(GTK_LABEL(hint), 40);
  gtk_style_context_add_class(gtk_widget_get_style_context(hint), "dim-label");
  self->text = GTK_TEXT_VIEW(gtk_text_view_new());
  gtk_text_view_set_wrap_mode(self->text, GTK_WRAP_WORD_CHAR);
  g_object_set(self->text, "left-margin", 6, "right-margin", 6, "top-margin", 6,
               "bottom-margin", 6, NULL);
  named(GTK_WIDGET(self->text), _("Recommendations"));
  g_signal_connect(gtk_text_view_get_buffer(self->text), "changed", G_CALLBACK(on_text_changed),
                   self);
  GtkWidget *sw = gtk_scrolled_window_new(NULL, NULL);
  gtk_scrolled_window_set_shadow_type(GTK_SCROLLED_WINDOW(sw), GTK_SHADOW_IN);
  gtk_widget_set_vexpand(sw, TRUE);
  gtk_container_add(GTK_CONTAINER(sw), GTK_WIDGET(self->text));
  self->saved_label = GTK_LABEL(gtk_label_new(""));
  gtk_label_set_xalign(self->saved_label, 0);
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->saved_label)),
                              "dim-label");
  self->notes_label = GTK_LABEL(gtk_label_new(""));
  gtk_label_set_line_wrap(self->notes_label, TRUE);
  gtk_label_set_xalign(self->notes_label, 0);
  gtk_label_set_max_width_chars(self->notes_label, 40);
  gtk_widget_set_no_show_all(GTK_WIDGET(self->notes_label), TRUE);
  GtkWidget *buttons = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  self->print_button = named(gtk_button_new_with_mnemonic(_("_Print…")), _("Print the report"));
  self->export_button =
      named(gtk_button_new_with_mnemonic(_("E_xport PDF…")), _("Export the report as PDF"));
  /* Not suggested here: the header bar's primary action is Export PDF… too. */
  g_signal_connect_swapped(self->print_button, "clicked", G_CALLBACK(ad_report_screen_on_print),
                           self);
  g_signal_connect_swapped(self->export_button, "clicked",
                           G_CALLBACK(ad_report_screen_export_dialog), self);
  gtk_box_pack_end(GTK_BOX(buttons), self->export_button, FALSE, FALSE, 0);
  gtk_box_pack_end(GTK_BOX(buttons), self->print_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(side), title, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(side), hint, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(side), sw, TRUE, TRUE, 0);
  gtk_box_pack_start(GTK_BOX(side), GTK_WIDGET(self->saved_label), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(side), GTK_WIDGET(self->notes_label), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(side), buttons, FALSE, FALSE, 6);
  return side;
}

/* Shown again after another step changed the store (a new analysis):
 * read the report again, so the preview never shows an old one. */
static void on_map(AdReportScreen *self)
{
  if (self->db && !self->save_source)
    rebuild(self);
}

static void ad_report_screen_init(AdReportScreen *self)
{
  gtk_orientable_set_orientation(GTK_ORIENTABLE(self), GTK_ORIENTATION_HORIZONTAL);
  GtkWidget *left = gtk_box_new(GTK_ORIENTATION_VERTICAL, 0);
  gtk_widget_set_hexpand(left, TRUE);
  self->preview = named(gtk_drawing_area_new(), _("Report preview"));
  gtk_widget_set_can_focus(self->preview, TRUE);
  gtk_widget_add_events(self->preview,
                        GDK_KEY_PRESS_MASK | GDK_BUTTON_PRESS_MASK | GDK_SCROLL_MASK);
  gtk_widget_set_vexpand(self->preview, TRUE);
  gtk_widget_set_size_request(self->preview, 300, 400);
  g_signal_connect(self->preview, "draw", G_CALLBACK(ad_report_preview_draw), self);
  g_signal_connect(self->preview, "key-press-event", G_CALLBACK(on_preview_key), self);
  g_signal_connect(self->preview, "button-press-event", G_CALLBACK(on_preview_click), self);
  g_signal_connect(self->preview, "scroll-event", G_CALLBACK(ad_report_screen_on_scroll), self);
  GtkWidget *nav = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  gtk_widget_set_halign(nav, GTK_ALIGN_CENTER);
  g_object_set(nav, "margin-bottom", 8, NULL);
  self->prev_button = named(gtk_button_new_from_icon_name("go-previous-symbolic",
                                                          GTK_ICON_SIZE_BUTTON),
                            _("Previous page"));
  self->next_button =
      named(gtk_button_new_from_icon_name("go-next-symbolic", GTK_ICON_SIZE_BUTTON),
            _("Next page"));
  gtk_widget_set_tooltip_text(self->prev_button, _("Previous page (Page Up)"));
  gtk_widget_set_tooltip_text(self->next_button, _("Next page (Page Down)"));
  self->page_label = GTK_LABEL(gtk_label_new(""));
  gtk_label_set_width_chars(self->page_label, 14);
  g_signal_connect_swapped(self->prev_button, "clicked", G_CALLBACK(on_prev), self);
  g_signal_connect_swapped(self->next_button, "clicked", G_CALLBACK(on_next), self);
  gtk_box_pack_start(GTK_BOX(nav), self->prev_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(nav), GTK_WIDGET(self->page_label), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(nav), self->next_button, FALSE, FALSE, 0);
  GtkWidget *scroller = ad_report_preview_build(self);
  gtk_box_pack_start(GTK_BOX(nav), GTK_WIDGET(self->zoom_combo), FALSE, FALSE, 12);
  gtk_box_pack_start(GTK_BOX(left), scroller, TRUE, TRUE, 0);
  gtk_box_pack_start(GTK_BOX(left), nav, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(self), left, TRUE, TRUE, 0);
  gtk_box_pack_start(GTK_BOX(self), gtk_separator_new(GTK_ORIENTATION_VERTICAL), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(self), build_side(self), FALSE, FALSE, 0);
  gtk_widget_show_all(GTK_WIDGET(self));
  g_signal_connect(self, "map", G_CALLBACK(on_map), NULL);
  update_controls(self);
}

GtkWidget *ad_report_screen_new(void)
{
  return g_object_new(AD_TYPE_REPORT_SCREEN, NULL);
}
