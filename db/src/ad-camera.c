/* ad-camera.c — cameras of a session and their DLT calibrations with the
 * clicked control points (one transaction per calibration). The DLT
 * parameters are stored as little-endian float64 in one BLOB of 11 or 16
 * values, so a camera's model is read and written as a whole.
 */
#include "ad-db-private.h"
#include "ad-camera.h"

#include <math.h>
#include <string.h>

AdCamera *ad_camera_new(void)
{
  return g_new0(AdCamera, 1);
}

void ad_camera_free(AdCamera *c)
{
  if (!c)
    return;
  g_free(c->label);
  g_free(c);
}

gint64 ad_camera_add(AdDb *db, AdCamera *c, GError **error)
{
  if (c->camera_index < 0 || c->width_px < 0 || c->height_px < 0) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("Camera: the index and the image size cannot be negative."));
    return 0;
  }
  if (!ad_db_check_text(c->label, FALSE, _("Camera label"), error))
    return 0;
  if (!ad_db_begin(db, error))
    return 0;
  sqlite3_stmt *st = ad_db_stmt(db,
      "INSERT INTO cameras (session_id, camera_index, label, width_px, height_px)"
      " VALUES (?1, ?2, ?3, ?4, ?5)", error);
  gboolean ok = st != NULL;
  gint64 id = 0;
  if (ok) {
    sqlite3_bind_int64(st, 1, c->session_id);
    sqlite3_bind_int(st, 2, c->camera_index);
    ad_db_bind_text(st, 3, c->label);
    if (c->width_px > 0)
      sqlite3_bind_int(st, 4, c->width_px);
    if (c->height_px > 0)
      sqlite3_bind_int(st, 5, c->height_px);
    ok = ad_db_step_done(db, st, error, _("adding the camera"));
  }
  if (ok) {
    id = sqlite3_last_insert_rowid(db->conn);
    ok = ad_db_audit(db, "insert", "camera", id, NULL, error);
  }
  if (!ad_db_end(db, ok, error))
    return 0;
  c->id = id;
  return id;
}

static AdCamera *camera_from_row(sqlite3_stmt *st)
{
  AdCamera *c = ad_camera_new();
  c->id = sqlite3_column_int64(st, 0);
  c->session_id = sqlite3_column_int64(st, 1);
  c->camera_index = sqlite3_column_int(st, 2);
  c->label = ad_db_column_text(st, 3);
  c->width_px = sqlite3_column_int(st, 4);
  c->height_px = sqlite3_column_int(st, 5);
  return c;
}

AdCamera *ad_camera_get(AdDb *db, gint64 id, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT id, session_id, camera_index, label, width_px,"
                                    " height_px FROM cameras WHERE id = ?1", error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, id);
  int rc = sqlite3_step(st);
  AdCamera *c = NULL;
  if (rc == SQLITE_ROW)
    c = camera_from_row(st);
  else if (rc == SQLITE_DONE)
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND, _("There is no camera %lld."),
                (long long)id);
  else
    ad_db_fail(db, error, _("reading the camera"));
  sqlite3_reset(st);
  return c;
}

GPtrArray *ad_camera_list(AdDb *db, gint64 session_id, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT id, session_id, camera_index, label, width_px,"
                                    " height_px FROM cameras WHERE session_id = ?1"
                                    " ORDER BY camera_index", error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, session_id);
  GPtrArray *out = g_ptr_array_new_with_free_func((GDestroyNotify)ad_camera_free);
  int rc;
  while ((rc = sqlite3_step(st)) == SQLITE_ROW)
    g_ptr_array_add(out, camera_from_row(st));
  if (rc != SQLITE_DONE) {
    ad_db_fail(db, error, _("listing the cameras"));
    g_clear_pointer(&out, g_ptr_array_unref);
  }
  sqlite3_reset(st);
  return out;
}

/* ---- calibrations ------------------------------------------------------ */

AdCalibration *ad_calibration_new(void)
{
  AdCalibration *k = g_new0(AdCalibration, 1);
  k->n_params = 11;
  k->image_frame = -1;
  k->rms_residual_px = NAN;
  k->error_3d_mm = NAN;
  return k;
}

void ad_calibration_free(AdCalibration *k)
{
  if (!k)
    return;
  g_free(k->image_path);
  g_free(k->created_at);
  if (k->points)
    g_array_unref(k->points);
  if (k->skipped)
    g_array_unref(k->skipped);
  g_free(k);
}

static gboolean validate_calibration(const AdCalibration *k, GError **error)
{
  if (k->n_params != 11 && k->n_params != 16) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("DLT parameters: there must be 11 or 16 of them, not %d."), k->n_params);
    return FALSE;
  }
  for (int i = 0; i < k->n_params; i++)
    if (!isfinite(k->dlt[i])) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  _("DLT parameters: L%d is not a finite number."), i + 1);
      return FALSE;
    }
  if (!(isnan(k->rms_residual_px) || (isfinite(k->rms_residual_px) && k->rms_residual_px >= 0))) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("RMS residual must be a non-negative number of pixels."));
    return FALSE;
  }
  if (!(isnan(k->error_3d_mm) || (isfinite(k->error_3d_mm) && k->error_3d_mm >= 0))) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("3D error must be a non-negative number of millimetres."));
    return FALSE;
  }
  for (guint i = 0; k->points && i < k->points->len; i++) {
    const AdCalibrationPoint *p = &g_array_index(k->points, AdCalibrationPoint, i);
    if (p->point_index < 0 || !isfinite(p->u_px) || !isfinite(p->v_px) ||
        (!isnan(p->residual_px) && !(p->residual_px >= 0))) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  _("Control point %u: the index must be >= 0, u and v finite, the residual >= 0."),
                  i + 1);
      return FALSE;
    }
  }
  for (guint i = 0; k->skipped && i < k->skipped->len; i++) {
    int s = g_array_index(k->skipped, int, i);
    gboolean clicked = FALSE;
    for (guint j = 0; k->points && j < k->points->len; j++)
      clicked = clicked || g_array_index(k->points, AdCalibrationPoint, j).point_index == s;
    if (s < 0 || clicked) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  _("Skipped control point %d: the index must be >= 0 and the point not "
                    "clicked."),
                  s);
      return FALSE;
    }
  }
  return ad_db_check_text(k->image_path, FALSE, _("Calibration image"), error);
}

gint64 ad_calibration_add(AdDb *db, AdCalibration *k, GError **error)
{
  if (!validate_calibration(k, error))
    return 0;
  if (!ad_db_begin(db, error))
    return 0;
  gchar *now = ad_db_now_utc();
  guint8 blob[AD_DLT_MAX_PARAMS * 8];
  for (int i = 0; i < k->n_params; i++) {
    guint64 bits;
    memcpy(&bits, &k->dlt[i], 8);
    bits = GUINT64_TO_LE(bits);
    memcpy(blob + 8 * i, &bits, 8);
  }
  sqlite3_stmt *st = ad_db_stmt(db,
      "INSERT INTO calibrations (camera_id, cube_id, image_path, image_frame, dlt_params,"
      " rms_residual_px, error_3d_mm, created_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
      error);
  gboolean ok = st != NULL;
  gint64 id = 0;
  if (ok) {
    sqlite3_bind_int64(st, 1, k->camera_id);
    if (k->cube_id > 0)
      sqlite3_bind_int64(st, 2, k->cube_id);
    ad_db_bind_text(st, 3, k->image_path);
    if (k->image_frame >= 0)
      sqlite3_bind_int(st, 4, k->image_frame);
    sqlite3_bind_blob(st, 5, blob, 8 * k->n_params, SQLITE_TRANSIENT);
    if (!isnan(k->rms_residual_px))
      sqlite3_bind_double(st, 6, k->rms_residual_px);
    if (!isnan(k->error_3d_mm))
      sqlite3_bind_double(st, 7, k->error_3d_mm);
    ad_db_bind_text(st, 8, now);
    ok = ad_db_step_done(db, st, error, _("saving the calibration"));
  }
  if (ok)
    id = sqlite3_last_insert_rowid(db->conn);
  for (guint i = 0; ok && k->points && i < k->points->len; i++) {
    const AdCalibrationPoint *p = &g_array_index(k->points, AdCalibrationPoint, i);
    st = ad_db_stmt(db, "INSERT INTO calibration_points (calibration_id, point_index, u_px,"
                        " v_px, residual_px, excluded) VALUES (?1, ?2, ?3, ?4, ?5, ?6)", error);
    ok = st != NULL;
    if (ok) {
      sqlite3_bind_int64(st, 1, id);
      sqlite3_bind_int(st, 2, p->point_index);
      sqlite3_bind_double(st, 3, p->u_px);
      sqlite3_bind_double(st, 4, p->v_px);
      if (!isnan(p->residual_px))
        sqlite3_bind_double(st, 5, p->residual_px);
      sqlite3_bind_int(st, 6, p->excluded ? 1 : 0);
      ok = ad_db_step_done(db, st, error, _("saving the control points"));
    }
  }
  for (guint i = 0; ok && k->skipped && i < k->skipped->len; i++) {
    st = ad_db_stmt(db, "INSERT OR IGNORE INTO calibration_skipped_points (calibration_id,"
                        " point_index) VALUES (?1, ?2)", error);
    ok = st != NULL;
    if (ok) {
      sqlite3_bind_int64(st, 1, id);
      sqlite3_bind_int(st, 2, g_array_index(k->skipped, int, i));
      ok = ad_db_step_done(db, st, error, _("saving the control points"));
    }
  }
  if (ok)
    ok = ad_db_audit(db, "insert", "calibration", id, NULL, error);
  g_free(now);
  if (!ad_db_end(db, ok, error))
    return 0;
  k->id = id;
  return id;
}

static AdCalibration *calibration_by(AdDb *db, const char *sql, gint64 key, GError **error)
{
  sqlite3_stmt *st = ad_db_stmt(db, sql, error);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, key);
  int rc = sqlite3_step(st);
  if (rc != SQLITE_ROW) {
    if (rc == SQLITE_DONE)
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND, _("There is no such calibration."));
    else
      ad_db_fail(db, error, _("reading the calibration"));
    sqlite3_reset(st);
    return NULL;
  }
  AdCalibration *k = ad_calibration_new();
  k->id = sqlite3_column_int64(st, 0);
  k->camera_id = sqlite3_column_int64(st, 1);
  k->cube_id = sqlite3_column_int64(st, 2);
  k->image_path = ad_db_column_text(st, 3);
  k->image_frame = sqlite3_column_type(st, 4) == SQLITE_NULL ? -1 : sqlite3_column_int(st, 4);
  const guint8 *blob = sqlite3_column_blob(st, 5);
  k->n_params = sqlite3_column_bytes(st, 5) / 8;
  for (int i = 0; i < k->n_params && i < AD_DLT_MAX_PARAMS; i++) {
    guint64 bits;
    memcpy(&bits, blob + 8 * i, 8);
    bits = GUINT64_FROM_LE(bits);
    memcpy(&k->dlt[i], &bits, 8);
  }
  k->rms_residual_px = ad_db_column_double_or_nan(st, 6);
  k->error_3d_mm = ad_db_column_double_or_nan(st, 7);
  k->created_at = ad_db_column_text(st, 8);
  sqlite3_reset(st);

  st = ad_db_stmt(db, "SELECT point_index, u_px, v_px, residual_px, excluded"
                      " FROM calibration_points WHERE calibration_id = ?1 ORDER BY point_index",
                  error);
  if (!st) {
    ad_calibration_free(k);
    return NULL;
  }
  sqlite3_bind_int64(st, 1, k->id);
  k->points = g_array_new(FALSE, FALSE, sizeof(AdCalibrationPoint));
  while ((rc = sqlite3_step(st)) == SQLITE_ROW) {
    AdCalibrationPoint p = {
      .point_index = sqlite3_column_int(st, 0),
      .u_px = sqlite3_column_double(st, 1),
      .v_px = sqlite3_column_double(st, 2),
      .residual_px = ad_db_column_double_or_nan(st, 3),
      .excluded = sqlite3_column_int(st, 4) != 0,
    };
    g_array_append_val(k->points, p);
  }
  sqlite3_reset(st);
  if (rc != SQLITE_DONE || !(k->skipped = ad_db_skipped_points(
                                 db, "SELECT point_index FROM calibration_skipped_points"
                                     " WHERE calibration_id = ?1 ORDER BY point_index",
                                 k->id, -1, error))) {
    if (rc != SQLITE_DONE)
      ad_db_fail(db, error, _("reading the control points"));
    ad_calibration_free(k);
    return NULL;
  }
  return k;
}

#define CALIBRATION_COLUMNS                                                       \
  "id, camera_id, cube_id, image_path, image_frame, dlt_params, rms_residual_px," \
  " error_3d_mm, created_at"

AdCalibration *ad_calibration_get(AdDb *db, gint64 id, GError **error)
{
  return calibration_by(db, "SELECT " CALIBRATION_COLUMNS " FROM calibrations WHERE id = ?1", id,
                        error);
}

AdCalibration *ad_calibration_latest(AdDb *db, gint64 camera_id, GError **error)
{
  return calibration_by(db, "SELECT " CALIBRATION_COLUMNS " FROM calibrations"
                            " WHERE camera_id = ?1 ORDER BY id DESC LIMIT 1", camera_id, error);
}
