/* test_calibration_skipped.c — schema 10: a calibration control point the
 * technician skipped (hidden on that camera: excluded without a click) is
 * kept with the assistant's draft and with the saved calibration, so that
 * reopening the session shows it skipped instead of offering it again.
 *  - draft: a clicked, a clicked-and-excluded, a skipped and an unclicked
 *    point read back as two points and one skipped index; saving the draft
 *    again without the skip forgets it (a draft is replaced whole);
 *  - calibration: points 5 and 11 of camera 1 skipped (the other camera
 *    clicks every point) are stored as skipped, not as points, for that
 *    camera only; a point both clicked and skipped is refused;
 *  - migration: a file of version 9 with a calibration and a draft opens as
 *    version 10, its rows intact (nothing skipped), and a skip can be saved.
 */
#include "db-calib-test.h"

#include "armdyn/calib_solve.h"

#include <math.h>
#include <sqlite3.h>

#define NP 20 /* cube points */

static gint64 make_session(AdDb *db)
{
  return db_test_session(db, "Skip Test", "2026-12-17");
}

static void test_draft(void)
{
  g_autofree gchar *path = db_test_path("draft-skip.db");
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, NULL);
  AD_CHECK(db != NULL);
  if (!db)
    return;
  gint64 sid = make_session(db);
  /* 0 clicked, 1 skipped, 2 clicked and excluded, 3 not clicked yet */
  double uv[8] = {10.5, 20.25, NAN, NAN, 30.0, 40.0, NAN, NAN};
  gboolean ex[4] = {FALSE, TRUE, TRUE, FALSE};
  GError *err = NULL;
  AD_CHECK_MSG(ad_calibration_draft_save(db, sid, 0, "cube.mp4", 3, 4, uv, ex, &err), "%s",
               err ? err->message : "");
  g_clear_error(&err);
  g_autoptr(AdCalibrationDraft) d = ad_calibration_draft_get(db, sid, 0, NULL);
  AD_CHECK(d != NULL);
  if (d) {
    AD_CHECK(d->points->len == 2);
    AD_CHECK(d->points->len == 2 && g_array_index(d->points, AdCalibrationPoint, 0).u_px == 10.5 &&
             !g_array_index(d->points, AdCalibrationPoint, 0).excluded &&
             g_array_index(d->points, AdCalibrationPoint, 1).point_index == 2 &&
             g_array_index(d->points, AdCalibrationPoint, 1).excluded);
    AD_CHECK_MSG(d->skipped && d->skipped->len == 1 && g_array_index(d->skipped, int, 0) == 1,
                 "%u skipped", d->skipped ? d->skipped->len : 0);
  }
  /* The draft saved again without the skip (undone): forgotten. */
  ex[1] = FALSE;
  AD_CHECK(ad_calibration_draft_save(db, sid, 0, "cube.mp4", 3, 4, uv, ex, NULL));
  g_autoptr(AdCalibrationDraft) d2 = ad_calibration_draft_get(db, sid, 0, NULL);
  AD_CHECK(d2 && d2->skipped && d2->skipped->len == 0);
  /* Clearing the drafts removes the skips with them (cascade). */
  ex[1] = TRUE;
  AD_CHECK(ad_calibration_draft_save(db, sid, 0, "cube.mp4", 3, 4, uv, ex, NULL));
  AD_CHECK(ad_calibration_draft_clear(db, sid, NULL));
  gint64 n = -1;
  AD_CHECK(ad_db_count(db, "SELECT count(*) FROM calibration_draft_skipped WHERE ?1 > 0", 1, &n,
                       NULL, "") && n == 0);
  AD_CHECK(ad_db_check(db, NULL, NULL));
  ad_db_close(db);
}

static void test_calibration(void)
{
  g_autofree gchar *path = db_test_path("calib-skip.db");
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, NULL);
  AD_CHECK(db != NULL);
  if (!db)
    return;
  gint64 sid = make_session(db);
  double xyz[3 * NP], uv[NP * 2 * 2], res[NP * 2];
  const char *ids[NP];
  char names[NP][8];
  gboolean skipped[2][NP] = {{FALSE}};
  db_test_cube(NP, xyz, uv, ids, names);
  for (int k = 0; k < 2; k++) { /* camera 1 skips points 5 and 11 */
    int i = k ? 11 : 5;
    skipped[0][i] = TRUE;
    uv[(i * 2) * 2] = uv[(i * 2) * 2 + 1] = NAN;
  }
  AdCalib calib;
  ad_calib_init(&calib);
  AdCalibSolveReport rep;
  AdError e;
  double e3d[NP];
  AD_CHECK_MSG(ad_calib_solve(&calib, res, e3d, &rep, xyz, NP, uv, 2, NULL, &e) == AD_OK, "%s",
               e.message);
  AdCalibrationSource src[2] = {{"a", NULL, -1, 1920, 1080, skipped[0]},
                                {"b", NULL, -1, 1920, 1080, skipped[1]}};
  gint64 cal[2] = {0, 0};
  GError *err = NULL;
  AD_CHECK_MSG(ad_session_save_calibration(db, sid, &calib, "skip-test-cube", ids, xyz, NP, uv,
                                           res, NULL, src, cal, &err),
               "save: %s", err ? err->message : "");
  g_clear_error(&err);
  for (int c = 0; c < 2; c++) {
    g_autoptr(AdCalibration) k = ad_calibration_get(db, cal[c], NULL);
    AD_CHECK(k != NULL);
    if (!k)
      continue;
    guint want = c == 0 ? NP - 2 : NP;
    AD_CHECK_MSG(k->points && k->points->len == want, "camera %d: %u points, want %u", c + 1,
                 k->points ? k->points->len : 0, want);
    guint n_skipped = k->skipped ? k->skipped->len : 0;
    AD_CHECK_MSG(n_skipped == (c == 0 ? 2u : 0u), "camera %d: %u skipped", c + 1, n_skipped);
    if (c == 0 && n_skipped == 2)
      AD_CHECK(g_array_index(k->skipped, int, 0) == 5 && g_array_index(k->skipped, int, 1) == 11);
    for (guint j = 0; k->points && j < k->points->len; j++)
      AD_CHECK(c != 0 || (g_array_index(k->points, AdCalibrationPoint, j).point_index != 5 &&
                          g_array_index(k->points, AdCalibrationPoint, j).point_index != 11));
    /* A point both clicked and skipped is refused. */
    if (c == 1 && k->points && k->points->len) {
      k->id = 0;
      if (k->skipped)
        g_array_unref(k->skipped);
      k->skipped = g_array_new(FALSE, FALSE, sizeof(int));
      int dup = g_array_index(k->points, AdCalibrationPoint, 0).point_index;
      g_array_append_val(k->skipped, dup);
      AD_CHECK(ad_calibration_add(db, k, &err) == 0 &&
               g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_INVALID));
      g_clear_error(&err);
    }
  }
  AD_CHECK(ad_db_check(db, NULL, NULL));
  ad_db_close(db);
}

static void test_migration_from_v9(void)
{
  g_autofree gchar *path = db_test_path("v9.db");
  sqlite3 *c = db_test_raw_schema(path, 9);
  g_autofree gchar *rows = g_strdup_printf(
      "PRAGMA application_id = %d; PRAGMA user_version = 9; PRAGMA foreign_keys = ON;"
      "INSERT INTO patients (id, name, search_key, birth_date, sex, mass_kg, height_m, consent,"
      " created_at, updated_at) VALUES (7, 'Ada', 'ada\n', '1950-01-01', 'F', 55.5, 1.6, 0,"
      " '2020-01-01T00:00:00Z', '2020-01-01T00:00:00Z');"
      "INSERT INTO sessions (id, patient_id, session_date, created_at, updated_at)"
      " VALUES (3, 7, '2020-02-02', '2020-01-01T00:00:00Z', '2020-01-01T00:00:00Z');"
      "INSERT INTO cameras (id, session_id, camera_index) VALUES (1, 3, 0);"
      "INSERT INTO calibrations (id, camera_id, dlt_params, created_at)"
      " VALUES (4, 1, zeroblob(88), '2020-01-01T00:00:00Z');"
      "INSERT INTO calibration_points VALUES (4, 0, 100.5, 200.5, 0.25, 0);"
      "INSERT INTO calibration_points VALUES (4, 2, 110.5, 210.5, NULL, 1);"
      "INSERT INTO calibration_drafts (session_id, camera_index, updated_at)"
      " VALUES (3, 1, '2020-01-01T00:00:00Z');"
      "INSERT INTO calibration_draft_points VALUES (3, 1, 1, 5.5, 6.5, 0);",
      AD_DB_APPLICATION_ID);
  AD_CHECK_MSG(sqlite3_exec(c, rows, NULL, NULL, NULL) == SQLITE_OK, "%s", sqlite3_errmsg(c));
  sqlite3_close(c);
  GError *err = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &err);
  AD_CHECK_MSG(db != NULL, "from v9: %s", err ? err->message : "");
  g_clear_error(&err);
  if (!db)
    return;
  AD_CHECK(ad_db_get_schema_version(db) == AD_DB_SCHEMA_VERSION);
  g_autoptr(AdCalibration) k = ad_calibration_get(db, 4, NULL);
  AD_CHECK(k && k->points && k->points->len == 2 && k->skipped && k->skipped->len == 0);
  AD_CHECK(k && k->points && k->points->len == 2 &&
           g_array_index(k->points, AdCalibrationPoint, 1).excluded &&
           g_array_index(k->points, AdCalibrationPoint, 1).u_px == 110.5);
  g_autoptr(AdCalibrationDraft) d = ad_calibration_draft_get(db, 3, 1, NULL);
  AD_CHECK(d && d->points->len == 1 && d->skipped && d->skipped->len == 0);
  double uv[4] = {5.5, 6.5, NAN, NAN};
  gboolean ex[2] = {FALSE, TRUE};
  AD_CHECK(ad_calibration_draft_save(db, 3, 1, NULL, -1, 2, uv, ex, NULL));
  g_autoptr(AdCalibrationDraft) d2 = ad_calibration_draft_get(db, 3, 1, NULL);
  AD_CHECK(d2 && d2->skipped && d2->skipped->len == 1 && g_array_index(d2->skipped, int, 0) == 1);
  AD_CHECK(ad_db_check(db, NULL, NULL));
  ad_db_close(db);
}

int main(void)
{
  AD_TEST_RUN(test_draft);
  AD_TEST_RUN(test_calibration);
  AD_TEST_RUN(test_migration_from_v9);
  db_test_cleanup();
  return ad_test_finish();
}
