/* ad-db-helpers.c — the helpers every module of db/ shares: SQLite errors
 * as GErrors, the statement cache, transactions, text and number columns,
 * the audit log writer, and the counts shown before a delete.
 * Declared in ad-db-private.h (ad_db_counts_describe in ad-db.h); the
 * connection itself is opened, checked and closed in ad-db.c.
 */
#include "ad-db-private.h"

#include <locale.h>
#include <math.h>
#include <string.h>

/* ---- shared helpers ---------------------------------------------------- */

AdDbErrorCode ad_db_code_for_sqlite(int rc)
{
  switch (rc & 0xff) {
  case SQLITE_BUSY:
  case SQLITE_LOCKED: return AD_DB_ERROR_BUSY;
  case SQLITE_CONSTRAINT: return AD_DB_ERROR_CONSTRAINT;
  case SQLITE_CORRUPT:
  case SQLITE_NOTADB: return AD_DB_ERROR_CORRUPT;
  case SQLITE_CANTOPEN:
  case SQLITE_IOERR:
  case SQLITE_FULL:
  case SQLITE_READONLY: return AD_DB_ERROR_IO;
  default: return AD_DB_ERROR_SQLITE;
  }
}

gboolean ad_db_fail(AdDb *db, GError **error, const char *what)
{
  /* Code and message are read together, before anything else can touch
   * the connection. */
  int rc = sqlite3_extended_errcode(db->conn);
  const char *msg = sqlite3_errmsg(db->conn);
  g_set_error(error, AD_DB_ERROR, ad_db_code_for_sqlite(rc),
              _("%s: %s failed: %s (SQLite error %d)."), db->path, what, msg, rc);
  return FALSE;
}

sqlite3_stmt *ad_db_stmt(AdDb *db, const char *sql, GError **error)
{
  sqlite3_stmt *st = g_hash_table_lookup(db->stmts, sql);
  if (st) {
    sqlite3_reset(st);
    sqlite3_clear_bindings(st);
    return st;
  }
  if (sqlite3_prepare_v3(db->conn, sql, -1, SQLITE_PREPARE_PERSISTENT, &st, NULL) != SQLITE_OK) {
    ad_db_fail(db, error, _("preparing a query"));
    sqlite3_finalize(st);
    return NULL;
  }
  g_hash_table_insert(db->stmts, (gpointer)sql, st);
  return st;
}

gboolean ad_db_step_done(AdDb *db, sqlite3_stmt *st, GError **error, const char *what)
{
  int rc = sqlite3_step(st);
  gboolean ok = rc == SQLITE_DONE;
  if (!ok)
    ad_db_fail(db, error, what);
  sqlite3_reset(st);
  return ok;
}

gboolean ad_db_count(AdDb *db, const char *sql, gint64 id, gint64 *out, GError **error,
                     const char *what)
{
  sqlite3_stmt *st = ad_db_stmt(db, sql, error);
  if (!st)
    return FALSE;
  sqlite3_bind_int64(st, 1, id);
  int rc = sqlite3_step(st);
  if (rc == SQLITE_ROW)
    *out = sqlite3_column_int64(st, 0);
  else
    ad_db_fail(db, error, what);
  sqlite3_reset(st);
  return rc == SQLITE_ROW;
}

gboolean ad_db_exec(AdDb *db, const char *sql, GError **error, const char *what)
{
  if (sqlite3_exec(db->conn, sql, NULL, NULL, NULL) != SQLITE_OK)
    return ad_db_fail(db, error, what);
  return TRUE;
}

gboolean ad_db_begin(AdDb *db, GError **error)
{
  if (db->tx_depth == 0) {
    if (!ad_db_guard_check(db, error))
      return FALSE;
    sqlite3_stmt *st = ad_db_stmt(db, "BEGIN IMMEDIATE", error);
    if (!st || !ad_db_step_done(db, st, error, _("starting a transaction")))
      return FALSE;
    db->tx_failed = FALSE;
  }
  db->tx_depth++;
  return TRUE;
}

static void rollback(AdDb *db)
{
  /* After some errors SQLite has already rolled back by itself. */
  if (!sqlite3_get_autocommit(db->conn))
    sqlite3_exec(db->conn, "ROLLBACK", NULL, NULL, NULL);
}

gboolean ad_db_end(AdDb *db, gboolean ok, GError **error)
{
  g_return_val_if_fail(db->tx_depth > 0, FALSE);
  if (!ok)
    db->tx_failed = TRUE;
  if (--db->tx_depth > 0)
    return ok;
  if (db->tx_failed) {
    rollback(db);
    /* The failing step set its own error; the caller who ends with ok =
     * TRUE must still learn why FALSE comes back. */
    if (ok)
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_SQLITE,
                  _("%s: a step of the transaction failed, so none of its changes were saved."),
                  db->path);
    return FALSE;
  }
  GError *local = NULL;
  sqlite3_stmt *st = ad_db_stmt(db, "COMMIT", &local);
  if (st && ad_db_step_done(db, st, &local, _("saving the changes")))
    return TRUE;
  rollback(db);
  g_propagate_error(error, local);
  return FALSE;
}

gboolean ad_db_transaction_begin(AdDb *db, GError **error)
{
  return ad_db_begin(db, error);
}

gboolean ad_db_transaction_end(AdDb *db, gboolean ok, GError **error)
{
  return ad_db_end(db, ok, error);
}

gchar *ad_db_now_utc(void)
{
  GDateTime *now = g_date_time_new_now_utc();
  gchar *s = g_date_time_format(now, "%Y-%m-%dT%H:%M:%SZ");
  g_date_time_unref(now);
  return s;
}

int ad_db_bind_text(sqlite3_stmt *st, int index, const char *text)
{
  if (!text)
    return sqlite3_bind_null(st, index);
  return sqlite3_bind_text(st, index, text, (int)strlen(text), SQLITE_TRANSIENT);
}

int ad_db_bind_double_or_null(sqlite3_stmt *st, int index, double v)
{
  return isfinite(v) ? sqlite3_bind_double(st, index, v) : sqlite3_bind_null(st, index);
}

gchar *ad_db_column_text(sqlite3_stmt *st, int col)
{
  if (sqlite3_column_type(st, col) == SQLITE_NULL)
    return NULL;
  const unsigned char *t = sqlite3_column_text(st, col);
  int n = sqlite3_column_bytes(st, col);
  return g_strndup((const char *)t, (gsize)n);
}

double ad_db_column_double_or_nan(sqlite3_stmt *st, int col)
{
  if (sqlite3_column_type(st, col) == SQLITE_NULL)
    return (double)NAN;
  return sqlite3_column_double(st, col);
}

gboolean ad_db_audit(AdDb *db, const char *action, const char *entity, gint64 entity_id,
                     const char *detail, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db,
      "INSERT INTO audit_log (at_utc, actor, action, entity, entity_id, detail)"
      " VALUES (?1, ?2, ?3, ?4, ?5, ?6)", error);
  if (!st)
    return FALSE;
  gchar *now = ad_db_now_utc();
  ad_db_bind_text(st, 1, now);
  ad_db_bind_text(st, 2, db->actor);
  ad_db_bind_text(st, 3, action);
  ad_db_bind_text(st, 4, entity);
  sqlite3_bind_int64(st, 5, entity_id);
  ad_db_bind_text(st, 6, detail);
  g_free(now);
  return ad_db_step_done(db, st, error, _("writing the audit log"));
}

void ad_db_note_change(GString *changed, gboolean differs, const char *column)
{
  if (differs)
    g_string_append_printf(changed, "%s%s", changed->len ? "," : "", column);
}

/* ---- counts ------------------------------------------------------------ */

gchar *ad_db_counts_describe(const AdDbCounts *c)
{
  GString *s = g_string_new(NULL);
  struct {
    gint64 n;
    const char *one, *many;
  } parts[] = {
    /* Translators: parts of "2 sessions, 7 trials" in a delete confirmation. */
    {c->sessions, N_("%lld session"), N_("%lld sessions")},
    {c->calibrations, N_("%lld calibration"), N_("%lld calibrations")},
    {c->trials, N_("%lld trial"), N_("%lld trials")},
    {c->points, N_("%lld digitised point"), N_("%lld digitised points")},
    {c->analyses, N_("%lld analysis"), N_("%lld analyses")},
    {c->reports, N_("%lld report"), N_("%lld reports")},
  };
  for (gsize i = 0; i < G_N_ELEMENTS(parts); i++) {
    if (parts[i].n <= 0)
      continue;
    if (s->len)
      g_string_append(s, _(", "));
    const char *fmt = g_dngettext(GETTEXT_PACKAGE, parts[i].one, parts[i].many,
                                  (gulong)parts[i].n);
    /* The formats come from the table above (all "%lld …"). */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
    g_string_append_printf(s, fmt, (long long)parts[i].n);
#pragma GCC diagnostic pop
  }
  return g_string_free(s, FALSE);
}

void ad_db_append_c(GString *g, const char *fmt, ...)
{
  locale_t c = newlocale(LC_ALL_MASK, "C", (locale_t)0);
  locale_t old = c ? uselocale(c) : (locale_t)0;
  va_list ap;
  va_start(ap, fmt);
  g_string_append_vprintf(g, fmt, ap);
  va_end(ap);
  if (c) {
    uselocale(old);
    freelocale(c);
  }
}

GArray *ad_db_skipped_points(AdDb *db, const char *sql, gint64 key, gint64 key2, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, sql, error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, key);
  if (key2 >= 0)
    sqlite3_bind_int64(st, 2, key2);
  GArray *a = g_array_new(FALSE, FALSE, sizeof(int));
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    int i = sqlite3_column_int(st, 0);
    g_array_append_val(a, i);
  }
  sqlite3_reset(st);
  if (rc != SQLITE_DONE) {
    g_array_unref(a);
    ad_db_fail(db, error, _("reading the control points"));
    return NULL;
  }
  return a;
}
