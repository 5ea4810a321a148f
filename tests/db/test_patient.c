/* test_patient.c — patients and sessions: round trip of every field with
 * hostile text, validation naming the field, search that ignores case and
 * accents, sorting, cascading delete with its counts, audit log. */
#include "db-test.h"

#include "armdyn/vlab_cameras.h"

#include <sqlite3.h>
#include <sys/stat.h>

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

/* 10 kB of names: quotes, SQL, combining marks, emoji, RTL, control chars. */
static gchar *hostile_text(int variant)
{
  static const char *pieces[] = {
    "O'Brien \"the\" `x` ", "'; DROP TABLE patients; -- ", "Robert'); DELETE FROM sessions;--",
    "e\xcc\x81 \xc3\xa9 ", "\xf0\x9f\x98\x80 \xf0\x9f\x91\xa8\xe2\x80\x8d\xf0\x9f\x91\xa9 ",
    "\xd7\xa9\xd7\x9c\xd7\x95\xd7\x9d \xd8\xb3\xd9\x84\xd8\xa7\xd9\x85 ", "\t\r\n\x01\x1f\x7f ",
    "%s %n %% \\ \\\\ ", "\xe2\x80\xae reversed \xe2\x80\xac ", "  leading and trailing  ",
  };
  GString *s = g_string_new(pieces[variant % G_N_ELEMENTS(pieces)]);
  while (s->len < 10240)
    g_string_append(s, pieces[(s->len / 7 + (gsize)variant) % G_N_ELEMENTS(pieces)]);
  return g_string_free(s, FALSE);
}

static void test_round_trip(void)
{
  AdDb *db = fresh_db("round-trip.db");
  if (!db)
    return;
  GError *err = NULL;
  AdPatient *p = ad_patient_new();
  p->name = hostile_text(0);
  p->code = hostile_text(1);
  p->birth_date = g_strdup("1951-02-28");
  p->sex = AD_SEX_FEMALE;
  p->mass_kg = 63.123456789012345;
  p->height_m = 1.6180339887498949;
  p->dominant_side = AD_PATIENT_SIDE_LEFT;
  p->affected_side = AD_PATIENT_SIDE_BOTH;
  p->diagnosis = hostile_text(2);
  p->notes = hostile_text(3);
  p->consent = TRUE;
  p->consent_date = g_strdup("2020-02-29");
  gint64 id = ad_patient_add(db, p, &err);
  AD_CHECK_MSG(id > 0, "%s", err ? err->message : "");
  g_clear_error(&err);
  AD_CHECK(p->id == id);
  AD_CHECK(p->created_at && strlen(p->created_at) == 20 && p->created_at[19] == 'Z');

  /* Reopen: the bytes come back from the file, not from a cache. */
  gchar *path = g_strdup(ad_db_get_path(db));
  ad_db_close(db);
  db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &err);
  AD_CHECK_MSG(db != NULL, "%s", err ? err->message : "");
  g_clear_error(&err);
  if (!db) {
    g_free(path);
    ad_patient_free(p);
    return;
  }
  AdPatient *q = ad_patient_get(db, id, &err);
  AD_CHECK(q != NULL);
  if (q) {
    AD_CHECK(strcmp(q->name, p->name) == 0);
    AD_CHECK(strlen(q->name) >= 10240);
    AD_CHECK(strcmp(q->code, p->code) == 0);
    AD_CHECK(strcmp(q->birth_date, "1951-02-28") == 0);
    AD_CHECK(q->sex == AD_SEX_FEMALE);
    AD_CHECK(q->mass_kg == p->mass_kg);   /* REAL keeps every bit of a double */
    AD_CHECK(q->height_m == p->height_m);
    AD_CHECK(q->dominant_side == AD_PATIENT_SIDE_LEFT);
    AD_CHECK(q->affected_side == AD_PATIENT_SIDE_BOTH);
    AD_CHECK(strcmp(q->diagnosis, p->diagnosis) == 0);
    AD_CHECK(strcmp(q->notes, p->notes) == 0);
    AD_CHECK(q->consent);
    AD_CHECK(strcmp(q->consent_date, "2020-02-29") == 0);
    AD_CHECK(q->last_session_date == NULL);
  }
  /* The SQL in the name did nothing: the tables are there. */
  AD_CHECK(ad_patient_count(db, NULL) == 1);

  /* Session round trip. */
  AdSession *s = ad_session_new();
  s->patient_id = id;
  s->date = g_strdup("2024-01-31");
  s->workshop = hostile_text(4);
  s->technician = hostile_text(5);
  s->vehicle = hostile_text(6);
  s->goal = hostile_text(7);
  s->notes = hostile_text(8);
  s->recommendations = hostile_text(9);
  gint64 sid = ad_session_add(db, s, &err);
  AD_CHECK_MSG(sid > 0, "%s", err ? err->message : "");
  g_clear_error(&err);
  AdSession *t = ad_session_get(db, sid, NULL);
  AD_CHECK(t != NULL);
  if (t) {
    AD_CHECK(t->patient_id == id);
    AD_CHECK(strcmp(t->date, "2024-01-31") == 0);
    AD_CHECK(strcmp(t->workshop, s->workshop) == 0);
    AD_CHECK(strcmp(t->technician, s->technician) == 0);
    AD_CHECK(strcmp(t->vehicle, s->vehicle) == 0);
    AD_CHECK(strcmp(t->goal, s->goal) == 0);
    AD_CHECK(strcmp(t->notes, s->notes) == 0);
    AD_CHECK(strcmp(t->recommendations, s->recommendations) == 0);
  }
  AdPatient *r = ad_patient_get(db, id, NULL);
  AD_CHECK(r && g_strcmp0(r->last_session_date, "2024-01-31") == 0);

  /* Update every field and read it back. */
  if (q) {
    g_free(q->name);
    q->name = g_strdup("Zoë \"Q\" O'Hara");
    q->mass_kg = 20.0;
    q->affected_side = AD_PATIENT_SIDE_NONE;
    g_clear_pointer(&q->code, g_free);
    AD_CHECK(ad_patient_update(db, q, &err));
    g_clear_error(&err);
    AdPatient *u = ad_patient_get(db, id, NULL);
    AD_CHECK(u && strcmp(u->name, "Zoë \"Q\" O'Hara") == 0 && u->mass_kg == 20.0 &&
             u->affected_side == AD_PATIENT_SIDE_NONE && u->code == NULL);
    ad_patient_free(u);
  }
  ad_patient_free(r);
  ad_session_free(t);
  ad_session_free(s);
  ad_patient_free(q);
  ad_patient_free(p);
  ad_db_close(db);
  g_free(path);
}

static void expect_invalid(AdDb *db, AdPatient *p, AdPatientField field, const char *word)
{
  GError *err = NULL;
  AdPatientField bad = AD_PATIENT_FIELD_NONE;
  AD_CHECK(!ad_patient_validate(p, &bad, NULL));
  AD_CHECK_MSG(bad == field, "field %d, expected %d", bad, field);
  AD_CHECK(ad_patient_add(db, p, &err) == 0);
  AD_CHECK(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_INVALID));
  AD_CHECK_MSG(err && strstr(err->message, word), "'%s' lacks '%s'", err ? err->message : "",
               word);
  g_clear_error(&err);
}

static void test_validation(void)
{
  AdDb *db = fresh_db("validation.db");
  if (!db)
    return;
  GDateTime *today_dt = g_date_time_new_now_local();
  GDateTime *tomorrow_dt = g_date_time_add_days(today_dt, 1);
  g_date_time_unref(today_dt);
  gchar *tomorrow = g_date_time_format(tomorrow_dt, "%Y-%m-%d");
  g_date_time_unref(tomorrow_dt);
  AdPatient *p;

  p = db_test_patient("");
  expect_invalid(db, p, AD_PATIENT_FIELD_NAME, "Name");
  g_free(p->name);
  p->name = g_strdup("   \t");
  expect_invalid(db, p, AD_PATIENT_FIELD_NAME, "Name");
  g_free(p->name);
  p->name = g_strdup("bad \xff utf8");
  expect_invalid(db, p, AD_PATIENT_FIELD_NAME, "Name");
  ad_patient_free(p);

  p = db_test_patient("Future Born");
  g_free(p->birth_date);
  p->birth_date = g_strdup(tomorrow);
  expect_invalid(db, p, AD_PATIENT_FIELD_BIRTH_DATE, "Birth date");
  g_free(p->birth_date);
  p->birth_date = g_strdup("1990-02-30");
  expect_invalid(db, p, AD_PATIENT_FIELD_BIRTH_DATE, "Birth date");
  g_free(p->birth_date);
  p->birth_date = g_strdup("17/05/1980");
  expect_invalid(db, p, AD_PATIENT_FIELD_BIRTH_DATE, "Birth date");
  ad_patient_free(p);

  p = db_test_patient("Negative Mass");
  p->mass_kg = -70.0;
  expect_invalid(db, p, AD_PATIENT_FIELD_MASS, "Body mass");
  p->mass_kg = NAN;
  expect_invalid(db, p, AD_PATIENT_FIELD_MASS, "Body mass");
  p->mass_kg = 250.5;
  expect_invalid(db, p, AD_PATIENT_FIELD_MASS, "between 20 and 250 kg");
  p->mass_kg = 70.0;
  p->height_m = 178.0; /* cm typed in a metre field */
  expect_invalid(db, p, AD_PATIENT_FIELD_HEIGHT, "Height");
  p->height_m = 1.78;
  p->sex = (AdSex)'X';
  expect_invalid(db, p, AD_PATIENT_FIELD_SEX, "Sex");
  p->sex = AD_SEX_MALE;
  p->dominant_side = AD_PATIENT_SIDE_BOTH;
  expect_invalid(db, p, AD_PATIENT_FIELD_DOMINANT_SIDE, "Dominant side");
  p->dominant_side = AD_PATIENT_SIDE_RIGHT;
  p->consent = TRUE;
  expect_invalid(db, p, AD_PATIENT_FIELD_CONSENT, "Consent date");
  p->consent_date = g_strdup(tomorrow);
  expect_invalid(db, p, AD_PATIENT_FIELD_CONSENT, "Consent date");
  g_free(p->consent_date);
  p->consent_date = g_strdup("2020-01-01");
  AD_CHECK(ad_patient_validate(p, NULL, NULL));
  AD_CHECK(ad_patient_add(db, p, NULL) > 0);

  /* Sessions: not before birth, not in the future, patient must exist. */
  GError *err = NULL;
  AdSession *s = ad_session_new();
  s->patient_id = p->id;
  s->date = g_strdup("1979-12-31");
  AD_CHECK(ad_session_add(db, s, &err) == 0);
  AD_CHECK(err && strstr(err->message, "birth"));
  g_clear_error(&err);
  g_free(s->date);
  s->date = g_strdup(tomorrow);
  AD_CHECK(ad_session_add(db, s, &err) == 0);
  AD_CHECK(err && strstr(err->message, "Session date"));
  g_clear_error(&err);
  g_free(s->date);
  s->date = g_strdup("2020-06-01");
  s->patient_id = p->id + 1000;
  AD_CHECK(ad_session_add(db, s, &err) == 0);
  AD_CHECK(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_INVALID) && strstr(err->message, "Patient"));
  g_clear_error(&err);
  /* Nothing invalid reached the file. */
  AD_CHECK(ad_patient_count(db, NULL) == 1);
  GPtrArray *none = ad_session_list(db, p->id, NULL);
  AD_CHECK(none && none->len == 0);
  if (none)
    g_ptr_array_unref(none);
  ad_session_free(s);
  ad_patient_free(p);
  g_free(tomorrow);
  ad_db_close(db);
}

static void test_fold(void)
{
  struct {
    const char *in, *out;
  } cases[] = {
    {"José MUÑOZ", "jose munoz"}, {"Jose\xcc\x81", "jose"}, {"Straße", "strasse"},
    {"Ødegård", "odegard"}, {"Łukasz Żółć", "lukasz zolc"}, {"Ærø", "aero"},
    {"İstanbul", "istanbul"}, {"Dvořák", "dvorak"}, {"Nguyễn", "nguyen"},
    {"O\xe2\x80\x99" "Brien", "obrien"}, {"O'Brien", "obrien"}, {"Anna-Maria", "annamaria"},
    {"R-77/b", "r77b"}, {"Dr. (Ugo) Rossi", "dr ugo rossi"},
  };
  for (gsize i = 0; i < G_N_ELEMENTS(cases); i++) {
    gchar *f = ad_text_fold(cases[i].in);
    AD_CHECK_MSG(strcmp(f, cases[i].out) == 0, "fold(%s) = '%s', expected '%s'", cases[i].in, f,
                 cases[i].out);
    g_free(f);
  }
}

static gint64 add_named(AdDb *db, const char *name, const char *birth, const char *diagnosis)
{
  AdPatient *p = db_test_patient(name);
  g_free(p->birth_date);
  p->birth_date = g_strdup(birth);
  p->diagnosis = g_strdup(diagnosis);
  gint64 id = ad_patient_add(db, p, NULL);
  AD_CHECK(id > 0);
  ad_patient_free(p);
  return id;
}

static gboolean result_has(GPtrArray *a, gint64 id)
{
  for (guint i = 0; a && i < a->len; i++)
    if (((AdPatient *)a->pdata[i])->id == id)
      return TRUE;
  return FALSE;
}

static void test_search_and_sort(void)
{
  AdDb *db = fresh_db("search.db");
  if (!db)
    return;
  gint64 jose = add_named(db, "José Müller", "1970-01-01", "stroke");
  gint64 zoe = add_named(db, "Zoë Ødegård", "1990-06-15", NULL);
  gint64 anna = add_named(db, "anna maria rossi", "1985-03-03", "arthritis");
  gint64 bob = add_named(db, "Bob O'Neil", "2000-12-12", "amputation");

  struct {
    const char *query;
    gint64 must, must_not;
  } cases[] = {
    {"jose", jose, zoe}, {"MULLER", jose, anna}, {"müll", jose, bob}, {"JOSÉ müller", jose, zoe},
    {"muller jose", jose, zoe}, {"zoe odegard", zoe, jose}, {"ØDEGÅRD", zoe, anna},
    {"rossi anna", anna, bob}, {"o'neil", bob, jose}, {"  ROSSI  ", anna, zoe},
    {"oneil", bob, jose}, {"O\xe2\x80\x99Neil", bob, anna}, {"bob o-neil", bob, zoe},
  };
  for (gsize i = 0; i < G_N_ELEMENTS(cases); i++) {
    GPtrArray *r = ad_patient_search(db, cases[i].query, AD_PATIENT_SORT_NAME, FALSE, 0, NULL);
    AD_CHECK_MSG(result_has(r, cases[i].must), "'%s' misses %lld", cases[i].query,
                 (long long)cases[i].must);
    AD_CHECK_MSG(!result_has(r, cases[i].must_not), "'%s' finds %lld", cases[i].query,
                 (long long)cases[i].must_not);
    if (r)
      g_ptr_array_unref(r);
  }
  /* By id. */
  gchar *idtext = g_strdup_printf(" %lld ", (long long)zoe);
  GPtrArray *r = ad_patient_search(db, idtext, AD_PATIENT_SORT_NAME, FALSE, 0, NULL);
  AD_CHECK(r && r->len == 1 && result_has(r, zoe));
  g_ptr_array_unref(r);
  g_free(idtext);
  /* SQL wildcards are plain characters. */
  r = ad_patient_search(db, "%", AD_PATIENT_SORT_NAME, FALSE, 0, NULL);
  AD_CHECK(r && r->len == 0);
  g_ptr_array_unref(r);

  /* Sorting. Folded names: anna…, bob…, jose…, zoe…  */
  r = ad_patient_list(db, AD_PATIENT_SORT_NAME, FALSE, 0, NULL);
  AD_CHECK(r && r->len == 4);
  if (r && r->len == 4) {
    AD_CHECK(((AdPatient *)r->pdata[0])->id == anna);
    AD_CHECK(((AdPatient *)r->pdata[1])->id == bob);
    AD_CHECK(((AdPatient *)r->pdata[2])->id == jose);
    AD_CHECK(((AdPatient *)r->pdata[3])->id == zoe);
  }
  g_ptr_array_unref(r);
  r = ad_patient_list(db, AD_PATIENT_SORT_BIRTH_DATE, TRUE, 2, NULL);
  AD_CHECK(r && r->len == 2 && ((AdPatient *)r->pdata[0])->id == bob &&
           ((AdPatient *)r->pdata[1])->id == zoe);
  g_ptr_array_unref(r);
  r = ad_patient_list(db, AD_PATIENT_SORT_DIAGNOSIS, FALSE, 0, NULL);
  AD_CHECK(r && r->len == 4 && ((AdPatient *)r->pdata[0])->id == bob &&
           ((AdPatient *)r->pdata[3])->id == zoe);
  g_ptr_array_unref(r);

  /* Last session: patients with none go last, either direction. */
  AdSession *s = ad_session_new();
  s->patient_id = zoe;
  s->date = g_strdup("2021-01-01");
  AD_CHECK(ad_session_add(db, s, NULL) > 0);
  s->id = 0;
  s->patient_id = bob;
  g_free(s->date);
  s->date = g_strdup("2022-01-01");
  AD_CHECK(ad_session_add(db, s, NULL) > 0);
  ad_session_free(s);
  r = ad_patient_list(db, AD_PATIENT_SORT_LAST_SESSION, TRUE, 0, NULL);
  AD_CHECK(r && r->len == 4 && ((AdPatient *)r->pdata[0])->id == bob &&
           ((AdPatient *)r->pdata[1])->id == zoe &&
           ((AdPatient *)r->pdata[2])->last_session_date == NULL);
  g_ptr_array_unref(r);
  r = ad_patient_list(db, AD_PATIENT_SORT_LAST_SESSION, FALSE, 0, NULL);
  AD_CHECK(r && r->len == 4 && ((AdPatient *)r->pdata[0])->id == zoe &&
           ((AdPatient *)r->pdata[1])->id == bob);
  g_ptr_array_unref(r);

  /* The latest session date follows every change of the sessions. */
  AdSession *later = ad_session_new();
  later->patient_id = zoe;
  later->date = g_strdup("2023-03-03");
  AD_CHECK(ad_session_add(db, later, NULL) > 0);
  AdPatient *z = ad_patient_get(db, zoe, NULL);
  AD_CHECK(z && g_strcmp0(z->last_session_date, "2023-03-03") == 0);
  ad_patient_free(z);
  g_free(later->date);
  later->date = g_strdup("2020-12-31"); /* moved before the first one */
  AD_CHECK(ad_session_update(db, later, NULL));
  z = ad_patient_get(db, zoe, NULL);
  AD_CHECK(z && g_strcmp0(z->last_session_date, "2021-01-01") == 0);
  ad_patient_free(z);
  GPtrArray *zs = ad_session_list(db, zoe, NULL);
  for (guint i = 0; zs && i < zs->len; i++)
    AD_CHECK(ad_session_delete(db, ((AdSession *)zs->pdata[i])->id, NULL));
  if (zs)
    g_ptr_array_unref(zs);
  z = ad_patient_get(db, zoe, NULL);
  AD_CHECK(z && z->last_session_date == NULL);
  ad_patient_free(z);
  ad_session_free(later);
  ad_db_close(db);
}

static void test_delete_cascade(void)
{
  AdDb *db = fresh_db("delete.db");
  if (!db)
    return;
  gint64 id = add_named(db, "Carla Neri", "1960-01-01", NULL);
  gint64 other = add_named(db, "Other Person", "1960-01-01", NULL);
  gint64 sids[2] = {0, 0};
  for (int i = 0; i < 2; i++) {
    AdSession *s = ad_session_new();
    s->patient_id = id;
    s->date = g_strdup_printf("2023-0%d-01", i + 1);
    sids[i] = ad_session_add(db, s, NULL);
    AD_CHECK(sids[i] > 0);
    ad_session_free(s);
  }
  AdSession *s = ad_session_new();
  s->patient_id = other;
  s->date = g_strdup("2023-05-05");
  gint64 kept = ad_session_add(db, s, NULL);
  ad_session_free(s);

  AdDbCounts c;
  AD_CHECK(ad_patient_count_contents(db, id, &c, NULL));
  AD_CHECK(c.sessions == 2 && c.trials == 0);
  gchar *what = ad_db_counts_describe(&c);
  AD_CHECK_MSG(strcmp(what, "2 sessions") == 0, "'%s'", what);
  g_free(what);
  AdDbCounts hand = {.sessions = 2, .trials = 7};
  what = ad_db_counts_describe(&hand);
  AD_CHECK_MSG(strcmp(what, "2 sessions, 7 trials") == 0, "'%s'", what);
  g_free(what);
  AdDbCounts one = {.sessions = 1, .points = 1};
  what = ad_db_counts_describe(&one);
  AD_CHECK_MSG(strcmp(what, "1 session, 1 digitised point") == 0, "'%s'", what);
  g_free(what);

  GPtrArray *list = ad_session_list(db, id, NULL);
  AD_CHECK(list && list->len == 2 && ((AdSession *)list->pdata[0])->id == sids[1]);
  g_ptr_array_unref(list);

  GError *err = NULL;
  AD_CHECK(ad_patient_delete(db, id, &err));
  g_clear_error(&err);
  AD_CHECK(ad_patient_get(db, id, &err) == NULL);
  AD_CHECK(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND));
  g_clear_error(&err);
  AD_CHECK(ad_session_get(db, sids[0], NULL) == NULL);
  AD_CHECK(ad_session_get(db, sids[1], NULL) == NULL);
  AdSession *k = ad_session_get(db, kept, NULL);
  AD_CHECK(k != NULL);
  ad_session_free(k);
  AD_CHECK(!ad_patient_delete(db, id, &err));
  AD_CHECK(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND));
  g_clear_error(&err);
  ad_db_close(db);

  /* The audit log holds the insert and the delete, with who did it. */
  gchar *path = db_test_path("delete.db");
  sqlite3 *raw = NULL;
  AD_CHECK(sqlite3_open_v2(path, &raw, SQLITE_OPEN_READONLY, NULL) == SQLITE_OK);
  sqlite3_stmt *st = NULL;
  sqlite3_prepare_v2(raw, "SELECT action, actor, detail FROM audit_log WHERE entity = 'patient'"
                          " AND entity_id = ?1 ORDER BY id", -1, &st, NULL);
  sqlite3_bind_int64(st, 1, id);
  AD_CHECK(sqlite3_step(st) == SQLITE_ROW &&
           strcmp((const char *)sqlite3_column_text(st, 0), "insert") == 0 &&
           strcmp((const char *)sqlite3_column_text(st, 1), g_get_user_name()) == 0);
  AD_CHECK(sqlite3_step(st) == SQLITE_ROW &&
           strcmp((const char *)sqlite3_column_text(st, 0), "delete") == 0 &&
           strcmp((const char *)sqlite3_column_text(st, 2), "2 sessions") == 0);
  sqlite3_finalize(st);
  sqlite3_close(raw);
  g_free(path);
}

/* The first demo session's recordings against the virtual lab they came
 * from: each stored calibration reprojects the cube like the true camera
 * (within the 0.5 px noise), and the trials hold every marker of every
 * frame in both views. */
static void check_demo_recordings(AdDb *db)
{
  GPtrArray *r = ad_patient_search(db, "giulia", AD_PATIENT_SORT_NAME, FALSE, 0, NULL);
  AD_CHECK(r && r->len == 1);
  if (!r || r->len != 1)
    return;
  GPtrArray *ss = ad_session_list(db, ((AdPatient *)r->pdata[0])->id, NULL);
  g_ptr_array_unref(r);
  AD_CHECK(ss && ss->len == 2);
  if (!ss || ss->len != 2)
    return;
  /* Oldest session (the list is newest first). */
  gint64 sid = ((AdSession *)ss->pdata[1])->id;
  g_ptr_array_unref(ss);
  GPtrArray *cams = ad_camera_list(db, sid, NULL);
  AD_CHECK(cams && cams->len == 2);
  AdVec3 cube[AD_VLAB_CUBE_POINTS];
  int ids[AD_VLAB_CUBE_POINTS];
  ad_vlab_cube_points(cube, ids, 1.0);
  for (guint c = 0; cams && c < cams->len; c++) {
    AdCalibration *k = ad_calibration_latest(db, ((AdCamera *)cams->pdata[c])->id, NULL);
    AD_CHECK(k != NULL);
    if (!k)
      continue;
    AD_CHECK_MSG(k->rms_residual_px > 0.2 && k->rms_residual_px < 1.0, "RMS %g px",
                 k->rms_residual_px);
    AD_CHECK(k->points && k->points->len == AD_VLAB_CUBE_POINTS);
    AdVlabCamera truth;
    ad_vlab_camera_default(&truth, (int)c, AD_VLAB_VGA, 0);
    double worst = 0.0;
    for (int i = 0; i < AD_VLAB_CUBE_POINTS; i++) {
      double u = 0, v = 0;
      ad_vlab_project(&truth, cube[i], &u, &v);
      const double *L = k->dlt;
      double R = L[8] * cube[i].x + L[9] * cube[i].y + L[10] * cube[i].z + 1.0;
      double us = (L[0] * cube[i].x + L[1] * cube[i].y + L[2] * cube[i].z + L[3]) / R;
      double vs = (L[4] * cube[i].x + L[5] * cube[i].y + L[6] * cube[i].z + L[7]) / R;
      worst = fmax(worst, hypot(us - u, vs - v));
    }
    AD_CHECK_MSG(worst < 1.5, "camera %u: stored DLT is %.2f px from the true camera", c, worst);
    ad_calibration_free(k);
  }
  if (cams)
    g_ptr_array_unref(cams);
  GPtrArray *trials = ad_trial_list(db, sid, NULL);
  AD_CHECK(trials && trials->len == 2);
  if (trials && trials->len == 2) {
    const AdTrial *st = trials->pdata[0], *dy = trials->pdata[1];
    AD_CHECK(st->kind == AD_TRIAL_STATIC && dy->kind == AD_TRIAL_DYNAMIC);
    AD_CHECK(ad_points_count(db, st->id, NULL) == 2 * st->frame_count * 16);
    AD_CHECK(ad_points_count(db, dy->id, NULL) == 2 * dy->frame_count * 9);
    AD_CHECK(dy->frame_count == 240 && dy->frame_rate_hz == 60.0);
  }
  if (trials)
    g_ptr_array_unref(trials);
}

static void test_demo(void)
{
  gchar *path = db_test_path("demo.db");
  GError *err = NULL;
  AD_CHECK_MSG(ad_db_create_demo(path, &err), "%s", err ? err->message : "");
  g_clear_error(&err);
  AD_CHECK(!ad_db_create_demo(path, &err)); /* never over an existing file */
  AD_CHECK(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_IO));
  g_clear_error(&err);
  AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &err);
  AD_CHECK(db != NULL);
  if (db) {
    AD_CHECK(ad_patient_count(db, NULL) == 3);
    GPtrArray *r = ad_patient_search(db, "jose munoz", AD_PATIENT_SORT_NAME, FALSE, 0, NULL);
    AD_CHECK(r && r->len == 1);
    if (r && r->len == 1) {
      GPtrArray *ss = ad_session_list(db, ((AdPatient *)r->pdata[0])->id, NULL);
      AD_CHECK(ss && ss->len == 1);
      g_ptr_array_unref(ss);
    }
    g_ptr_array_unref(r);
    check_demo_recordings(db);
    ad_db_close(db);
  }
  struct stat sb;
  AD_CHECK(stat(path, &sb) == 0 && (sb.st_mode & 0777) == 0600);
  g_clear_error(&err);
  g_free(path);
}

/* The audit log says which columns an edit changed — for sessions as for
 * patients — and an edit that changes nothing writes no entry. */
static void test_audit_of_edits(void)
{
  AdDb *db = fresh_db("audit-edits.db");
  if (!db)
    return;
  AdPatient *p = db_test_patient("Audit Edits");
  gint64 pid = ad_patient_add(db, p, NULL);
  AdSession *s = ad_session_new();
  s->patient_id = pid;
  s->date = g_strdup("2024-04-04");
  s->goal = g_strdup("reach");
  gint64 sid = ad_session_add(db, s, NULL);
  AD_CHECK(pid > 0 && sid > 0);
  g_free(s->goal);
  s->goal = g_strdup("reach further");
  s->notes = g_strdup("new note");
  AD_CHECK(ad_session_update(db, s, NULL));
  AD_CHECK(ad_session_update(db, s, NULL)); /* nothing changes */
  p->mass_kg = 76.0;
  AD_CHECK(ad_patient_update(db, p, NULL));
  AD_CHECK(ad_patient_update(db, p, NULL)); /* nothing changes */
  GPtrArray *se = ad_audit_list(db, "session", sid, 0, NULL);
  AD_CHECK_MSG(se && se->len == 2, "%u session entries", se ? se->len : 0);
  if (se && se->len == 2) {
    AdAuditEntry *e = se->pdata[0]; /* newest first */
    AD_CHECK(strcmp(e->action, "update") == 0);
    AD_CHECK_MSG(g_strcmp0(e->detail, "goal,notes") == 0, "detail '%s'", e->detail);
  }
  GPtrArray *pe = ad_audit_list(db, "patient", pid, 0, NULL);
  AD_CHECK(pe && pe->len == 2 && g_strcmp0(((AdAuditEntry *)pe->pdata[0])->detail, "mass_kg") == 0);
  if (se)
    g_ptr_array_unref(se);
  if (pe)
    g_ptr_array_unref(pe);
  ad_session_free(s);
  ad_patient_free(p);
  ad_db_close(db);
}

int main(void)
{
  AD_TEST_RUN(test_round_trip);
  AD_TEST_RUN(test_validation);
  AD_TEST_RUN(test_fold);
  AD_TEST_RUN(test_search_and_sort);
  AD_TEST_RUN(test_delete_cascade);
  AD_TEST_RUN(test_demo);
  AD_TEST_RUN(test_audit_of_edits);
  db_test_cleanup();
  return ad_test_finish();
}
