/* ad-analysis-exclusions.c — an analysis's excluded stretches and their
 * causes in the store (table analysis_exclusions, schema v9), in words for
 * the window, and the thorax-relative shoulder angles as series (see the
 * header).
 *
 * Pipeline position: after ad_analysis_run, beside the record of
 * ad-trial-analyse.c; read by ui/results and the report's measurement
 * quality. */
#include "ad-db-private.h"
#include "ad-analysis-exclusions.h"

#include "armdyn/exclusions.h"

#include <math.h>

static void exclusion_clear(gpointer data)
{
  AdStoredExclusion *e = data;
  g_free(e->cause);
  g_free(e->segment);
  g_free(e->missing_markers);
}

static GArray *exclusions_new(void)
{
  GArray *a = g_array_new(FALSE, TRUE, sizeof(AdStoredExclusion));
  g_array_set_clear_func(a, exclusion_clear);
  return a;
}

GArray *ad_analysis_exclusions_from_run(const AdAnalysis *a)
{
  GArray *out = exclusions_new();
  for (size_t i = 0; i < a->n_exclusions; i++) {
    const AdExclusion *x = &a->exclusions[i];
    AdStoredExclusion e = {(gint64)x->first, (gint64)x->last, a->time_s[x->first],
                           a->time_s[x->last], g_strdup(ad_exclusion_code_name(x->code)),
                           NULL, NULL, -1, -1, x->value_m};
    if (x->segment >= 0 && x->segment < 3) {
      e.segment = g_strdup(ad_exclusion_segment_token(x->segment));
      e.n_markers = x->n_markers;
    }
    if (x->code == AD_EXCL_GAP && x->segment >= 0) {
      GString *names = g_string_new(NULL);
      for (int k = 0; k < x->n_markers; k++)
        if (x->missing & (1u << k))
          g_string_append_printf(names, "%s%s", names->len ? " " : "",
                                 ad_protocol_marker(&a->protocol, x->segment, k));
      e.missing_markers = g_string_free(names, FALSE);
      e.min_seen = x->min_seen;
    }
    g_array_append_val(out, e);
  }
  return out;
}

static void bind_int_or_null(sqlite3_stmt *st, int i, int v)
{
  if (v < 0)
    sqlite3_bind_null(st, i);
  else
    sqlite3_bind_int(st, i, v);
}

gboolean ad_analysis_exclusions_add(AdDb *db, gint64 analysis_id, const GArray *ex,
                                    GError **error)
{
  if (!ad_db_begin(db, error))
    return FALSE;
  gboolean ok = TRUE;
  for (guint i = 0; ok && i < ex->len; i++) {
    const AdStoredExclusion *e = &g_array_index(ex, AdStoredExclusion, i);
    sqlite3_stmt *st = ad_db_stmt(db,
        "INSERT INTO analysis_exclusions (analysis_id, stretch, first_frame, last_frame,"
        " t_first_s, t_last_s, cause, segment, missing_markers, min_seen, n_markers, value_m)"
        " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12)", error);
    ok = st != NULL;
    if (!ok)
      break;
    sqlite3_bind_int64(st, 1, analysis_id);
    sqlite3_bind_int(st, 2, (int)i);
    sqlite3_bind_int64(st, 3, e->first_frame);
    sqlite3_bind_int64(st, 4, e->last_frame);
    sqlite3_bind_double(st, 5, e->t_first_s);
    sqlite3_bind_double(st, 6, e->t_last_s);
    ad_db_bind_text(st, 7, e->cause);
    ad_db_bind_text(st, 8, e->segment);
    ad_db_bind_text(st, 9, e->missing_markers);
    bind_int_or_null(st, 10, e->min_seen);
    bind_int_or_null(st, 11, e->n_markers);
    ad_db_bind_double_or_null(st, 12, e->value_m);
    ok = ad_db_step_done(db, st, error, _("saving the analysis's excluded frames"));
  }
  return ad_db_end(db, ok, error);
}

GArray *ad_analysis_exclusions_get(AdDb *db, gint64 analysis_id, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db,
      "SELECT first_frame, last_frame, t_first_s, t_last_s, cause, segment, missing_markers,"
      " min_seen, n_markers, value_m FROM analysis_exclusions WHERE analysis_id = ?1"
      " ORDER BY stretch", error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, analysis_id);
  GArray *out = exclusions_new();
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    AdStoredExclusion e = {
        sqlite3_column_int64(st, 0), sqlite3_column_int64(st, 1), sqlite3_column_double(st, 2),
        sqlite3_column_double(st, 3), ad_db_column_text(st, 4), ad_db_column_text(st, 5),
        ad_db_column_text(st, 6),
        sqlite3_column_type(st, 7) == SQLITE_NULL ? -1 : sqlite3_column_int(st, 7),
        sqlite3_column_type(st, 8) == SQLITE_NULL ? -1 : sqlite3_column_int(st, 8),
        sqlite3_column_type(st, 9) == SQLITE_NULL ? (double)NAN : sqlite3_column_double(st, 9)};
    g_array_append_val(out, e);
  }
  sqlite3_reset(st);
  if (rc != SQLITE_DONE) {
    ad_db_fail(db, error, _("reading the analysis's excluded frames"));
    g_array_unref(out);
    return NULL;
  }
  return out;
}

const char *ad_stored_exclusion_segment_label(const AdStoredExclusion *e)
{
  if (g_strcmp0(e->segment, "arm") == 0)
    return _("upper arm");
  if (g_strcmp0(e->segment, "forearm") == 0)
    return _("forearm");
  if (g_strcmp0(e->segment, "hand") == 0)
    return _("hand");
  return "—";
}

/* The sentences are those of `armdyn-cli analyse` (app/cli/cli-exclusions.c). */
gchar *ad_stored_exclusion_describe(const AdStoredExclusion *e)
{
  const char *seg = ad_stored_exclusion_segment_label(e);
  const char *c = e->cause ? e->cause : "";
  if (strcmp(c, "gap") == 0)
    /* TRANSLATORS: segment, marker names, markers seen, markers of the segment */
    return g_strdup_printf(_("%s: %s missing (%d of %d markers seen) for longer than a gap is filled"),
                           seg, e->missing_markers ? e->missing_markers : "", e->min_seen,
                           e->n_markers);
  if (strcmp(c, "collinear") == 0)
    return g_strdup_printf(_("%s: the markers seen lie on a line"), seg);
  if (strcmp(c, "fit_residual") == 0)
    /* TRANSLATORS: segment, RMS residual and its limit in millimetres */
    return g_strdup_printf(
        _("%s: the markers do not fit rigidly (RMS residual %.1f mm, limit %.0f mm)"), seg,
        e->value_m * 1e3, AD_POSE_MAX_RESIDUAL_M * 1e3);
  if (strcmp(c, "short_run") == 0)
    return g_strdup_printf(_("%s: too few frames between gaps to smooth"), seg);
  if (strcmp(c, "model_fit") == 0)
    return isfinite(e->value_m)
               /* TRANSLATORS: a distance in millimetres */
               ? g_strdup_printf(_("the arm model does not fit the markers (the arm's shoulder "
                                   "point is up to %.0f mm from the static shoulder centre)"),
                                 e->value_m * 1e3)
               : g_strdup(_("the arm model does not fit the markers"));
  return g_strdup(_("the equations of motion (eq. 30) could not be solved"));
}

void ad_analysis_record_add_thorax(AdAnalysisRecord *r, const AdAnalysis *a)
{
  if (!a->thorax_angle || a->n_frames == 0)
    return;
  static const char *const names[3] = {"shoulder_flexion_thorax", "shoulder_abduction_thorax",
                                        "shoulder_rotation_thorax"};
  size_t n = a->n_frames;
  double *v = g_new(double, n);
  for (int j = 0; j < 3; j++) {
    double best = 0.0, at = NAN;
    for (size_t i = 0; i < n; i++) {
      v[i] = a->valid[i] ? a->thorax_angle[3 * i + (size_t)j] : (double)NAN;
      if (isfinite(v[i]) && (isnan(at) || fabs(v[i]) > fabs(best))) {
        best = v[i];
        at = a->time_s[i];
      }
    }
    ad_analysis_record_add_series(r, names[j], "rad", a->time_s[0], a->rate_hz > 0 ? a->rate_hz : 1.0,
                                  v, n);
    if (!isnan(at)) {
      g_autofree gchar *peak = g_strdup_printf("peak %s", names[j]);
      ad_analysis_record_add_peak(r, peak, "rad", best, at);
    }
  }
  g_free(v);
}
