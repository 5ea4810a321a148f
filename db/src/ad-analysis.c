/* ad-analysis.c — analyses and their results. A series is stored as one
 * BLOB of little-endian float64 samples (compact, read whole by the
 * plots); an analysis and all its results (series, peaks, the bands of
 * its scalars) go in one transaction.
 */
#include "ad-db-private.h"
#include "ad-analysis.h"

#include <math.h>
#include <string.h>

static void series_free(gpointer data)
{
  AdSeries *s = data;
  g_free(s->name);
  g_free(s->unit);
  g_free(s->samples);
  g_free(s);
}

static void peak_clear(gpointer data)
{
  AdPeak *p = data;
  g_free(p->name);
  g_free(p->unit);
}

static void band_clear(gpointer data)
{
  AdBand *b = data;
  g_free(b->name);
  g_free(b->unit);
}

AdAnalysisRecord *ad_analysis_record_new(void)
{
  AdAnalysisRecord *a = g_new0(AdAnalysisRecord, 1);
  a->series = g_ptr_array_new_with_free_func(series_free);
  a->peaks = g_array_new(FALSE, TRUE, sizeof(AdPeak));
  g_array_set_clear_func(a->peaks, peak_clear);
  a->bands = g_array_new(FALSE, TRUE, sizeof(AdBand));
  g_array_set_clear_func(a->bands, band_clear);
  return a;
}

void ad_analysis_record_free(AdAnalysisRecord *a)
{
  if (!a)
    return;
  g_free(a->parameters);
  g_free(a->engine_version);
  g_free(a->created_at);
  g_ptr_array_unref(a->series);
  g_array_unref(a->peaks);
  g_array_unref(a->bands);
  g_free(a);
}

void ad_analysis_record_add_series(AdAnalysisRecord *a, const char *name, const char *unit, double t0_s,
                            double rate_hz, const double *samples, gsize n_samples)
{
  AdSeries *s = g_new0(AdSeries, 1);
  s->name = g_strdup(name);
  s->unit = g_strdup(unit);
  s->t0_s = t0_s;
  s->rate_hz = rate_hz;
  s->n_samples = n_samples;
  s->samples = g_memdup2(samples, n_samples * sizeof(double));
  g_ptr_array_add(a->series, s);
}

void ad_analysis_record_add_peak(AdAnalysisRecord *a, const char *name, const char *unit, double value,
                          double at_s)
{
  AdPeak p = {g_strdup(name), g_strdup(unit), value, at_s};
  g_array_append_val(a->peaks, p);
}

void ad_analysis_record_add_band(AdAnalysisRecord *a, const char *name, const char *unit,
                                 double value, double lo, double hi)
{
  AdBand b = {g_strdup(name), g_strdup(unit), value, lo, hi};
  g_array_append_val(a->bands, b);
}

const AdBand *ad_analysis_record_band(const AdAnalysisRecord *a, const char *name)
{
  for (guint i = 0; a && a->bands && name && i < a->bands->len; i++)
    if (strcmp(g_array_index(a->bands, AdBand, i).name, name) == 0)
      return &g_array_index(a->bands, AdBand, i);
  return NULL;
}

/* Names unique and non-empty, figures finite, lo ≤ hi. */
static gboolean validate_bands(const AdAnalysisRecord *a, GHashTable *names, GError **error)
{
  gboolean ok = TRUE;
  for (guint i = 0; ok && i < a->bands->len; i++) {
    const AdBand *b = &g_array_index(a->bands, AdBand, i);
    ok = ad_db_check_text(b->name, TRUE, _("Band name"), error) &&
         ad_db_check_text(b->unit, TRUE, _("Band unit"), error);
    if (ok && (!isfinite(b->value) || !isfinite(b->lo) || !isfinite(b->hi) || b->lo > b->hi)) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  _("Band %s: the value and its limits must be finite numbers, the lower "
                    "limit not above the upper."),
                  b->name);
      ok = FALSE;
    }
    if (ok && !g_hash_table_add(names, b->name)) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("Band %s appears twice."), b->name);
      ok = FALSE;
    }
  }
  return ok;
}

static gboolean validate(const AdAnalysisRecord *a, GError **error)
{
  if (!ad_db_check_text(a->parameters, TRUE, _("Analysis parameters"), error) ||
      !ad_db_check_text(a->engine_version, TRUE, _("Engine version"), error))
    return FALSE;
  GHashTable *names = g_hash_table_new(g_str_hash, g_str_equal);
  gboolean ok = TRUE;
  for (guint i = 0; ok && i < a->series->len; i++) {
    const AdSeries *s = a->series->pdata[i];
    ok = ad_db_check_text(s->name, TRUE, _("Series name"), error) &&
         ad_db_check_text(s->unit, TRUE, _("Series unit"), error);
    if (ok && (!isfinite(s->t0_s) || !isfinite(s->rate_hz) || s->rate_hz <= 0)) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  _("Series %s: the start time must be finite and the rate positive."), s->name);
      ok = FALSE;
    }
    if (ok && !g_hash_table_add(names, s->name)) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("Series %s appears twice."),
                  s->name);
      ok = FALSE;
    }
  }
  g_hash_table_remove_all(names);
  for (guint i = 0; ok && i < a->peaks->len; i++) {
    const AdPeak *p = &g_array_index(a->peaks, AdPeak, i);
    ok = ad_db_check_text(p->name, TRUE, _("Peak name"), error) &&
         ad_db_check_text(p->unit, TRUE, _("Peak unit"), error);
    if (ok && (!isfinite(p->value) || isinf(p->at_s))) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  _("Peak %s: the value must be a finite number."), p->name);
      ok = FALSE;
    }
    if (ok && !g_hash_table_add(names, p->name)) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("Peak %s appears twice."), p->name);
      ok = FALSE;
    }
  }
  g_hash_table_remove_all(names);
  ok = ok && validate_bands(a, names, error);
  g_hash_table_destroy(names);
  return ok;
}

static guint8 *pack_samples(const double *v, gsize n)
{
  guint8 *blob = g_malloc(n * 8 + 1);
  for (gsize i = 0; i < n; i++) {
    guint64 bits;
    memcpy(&bits, &v[i], 8);
    bits = GUINT64_TO_LE(bits);
    memcpy(blob + 8 * i, &bits, 8);
  }
  return blob;
}

gint64 ad_analysis_add(AdDb *db, AdAnalysisRecord *a, GError **error)
{
  if (!validate(a, error))
    return 0;
  if (!ad_db_begin(db, error))
    return 0;
  gchar *now = ad_db_now_utc();
  sqlite3_stmt *st = ad_db_stmt(db, "INSERT INTO analyses (trial_id, parameters, engine_version,"
                                    " created_at) VALUES (?1, ?2, ?3, ?4)", error);
  gboolean ok = st != NULL;
  gint64 id = 0;
  if (ok) {
    sqlite3_bind_int64(st, 1, a->trial_id);
    ad_db_bind_text(st, 2, a->parameters);
    ad_db_bind_text(st, 3, a->engine_version);
    ad_db_bind_text(st, 4, now);
    ok = ad_db_step_done(db, st, error, _("saving the analysis"));
  }
  if (ok)
    id = sqlite3_last_insert_rowid(db->conn);
  for (guint i = 0; ok && i < a->series->len; i++) {
    const AdSeries *s = a->series->pdata[i];
    st = ad_db_stmt(db, "INSERT INTO analysis_series (analysis_id, name, unit, t0_s, rate_hz,"
                        " sample_count, samples) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)", error);
    ok = st != NULL;
    if (ok) {
      guint8 *blob = pack_samples(s->samples, s->n_samples);
      sqlite3_bind_int64(st, 1, id);
      ad_db_bind_text(st, 2, s->name);
      ad_db_bind_text(st, 3, s->unit);
      sqlite3_bind_double(st, 4, s->t0_s);
      sqlite3_bind_double(st, 5, s->rate_hz);
      sqlite3_bind_int64(st, 6, (sqlite3_int64)s->n_samples);
      sqlite3_bind_blob64(st, 7, blob, s->n_samples * 8, g_free);
      ok = ad_db_step_done(db, st, error, _("saving a result series"));
    }
  }
  for (guint i = 0; ok && i < a->peaks->len; i++) {
    const AdPeak *p = &g_array_index(a->peaks, AdPeak, i);
    st = ad_db_stmt(db, "INSERT INTO analysis_peaks (analysis_id, name, unit, value, at_s)"
                        " VALUES (?1, ?2, ?3, ?4, ?5)", error);
    ok = st != NULL;
    if (ok) {
      sqlite3_bind_int64(st, 1, id);
      ad_db_bind_text(st, 2, p->name);
      ad_db_bind_text(st, 3, p->unit);
      sqlite3_bind_double(st, 4, p->value);
      if (!isnan(p->at_s))
        sqlite3_bind_double(st, 5, p->at_s);
      ok = ad_db_step_done(db, st, error, _("saving a peak value"));
    }
  }
  for (guint i = 0; ok && i < a->bands->len; i++) {
    const AdBand *b = &g_array_index(a->bands, AdBand, i);
    st = ad_db_stmt(db, "INSERT INTO analysis_bands (analysis_id, name, unit, value, lo, hi)"
                        " VALUES (?1, ?2, ?3, ?4, ?5, ?6)", error);
    ok = st != NULL;
    if (ok) {
      sqlite3_bind_int64(st, 1, id);
      ad_db_bind_text(st, 2, b->name);
      ad_db_bind_text(st, 3, b->unit);
      sqlite3_bind_double(st, 4, b->value);
      sqlite3_bind_double(st, 5, b->lo);
      sqlite3_bind_double(st, 6, b->hi);
      ok = ad_db_step_done(db, st, error, _("saving a result's band"));
    }
  }
  if (ok)
    ok = ad_db_audit(db, "insert", "analysis", id, NULL, error);
  g_free(now);
  if (!ad_db_end(db, ok, error))
    return 0;
  a->id = id;
  return id;
}

static AdAnalysisRecord *analysis_from_row(sqlite3_stmt *st)
{
  AdAnalysisRecord *a = ad_analysis_record_new();
  a->id = sqlite3_column_int64(st, 0);
  a->trial_id = sqlite3_column_int64(st, 1);
  a->parameters = ad_db_column_text(st, 2);
  a->engine_version = ad_db_column_text(st, 3);
  a->created_at = ad_db_column_text(st, 4);
  return a;
}

static gboolean load_results(AdDb *db, AdAnalysisRecord *a, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT name, unit, t0_s, rate_hz, sample_count, samples"
                                    " FROM analysis_series WHERE analysis_id = ?1 ORDER BY name",
                                error);
  if (!st)
    return FALSE;
  sqlite3_bind_int64(st, 1, a->id);
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    AdSeries *s = g_new0(AdSeries, 1);
    s->name = ad_db_column_text(st, 0);
    s->unit = ad_db_column_text(st, 1);
    s->t0_s = sqlite3_column_double(st, 2);
    s->rate_hz = sqlite3_column_double(st, 3);
    s->n_samples = (gsize)sqlite3_column_int64(st, 4);
    const guint8 *blob = sqlite3_column_blob(st, 5);
    s->samples = g_new(double, s->n_samples ? s->n_samples : 1);
    for (gsize i = 0; i < s->n_samples; i++) {
      guint64 bits;
      memcpy(&bits, blob + 8 * i, 8);
      bits = GUINT64_FROM_LE(bits);
      memcpy(&s->samples[i], &bits, 8);
    }
    g_ptr_array_add(a->series, s);
  }
  sqlite3_reset(st);
  if (rc != SQLITE_DONE)
    return ad_db_fail(db, error, _("reading the result series"));
  st = ad_db_stmt(db, "SELECT name, unit, value, at_s FROM analysis_peaks WHERE analysis_id = ?1"
                      " ORDER BY name", error);
  if (!st)
    return FALSE;
  sqlite3_bind_int64(st, 1, a->id);
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    AdPeak p = {ad_db_column_text(st, 0), ad_db_column_text(st, 1), sqlite3_column_double(st, 2),
                ad_db_column_double_or_nan(st, 3)};
    g_array_append_val(a->peaks, p);
  }
  sqlite3_reset(st);
  if (rc != SQLITE_DONE)
    return ad_db_fail(db, error, _("reading the peak values"));
  st = ad_db_stmt(db, "SELECT name, unit, value, lo, hi FROM analysis_bands"
                      " WHERE analysis_id = ?1 ORDER BY name", error);
  if (!st)
    return FALSE;
  sqlite3_bind_int64(st, 1, a->id);
  while ((rc = sqlite3_step(st)) == SQLITE_ROW)
    ad_analysis_record_add_band(a, (const char *)sqlite3_column_text(st, 0),
                                (const char *)sqlite3_column_text(st, 1),
                                sqlite3_column_double(st, 2), sqlite3_column_double(st, 3),
                                sqlite3_column_double(st, 4));
  sqlite3_reset(st);
  if (rc != SQLITE_DONE)
    return ad_db_fail(db, error, _("reading the results' bands"));
  return TRUE;
}

AdAnalysisRecord *ad_analysis_get(AdDb *db, gint64 id, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT id, trial_id, parameters, engine_version, created_at"
                                    " FROM analyses WHERE id = ?1", error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, id);
  int rc = sqlite3_step(st);
  AdAnalysisRecord *a = NULL;
  if (rc == SQLITE_ROW)
    a = analysis_from_row(st);
  else if (rc == SQLITE_DONE)
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND, _("There is no analysis %lld."),
                (long long)id);
  else
    ad_db_fail(db, error, _("reading the analysis"));
  sqlite3_reset(st);
  if (a && !load_results(db, a, error))
    g_clear_pointer(&a, ad_analysis_record_free);
  return a;
}

GPtrArray *ad_analysis_list(AdDb *db, gint64 trial_id, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT id, trial_id, parameters, engine_version, created_at"
                                    " FROM analyses WHERE trial_id = ?1 ORDER BY id DESC", error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, trial_id);
  GPtrArray *out = g_ptr_array_new_with_free_func((GDestroyNotify)ad_analysis_record_free);
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW)
    g_ptr_array_add(out, analysis_from_row(st));
  if (rc != SQLITE_DONE) {
    ad_db_fail(db, error, _("listing the analyses"));
    g_clear_pointer(&out, g_ptr_array_unref);
  }
  sqlite3_reset(st);
  return out;
}
