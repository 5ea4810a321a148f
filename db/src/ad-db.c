/* ad-db.c — opening, migrating and closing the store. Checking, backing
 * up, verifying and restoring it are in ad-db-check.c; the helpers every
 * module shares (statement cache, errors, transactions, audit log) in
 * ad-db-helpers.c. See ad-db.h for the rules it enforces.
 *
 * Order on open matters: nothing is written to a file before it has been
 * recognised as ours (application_id, or a brand-new empty file) and has
 * passed the integrity check — even `journal_mode=WAL` rewrites the
 * header, so it comes after. A corrupt or foreign file is left
 * byte-identical.
 */
#include "ad-db-private.h"
#include "ad-patient.h"

#include <errno.h>
#include <fcntl.h>
#include <glib/gstdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

G_DEFINE_QUARK(ad-db-error-quark, ad_db_error)

/* ---- paths ------------------------------------------------------------- */

gchar *ad_db_default_path(void)
{
  return g_build_filename(g_get_user_data_dir(), "armdyn", "armdyn.db", NULL);
}

gchar *ad_db_resolve_path(const char *override)
{
  if (override && *override)
    return g_strdup(override);
  const char *env = g_getenv("ARMDYN_DB");
  if (env && *env)
    return g_strdup(env);
  return ad_db_default_path();
}

/* Creates an empty file readable by its owner only (SQLite gives the -wal
 * and -shm files the same mode). FALSE with error when it exists or
 * cannot be made. */
gboolean ad_db_create_private_file(const char *path, GError **error)
{
  gchar *dir = g_path_get_dirname(path);
  int made = g_mkdir_with_parents(dir, 0700);
  int saved = errno;
  if (made != 0) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO, _("%s: cannot create the folder: %s."), dir,
                g_strerror(saved));
    g_free(dir);
    return FALSE;
  }
  g_free(dir);
  int fd = open(path, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    saved = errno;
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO, _("%s: cannot create the file: %s."), path,
                g_strerror(saved));
    return FALSE;
  }
  /* The umask may have taken bits away, never added: 0600 holds. */
  close(fd);
  return TRUE;
}

/* ---- open -------------------------------------------------------------- */

AdDb *ad_db_alloc(const char *path)
{
  AdDb *db = g_new0(AdDb, 1);
  db->path = g_strdup(path);
  db->actor = g_strdup(g_get_user_name());
  db->stmts = g_hash_table_new(g_str_hash, g_str_equal);
  return db;
}

void ad_db_close(AdDb *db)
{
  if (!db)
    return;
  if (db->conn) {
    GHashTableIter it;
    gpointer st;
    g_hash_table_iter_init(&it, db->stmts);
    while (g_hash_table_iter_next(&it, NULL, &st))
      sqlite3_finalize(st);
    ad_db_guard_release(db);
    sqlite3_close_v2(db->conn);
  }
  g_hash_table_destroy(db->stmts);
  g_free(db->path);
  g_free(db->actor);
  g_free(db);
}

static gboolean query_int(AdDb *db, const char *sql, gint64 *out, GError **error,
                          const char *what)
{
  sqlite3_stmt *st = ad_db_stmt(db, sql, error);
  if (!st)
    return FALSE;
  int rc = sqlite3_step(st);
  if (rc != SQLITE_ROW) {
    ad_db_fail(db, error, what);
    sqlite3_reset(st);
    return FALSE;
  }
  *out = sqlite3_column_int64(st, 0);
  sqlite3_reset(st);
  return TRUE;
}

/* Recognises the file before anything is written: ours, new and empty,
 * or refused. */
gboolean ad_db_identify(AdDb *db, gboolean *is_new, GError **error)
{
  /* One statement, so one read transaction: another process creating the
   * store at the same moment is seen either before or after, never half. */
  gint64 app_id = 0, version = 0, objects = 0;
  GError *local = NULL;
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT (SELECT application_id FROM pragma_application_id),"
                                    " (SELECT user_version FROM pragma_user_version),"
                                    " (SELECT count(*) FROM sqlite_schema)", &local);
  int rc = st ? sqlite3_step(st) : SQLITE_ERROR;
  if (rc == SQLITE_ROW) {
    app_id = sqlite3_column_int64(st, 0);
    version = sqlite3_column_int64(st, 1);
    objects = sqlite3_column_int64(st, 2);
  } else if (st) {
    ad_db_fail(db, &local, "reading the header");
  }
  if (st)
    sqlite3_reset(st);
  if (rc != SQLITE_ROW) {
    int xrc = sqlite3_extended_errcode(db->conn) & 0xff;
    if (xrc == SQLITE_NOTADB) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_FOREIGN,
                  _("%s is not an ArmDyn database (not an SQLite file); it was not changed."),
                  db->path);
      g_error_free(local);
    } else if (xrc == SQLITE_CORRUPT) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_CORRUPT,
                  _("%s is damaged and was not changed (%s). Restore it from a backup."),
                  db->path, local->message);
      g_error_free(local);
    } else {
      g_propagate_error(error, local);
    }
    return FALSE;
  }
  *is_new = app_id == 0 && version == 0 && objects == 0;
  if (!*is_new && app_id != AD_DB_APPLICATION_ID) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_FOREIGN,
                _("%s is an SQLite file of another program (application id %lld); it was not changed."),
                db->path, (long long)app_id);
    return FALSE;
  }
  if (version > AD_DB_SCHEMA_VERSION) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_TOO_NEW,
                _("%s was written by a newer ArmDyn (schema version %lld, this program knows %d); update ArmDyn to open it."),
                db->path, (long long)version, AD_DB_SCHEMA_VERSION);
    return FALSE;
  }
  db->schema_version = (int)version;
  return TRUE;
}

/* ad_fold(text): the search key of a text (ad_text_fold), for the
 * migration that re-keys the patients when the folding rules change. */
static void sql_fold(sqlite3_context *ctx, int argc, sqlite3_value **argv)
{
  gchar *folded = ad_text_fold((const char *)sqlite3_value_text(argv[0]));
  sqlite3_result_text(ctx, folded, -1, g_free);
}

static gboolean configure(AdDb *db, GError **error)
{
  if (sqlite3_create_function(db->conn, "ad_fold", 1, SQLITE_UTF8 | SQLITE_DETERMINISTIC, NULL,
                              sql_fold, NULL, NULL) != SQLITE_OK)
    return ad_db_fail(db, error, _("configuring the connection"));
  sqlite3_stmt *st = ad_db_stmt(db, "PRAGMA journal_mode = WAL", error);
  if (!st)
    return FALSE;
  /* Switching a new file to WAL needs it alone for a moment, and SQLite
   * does not always call the busy handler here: retry up to the timeout
   * when another process opens the same new file. */
  int rc;
  for (int waited_ms = 0;
       ((rc = sqlite3_step(st)) & 0xff) == SQLITE_BUSY && waited_ms < AD_DB_BUSY_TIMEOUT_MS;
       waited_ms += 10) {
    sqlite3_reset(st);
    sqlite3_sleep(10);
  }
  if (rc != SQLITE_ROW) {
    ad_db_fail(db, error, _("switching to write-ahead logging"));
    sqlite3_reset(st);
    return FALSE;
  }
  gboolean wal = g_ascii_strcasecmp((const char *)sqlite3_column_text(st, 0), "wal") == 0;
  sqlite3_reset(st);
  if (!wal) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO,
                _("%s: write-ahead logging is not available on this file system."), db->path);
    return FALSE;
  }
  if (!ad_db_exec(db, "PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON", error,
                  _("configuring the connection")))
    return FALSE;
  gint64 fk = 0;
  if (!query_int(db, "PRAGMA foreign_keys", &fk, error, _("configuring the connection")))
    return FALSE;
  if (fk != 1) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_SQLITE,
                _("%s: this SQLite cannot enforce foreign keys."), db->path);
    return FALSE;
  }
  return TRUE;
}

/* "<path><infix><UTC time><suffix>" that does not exist yet; a counter
 * is added when two copies fall in the same second. */
gchar *ad_db_fresh_copy_path(const char *path, const char *infix, const char *suffix)
{
  GDateTime *now = g_date_time_new_now_utc();
  gchar *stamp = g_date_time_format(now, "%Y%m%dT%H%M%SZ");
  g_date_time_unref(now);
  gchar *dest = g_strdup_printf("%s%s%s%s", path, infix, stamp, suffix);
  for (int i = 2; g_file_test(dest, G_FILE_TEST_EXISTS); i++) {
    g_free(dest);
    dest = g_strdup_printf("%s%s%s-%d%s", path, infix, stamp, i, suffix);
  }
  g_free(stamp);
  return dest;
}

/* "<path>.v<N>.<UTC time>.bak", made before the first migration. */
static gboolean backup_before_migration(AdDb *db, GError **error)
{
  gchar *infix = g_strdup_printf(".v%d.", db->schema_version);
  gchar *dest = ad_db_fresh_copy_path(db->path, infix, ".bak");
  gboolean ok = ad_db_backup(db, dest, error);
  g_free(dest);
  g_free(infix);
  return ok;
}

/* The checks of ad_db_open() that must not write: ours (or new and
 * empty), not newer, integrity. On a read-only connection. */
static gboolean probe(const char *path, AdDbOpenFlags flags, GError **error)
{
  AdDb *ro = ad_db_alloc(path);
  int rc = sqlite3_open_v2(path, &ro->conn, SQLITE_OPEN_READONLY | SQLITE_OPEN_EXRESCODE, NULL);
  gboolean ok = rc == SQLITE_OK;
  if (!ok) {
    if (ro->conn)
      ad_db_fail(ro, error, _("opening"));
    else
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO, _("%s: cannot open: %s."), path,
                  sqlite3_errstr(rc));
  }
  if (ok)
    sqlite3_busy_timeout(ro->conn, AD_DB_BUSY_TIMEOUT_MS);
  gboolean is_new = FALSE;
  if (ok)
    ok = ad_db_identify(ro, &is_new, error);
  if (ok && !is_new) {
    GPtrArray *problems =
        ad_db_integrity_problems(ro, (flags & AD_DB_OPEN_QUICK_CHECK) != 0, FALSE, error);
    ok = problems != NULL;
    if (ok && problems->len > 0)
      ok = ad_db_set_corrupt_error(ro, problems, error);
    if (problems)
      g_ptr_array_unref(problems);
  }
  ad_db_close(ro);
  return ok;
}

AdDb *ad_db_open(const char *path, AdDbOpenFlags flags, GError **error)
{
  g_return_val_if_fail(path && *path, NULL);
  if (g_file_test(path, G_FILE_TEST_IS_DIR)) {
    /* SQLite would only say "disk I/O error". */
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO,
                _("%s is a folder, not a database file."), path);
    return NULL;
  }
  if (!g_file_test(path, G_FILE_TEST_EXISTS)) {
    if (!(flags & AD_DB_OPEN_CREATE)) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO, _("%s: no such database."), path);
      return NULL;
    }
    GError *local = NULL;
    /* Losing a creation race to another process is fine: open theirs. */
    if (!ad_db_create_private_file(path, &local) && !g_file_test(path, G_FILE_TEST_EXISTS)) {
      g_propagate_error(error, local);
      return NULL;
    }
    g_clear_error(&local);
  }
  /* Recognise and check the file on a read-only connection first: even
   * closing a read-write connection may checkpoint a left-over WAL into
   * the file, and a refused file must stay byte-identical. */
  if (!probe(path, flags, error))
    return NULL;
  AdDb *db = ad_db_alloc(path);
  int rc = sqlite3_open_v2(path, &db->conn, SQLITE_OPEN_READWRITE | SQLITE_OPEN_EXRESCODE, NULL);
  if (rc != SQLITE_OK) {
    if (db->conn)
      ad_db_fail(db, error, _("opening"));
    else
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO, _("%s: cannot open: %s."), path,
                  sqlite3_errstr(rc));
    ad_db_close(db);
    return NULL;
  }
  sqlite3_busy_timeout(db->conn, AD_DB_BUSY_TIMEOUT_MS);
  /* SQLite quietly opens a file it may not write read-only; every save
   * would then fail, so say it now. */
  if (sqlite3_db_readonly(db->conn, "main") == 1) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_IO,
                _("%s cannot be written (check its permissions and its folder's); it was not changed."),
                path);
    goto fail;
  }
  /* Again on this connection: another process may have created the store
   * since the probe. */
  gboolean is_new = FALSE;
  if (!ad_db_identify(db, &is_new, error))
    goto fail;
  if (!configure(db, error))
    goto fail;
  if (!is_new && db->schema_version < AD_DB_SCHEMA_VERSION && !backup_before_migration(db, error))
    goto fail;
  if (!ad_db_migrate(db, error))
    goto fail;
  ad_db_guard_take(db);
  return db;
fail:
  ad_db_close(db);
  return NULL;
}

const char *ad_db_get_path(const AdDb *db)
{
  return db->path;
}

int ad_db_get_schema_version(const AdDb *db)
{
  return db->schema_version;
}

void ad_db_set_actor(AdDb *db, const char *actor)
{
  g_free(db->actor);
  db->actor = g_strdup(actor && *actor ? actor : g_get_user_name());
}

const char *ad_db_get_actor(const AdDb *db)
{
  return db->actor;
}
