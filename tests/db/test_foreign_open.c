/* test_foreign_open.c — the store stays whole when the application's own
 * process opens and closes the store's files outside SQLite (what a GTK
 * file chooser or the recent-files list does when GIO sniffs a content
 * type) while another process (armdyn-cli, sqlite3) uses the store.
 *
 * Without ad-db-guard.c such a close drops all of the process's SQLite
 * locks; the other process, on closing, believes it is the last
 * connection and deletes the -wal and -shm the first one is still
 * writing to. Matrix: how the files are opened (GIO content type of the
 * store, its -wal and -shm; plain open/read/close) × what the other
 * process does (reads through AdDb, writes a patient through AdDb, reads
 * with bare SQLite). Truth: the patients the test itself added, counted
 * again by a fresh process and after reopening. Last: a -wal removed
 * behind the store's back makes the next write fail with a message and
 * write nothing. */
#include "db-child.h"
#include "db-test.h"

#include <fcntl.h>
#include <gio/gio.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *self_exe;

/* ---- the other process -------------------------------------------------- */

static int child_main(const char *what, const char *path)
{
  gint64 n = -1;
  if (g_str_equal(what, "raw")) {
    sqlite3 *c = NULL;
    sqlite3_stmt *st = NULL;
    if (sqlite3_open_v2(path, &c, SQLITE_OPEN_READWRITE, NULL) == SQLITE_OK &&
        sqlite3_prepare_v2(c, "SELECT count(*) FROM patients", -1, &st, NULL) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW)
      n = sqlite3_column_int64(st, 0);
    sqlite3_finalize(st);
    sqlite3_close(c);
  } else {
    AdPatient *p = g_str_equal(what, "write") ? db_test_patient("Other Process") : NULL;
    n = db_child_count(path, p);
    ad_patient_free(p);
  }
  printf("%" G_GINT64_FORMAT "\n", n);
  return n >= 0 ? 0 : 1;
}

static gint64 run_child(const char *what, const char *path)
{
  g_autofree char *why = NULL;
  gint64 n = db_child_run(self_exe, what, path, &why);
  AD_CHECK_MSG(n >= 0, "the other process (%s) failed: %s", what, why);
  return n;
}

/* ---- what the chooser does in the application's process ------------------ */

static void sniff_gio(const char *path)
{
  GFile *f = g_file_new_for_path(path);
  GFileInfo *info = g_file_query_info(f, G_FILE_ATTRIBUTE_STANDARD_CONTENT_TYPE, G_FILE_QUERY_INFO_NONE,
                                      NULL, NULL);
  g_clear_object(&info);
  g_object_unref(f);
}

static void sniff_plain(const char *path)
{
  char buf[4096];
  int fd = open(path, O_RDONLY);
  if (fd >= 0) {
    ssize_t got = read(fd, buf, sizeof buf);
    (void)got;
    close(fd);
  }
}

static void sniff_all(const char *path, gboolean gio)
{
  const char *suffix[] = {"", "-wal", "-shm"};
  for (int i = 0; i < 3; i++) {
    gchar *p = g_strconcat(path, suffix[i], NULL);
    if (gio)
      sniff_gio(p);
    else
      sniff_plain(p);
    g_free(p);
  }
}

static ino_t inode_of(const char *path, const char *suffix)
{
  gchar *p = g_strconcat(path, suffix, NULL);
  struct stat st;
  ino_t ino = stat(p, &st) == 0 ? st.st_ino : 0;
  g_free(p);
  return ino;
}

static gboolean add_patients(AdDb *db, int n, const char *what)
{
  gboolean ok = TRUE;
  for (int i = 0; i < n; i++) {
    gchar *name = g_strdup_printf("%s %d", what, i);
    AdPatient *p = db_test_patient(name);
    GError *err = NULL;
    if (ad_patient_add(db, p, &err) <= 0) {
      fprintf(stderr, "adding %s: %s\n", name, err ? err->message : "?");
      ok = FALSE;
    }
    g_clear_error(&err);
    ad_patient_free(p);
    g_free(name);
  }
  return ok;
}

static void one_case(gboolean gio, const char *other)
{
  gchar *name = g_strdup_printf("store-%s-%s.db", gio ? "gio" : "plain", other);
  gchar *path = db_test_path(name);
  GError *err = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &err);
  AD_CHECK_MSG(db != NULL, "%s", err ? err->message : "?");
  if (!db)
    goto out;
  gint64 expect = 0, child_adds = g_str_equal(other, "write") ? 1 : 0;
  AD_CHECK(add_patients(db, 3, "Before"));
  expect += 3;
  ino_t wal = inode_of(path, "-wal"), shm = inode_of(path, "-shm");
  AD_CHECK(wal != 0 && shm != 0);

  sniff_all(path, gio);
  expect += child_adds;
  AD_CHECK_MSG(run_child(other, path) == expect, "%s/%s: the other process counts the patients", name, other);
  AD_CHECK_MSG(inode_of(path, "-wal") == wal, "%s: the -wal was removed or replaced by the other process", name);
  AD_CHECK_MSG(inode_of(path, "-shm") == shm, "%s: the -shm was removed or replaced by the other process", name);

  AD_CHECK(add_patients(db, 4, "After"));
  expect += 4;
  sniff_all(path, gio);
  expect += child_adds;
  AD_CHECK_MSG(run_child(other, path) == expect, "%s: the other process sees every write", name);
  gint64 mine = ad_patient_count(db, &err);
  AD_CHECK_MSG(mine == expect, "%s: %" G_GINT64_FORMAT " patients seen by the application, %" G_GINT64_FORMAT
               " written", name, mine, expect);
  ad_db_close(db);
  AD_CHECK_MSG(run_child("raw", path) == expect, "%s: after the application closed", name);
  AD_CHECK_MSG(inode_of(path, "-wal") == 0, "%s: the last connection removes its -wal as usual", name);
out:
  g_clear_error(&err);
  g_free(path);
  g_free(name);
}

static void test_matrix(void)
{
  const char *others[] = {"read", "write", "raw"};
  for (int g = 0; g < 2; g++)
    for (int o = 0; o < 3; o++)
      one_case(g == 1, others[o]);
}

/* Two AdDb on one file in one process: closing one must not drop the
 * other's protection (the guard is shared and closed with the last). */
static void test_two_in_process(void)
{
  gchar *path = db_test_path("two.db");
  GError *err = NULL;
  AdDb *a = ad_db_open(path, AD_DB_OPEN_CREATE, &err);
  AdDb *b = a ? ad_db_open(path, AD_DB_OPEN_DEFAULT, &err) : NULL;
  AD_CHECK_MSG(a && b, "%s", err ? err->message : "?");
  if (a && b) {
    AD_CHECK(add_patients(a, 2, "A"));
    ino_t wal = inode_of(path, "-wal");
    ad_db_close(a);
    AD_CHECK(run_child("raw", path) == 2);
    AD_CHECK_MSG(inode_of(path, "-wal") == wal, "closing one of two connections exposed the other");
    AD_CHECK(add_patients(b, 1, "B"));
    AD_CHECK(run_child("read", path) == 3);
  }
  ad_db_close(b);
  g_clear_error(&err);
  g_free(path);
}

/* The last defence: a -wal removed behind the store's back. */
static void test_journal_removed(void)
{
  gchar *path = db_test_path("removed.db");
  GError *err = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &err);
  AD_CHECK(db != NULL);
  if (db) {
    AD_CHECK(add_patients(db, 2, "Kept"));
    gchar *wal = g_strconcat(path, "-wal", NULL);
    AD_CHECK(g_unlink(wal) == 0);
    AdPatient *p = db_test_patient("Lost");
    AD_CHECK(ad_patient_add(db, p, &err) <= 0);
    AD_CHECK(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_IO));
    AD_CHECK_MSG(err && strstr(err->message, wal) && strstr(err->message, "open it again"), "message: %s",
                 err ? err->message : "(none)");
    ad_patient_free(p);
    g_free(wal);
    ad_db_close(db);
  }
  g_clear_error(&err);
  g_free(path);
}

int main(int argc, char **argv)
{
  if (argc == 4 && g_str_equal(argv[1], "--child"))
    return child_main(argv[2], argv[3]);
  self_exe = argv[0];
  AD_TEST_RUN(test_matrix);
  AD_TEST_RUN(test_two_in_process);
  AD_TEST_RUN(test_journal_removed);
  db_test_cleanup();
  return ad_test_finish();
}
