/* ad-trial-reconstruct.c — the store's digitised points of a trial to 3D
 * markers (ad-trial-analyse.h): the session's latest calibration of each
 * camera, then every camera's points reconstructed by least squares over
 * the cameras (core reconstruct.c).
 *
 * Pipeline position: the first stage of ad_trial_analyse, through
 * ad_trial_markers_3d (ad-trial-markers.c, which takes imported markers
 * as they are), before ad_analysis_run; the 2D observations it returns
 * feed the uncertainty bands (ad-trial-unc.c). */
#include "ad-trial-analyse.h"

#include "ad-camera.h"
#include "ad-points.h"
#include "ad-protocol.h"
#include "ad-session.h"
#include "ad-trial.h"

#include "armdyn/reconstruct.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

/* The session as its messages name it: its day (ISO, as the store and the
 * command line write it), not the store's id ("session 7", look21). */
static gchar *session_day(AdDb *db, gint64 session_id)
{
  g_autoptr(AdSession) s = ad_session_get(db, session_id, NULL);
  return s && s->date ? g_strdup(s->date) : g_strdup_printf("%lld", (long long)session_id);
}

gboolean ad_session_load_calib(AdDb *db, gint64 session_id, AdCalib *calib, GError **error)
{
  ad_calib_init(calib);
  g_autoptr(GPtrArray) cams = ad_camera_list(db, session_id, error);
  if (!cams)
    return FALSE;
  for (guint c = 0; c < cams->len && c < AD_CALIB_MAX_CAMERAS; c++) {
    const AdCamera *cam = cams->pdata[c];
    g_autoptr(AdCalibration) k = ad_calibration_latest(db, cam->id, error);
    if (!k) {
      g_autofree gchar *day = session_day(db, session_id);
      /* Translators: a camera's number from 1, the session's day (YYYY-MM-DD) */
      g_prefix_error(error, _("camera %u of the session of %s is not calibrated: "), c + 1, day);
      return FALSE;
    }
    memcpy(calib->cameras[c].L, k->dlt, sizeof calib->cameras[c].L);
    for (int j = 0; j < 5; j++)
      calib->cameras[c].dist[j] = k->n_params == 16 ? k->dlt[11 + j] : 0.0;
    calib->rms_px[c] = k->rms_residual_px;
    calib->n_cameras = c + 1;
  }
  if (calib->n_cameras < 2) {
    g_autofree gchar *day = session_day(db, session_id);
    /* Translators: the session's day (YYYY-MM-DD), its calibrated cameras */
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                _("the session of %s has %zu calibrated cameras; reconstruction needs two."), day,
                calib->n_cameras);
    return FALSE;
  }
  return TRUE;
}

/* The trial as every screen names it ("Dynamic trial 2: reach"): the
 * store's id ("trial 6") meant nothing to the user (look19, look20). */
static gchar *title_of(AdDb *db, const AdTrial *t)
{
  g_autoptr(GPtrArray) trials = ad_trial_list(db, t->session_id, NULL);
  return ad_trial_title(t, trials);
}

AdTrc *ad_trial_reconstruct(AdDb *db, gint64 trial_id, const AdCalib *calib, GError **error)
{
  return ad_trial_reconstruct_uv(db, trial_id, calib, NULL, error);
}

AdTrc *ad_trial_reconstruct_uv(AdDb *db, gint64 trial_id, const AdCalib *calib, double **uv_out,
                               GError **error)
{
  if (uv_out)
    *uv_out = NULL;
  g_autoptr(AdTrial) t = ad_trial_get(db, trial_id, error);
  if (!t)
    return NULL;
  g_autoptr(AdMarkerProtocol) p =
      t->protocol_id ? ad_marker_protocol_get(db, t->protocol_id, error)
                     : ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, error);
  if (!p)
    return NULL;
  g_autoptr(GPtrArray) cams = ad_camera_list(db, t->session_id, error);
  if (!cams)
    return NULL;
  size_t nc = MIN(calib->n_cameras, cams->len), nm = p->markers->len;
  GArray *pts[AD_CALIB_MAX_CAMERAS] = {0};
  int max_frame = -1;
  gboolean ok = TRUE;
  for (size_t c = 0; ok && c < nc; c++) {
    pts[c] = ad_points_get(db, trial_id, ((AdCamera *)cams->pdata[c])->id, error);
    ok = pts[c] != NULL;
    for (guint i = 0; ok && i < pts[c]->len; i++)
      max_frame = MAX(max_frame, g_array_index(pts[c], AdPoint, i).frame);
  }
  AdTrc *trc = NULL;
  double *uv = NULL;
  if (ok && max_frame < 0) {
    g_autofree gchar *title = title_of(db, t);
    /* Translators: the trial's title ("Static trial: standing") */
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("%s has no digitised points."), title);
    ok = FALSE;
  }
  size_t nf = (size_t)max_frame + 1;
  if (ok) {
    trc = ad_trc_new(nf, nm, t->frame_rate_hz);
    uv = g_try_new(double, nf * nm * nc * 2);
    if (!trc || !uv) {
      g_autofree gchar *title = title_of(db, t);
      /* Translators: the trial's title ("Static trial: standing") */
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, _("%s: out of memory."), title);
      ok = FALSE;
    }
  }
  for (size_t m = 0; ok && m < nm; m++)
    ad_trc_set_name(trc, m, g_array_index(p->markers, AdProtocolMarker, m).label);
  for (size_t i = 0; ok && i < nf * nm * nc * 2; i++)
    uv[i] = NAN;
  for (size_t c = 0; ok && c < nc; c++)
    for (guint i = 0; ok && i < pts[c]->len; i++) {
      const AdPoint *q = &g_array_index(pts[c], AdPoint, i);
      size_t m = 0;
      while (m < nm && g_array_index(p->markers, AdProtocolMarker, m).index != q->marker_index)
        m++;
      if (m == nm) {
        g_autofree gchar *title = title_of(db, t);
        /* Translators: the trial's title, a marker's number, the protocol's name */
        g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                    _("%s: marker %d is not in protocol %s."), title, q->marker_index, p->name);
        ok = FALSE;
      } else if (!q->occluded) {
        double *o = uv + (((size_t)q->frame * nm + m) * nc + c) * 2;
        o[0] = q->u_px;
        o[1] = q->v_px;
      }
    }
  AdError err;
  if (ok && ad_recon_trial(trc, NULL, NULL, calib->cameras, nc, uv, NULL, &err) != AD_OK) {
    g_autofree gchar *title = title_of(db, t);
    /* the same message as a failed analysis (ad-trial-analyse.c) */
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, C_("analysis failed", "%s — %s"), title,
                err.message);
    ok = FALSE;
  }
  for (size_t c = 0; c < nc; c++)
    if (pts[c])
      g_array_unref(pts[c]);
  if (ok && uv_out)
    *uv_out = g_steal_pointer(&uv);
  g_free(uv);
  if (!ok) {
    ad_trc_free(trc);
    return NULL;
  }
  return trc;
}
