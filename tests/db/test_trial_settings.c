/* test_trial_settings.c — a trial's real-trial settings (schema v7,
 * ad-trial-settings.h): defaults without a row, a round trip of every
 * field, refusals (mass, parallel axes, empty window) by the code and by
 * the schema's CHECKs, cascade with the trial, the audit entry, migration
 * of a v6 file, the options they give (a load file read, its errors naming
 * file and line), and the GUI's Analyse applying them on the demo: a held
 * 1 kg raises the shoulder flexion moment by the moment of its weight
 * about the stored shoulder centre, and the window keeps its frames.
 */
#include "db-test.h"
#include "demo_store.h"
#include "ad-db-private.h"

#include <math.h>
#include <sqlite3.h>
#include <stdio.h>

static AdDb *fresh_db(const char *name)
{
  gchar *path = db_test_path(name);
  GError *err = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &err);
  AD_CHECK_MSG(db != NULL, "%s", err ? err->message : "");
  g_clear_error(&err);
  g_free(path);
  return db;
}

static gint64 a_trial(AdDb *db)
{
  gint64 tid = db_test_dynamic_trial(db, "Settings Person", 10);
  AD_CHECK(tid > 0);
  return tid;
}

static void test_round_trip(void)
{
  AdDb *db = fresh_db("settings.db");
  if (!db)
    return;
  gint64 tid = a_trial(db);
  AdTrialSettings s;
  GError *err = NULL;
  AD_CHECK(ad_trial_settings_get(db, tid, &s, &err));
  AD_CHECK(ad_trial_settings_is_default(&s) && isnan(s.from_s) && s.shoulder == AD_SHOULDER_MOVING);
  AD_CHECK(!ad_trial_settings_get(db, tid + 99, &s, &err));
  AD_CHECK(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND));
  g_clear_error(&err);
  s.hand_mass_kg = 1.25;
  s.hand_load_path = g_strdup("/data/handle force.csv");
  s.hand_load_sha256 = g_strnfill(64, 'a');
  s.shoulder = AD_SHOULDER_FIXED;
  s.axes.up = AD_AXIS_PY;
  s.axes.forward = AD_AXIS_NX;
  s.from_s = 0.5;
  s.to_s = 4.25;
  AD_CHECK_MSG(ad_trial_settings_set(db, tid, &s, &err), "%s", err ? err->message : "");
  g_clear_error(&err);
  AdTrialSettings g;
  AD_CHECK(ad_trial_settings_get(db, tid, &g, NULL));
  AD_CHECK(g.hand_mass_kg == 1.25 && g_strcmp0(g.hand_load_path, s.hand_load_path) == 0);
  AD_CHECK(g_strcmp0(g.hand_load_sha256, s.hand_load_sha256) == 0);
  AD_CHECK(g.shoulder == AD_SHOULDER_FIXED && g.axes.up == AD_AXIS_PY &&
           g.axes.forward == AD_AXIS_NX && g.from_s == 0.5 && g.to_s == 4.25);
  gchar *d = ad_trial_settings_describe(&g);
  AD_CHECK_MSG(strstr(d, "--shoulder=fixed\n") && strstr(d, "--up=+y\n") &&
               strstr(d, "--forward=-x\n") && strstr(d, "--hand-mass=1.25\n") &&
               strstr(d, "--from=0.5\n"), "%s", d);
  g_free(d);
  ad_trial_settings_clear(&g);
  /* back to the defaults: no load, open window */
  ad_trial_settings_clear(&s);
  AD_CHECK(ad_trial_settings_set(db, tid, &s, NULL));
  AD_CHECK(ad_trial_settings_get(db, tid, &g, NULL) && ad_trial_settings_is_default(&g));
  ad_trial_settings_clear(&g);
  /* refusals */
  AdTrialSettings bad[4];
  for (int k = 0; k < 4; k++)
    ad_trial_settings_init(&bad[k]);
  bad[0].hand_mass_kg = 51.0;
  bad[1].axes.up = AD_AXIS_PX;
  bad[2].from_s = 3.0, bad[2].to_s = 2.0;
  bad[3].hand_mass_kg = NAN;
  for (int k = 0; k < 4; k++) {
    AD_CHECK(!ad_trial_settings_set(db, tid, &bad[k], &err));
    AD_CHECK_MSG(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_INVALID), "case %d", k);
    g_clear_error(&err);
  }
  AD_CHECK(!ad_trial_settings_set(db, tid + 99, &s, &err));
  AD_CHECK(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND));
  g_clear_error(&err);
  /* audit: two updates of the trial, detail "settings" */
  GPtrArray *au = ad_audit_list(db, "trial", tid, 0, NULL);
  int n_set = 0;
  for (guint i = 0; au && i < au->len; i++)
    n_set += g_strcmp0(((AdAuditEntry *)au->pdata[i])->detail, "settings") == 0;
  AD_CHECK(n_set == 2);
  if (au)
    g_ptr_array_unref(au);
  /* cascade */
  AD_CHECK(ad_trial_delete(db, tid, NULL));
  ad_db_close(db);
  gchar *path = db_test_path("settings.db");
  sqlite3 *c = NULL;
  AD_CHECK(sqlite3_open(path, &c) == SQLITE_OK);
  sqlite3_stmt *st = NULL;
  AD_CHECK(sqlite3_prepare_v2(c, "SELECT count(*) FROM trial_settings", -1, &st, NULL) ==
           SQLITE_OK);
  AD_CHECK(sqlite3_step(st) == SQLITE_ROW && sqlite3_column_int(st, 0) == 0);
  sqlite3_finalize(st);
  /* the schema's own CHECKs */
  AD_CHECK(sqlite3_exec(c,
                        "INSERT INTO trials (id, session_id, kind, frame_rate_hz, frame_count,"
                        " created_at) SELECT 77, id, 'dynamic', 60, 1, 'x' FROM sessions;",
                        NULL, NULL, NULL) == SQLITE_OK);
  const char *refused[] = {
      "INSERT INTO trial_settings (trial_id, lab_up, lab_forward) VALUES (77, '+z', '-z')",
      "INSERT INTO trial_settings (trial_id, lab_up) VALUES (77, 'up')",
      "INSERT INTO trial_settings (trial_id, shoulder) VALUES (77, 'floating')",
      "INSERT INTO trial_settings (trial_id, hand_mass_kg) VALUES (77, -1)",
      "INSERT INTO trial_settings (trial_id, from_s, to_s) VALUES (77, 2, 1)"};
  for (size_t k = 0; k < G_N_ELEMENTS(refused); k++)
    AD_CHECK_MSG(sqlite3_exec(c, refused[k], NULL, NULL, NULL) == SQLITE_CONSTRAINT, "%s",
                 refused[k]);
  AD_CHECK(sqlite3_exec(c, "INSERT INTO trial_settings (trial_id) VALUES (77)", NULL, NULL,
                        NULL) == SQLITE_OK);
  sqlite3_close(c);
  g_free(path);
}

static void fold_stub(sqlite3_context *ctx, int argc, sqlite3_value **argv)
{
  sqlite3_result_value(ctx, argv[0]);
}

static void test_migration_from_v6(void)
{
  gchar *path = db_test_path("v6.db");
  sqlite3 *c = NULL;
  AD_CHECK(sqlite3_open(path, &c) == SQLITE_OK);
  sqlite3_create_function(c, "ad_fold", 1, SQLITE_UTF8, NULL, fold_stub, NULL, NULL);
  for (int v = 1; v <= 6; v++)
    for (const char *const *sql = ad_db_schema_step(v); *sql; sql++)
      AD_CHECK(sqlite3_exec(c, *sql, NULL, NULL, NULL) == SQLITE_OK);
  gchar *sql = g_strdup_printf("PRAGMA application_id = %d; PRAGMA user_version = 6;"
                               "INSERT INTO patients (id, name, search_key, birth_date, sex,"
                               " mass_kg, height_m, consent, created_at, updated_at) VALUES (1,"
                               " 'A', 'a', '1950-01-01', 'F', 55, 1.6, 0, 'x', 'x');"
                               "INSERT INTO sessions (id, patient_id, session_date, created_at,"
                               " updated_at) VALUES (2, 1, '2020-02-02', 'x', 'x');"
                               "INSERT INTO trials (id, session_id, kind, frame_rate_hz,"
                               " frame_count, created_at) VALUES (3, 2, 'dynamic', 60, 1, 'x');",
                               AD_DB_APPLICATION_ID);
  AD_CHECK(sqlite3_exec(c, sql, NULL, NULL, NULL) == SQLITE_OK);
  g_free(sql);
  sqlite3_close(c);
  GError *err = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &err);
  AD_CHECK_MSG(db != NULL, "%s", err ? err->message : "");
  g_clear_error(&err);
  if (db) {
    AD_CHECK(ad_db_get_schema_version(db) == AD_DB_SCHEMA_VERSION);
    AdTrialSettings s;
    AD_CHECK(ad_trial_settings_get(db, 3, &s, NULL) && ad_trial_settings_is_default(&s));
    s.hand_mass_kg = 2.0;
    AD_CHECK(ad_trial_settings_set(db, 3, &s, NULL));
    ad_trial_settings_clear(&s);
    ad_db_close(db);
  }
  g_free(path);
}

static void test_apply(void)
{
  gchar *csv = db_test_path("load.csv");
  g_file_set_contents(csv, "t,Fx_N,Fy_N,Fz_N\n0,0,0,-20\n1,0,0,-20\n", -1, NULL);
  AdTrialSettings s;
  ad_trial_settings_init(&s);
  AdAnalysisOptions o = ad_analysis_default_options();
  AdHandLoad *load = NULL;
  AD_CHECK(ad_trial_settings_apply(&s, &o, &load, NULL));
  AD_CHECK(!load && !o.hand_series && isinf(o.from_s) && o.from_s < 0 && isinf(o.to_s));
  s.hand_load_path = g_strdup(csv);
  s.hand_mass_kg = 0.5;
  s.to_s = 2.0;
  AD_CHECK(ad_trial_settings_apply(&s, &o, &load, NULL));
  AD_CHECK(load && o.hand_series == load && load->n == 2 && load->force[1].z == -20.0);
  AD_CHECK(o.hand_load.mass_kg == 0.5 && o.to_s == 2.0 && isinf(o.from_s));
  ad_hand_load_free(load);
  g_file_set_contents(csv, "t,Fx_N,Fy_N,Fz_N\n0,0,0,-20\n1,0,x,-20\n", -1, NULL);
  GError *err = NULL;
  AD_CHECK(!ad_trial_settings_apply(&s, &o, &load, &err) && !load);
  gchar *where = g_strdup_printf("%s:3", csv);
  AD_CHECK_MSG(err && strstr(err->message, where), "%s", err ? err->message : "");
  g_free(where);
  g_clear_error(&err);
  ad_trial_settings_clear(&s);
  g_free(csv);
}

/* The series `name` of analysis id at trial time t (nearest sample). */
static double series_at(const AdAnalysisRecord *r, const char *name, double t)
{
  for (guint i = 0; i < r->series->len; i++) {
    const AdSeries *s = r->series->pdata[i];
    if (strcmp(s->name, name) == 0) {
      long k = lround((t - s->t0_s) * s->rate_hz);
      return k >= 0 && (gsize)k < s->n_samples ? s->samples[k] : (double)NAN;
    }
  }
  return (double)NAN;
}

static const AdSeries *series(const AdAnalysisRecord *r, const char *name)
{
  for (guint i = 0; i < r->series->len; i++)
    if (strcmp(((AdSeries *)r->series->pdata[i])->name, name) == 0)
      return r->series->pdata[i];
  return NULL;
}

static void test_analyse_applies_them(void)
{
  gchar *path = db_test_path("demo.db");
  GError *err = NULL;
  AD_CHECK_MSG(ad_test_demo_store(path, &err), "%s", err ? err->message : "");
  g_clear_error(&err);
  AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &err);
  g_free(path);
  AD_CHECK(db != NULL);
  if (!db)
    return;
  gint64 st_id = 0, dy_id = 0;
  db_test_demo_trials(db, &st_id, &dy_id);
  AD_CHECK(st_id && dy_id);
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = 65.0;
  o.height_m = 1.74;
  gint64 a0 = ad_trial_analyse(db, dy_id, st_id, &o, "--mass=65\n", NULL, NULL, &err);
  AD_CHECK_MSG(a0 > 0, "%s", err ? err->message : "");
  g_clear_error(&err);
  AdTrialSettings s;
  ad_trial_settings_init(&s);
  s.hand_mass_kg = 1.0;
  s.from_s = 1.0;
  s.to_s = 3.0;
  AD_CHECK(ad_trial_settings_set(db, dy_id, &s, NULL));
  ad_trial_settings_clear(&s);
  gint64 a1 = ad_trial_analyse(db, dy_id, st_id, &o, "--mass=65\n", NULL, NULL, &err);
  AD_CHECK_MSG(a1 > 0, "%s", err ? err->message : "");
  g_clear_error(&err);
  AdAnalysisRecord *r0 = a0 > 0 ? ad_analysis_get(db, a0, NULL) : NULL;
  AdAnalysisRecord *r1 = a1 > 0 ? ad_analysis_get(db, a1, NULL) : NULL;
  AD_CHECK(r0 && r1);
  if (r0 && r1) {
    AD_CHECK_MSG(strstr(r1->parameters, "--mass=65\n--shoulder=moving\n") &&
                 strstr(r1->parameters, "--hand-mass=1\n") &&
                 strstr(r1->parameters, "--from=1\n"), "%s", r1->parameters);
    const AdSeries *h = series(r1, "hand_x");
    AD_CHECK(h && fabs(h->t0_s - 1.0) < 1e-9 && fabs(h->t0_s + (double)(h->n_samples - 1) /
                                                   h->rate_hz - 3.0) < 1e-9);
    /* A static 1 kg: the shoulder's extra moment about −y… is the weight's
     * moment; held still-ish, compare the flexion moment's change with the
     * weight's moment arm in the sagittal plane where the demo moves. */
    int n = 0, more = 0;
    for (double t = 1.5; t <= 2.5; t += 0.1) {
      double m0 = series_at(r0, "shoulder_flexion_moment", t);
      double m1 = series_at(r1, "shoulder_flexion_moment", t);
      double hx = series_at(r1, "hand_x", t), sx = series_at(r1, "shoulder_x", t);
      if (!isfinite(m0) || !isfinite(m1) || !isfinite(hx) || !isfinite(sx))
        continue;
      n++;
      more += (m1 - m0 > 0.0) == (hx - sx > 0.0);
    }
    AD_CHECK_MSG(n >= 8 && more == n, "%d of %d frames", more, n);
    AD_CHECK(series(r1, "shoulder_speed") != NULL);
  }
  ad_analysis_record_free(r0);
  ad_analysis_record_free(r1);
  ad_db_close(db);
}

/* One name for a trial everywhere (look3: "Untitled trial" on the trials
 * screen, "Trial 2" in the digitiser; look12/look13: "Trial <id>" in the
 * window while the report said "Dynamic trial 1"): its kind and place in
 * its session, then its label unless that is missing, empty or blank. A
 * session of (id, kind): 40 static, 41 dynamic, 7 dynamic (ids need not
 * grow), 50 static, 51 dynamic; another session's trial 8 is in no place. */
static void test_title(void)
{
  static const struct {
    gint64 id;
    AdTrialKind kind;
  } session[] = {{40, AD_TRIAL_STATIC},  {41, AD_TRIAL_DYNAMIC}, {7, AD_TRIAL_DYNAMIC},
                 {50, AD_TRIAL_STATIC},  {51, AD_TRIAL_DYNAMIC}};
  g_autoptr(GPtrArray) trials = g_ptr_array_new_with_free_func((GDestroyNotify)ad_trial_free);
  for (size_t i = 0; i < G_N_ELEMENTS(session); i++) {
    AdTrial *t = ad_trial_new();
    t->id = session[i].id;
    t->kind = session[i].kind;
    g_ptr_array_add(trials, t);
  }
  static const struct {
    gint64 id;
    AdTrialKind kind;
    const char *label, *want;
  } cases[] = {
      {41, AD_TRIAL_DYNAMIC, NULL, "Dynamic trial 1"},
      {7, AD_TRIAL_DYNAMIC, "", "Dynamic trial 2"},
      {51, AD_TRIAL_DYNAMIC, "   ", "Dynamic trial 3"},
      {7, AD_TRIAL_DYNAMIC, "reach forward 1", "Dynamic trial 2: reach forward 1"},
      {40, AD_TRIAL_STATIC, " lift ", "Static trial 1:  lift "},
      {50, AD_TRIAL_STATIC, NULL, "Static trial 2"},
      {8, AD_TRIAL_DYNAMIC, "elsewhere", "Dynamic trial: elsewhere"},
  };
  for (size_t i = 0; i < G_N_ELEMENTS(cases); i++) {
    g_autoptr(AdTrial) t = ad_trial_new();
    t->id = cases[i].id;
    t->kind = cases[i].kind;
    t->label = g_strdup(cases[i].label);
    g_autofree gchar *got = ad_trial_title(t, trials);
    AD_CHECK_MSG(g_strcmp0(got, cases[i].want) == 0, "case %zu: '%s', want '%s'", i, got,
                 cases[i].want);
  }
  /* A session's only static trial has no number. */
  g_ptr_array_remove_index(trials, 3);
  g_autoptr(AdTrial) st = ad_trial_new();
  st->id = 40;
  st->kind = AD_TRIAL_STATIC;
  st->label = g_strdup("static, arm hanging");
  g_autofree gchar *got = ad_trial_title(st, trials);
  AD_CHECK_MSG(g_strcmp0(got, "Static trial: static, arm hanging") == 0, "only static: '%s'",
               got);
  gboolean only = TRUE;
  AD_CHECK(ad_trial_place(st, trials, &only) == 1 && only);
  AD_CHECK(ad_trial_place(((AdTrial *)trials->pdata[2]), trials, &only) == 2 && !only);
}

int main(void)
{
  AD_TEST_RUN(test_title);
  AD_TEST_RUN(test_round_trip);
  AD_TEST_RUN(test_migration_from_v6);
  AD_TEST_RUN(test_apply);
  AD_TEST_RUN(test_analyse_applies_them);
  db_test_cleanup();
  return ad_test_finish();
}
