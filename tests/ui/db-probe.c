/* db-probe.c — reads and prepares stores for the GUI tests, through the
 * db API only (never the GUI's code), so a test can tell what the
 * application really wrote.
 *
 *   db-probe demo PATH          make a demo store at PATH
 *   db-probe find PATH TEXT     one line per patient matching TEXT:
 *                               name|birth|sex|mass_kg|height_m|sessions
 */
#include "armdyn-db.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int fail(const char *what, GError *error)
{
  fprintf(stderr, "db-probe: %s: %s\n", what, error ? error->message : "failed");
  g_clear_error(&error);
  return 1;
}

int main(int argc, char **argv)
{
  GError *error = NULL;
  if (argc == 3 && strcmp(argv[1], "demo") == 0) {
    if (!ad_db_create_demo(argv[2], &error))
      return fail("demo", error);
    return 0;
  }
  if (argc == 4 && strcmp(argv[1], "find") == 0) {
    g_autoptr(AdDb) db = ad_db_open(argv[2], AD_DB_OPEN_DEFAULT, &error);
    if (!db)
      return fail("open", error);
    g_autoptr(GPtrArray) rows =
        ad_patient_search(db, argv[3], AD_PATIENT_SORT_NAME, FALSE, 0, &error);
    if (!rows)
      return fail("search", error);
    for (guint i = 0; i < rows->len; i++) {
      const AdPatient *p = rows->pdata[i];
      g_autoptr(GPtrArray) sessions = ad_session_list(db, p->id, &error);
      if (!sessions)
        return fail("sessions", error);
      printf("%s|%s|%s|%.2f|%.2f|%u\n", p->name, p->birth_date, ad_sex_to_string(p->sex), p->mass_kg,
             p->height_m, sessions->len);
    }
    return 0;
  }
  fprintf(stderr, "usage: db-probe demo PATH | find PATH TEXT\n");
  return 2;
}
