/* ad-window.c — the main window: header bar, levels, store, actions.
 *
 * The window owns the one AdDb of the GUI (opened in a worker thread, then
 * used on the main thread only) and moves between the levels of UI.md.
 * The win.* actions are what the header bar, the menus, the accelerators
 * and the tests use; each level sets the one primary (suggested) action.
 * The patient and session actions are in ad-window-records.c, the
 * database actions (open, new, recent, check) in ad-window-database.c.
 */
#include "config.h"

#include "ad-window-private.h"

#include "ad-analyse-job.h"
#include "ad-format.h"
#include "ad-message.h"
#include "ad-patient-page.h"
#include "ad-report-screen.h"
#include "ad-settings.h"

#include <glib/gi18n.h>
#include <errno.h>
#include <glib/gstdio.h>

/* How long an in-app notification stays (s). */
#define AD_NOTIFICATION_SECONDS 6

G_DEFINE_FINAL_TYPE(AdWindow, ad_window, GTK_TYPE_APPLICATION_WINDOW)

static void update_analyse(AdWindow *self);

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
  gtk_revealer_set_reveal_child(self->notification_revealer, TRUE);
  g_clear_handle_id(&self->notification_timeout, g_source_remove);
  self->notification_timeout =
      g_timeout_add_seconds(AD_NOTIFICATION_SECONDS, hide_notification, self);
}

const char *ad_window_get_notification(AdWindow *self)
{
  g_return_val_if_fail(AD_IS_WINDOW(self), NULL);
  if (!gtk_revealer_get_reveal_child(self->notification_revealer))
    return NULL;
  return gtk_label_get_text(self->notification_label);
}

/* ---- the store ---------------------------------------------------------- */

char *ad_window_demo_path(void)
{
  return g_build_filename(g_get_user_data_dir(), "armdyn", "demo.db", NULL);
}

typedef struct {
  char *path;
  gboolean create; /* AD_DB_OPEN_CREATE */
  gboolean demo;   /* make the demo store first when the file is missing */
} OpenRequest;

static void open_request_free(gpointer p)
{
  OpenRequest *r = p;
  g_free(r->path);
  g_free(r);
}

static void db_close_notify(gpointer p)
{
  ad_db_close(p);
}

/* Worker thread: may take long on a big file (full integrity check). */
static gpointer open_job(AdJob *job, gpointer data, GError **error)
{
  OpenRequest *r = data;
  if (r->demo && !g_file_test(r->path, G_FILE_TEST_EXISTS)) {
    ad_job_set_progress(job, -1.0, _("Making the demo patients…"));
    g_autofree char *dir = g_path_get_dirname(r->path);
    if (g_mkdir_with_parents(dir, 0700) != 0) {
      int err = errno;
      g_set_error(error, G_FILE_ERROR, g_file_error_from_errno(err),
                  _("Cannot create the folder %s: %s"), dir, g_strerror(err));
      return NULL;
    }
    if (!ad_db_create_demo(r->path, error))
      return NULL;
  }
  if (ad_job_is_cancelled(job))
    return ad_job_return_cancelled(error);
  ad_job_set_progress(job, -1.0, _("Checking the file…"));
  /* The quick check refuses a damaged file before anything is written;
   * the full check (indexes against tables, foreign keys) follows in the
   * background once the patients are listed (open_done). */
  AdDb *db = ad_db_open(r->path,
                        (r->create ? AD_DB_OPEN_CREATE : AD_DB_OPEN_DEFAULT) | AD_DB_OPEN_QUICK_CHECK,
                        error);
  if (db && ad_job_is_cancelled(job)) {
    ad_db_close(db);
    return ad_job_return_cancelled(error);
  }
  return db;
}

/* Milliseconds since ARMDYN_BENCH_T0 (a g_get_monotonic_time() value, in
 * µs, that the benchmark sets when it starts the process), or -1. */
static double bench_ms(void)
{
  const char *t0 = g_getenv("ARMDYN_BENCH_T0");
  if (!t0)
    return -1.0;
  return (double)(g_get_monotonic_time() - g_ascii_strtoll(t0, NULL, 10)) / 1e3;
}

static gboolean report_ready(gpointer user_data)
{
  AdWindow *self = user_data;
  /* Read by tests/bench/bench-app-startup.c. */
  g_print("armdyn: ready at %.1f ms, %u patients listed\n", bench_ms(),
          ad_patient_list_get_n_rows(self->patient_list));
  g_application_quit(g_application_get_default());
  return G_SOURCE_REMOVE;
}

static gboolean on_ready_draw(GtkWidget *widget, cairo_t *cr, gpointer user_data)
{
  AdWindow *self = AD_WINDOW(widget);
  g_clear_signal_handler(&self->ready_handler, widget);
  g_idle_add(report_ready, self);
  return FALSE;
}

static gboolean on_first_frame(GtkWidget *widget, cairo_t *cr, gpointer user_data)
{
  AdWindow *self = AD_WINDOW(widget);
  g_clear_signal_handler(&self->first_frame_handler, widget);
  g_print("armdyn: first frame at %.1f ms\n", bench_ms());
  return FALSE;
}

void ad_window_set_db(AdWindow *self, AdDb *db)
{
  ad_patient_list_set_db(self->patient_list, NULL);
  ad_session_page_unload(self->session_page);
  ad_db_close(self->db);
  self->db = db;
  ad_patient_list_set_db(self->patient_list, db);
  if (db) {
    ad_application_note_recent(AD_APPLICATION(gtk_window_get_application(GTK_WINDOW(self))),
                               ad_db_get_path(db));
    gtk_stack_set_visible_child_name(self->stack, "patients");
  } else {
    gtk_stack_set_visible_child_name(self->stack, "welcome");
  }
  ad_window_update_header(self);
}


static void open_done(GObject *source, GAsyncResult *result, gpointer user_data)
{
  AdWindow *self = user_data;
  g_autoptr(GError) error = NULL;
  AdDb *db = ad_worker_bar_finish(AD_WORKER_BAR(source), result, &error);
  if (!db) {
    if (!g_error_matches(error, G_IO_ERROR, G_IO_ERROR_CANCELLED))
      ad_show_error(GTK_WINDOW(self), _("Cannot Open the Database"), error);
    if (!self->db)
      gtk_stack_set_visible_child_name(self->stack, "welcome");
    ad_window_update_header(self);
    g_object_unref(self);
    return;
  }
  ad_window_set_db(self, db);
  if (self->exit_when_ready)
    self->ready_handler = g_signal_connect_after(self, "draw", G_CALLBACK(on_ready_draw), NULL);
  else
    ad_window_start_check(self, TRUE);
  g_object_unref(self);
}

void ad_window_open_path(AdWindow *self, const char *path, gboolean create, gboolean demo)
{
  OpenRequest *r = g_new0(OpenRequest, 1);
  r->path = g_strdup(path);
  r->create = create;
  r->demo = demo;
  g_autofree char *base = g_path_get_basename(path);
  /* Translators: shown while a database file is opened; %s is its name. */
  g_autofree char *title = g_strdup_printf(_("Opening %s"), base);
  if (!ad_worker_bar_run(self->worker_bar, title, open_job, r, open_request_free,
                         db_close_notify, open_done, g_object_ref(self))) {
    open_request_free(r);
    g_object_unref(self);
    ad_window_notify(self, _("Wait for the work under way to finish, or cancel it."));
  }
}

void ad_window_open_file(AdWindow *self, GFile *file)
{
  g_return_if_fail(AD_IS_WINDOW(self));
  g_autofree char *path = g_file_get_path(file);
  if (!path) {
    g_autoptr(GError) error =
        g_error_new(G_IO_ERROR, G_IO_ERROR_NOT_SUPPORTED,
                    _("Only local files can hold an ArmDyn database."));
    ad_show_error(GTK_WINDOW(self), _("Cannot Open the Database"), error);
    return;
  }
  ad_window_open_path(self, path, TRUE, FALSE);
}

void ad_window_open_demo(AdWindow *self)
{
  g_return_if_fail(AD_IS_WINDOW(self));
  g_autofree char *path = ad_window_demo_path();
  ad_window_open_path(self, path, FALSE, TRUE);
}

void ad_window_open_default(AdWindow *self)
{
  g_return_if_fail(AD_IS_WINDOW(self));
  g_auto(GStrv) recent = g_settings_get_strv(self->settings, AD_SETTINGS_RECENT_DATABASES);
  for (int i = 0; recent[i]; i++)
    if (g_file_test(recent[i], G_FILE_TEST_IS_REGULAR)) {
      ad_window_open_path(self, recent[i], FALSE, FALSE);
      return;
    }
  g_autofree char *path = ad_db_resolve_path(NULL);
  if (g_file_test(path, G_FILE_TEST_IS_REGULAR)) {
    ad_window_open_path(self, path, FALSE, FALSE);
    return;
  }
  if (!g_settings_get_boolean(self->settings, AD_SETTINGS_FIRST_RUN)) {
    gtk_label_set_text(self->welcome_title, _("No Database Open"));
    gtk_label_set_text(self->welcome_text,
                       _("The database used last is no longer there. Open another one, start "
                         "an empty one, or look around in the demo database."));
  }
  gtk_stack_set_visible_child_name(self->stack, "welcome");
  ad_window_update_header(self);
}

AdDb *ad_window_get_db(AdWindow *self)
{
  g_return_val_if_fail(AD_IS_WINDOW(self), NULL);
  return self->db;
}

/* ---- levels ------------------------------------------------------------- */

static void enable(AdWindow *self, const char *name, gboolean on)
{
  GAction *a = g_action_map_lookup_action(G_ACTION_MAP(self), name);
  if (a)
    g_simple_action_set_enabled(G_SIMPLE_ACTION(a), on);
}

static void set_primary(AdWindow *self, const char *label, const char *action,
                        const char *tooltip)
{
  gtk_widget_set_visible(GTK_WIDGET(self->primary_button), label != NULL);
  if (!label)
    return;
  gtk_button_set_label(self->primary_button, label);
  gtk_actionable_set_action_name(GTK_ACTIONABLE(self->primary_button), action);
  gtk_widget_set_tooltip_text(GTK_WIDGET(self->primary_button), tooltip);
}

static void set_titles(AdWindow *self, const char *title, const char *subtitle)
{
  /* The window manager's title too (xdotool finds windows by it). */
  gtk_window_set_title(GTK_WINDOW(self), title);
  gtk_header_bar_set_title(self->header_bar, title);
  gtk_header_bar_set_subtitle(self->header_bar, subtitle);
}

void ad_window_update_header(AdWindow *self)
{
  const char *level = gtk_stack_get_visible_child_name(self->stack);
  gboolean have_db = self->db != NULL;
  gboolean patients = g_strcmp0(level, "patients") == 0;
  gboolean patient = g_strcmp0(level, "patient") == 0;
  gboolean session = g_strcmp0(level, "session") == 0;

  gtk_widget_set_visible(self->back_button, patient || session);
  gtk_widget_set_visible(self->saved_label, session);
  enable(self, "go-back", patient || session);
  enable(self, "new-patient", have_db);
  enable(self, "search", have_db);
  enable(self, "check-database", have_db);
  enable(self, "edit-patient", patient);
  enable(self, "delete-patient", patient);
  enable(self, "new-session", patient);
  enable(self, "edit-session", session);

  if (patients) {
    g_autofree char *base = g_path_get_basename(ad_db_get_path(self->db));
    set_titles(self, _("Patients"), base);
    set_primary(self, _("_New Patient"), "win.new-patient", _("Add a patient (Ctrl+N)"));
  } else if (patient) {
    const AdPatient *p = ad_patient_page_get_patient(self->patient_page);
    guint n = ad_patient_page_get_n_sessions(self->patient_page);
    g_autofree char *sub = g_strdup_printf(ngettext("%u session", "%u sessions", n), n);
    set_titles(self, p ? p->name : _("Patient"), sub);
    set_primary(self, _("New _Session"), "win.new-session",
                _("Start a session with this patient (Ctrl+Shift+N)"));
  } else if (session) {
    const AdSession *s = ad_session_page_get_session(self->session_page);
    const AdPatient *p = ad_session_page_get_patient(self->session_page);
    g_autofree char *date = s ? ad_format_date(s->date) : g_strdup("");
    /* Translators: header bar subtitle of a session; %s is its date. */
    g_autofree char *sub = g_strdup_printf(_("Session of %s"), date);
    set_titles(self, p ? p->name : _("Session"), sub);
    /* report: on the Report step the primary action is Export PDF…. */
    GtkWidget *report = ad_session_page_get_step_widget(self->session_page, AD_STEP_REPORT);
    if (ad_session_page_get_current_step(self->session_page) == AD_STEP_REPORT &&
        AD_IS_REPORT_SCREEN(report)) {
      set_primary(self, _("E_xport PDF…"), "win.export-report",
                  _("Write the report as a PDF file"));
      enable(self, "export-report",
             ad_report_screen_get_n_pages(AD_REPORT_SCREEN(report)) > 0);
    } else {
      set_primary(self, _("_Analyse"), "win.analyse",
                  _("Calibrate the cameras and digitise a trial first"));
      update_analyse(self);
    }
  } else {
    set_titles(self, "ArmDyn", NULL);
    set_primary(self, NULL, NULL, NULL);
  }
}

const char *ad_window_get_level(AdWindow *self)
{
  g_return_val_if_fail(AD_IS_WINDOW(self), NULL);
  return gtk_stack_get_visible_child_name(self->stack);
}

/* After a page's load: shows `level`, or (when `error` is set) the error
 * titled `title`, staying where the window is. */
static gboolean show_loaded(AdWindow *self, gboolean loaded, const GError *error,
                            const char *title, const char *level)
{
  if (!loaded) {
    if (error)
      ad_show_error(GTK_WINDOW(self), title, error);
    return FALSE;
  }
  gtk_stack_set_visible_child_name(self->stack, level);
  ad_window_update_header(self);
  return TRUE;
}

gboolean ad_window_show_patient(AdWindow *self, gint64 patient_id)
{
  g_return_val_if_fail(AD_IS_WINDOW(self), FALSE);
  g_autoptr(GError) error = NULL;
  gboolean loaded =
      self->db && ad_patient_page_load(self->patient_page, self->db, patient_id, &error);
  return show_loaded(self, loaded, error, _("Cannot Show the Patient"), "patient");
}

gboolean ad_window_show_session(AdWindow *self, gint64 session_id)
{
  g_return_val_if_fail(AD_IS_WINDOW(self), FALSE);
  g_autoptr(GError) error = NULL;
  gboolean loaded =
      self->db && ad_session_page_load(self->session_page, self->db, session_id, &error);
  return show_loaded(self, loaded, error, _("Cannot Show the Session"), "session");
}

void ad_window_go_back(AdWindow *self)
{
  g_return_if_fail(AD_IS_WINDOW(self));
  const char *level = gtk_stack_get_visible_child_name(self->stack);
  if (g_strcmp0(level, "session") == 0) {
    const AdSession *s = ad_session_page_get_session(self->session_page);
    if (s)
      ad_window_show_patient(self, s->patient_id);
    else
      gtk_stack_set_visible_child_name(self->stack, "patients");
  } else if (g_strcmp0(level, "patient") == 0) {
    /* The patient may have changed: the list shows it as it is now, with
     * the keyboard on the patient just left. */
    const AdPatient *p = ad_patient_page_get_patient(self->patient_page);
    gint64 id = p ? p->id : 0;
    ad_patient_list_refresh(self->patient_list, NULL);
    gtk_stack_set_visible_child_name(self->stack, "patients");
    if (id > 0)
      ad_patient_list_focus_patient(self->patient_list, id);
  }
  ad_window_update_header(self);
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
 * dynamic trial are recorded, and no job runs. */
static void update_analyse(AdWindow *self)
{
  gboolean session = g_strcmp0(gtk_stack_get_visible_child_name(self->stack), "session") == 0;
  AdSessionPage *sp = self->session_page;
  gboolean ready = session && self->db && !ad_worker_bar_is_busy(self->worker_bar) &&
                   ad_session_page_get_step_state(sp, AD_STEP_CALIBRATION) == AD_STEP_STATE_DONE &&
                   ad_session_page_get_step_state(sp, AD_STEP_STATIC_TRIAL) == AD_STEP_STATE_DONE &&
                   ad_session_page_get_step_state(sp, AD_STEP_DYNAMIC_TRIALS) == AD_STEP_STATE_DONE;
  enable(self, "analyse", ready);
  if (session)
    gtk_widget_set_tooltip_text(GTK_WIDGET(self->primary_button),
                                ready ? _("Reconstruct and analyse every trial of the session")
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
  update_analyse(self);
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
    update_analyse(self);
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
  BIND(recent_section);
#undef BIND
  gtk_widget_class_bind_template_callback(wc, on_patient_activated);
  gtk_widget_class_bind_template_callback(wc, on_session_activated);
  gtk_widget_class_bind_template_callback(wc, on_session_delete_requested);
  gtk_widget_class_bind_template_callback(wc, on_notification_dismiss);
}

static void ad_window_init(AdWindow *self)
{
  ad_application_load_style();
  gtk_widget_init_template(GTK_WIDGET(self));
  g_action_map_add_action_entries(G_ACTION_MAP(self), win_entries, G_N_ELEMENTS(win_entries),
                                  self);
  ad_window_add_record_actions(self);
  ad_window_add_database_actions(self);
  enable(self, "analyse", FALSE);
  g_signal_connect_swapped(self->session_page, "step-shown", G_CALLBACK(ad_window_update_header),
                           self);
  g_signal_connect_swapped(self->session_page, "states-changed", G_CALLBACK(update_analyse), self);
  self->exit_when_ready = g_getenv("ARMDYN_EXIT_WHEN_READY") != NULL;
  if (self->exit_when_ready)
    self->first_frame_handler =
        g_signal_connect_after(self, "draw", G_CALLBACK(on_first_frame), NULL);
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
