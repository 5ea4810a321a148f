/* db-child.h — the second process of the tests that use a store from two
 * processes at once (tests/db/test_foreign_open.c,
 * tests/ui/test-chooser-store.c): the child side (open the store, maybe
 * add a patient, count the patients) and the parent side (run the test's
 * own program as that child, read the count it prints). Test code only;
 * it makes no checks of its own. */
#ifndef DB_CHILD_H
#define DB_CHILD_H

#include "armdyn-db.h"

#include <glib.h>
#include <stdio.h>

/* In the child: opens the store at `path` (quick check), adds `p` when not
 * NULL, and returns the patients then counted; −1 when any step failed
 * (the reason printed to stderr). */
static inline gint64 db_child_count(const char *path, AdPatient *p)
{
  GError *err = NULL;
  gint64 n = -1;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_QUICK_CHECK, &err);
  if (db && p && ad_patient_add(db, p, &err) <= 0)
    g_clear_pointer(&db, ad_db_close);
  if (db)
    n = ad_patient_count(db, &err);
  if (err)
    fprintf(stderr, "child: %s\n", err->message);
  g_clear_error(&err);
  ad_db_close(db);
  return n;
}

/* In the parent: runs `exe --child what path` and returns the count it
 * prints, −1 when it failed (then, when `why` is not NULL, *why is the
 * reason or its output, to g_free). */
static inline gint64 db_child_run(const char *exe, const char *what, const char *path,
                                  char **why)
{
  const char *argv[] = {exe, "--child", what, path, NULL};
  gchar *out = NULL;
  int status = 0;
  GError *err = NULL;
  gint64 n = -1;
  if (g_spawn_sync(NULL, (gchar **)argv, NULL, G_SPAWN_DEFAULT, NULL, NULL, &out, NULL, &status, &err) &&
      g_spawn_check_wait_status(status, NULL))
    n = g_ascii_strtoll(out, NULL, 10);
  if (n < 0 && why)
    *why = g_strdup(err ? err->message : out);
  g_clear_error(&err);
  g_free(out);
  return n;
}

#endif
