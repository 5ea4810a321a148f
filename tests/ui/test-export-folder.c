/* test-export-folder.c — where Export PDF… opens when the settings' schema
 * is not installed (an uninstalled build run from its tree, a package
 * without the schema): the folder of the last export of this run, kept in
 * the process (ui/report/ad-report-output.c), made absolute when the file
 * was named relative to the working folder; before any export, the user's
 * Documents (home without one), never the working folder.
 *
 * The test hides the build's schema (GSETTINGS_SCHEMA_DIR and XDG_DATA_HOME
 * on an empty folder) before GIO first looks; skipped where the system has
 * the schema installed. A report exported to "sub/r.pdf"
 * from a working folder W is recorded with that relative name, which the
 * session's-latest-report rule cannot use (it wants an absolute folder):
 * only the run's own memory gives W/sub. (Fails with that memory dropped,
 * last_folder() returning NULL without a schema: the older report's folder
 * instead.) Before that, two reports recorded in folders A then B: B, the
 * latest (the old code took the list's last, the oldest: A).
 */
#include "config.h"

#include "ad-report-screen.h"
#include "ad-application.h"
#include "ad_test.h"
#include "ui-test-util.h"
#include "armdyn-db.h"

#include <glib/gstdio.h>
#include <gtk/gtk.h>
#include <unistd.h>

static char *tmp_dir;

static void test_no_schema(void)
{
  GSettingsSchemaSource *src = g_settings_schema_source_get_default();
  g_autoptr(GSettingsSchema) schema = src ? g_settings_schema_source_lookup(src, APP_ID, TRUE)
                                          : NULL;
  if (schema) {
    printf("SKIP: the schema %s is installed on the system\n", APP_ID);
    return;
  }
  g_autofree char *path = g_build_filename(tmp_dir, "s.db", NULL);
  GError *error = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &error);
  AD_CHECK_MSG(db != NULL, "%s", error ? error->message : "");
  if (!db)
    return;
  gint64 pid = ui_test_add_patient(db, "Export Folder", "1980-05-17", AD_SEX_FEMALE, 60, 1.7, NULL);
  gint64 sid = ui_test_add_session(db, pid, "2026-01-01", NULL);
  gint64 tid = ui_test_add_trial(db, sid, AD_TRIAL_DYNAMIC, "reach", 60.0, 61, NULL);
  AD_CHECK(tid > 0 && ui_test_add_analysis(db, tid, "--mass=60\n", 60.0, 61, &error) > 0);
  GtkWidget *win = gtk_window_new(GTK_WINDOW_TOPLEVEL);
  GtkWidget *screen = ad_report_screen_new();
  gtk_container_add(GTK_CONTAINER(win), screen);
  gtk_window_set_default_size(GTK_WINDOW(win), 900, 700);
  gtk_widget_show_all(win);
  AD_CHECK_MSG(ad_step_screen_load(AD_STEP_SCREEN(screen), db, sid, &error), "%s",
               error ? error->message : "");
  g_clear_error(&error);
  ui_test_spin_for(0.3);
  AdReportScreen *rs = AD_REPORT_SCREEN(screen);

  /* before any export: Documents (home without one), not the working folder */
  g_autofree char *work = g_build_filename(tmp_dir, "work", NULL);
  g_autofree char *sub = g_build_filename(work, "sub", NULL);
  g_mkdir_with_parents(sub, 0700);
  g_autofree char *cwd = g_get_current_dir();
  AD_CHECK(chdir(work) == 0);
  const char *docs = g_get_user_special_dir(G_USER_DIRECTORY_DOCUMENTS);
  const char *want0 = docs && g_file_test(docs, G_FILE_TEST_IS_DIR) ? docs : g_get_home_dir();
  {
    g_autofree char *folder = ad_report_screen_export_folder(rs);
    printf("before any export: %s (want %s)\n", folder, want0);
    AD_CHECK_MSG(g_strcmp0(folder, want0) == 0, "export opens in %s, want %s", folder, want0);
  }
  /* reports recorded before (another run's, the command line's): the folder
   * of the session's latest one (ad_report_list is newest first: the
   * oldest was taken, look21) */
  g_autofree char *older = g_build_filename(tmp_dir, "older", NULL);
  g_autofree char *newer = g_build_filename(tmp_dir, "newer", NULL);
  const char *dirs[2] = {older, newer};
  for (int k = 0; k < 2; k++) {
    g_mkdir(dirs[k], 0700);
    g_autofree char *pdf = g_build_filename(dirs[k], "r.pdf", NULL);
    AD_CHECK(g_file_set_contents(pdf, "%PDF-1.4\n", -1, NULL));
    AD_CHECK(ad_report_add(db, sid, pdf, NULL) > 0);
  }
  {
    g_autofree char *folder = ad_report_screen_export_folder(rs);
    printf("after two recorded reports: %s (want %s)\n", folder, newer);
    AD_CHECK_MSG(g_strcmp0(folder, newer) == 0, "export opens in %s, want the latest report's %s",
                 folder, newer);
  }
  /* exported by a relative name: the run's memory, made absolute */
  AD_CHECK_MSG(ad_report_screen_export_pdf(rs, "sub/r.pdf", &error), "%s",
               error ? error->message : "");
  g_clear_error(&error);
  {
    g_autofree char *folder = ad_report_screen_export_folder(rs);
    printf("after sub/r.pdf from %s: %s\n", work, folder);
    AD_CHECK_MSG(g_strcmp0(folder, sub) == 0, "export opens in %s, want %s", folder, sub);
  }
  /* another export elsewhere (absolute): that folder */
  g_autofree char *other = g_build_filename(tmp_dir, "other", NULL);
  g_mkdir(other, 0700);
  g_autofree char *opdf = g_build_filename(other, "r.pdf", NULL);
  AD_CHECK_MSG(ad_report_screen_export_pdf(rs, opdf, &error), "%s", error ? error->message : "");
  g_clear_error(&error);
  {
    g_autofree char *folder = ad_report_screen_export_folder(rs);
    AD_CHECK_MSG(g_strcmp0(folder, other) == 0, "export opens in %s, want %s", folder, other);
  }
  AD_CHECK(chdir(cwd) == 0);
  gtk_widget_destroy(win);
  ad_db_close(db);
}

int main(int argc, char **argv)
{
  (void)argc;
  tmp_dir = g_dir_make_tmp("armdyn-export-folder-XXXXXX", NULL);
  /* no schema anywhere GIO looks, before it first looks */
  g_autofree char *empty = g_build_filename(tmp_dir, "no-schemas", NULL);
  g_mkdir(empty, 0700);
  g_setenv("GSETTINGS_SCHEMA_DIR", empty, TRUE);
  g_setenv("XDG_DATA_HOME", empty, TRUE);
  g_setenv("XDG_CONFIG_HOME", tmp_dir, TRUE);
  if (!ui_test_have_display())
    return 77;
  ui_test_gtk_init(argv[0]);
  ad_application_load_style();
  AD_TEST_RUN(test_no_schema);
  ui_test_remove_tree(tmp_dir);
  return ad_test_finish();
}
