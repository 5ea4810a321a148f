/* cli-stored-trial.c — analyse a stored trial (see cli-stored-trial.h). */
#include "cli.h"
#include "cli-stored-trial.h"

#include "ad-protocol.h"
#include "ad-trial-markers.h"
#include "ad-trial-unc.h"

#include <string.h>

static AdTrial *get_trial(AdDb *db, const char *cmd, gint64 id, AdTrialKind kind)
{
  GError *error = NULL;
  AdTrial *t = ad_trial_get(db, id, &error);
  if (!t) {
    ad_cli_db_fail(cmd, db, NULL, error);
    g_clear_error(&error);
    return NULL;
  }
  if (t->kind != kind) {
    ad_cli_error(cmd,
                 kind == AD_TRIAL_STATIC ? _("trial %lld is not a static trial (--static-trial)")
                                         : _("trial %lld is not a dynamic trial (--trial)"),
                 (long long)id);
    ad_trial_free(t);
    return NULL;
  }
  return t;
}

int ad_cli_stored_trial_load(const AdCliGlobal *g, const char *cmd, gint64 trial_id,
                             gint64 static_id, int protocol_given, AdAnalysisOptions *o,
                             AdCliStoredTrial *s, AdTrc **st, AdTrc **dy)
{
  memset(s, 0, sizeof *s);
  *st = *dy = NULL;
  if (!(s->db = ad_cli_db_open(cmd, g, AD_DB_OPEN_DEFAULT)))
    return 1;
  g_autoptr(AdTrial) t = get_trial(s->db, cmd, trial_id, AD_TRIAL_DYNAMIC);
  g_autoptr(AdTrial) ts = t ? get_trial(s->db, cmd, static_id, AD_TRIAL_STATIC) : NULL;
  if (!ts)
    return 1;
  if (ts->session_id != t->session_id) {
    ad_cli_error(cmd, _("trials %lld and %lld are of different sessions"), (long long)trial_id,
                 (long long)static_id);
    return 1;
  }
  s->session_id = t->session_id;
  GError *error = NULL;
  int rc = 0;
  if (!protocol_given && t->protocol_id > 0 &&
      !ad_marker_protocol_analysis_by_id(s->db, t->protocol_id, &o->protocol, &error))
    rc = ad_cli_db_fail(cmd, s->db, NULL, error);
  if (rc) {
    g_clear_error(&error);
    return rc;
  }
  *st = ad_trial_markers_3d(s->db, ts, &s->calib, &s->have_calib, &s->uv_s, &error);
  if (*st)
    *dy = ad_trial_markers_3d(s->db, t, &s->calib, &s->have_calib, &s->uv_d, &error);
  if (!*dy) {
    ad_trc_free(*st);
    *st = NULL;
    rc = ad_cli_db_fail(cmd, s->db, NULL, error);
    g_clear_error(&error);
    return rc;
  }
  return 0;
}

int ad_cli_stored_trial_unc_run(AdUncResult **out, const char *cmd, const AdCliUncOptions *u,
                                const AdCliStoredTrial *s, const AdAnalysis *a,
                                const AdTrc *st, const AdTrc *dy, const AdAnalysisOptions *o)
{
  /* the clicks loaded once: whether the trials are digitised (the
   * default sources), then the video sources' input */
  AdTrialUncVideo *v = s->have_calib ? ad_trial_uncertainty_video(s->db, s->session_id, &s->calib,
                                                                  s->uv_s, s->uv_d)
                                     : NULL;
  AdUncOptions uo;
  int rc = ad_cli_unc_options(cmd, u, v != NULL, &uo);
  if (rc) {
    ad_trial_uncertainty_video_free(v);
    return rc;
  }
  GError *error = NULL;
  *out = ad_trial_uncertainty_sources(v, a, st, dy, o, &uo, &error);
  ad_trial_uncertainty_video_free(v);
  if (!*out) {
    ad_cli_error(cmd, "%s", error ? error->message : "");
    g_clear_error(&error);
    return 1;
  }
  ad_cli_unc_print(*out, u);
  return 0;
}

void ad_cli_stored_trial_clear(AdCliStoredTrial *s)
{
  g_free(s->uv_s);
  g_free(s->uv_d);
  if (s->db)
    ad_db_close(s->db);
  memset(s, 0, sizeof *s);
}
