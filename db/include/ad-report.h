/* ad-report.h — reports written for a session (DESIGN §1 step 8): the
 * file, its SHA-256 at the time it was written, and when. */
#ifndef AD_REPORT_H
#define AD_REPORT_H

#include "ad-db.h"

G_BEGIN_DECLS

typedef struct {
  gint64 id;
  gint64 session_id;
  gchar *file_path;
  gchar *file_sha256; /* 64 hex digits */
  gchar *created_at;  /* UTC */
} AdReport;

void ad_report_free(AdReport *r); /* NULL accepted */
G_DEFINE_AUTOPTR_CLEANUP_FUNC(AdReport, ad_report_free)

/* Records the report file (it must exist: its hash is computed now).
 * Returns the id or 0 with error. */
gint64 ad_report_add(AdDb *db, gint64 session_id, const char *file_path, GError **error);

/* Reports of a session, newest first: new array of AdReport*. */
GPtrArray *ad_report_list(AdDb *db, gint64 session_id, GError **error);

G_END_DECLS

#endif
