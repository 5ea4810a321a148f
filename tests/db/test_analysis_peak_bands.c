/* test_analysis_peak_bands.c — schema 11: the 95 % bands of an analysis'
 * scalars (issue 16; db/src/ad-analysis.c, ad-analysis-bands.c).
 *
 *  - migration: a file of version 10 holding an analysis with its peaks
 *    opens as the current version, the analysis as it was (its peaks, no
 *    band: a peak of an old store has none), and a new analysis stores
 *    bands beside it;
 *  - store and reload: every band comes back exactly (value, lo, hi,
 *    unit), a peak finds its own (the max of a positive peak, the min of a
 *    negative one, the workspace volume's), and a band whose nominal is
 *    another figure is not taken for the peak's;
 *  - refused: a band with lo > hi, a non-finite limit, or a name twice.
 * Figures by hand; no analysis is run (a few ms).
 */
#include "db-calib-test.h"

#include <math.h>

static void test_migration_from_v10(void)
{
  g_autofree gchar *path = db_test_path("v10.db");
  sqlite3 *c = db_test_raw_schema(path, 10);
  g_autofree gchar *rows = g_strdup_printf(
      "PRAGMA application_id = %d; PRAGMA user_version = 10; PRAGMA foreign_keys = ON;"
      "INSERT INTO patients (id, name, search_key, birth_date, sex, mass_kg, height_m, consent,"
      " created_at, updated_at) VALUES (7, 'Ada', 'ada\n', '1950-01-01', 'F', 55.5, 1.6, 0,"
      " '2020-01-01T00:00:00Z', '2020-01-01T00:00:00Z');"
      "INSERT INTO sessions (id, patient_id, session_date, created_at, updated_at)"
      " VALUES (3, 7, '2020-02-02', '2020-01-01T00:00:00Z', '2020-01-01T00:00:00Z');"
      "INSERT INTO trials (id, session_id, kind, frame_rate_hz, frame_count, created_at)"
      " VALUES (5, 3, 'dynamic', 60.0, 10, '2020-01-01T00:00:00Z');"
      "INSERT INTO analyses (id, trial_id, parameters, engine_version, created_at)"
      " VALUES (9, 5, 'uncertainty-samples=200\n', 'armdyn 0.9', '2020-01-01T00:00:00Z');"
      "INSERT INTO analysis_peaks VALUES (9, 'peak elbow_flexion_moment', 'N.m', 12.5, 1.0);"
      "INSERT INTO analysis_peaks VALUES (9, 'workspace volume', 'm3', 0.0021, NULL);",
      AD_DB_APPLICATION_ID);
  AD_CHECK_MSG(sqlite3_exec(c, rows, NULL, NULL, NULL) == SQLITE_OK, "%s", sqlite3_errmsg(c));
  sqlite3_close(c);
  GError *err = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_DEFAULT, &err);
  AD_CHECK_MSG(db != NULL, "from v10: %s", err ? err->message : "");
  g_clear_error(&err);
  if (!db)
    return;
  AD_CHECK(ad_db_get_schema_version(db) == 11);
  g_autoptr(AdAnalysisRecord) old = ad_analysis_get(db, 9, &err);
  AD_CHECK_MSG(old != NULL, "%s", err ? err->message : "");
  g_clear_error(&err);
  if (old) {
    AD_CHECK(old->peaks->len == 2 && old->bands && old->bands->len == 0);
    for (guint i = 0; i < old->peaks->len; i++)
      AD_CHECK(ad_analysis_record_peak_band(old, &g_array_index(old->peaks, AdPeak, i)) == NULL);
  }
  /* The new table takes a new analysis of the same trial. */
  g_autoptr(AdAnalysisRecord) r = ad_analysis_record_new();
  r->trial_id = 5;
  r->parameters = g_strdup("uncertainty-samples=200\n");
  r->engine_version = g_strdup("test");
  ad_analysis_record_add_peak(r, "peak elbow_flexion_moment", "N.m", 12.5, 1.0);
  ad_analysis_record_add_band(r, "max elbow_flexion_moment", "N.m", 12.5, 11.25, 13.75);
  gint64 id = ad_analysis_add(db, r, &err);
  AD_CHECK_MSG(id > 0, "%s", err ? err->message : "");
  g_clear_error(&err);
  g_autoptr(AdAnalysisRecord) back = id > 0 ? ad_analysis_get(db, id, NULL) : NULL;
  AD_CHECK(back && back->bands->len == 1);
  const AdBand *b = back ? ad_analysis_record_peak_band(back, &g_array_index(back->peaks, AdPeak, 0))
                         : NULL;
  AD_CHECK(b && b->lo == 11.25 && b->hi == 13.75);
  AD_CHECK(ad_db_check(db, NULL, NULL));
  ad_db_close(db);
}

/* A dynamic trial of a new session to hang analyses on. */
static gint64 a_trial(AdDb *db)
{
  g_autoptr(AdTrial) t = ad_trial_new();
  t->session_id = db_test_session(db, "Bea Band", "2024-05-02");
  t->kind = AD_TRIAL_DYNAMIC;
  t->frame_rate_hz = 60.0;
  t->frame_count = 10;
  return ad_trial_add(db, t, NULL);
}

static void test_store_and_reload(void)
{
  g_autofree gchar *path = db_test_path("bands.db");
  GError *err = NULL;
  AdDb *db = ad_db_open(path, AD_DB_OPEN_CREATE, &err);
  AD_CHECK_MSG(db != NULL, "%s", err ? err->message : "");
  g_clear_error(&err);
  if (!db)
    return;
  gint64 trial = a_trial(db);
  AD_CHECK(trial > 0);
  g_autoptr(AdAnalysisRecord) r = ad_analysis_record_new();
  r->trial_id = trial;
  r->parameters = g_strdup("uncertainty-samples=200\n");
  r->engine_version = g_strdup("test");
  ad_analysis_record_add_peak(r, "peak elbow_flexion_moment", "N.m", 12.5, 1.0);
  ad_analysis_record_add_peak(r, "peak T10x1", "N.m", -7.25, 0.5);
  ad_analysis_record_add_peak(r, "peak hand speed", "m/s", 0.8, 1.0);
  ad_analysis_record_add_peak(r, "workspace volume", "m3", 0.0021, NAN);
  ad_analysis_record_add_peak(r, "movement time", "s", 1.5, NAN);
  const struct {
    const char *name, *unit;
    double v, lo, hi;
  } bands[] = {
      {"max elbow_flexion_moment", "N.m", 12.5, 11.0625, 13.9375},
      {"min elbow_flexion_moment", "N.m", -3.0, -3.5, -2.5},
      {"max T10x1", "N.m", 2.0, 1.5, 2.5},
      {"min T10x1", "N.m", -7.25, -8.0, -6.5},
      /* a nominal not the stored peak's (0.8): not its band */
      {"max hand_speed", "m/s", 0.81, 0.75, 0.87},
      {"workspace volume", "m3", 0.0021, 0.0019, 0.0024},
  };
  for (size_t i = 0; i < G_N_ELEMENTS(bands); i++)
    ad_analysis_record_add_band(r, bands[i].name, bands[i].unit, bands[i].v, bands[i].lo,
                                bands[i].hi);
  gint64 id = ad_analysis_add(db, r, &err);
  AD_CHECK_MSG(id > 0, "%s", err ? err->message : "");
  g_clear_error(&err);
  g_autoptr(AdAnalysisRecord) back = id > 0 ? ad_analysis_get(db, id, NULL) : NULL;
  AD_CHECK(back && back->bands->len == G_N_ELEMENTS(bands));
  for (size_t i = 0; back && i < G_N_ELEMENTS(bands); i++) {
    const AdBand *b = ad_analysis_record_band(back, bands[i].name);
    AD_CHECK_MSG(b && strcmp(b->unit, bands[i].unit) == 0 && b->value == bands[i].v &&
                     b->lo == bands[i].lo && b->hi == bands[i].hi,
                 "band %s not as stored", bands[i].name);
  }
  /* Each peak's own band. */
  const struct {
    const char *peak;
    double lo; /* NAN: none */
  } want[] = {{"peak elbow_flexion_moment", 11.0625},
              {"peak T10x1", -8.0}, /* negative: the min's band */
              {"peak hand speed", NAN},
              {"workspace volume", 0.0019},
              {"movement time", NAN}};
  for (size_t k = 0; back && k < G_N_ELEMENTS(want); k++) {
    const AdPeak *p = NULL;
    for (guint i = 0; i < back->peaks->len; i++)
      if (strcmp(g_array_index(back->peaks, AdPeak, i).name, want[k].peak) == 0)
        p = &g_array_index(back->peaks, AdPeak, i);
    AD_CHECK_MSG(p != NULL, "peak %s missing", want[k].peak);
    const AdBand *b = p ? ad_analysis_record_peak_band(back, p) : NULL;
    if (isnan(want[k].lo))
      AD_CHECK_MSG(b == NULL, "%s has band %s", want[k].peak, b ? b->name : "");
    else
      AD_CHECK_MSG(b && b->lo == want[k].lo, "%s: band %s", want[k].peak, b ? b->name : "none");
  }
  /* The other direction's extreme, as the car controls ask for it. */
  AD_CHECK(ad_analysis_record_extreme_band(back, "elbow_flexion_moment", -1, -3.0) != NULL);
  AD_CHECK(ad_analysis_record_extreme_band(back, "elbow_flexion_moment", -1, -2.0) == NULL);
  /* Refused, and nothing stored. */
  const double bad[][3] = {{1.0, 2.0, 0.5}, {1.0, NAN, 2.0}, {INFINITY, 0.0, 1.0}};
  for (size_t i = 0; i <= G_N_ELEMENTS(bad); i++) {
    g_autoptr(AdAnalysisRecord) x = ad_analysis_record_new();
    x->trial_id = trial;
    x->parameters = g_strdup("--test\n");
    x->engine_version = g_strdup("test");
    if (i < G_N_ELEMENTS(bad)) {
      ad_analysis_record_add_band(x, "max T10x1", "N.m", bad[i][0], bad[i][1], bad[i][2]);
    } else {
      ad_analysis_record_add_band(x, "max T10x1", "N.m", 1.0, 0.5, 1.5);
      ad_analysis_record_add_band(x, "max T10x1", "N.m", 1.0, 0.5, 1.5);
    }
    AD_CHECK_MSG(ad_analysis_add(db, x, &err) == 0 &&
                     g_error_matches(err, AD_DB_ERROR, AD_DB_ERROR_INVALID),
                 "bad band %zu accepted", i);
    g_clear_error(&err);
  }
  g_autoptr(GPtrArray) list = ad_analysis_list(db, trial, NULL);
  AD_CHECK(list && list->len == 1);
  AD_CHECK(ad_db_check(db, NULL, NULL));
  ad_db_close(db);
}

int main(void)
{
  AD_TEST_RUN(test_migration_from_v10);
  AD_TEST_RUN(test_store_and_reload);
  db_test_cleanup();
  return ad_test_finish();
}
