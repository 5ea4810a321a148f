/* ad-trial-markers.c — imported 3D markers of a trial (ad-trial-markers.h):
 * stored as one BLOB per marker of float64 little-endian x, y, z per frame
 * (metres, NaN in a gap), like the analysis series, so that a 10-minute
 * recording is a few rows, written and read whole.
 */
#include "ad-db-private.h"
#include "ad-trial-markers.h"

#include <math.h>
#include <string.h>

#include "ad-protocol.h"
#include "ad-trial-analyse.h"

static guint8 *pack(const AdTrc *trc, size_t m)
{
  guint8 *blob = g_malloc(trc->n_frames * 24 + 1);
  for (size_t f = 0; f < trc->n_frames; f++) {
    AdVec3 p = ad_trc_point(trc, f, m);
    double v[3] = {p.x, p.y, p.z};
    if (!ad_trc_is_valid(trc, f, m))
      v[0] = v[1] = v[2] = NAN;
    for (int a = 0; a < 3; a++) {
      guint64 bits;
      memcpy(&bits, &v[a], 8);
      bits = GUINT64_TO_LE(bits);
      memcpy(blob + 24 * f + 8 * (size_t)a, &bits, 8);
    }
  }
  return blob;
}

gint64 ad_trial_import_markers(AdDb *db, gint64 session_id, AdTrialKind kind, const char *label,
                               const AdTrc *trc, const char *const *names_in_file,
                               const char *source_path, const char *source_format,
                               GError **error)
{
  if (trc->n_frames == 0 || trc->n_frames > G_MAXINT || !(trc->rate_hz > 0.0) ||
      !isfinite(trc->rate_hz)) {
    /* Translators: the imported file */
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("%s: no frames, or a frame rate that is not positive"), source_path);
    return 0;
  }
  if (strcmp(source_format, "c3d") != 0 && strcmp(source_format, "trc") != 0) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, "%s: format %s", source_path,
                source_format);
    return 0;
  }
  g_autoptr(AdTrial) t = ad_trial_new();
  t->session_id = session_id;
  t->kind = kind;
  t->label = g_strdup(label);
  t->frame_rate_hz = trc->rate_hz;
  t->frame_count = (int)trc->n_frames;
  gchar *base = g_path_get_basename(source_path);
  /* Translators: the notes of an imported trial: the file it came from */
  t->notes = g_strdup_printf(_("imported from %s"), base);
  g_free(base);
  AdMarkerProtocol *proto = ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, NULL);
  t->protocol_id = proto ? proto->id : 0;
  ad_marker_protocol_free(proto);
  gchar *sha = ad_file_sha256(source_path, NULL);
  if (!ad_db_begin(db, error)) {
    g_free(sha);
    return 0;
  }
  gint64 id = ad_trial_add(db, t, error);
  gboolean ok = id > 0;
  gchar *now = ad_db_now_utc();
  sqlite3_stmt *st = NULL;
  if (ok) {
    st = ad_db_stmt(db, "INSERT INTO trial_markers (trial_id, source_path, source_sha256,"
                        " source_format, rate_hz, frame_count, imported_at)"
                        " VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)", error);
    ok = st != NULL;
  }
  if (ok) {
    sqlite3_bind_int64(st, 1, id);
    ad_db_bind_text(st, 2, source_path);
    ad_db_bind_text(st, 3, sha);
    ad_db_bind_text(st, 4, source_format);
    sqlite3_bind_double(st, 5, trc->rate_hz);
    sqlite3_bind_int64(st, 6, (sqlite3_int64)trc->n_frames);
    ad_db_bind_text(st, 7, now);
    ok = ad_db_step_done(db, st, error, _("storing the imported markers"));
  }
  for (size_t m = 0; ok && m < trc->n_markers; m++) {
    st = ad_db_stmt(db, "INSERT INTO trial_marker_tracks (trial_id, marker_index, label,"
                        " name_in_file, sample_count, xyz) VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
                    error);
    ok = st != NULL;
    if (!ok)
      break;
    sqlite3_bind_int64(st, 1, id);
    sqlite3_bind_int64(st, 2, (sqlite3_int64)m);
    ad_db_bind_text(st, 3, trc->names[m]);
    ad_db_bind_text(st, 4, names_in_file ? names_in_file[m] : trc->names[m]);
    sqlite3_bind_int64(st, 5, (sqlite3_int64)trc->n_frames);
    sqlite3_bind_blob64(st, 6, pack(trc, m), trc->n_frames * 24, g_free);
    ok = ad_db_step_done(db, st, error, _("storing the imported markers"));
  }
  g_free(now);
  g_free(sha);
  if (!ad_db_end(db, ok, error))
    return 0;
  return id;
}

AdTrc *ad_trial_markers_get(AdDb *db, gint64 trial_id, gboolean *found, GError **error)
{
  *found = FALSE;
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT rate_hz, frame_count FROM trial_markers"
                                    " WHERE trial_id = ?1", error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, trial_id);
  int rc = sqlite3_step(st);
  if (rc == SQLITE_DONE) {
    sqlite3_reset(st);
    return NULL;
  }
  if (rc != SQLITE_ROW) {
    ad_db_fail(db, error, _("reading the imported markers"));
    sqlite3_reset(st);
    return NULL;
  }
  double rate = sqlite3_column_double(st, 0);
  gint64 n_frames = sqlite3_column_int64(st, 1);
  sqlite3_reset(st);
  gint64 n_markers = 0;
  if (!ad_db_count(db, "SELECT count(*) FROM trial_marker_tracks WHERE trial_id = ?1", trial_id,
                   &n_markers, error, _("reading the imported markers")))
    return NULL;
  if (n_markers == 0) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_CORRUPT,
                _("Trial %lld: its imported markers have no tracks."), (long long)trial_id);
    return NULL;
  }
  AdTrc *trc = ad_trc_new((size_t)n_frames, (size_t)n_markers, rate);
  st = trc ? ad_db_stmt(db, "SELECT marker_index, label, sample_count, xyz FROM"
                            " trial_marker_tracks WHERE trial_id = ?1 ORDER BY marker_index",
                        error)
           : NULL;
  if (!st) {
    ad_trc_free(trc);
    return NULL;
  }
  sqlite3_bind_int64(st, 1, trial_id);
  gboolean ok = TRUE;
  size_t m = 0;
  while (ok && (rc = sqlite3_step(st)) == SQLITE_ROW) {
    const guint8 *blob = sqlite3_column_blob(st, 3);
    if (m >= trc->n_markers || sqlite3_column_int64(st, 0) != (gint64)m ||
        sqlite3_column_int64(st, 2) != n_frames ||
        (size_t)sqlite3_column_bytes(st, 3) != (size_t)n_frames * 24 || (!blob && n_frames) ||
        ad_trc_set_name(trc, m, (const char *)sqlite3_column_text(st, 1)) != AD_OK) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_CORRUPT,
                  _("Trial %lld: imported marker %zu is damaged."), (long long)trial_id, m + 1);
      ok = FALSE;
      break;
    }
    for (gint64 f = 0; f < n_frames; f++) {
      double v[3];
      for (int a = 0; a < 3; a++) {
        guint64 bits;
        memcpy(&bits, blob + 24 * f + 8 * a, 8);
        bits = GUINT64_FROM_LE(bits);
        memcpy(&v[a], &bits, 8);
      }
      ad_trc_set_point(trc, (size_t)f, m, ad_v3(v[0], v[1], v[2]));
    }
    m++;
  }
  if (ok && rc != SQLITE_DONE)
    ok = ad_db_fail(db, error, _("reading the imported markers"));
  sqlite3_reset(st);
  if (!ok || m != trc->n_markers) {
    if (ok)
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_CORRUPT,
                  _("Trial %lld: its imported markers have no tracks."), (long long)trial_id);
    ad_trc_free(trc);
    return NULL;
  }
  *found = TRUE;
  return trc;
}

gboolean ad_trial_has_markers(AdDb *db, gint64 trial_id, gboolean *out, GError **error)
{
  gint64 n = 0;
  *out = FALSE;
  if (!ad_db_count(db, "SELECT count(*) FROM trial_markers WHERE trial_id = ?1", trial_id, &n,
                   error, _("reading the imported markers")))
    return FALSE;
  *out = n > 0;
  return TRUE;
}

gboolean ad_session_markers_imported(AdDb *db, gint64 session_id, gboolean *out, GError **error)
{
  gint64 plain = 0, all = 0;
  *out = FALSE;
  if (!ad_db_count(db, "SELECT count(*) FROM trials WHERE session_id = ?1", session_id, &all,
                   error, _("reading the imported markers")) ||
      !ad_db_count(db, "SELECT count(*) FROM trials t WHERE t.session_id = ?1 AND NOT EXISTS"
                       " (SELECT 1 FROM trial_markers m WHERE m.trial_id = t.id)",
                   session_id, &plain, error, _("reading the imported markers")))
    return FALSE;
  *out = all > 0 && plain == 0;
  return TRUE;
}

AdTrc *ad_trial_markers_3d(AdDb *db, const AdTrial *t, AdCalib *calib, gboolean *calib_loaded,
                           double **uv_out, GError **error)
{
  if (uv_out)
    *uv_out = NULL;
  gboolean found = FALSE;
  GError *e = NULL;
  AdTrc *trc = ad_trial_markers_get(db, t->id, &found, &e);
  if (trc || e) {
    if (e)
      g_propagate_error(error, e);
    return trc;
  }
  if (!*calib_loaded) {
    if (!ad_session_load_calib(db, t->session_id, calib, error))
      return NULL;
    *calib_loaded = TRUE;
  }
  return ad_trial_reconstruct_uv(db, t->id, calib, uv_out, error);
}
