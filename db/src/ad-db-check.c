/* ad-db-check.c — checking the store, and its backups: the integrity and
 * foreign key checks (also run by ad_db_open, ad-db.c), a backup into a new
 * private file, checking a backup file, and restoring one in place (the
 * store kept beside it first, then brought up to date). See ad-db.h.
 */
#include "ad-db-private.h"

#include <glib/gstdio.h>
#include <string.h>

/* Problems reported by integrity_check/quick_check or foreign_key_check;
 * an empty array when clean. */
GPtrArray *ad_db_integrity_problems(AdDb *db, gboolean quick, gboolean foreign_keys,
                                    GError **error)
{
  GPtrArray *problems = g_ptr_array_new_with_free_func(g_free);
  sqlite3_stmt *st = ad_db_stmt(db, quick ? "PRAGMA quick_check" : "PRAGMA integrity_check",
                                error);
  if (!st)
    goto fail;
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    const char *line = (const char *)sqlite3_column_text(st, 0);
    if (line && strcmp(line, "ok") != 0)
      g_ptr_array_add(problems, g_strdup(line));
  }
  sqlite3_reset(st);
  if (rc != SQLITE_DONE) {
    /* A file so damaged that the check cannot run is corrupt too. */
    int xrc = sqlite3_extended_errcode(db->conn);
    if ((xrc & 0xff) == SQLITE_CORRUPT || (xrc & 0xff) == SQLITE_NOTADB) {
      g_ptr_array_add(problems, g_strdup(sqlite3_errmsg(db->conn)));
      return problems;
    }
    ad_db_fail(db, error, _("checking the integrity"));
    goto fail;
  }
  if (foreign_keys) {
    st = ad_db_stmt(db, "PRAGMA foreign_key_check", error);
    if (!st)
      goto fail;
    while ((rc = sqlite3_step(st)) == SQLITE_ROW)
      g_ptr_array_add(problems,
                      g_strdup_printf(_("row %lld of table %s refers to a missing row of %s"),
                                      (long long)sqlite3_column_int64(st, 1),
                                      (const char *)sqlite3_column_text(st, 0),
                                      (const char *)sqlite3_column_text(st, 2)));
    sqlite3_reset(st);
    if (rc != SQLITE_DONE) {
      ad_db_fail(db, error, _("checking foreign keys"));
      goto fail;
    }
  }
  return problems;
fail:
  g_ptr_array_unref(problems);
  return NULL;
}

gboolean ad_db_set_corrupt_error(AdDb *db, GPtrArray *problems, GError **error)
{
  GString *all = g_string_new(NULL);
  for (guint i = 0; i < problems->len && i < 5; i++)
    g_string_append_printf(all, "%s%s", i ? "; " : "", (const char *)problems->pdata[i]);
  g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_CORRUPT,
              _("%s is damaged and was not changed (%u problems: %s). Restore it from a backup."),
              db->path, problems->len, all->str);
  g_string_free(all, TRUE);
  return FALSE;
}

gboolean ad_db_check(AdDb *db, GPtrArray **problems, GError **error)
{
  GPtrArray *found = ad_db_integrity_problems(db, FALSE, TRUE, error);
  if (!found)
    return FALSE;
  gboolean clean = found->len == 0;
  if (!clean)
    ad_db_set_corrupt_error(db, found, error);
  if (problems)
    *problems = found;
  else
    g_ptr_array_unref(found);
  return clean;
}

gboolean ad_db_backup(AdDb *db, const char *dest_path, GError **error)
{
  g_return_val_if_fail(dest_path && *dest_path, FALSE);
  if (g_file_test(dest_path, G_FILE_TEST_EXISTS)) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO,
                _("%s already exists; a backup never overwrites a file."), dest_path);
    return FALSE;
  }
  if (!ad_db_create_private_file(dest_path, error))
    return FALSE;
  sqlite3 *dest = NULL;
  int rc = sqlite3_open_v2(dest_path, &dest, SQLITE_OPEN_READWRITE | SQLITE_OPEN_EXRESCODE, NULL);
  if (rc == SQLITE_OK) {
    sqlite3_backup *b = sqlite3_backup_init(dest, "main", db->conn, "main");
    if (b) {
      /* Copy in one go; if another connection holds a lock, wait and retry
       * (a step restarts when the source changes under it). */
      while ((rc = sqlite3_backup_step(b, -1)) == SQLITE_BUSY || rc == SQLITE_LOCKED)
        sqlite3_sleep(20);
      sqlite3_backup_finish(b);
    }
    rc = sqlite3_extended_errcode(dest);
    /* The copy carries the source's WAL flag; a backup is one self-contained
     * file, so it goes back to a rollback journal. */
    if (rc == SQLITE_OK &&
        sqlite3_exec(dest, "PRAGMA journal_mode = DELETE", NULL, NULL, NULL) != SQLITE_OK)
      rc = sqlite3_extended_errcode(dest);
  }
  if (rc != SQLITE_OK && rc != SQLITE_DONE) {
    g_set_error(error, AD_DB_ERROR, ad_db_code_for_sqlite(rc),
                _("%s: the backup failed: %s (SQLite error %d)."), dest_path,
                dest ? sqlite3_errmsg(dest) : sqlite3_errstr(rc), rc);
    sqlite3_close_v2(dest);
    g_unlink(dest_path);
    return FALSE;
  }
  sqlite3_close_v2(dest);
  return TRUE;
}

/* Opens `path` read-only and checks it as ad_db_open() would (ours, not
 * empty, not newer, integrity and foreign keys clean). Returns the
 * connection for reading, or NULL with error. */
static AdDb *open_verified(const char *path, GError **error)
{
  if (!g_file_test(path, G_FILE_TEST_IS_REGULAR)) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO, _("%s: no such file."), path);
    return NULL;
  }
  AdDb *src = ad_db_alloc(path);
  int rc = sqlite3_open_v2(path, &src->conn, SQLITE_OPEN_READONLY | SQLITE_OPEN_EXRESCODE, NULL);
  gboolean ok = rc == SQLITE_OK;
  if (!ok)
    ad_db_fail(src, error, _("opening"));
  gboolean is_new = FALSE;
  if (ok)
    ok = ad_db_identify(src, &is_new, error);
  if (ok && is_new) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_FOREIGN, _("%s is empty, not an ArmDyn database."),
                path);
    ok = FALSE;
  }
  if (ok) {
    GPtrArray *problems = ad_db_integrity_problems(src, FALSE, TRUE, error);
    ok = problems != NULL;
    if (ok && problems->len > 0)
      ok = ad_db_set_corrupt_error(src, problems, error);
    if (problems)
      g_ptr_array_unref(problems);
  }
  if (!ok) {
    ad_db_close(src);
    return NULL;
  }
  return src;
}

gboolean ad_db_verify_file(const char *path, int *schema_version, GError **error)
{
  AdDb *src = open_verified(path, error);
  if (!src)
    return FALSE;
  if (schema_version)
    *schema_version = src->schema_version;
  ad_db_close(src);
  return TRUE;
}

gboolean ad_db_restore(AdDb *db, const char *backup_path, GError **error)
{
  g_return_val_if_fail(db->tx_depth == 0, FALSE);
  AdDb *src = open_verified(backup_path, error);
  if (!src)
    return FALSE;
  gchar *keep = ad_db_fresh_copy_path(db->path, ".before-restore.", "");
  gboolean ok = ad_db_backup(db, keep, error);
  g_free(keep);
  if (ok) {
    sqlite3_backup *b = sqlite3_backup_init(db->conn, "main", src->conn, "main");
    if (!b) {
      ok = ad_db_fail(db, error, _("restoring the backup"));
    } else {
      int rc;
      while ((rc = sqlite3_backup_step(b, -1)) == SQLITE_BUSY || rc == SQLITE_LOCKED)
        sqlite3_sleep(20);
      sqlite3_backup_finish(b);
      if (rc != SQLITE_DONE)
        ok = ad_db_fail(db, error, _("restoring the backup"));
    }
  }
  ad_db_close(src);
  /* A backup of an older version is brought up to date in place. */
  if (ok)
    ok = ad_db_migrate(db, error);
  return ok;
}
