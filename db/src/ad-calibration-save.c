/* ad-calibration-save.c — a session's calibration from clicks into the
 * store (ad-calibration-save.h): cameras made as needed, the cube stored
 * on first use, one calibration row per camera with its points, all in one
 * transaction. Shared by the CLI (`calibrate --session`) and the
 * application's calibration assistant. */
#include "ad-calibration-save.h"
#include "ad-calibration-draft.h"

#include "ad-protocol.h"
#include "ad-session.h"

#include "armdyn/dlt.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

gint64 ad_camera_ensure(AdDb *db, gint64 session_id, int camera_index, const char *label,
                        int width_px, int height_px, GError **error)
{
  GPtrArray *cams = ad_camera_list(db, session_id, error);
  if (!cams)
    return 0;
  gint64 id = 0;
  for (guint i = 0; i < cams->len; i++)
    if (((AdCamera *)cams->pdata[i])->camera_index == camera_index)
      id = ((AdCamera *)cams->pdata[i])->id;
  g_ptr_array_unref(cams);
  if (id)
    return id;
  g_autoptr(AdCamera) c = ad_camera_new();
  c->session_id = session_id;
  c->camera_index = camera_index;
  c->label = label && *label ? g_path_get_basename(label) : NULL;
  c->width_px = MAX(width_px, 0);
  c->height_px = MAX(height_px, 0);
  return ad_camera_add(db, c, error);
}

/* The cube definition by name, stored on first use. */
static gint64 cube_for(AdDb *db, const char *name, const char *const *ids, const double *xyz,
                       size_t n, GError **error)
{
  GError *local = NULL;
  AdCubeDefinition *known = ad_cube_definition_get_by_name(db, name, &local);
  if (known) {
    gint64 id = known->id;
    ad_cube_definition_free(known);
    return id;
  }
  if (!g_error_matches(local, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND)) {
    g_propagate_error(error, local);
    return 0;
  }
  g_clear_error(&local);
  g_autoptr(AdCubeDefinition) c = ad_cube_definition_new(name);
  for (size_t i = 0; i < n; i++)
    ad_cube_definition_add_point(c, (int)i, ids[i], xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  return ad_cube_definition_add(db, c, error);
}

gboolean ad_session_save_calibration(AdDb *db, gint64 session_id, const AdCalib *calib,
                                     const char *cube_name, const char *const *cube_ids,
                                     const double *cube_xyz, size_t n_points, const double *uv,
                                     const double *residual_px, const double *clicked,
                                     const AdCalibrationSource *src, gint64 *ids,
                                     GError **error)
{
  g_return_val_if_fail(db && calib && cube_name && cube_ids && cube_xyz && uv && residual_px &&
                           src, FALSE);
  size_t nv = calib->n_cameras;
  AdSession *s = ad_session_get(db, session_id, error);
  if (!s)
    return FALSE;
  ad_session_free(s);
  if (!ad_db_transaction_begin(db, error))
    return FALSE;
  GError *err = NULL;
  gint64 cube_id = cube_for(db, cube_name, cube_ids, cube_xyz, n_points, &err);
  gboolean ok = cube_id > 0;
  for (size_t c = 0; ok && c < nv; c++) {
    g_autoptr(AdCalibration) k = ad_calibration_new();
    k->camera_id = ad_camera_ensure(db, session_id, (int)c, src[c].label, src[c].width_px,
                                    src[c].height_px, &err);
    ok = k->camera_id > 0;
    if (!ok)
      break;
    k->cube_id = cube_id;
    k->image_path = g_strdup(src[c].image_path);
    k->image_frame = src[c].image_frame;
    const AdDltCamera *cam = &calib->cameras[c];
    k->n_params = ad_dlt_has_distortion(cam) ? 16 : 11;
    memcpy(k->dlt, cam->L, sizeof cam->L);
    memcpy(k->dlt + 11, cam->dist, sizeof cam->dist);
    k->rms_residual_px = calib->rms_px[c];
    k->error_3d_mm = isfinite(calib->rms_3d_m) ? 1e3 * calib->rms_3d_m : (double)NAN;
    k->points = g_array_new(FALSE, FALSE, sizeof(AdCalibrationPoint));
    for (size_t i = 0; i < n_points; i++) {
      const double *q = &uv[(i * nv + c) * 2];
      const double *e = clicked ? &clicked[(i * nv + c) * 2] : q;
      if (isfinite(q[0]) && isfinite(q[1])) {
        AdCalibrationPoint p = {(int)i, q[0], q[1], residual_px[i * nv + c], FALSE};
        g_array_append_val(k->points, p);
      } else if (isfinite(e[0]) && isfinite(e[1])) {
        AdCalibrationPoint p = {(int)i, e[0], e[1], NAN, TRUE};
        g_array_append_val(k->points, p);
      } else if (src[c].skipped && src[c].skipped[i]) {
        if (!k->skipped)
          k->skipped = g_array_new(FALSE, FALSE, sizeof(int));
        int index = (int)i;
        g_array_append_val(k->skipped, index);
      }
    }
    gint64 id = ad_calibration_add(db, k, &err);
    ok = id > 0;
    if (ids)
      ids[c] = id;
  }
  /* The clicks now are the calibration's: the drafts are older. */
  if (ok)
    ok = ad_calibration_draft_clear(db, session_id, &err);
  ok = ad_db_transaction_end(db, ok, ok ? &err : NULL);
  if (err)
    g_propagate_error(error, err);
  return ok;
}
