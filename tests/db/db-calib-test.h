/* db-calib-test.h — helpers of the db tests of the calibration tables
 * (test_calibration_draft.c, test_calibration_skipped.c): a session to
 * hang a calibration on, the synthetic camera pair seeing a 3D grid that
 * the calibration is solved from, and a raw file of an older schema
 * version (made by that version's steps) to migrate from. */
#ifndef DB_CALIB_TEST_H
#define DB_CALIB_TEST_H

#include "db-test.h"

#include "ad-db-private.h"

#include <sqlite3.h>

/* A session on `date` of a new patient named `name`; its id (checked > 0). */
static inline gint64 db_test_session(AdDb *db, const char *name, const char *date)
{
  AdPatient *p = db_test_patient(name);
  gint64 pid = ad_patient_add(db, p, NULL);
  ad_patient_free(p);
  AdSession *s = ad_session_new();
  s->patient_id = pid;
  s->date = g_strdup(date);
  gint64 sid = ad_session_add(db, s, NULL);
  ad_session_free(s);
  AD_CHECK(sid > 0);
  return sid;
}

/* The n grid points (xyz, 3n metres), their ids ("P0"..., in names[n][8])
 * and their pictures in two pinhole cameras (uv, n x 2 cameras x 2 px):
 * 2 m away along z (camera 0) or x (camera 1), f = 1000 px. */
static inline void db_test_cube(int n, double *xyz, double *uv, const char **ids, char (*names)[8])
{
  for (int i = 0; i < n; i++) {
    double x = 0.1 * (i % 3), y = 0.1 * ((i / 3) % 3), z = 0.1 * (i / 9) + 0.013 * (i % 2);
    xyz[3 * i] = x;
    xyz[3 * i + 1] = y;
    xyz[3 * i + 2] = z;
    g_snprintf(names[i], sizeof names[i], "P%d", i);
    ids[i] = names[i];
    for (int c = 0; c < 2; c++) {
      double depth = c == 0 ? 2.0 - z : 2.0 - x, a = c == 0 ? x : z;
      uv[(i * 2 + c) * 2] = 960.0 + 1000.0 * (a - 0.1) / depth;
      uv[(i * 2 + c) * 2 + 1] = 540.0 + 1000.0 * (y - 0.1) / depth;
    }
  }
}

/* Step 5 calls ad_fold (registered by ArmDyn's connections); here it runs
 * on no patient, so any function will do. */
static inline void db_test_fold_stub(sqlite3_context *ctx, int argc, sqlite3_value **argv)
{
  (void)argc;
  sqlite3_result_value(ctx, argv[0]);
}

/* A raw connection to a new file at `path` holding the tables of schema
 * steps 1 to `version` (no version pragmas, no rows yet); sqlite3_close. */
static inline sqlite3 *db_test_raw_schema(const char *path, int version)
{
  sqlite3 *c = NULL;
  AD_CHECK(sqlite3_open(path, &c) == SQLITE_OK);
  AD_CHECK(sqlite3_create_function(c, "ad_fold", 1, SQLITE_UTF8, NULL, db_test_fold_stub, NULL,
                                   NULL) == SQLITE_OK);
  for (int v = 1; v <= version; v++)
    for (const char *const *sql = ad_db_schema_step(v); *sql; sql++)
      AD_CHECK_MSG(sqlite3_exec(c, *sql, NULL, NULL, NULL) == SQLITE_OK, "step %d: %s", v,
                   sqlite3_errmsg(c));
  return c;
}

#endif
