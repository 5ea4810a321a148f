/* ad-window-open.c — the main window's store: opening it, and start-up.
 *
 * The store is opened (made first, for the demo copy; quickly checked) in
 * a worker thread, then handed to the window, which uses it on the main
 * thread only; which file is opened at start (the last used, the default
 * one, or the welcome page). Also the start-up benchmark's hooks.
 * Part of AdWindow (ad-window.c; ad-window-private.h).
 */
#include "config.h"

#include "ad-window-private.h"

#include "ad-message.h"
#include "ad-settings.h"

#include <glib/gi18n.h>
#include <errno.h>
#include <glib/gstdio.h>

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
  gtk_widget_set_sensitive(self->welcome_buttons, TRUE);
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
    return;
  }
  /* The welcome page stays under the bar while the demo is made (seconds):
   * its buttons would only answer "wait" (look15's tour). */
  gtk_widget_set_sensitive(self->welcome_buttons, FALSE);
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

/* ARMDYN_EXIT_WHEN_READY (tests/bench/bench-app-startup.c): reports the
 * first frame drawn, and quits once the opened store's patients are shown. */
void ad_window_watch_start_up(AdWindow *self)
{
  self->exit_when_ready = g_getenv("ARMDYN_EXIT_WHEN_READY") != NULL;
  if (self->exit_when_ready)
    self->first_frame_handler =
        g_signal_connect_after(self, "draw", G_CALLBACK(on_first_frame), NULL);
}
