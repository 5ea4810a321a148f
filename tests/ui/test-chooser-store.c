/* test-chooser-store.c — a real GTK file chooser shown on the folder of the
 * open store, then a second process on the store (as armdyn-cli would be):
 * every write of the application must stay in the store.
 *
 * The chooser sniffs the store's content type in the application's
 * process (GIO opens and closes rep.db), which drops all of the process's
 * POSIX locks on it: the test watches /proc/locks for that to happen before
 * going on, so it really exercises the case. Before db/src/ad-db-guard.c
 * the second process then deleted the -wal and -shm and the application's
 * later writes were lost. Truth: the patients the test added, counted by a
 * fresh process and after the application closed. */
#include "ad_test.h"
#include "armdyn-db.h"
#include "db/db-child.h"

#include <glib/gstdio.h>
#include <gtk/gtk.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *self_exe;

static int child_main(const char *what, const char *path)
{
  AdPatient *p = NULL;
  if (g_str_equal(what, "write")) {
    p = ad_patient_new();
    p->name = g_strdup("Other Process");
    p->birth_date = g_strdup("1980-05-17");
    p->sex = AD_SEX_FEMALE;
    p->mass_kg = 61.0;
    p->height_m = 1.66;
  }
  gint64 n = db_child_count(path, p);
  ad_patient_free(p);
  printf("%" G_GINT64_FORMAT "\n", n);
  return n >= 0 ? 0 : 1;
}

static gint64 run_child(const char *what, const char *path)
{
  return db_child_run(self_exe, what, path, NULL);
}

static ino_t inode_of(const char *path, const char *suffix)
{
  gchar *p = g_strconcat(path, suffix, NULL);
  struct stat st;
  ino_t ino = stat(p, &st) == 0 ? st.st_ino : 0;
  g_free(p);
  return ino;
}

/* Does this process hold a POSIX (not OFD) lock on the file? -1: unknown. */
static int holds_posix_lock(ino_t ino)
{
  gchar *text = NULL;
  if (!g_file_get_contents("/proc/locks", &text, NULL, NULL))
    return -1;
  gchar *mine = g_strdup_printf(" %d ", (int)getpid());
  gchar *file = g_strdup_printf(":%lu ", (unsigned long)ino);
  int found = 0;
  gchar **lines = g_strsplit(text, "\n", -1);
  for (int i = 0; lines[i] && !found; i++)
    found = strstr(lines[i], "POSIX") && strstr(lines[i], mine) && strstr(lines[i], file);
  g_strfreev(lines);
  g_free(file);
  g_free(mine);
  g_free(text);
  return found;
}

static gboolean add_patients(AdDb *db, int n)
{
  gboolean ok = TRUE;
  for (int i = 0; i < n; i++) {
    AdPatient *p = ad_patient_new();
    p->name = g_strdup_printf("Patient %d", i);
    p->birth_date = g_strdup("1975-03-02");
    p->sex = AD_SEX_MALE;
    p->mass_kg = 70.0 + i;
    p->height_m = 1.75;
    GError *err = NULL;
    if (ad_patient_add(db, p, &err) <= 0) {
      fprintf(stderr, "adding: %s\n", err ? err->message : "?");
      ok = FALSE;
    }
    g_clear_error(&err);
    ad_patient_free(p);
  }
  return ok;
}

/* Shows a chooser on `dir` until it has sniffed the store (the process's
 * POSIX lock on it is gone) or 8 s have passed. TRUE when it did. */
static gboolean show_chooser(const char *dir, ino_t store)
{
  GtkWidget *d = gtk_file_chooser_dialog_new("Choose a video", NULL, GTK_FILE_CHOOSER_ACTION_OPEN,
                                             "_Cancel", GTK_RESPONSE_CANCEL, NULL);
  gtk_file_chooser_set_current_folder(GTK_FILE_CHOOSER(d), dir);
  gtk_widget_show(d);
  gint64 end = g_get_monotonic_time() + 8 * G_USEC_PER_SEC;
  gboolean dropped = FALSE;
  while (!dropped && g_get_monotonic_time() < end) {
    while (gtk_events_pending())
      gtk_main_iteration();
    g_usleep(5000);
    dropped = holds_posix_lock(store) == 0;
  }
  gtk_widget_destroy(d);
  while (gtk_events_pending())
    gtk_main_iteration();
  return dropped;
}

static void test_chooser_then_other_process(void)
{
  gchar *dir = g_dir_make_tmp("armdyn-chooser-XXXXXX", NULL);
  gchar *path = g_build_filename(dir, "rep.db", NULL);
  GError *err = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &err);
  AD_CHECK_MSG(db != NULL, "%s", err ? err->message : "?");
  if (db) {
    AD_CHECK(add_patients(db, 3));
    ino_t store = inode_of(path, ""), wal = inode_of(path, "-wal"), shm = inode_of(path, "-shm");
    AD_CHECK_MSG(holds_posix_lock(store) == 1, "SQLite's lock is not in /proc/locks");
    gboolean dropped = show_chooser(dir, store);
    printf("the chooser dropped the process's SQLite locks: %s\n", dropped ? "yes" : "no (not exercised)");
    AD_CHECK_MSG(run_child("write", path) == 4, "the other process adds the 4th patient");
    AD_CHECK_MSG(inode_of(path, "-wal") == wal, "the other process removed or replaced the -wal");
    AD_CHECK_MSG(inode_of(path, "-shm") == shm, "the other process removed or replaced the -shm");
    AD_CHECK(add_patients(db, 3));
    AD_CHECK_MSG(run_child("read", path) == 7, "the other process sees all 7 patients");
    gint64 mine = ad_patient_count(db, &err);
    AD_CHECK_MSG(mine == 7, "the application sees %" G_GINT64_FORMAT " of 7", mine);
    ad_db_close(db);
    AD_CHECK_MSG(run_child("read", path) == 7, "the store holds all 7 after the application closed");
  }
  g_clear_error(&err);
  const char *suffix[] = {"", "-wal", "-shm"};
  for (int i = 0; i < 3; i++) {
    gchar *p = g_strconcat(path, suffix[i], NULL);
    g_unlink(p);
    g_free(p);
  }
  g_rmdir(dir);
  g_free(path);
  g_free(dir);
}

int main(int argc, char **argv)
{
  if (argc == 4 && g_str_equal(argv[1], "--child"))
    return child_main(argv[2], argv[3]);
  self_exe = argv[0];
  if (!g_file_test("/proc/locks", G_FILE_TEST_EXISTS)) {
    printf("no /proc/locks: skipped\n");
    return AD_TEST_SKIP;
  }
  gtk_init(&argc, &argv);
  AD_TEST_RUN(test_chooser_then_other_process);
  return ad_test_finish();
}
