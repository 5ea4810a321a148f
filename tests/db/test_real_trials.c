/* test_real_trials.c — real marker trials in the application (issue 10,
 * schema v9): the trial's angle zero and shoulder-centre method stored and
 * refused by the CHECKs; a v8 file migrated with its data (settings,
 * protocols, analyses) and the markers' analysis roles derived; the stored
 * protocol as the analysis's (roles, errors); and the window's Analyse
 * against `armdyn-cli analyse` on the same markers (the trial's markers
 * written as TRC files, the protocol as a protocol file): with
 * --neutral static, and with a 4-marker upper-arm cluster digitised in the
 * store (a 4th marker projected into both cameras, UA1 hidden for 24
 * frames). The truth of the last is the CLI, run as a program, and the
 * gap: 3 markers lose the frames (stored as a gap of UA1), 4 keep them.
 */
#include "db-test.h"
#include "demo_store.h"
#include "ad-db-private.h"

#include "armdyn/dlt.h"

#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>

static void fold_stub(sqlite3_context *ctx, int argc, sqlite3_value **argv)
{
  sqlite3_result_value(ctx, argv[0]);
}

static sqlite3 *raw_open(const char *path)
{
  sqlite3 *c = NULL;
  AD_CHECK(sqlite3_open(path, &c) == SQLITE_OK);
  sqlite3_create_function(c, "ad_fold", 1, SQLITE_UTF8, NULL, fold_stub, NULL, NULL);
  return c;
}

static void test_migration_from_v8(void)
{
  gchar *path = db_test_path("v8.db");
  sqlite3 *c = raw_open(path);
  for (int v = 1; v <= 8; v++)
    for (const char *const *sql = ad_db_schema_step(v); *sql; sql++)
      AD_CHECK(sqlite3_exec(c, *sql, NULL, NULL, NULL) == SQLITE_OK);
  gchar *sql = g_strdup_printf(
      "PRAGMA application_id = %d; PRAGMA user_version = 8;"
      "INSERT INTO patients (id, name, search_key, birth_date, sex, mass_kg, height_m, consent,"
      " created_at, updated_at) VALUES (1, 'A', 'a', '1950-01-01', 'F', 55, 1.6, 0, 'x', 'x');"
      "INSERT INTO sessions (id, patient_id, session_date, created_at, updated_at)"
      " VALUES (2, 1, '2020-02-02', 'x', 'x');"
      "INSERT INTO marker_protocols (id, name) VALUES (5, 'clusters');"
      "INSERT INTO protocol_markers (protocol_id, marker_index, label, segment, role) VALUES"
      " (5, 0, 'A1', 'arm', 'dynamic'), (5, 1, 'A2', 'arm', 'dynamic'),"
      " (5, 2, 'A3', 'arm', 'dynamic'), (5, 3, 'A4', 'arm', 'dynamic'),"
      " (5, 4, 'LAT', 'arm', 'static'), (5, 5, 'MED', 'arm', 'static'),"
      " (5, 6, 'X', 'arm', 'static'), (5, 7, 'AC', 'trunk', 'static');"
      "INSERT INTO trials (id, session_id, kind, protocol_id, frame_rate_hz, frame_count,"
      " created_at) VALUES (3, 2, 'dynamic', 5, 60, 1, 'x');"
      "INSERT INTO trial_settings (trial_id, hand_mass_kg, shoulder, lab_up) VALUES"
      " (3, 2.5, 'fixed', '+y');"
      "INSERT INTO analyses (id, trial_id, parameters, engine_version, created_at)"
      " VALUES (9, 3, '--mass=55', 'armdyn 0', 'x');",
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
    AD_CHECK(ad_trial_settings_get(db, 3, &s, NULL));
    AD_CHECK(s.hand_mass_kg == 2.5 && s.shoulder == AD_SHOULDER_FIXED && s.axes.up == AD_AXIS_PY);
    AD_CHECK(s.neutral == AD_NEUTRAL_ANATOMICAL && s.shoulder_centre == AD_TRIAL_CENTRE_PROTOCOL);
    ad_trial_settings_clear(&s);
    AdAnalysisRecord *r = ad_analysis_get(db, 9, NULL);
    AD_CHECK(r && g_strcmp0(r->parameters, "--mass=55") == 0);
    ad_analysis_record_free(r);
    GArray *ex = ad_analysis_exclusions_get(db, 9, NULL);
    AD_CHECK(ex && ex->len == 0);
    if (ex)
      g_array_unref(ex);
    AdMarkerProtocol *p = ad_marker_protocol_get(db, 5, NULL);
    AD_CHECK(p && p->markers->len == 8 && p->shoulder_method == AD_SHOULDER_CENTRE_ACROMION);
    static const char *const want[8] = {"arm_1", "arm_2", "arm_3", "arm_4", "elbow_lateral",
                                        "elbow_medial", NULL, "shoulder_centre"};
    for (guint i = 0; p && i < 8; i++)
      AD_CHECK_MSG(g_strcmp0(g_array_index(p->markers, AdProtocolMarker, i).analysis_role,
                             want[i]) == 0, "marker %u", i);
    ad_marker_protocol_free(p);
    /* the default protocol's 16 markers have the roles of protocol.h */
    p = ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, NULL);
    AdProtocol def = ad_protocol_default();
    for (guint i = 0; p && i < p->markers->len; i++) {
      const AdProtocolMarker *m = &g_array_index(p->markers, AdProtocolMarker, i);
      int q = 0;
      while (q < AD_MK_N_ROLES && strcmp(def.name[q], m->label) != 0)
        q++;
      AD_CHECK_MSG(q < AD_MK_N_ROLES &&
                   g_strcmp0(m->analysis_role, ad_protocol_role_name((AdMarkerRole)q)) == 0,
                   "%s: %s", m->label, m->analysis_role ? m->analysis_role : "(null)");
    }
    ad_marker_protocol_free(p);
    ad_db_close(db);
  }
  /* the v9 CHECKs */
  c = raw_open(path);
  const char *refused[] = {
      "UPDATE trial_settings SET neutral = 'zero' WHERE trial_id = 3",
      "UPDATE trial_settings SET shoulder_centre = 'regression' WHERE trial_id = 3",
      "UPDATE marker_protocols SET shoulder_method = 'lab' WHERE id = 5",
      "UPDATE protocol_markers SET analysis_role = '' WHERE protocol_id = 5",
      "INSERT INTO analysis_exclusions (analysis_id, stretch, first_frame, last_frame, t_first_s,"
      " t_last_s, cause) VALUES (9, 0, 0, 1, 0, 1, 'bad luck')",
      "INSERT INTO analysis_exclusions (analysis_id, stretch, first_frame, last_frame, t_first_s,"
      " t_last_s, cause) VALUES (9, 0, 5, 1, 0, 1, 'gap')"};
  for (size_t k = 0; k < G_N_ELEMENTS(refused); k++)
    AD_CHECK_MSG(sqlite3_exec(c, refused[k], NULL, NULL, NULL) == SQLITE_CONSTRAINT, "%s",
                 refused[k]);
  sqlite3_close(c);
  g_free(path);
}

/* The stored protocol as the analysis's: roles given, derived, shared
 * (one static and one dynamic) and refused. */
static void test_protocol_roles(void)
{
  AdMarkerProtocol *p = ad_marker_protocol_new("clusters");
  const char *labels[] = {"S", "L", "M", "R", "U", "P2", "P5", "A1", "A2", "A3", "A4",
                          "F1", "F2", "F3", "H1", "H2", "C7", "T8", "IJ", "PX"};
  AdSegment seg[] = {AD_SEGMENT_TRUNK, AD_SEGMENT_ARM, AD_SEGMENT_ARM, AD_SEGMENT_FOREARM,
                     AD_SEGMENT_FOREARM, AD_SEGMENT_HAND, AD_SEGMENT_HAND, AD_SEGMENT_ARM,
                     AD_SEGMENT_ARM, AD_SEGMENT_ARM, AD_SEGMENT_ARM, AD_SEGMENT_FOREARM,
                     AD_SEGMENT_FOREARM, AD_SEGMENT_FOREARM, AD_SEGMENT_HAND, AD_SEGMENT_HAND,
                     AD_SEGMENT_TRUNK, AD_SEGMENT_TRUNK, AD_SEGMENT_TRUNK, AD_SEGMENT_TRUNK};
  for (int i = 0; i < 20; i++)
    ad_marker_protocol_add_marker(p, i, labels[i], seg[i], i >= 7);
  /* P2 is both hand_radial and hand_3; the thorax by name */
  g_array_index(p->markers, AdProtocolMarker, 5).dynamic = TRUE;
  g_array_index(p->markers, AdProtocolMarker, 5).analysis_role = g_strdup("hand_radial hand_3");
  g_array_index(p->markers, AdProtocolMarker, 6).analysis_role = g_strdup("hand_ulnar");
  const char *thx[] = {"thorax_c7", "thorax_t8", "thorax_ij", "thorax_px"};
  for (int k = 0; k < 4; k++)
    g_array_index(p->markers, AdProtocolMarker, 16 + k).analysis_role = g_strdup(thx[k]);
  p->shoulder_method = AD_SHOULDER_CENTRE_SCORE;
  AdProtocol q;
  GError *err = NULL;
  AD_CHECK_MSG(ad_marker_protocol_to_analysis(p, &q, &err), "%s", err ? err->message : "");
  g_clear_error(&err);
  AD_CHECK(strcmp(q.name[AD_MK_SHOULDER], "S") == 0 && strcmp(q.name[AD_MK_ELBOW_MED], "M") == 0);
  AD_CHECK(strcmp(q.name[AD_MK_HAND_RAD], "P2") == 0 && strcmp(q.name[AD_MK_HAND_ULN], "P5") == 0);
  AD_CHECK(ad_protocol_n_markers(&q, 0) == 4 && strcmp(ad_protocol_marker(&q, 0, 3), "A4") == 0);
  AD_CHECK(ad_protocol_n_markers(&q, 1) == 3 && ad_protocol_n_markers(&q, 2) == 3);
  AD_CHECK(strcmp(ad_protocol_marker(&q, 2, 2), "P2") == 0);
  AD_CHECK(q.have_thorax && strcmp(q.thorax[AD_THX_PX], "PX") == 0);
  AD_CHECK(q.shoulder_method == AD_SHOULDER_CENTRE_SCORE);
  /* refused: a role twice, an unknown role, a missing landmark */
  g_free(g_array_index(p->markers, AdProtocolMarker, 17).analysis_role);
  g_array_index(p->markers, AdProtocolMarker, 17).analysis_role = g_strdup("thorax_c7");
  AD_CHECK(!ad_marker_protocol_to_analysis(p, &q, &err));
  AD_CHECK_MSG(err && strstr(err->message, "clusters") && strstr(err->message, "thorax_c7"), "%s",
               err ? err->message : "");
  g_clear_error(&err);
  g_free(g_array_index(p->markers, AdProtocolMarker, 17).analysis_role);
  g_array_index(p->markers, AdProtocolMarker, 17).analysis_role = g_strdup("thorax_t9");
  AD_CHECK(!ad_marker_protocol_to_analysis(p, &q, &err));
  AD_CHECK_MSG(err && strstr(err->message, "thorax_t9"), "%s", err ? err->message : "");
  g_clear_error(&err);
  ad_marker_protocol_free(p);
  p = ad_marker_protocol_new("no elbow");
  for (int i = 0; i < 20; i++)
    if (i != 2)
      ad_marker_protocol_add_marker(p, i, labels[i], seg[i], i >= 7 && i < 16);
  AD_CHECK(!ad_marker_protocol_to_analysis(p, &q, &err));
  AD_CHECK_MSG(err && strstr(err->message, "elbow_medial"), "%s", err ? err->message : "");
  g_clear_error(&err);
  ad_marker_protocol_free(p);
}

/* A protocol file's protocol (the rows of data/protocols/clusters-thorax.csv)
 * stored and read back: the same roles, markers with two roles once. */
static void test_protocol_store(void)
{
  static const char *const rows[][2] = {
      {"shoulder_centre", "SHO"}, {"elbow_lateral", "ELL"}, {"elbow_medial", "ELM"},
      {"wrist_radial", "WRR"},    {"wrist_ulnar", "WRU"},   {"hand_radial", "MC2"},
      {"hand_ulnar", "MC5"},      {"arm_1", "UA1"},         {"arm_2", "UA2"},
      {"arm_3", "UA3"},           {"arm_4", "UA4"},         {"forearm_1", "FA1"},
      {"forearm_2", "FA2"},       {"forearm_3", "FA3"},     {"forearm_4", "FA4"},
      {"hand_1", "HA1"},          {"hand_2", "HA2"},        {"hand_3", "HA3"},
      {"hand_4", "MC2"},          {"hand_5", "MC5"},        {"thorax_c7", "C7"},
      {"thorax_t8", "T8"},        {"thorax_ij", "IJ"},      {"thorax_px", "PX"}};
  AdProtocolRow r[G_N_ELEMENTS(rows)];
  for (size_t i = 0; i < G_N_ELEMENTS(rows); i++)
    r[i] = (AdProtocolRow){rows[i][0], rows[i][1], (long)i + 2};
  AdProtocol p, q;
  AdError e;
  AD_CHECK(ad_protocol_from_rows(&p, r, G_N_ELEMENTS(rows), "clusters-thorax.csv", &e) == AD_OK);
  p.shoulder_method = AD_SHOULDER_CENTRE_SCORE;
  gchar *path = db_test_path("store-protocol.db");
  GError *err = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &err);
  g_free(path);
  AD_CHECK(db != NULL);
  if (!db)
    return;
  gint64 id = ad_marker_protocol_store(db, "clusters-thorax", &p, &err);
  AD_CHECK_MSG(id > 0, "%s", err ? err->message : "");
  g_clear_error(&err);
  AD_CHECK(ad_marker_protocol_store(db, "clusters-thorax", &p, NULL) == id); /* the same: reused */
  AdMarkerProtocol *mp = ad_marker_protocol_get(db, id, NULL);
  AD_CHECK(mp && mp->markers->len == 22); /* 24 roles, MC2 and MC5 twice */
  for (guint i = 0; mp && i < mp->markers->len; i++) {
    const AdProtocolMarker *m = &g_array_index(mp->markers, AdProtocolMarker, i);
    if (strcmp(m->label, "MC2") == 0)
      AD_CHECK(m->dynamic && g_strcmp0(m->analysis_role, "hand_radial hand_4") == 0 &&
               m->segment == AD_SEGMENT_HAND);
    if (strcmp(m->label, "C7") == 0 || strcmp(m->label, "UA4") == 0)
      AD_CHECK(m->dynamic);
    if (strcmp(m->label, "ELL") == 0)
      AD_CHECK(!m->dynamic && m->segment == AD_SEGMENT_ARM);
  }
  memset(&q, 0x5a, sizeof q);
  AD_CHECK(mp && ad_marker_protocol_to_analysis(mp, &q, NULL));
  AD_CHECK_MSG(memcmp(&p, &q, sizeof p) == 0, "the stored protocol differs from the file's");
  ad_marker_protocol_free(mp);
  /* another protocol under that name is refused */
  AdProtocol other = p;
  other.shoulder_method = AD_SHOULDER_CENTRE_ACROMION;
  AD_CHECK(ad_marker_protocol_store(db, "clusters-thorax", &other, &err) == 0);
  AD_CHECK(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_INVALID));
  g_clear_error(&err);
  /* a trial on it */
  gint64 tid = db_test_dynamic_trial(db, "Protocol Person", 0);
  AD_CHECK(tid > 0);
  AD_CHECK(ad_trial_set_protocol(db, tid, id, NULL));
  AdTrial *t = ad_trial_get(db, tid, NULL);
  AD_CHECK(t && t->protocol_id == id);
  ad_trial_free(t);
  AD_CHECK(!ad_trial_set_protocol(db, tid, id + 50, &err));
  AD_CHECK(g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND));
  g_clear_error(&err);
  ad_db_close(db);
}

/* ---- the window against the CLI ---------------------------------------- */

static const AdSeries *series(const AdAnalysisRecord *r, const char *name)
{
  for (guint i = 0; i < r->series->len; i++)
    if (strcmp(((AdSeries *)r->series->pdata[i])->name, name) == 0)
      return r->series->pdata[i];
  return NULL;
}

/* A CSV written by the CLI: header and rows of cells. */
typedef struct {
  gchar **head;
  GPtrArray *rows; /* of gchar** */
} Csv;

static gboolean csv_load(Csv *c, const char *path)
{
  gchar *text = NULL;
  c->head = NULL;
  c->rows = g_ptr_array_new_with_free_func((GDestroyNotify)g_strfreev);
  if (!g_file_get_contents(path, &text, NULL, NULL))
    return FALSE;
  gchar **lines = g_strsplit(text, "\n", -1);
  g_free(text);
  for (int i = 0; lines[i]; i++) {
    if (!*lines[i])
      continue;
    gchar **cells = g_strsplit(lines[i], ",", -1);
    if (!c->head)
      c->head = cells;
    else
      g_ptr_array_add(c->rows, cells);
  }
  g_strfreev(lines);
  return c->head != NULL;
}

static void csv_clear(Csv *c)
{
  g_strfreev(c->head);
  g_ptr_array_unref(c->rows);
}

static int csv_col(const Csv *c, const char *name)
{
  for (int i = 0; c->head && c->head[i]; i++)
    if (strcmp(c->head[i], name) == 0)
      return i;
  return -1;
}

/* Worst |store − CLI| over the columns (scale: the store's unit to the
 * CLI's), the frames where either is missing counted in *n_mismatch. */
static double compare(const AdAnalysisRecord *r, const Csv *c, const char *const *names,
                      const char *const *cols, int n, double scale, int *n_mismatch,
                      int *n_compared)
{
  double worst = 0.0;
  for (int j = 0; j < n; j++) {
    const AdSeries *s = series(r, names[j]);
    int col = csv_col(c, cols[j]);
    AD_CHECK_MSG(s && col >= 0, "%s / %s", names[j], cols[j]);
    if (!s || col < 0)
      continue;
    AD_CHECK_MSG(s->n_samples == c->rows->len, "%s: %zu samples, %u rows", names[j],
                 (size_t)s->n_samples, c->rows->len);
    for (guint i = 0; i < c->rows->len && i < s->n_samples; i++) {
      gchar **cells = c->rows->pdata[i];
      const char *cell = (int)g_strv_length(cells) > col ? cells[col] : "";
      gboolean have_cli = *cell != '\0', have_db = isfinite(s->samples[i]);
      if (have_cli != have_db) {
        (*n_mismatch)++;
        continue;
      }
      if (have_cli) {
        worst = fmax(worst, fabs(s->samples[i] * scale - g_ascii_strtod(cell, NULL)));
        (*n_compared)++;
      }
    }
  }
  return worst;
}

static const char *const torques[7] = {"T10x1", "T10y1", "T10z1", "T12y1",
                                       "T21x2", "T32y2", "T32z2"};
static const char *const angles[7] = {"shoulder_flexion", "shoulder_abduction",
                                      "shoulder_rotation", "elbow_flexion", "pronation",
                                      "wrist_flexion", "wrist_deviation"};
static const char *const angle_cols[7] = {
    "shoulder_flexion_deg", "shoulder_abduction_deg", "shoulder_rotation_deg",
    "elbow_flexion_deg",    "pronation_deg",          "wrist_flexion_deg",
    "wrist_radial_deviation_deg"};

/* The trial's protocol as a CLI protocol file (role,marker). */
static gchar *write_protocol(AdDb *db, gint64 protocol_id, int shoulder_method, const char *name)
{
  AdProtocol q;
  AD_CHECK(ad_marker_protocol_analysis_by_id(db, protocol_id, &q, NULL));
  GString *g = g_string_new("role,marker\n");
  for (int r = 0; r < AD_MK_N_ROLES; r++)
    g_string_append_printf(g, "%s,%s\n", ad_protocol_role_name((AdMarkerRole)r), q.name[r]);
  static const char *const seg[3] = {"arm", "forearm", "hand"};
  for (int s = 0; s < 3; s++)
    for (int k = 3; k < ad_protocol_n_markers(&q, s); k++)
      g_string_append_printf(g, "%s_%d,%s\n", seg[s], k + 1, ad_protocol_marker(&q, s, k));
  g_string_append_printf(g, "shoulder_method,%s\n",
                         shoulder_method == AD_SHOULDER_CENTRE_SCORE ? "score" : "acromion");
  gchar *path = db_test_path(name);
  AD_CHECK(g_file_set_contents(path, g->str, -1, NULL));
  g_string_free(g, TRUE);
  return path;
}

static gchar *write_trc(AdDb *db, gint64 trial_id, const char *name)
{
  AdTrial *t = ad_trial_get(db, trial_id, NULL);
  AdCalib calib;
  gboolean have = FALSE;
  AdTrc *trc = t ? ad_trial_markers_3d(db, t, &calib, &have, NULL, NULL) : NULL;
  AD_CHECK(trc != NULL);
  gchar *path = db_test_path(name);
  AdError err;
  AD_CHECK(trc && ad_trc_write(path, trc, "m", &err) == AD_OK);
  ad_trc_free(trc);
  ad_trial_free(t);
  return path;
}

/* Runs `armdyn-cli analyse` on the trials' markers as the window's Analyse
 * would (patient mass/height/sex, right side) plus `extra` options;
 * the torque CSV loaded into c. */
static gboolean run_cli(AdDb *db, gint64 st_id, gint64 dy_id, const AdAnalysisOptions *o,
                        const char *protocol, const char *const *extra, Csv *c)
{
  const char *cli = g_getenv("ARMDYN_CLI");
  AD_CHECK_MSG(cli != NULL, "ARMDYN_CLI is not set");
  if (!cli)
    return FALSE;
  g_autofree gchar *st = write_trc(db, st_id, "static.trc");
  g_autofree gchar *dy = write_trc(db, dy_id, "dynamic.trc");
  g_autofree gchar *out = db_test_path("torques.csv");
  g_autofree gchar *mass = g_strdup_printf("%.17g", o->mass_kg);
  g_autofree gchar *height = g_strdup_printf("%.17g", o->height_m);
  GPtrArray *argv = g_ptr_array_new();
  const char *base[] = {cli, "analyse", "--markers", dy, "--static", st, "--mass", mass,
                        "--height", height, "--sex", o->sex == AD_SEX_FEMALE ? "female" : "male",
                        "--side", o->side == AD_SIDE_LEFT ? "left" : "right", "--protocol",
                        protocol, "--out", out};
  for (size_t i = 0; i < G_N_ELEMENTS(base); i++)
    g_ptr_array_add(argv, (gpointer)base[i]);
  for (int i = 0; extra && extra[i]; i++)
    g_ptr_array_add(argv, (gpointer)extra[i]);
  g_ptr_array_add(argv, NULL);
  gchar *sout = NULL, *serr = NULL;
  int status = -1;
  gboolean ok = g_spawn_sync(NULL, (gchar **)argv->pdata, NULL, G_SPAWN_DEFAULT, NULL, NULL,
                             &sout, &serr, &status, NULL) &&
                g_spawn_check_wait_status(status, NULL);
  AD_CHECK_MSG(ok, "armdyn-cli analyse failed: %s", serr ? serr : "");
  g_free(sout);
  g_free(serr);
  g_ptr_array_unref(argv);
  return ok && csv_load(c, out);
}

static AdAnalysisRecord *analyse(AdDb *db, gint64 st_id, gint64 dy_id, const AdAnalysisOptions *o,
                                 gint64 *id_out)
{
  GError *err = NULL;
  gint64 id = ad_trial_analyse(db, dy_id, st_id, o, "", NULL, NULL, &err);
  AD_CHECK_MSG(id > 0, "%s", err ? err->message : "");
  g_clear_error(&err);
  if (id_out)
    *id_out = id;
  return id > 0 ? ad_analysis_get(db, id, NULL) : NULL;
}

/* Store and CLI agree: the same frames analysed, torques within 1e-5 N·m
 * and angles within 0.001° (the CLI reads the markers from TRC files at
 * nanometre resolution and times to the microsecond; that rounding, through
 * the GCV smoothing, is all that differs). */
static void check_equal(const AdAnalysisRecord *r, const Csv *c, const char *what)
{
  int mismatch = 0, n = 0;
  double dt = compare(r, c, torques, torques, 7, 1.0, &mismatch, &n);
  double da = compare(r, c, angles, angle_cols, 7, 180.0 / G_PI, &mismatch, &n);
  printf("  %s: %d values, worst torque difference %.2g N·m, angle %.2g°, %d frames differ\n",
         what, n, dt, da, mismatch);
  AD_CHECK_MSG(n > 1000 && mismatch == 0 && dt < 1e-5 && da < 1e-3,
               "%s: %d values, %d mismatches, torque %g, angle %g", what, n, mismatch, dt, da);
}

static AdDb *demo(gint64 *st_id, gint64 *dy_id, AdAnalysisOptions *o)
{
  gchar *path = db_test_path("demo.db");
  GError *err = NULL;
  AD_CHECK_MSG(ad_test_demo_store(path, &err), "%s", err ? err->message : "");
  g_clear_error(&err);
  AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &err);
  g_free(path);
  AD_CHECK(db != NULL);
  if (!db)
    return NULL;
  db_test_demo_trials(db, st_id, dy_id);
  AD_CHECK(*st_id && *dy_id);
  AdTrial *t = ad_trial_get(db, *dy_id, NULL);
  AdSession *s = t ? ad_session_get(db, t->session_id, NULL) : NULL;
  AdPatient *p = s ? ad_patient_get(db, s->patient_id, NULL) : NULL;
  AD_CHECK(p != NULL);
  *o = ad_analysis_default_options();
  if (p) {
    o->mass_kg = p->mass_kg;
    o->height_m = p->height_m;
    o->sex = p->sex;
  }
  ad_patient_free(p);
  ad_session_free(s);
  ad_trial_free(t);
  return db;
}

static void test_window_equals_cli_neutral(AdDb *db, gint64 st_id, gint64 dy_id,
                                           const AdAnalysisOptions *o)
{
  AdTrialSettings s;
  ad_trial_settings_init(&s);
  s.neutral = AD_NEUTRAL_STATIC;
  s.shoulder_centre = AD_TRIAL_CENTRE_ACROMION;
  AD_CHECK(ad_trial_settings_set(db, dy_id, &s, NULL));
  AdAnalysisRecord *r = analyse(db, st_id, dy_id, o, NULL);
  AD_CHECK(r && strstr(r->parameters, "--neutral=static\n") &&
           strstr(r->parameters, "shoulder-centre=acromion\n"));
  g_autofree gchar *proto = write_protocol(db, 0, AD_SHOULDER_CENTRE_ACROMION, "default.csv");
  const char *extra[] = {"--neutral", "static", NULL};
  Csv c;
  if (r && run_cli(db, st_id, dy_id, o, proto, extra, &c)) {
    check_equal(r, &c, "neutral static");
    csv_clear(&c);
  }
  ad_analysis_record_free(r);
  /* SCoRE (the glenohumeral centre from the dynamic trial) instead of the
   * protocol's acromion: the CLI with shoulder_method score in its file */
  s.shoulder_centre = AD_TRIAL_CENTRE_SCORE;
  AD_CHECK(ad_trial_settings_set(db, dy_id, &s, NULL));
  r = analyse(db, st_id, dy_id, o, NULL);
  AD_CHECK(r && strstr(r->parameters, "shoulder-centre=score\n"));
  g_autofree gchar *score = write_protocol(db, 0, AD_SHOULDER_CENTRE_SCORE, "score.csv");
  if (r && run_cli(db, st_id, dy_id, o, score, extra, &c)) {
    check_equal(r, &c, "neutral static, SCoRE");
    csv_clear(&c);
  }
  ad_analysis_record_free(r);
  ad_trial_settings_clear(&s);
  AD_CHECK(ad_trial_settings_set(db, dy_id, &s, NULL)); /* defaults again */
}

/* A protocol like the default plus UA4 (arm_4), points of UA4 in both
 * cameras at a fixed place on the upper arm, UA1 hidden for 24 frames. */
enum { GAP_FIRST = 100, GAP_LAST = 123 };

static gint64 add_cluster_protocol(AdDb *db)
{
  AdMarkerProtocol *def = ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, NULL);
  AdMarkerProtocol *p = ad_marker_protocol_new("arm cluster of 4");
  for (guint i = 0; def && i < def->markers->len; i++) {
    const AdProtocolMarker *m = &g_array_index(def->markers, AdProtocolMarker, i);
    ad_marker_protocol_add_marker(p, m->index, m->label, m->segment, m->dynamic);
    ad_marker_protocol_set_role(p, m->analysis_role);
  }
  ad_marker_protocol_add_marker(p, 16, "UA4", AD_SEGMENT_ARM, TRUE);
  ad_marker_protocol_set_role(p, "arm_4");
  GError *err = NULL;
  gint64 id = ad_marker_protocol_add(db, p, &err);
  AD_CHECK_MSG(id > 0, "%s", err ? err->message : "");
  g_clear_error(&err);
  ad_marker_protocol_free(p);
  ad_marker_protocol_free(def);
  return id;
}

/* UA4 = UA1 + 0.6 (UA2 − UA1) + 0.04 m along the normal of UA1–UA3 (a
 * place on the arm: its local coordinates fixed), projected by each
 * camera's DLT. */
static void ua4_points(AdDb *db, gint64 trial_id, const AdCalib *calib, GArray *out[2])
{
  out[0] = g_array_new(FALSE, FALSE, sizeof(AdPoint));
  out[1] = g_array_new(FALSE, FALSE, sizeof(AdPoint));
  AdTrial *t = ad_trial_get(db, trial_id, NULL);
  AdCalib k;
  gboolean have = FALSE;
  AdTrc *trc = t ? ad_trial_markers_3d(db, t, &k, &have, NULL, NULL) : NULL;
  AD_CHECK(trc != NULL);
  if (!trc) {
    ad_trial_free(t);
    return;
  }
  int j1 = ad_trc_find(trc, "UA1"), j2 = ad_trc_find(trc, "UA2"), j3 = ad_trc_find(trc, "UA3");
  AD_CHECK(j1 >= 0 && j2 >= 0 && j3 >= 0);
  size_t i1 = (size_t)MAX(j1, 0), i2 = (size_t)MAX(j2, 0), i3 = (size_t)MAX(j3, 0);
  size_t nf = trc->n_frames;
  for (int c = 0; c < 2; c++) {
    GArray *pts = out[c];
    for (size_t f = 0; f < nf; f++) {
      AdVec3 a = ad_trc_point(trc, f, i1), b = ad_trc_point(trc, f, i2);
      AdVec3 d = ad_trc_point(trc, f, i3);
      AdVec3 n = ad_v3_cross(ad_v3_sub(b, a), ad_v3_sub(d, a));
      double len = ad_v3_norm(n);
      if (!(len > 0))
        continue;
      AdVec3 x = ad_v3_add(ad_v3_add(a, ad_v3_scale(ad_v3_sub(b, a), 0.6)),
                           ad_v3_scale(n, 0.04 / len));
      double u = NAN, v = NAN;
      if (ad_dlt_project(&calib->cameras[c], x, &u, &v) != 0)
        continue;
      AdPoint p = {16, (int)f, u, v, AD_POINT_TRACKED, FALSE, FALSE};
      g_array_append_val(pts, p);
    }
    AD_CHECK(pts->len > 0);
  }
  ad_trc_free(trc);
  ad_trial_free(t);
}

static void test_four_marker_cluster(AdDb *db, gint64 st_id, gint64 dy_id,
                                     const AdAnalysisOptions *o)
{
  AdTrial *t = ad_trial_get(db, dy_id, NULL);
  AdCalib calib;
  AD_CHECK(t && ad_session_load_calib(db, t->session_id, &calib, NULL));
  GPtrArray *cams = t ? ad_camera_list(db, t->session_id, NULL) : NULL;
  AD_CHECK(cams && cams->len >= 2);
  if (!t || !cams || cams->len < 2) {
    ad_trial_free(t);
    return;
  }
  gint64 cam_id[2] = {((AdCamera *)cams->pdata[0])->id, ((AdCamera *)cams->pdata[1])->id};
  gint64 pid = add_cluster_protocol(db);
  GArray *ua4[2][2]; /* static, dynamic × camera: computed before UA1's gap */
  ua4_points(db, st_id, &calib, ua4[0]);
  ua4_points(db, dy_id, &calib, ua4[1]);
  /* UA1 hidden in frames GAP_FIRST…GAP_LAST of both cameras */
  for (int c = 0; c < 2; c++) {
    AdPoint hid[GAP_LAST - GAP_FIRST + 1];
    for (int f = GAP_FIRST; f <= GAP_LAST; f++)
      hid[f - GAP_FIRST] = (AdPoint){0, f, NAN, NAN, AD_POINT_MANUAL, TRUE, FALSE};
    AD_CHECK(ad_points_set_many(db, dy_id, cam_id[c], hid, G_N_ELEMENTS(hid), NULL));
  }
  /* 3 markers (the default protocol), the default kinematics (rts): each
   * frame fitted to the markers present while every segment keeps 2 of its
   * 3, so the gap is bridged (README, RTS smoother) */
  gint64 a3r = 0;
  AdAnalysisRecord *r3r = analyse(db, st_id, dy_id, o, &a3r);
  const AdSeries *t3r = r3r ? series(r3r, "T10y1") : NULL;
  AD_CHECK(t3r && t3r->n_samples > GAP_LAST && isfinite(t3r->samples[(GAP_FIRST + GAP_LAST) / 2]));
  /* The record says which kinematics ran, the options having left it to
   * the default (ad-analysis-record.c). */
  AD_CHECK_MSG(r3r && r3r->parameters && strstr(r3r->parameters, "--kinematics=rts\n"), "%s",
               r3r && r3r->parameters ? r3r->parameters : "(none)");
  if (r3r)
    ad_analysis_record_free(r3r);
  /* The consistent path: the gap's frames are excluded, and stored as a gap
   * of UA1 on the upper arm */
  AdAnalysisOptions oc = *o;
  oc.path = AD_KIN_CONSISTENT;
  gint64 a3 = 0;
  AdAnalysisRecord *r3 = analyse(db, st_id, dy_id, &oc, &a3);
  GArray *ex = ad_analysis_exclusions_get(db, a3, NULL);
  const AdStoredExclusion *gap = NULL;
  for (guint i = 0; ex && i < ex->len; i++) {
    const AdStoredExclusion *e = &g_array_index(ex, AdStoredExclusion, i);
    if (e->first_frame <= GAP_FIRST && e->last_frame >= GAP_LAST)
      gap = e;
  }
  AD_CHECK_MSG(gap && g_strcmp0(gap->cause, "gap") == 0 && g_strcmp0(gap->segment, "arm") == 0 &&
               g_strcmp0(gap->missing_markers, "UA1") == 0 && gap->min_seen == 2 &&
               gap->n_markers == 3, "%u stretches", ex ? ex->len : 0);
  if (gap) {
    gchar *words = ad_stored_exclusion_describe(gap);
    AD_CHECK_MSG(strstr(words, "upper arm: UA1 missing (2 of 3 markers seen)"), "%s", words);
    g_free(words);
  }
  AD_CHECK(r3 && r3->parameters && strstr(r3->parameters, "--kinematics=consistent\n") &&
           !strstr(r3->parameters, "--kinematics=rts"));
  const AdSeries *t3 = r3 ? series(r3, "T10y1") : NULL;
  AD_CHECK(t3 && t3->n_samples > GAP_LAST && isnan(t3->samples[(GAP_FIRST + GAP_LAST) / 2]));
  if (ex)
    g_array_unref(ex);
  /* 4 markers: UA4 in both trials, the trials on the cluster protocol */
  for (int k = 0; k < 2; k++)
    for (int c = 0; c < 2; c++) {
      AD_CHECK(ad_points_set_many(db, k ? dy_id : st_id, cam_id[c],
                                  (AdPoint *)(void *)ua4[k][c]->data, ua4[k][c]->len, NULL));
      g_array_unref(ua4[k][c]);
    }
  gchar *sql = g_strdup_printf("UPDATE trials SET protocol_id = %lld WHERE id IN (%lld, %lld)",
                               (long long)pid, (long long)st_id, (long long)dy_id);
  AD_CHECK(sqlite3_exec(db->conn, sql, NULL, NULL, NULL) == SQLITE_OK);
  g_free(sql);
  gint64 a4 = 0;
  AdAnalysisRecord *r4 = analyse(db, st_id, dy_id, o, &a4);
  const AdSeries *t4 = r4 ? series(r4, "T10y1") : NULL;
  int kept = 0;
  for (int f = GAP_FIRST; t4 && f <= GAP_LAST; f++)
    kept += isfinite(t4->samples[f]);
  AD_CHECK_MSG(kept == GAP_LAST - GAP_FIRST + 1, "%d of %d gap frames analysed with 4 markers",
               kept, GAP_LAST - GAP_FIRST + 1);
  printf("  4-marker cluster: %d of %d frames of UA1's gap analysed (3 markers: 0)\n", kept,
         GAP_LAST - GAP_FIRST + 1);
  ex = ad_analysis_exclusions_get(db, a4, NULL);
  for (guint i = 0; ex && i < ex->len; i++) {
    const AdStoredExclusion *e = &g_array_index(ex, AdStoredExclusion, i);
    gchar *w = ad_stored_exclusion_describe(e);
    AD_CHECK_MSG(!(e->first_frame <= GAP_LAST && e->last_frame >= GAP_FIRST), "%lld–%lld: %s",
                 (long long)e->first_frame, (long long)e->last_frame, w);
    g_free(w);
  }
  if (ex)
    g_array_unref(ex);
  g_autofree gchar *proto = write_protocol(db, pid, AD_SHOULDER_CENTRE_ACROMION, "cluster.csv");
  Csv c;
  if (r4 && run_cli(db, st_id, dy_id, o, proto, NULL, &c)) {
    check_equal(r4, &c, "4-marker cluster");
    csv_clear(&c);
  }
  ad_analysis_record_free(r3);
  ad_analysis_record_free(r4);
  g_ptr_array_unref(cams);
  ad_trial_free(t);
}

static void test_window_against_cli(void)
{
  gint64 st_id = 0, dy_id = 0;
  AdAnalysisOptions o;
  AdDb *db = demo(&st_id, &dy_id, &o);
  if (!db)
    return;
  test_window_equals_cli_neutral(db, st_id, dy_id, &o);
  test_four_marker_cluster(db, st_id, dy_id, &o);
  ad_db_close(db);
}

int main(void)
{
  AD_TEST_RUN(test_migration_from_v8);
  AD_TEST_RUN(test_protocol_roles);
  AD_TEST_RUN(test_protocol_store);
  AD_TEST_RUN(test_window_against_cli);
  db_test_cleanup();
  return ad_test_finish();
}
