/* ad-calibration-draft.c — the calibration assistant's clicks, kept at
 * once (see the header): one small transaction per save. */
#include "ad-db-private.h"
#include "ad-calibration-draft.h"

#include <math.h>

void ad_calibration_draft_free(AdCalibrationDraft *d)
{
  if (!d)
    return;
  g_free(d->image_path);
  g_free(d->updated_at);
  if (d->points)
    g_array_unref(d->points);
  if (d->skipped)
    g_array_unref(d->skipped);
  g_free(d);
}

static gboolean session_exists(AdDb *db, gint64 session_id, GError **error)
{
  gint64 n = 0;
  if (!ad_db_count(db, "SELECT count(*) FROM sessions WHERE id = ?1", session_id, &n, error,
                   _("reading the session")))
    return FALSE;
  if (n == 0)
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND, _("There is no session %lld."),
                (long long)session_id);
  return n > 0;
}

static gboolean write_draft(AdDb *db, gint64 session_id, int camera_index,
                            const char *image_path, int image_frame, gsize n_points,
                            const double *uv, const gboolean *excluded, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "DELETE FROM calibration_drafts"
                                    " WHERE session_id = ?1 AND camera_index = ?2", error);
  if (!st)
    return FALSE;
  sqlite3_bind_int64(st, 1, session_id);
  sqlite3_bind_int(st, 2, camera_index);
  if (!ad_db_step_done(db, st, error, _("saving the calibration clicks")))
    return FALSE;
  st = ad_db_stmt(db, "INSERT INTO calibration_drafts (session_id, camera_index, image_path,"
                      " image_frame, updated_at) VALUES (?1, ?2, ?3, ?4, ?5)", error);
  if (!st)
    return FALSE;
  g_autofree gchar *now = ad_db_now_utc();
  sqlite3_bind_int64(st, 1, session_id);
  sqlite3_bind_int(st, 2, camera_index);
  ad_db_bind_text(st, 3, image_path);
  if (image_frame >= 0)
    sqlite3_bind_int(st, 4, image_frame);
  ad_db_bind_text(st, 5, now);
  if (!ad_db_step_done(db, st, error, _("saving the calibration clicks")))
    return FALSE;
  for (gsize i = 0; i < n_points; i++) {
    if (!(isfinite(uv[2 * i]) && isfinite(uv[2 * i + 1]))) {
      if (!excluded || !excluded[i])
        continue; /* not clicked yet */
      /* Skipped: excluded without a click (hidden on this camera). */
      st = ad_db_stmt(db, "INSERT INTO calibration_draft_skipped (session_id, camera_index,"
                          " point_index) VALUES (?1, ?2, ?3)", error);
      if (!st)
        return FALSE;
      sqlite3_bind_int64(st, 1, session_id);
      sqlite3_bind_int(st, 2, camera_index);
      sqlite3_bind_int64(st, 3, (sqlite3_int64)i);
      if (!ad_db_step_done(db, st, error, _("saving the calibration clicks")))
        return FALSE;
      continue;
    }
    st = ad_db_stmt(db, "INSERT INTO calibration_draft_points (session_id, camera_index,"
                        " point_index, u_px, v_px, excluded) VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
                    error);
    if (!st)
      return FALSE;
    sqlite3_bind_int64(st, 1, session_id);
    sqlite3_bind_int(st, 2, camera_index);
    sqlite3_bind_int64(st, 3, (sqlite3_int64)i);
    sqlite3_bind_double(st, 4, uv[2 * i]);
    sqlite3_bind_double(st, 5, uv[2 * i + 1]);
    sqlite3_bind_int(st, 6, excluded && excluded[i] ? 1 : 0);
    if (!ad_db_step_done(db, st, error, _("saving the calibration clicks")))
      return FALSE;
  }
  return TRUE;
}

gboolean ad_calibration_draft_save(AdDb *db, gint64 session_id, int camera_index,
                                   const char *image_path, int image_frame, gsize n_points,
                                   const double *uv, const gboolean *excluded, GError **error)
{
  g_return_val_if_fail(db && (uv || n_points == 0), FALSE);
  if (camera_index < 0 || image_frame < -1) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("Calibration clicks: invalid camera %d or frame %d."), camera_index,
                image_frame);
    return FALSE;
  }
  if (!ad_db_begin(db, error))
    return FALSE;
  gboolean ok = session_exists(db, session_id, error) &&
                write_draft(db, session_id, camera_index, image_path, image_frame, n_points, uv,
                            excluded, error);
  return ad_db_end(db, ok, error);
}

static gboolean read_points(AdDb *db, AdCalibrationDraft *d, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT point_index, u_px, v_px, excluded"
                                    " FROM calibration_draft_points WHERE session_id = ?1"
                                    " AND camera_index = ?2 ORDER BY point_index", error);
  if (!st)
    return FALSE;
  sqlite3_bind_int64(st, 1, d->session_id);
  sqlite3_bind_int(st, 2, d->camera_index);
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    AdCalibrationPoint p = {sqlite3_column_int(st, 0), sqlite3_column_double(st, 1),
                            sqlite3_column_double(st, 2), NAN, sqlite3_column_int(st, 3) != 0};
    g_array_append_val(d->points, p);
  }
  sqlite3_reset(st);
  if (rc != SQLITE_DONE)
    return ad_db_fail(db, error, _("reading the calibration clicks"));
  d->skipped = ad_db_skipped_points(db, "SELECT point_index FROM calibration_draft_skipped"
                                        " WHERE session_id = ?1 AND camera_index = ?2"
                                        " ORDER BY point_index",
                                    d->session_id, d->camera_index, error);
  return d->skipped != NULL;
}

AdCalibrationDraft *ad_calibration_draft_get(AdDb *db, gint64 session_id, int camera_index,
                                             GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT image_path, image_frame, updated_at"
                                    " FROM calibration_drafts WHERE session_id = ?1"
                                    " AND camera_index = ?2", error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, session_id);
  sqlite3_bind_int(st, 2, camera_index);
  int rc = sqlite3_step(st);
  if (rc != SQLITE_ROW) {
    sqlite3_reset(st);
    if (rc != SQLITE_DONE)
      ad_db_fail(db, error, _("reading the calibration clicks"));
    return NULL;
  }
  AdCalibrationDraft *d = g_new0(AdCalibrationDraft, 1);
  d->session_id = session_id;
  d->camera_index = camera_index;
  d->image_path = ad_db_column_text(st, 0);
  d->image_frame = sqlite3_column_type(st, 1) == SQLITE_NULL ? -1 : sqlite3_column_int(st, 1);
  d->updated_at = ad_db_column_text(st, 2);
  sqlite3_reset(st);
  d->points = g_array_new(FALSE, FALSE, sizeof(AdCalibrationPoint));
  if (!read_points(db, d, error))
    g_clear_pointer(&d, ad_calibration_draft_free);
  return d;
}

gboolean ad_calibration_draft_clear(AdDb *db, gint64 session_id, GError **error)
{
  if (!ad_db_begin(db, error))
    return FALSE;
  sqlite3_stmt *st = ad_db_stmt(db, "DELETE FROM calibration_drafts WHERE session_id = ?1",
                                error);
  gboolean ok = st != NULL;
  if (ok) {
    sqlite3_bind_int64(st, 1, session_id);
    ok = ad_db_step_done(db, st, error, _("removing the calibration clicks"));
  }
  return ad_db_end(db, ok, error);
}
