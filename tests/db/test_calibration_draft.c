/* test_calibration_draft.c — schema 6: the calibration assistant's clicks
 * kept at once (ad-calibration-draft.h) and the digitiser's uncertain
 * positions (points.uncertain).
 *  - drafts: round trip of exact values (NaN = not clicked, excluded
 *    flags), one draft per camera, replace, refusals, cascade on deleting
 *    the session, and ad_session_save_calibration removing them;
 *  - migration: a file of version 5 (with a point) opens as version 6, the
 *    old point measured (not uncertain), the new tables usable;
 *  - SIGKILL: a child saves a growing draft click by click, reporting each
 *    acknowledged save; killed at a random instant, the file holds at least
 *    every click reported, with its values. */
#include "db-calib-test.h"

#include "armdyn/calib_solve.h"

#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#define NP 20 /* cube points */

static gint64 make_session(AdDb *db)
{
  return db_test_session(db, "Draft Test", "2026-12-16");
}

/* The click of point i after `k` clicks: an exact binary fraction. */
static void click_uv(int i, double *u, double *v)
{
  *u = 100.0 + 37.25 * i;
  *v = 900.5 - 21.125 * i;
}

static void test_round_trip(void)
{
  g_autofree gchar *path = db_test_path("draft.db");
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, NULL);
  AD_CHECK(db != NULL);
  gint64 sid = make_session(db);
  double uv[2 * NP];
  gboolean ex[NP] = {FALSE};
  for (int i = 0; i < NP; i++) {
    click_uv(i, &uv[2 * i], &uv[2 * i + 1]);
    if (i % 4 == 3)
      uv[2 * i] = uv[2 * i + 1] = NAN; /* not clicked */
  }
  ex[5] = TRUE;
  /* Nothing yet: NULL without error. */
  GError *err = NULL;
  AD_CHECK(ad_calibration_draft_get(db, sid, 0, &err) == NULL && err == NULL);
  AD_CHECK(ad_calibration_draft_save(db, sid, 0, "/videos/cube 1.mp4", 42, NP, uv, ex, NULL));
  /* Camera 1: two clicks, on a picture. */
  double uv1[4] = {10.5, 20.25, NAN, NAN};
  AD_CHECK(ad_calibration_draft_save(db, sid, 1, NULL, -1, 2, uv1, NULL, NULL));
  g_autoptr(AdCalibrationDraft) d = ad_calibration_draft_get(db, sid, 0, NULL);
  AD_CHECK(d && g_strcmp0(d->image_path, "/videos/cube 1.mp4") == 0 && d->image_frame == 42);
  int want = 0, bad = 0;
  for (int i = 0; i < NP; i++)
    want += i % 4 != 3;
  for (guint j = 0; d && j < d->points->len; j++) {
    const AdCalibrationPoint *p = &g_array_index(d->points, AdCalibrationPoint, j);
    double u, v;
    click_uv(p->point_index, &u, &v);
    if (p->point_index % 4 == 3 || p->u_px != u || p->v_px != v ||
        p->excluded != (p->point_index == 5))
      bad++;
  }
  AD_CHECK_MSG(d && (int)d->points->len == want && bad == 0, "draft: %u points, %d wrong",
               d ? d->points->len : 0, bad);
  g_autoptr(AdCalibrationDraft) d1 = ad_calibration_draft_get(db, sid, 1, NULL);
  AD_CHECK(d1 && d1->image_path == NULL && d1->image_frame == -1 && d1->points->len == 1 &&
           g_array_index(d1->points, AdCalibrationPoint, 0).u_px == 10.5 &&
           g_array_index(d1->points, AdCalibrationPoint, 0).v_px == 20.25);
  /* Replacing: an undo back to no click leaves an empty draft. */
  AD_CHECK(ad_calibration_draft_save(db, sid, 1, "/v/b.mp4", 0, 0, NULL, NULL, NULL));
  g_autoptr(AdCalibrationDraft) d2 = ad_calibration_draft_get(db, sid, 1, NULL);
  AD_CHECK(d2 && d2->points->len == 0 && g_strcmp0(d2->image_path, "/v/b.mp4") == 0);
  /* Refusals name the problem; nothing is written. */
  AD_CHECK(!ad_calibration_draft_save(db, sid + 99, 0, NULL, 0, 2, uv1, NULL, &err) &&
           g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND));
  g_clear_error(&err);
  AD_CHECK(!ad_calibration_draft_save(db, sid, -1, NULL, 0, 2, uv1, NULL, &err) &&
           g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_INVALID));
  g_clear_error(&err);
  AD_CHECK(!ad_calibration_draft_save(db, sid, 0, NULL, -2, 2, uv1, NULL, &err) &&
           g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_INVALID));
  g_clear_error(&err);
  /* Clearing removes both cameras' drafts. */
  AD_CHECK(ad_calibration_draft_clear(db, sid, NULL));
  AD_CHECK(ad_calibration_draft_get(db, sid, 0, NULL) == NULL);
  AD_CHECK(ad_calibration_draft_get(db, sid, 1, NULL) == NULL);
  /* Deleting the session takes its drafts. */
  AD_CHECK(ad_calibration_draft_save(db, sid, 0, NULL, 3, NP, uv, ex, NULL));
  AD_CHECK(ad_session_delete(db, sid, NULL));
  gint64 n = -1;
  AD_CHECK(ad_db_count(db, "SELECT count(*) FROM calibration_draft_points WHERE ?1 > 0", 1, &n,
                       NULL, "") && n == 0);
  AD_CHECK(ad_db_check(db, NULL, NULL));
  ad_db_close(db);
}

/* Saving a calibration (the assistant's or the CLI's) removes the drafts:
 * a draft is always newer than the latest calibration. The calibration is
 * solved from a synthetic pinhole camera pair seeing a 3D grid. */
static void test_save_clears(void)
{
  g_autofree gchar *path = db_test_path("clears.db");
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, NULL);
  AD_CHECK(db != NULL);
  gint64 sid = make_session(db);
  double xyz[3 * NP], uv[NP * 2 * 2], res[NP * 2];
  const char *ids[NP];
  char names[NP][8];
  db_test_cube(NP, xyz, uv, ids, names);
  AdCalib calib;
  ad_calib_init(&calib);
  AdCalibSolveReport rep;
  AdError e;
  double e3d[NP];
  AD_CHECK(ad_calib_solve(&calib, res, e3d, &rep, xyz, NP, uv, 2, NULL, &e) == AD_OK);
  double one[2] = {1.0, 2.0};
  AD_CHECK(ad_calibration_draft_save(db, sid, 0, NULL, 0, 1, one, NULL, NULL));
  AD_CHECK(ad_calibration_draft_save(db, sid, 1, NULL, 0, 1, one, NULL, NULL));
  AdCalibrationSource src[2] = {{"a", NULL, -1, 1920, 1080, NULL},
                                {"b", NULL, -1, 1920, 1080, NULL}};
  GError *err = NULL;
  AD_CHECK_MSG(ad_session_save_calibration(db, sid, &calib, "draft-test-cube", ids, xyz, NP, uv,
                                           res, NULL, src, NULL, &err),
               "save: %s", err ? err->message : "");
  g_clear_error(&err);
  AD_CHECK(ad_calibration_draft_get(db, sid, 0, NULL) == NULL);
  AD_CHECK(ad_calibration_draft_get(db, sid, 1, NULL) == NULL);
  ad_db_close(db);
}

/* A file of version 5 as that version's code wrote it, with one point. */
static void test_migration_from_v5(void)
{
  g_autofree gchar *path = db_test_path("v5.db");
  sqlite3 *c = db_test_raw_schema(path, 5);
  AD_CHECK(sqlite3_exec(c,
      "PRAGMA application_id = 1098018116; PRAGMA user_version = 5; PRAGMA foreign_keys = ON;"
      "INSERT INTO patients (id, name, search_key, birth_date, sex, mass_kg, height_m, consent,"
      " created_at, updated_at) VALUES (7, 'Ada', 'ada\n', '1950-01-01', 'F', 55.5, 1.6, 0,"
      " '2020-01-01T00:00:00Z', '2020-01-01T00:00:00Z');"
      "INSERT INTO sessions (id, patient_id, session_date, created_at, updated_at)"
      " VALUES (3, 7, '2020-02-02', '2020-01-01T00:00:00Z', '2020-01-01T00:00:00Z');"
      "INSERT INTO cameras (id, session_id, camera_index) VALUES (1, 3, 0);"
      "INSERT INTO trials (id, session_id, kind, frame_rate_hz, frame_count, created_at)"
      " VALUES (5, 3, 'dynamic', 60.0, 10, '2020-01-01T00:00:00Z');"
      "INSERT INTO points VALUES (5, 1, 2, 9, 321.25, 123.5, 'tracked', 0);",
      NULL, NULL, NULL) == SQLITE_OK);
  sqlite3_close(c);
  AD_CHECK(AD_DB_APPLICATION_ID == 1098018116);
  GError *err = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &err);
  AD_CHECK_MSG(db != NULL, "from v5: %s", err ? err->message : "");
  g_clear_error(&err);
  if (!db)
    return;
  AD_CHECK(ad_db_get_schema_version(db) >= 6);
  GArray *all = ad_points_get_all(db, 5, 1, NULL);
  AD_CHECK(all && all->len == 1 && !g_array_index(all, AdPoint, 0).uncertain &&
           g_array_index(all, AdPoint, 0).u_px == 321.25 &&
           g_array_index(all, AdPoint, 0).source == AD_POINT_TRACKED);
  g_array_unref(all);
  /* An uncertain position: stored, kept apart from the measurements. */
  AdPoint u = {2, 4, 11.5, 12.5, AD_POINT_TRACKED, FALSE, TRUE};
  AD_CHECK(ad_points_set(db, 5, 1, &u, NULL));
  GArray *meas = ad_points_get(db, 5, 1, NULL);
  AD_CHECK(meas && meas->len == 1 && g_array_index(meas, AdPoint, 0).frame == 9);
  g_array_unref(meas);
  all = ad_points_get_all(db, 5, 1, NULL);
  AD_CHECK(all && all->len == 2 && g_array_index(all, AdPoint, 0).frame == 4 &&
           g_array_index(all, AdPoint, 0).uncertain &&
           g_array_index(all, AdPoint, 0).v_px == 12.5);
  g_array_unref(all);
  AD_CHECK(ad_points_count_uncertain(db, 5, NULL) == 1);
  /* The schema itself refuses an uncertain click (CHECK), as the API does. */
  AD_CHECK(!ad_db_exec(db, "INSERT INTO points VALUES (5, 1, 3, 1, 1.0, 1.0, 'manual', 0, 1)",
                       NULL, ""));
  double uv[2] = {5.5, 6.5};
  AD_CHECK(ad_calibration_draft_save(db, 3, 0, "cube.mp4", 0, 1, uv, NULL, NULL));
  AD_CHECK(ad_db_check(db, NULL, NULL));
  ad_db_close(db);
}

/* ---- SIGKILL while clicking ------------------------------------------- */

G_GNUC_NORETURN static void child(const char *path, gint64 sid, int fd)
{
  AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, NULL);
  if (!db)
    _exit(3);
  double uv[2 * NP];
  for (int i = 0; i < 2 * NP; i++)
    uv[i] = NAN;
  /* Click after click, camera 0 then camera 1, as the assistant saves. */
  for (int k = 1;; k = k % (2 * NP) + 1) {
    int cam = k > NP ? 1 : 0, n = cam ? k - NP : k;
    for (int i = 0; i < NP; i++) {
      if (i < n)
        click_uv(i, &uv[2 * i], &uv[2 * i + 1]);
      else
        uv[2 * i] = uv[2 * i + 1] = NAN;
    }
    if (!ad_calibration_draft_save(db, sid, cam, "cube.mp4", 7, NP, uv, NULL, NULL))
      _exit(5);
    if (write(fd, &k, sizeof k) != (ssize_t)sizeof k)
      _exit(4);
  }
}

static int clicks_of(AdDb *db, gint64 sid, int cam)
{
  g_autoptr(AdCalibrationDraft) d = ad_calibration_draft_get(db, sid, cam, NULL);
  if (!d)
    return 0;
  for (guint j = 0; j < d->points->len; j++) {
    const AdCalibrationPoint *p = &g_array_index(d->points, AdCalibrationPoint, j);
    double u, v;
    click_uv(p->point_index, &u, &v);
    if (p->point_index != (int)j || p->u_px != u || p->v_px != v)
      return -1; /* a hole or a wrong value */
  }
  return (int)d->points->len;
}

static void test_sigkill(void)
{
  g_autofree gchar *path = db_test_path("kill.db");
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, NULL);
  gint64 sid = make_session(db);
  ad_db_close(db);
  GRand *rng = g_rand_new_with_seed(12);
  int mid_write = 0;
  for (int run = 0; run < 12; run++) {
    int fds[2];
    AD_CHECK(pipe(fds) == 0);
    pid_t pid = fork();
    if (pid == 0) {
      close(fds[0]);
      child(path, sid, fds[1]);
    }
    close(fds[1]);
    /* Wait for a first save, then kill 0–60 ms later. */
    int k = 0, last = 0;
    if (read(fds[0], &k, sizeof k) == (ssize_t)sizeof k)
      last = k;
    g_usleep((gulong)g_rand_int_range(rng, 0, 60000));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    AD_CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
    while (read(fds[0], &k, sizeof k) == (ssize_t)sizeof k)
      last = k;
    close(fds[0]);
    /* The last acknowledged save: camera `cam` with n clicks (and when
     * on camera 1, camera 0 complete before it). */
    int cam = last > NP ? 1 : 0, n = cam ? last - NP : last;
    GError *err = NULL;
    db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &err);
    AD_CHECK_MSG(db != NULL, "run %d: reopening: %s", run, err ? err->message : "");
    g_clear_error(&err);
    if (!db)
      break;
    AD_CHECK(ad_db_check(db, NULL, NULL));
    int have = clicks_of(db, sid, cam);
    /* The save in flight may have landed (one more click, or the cycle's
     * next camera) but nothing reported may be missing. */
    gboolean next_landed = (n == NP && !cam && clicks_of(db, sid, 1) >= 1) ||
                           (n == NP && cam && clicks_of(db, sid, 0) == 1);
    AD_CHECK_MSG(have == n || have == n + 1 || next_landed,
                 "run %d: camera %d reported %d clicks saved, the file holds %d", run, cam + 1, n,
                 have);
    mid_write += have == n + 1;
    ad_db_close(db);
  }
  printf("%d of 12 kills landed after a save that was not yet reported\n", mid_write);
  g_rand_free(rng);
}

int main(void)
{
  AD_TEST_RUN(test_round_trip);
  AD_TEST_RUN(test_save_clears);
  AD_TEST_RUN(test_migration_from_v5);
  AD_TEST_RUN(test_sigkill);
  db_test_cleanup();
  return ad_test_finish();
}
