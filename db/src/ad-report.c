/* ad-report.c — the reports written for a session, with the hash of the
 * file so that a later copy can be recognised as the one issued. */
#include "ad-db-private.h"
#include "ad-report.h"
#include "ad-trial.h"

void ad_report_free(AdReport *r)
{
  if (!r)
    return;
  g_free(r->file_path);
  g_free(r->file_sha256);
  g_free(r->created_at);
  g_free(r);
}

gint64 ad_report_add(AdDb *db, gint64 session_id, const char *file_path, GError **error)
{
  if (!ad_db_check_text(file_path, TRUE, _("Report file"), error))
    return 0;
  gchar *hash = ad_file_sha256(file_path, error);
  if (!hash)
    return 0;
  if (!ad_db_begin(db, error)) {
    g_free(hash);
    return 0;
  }
  gchar *now = ad_db_now_utc();
  sqlite3_stmt *st = ad_db_stmt(db, "INSERT INTO reports (session_id, file_path, file_sha256,"
                                    " created_at) VALUES (?1, ?2, ?3, ?4)", error);
  gboolean ok = st != NULL;
  gint64 id = 0;
  if (ok) {
    sqlite3_bind_int64(st, 1, session_id);
    ad_db_bind_text(st, 2, file_path);
    ad_db_bind_text(st, 3, hash);
    ad_db_bind_text(st, 4, now);
    ok = ad_db_step_done(db, st, error, _("recording the report"));
  }
  if (ok) {
    id = sqlite3_last_insert_rowid(db->conn);
    ok = ad_db_audit(db, "insert", "report", id, file_path, error);
  }
  g_free(now);
  g_free(hash);
  return ad_db_end(db, ok, error) ? id : 0;
}

GPtrArray *ad_report_list(AdDb *db, gint64 session_id, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT id, session_id, file_path, file_sha256, created_at"
                                    " FROM reports WHERE session_id = ?1 ORDER BY id DESC", error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, session_id);
  GPtrArray *out = g_ptr_array_new_with_free_func((GDestroyNotify)ad_report_free);
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    AdReport *r = g_new0(AdReport, 1);
    r->id = sqlite3_column_int64(st, 0);
    r->session_id = sqlite3_column_int64(st, 1);
    r->file_path = ad_db_column_text(st, 2);
    r->file_sha256 = ad_db_column_text(st, 3);
    r->created_at = ad_db_column_text(st, 4);
    g_ptr_array_add(out, r);
  }
  if (rc != SQLITE_DONE) {
    ad_db_fail(db, error, _("listing the reports"));
    g_clear_pointer(&out, g_ptr_array_unref);
  }
  sqlite3_reset(st);
  return out;
}
