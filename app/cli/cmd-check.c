/* cmd-check.c — `armdyn-cli check`: integrity and foreign-key check of the
 * store, with what it holds. Exit 0 when sound, 1 otherwise. */
#include "cli-db.h"

#include <string.h>

int ad_cli_check(const AdCliGlobal *g, int argc, char **argv)
{
  AdCliOpt f[] = {{"--help", NULL, FALSE}};
  int rc = ad_cli_parse("check", argc, argv, 1, NULL, 0, f, 1, NULL, 0, NULL);
  if (rc)
    return rc;
  if (f[0].seen) {
    fputs(_("usage: armdyn-cli [--db FILE] check\n"
            "Checks the integrity of the database (every page, index and reference).\n"),
          stdout);
    return 0;
  }
  /* Opening already refuses a damaged or foreign file with the reason. */
  AdDb *db = ad_cli_db_open("check", g, AD_DB_OPEN_DEFAULT);
  if (!db)
    return 1;
  GError *err = NULL;
  GPtrArray *problems = NULL;
  if (!ad_db_check(db, &problems, &err)) {
    for (guint i = 0; problems && i < problems->len; i++)
      fprintf(stderr, "armdyn-cli check: %s: %s\n", ad_db_get_path(db),
              (const char *)problems->pdata[i]);
    rc = ad_cli_db_fail("check", db, NULL, err);
  } else {
    gint64 n = ad_patient_count(db, NULL);
    printf(_("%s: ok (schema version %d, %lld patients)\n"), ad_db_get_path(db),
           ad_db_get_schema_version(db), (long long)n);
  }
  if (problems)
    g_ptr_array_unref(problems);
  g_clear_error(&err);
  ad_db_close(db);
  return rc;
}
