/* ad-trial-unc.c — the uncertainty bands of a trial analysed from the
 * store (issue 16; ad-trial-unc.h). For a digitised session the video
 * sources are propagated as `armdyn-cli` does for 2D input (core
 * ad_unc_run_2d): the stored 2D points of both trials with pixel noise,
 * each camera's DLT re-drawn from its stored clicks and cube (the
 * calibration source), besides the static trial and the anthropometry.
 * The pixel noise is measured on the points themselves: their reprojection
 * residual through the calibrated cameras, pooled over the cameras and both
 * trials with 2·(cameras seeing it) − 3 degrees of freedom per marker-frame
 * (the digitiser's or the tracker's quality); the calibration fit's own
 * residual when that cannot be computed. Imported 3D markers (or a
 * calibration without its clicks) get the 3D bands (ad_unc_run).
 *
 * Pipeline position: db, after ad_analysis_run in ad_trial_analyse.
 */
#include "ad-db-private.h"
#include "ad-trial-unc.h"

#include "ad-camera.h"
#include "ad-trial-analyse.h"

#include <math.h>
#include <string.h>

/* The cube points of cube `cube_id`: index → X (cube frame = lab). */
static GHashTable *cube_points(AdDb *db, gint64 cube_id)
{
  sqlite3_stmt *st = ad_db_stmt(db, "SELECT point_index, x_m, y_m, z_m FROM cube_points"
                                    " WHERE cube_id = ?1",
                                NULL);
  if (!st)
    return NULL;
  sqlite3_bind_int64(st, 1, cube_id);
  GHashTable *h = g_hash_table_new_full(g_direct_hash, g_direct_equal, NULL, g_free);
  while (sqlite3_step(st) == SQLITE_ROW) {
    AdVec3 *x = g_new(AdVec3, 1);
    *x = ad_v3(sqlite3_column_double(st, 1), sqlite3_column_double(st, 2),
               sqlite3_column_double(st, 3));
    g_hash_table_insert(h, GINT_TO_POINTER(sqlite3_column_int(st, 0)), x);
  }
  sqlite3_reset(st);
  return h;
}

/* What ad_unc_run_2d reads, and the buffers it points into. */
typedef struct {
  AdUnc2D in;
  AdVec3 *X[AD_UNC_MAX_CAMS];
  double *ctrl[AD_UNC_MAX_CAMS];
} Obs;

static void obs_clear(Obs *o)
{
  for (int c = 0; c < AD_UNC_MAX_CAMS; c++) {
    g_free(o->X[c]);
    g_free(o->ctrl[c]);
  }
}

/* Each camera's latest calibration's clicks with their cube points, and
 * the DLT model it was solved with; FALSE when a camera has none. */
static gboolean load_clicks(Obs *o, AdDb *db, gint64 session_id, const AdCalib *calib)
{
  g_autoptr(GPtrArray) cams = ad_camera_list(db, session_id, NULL);
  if (!cams || cams->len != calib->n_cameras)
    return FALSE;
  o->in.dlt_options = ad_dlt_default_options();
  for (guint c = 0; c < cams->len; c++) {
    g_autoptr(AdCalibration) k = ad_calibration_latest(db, ((AdCamera *)cams->pdata[c])->id, NULL);
    if (!k || !k->points || k->cube_id <= 0)
      return FALSE;
    GHashTable *cube = cube_points(db, k->cube_id);
    if (!cube)
      return FALSE;
    o->X[c] = g_new(AdVec3, k->points->len + 1);
    o->ctrl[c] = g_new(double, 2 * k->points->len + 1);
    size_t n = 0;
    for (guint i = 0; i < k->points->len; i++) {
      const AdCalibrationPoint *q = &g_array_index(k->points, AdCalibrationPoint, i);
      const AdVec3 *x = g_hash_table_lookup(cube, GINT_TO_POINTER(q->point_index));
      if (!x || q->excluded || !isfinite(q->u_px) || !isfinite(q->v_px))
        continue;
      o->X[c][n] = *x;
      o->ctrl[c][2 * n] = q->u_px;
      o->ctrl[c][2 * n + 1] = q->v_px;
      n++;
    }
    g_hash_table_destroy(cube);
    o->in.ctrl_X[c] = o->X[c];
    o->in.ctrl_uv[c] = o->ctrl[c];
    o->in.n_ctrl[c] = n;
    o->in.cams[c] = calib->cameras[c];
    /* The distortion terms the stored parameters hold (16: L12..L16). */
    if (k->n_params == 16) {
      const double *d = calib->cameras[c].dist;
      int radial = d[2] != 0.0 ? 3 : d[1] != 0.0 ? 2 : d[0] != 0.0 ? 1 : 0;
      o->in.dlt_options.n_radial = MAX(o->in.dlt_options.n_radial, radial);
      o->in.dlt_options.decentring |= d[3] != 0.0 || d[4] != 0.0;
    }
  }
  o->in.n_cams = cams->len;
  return TRUE;
}

/* Sums of the reprojection residual² and its degrees of freedom. */
static void reprojection(double *rss, double *dof, const AdTrc *t, const double *uv,
                         const AdCalib *calib)
{
  size_t nc = calib->n_cameras;
  for (size_t i = 0; i < t->n_frames * t->n_markers; i++) {
    if (!t->valid[i])
      continue;
    AdVec3 x = ad_trc_point(t, i / t->n_markers, i % t->n_markers);
    double r = 0.0;
    int seen = 0;
    for (size_t c = 0; c < nc; c++) {
      const double *o = uv + (i * nc + c) * 2;
      double u, v;
      if (!isfinite(o[0]) || !isfinite(o[1]))
        continue;
      ad_dlt_project(&calib->cameras[c], x, &u, &v);
      r += (u - o[0]) * (u - o[0]) + (v - o[1]) * (v - o[1]);
      seen++;
    }
    if (seen >= 2) {
      *rss += r;
      *dof += 2.0 * seen - 3.0;
    }
  }
}

/* Digitised trials whose cameras' calibrations hold their clicks: *o
 * loaded for ad_unc_run_2d (obs_clear it either way). */
static gboolean video_obs(Obs *o, AdDb *db, gint64 session_id, const AdCalib *calib,
                          const double *uv_s, const double *uv_d)
{
  memset(o, 0, sizeof *o);
  return calib && calib->n_cameras >= 2 && calib->n_cameras <= AD_UNC_MAX_CAMS && uv_s && uv_d &&
         load_clicks(o, db, session_id, calib);
}

struct AdTrialUncVideo {
  Obs o;
  const AdCalib *calib;
  const double *uv_s, *uv_d;
};

AdTrialUncVideo *ad_trial_uncertainty_video(AdDb *db, gint64 session_id, const AdCalib *calib,
                                            const double *uv_s, const double *uv_d)
{
  AdTrialUncVideo *v = g_new0(AdTrialUncVideo, 1);
  if (!video_obs(&v->o, db, session_id, calib, uv_s, uv_d)) {
    ad_trial_uncertainty_video_free(v);
    return NULL;
  }
  v->calib = calib;
  v->uv_s = uv_s;
  v->uv_d = uv_d;
  return v;
}

void ad_trial_uncertainty_video_free(AdTrialUncVideo *v)
{
  if (!v)
    return;
  obs_clear(&v->o);
  g_free(v);
}

AdUncResult *ad_trial_uncertainty_sources(const AdTrialUncVideo *v, const AdAnalysis *a,
                                          const AdTrc *st, const AdTrc *dy,
                                          const AdAnalysisOptions *opt, const AdUncOptions *uo,
                                          GError **error)
{
  AdUncOptions u2 = *uo;
  AdUncResult *u = NULL;
  AdError e;
  ad_error_clear(&e);
  if (!v) {
    /* imported markers, or no clicks to re-draw the calibration from: 3D */
    if (uo->sources & AD_UNC_CALIBRATION) {
      g_set_error_literal(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                          _("the calibration's error needs digitised trials and each camera's "
                            "calibration with its cube clicks"));
      return NULL;
    }
    if (ad_unc_run(&u, a, st, dy, opt, uo, &e) != AD_OK)
      g_set_error_literal(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, e.message);
    return u;
  }
  /* the video sources, whichever are asked for: pixel noise on the points */
  double rss = 0.0, dof = 0.0;
  reprojection(&rss, &dof, st, v->uv_s, v->calib);
  reprojection(&rss, &dof, dy, v->uv_d, v->calib);
  AdUnc2D in = v->o.in;
  for (size_t c = 0; c < in.n_cams; c++)
    in.sigma_px[c] = dof > 0.0 ? sqrt(rss / dof) : 0.0; /* 0: the fit's residual */
  in.static_uv = v->uv_s;
  in.dynamic_uv = v->uv_d;
  if (ad_unc_run_2d(&u, a, st, dy, &in, opt, &u2, &e) != AD_OK) {
    u = NULL;
    g_set_error_literal(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, e.message);
  }
  return u;
}

AdUncResult *ad_trial_uncertainty(AdDb *db, gint64 session_id, const AdCalib *calib,
                                  const AdAnalysis *a, const AdTrc *st, const AdTrc *dy,
                                  const double *uv_s, const double *uv_d,
                                  const AdAnalysisOptions *opt, const AdUncOptions *uo_in)
{
  AdUncOptions uo = *uo_in;
  /* the clicks loaded once: whether the session is digitised, and the
   * video sources' input */
  AdTrialUncVideo *v = ad_trial_uncertainty_video(db, session_id, calib, uv_s, uv_d);
  if (v)
    uo.sources |= AD_UNC_CALIBRATION;
  else
    uo.sources &= ~(unsigned)AD_UNC_CALIBRATION;
  AdUncResult *u = ad_trial_uncertainty_sources(v, a, st, dy, opt, &uo, NULL);
  ad_trial_uncertainty_video_free(v);
  if (!u && (uo.sources & AD_UNC_CALIBRATION)) {
    /* the 2D Monte Carlo failed: the 3D bands rather than none */
    uo.sources &= ~(unsigned)AD_UNC_CALIBRATION;
    if (ad_unc_run(&u, a, st, dy, opt, &uo, NULL) != AD_OK)
      u = NULL;
  }
  return u;
}
