/* ad-audit.c — reading the audit log (writing is ad_db_audit(), called by
 * every module inside its own transaction). */
#include "ad-db-private.h"
#include "ad-audit.h"

void ad_audit_entry_free(AdAuditEntry *e)
{
  if (!e)
    return;
  g_free(e->at_utc);
  g_free(e->actor);
  g_free(e->action);
  g_free(e->entity);
  g_free(e->detail);
  g_free(e);
}

GPtrArray *ad_audit_list(AdDb *db, const char *entity, gint64 entity_id, guint limit,
                         GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT id, at_utc, actor, action, entity, entity_id, detail"
                                    " FROM audit_log WHERE (?1 IS NULL OR entity = ?1)"
                                    " AND (?2 = 0 OR entity_id = ?2) ORDER BY id DESC LIMIT ?3",
                                error);
  if (!st)
    return NULL;
  ad_db_bind_text(st, 1, entity);
  sqlite3_bind_int64(st, 2, entity_id);
  sqlite3_bind_int64(st, 3, limit ? (gint64)limit : -1);
  GPtrArray *out = g_ptr_array_new_with_free_func((GDestroyNotify)ad_audit_entry_free);
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    AdAuditEntry *e = g_new0(AdAuditEntry, 1);
    e->id = sqlite3_column_int64(st, 0);
    e->at_utc = ad_db_column_text(st, 1);
    e->actor = ad_db_column_text(st, 2);
    e->action = ad_db_column_text(st, 3);
    e->entity = ad_db_column_text(st, 4);
    e->entity_id = sqlite3_column_int64(st, 5);
    e->detail = ad_db_column_text(st, 6);
    g_ptr_array_add(out, e);
  }
  if (rc != SQLITE_DONE) {
    ad_db_fail(db, error, _("reading the audit log"));
    g_clear_pointer(&out, g_ptr_array_unref);
  }
  sqlite3_reset(st);
  return out;
}
