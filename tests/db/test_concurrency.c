/* test_concurrency.c — two processes on one file, as the GUI and the CLI
 * will be: both write patients, sessions and points and read lists at the
 * same time; neither may fail on a busy database, and every write of both
 * must be there at the end. */
#include "db-test.h"

#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#define WRITES 200

/* Returns the number of failed operations. */
static int worker(const char *path, const char *who)
{
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, NULL);
  if (!db)
    return 1000;
  int failures = 0;
  gint64 session = 0, camera = 0, trial = 0;
  for (int i = 0; i < WRITES; i++) {
    gchar *name = g_strdup_printf("%s %03d", who, i);
    AdPatient *p = db_test_patient(name);
    GError *err = NULL;
    gint64 id = ad_patient_add(db, p, &err);
    if (!id) {
      fprintf(stderr, "%s: %s\n", who, err ? err->message : "?");
      failures++;
    }
    g_clear_error(&err);
    if (id && !session) {
      AdSession *s = ad_session_new();
      s->patient_id = id;
      s->date = g_strdup("2024-05-05");
      session = ad_session_add(db, s, NULL);
      ad_session_free(s);
      AdCamera *c = ad_camera_new();
      c->session_id = session;
      camera = ad_camera_add(db, c, NULL);
      ad_camera_free(c);
      AdTrial *t = ad_trial_new();
      t->session_id = session;
      t->frame_rate_hz = 50.0;
      trial = ad_trial_add(db, t, NULL);
      ad_trial_free(t);
      failures += !session + !camera + !trial;
    }
    AdPoint pt = {.marker_index = i % 9, .frame = i, .u_px = i, .v_px = -i};
    if (trial && !ad_points_set(db, trial, camera, &pt, &err)) {
      fprintf(stderr, "%s: %s\n", who, err ? err->message : "?");
      failures++;
    }
    g_clear_error(&err);
    if (i % 10 == 0) {
      GPtrArray *r = ad_patient_search(db, who, AD_PATIENT_SORT_NAME, FALSE, 0, &err);
      if (!r || r->len < (guint)i) {
        fprintf(stderr, "%s: search: %s\n", who, err ? err->message : "too few");
        failures++;
      }
      if (r)
        g_ptr_array_unref(r);
      g_clear_error(&err);
    }
    ad_patient_free(p);
    g_free(name);
  }
  ad_db_close(db);
  return failures;
}

static void test_two_processes(void)
{
  gchar *path = db_test_path("shared.db");
  /* Create it first, so the two do not also race on creation. */
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, NULL);
  AD_CHECK(db != NULL);
  ad_db_close(db);
  pid_t pid = fork();
  if (pid == 0) {
    int failures = worker(path, "Child");
    _exit(failures > 100 ? 100 : failures);
  }
  int mine = worker(path, "Parent");
  int status = 0;
  waitpid(pid, &status, 0);
  AD_CHECK_MSG(mine == 0, "parent: %d failures", mine);
  AD_CHECK_MSG(WIFEXITED(status) && WEXITSTATUS(status) == 0, "child: status %d", status);
  db = ad_db_open(path, AD_DB_OPEN_DEFAULT, NULL);
  AD_CHECK(db != NULL);
  if (db) {
    AD_CHECK_MSG(ad_patient_count(db, NULL) == 2 * WRITES, "%lld", (long long)ad_patient_count(db, NULL));
    GPtrArray *a = ad_patient_search(db, "child", AD_PATIENT_SORT_NAME, FALSE, 0, NULL);
    GPtrArray *b = ad_patient_search(db, "parent", AD_PATIENT_SORT_NAME, FALSE, 0, NULL);
    AD_CHECK(a && a->len == WRITES && b && b->len == WRITES);
    g_ptr_array_unref(a);
    g_ptr_array_unref(b);
    AD_CHECK(ad_db_check(db, NULL, NULL));
    ad_db_close(db);
  }
  /* Every point of both is there too (each wrote one per frame of its own
   * trial), read by plain SQL rather than through the code under test. */
  sqlite3 *c = NULL;
  AD_CHECK(sqlite3_open_v2(path, &c, SQLITE_OPEN_READONLY, NULL) == SQLITE_OK);
  sqlite3_stmt *st = NULL;
  AD_CHECK(sqlite3_prepare_v2(c, "SELECT count(*), count(DISTINCT trial_id) FROM points", -1, &st,
                              NULL) == SQLITE_OK);
  AD_CHECK(st && sqlite3_step(st) == SQLITE_ROW);
  AD_CHECK_MSG(sqlite3_column_int(st, 0) == 2 * WRITES && sqlite3_column_int(st, 1) == 2,
               "%d points in %d trials", sqlite3_column_int(st, 0), sqlite3_column_int(st, 1));
  sqlite3_finalize(st);
  sqlite3_close(c);
  g_free(path);
}

static void race_once(int round)
{
  /* Two processes open a file that does not exist yet. */
  gchar *name = g_strdup_printf("race-%d.db", round);
  gchar *path = db_test_path(name);
  g_free(name);
  pid_t pid = fork();
  if (pid == 0) {
    GError *child_err = NULL;
    AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &child_err);
    gboolean ok = db != NULL;
    if (!ok)
      fprintf(stderr, "child: %s\n", child_err ? child_err->message : "?");
    g_clear_error(&child_err);
    ad_db_close(db);
    _exit(ok ? 0 : 1);
  }
  GError *err = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &err);
  AD_CHECK_MSG(db != NULL, "%s", err ? err->message : "");
  g_clear_error(&err);
  int status = 0;
  waitpid(pid, &status, 0);
  AD_CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  AD_CHECK(db && ad_db_get_schema_version(db) == AD_DB_SCHEMA_VERSION);
  ad_db_close(db);
  g_free(path);
}

static void test_racing_creation(void)
{
  for (int round = 0; round < 20; round++)
    race_once(round);
}

int main(void)
{
  AD_TEST_RUN(test_two_processes);
  AD_TEST_RUN(test_racing_creation);
  db_test_cleanup();
  return ad_test_finish();
}
