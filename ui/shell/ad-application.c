/* ad-application.c — AdApplication: the GtkApplication behind `armdyn`.
 *
 * Sits at the top of the GUI: main() creates it, it creates the main window
 * (AdWindow) and the dialogs that are not tied to a page (Preferences,
 * About). Command-line options are turned into actions or `open` here so
 * that a second `armdyn --db FILE` is forwarded to the running instance.
 */
#include "config.h"

#include "ad-application.h"

#include "ad-dialog-fit.h"
#include "ad-preferences.h"
#include "ad-settings.h"
#include "ad-window.h"

#include <glib/gi18n.h>

struct _AdApplication {
  GtkApplication parent_instance;
  GSettings *settings;
};

G_DEFINE_FINAL_TYPE(AdApplication, ad_application, GTK_TYPE_APPLICATION)

static AdWindow *main_window(AdApplication *self, gboolean create)
{
  GtkWindow *w = gtk_application_get_active_window(GTK_APPLICATION(self));
  if (!w) {
    GList *list = gtk_application_get_windows(GTK_APPLICATION(self));
    w = list ? GTK_WINDOW(list->data) : NULL;
  }
  if (!w && create)
    w = GTK_WINDOW(ad_window_new(self));
  return w ? AD_WINDOW(w) : NULL;
}

static void on_quit(GSimpleAction *action, GVariant *param, gpointer user_data)
{
  AdApplication *self = user_data;
  GList *windows = gtk_application_get_windows(GTK_APPLICATION(self));
  /* Closing through the window saves its geometry; the app quits when the
   * last one is gone. */
  for (GList *l = windows; l; l = l->next)
    gtk_window_close(GTK_WINDOW(l->data));
}

static void on_preferences(GSimpleAction *action, GVariant *param, gpointer user_data)
{
  AdApplication *self = user_data;
  AdWindow *win = main_window(self, TRUE);
  AdPreferences *prefs = ad_preferences_new(GTK_WINDOW(win), self->settings);
  gtk_window_present(GTK_WINDOW(prefs));
}

static void on_about(GSimpleAction *action, GVariant *param, gpointer user_data)
{
  AdApplication *self = user_data;
  static const char *authors[] = {"The ArmDyn developers", NULL};
  gtk_show_about_dialog(GTK_WINDOW(main_window(self, TRUE)),
                        "program-name", "ArmDyn",
                        "logo-icon-name", APP_ID,
                        "version", PACKAGE_VERSION,
                        "comments", _("Joint torques of a patient's arm by 3D inverse dynamics "
                                      "from two-camera video, for the choice and calibration of "
                                      "driving aids."),
                        "authors", authors,
                        /* Translators: put your name here, one per line. */
                        "translator-credits", _("translator-credits"),
                        "license-type", GTK_LICENSE_GPL_3_0,
                        "copyright", "© 2026 The ArmDyn developers",
                        NULL);
}

static void on_open_demo(GSimpleAction *action, GVariant *param, gpointer user_data)
{
  AdApplication *self = user_data;
  AdWindow *win = main_window(self, TRUE);
  gtk_window_present(GTK_WINDOW(win));
  ad_window_open_demo(win);
}

static const GActionEntry app_entries[] = {
    {.name = "quit", .activate = on_quit},
    {.name = "preferences", .activate = on_preferences},
    {.name = "about", .activate = on_about},
    {.name = "open-demo", .activate = on_open_demo},
};

/* Accelerators of the app.* and win.* actions (the shortcuts window,
 * data/gtk/help-overlay.ui, lists the same). */
static const struct {
  const char *action;
  const char *accels[3];
} accels[] = {
    {"app.quit", {"<Primary>q", NULL}},
    {"app.preferences", {"<Primary>comma", NULL}},
    {"win.open-database", {"<Primary>o", NULL}},
    {"win.new-patient", {"<Primary>n", NULL}},
    {"win.search", {"<Primary>f", NULL}},
    {"win.go-back", {"<Alt>Left", "Back", NULL}},
    /* Ctrl+E edits what is shown: the patient, or the session (only one
     * of the two actions is enabled at a time). */
    {"win.edit-patient", {"<Primary>e", NULL}},
    {"win.edit-session", {"<Primary>e", NULL}},
    {"win.new-session", {"<Primary><Shift>n", NULL}},
    {"win.show-help-overlay", {"<Primary>question", "<Primary>F1", NULL}},
    {"win.close", {"<Primary>w", NULL}},
    {"win.show-menu", {"F10", NULL}},
};

void ad_application_load_style(void)
{
  static gsize done = 0;
  if (g_once_init_enter(&done)) {
    GtkCssProvider *css = gtk_css_provider_new();
    gtk_css_provider_load_from_resource(css, APP_RESOURCE_PATH "/ui/style.css");
    gtk_style_context_add_provider_for_screen(gdk_screen_get_default(), GTK_STYLE_PROVIDER(css),
                                              GTK_STYLE_PROVIDER_PRIORITY_APPLICATION);
    g_object_unref(css);
    /* The icon is in the resource too, for the About dialog and the
     * welcome page before (or without) an installation. */
    gtk_icon_theme_add_resource_path(gtk_icon_theme_get_default(), APP_RESOURCE_PATH "/icons");
    g_once_init_leave(&done, 1);
  }
}

static void ad_application_startup(GApplication *app)
{
  AdApplication *self = AD_APPLICATION(app);
  G_APPLICATION_CLASS(ad_application_parent_class)->startup(app);

  g_action_map_add_action_entries(G_ACTION_MAP(self), app_entries, G_N_ELEMENTS(app_entries),
                                  self);
  for (size_t i = 0; i < G_N_ELEMENTS(accels); i++)
    gtk_application_set_accels_for_action(GTK_APPLICATION(self), accels[i].action,
                                          accels[i].accels);
  gtk_window_set_default_icon_name(APP_ID);
  ad_application_load_style();
  ad_dialog_fit_install();
}

static void ad_application_activate(GApplication *app)
{
  AdApplication *self = AD_APPLICATION(app);
  gboolean fresh = main_window(self, FALSE) == NULL;
  AdWindow *win = main_window(self, TRUE);
  gtk_window_present(GTK_WINDOW(win));
  if (fresh)
    ad_window_open_default(win);
}

static void ad_application_open(GApplication *app, GFile **files, int n_files, const char *hint)
{
  AdApplication *self = AD_APPLICATION(app);
  AdWindow *win = main_window(self, TRUE);
  gtk_window_present(GTK_WINDOW(win));
  /* One window holds one database: the last file named wins. */
  if (n_files > 0)
    ad_window_open_file(win, files[n_files - 1]);
}

static int ad_application_handle_local_options(GApplication *app, GVariantDict *options)
{
  if (g_variant_dict_contains(options, "version")) {
    g_print("armdyn %s\n", PACKAGE_VERSION);
    return 0;
  }
  const char *db = NULL;
  gboolean demo = FALSE;
  if (!g_variant_dict_lookup(options, "demo", "b", &demo))
    demo = FALSE;
  if (!g_variant_dict_lookup(options, "db", "^&ay", &db))
    db = NULL;
  if (!db && !demo)
    return -1; /* default handling: activate */

  g_autoptr(GError) error = NULL;
  if (!g_application_register(app, NULL, &error)) {
    g_printerr("armdyn: %s\n", error->message);
    return 1;
  }
  if (db && *db) {
    g_autoptr(GFile) file = g_file_new_for_commandline_arg(db);
    g_application_open(app, &file, 1, "");
  } else {
    g_action_group_activate_action(G_ACTION_GROUP(app), "open-demo", NULL);
  }
  /* The primary instance keeps running (run() goes on with the main loop
   * because `open`/the action created a window); a remote one exits. */
  return g_application_get_is_remote(app) ? 0 : -1;
}

static void ad_application_dispose(GObject *object)
{
  AdApplication *self = AD_APPLICATION(object);
  g_clear_object(&self->settings);
  G_OBJECT_CLASS(ad_application_parent_class)->dispose(object);
}

static void ad_application_class_init(AdApplicationClass *klass)
{
  GApplicationClass *app_class = G_APPLICATION_CLASS(klass);
  G_OBJECT_CLASS(klass)->dispose = ad_application_dispose;
  app_class->startup = ad_application_startup;
  app_class->activate = ad_application_activate;
  app_class->open = ad_application_open;
  app_class->handle_local_options = ad_application_handle_local_options;
}

static void ad_application_init(AdApplication *self)
{
  static const GOptionEntry options[] = {
      {"db", 0, 0, G_OPTION_ARG_FILENAME, NULL, N_("Open the database FILE"), N_("FILE")},
      {"demo", 0, 0, G_OPTION_ARG_NONE, NULL,
       N_("Open the demo database, making it on first use"), NULL},
      {"version", 0, 0, G_OPTION_ARG_NONE, NULL, N_("Print the version and exit"), NULL},
      {NULL, 0, 0, 0, NULL, NULL, NULL},
  };
  g_application_add_main_option_entries(G_APPLICATION(self), options);
  g_application_set_option_context_parameter_string(G_APPLICATION(self), _("[FILE]"));
  g_application_set_option_context_summary(
      G_APPLICATION(self), _("Joint torques of a patient's arm from two-camera video."));
}

AdApplication *ad_application_new(void)
{
  GSettingsSchemaSource *source = g_settings_schema_source_get_default();
  g_autoptr(GSettingsSchema) schema =
      source ? g_settings_schema_source_lookup(source, APP_ID, TRUE) : NULL;
  if (!schema) {
    g_printerr(_("armdyn: the settings schema %s is not installed; run it from the build "
                 "folder with GSETTINGS_SCHEMA_DIR=BUILD/data, or install it.\n"),
               APP_ID);
    return NULL;
  }
  AdApplication *self = g_object_new(AD_TYPE_APPLICATION, "application-id", APP_ID, "flags",
                                     G_APPLICATION_HANDLES_OPEN, NULL);
  self->settings = g_settings_new(APP_ID);
  return self;
}

GSettings *ad_application_get_settings(AdApplication *app)
{
  g_return_val_if_fail(AD_IS_APPLICATION(app), NULL);
  return app->settings;
}

void ad_application_note_recent(AdApplication *app, const char *path)
{
  g_return_if_fail(AD_IS_APPLICATION(app));
  g_return_if_fail(path != NULL);
  g_auto(GStrv) old = g_settings_get_strv(app->settings, AD_SETTINGS_RECENT_DATABASES);
  g_autoptr(GPtrArray) list = g_ptr_array_new();
  g_ptr_array_add(list, (gpointer)path);
  for (guint i = 0; old[i] && list->len < AD_RECENT_DATABASES_MAX; i++)
    if (g_strcmp0(old[i], path) != 0)
      g_ptr_array_add(list, old[i]);
  g_ptr_array_add(list, NULL);
  g_settings_set_strv(app->settings, AD_SETTINGS_RECENT_DATABASES,
                      (const char *const *)list->pdata);
  g_settings_set_boolean(app->settings, AD_SETTINGS_FIRST_RUN, FALSE);

  g_autoptr(GFile) file = g_file_new_for_path(path);
  g_autofree char *uri = g_file_get_uri(file);
  /* The type is given: gtk_recent_manager_add_item() would ask GIO, which
   * opens and closes the store to sniff it and so drops the process's
   * SQLite locks (see db/src/ad-db-guard.c). */
  GtkRecentData data = {
      .mime_type = (char *)"application/vnd.sqlite3",
      .app_name = (char *)g_get_application_name(),
      .app_exec = (char *)"armdyn --db %f",
  };
  if (!data.app_name)
    data.app_name = (char *)"armdyn";
  gtk_recent_manager_add_full(gtk_recent_manager_get_default(), uri, &data);
}
