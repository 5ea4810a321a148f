/* ad-window-database.c — the main window's database actions.
 *
 * win.open-database, win.new-database (the file choosers), win.open-default,
 * win.open-recent, and win.check-database: the full integrity and foreign
 * key check in a worker, also run quietly after each open (a file found
 * damaged then is closed before anything more is written to it).
 * Part of AdWindow (ad-window.c opens the file; ad-window-private.h).
 */
#include "config.h"

#include "ad-window-private.h"

#include "ad-message.h"

#include <glib/gi18n.h>

static void add_db_filters(GtkFileChooser *chooser)
{
  GtkFileFilter *f = gtk_file_filter_new();
  gtk_file_filter_set_name(f, _("ArmDyn databases"));
  gtk_file_filter_add_pattern(f, "*.db");
  gtk_file_filter_add_pattern(f, "*.armdyn");
  gtk_file_filter_add_pattern(f, "*.sqlite");
  gtk_file_chooser_add_filter(chooser, f);
  f = gtk_file_filter_new();
  gtk_file_filter_set_name(f, _("All files"));
  gtk_file_filter_add_pattern(f, "*");
  gtk_file_chooser_add_filter(chooser, f);
}

static void on_chooser_response(GtkNativeDialog *chooser, int response, gpointer user_data)
{
  AdWindow *self = user_data;
  if (response == GTK_RESPONSE_ACCEPT) {
    g_autoptr(GFile) file = gtk_file_chooser_get_file(GTK_FILE_CHOOSER(chooser));
    if (file)
      ad_window_open_file(self, file);
  }
  g_object_unref(chooser);
}

static void choose_database(AdWindow *self, gboolean create)
{
  GtkFileChooserNative *chooser = gtk_file_chooser_native_new(
      create ? _("New Database") : _("Open Database"), GTK_WINDOW(self),
      create ? GTK_FILE_CHOOSER_ACTION_SAVE : GTK_FILE_CHOOSER_ACTION_OPEN,
      create ? _("_Create") : _("_Open"), _("_Cancel"));
  add_db_filters(GTK_FILE_CHOOSER(chooser));
  if (create)
    gtk_file_chooser_set_current_name(GTK_FILE_CHOOSER(chooser), _("workshop.db"));
  g_signal_connect(chooser, "response", G_CALLBACK(on_chooser_response), self);
  gtk_native_dialog_set_modal(GTK_NATIVE_DIALOG(chooser), TRUE);
  gtk_native_dialog_show(GTK_NATIVE_DIALOG(chooser));
}

static void on_open_database(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  choose_database(AD_WINDOW(user_data), FALSE);
}

static void on_new_database(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  choose_database(AD_WINDOW(user_data), TRUE);
}

static void on_open_default(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  AdWindow *self = user_data;
  g_autofree char *path = ad_db_resolve_path(NULL);
  ad_window_open_path(self, path, TRUE, FALSE);
}

static void on_open_recent(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  AdWindow *self = user_data;
  ad_window_open_path(self, g_variant_get_string(v, NULL), FALSE, FALSE);
}

/* Worker thread: a connection of its own on the same file (ad-db.h). */
static gpointer check_job(AdJob *job, gpointer data, GError **error)
{
  const char *path = data;
  ad_job_set_progress(job, -1.0, _("Integrity and foreign key checks…"));
  /* ad_db_check below is the full check: opening needs only the quick one. */
  g_autoptr(AdDb) db = ad_db_open(path, AD_DB_OPEN_QUICK_CHECK, error);
  if (!db)
    return NULL;
  if (ad_job_is_cancelled(job))
    return ad_job_return_cancelled(error);
  GPtrArray *problems = NULL;
  if (!ad_db_check(db, &problems, error) && !problems)
    return NULL;
  g_clear_error(error);
  ad_job_set_progress(job, 1.0, NULL);
  return problems;
}

static void check_finished(AdWindow *self, GAsyncResult *result, gboolean quiet,
                           GObject *source)
{
  g_autoptr(GError) error = NULL;
  g_autoptr(GPtrArray) problems = ad_worker_bar_finish(AD_WORKER_BAR(source), result, &error);
  if (!problems) {
    if (!g_error_matches(error, G_IO_ERROR, G_IO_ERROR_CANCELLED))
      ad_show_error(GTK_WINDOW(self), _("Cannot Check the Database"), error);
  } else if (problems->len == 0) {
    if (!quiet)
      ad_window_notify(self, _("Database checked: no problem found"));
  } else {
    g_autoptr(GString) text = g_string_new(NULL);
    for (guint i = 0; i < problems->len && i < 10; i++)
      g_string_append_printf(text, "%s\n", (const char *)problems->pdata[i]);
    if (quiet && self->db) {
      /* Found by the check after opening: close the file before anything
       * more is written to it, and say what to do. */
      g_autofree char *path = g_strdup(ad_db_get_path(self->db));
      ad_window_set_db(self, NULL);
      g_string_prepend(text, "\n");
      g_string_prepend(text, _("It was closed so that nothing more is written to it. Restore a "
                               "backup (armdyn-cli restore) or ask for help before using it again."));
      g_string_prepend(text, "\n");
      g_string_prepend(text, path);
    }
    g_autoptr(GError) e = g_error_new_literal(AD_DB_ERROR, AD_DB_ERROR_CORRUPT, text->str);
    ad_show_error(GTK_WINDOW(self), _("The Database Has Problems"), e);
  }
}

static void check_done(GObject *source, GAsyncResult *result, gpointer user_data)
{
  AdWindow *self = user_data;
  check_finished(self, result, FALSE, source);
  g_object_unref(self);
}

static void check_quiet_done(GObject *source, GAsyncResult *result, gpointer user_data)
{
  AdWindow *self = user_data;
  check_finished(self, result, TRUE, source);
  g_object_unref(self);
}

/* The full check in the worker. `quiet`: the one after opening, which
 * says nothing when the file is sound. */
void ad_window_start_check(AdWindow *self, gboolean quiet)
{
  if (!self->db)
    return;
  if (!ad_worker_bar_run(self->worker_bar,
                         quiet ? _("Checking the database in the background")
                               : _("Checking the database"),
                         check_job, g_strdup(ad_db_get_path(self->db)), g_free,
                         (GDestroyNotify)g_ptr_array_unref, quiet ? check_quiet_done : check_done,
                         g_object_ref(self))) {
    g_object_unref(self);
    if (!quiet)
      ad_window_notify(self, _("Wait for the work under way to finish, or cancel it."));
  }
}

static void on_check_database(GSimpleAction *a, GVariant *v, gpointer user_data)
{
  ad_window_start_check(AD_WINDOW(user_data), FALSE);
}

static const GActionEntry database_entries[] = {
    {.name = "open-database", .activate = on_open_database},
    {.name = "new-database", .activate = on_new_database},
    {.name = "open-default", .activate = on_open_default},
    {.name = "open-recent", .activate = on_open_recent, .parameter_type = "s"},
    {.name = "check-database", .activate = on_check_database},
};

void ad_window_add_database_actions(AdWindow *self)
{
  g_action_map_add_action_entries(G_ACTION_MAP(self), database_entries,
                                  G_N_ELEMENTS(database_entries), self);
}
