/* ad-audit.h — reading the audit log: who changed what, when. Entries are
 * written by the other modules in the same transaction as the change
 * (ad_db_set_actor() names who). */
#ifndef AD_AUDIT_H
#define AD_AUDIT_H

#include "ad-db.h"

G_BEGIN_DECLS

typedef struct {
  gint64 id;
  gchar *at_utc;    /* "YYYY-MM-DDTHH:MM:SSZ" */
  gchar *actor;
  gchar *action;    /* "insert", "update", "delete" */
  gchar *entity;    /* "patient", "session", "trial", "calibration", … */
  gint64 entity_id;
  gchar *detail;    /* changed columns or what a delete took along; may be NULL */
} AdAuditEntry;

void ad_audit_entry_free(AdAuditEntry *e);

/* Newest first; `entity` NULL for all, `entity_id` 0 for every row of the
 * entity; `limit` 0 for all. New array of AdAuditEntry*. */
GPtrArray *ad_audit_list(AdDb *db, const char *entity, gint64 entity_id, guint limit,
                         GError **error);

G_END_DECLS

#endif
