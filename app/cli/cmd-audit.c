/* cmd-audit.c — `armdyn-cli audit`: the store's audit log, newest first:
 * who changed what, when (issue 5). */
#include "cli-db.h"

#include <string.h>

int ad_cli_audit(const AdCliGlobal *g, int argc, char **argv)
{
  AdCliOpt o[] = {{"--entity", NULL, FALSE}, {"--id", NULL, FALSE}, {"--limit", NULL, FALSE}};
  AdCliOpt f[] = {{"--csv", NULL, FALSE}, {"--help", NULL, FALSE}};
  int rc = ad_cli_parse("audit", argc, argv, 1, o, G_N_ELEMENTS(o), f, G_N_ELEMENTS(f), NULL, 0,
                        NULL);
  if (rc)
    return rc;
  if (f[1].seen) {
    fputs(_("usage: armdyn-cli [--db FILE] audit [--entity patient|session|trial|…] [--id ID]\n"
            "                 [--limit N] [--csv]\n"
            "Lists the changes recorded in the database, newest first.\n"),
          stdout);
    return 0;
  }
  gint64 id = 0, limit = 0;
  if ((o[1].seen && !ad_cli_parse_id("audit", "--id", o[1].value, &id)) ||
      (o[2].seen && !ad_cli_parse_id("audit", "--limit", o[2].value, &limit)))
    return 2;
  AdDb *db = ad_cli_db_open("audit", g, AD_DB_OPEN_DEFAULT);
  if (!db)
    return 1;
  GError *err = NULL;
  GPtrArray *log = ad_audit_list(db, o[0].seen ? o[0].value : NULL, id,
                                 (guint)MIN(limit, G_MAXUINT), &err);
  if (!log) {
    rc = ad_cli_db_fail("audit", db, NULL, err);
  } else {
    if (f[0].seen)
      puts("id,at_utc,actor,action,entity,entity_id,detail");
    else if (log->len == 0)
      puts(_("No entries."));
    for (guint i = 0; i < log->len; i++) {
      const AdAuditEntry *e = log->pdata[i];
      if (f[0].seen) {
        char num[2][32];
        g_snprintf(num[0], 32, "%lld", (long long)e->id);
        g_snprintf(num[1], 32, "%lld", (long long)e->entity_id);
        ad_cli_csv_field(stdout, num[0], FALSE);
        ad_cli_csv_field(stdout, e->at_utc, FALSE);
        ad_cli_csv_field(stdout, e->actor, FALSE);
        ad_cli_csv_field(stdout, e->action, FALSE);
        ad_cli_csv_field(stdout, e->entity, FALSE);
        ad_cli_csv_field(stdout, num[1], FALSE);
        ad_cli_csv_field(stdout, e->detail, TRUE);
      } else {
        printf("%s  %-10s %-6s %s %lld%s%s\n", e->at_utc, e->actor, e->action, e->entity,
               (long long)e->entity_id, e->detail ? ": " : "", e->detail ? e->detail : "");
      }
    }
    g_ptr_array_unref(log);
  }
  g_clear_error(&err);
  ad_db_close(db);
  return rc;
}
