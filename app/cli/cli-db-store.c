/* cli-db-store.c — what the engine commands keep in the store when they
 * are given a session or a trial (issue 5): `calibrate --session ID` saves
 * the cameras, the cube and each camera's DLT calibration with its clicked
 * points; `analyse --trial ID` saves the analysis with its time series and
 * peak values. Files are written as before; the store gets the same
 * numbers, in one transaction per command. */
#include "cli-db.h"

#include "config.h"

#include "armdyn/analysis.h"
#include "armdyn/forward_kinematics.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

gint64 ad_cli_db_camera(AdDb *db, gint64 session_id, int index, const char *label,
                         GError **error)
{
  return ad_camera_ensure(db, session_id, index, label, 0, 0, error);
}

int ad_cli_db_store_calibration(const AdCliGlobal *g, const char *command, gint64 session_id,
                                const AdCalib *calib, const char *cube_path,
                                const AdPointTable *cube, const double *uv_all,
                                const double *res_all)
{
  AdDb *db = ad_cli_db_open(command, g, AD_DB_OPEN_DEFAULT);
  if (!db)
    return 1;
  GError *err = NULL;
  size_t nv = calib->n_cameras;
  gint64 ids[AD_CALIB_MAX_CAMERAS] = {0};
  AdCalibrationSource src[AD_CALIB_MAX_CAMERAS];
  for (size_t c = 0; c < nv; c++)
    src[c] = (AdCalibrationSource){calib->view[c], calib->view[c], -1, 0, 0, NULL};
  gboolean ok = ad_session_save_calibration(db, session_id, calib, cube_path,
                                            (const char *const *)cube->ids, cube->xyz, cube->n,
                                            uv_all, res_all, NULL, src, ids, &err);
  int rc = 0;
  if (!ok) {
    rc = ad_cli_db_fail(command, db, NULL, err);
  } else {
    for (size_t c = 0; c < nv; c++)
      /* TRANSLATORS: camera number, calibration id, session id */
      printf(_("camera %zu: calibration %lld saved in session %lld\n"), c + 1, (long long)ids[c],
             (long long)session_id);
  }
  g_clear_error(&err);
  ad_db_close(db);
  return rc;
}

int ad_cli_db_store_analysis(const AdCliGlobal *g, const char *command, gint64 trial_id,
                             const AdAnalysis *a, const AdUncResult *bands, int argc,
                             char **argv)
{
  AdDb *db = ad_cli_db_open(command, g, AD_DB_OPEN_DEFAULT);
  if (!db)
    return 1;
  GError *err = NULL;
  AdTrial *trial = ad_trial_get(db, trial_id, &err);
  if (!trial) {
    int rc = ad_cli_db_fail(command, db, NULL, err);
    g_clear_error(&err);
    ad_db_close(db);
    return rc;
  }
  ad_trial_free(trial);
  /* The options as given, one per line, so the run can be repeated. */
  GString *params = g_string_new(NULL);
  for (int i = 1; i < argc; i++)
    g_string_append_printf(params, "%s%s", argv[i],
                           i + 1 < argc && argv[i + 1][0] != '-' ? "=" : "\n");
  g_autoptr(AdAnalysisRecord) r = ad_analysis_record_from_run(a, trial_id, params->str);
  g_string_free(params, TRUE);
  if (bands) {
    ad_analysis_record_add_bands(r, a, bands);
    ad_analysis_record_describe_bands(r, bands);
  }
  gint64 id = ad_analysis_add(db, r, &err);
  int rc = 0;
  if (!id)
    rc = ad_cli_db_fail(command, db, NULL, err);
  else
    /* TRANSLATORS: analysis id, trial id */
    printf(_("analysis %lld saved with trial %lld\n"), (long long)id, (long long)trial_id);
  g_clear_error(&err);
  ad_db_close(db);
  return rc;
}

/* ---- reconstruct --trial ------------------------------------------------ */

/* The trial, its protocol and its session's cameras (index order). */
typedef struct {
  AdTrial *trial;
  AdMarkerProtocol *protocol;
  GPtrArray *cameras;
} TrialContext;

static void context_clear(TrialContext *t)
{
  ad_trial_free(t->trial);
  ad_marker_protocol_free(t->protocol);
  if (t->cameras)
    g_ptr_array_unref(t->cameras);
}

static gboolean context_load(AdDb *db, gint64 trial_id, TrialContext *t, GError **error)
{
  memset(t, 0, sizeof *t);
  t->trial = ad_trial_get(db, trial_id, error);
  if (!t->trial)
    return FALSE;
  t->protocol = t->trial->protocol_id
                    ? ad_marker_protocol_get(db, t->trial->protocol_id, error)
                    : ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, error);
  if (!t->protocol)
    return FALSE;
  t->cameras = ad_camera_list(db, t->trial->session_id, error);
  return t->cameras != NULL;
}

int ad_cli_db_load_calibration(const AdCliGlobal *g, const char *command, gint64 trial_id,
                               AdCalib *calib)
{
  AdDb *db = ad_cli_db_open(command, g, AD_DB_OPEN_DEFAULT);
  if (!db)
    return 1;
  GError *err = NULL;
  AdTrial *t = ad_trial_get(db, trial_id, &err);
  gboolean ok = t && ad_session_load_calib(db, t->session_id, calib, &err);
  int rc = ok ? 0 : ad_cli_db_fail(command, db, NULL, err);
  ad_trial_free(t);
  g_clear_error(&err);
  ad_db_close(db);
  return rc;
}

static const char *marker_label(const AdMarkerProtocol *p, int index)
{
  for (guint i = 0; i < p->markers->len; i++)
    if (g_array_index(p->markers, AdProtocolMarker, i).index == index)
      return g_array_index(p->markers, AdProtocolMarker, i).label;
  return NULL;
}

int ad_cli_db_load_tracks(const AdCliGlobal *g, const char *command, gint64 trial_id,
                          AdTrack **tracks, size_t max, size_t *n_tracks, double *rate_hz)
{
  AdDb *db = ad_cli_db_open(command, g, AD_DB_OPEN_DEFAULT);
  if (!db)
    return 1;
  GError *err = NULL;
  TrialContext t;
  gboolean ok = context_load(db, trial_id, &t, &err);
  *n_tracks = 0;
  if (ok)
    *rate_hz = t.trial->frame_rate_hz;
  for (guint c = 0; ok && c < t.cameras->len && c < max; c++) {
    const AdCamera *cam = t.cameras->pdata[c];
    GArray *pts = ad_points_get(db, trial_id, cam->id, &err);
    ok = pts != NULL;
    if (!ok)
      break;
    /* The core's track, allocated as ad_track_free() expects. */
    AdTrack *tr = calloc(1, sizeof *tr);
    size_t n = pts->len;
    tr->frame = malloc((n ? n : 1) * sizeof *tr->frame);
    tr->marker = calloc(n ? n : 1, sizeof *tr->marker);
    tr->uv = malloc((n ? n : 1) * 2 * sizeof *tr->uv);
    tr->lines = calloc(n ? n : 1, sizeof *tr->lines);
    gchar *name = g_strdup_printf("%s: trial %lld, camera %u", ad_db_get_path(db),
                                  (long long)trial_id, c + 1);
    tr->name = strdup(name);
    g_free(name);
    for (guint i = 0; i < n; i++) {
      const AdPoint *p = &g_array_index(pts, AdPoint, i);
      const char *label = marker_label(t.protocol, p->marker_index);
      if (p->occluded)
        continue; /* a gap, as a missing row in a track file */
      if (!label) {
        g_set_error(&err, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                    _("trial %lld: marker %d is not in protocol %s."), (long long)trial_id,
                    p->marker_index, t.protocol->name);
        ok = FALSE;
        break;
      }
      tr->frame[tr->n] = p->frame;
      tr->marker[tr->n] = strdup(label);
      tr->uv[2 * tr->n] = p->u_px;
      tr->uv[2 * tr->n + 1] = p->v_px;
      tr->n++;
    }
    g_array_unref(pts);
    tracks[(*n_tracks)++] = tr;
  }
  int rc = ok ? 0 : ad_cli_db_fail(command, db, NULL, err);
  context_clear(&t);
  g_clear_error(&err);
  ad_db_close(db);
  return rc;
}

int ad_cli_db_store_tracks(const AdCliGlobal *g, const char *command, gint64 trial_id,
                           AdTrack *const *tracks, size_t n_tracks)
{
  AdDb *db = ad_cli_db_open(command, g, AD_DB_OPEN_DEFAULT);
  if (!db)
    return 1;
  GError *err = NULL;
  TrialContext t;
  gboolean ok = context_load(db, trial_id, &t, &err) && ad_db_transaction_begin(db, &err);
  gsize saved = 0;
  if (ok) {
    for (size_t c = 0; ok && c < n_tracks; c++) {
      const AdTrack *tr = tracks[c];
      gint64 cam = ad_cli_db_camera(db, t.trial->session_id, (int)c, tr->name, &err);
      ok = cam > 0;
      AdPoint *pts = g_new(AdPoint, tr->n ? tr->n : 1);
      for (size_t r = 0; ok && r < tr->n; r++) {
        int index = -1;
        for (guint m = 0; m < t.protocol->markers->len && index < 0; m++)
          if (strcmp(g_array_index(t.protocol->markers, AdProtocolMarker, m).label,
                     tr->marker[r]) == 0)
            index = g_array_index(t.protocol->markers, AdProtocolMarker, m).index;
        if (index < 0) {
          g_set_error(&err, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                      _("%s:%ld: marker %s is not in protocol %s."), tr->name, tr->lines[r],
                      tr->marker[r], t.protocol->name);
          ok = FALSE;
          break;
        }
        pts[r] = (AdPoint){index, (int)tr->frame[r], tr->uv[2 * r], tr->uv[2 * r + 1],
                           AD_POINT_TRACKED, FALSE, FALSE};
      }
      if (ok)
        ok = ad_points_set_many(db, trial_id, cam, pts, tr->n, &err);
      saved += ok ? tr->n : 0;
      g_free(pts);
    }
    ok = ad_db_transaction_end(db, ok, &err);
  }
  int rc = 0;
  if (!ok)
    rc = ad_cli_db_fail(command, db, NULL, err);
  else
    /* TRANSLATORS: number of points, trial id */
    printf(_("%zu digitised points saved with trial %lld\n"), saved, (long long)trial_id);
  context_clear(&t);
  g_clear_error(&err);
  ad_db_close(db);
  return rc;
}
