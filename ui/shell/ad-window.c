/* ad-window.c — the main window: notifications, Analyse, actions, instance.
 *
 * The window owns the one AdDb of the GUI (opened in a worker thread, then
 * used on the main thread only) and moves between the levels of UI.md.
 * The win.* actions are what the header bar, the menus, the accelerators
 * and the tests use; each level sets the one primary (suggested) action.
 * The patient and session actions are in ad-window-records.c, the
 * database actions (open, new, recent, check) in ad-window-database.c,
 * opening the store in ad-window-open.c, the levels and the header bar in
 * ad-window-levels.c.
 */
#include "config.h"

#include "ad-window-private.h"

#include "ad-analyse-job.h"
#include "ad-format.h"
#include "ad-message.h"
#include "ad-patient-page.h"
#include "ad-report-screen.h"
#include "ad-session-state.h"
#include "ad-settings.h"

#include <glib/gi18n.h>

/* How long an in-app notification stays (s). */
#define AD_NOTIFICATION_SECONDS 6

G_DEFINE_FINAL_TYPE(AdWindow, ad_window, GTK_TYPE_APPLICATION_WINDOW)

/* ---- notifications ------------------------------------------------------ */

static gboolean hide_notification(gpointer user_data)
{
  AdWindow *self = user_data;
  self->notification_timeout = 0;
  gtk_revealer_set_reveal_child(self->notification_revealer, FALSE);
  return G_SOURCE_REMOVE;
}

static void on_notification_dismiss(AdWindow *self, GtkButton *button)
{
  g_clear_handle_id(&self->notification_timeout, g_source_remove);
  gtk_revealer_set_reveal_child(self->notification_revealer, FALSE);
}

void ad_window_notify(AdWindow *self, const char *text)
{
  g_return_if_fail(AD_IS_WINDOW(self));
  gtk_label_set_text(self->notification_label, text);
  gtk_widget_queue_resize(GTK_WIDGET(self->notification_revealer)); /* on_overlay_child_position */
  gtk_revealer_set_reveal_child(self->notification_revealer, TRUE);
  g_clear_handle_id(&self->notification_timeout, g_source_remove);
  self->notification_timeout =
      g_timeout_add_seconds(AD_NOTIFICATION_SECONDS, hide_notification, self);
}

/* Where the notification goes. On the Session level the top of the page
 * holds each step's own controls — the Trial selector of the Results
 * screen (covered at 1366 px), the report's first page — so it goes to
 * the sidebar, in the free space under the steps and above Edit
 * Session…; on the other levels, top centre under the header bar (the
 * GTK in-app notification's place, UI.md). FALSE: the overlay's own
 * placement (halign/valign of the template). */
static gboolean on_overlay_child_position(GtkOverlay *overlay, GtkWidget *child,
                                          GdkRectangle *rect, AdWindow *self)
{
  if (child != GTK_WIDGET(self->notification_revealer) || !self->session_page ||
      gtk_stack_get_visible_child(self->stack) != GTK_WIDGET(self->session_page))
    return FALSE;
  GList *parts = gtk_container_get_children(GTK_CONTAINER(self->session_page));
  GtkWidget *sidebar = parts ? parts->data : NULL;
  g_list_free(parts);
  if (!sidebar || !GTK_IS_CONTAINER(sidebar) || !gtk_widget_get_mapped(sidebar))
    return FALSE;
  GList *rows = gtk_container_get_children(GTK_CONTAINER(sidebar));
  GtkWidget *below = rows ? g_list_last(rows)->data : NULL; /* Edit Session… */
  g_list_free(rows);
  GtkAllocation sa, ba;
  gtk_widget_get_allocation(sidebar, &sa);
  int x, y, bottom;
  if (!gtk_widget_translate_coordinates(sidebar, GTK_WIDGET(overlay), 0, 0, &x, &y))
    return FALSE;
  bottom = y + sa.height;
  if (below) {
    gtk_widget_get_allocation(below, &ba);
    bottom = y + (ba.y - sa.y) - gtk_widget_get_margin_top(below);
  }
  int margin = 12, nat_w, nat_h;
  gtk_widget_get_preferred_width(child, NULL, &nat_w);
  rect->width = MAX(1, MIN(nat_w, sa.width - 2 * margin));
  gtk_widget_get_preferred_height_for_width(child, rect->width, NULL, &nat_h);
  rect->height = nat_h;
  rect->x = x + margin;
  rect->y = MAX(y, bottom - margin - rect->height);
  return TRUE;
}

const char *ad_window_get_notification(AdWindow *self)
{
  g_return_val_if_fail(AD_IS_WINDOW(self), NULL);
  if (!gtk_revealer_get_reveal_child(self->notification_revealer))
    return NULL;
  return gtk_label_get_text(self->notification_label);
}

static void on_patient_activated(AdPatientList *list, gint64 id, AdWindow *self)
{
  ad_window_show_patient(self, id);
}

static void on_session_activated(AdPatientPage *page, gint64 id, AdWindow *self)
{
  ad_window_show_session(self, id);
}

typedef struct {
  AdWindow *window;
  gint64 session_id;
  gint64 patient_id;
} SessionDeleteRequest;

static void on_session_delete_confirmed(gboolean confirmed, gpointer user_data)
{
  SessionDeleteRequest *r = user_data;
  if (confirmed && r->window->db) {
    g_autoptr(GError) error = NULL;
    if (ad_session_delete(r->window->db, r->session_id, &error)) {
      ad_window_show_patient(r->window, r->patient_id);
      ad_window_notify(r->window, _("Session deleted"));
    } else {
      ad_show_error(GTK_WINDOW(r->window), _("Cannot Delete the Session"), error);
    }
  }
  g_object_unref(r->window);
  g_free(r);
}

static void on_session_delete_requested(AdPatientPage *page, gint64 id, AdWindow *self)
{
  if (!self->db)
    return;
  g_autoptr(GError) error = NULL;
  g_autoptr(AdSession) s = ad_session_get(self->db, id, &error);
  AdDbCounts counts = {0};
  if (!s || !ad_session_count_contents(self->db, id, &counts, &error)) {
    ad_show_error(GTK_WINDOW(self), _("Cannot Delete the Session"), error);
    return;
  }
  g_autofree char *date = ad_format_date(s->date);
  g_autofree char *what = ad_db_counts_describe(&counts);
  /* Translators: %s is the session's date. */
  g_autofree char *question = g_strdup_printf(_("Delete the session of %s?"), date);
  /* Translators: %s lists what goes with the session, e.g. "2 trials, 1 analysis". */
  g_autofree char *detail =
      what && *what ? g_strdup_printf(_("Deleted with the session: %s. This cannot be undone."),
                                      what)
                    : g_strdup(_("The session holds nothing yet. This cannot be undone."));
  SessionDeleteRequest *r = g_new0(SessionDeleteRequest, 1);
  r->window = g_object_ref(self);
  r->session_id = id;
  r->patient_id = s->patient_id;
  ad_confirm_destructive(GTK_WINDOW(self), question, detail, _("_Delete"),
                         on_session_delete_confirmed, r);
}

AdPatientList *ad_window_get_patient_list(AdWindow *self)
{
  g_return_val_if_fail(AD_IS_WINDOW(self), NULL);
  return self->patient_list;
}

AdSessionPage *ad_window_get_session_page(AdWindow *self)
{
  g_return_val_if_fail(AD_IS_WINDOW(self), NULL);
  return self->session_page;
}

AdWorkerBar *ad_window_get_worker_bar(AdWindow *self)
{
  g_return_val_if_fail(AD_IS_WINDOW(self), NULL);
  return self->worker_bar;
}

static void on_go_back(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  ad_window_go_back(AD_WINDOW(user_data));
}

static void on_close(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  gtk_window_close(GTK_WINDOW(user_data));
}

/* Analyse is possible once the cameras are calibrated and a static and a
 * dynamic trial are digitised, even in part (ad_session_state_can_analyse),
 * the Analysis step does not need attention (a static marker never placed
 * in two cameras: ad-session-state.c) and no job runs. It is the suggested
 * action until the session is analysed (it stayed blue after). */
void ad_window_update_analyse(AdWindow *self)
{
  gboolean session = g_strcmp0(gtk_stack_get_visible_child_name(self->stack), "session") == 0;
  AdSessionPage *sp = self->session_page;
  gboolean ready = session && self->db && !ad_worker_bar_is_busy(self->worker_bar) &&
                   ad_session_state_can_analyse(
                       ad_session_page_get_step_state(sp, AD_STEP_CALIBRATION),
                       ad_session_page_get_step_state(sp, AD_STEP_STATIC_TRIAL),
                       ad_session_page_get_step_state(sp, AD_STEP_DYNAMIC_TRIALS)) &&
                   ad_session_page_get_step_state(sp, AD_STEP_ANALYSIS) != AD_STEP_STATE_ATTENTION;
  ad_window_enable(self, "analyse", ready);
  GtkStyleContext *style = gtk_widget_get_style_context(GTK_WIDGET(self->primary_button));
  if (session && g_strcmp0(gtk_actionable_get_action_name(GTK_ACTIONABLE(self->primary_button)),
                           "win.analyse") == 0 &&
      ad_session_page_get_step_state(sp, AD_STEP_ANALYSIS) == AD_STEP_STATE_DONE)
    gtk_style_context_remove_class(style, "suggested-action");
  else
    gtk_style_context_add_class(style, "suggested-action");
  gboolean calibrated =
      session && ad_session_page_get_step_state(sp, AD_STEP_CALIBRATION) == AD_STEP_STATE_DONE;
  /* The tooltip is Analyse's only while the primary button is Analyse:
   * on the Report step it is Export PDF… (it kept Analyse's words after
   * each change of the steps' states, e.g. after an export). */
  if (session && g_strcmp0(gtk_actionable_get_action_name(GTK_ACTIONABLE(self->primary_button)),
                           "win.analyse") == 0)
    gtk_widget_set_tooltip_text(GTK_WIDGET(self->primary_button),
                                ready || ad_worker_bar_is_busy(self->worker_bar)
                                    ? _("Reconstruct and analyse every trial of the session")
                                : calibrated ? _("Digitise a static and a dynamic trial first")
                                             : _("Calibrate the cameras and digitise a trial first"));
}

static void on_analysed(GObject *source, GAsyncResult *result, gpointer user_data)
{
  AdWindow *self = AD_WINDOW(user_data);
  g_autoptr(GError) error = NULL;
  guint n = ad_analyse_job_finish(AD_WORKER_BAR(source), result, &error);
  if (!n && !g_error_matches(error, G_IO_ERROR, G_IO_ERROR_CANCELLED))
    ad_show_error(GTK_WINDOW(self), _("The session could not be analysed"), error);
  g_autoptr(GError) refresh = NULL;
  if (self->db && !ad_session_page_refresh_states(self->session_page, &refresh))
    g_warning("cannot read the session's steps again: %s", refresh->message);
  if (n) {
    ad_session_page_show_step(self->session_page, AD_STEP_ANALYSIS);
    /* Translators: in-app notification after the Analyse action */
    g_autofree char *text = g_strdup_printf(
        ngettext("Analysis done — %u trial", "Analysis done — %u trials", n), n);
    ad_window_notify(self, text);
  }
  ad_window_update_analyse(self);
  g_object_unref(self);
}

static void on_analyse(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  AdWindow *self = AD_WINDOW(user_data);
  const AdSession *s = ad_session_page_get_session(self->session_page);
  const AdPatient *p = ad_session_page_get_patient(self->session_page);
  if (!self->db || !s || !p)
    return;
  if (ad_analyse_job_start(self->worker_bar, ad_db_get_path(self->db), s->id, p, on_analysed,
                           g_object_ref(self)))
    ad_window_update_analyse(self);
  else
    g_object_unref(self);
}

static void on_export_report(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  AdWindow *self = user_data;
  GtkWidget *report = ad_session_page_get_step_widget(self->session_page, AD_STEP_REPORT);
  if (AD_IS_REPORT_SCREEN(report))
    ad_report_screen_export_dialog(AD_REPORT_SCREEN(report));
}

static void on_show_menu(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  AdWindow *self = user_data;
  gtk_toggle_button_set_active(GTK_TOGGLE_BUTTON(self->menu_button),
                               !gtk_toggle_button_get_active(GTK_TOGGLE_BUTTON(self->menu_button)));
}

static const GActionEntry win_entries[] = {
    {.name = "go-back", .activate = on_go_back},
    {.name = "analyse", .activate = on_analyse},
    {.name = "export-report", .activate = on_export_report},
    {.name = "close", .activate = on_close},
    {.name = "show-menu", .activate = on_show_menu},
};

/* ---- recent files and geometry ------------------------------------------ */

static void rebuild_recent(AdWindow *self)
{
  g_menu_remove_all(self->recent_section);
  g_auto(GStrv) recent = g_settings_get_strv(self->settings, AD_SETTINGS_RECENT_DATABASES);
  for (int i = 0; recent[i]; i++) {
    g_autofree char *base = g_path_get_basename(recent[i]);
    g_autoptr(GMenuItem) item = g_menu_item_new(base, NULL);
    g_menu_item_set_action_and_target_value(item, "win.open-recent",
                                            g_variant_new_string(recent[i]));
    g_menu_append_item(self->recent_section, item);
  }
  if (!recent[0]) {
    g_autoptr(GMenuItem) item = g_menu_item_new(_("No recent databases"), "win.none");
    g_menu_append_item(self->recent_section, item);
  }
}

static void on_recent_changed(GSettings *settings, const char *key, AdWindow *self)
{
  rebuild_recent(self);
}

static gboolean on_key_press(GtkWidget *widget, GdkEventKey *event)
{
  AdWindow *self = AD_WINDOW(widget);
  /* Accelerators and the focused widget first (an entry keeps its keys);
   * what is left on the Patients level goes to the search. */
  if (GTK_WIDGET_CLASS(ad_window_parent_class)->key_press_event(widget, event))
    return GDK_EVENT_STOP;
  if (g_strcmp0(gtk_stack_get_visible_child_name(self->stack), "patients") == 0)
    return ad_patient_list_handle_key(self->patient_list, (GdkEvent *)event);
  return GDK_EVENT_PROPAGATE;
}

static gboolean on_delete_event(GtkWidget *widget, GdkEventAny *event)
{
  AdWindow *self = AD_WINDOW(widget);
  gboolean maximized = gtk_window_is_maximized(GTK_WINDOW(self));
  g_settings_set_boolean(self->settings, AD_SETTINGS_WINDOW_MAXIMIZED, maximized);
  if (!maximized) {
    int w, h;
    gtk_window_get_size(GTK_WINDOW(self), &w, &h);
    g_settings_set_int(self->settings, AD_SETTINGS_WINDOW_WIDTH, w);
    g_settings_set_int(self->settings, AD_SETTINGS_WINDOW_HEIGHT, h);
  }
  return GTK_WIDGET_CLASS(ad_window_parent_class)->delete_event
             ? GTK_WIDGET_CLASS(ad_window_parent_class)->delete_event(widget, event)
             : FALSE;
}

/* ---- GObject ------------------------------------------------------------ */

static void ad_window_dispose(GObject *object)
{
  AdWindow *self = AD_WINDOW(object);
  g_clear_handle_id(&self->notification_timeout, g_source_remove);
  if (self->patient_list)
    ad_patient_list_set_db(self->patient_list, NULL);
  if (self->session_page)
    ad_session_page_unload(self->session_page);
  g_clear_pointer(&self->db, ad_db_close);
  if (self->settings)
    g_signal_handlers_disconnect_by_data(self->settings, self);
  g_clear_object(&self->settings);
  G_OBJECT_CLASS(ad_window_parent_class)->dispose(object);
}

static void ad_window_class_init(AdWindowClass *klass)
{
  GtkWidgetClass *wc = GTK_WIDGET_CLASS(klass);
  G_OBJECT_CLASS(klass)->dispose = ad_window_dispose;
  wc->delete_event = on_delete_event;
  wc->key_press_event = on_key_press;

  g_type_ensure(AD_TYPE_WORKER_BAR);
  g_type_ensure(AD_TYPE_PATIENT_LIST);
  g_type_ensure(AD_TYPE_PATIENT_PAGE);
  g_type_ensure(AD_TYPE_SESSION_PAGE);
  gtk_widget_class_set_template_from_resource(wc, APP_RESOURCE_PATH "/ui/ad-window.ui");
#define BIND(name) gtk_widget_class_bind_template_child(wc, AdWindow, name)
  BIND(header_bar);
  BIND(back_button);
  BIND(menu_button);
  BIND(primary_button);
  BIND(saved_label);
  BIND(worker_bar);
  BIND(stack);
  BIND(patient_list);
  BIND(patient_page);
  BIND(session_page);
  BIND(notification_revealer);
  BIND(notification_label);
  BIND(welcome_title);
  BIND(welcome_text);
  BIND(welcome_buttons);
  BIND(recent_section);
#undef BIND
  gtk_widget_class_bind_template_callback(wc, on_patient_activated);
  gtk_widget_class_bind_template_callback(wc, on_session_activated);
  gtk_widget_class_bind_template_callback(wc, on_session_delete_requested);
  gtk_widget_class_bind_template_callback(wc, on_notification_dismiss);
  gtk_widget_class_bind_template_callback(wc, on_overlay_child_position);
}

static void ad_window_init(AdWindow *self)
{
  ad_application_load_style();
  gtk_widget_init_template(GTK_WIDGET(self));
  g_action_map_add_action_entries(G_ACTION_MAP(self), win_entries, G_N_ELEMENTS(win_entries),
                                  self);
  ad_window_add_record_actions(self);
  ad_window_add_database_actions(self);
  ad_window_enable(self, "analyse", FALSE);
  g_signal_connect_swapped(self->session_page, "step-shown", G_CALLBACK(ad_window_update_header),
                           self);
  g_signal_connect_swapped(self->session_page, "states-changed",
                           G_CALLBACK(ad_window_update_analyse), self);
  ad_window_watch_start_up(self);
}

AdWindow *ad_window_new(AdApplication *app)
{
  AdWindow *self = g_object_new(AD_TYPE_WINDOW, "application", app, NULL);
  self->settings = g_object_ref(ad_application_get_settings(app));
  g_signal_connect(self->settings, "changed::" AD_SETTINGS_RECENT_DATABASES,
                   G_CALLBACK(on_recent_changed), self);
  rebuild_recent(self);
  gtk_window_set_default_size(GTK_WINDOW(self),
                              g_settings_get_int(self->settings, AD_SETTINGS_WINDOW_WIDTH),
                              g_settings_get_int(self->settings, AD_SETTINGS_WINDOW_HEIGHT));
  if (g_settings_get_boolean(self->settings, AD_SETTINGS_WINDOW_MAXIMIZED))
    gtk_window_maximize(GTK_WINDOW(self));
  ad_window_update_header(self);
  return self;
}
