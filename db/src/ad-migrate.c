/* ad-migrate.c — the migrations N → N+1 (PRAGMA user_version): each step
 * of ad-schema.c in its own BEGIN IMMEDIATE … COMMIT that also sets the
 * version, checked for dangling references before it commits. Run by
 * ad_db_open (ad-db.c) and after a restore (ad-db-check.c).
 */
#include "ad-db-private.h"

static gboolean read_user_version(AdDb *db, int *version, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "PRAGMA user_version", error);
  if (!st)
    return FALSE;
  if (sqlite3_step(st) != SQLITE_ROW)
    return ad_db_fail(db, error, _("reading the schema version"));
  *version = sqlite3_column_int(st, 0);
  sqlite3_reset(st);
  return TRUE;
}

/* foreign_key_check inside the migration's transaction: any row means the
 * step would leave dangling references, so it is rolled back. */
static gboolean foreign_keys_clean(AdDb *db, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "PRAGMA foreign_key_check", error);
  if (!st)
    return FALSE;
  int rc = sqlite3_step(st);
  if (rc == SQLITE_ROW) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_CORRUPT,
                _("%s: table %s has a reference to a missing row of %s; the migration was not made."),
                db->path, (const char *)sqlite3_column_text(st, 0),
                (const char *)sqlite3_column_text(st, 2));
    sqlite3_reset(st);
    return FALSE;
  }
  sqlite3_reset(st);
  if (rc != SQLITE_DONE)
    return ad_db_fail(db, error, _("checking foreign keys"));
  return TRUE;
}

static gboolean migrate_one(AdDb *db, int to, GError **error)
{
  if (!ad_db_begin(db, error))
    return FALSE;
  /* Another process may have migrated the file while we waited. */
  int now = 0;
  gboolean ok = read_user_version(db, &now, error);
  if (ok && now < to) {
    for (const char *const *sql = ad_db_schema_step(to); ok && *sql; sql++)
      ok = ad_db_exec(db, *sql, error, _("updating the database structure"));
    if (ok) {
      gchar *sql = g_strdup_printf("PRAGMA application_id = %d; PRAGMA user_version = %d;",
                                   AD_DB_APPLICATION_ID, to);
      ok = ad_db_exec(db, sql, error, _("recording the schema version"));
      g_free(sql);
    }
    if (ok)
      ok = foreign_keys_clean(db, error);
  }
  return ad_db_end(db, ok, error);
}

gboolean ad_db_migrate(AdDb *db, GError **error)
{
  for (;;) {
    int version = 0;
    if (!read_user_version(db, &version, error))
      return FALSE;
    if (version >= AD_DB_SCHEMA_VERSION) {
      db->schema_version = version;
      return TRUE;
    }
    if (!migrate_one(db, version + 1, error))
      return FALSE;
  }
}
