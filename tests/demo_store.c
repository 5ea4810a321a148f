/* demo_store.c — a fresh demo store for a test, made once and copied
 * (see demo_store.h). Plain GLib and SQLite on files the test owns.
 */
#include "demo_store.h"

#include <glib/gstdio.h>
#include <sqlite3.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Removes folder `dir`, its files and their folders (two levels: the
 * template and its videos). */
static void remove_tree(const char *dir)
{
  g_autoptr(GDir) d = g_dir_open(dir, 0, NULL);
  for (const char *n; d && (n = g_dir_read_name(d));) {
    g_autofree char *p = g_build_filename(dir, n, NULL);
    if (g_file_test(p, G_FILE_TEST_IS_DIR))
      remove_tree(p);
    else
      g_unlink(p);
  }
  g_rmdir(dir);
}

/* Copies file `from` to a new file `to` (0600). */
static gboolean copy_file(const char *from, const char *to, GError **error)
{
  g_autofree char *data = NULL;
  gsize n = 0;
  return g_file_get_contents(from, &data, &n, error) &&
         g_file_set_contents_full(to, data, (gssize)n, G_FILE_SET_CONTENTS_NONE, 0600, error);
}

/* Copies the files of folder `from` (flat) into the new folder `to`. */
static gboolean copy_folder(const char *from, const char *to, GError **error)
{
  g_autoptr(GDir) dir = g_dir_open(from, 0, error);
  if (!dir || g_mkdir(to, 0700) != 0) {
    if (dir)
      g_set_error(error, G_FILE_ERROR, G_FILE_ERROR_FAILED, "cannot make %s", to);
    return FALSE;
  }
  for (const char *n; (n = g_dir_read_name(dir));) {
    g_autofree char *a = g_build_filename(from, n, NULL), *b = g_build_filename(to, n, NULL);
    if (!copy_file(a, b, error))
      return FALSE;
  }
  return TRUE;
}

/* `old` replaced by `new` in every text cell of the store at `path` (the
 * demo's absolute paths of its videos folder: the videos, the cube
 * pictures, a session's notes). Plain SQL on a copy the test owns. */
static gboolean rewrite_paths(const char *path, const char *old, const char *new,
                              GError **error)
{
  sqlite3 *db = NULL;
  int rc = sqlite3_open_v2(path, &db, SQLITE_OPEN_READWRITE, NULL);
  sqlite3_stmt *tables = NULL;
  if (rc == SQLITE_OK)
    rc = sqlite3_prepare_v2(db, "SELECT t.name, c.name FROM sqlite_schema t, "
                                "pragma_table_info(t.name) c WHERE t.type = 'table' "
                                "AND c.type = 'TEXT'", -1, &tables, NULL);
  if (rc == SQLITE_OK)
    rc = sqlite3_exec(db, "BEGIN IMMEDIATE", NULL, NULL, NULL);
  while (rc == SQLITE_OK && sqlite3_step(tables) == SQLITE_ROW) {
    const unsigned char *col = sqlite3_column_text(tables, 1);
    char *sql = sqlite3_mprintf("UPDATE \"%w\" SET \"%w\" = replace(\"%w\", ?1, ?2) "
                                "WHERE instr(\"%w\", ?1) > 0",
                                sqlite3_column_text(tables, 0), col, col, col);
    sqlite3_stmt *st = NULL;
    rc = sqlite3_prepare_v2(db, sql, -1, &st, NULL);
    sqlite3_free(sql);
    if (rc == SQLITE_OK) {
      sqlite3_bind_text(st, 1, old, -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(st, 2, new, -1, SQLITE_TRANSIENT);
      rc = sqlite3_step(st) == SQLITE_DONE ? SQLITE_OK : sqlite3_errcode(db);
    }
    sqlite3_finalize(st);
  }
  if (rc == SQLITE_OK)
    rc = sqlite3_exec(db, "COMMIT", NULL, NULL, NULL);
  if (rc != SQLITE_OK)
    g_set_error(error, G_FILE_ERROR, G_FILE_ERROR_FAILED, "%s: %s", path, sqlite3_errmsg(db));
  sqlite3_finalize(tables);
  sqlite3_close_v2(db);
  return rc == SQLITE_OK;
}

/* The demo store at `path` as a copy of one made once in `dir` for this
 * build (see demo_store.h). */
static gboolean demo_copy(const char *dir, const char *path, GError **error)
{
  /* $ARMDYN_DEMO_KEY (files separated by ':'), else the program: the
   * link's target (what valgrind, too, says is running), not the link */
  const char *key = g_getenv("ARMDYN_DEMO_KEY");
  g_autofree char *exe = key && *key ? g_strdup(key) : g_file_read_link("/proc/self/exe", NULL);
  if (!exe)
    return ad_db_create_demo(path, error);
  g_auto(GStrv) files = g_strsplit(exe, G_SEARCHPATH_SEPARATOR_S, -1);
  g_autoptr(GString) stamp = g_string_new(NULL);
  for (char **f = files; *f; f++) {
    struct stat st;
    if (stat(*f, &st) != 0) /* (a key not built yet: no template) */
      return ad_db_create_demo(path, error);
    g_string_append_printf(stamp, "%s %lld %lld.%09ld\n", *f, (long long)st.st_size,
                           (long long)st.st_mtim.tv_sec, (long)st.st_mtim.tv_nsec);
  }
  g_autofree char *sum = g_compute_checksum_for_string(G_CHECKSUM_SHA1, stamp->str, -1);
  g_autofree char *name = g_strdup_printf("demo-%.16s", sum);
  g_autofree char *tdir = g_build_filename(dir, name, NULL);
  g_autofree char *tdb = g_build_filename(tdir, "demo.db", NULL);
  if (!g_file_test(tdb, G_FILE_TEST_IS_REGULAR)) {
    /* made beside, then renamed: another process sees all of it or none */
    g_autofree char *tmp = g_strdup_printf("%s.%d", tdir, (int)getpid());
    g_autofree char *tmp_db = g_build_filename(tmp, "demo.db", NULL);
    if (g_mkdir_with_parents(tmp, 0700) != 0 || !ad_db_create_demo(tmp_db, error))
      return FALSE;
    if (!rewrite_paths(tmp_db, tmp, tdir, error))
      return FALSE;
    if (g_rename(tmp, tdir) != 0) {
      remove_tree(tmp); /* another process made it first */
      if (!g_file_test(tdb, G_FILE_TEST_IS_REGULAR)) {
        g_set_error(error, G_FILE_ERROR, G_FILE_ERROR_FAILED, "cannot make %s", tdir);
        return FALSE;
      }
    }
  }
  g_autofree char *videos = g_strconcat(path, "-videos", NULL);
  g_autofree char *tvideos = g_strconcat(tdb, "-videos", NULL);
  if (g_file_test(path, G_FILE_TEST_EXISTS)) { /* as ad_db_create_demo: never overwrite */
    g_set_error(error, G_FILE_ERROR, G_FILE_ERROR_EXIST, "%s already exists", path);
    return FALSE;
  }
  if (!copy_file(tdb, path, error) || !copy_folder(tvideos, videos, error))
    return FALSE;
  return rewrite_paths(path, tvideos, videos, error);
}

gboolean ad_test_demo_store(const char *path, GError **error)
{
  const char *dir = g_getenv("ARMDYN_DEMO_TEMPLATE_DIR");
  return dir && *dir ? demo_copy(dir, path, error) : ad_db_create_demo(path, error);
}
