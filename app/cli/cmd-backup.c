/* cmd-backup.c — `armdyn-cli backup --to FILE`: a consistent copy of the
 * whole store (sqlite3_backup), checked after writing; and `restore --from
 * FILE`, which puts a backup back into the store. */
#include "cli-db.h"

#include <string.h>

int ad_cli_backup(const AdCliGlobal *g, int argc, char **argv)
{
  AdCliOpt o[] = {{"--to", NULL, FALSE}};
  AdCliOpt f[] = {{"--help", NULL, FALSE}};
  int rc = ad_cli_parse("backup", argc, argv, 1, o, 1, f, 1, NULL, 0, NULL);
  if (rc)
    return rc;
  if (f[0].seen || !o[0].seen) {
    fputs(_("usage: armdyn-cli [--db FILE] backup --to FILE\n"
            "Copies the whole database, consistent at one instant, to a new FILE (never\n"
            "overwritten) and checks the copy.\n"),
          f[0].seen ? stdout : stderr);
    return f[0].seen ? 0 : 2;
  }
  AdDb *db = ad_cli_db_open("backup", g, AD_DB_OPEN_DEFAULT);
  if (!db)
    return 1;
  GError *err = NULL;
  if (!ad_db_backup(db, o[0].value, &err)) {
    rc = ad_cli_db_fail("backup", NULL, o[0].value, err);
  } else {
    /* The copy must read back as a sound ArmDyn store. */
    if (!ad_db_verify_file(o[0].value, NULL, &err))
      rc = ad_cli_db_fail("backup", NULL, o[0].value, err);
    else
      printf(_("Backup written to %s\n"), o[0].value);
  }
  g_clear_error(&err);
  ad_db_close(db);
  return rc;
}

int ad_cli_restore(const AdCliGlobal *g, int argc, char **argv)
{
  AdCliOpt o[] = {{"--from", NULL, FALSE}};
  AdCliOpt f[] = {{"--help", NULL, FALSE}};
  int rc = ad_cli_parse("restore", argc, argv, 1, o, 1, f, 1, NULL, 0, NULL);
  if (rc)
    return rc;
  if (f[0].seen || !o[0].seen) {
    fputs(_("usage: armdyn-cli [--db FILE] restore --from BACKUP\n"
            "Replaces the content of the database with the backup, after checking it; the\n"
            "current content is first saved beside the database as FILE.before-restore.<time>.\n"),
          f[0].seen ? stdout : stderr);
    return f[0].seen ? 0 : 2;
  }
  AdDb *db = ad_cli_db_open("restore", g, AD_DB_OPEN_CREATE);
  if (!db)
    return 1;
  GError *err = NULL;
  if (!ad_db_restore(db, o[0].value, &err))
    rc = ad_cli_db_fail("restore", db, NULL, err);
  else
    printf(_("Restored %s from %s\n"), ad_db_get_path(db), o[0].value);
  g_clear_error(&err);
  ad_db_close(db);
  return rc;
}

int ad_cli_demo_db(const AdCliGlobal *g, int argc, char **argv)
{
  (void)g;
  AdCliOpt o[] = {{"--to", NULL, FALSE}};
  AdCliOpt f[] = {{"--help", NULL, FALSE}};
  int rc = ad_cli_parse("demo-db", argc, argv, 1, o, 1, f, 1, NULL, 0, NULL);
  if (rc)
    return rc;
  if (f[0].seen || !o[0].seen) {
    fputs(_("usage: armdyn-cli demo-db --to FILE\n"
            "Writes the demo database to a new FILE: invented patients and sessions, and for\n"
            "the first session two calibrated cameras and a static and a dynamic trial\n"
            "digitised in both views (virtual lab).\n"),
          f[0].seen ? stdout : stderr);
    return f[0].seen ? 0 : 2;
  }
  GError *err = NULL;
  if (!ad_db_create_demo(o[0].value, &err))
    rc = ad_cli_db_fail("demo-db", NULL, o[0].value, err);
  else
    printf(_("Demo database written to %s\n"), o[0].value);
  g_clear_error(&err);
  return rc;
}
