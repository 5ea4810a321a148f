/* ad-report-model.c — gathers the report's material from the store
 * (ad-report-model.h): the patient, session, cameras, trials with their
 * newest analysis, earlier sessions and reports. Reads only; the counts and
 * words about the measurement quality are worked out once, in
 * ad-report-quality.c, so that the sections only format them.
 */
#include "config.h"

#include "ad-report-model-private.h"

#include <glib/gi18n.h>

static void camera_free(gpointer data)
{
  AdReportCamera *c = data;
  ad_camera_free(c->camera);
  ad_calibration_free(c->calibration);
  g_free(c);
}

static void trial_free(gpointer data)
{
  AdReportTrial *t = data;
  ad_trial_free(t->trial);
  ad_analysis_record_free(t->analysis);
  if (t->exclusions)
    g_array_unref(t->exclusions);
  g_free(t->smoothing);
  g_free(t->options);
  g_free(t->settings);
  g_free(t->shoulder);
  g_free(t);
}

static void earlier_free(gpointer data)
{
  AdReportEarlier *e = data;
  g_free(e->session_date);
  g_free(e->trial_label);
  ad_analysis_record_free(e->analysis);
  g_free(e);
}

void ad_report_model_free(AdReportModel *m)
{
  if (!m)
    return;
  ad_patient_free(m->patient);
  ad_session_free(m->session);
  g_clear_pointer(&m->cameras, g_ptr_array_unref);
  g_clear_pointer(&m->statics, g_ptr_array_unref);
  g_clear_pointer(&m->trials, g_ptr_array_unref);
  g_clear_pointer(&m->earlier, g_ptr_array_unref);
  g_clear_pointer(&m->reports, g_ptr_array_unref);
  g_free(m);
}

/* The newest analysis of a trial with its series, or NULL (no error) when
 * it has none. */
static AdAnalysisRecord *newest_analysis(AdDb *db, gint64 trial_id, gboolean *failed,
                                         GError **error)
{
  g_autoptr(GPtrArray) list = ad_analysis_list(db, trial_id, error);
  *failed = list == NULL;
  if (!list || list->len == 0)
    return NULL;
  const AdAnalysisRecord *head = list->pdata[0];
  AdAnalysisRecord *a = ad_analysis_get(db, head->id, error);
  *failed = a == NULL;
  return a;
}

static AdReportTrial *load_trial(AdDb *db, AdTrial *trial, const GPtrArray *cameras,
                                 GError **error)
{
  AdReportTrial *t = g_new0(AdReportTrial, 1);
  t->trial = trial;
  gboolean failed = FALSE;
  if (trial->kind == AD_TRIAL_DYNAMIC)
    t->analysis = newest_analysis(db, trial->id, &failed, error);
  if (failed || !ad_report_count_points(db, t, cameras, error)) {
    trial_free(t);
    return NULL;
  }
  if (t->analysis) {
    ad_report_describe_options(t);
    ad_report_count_frames(t);
    t->exclusions = ad_analysis_exclusions_get(db, t->analysis->id, error);
    if (!t->exclusions) {
      trial_free(t);
      return NULL;
    }
  }
  return t;
}

static gboolean chosen(const gint64 *ids, gsize n, gint64 id)
{
  for (gsize i = 0; i < n; i++)
    if (ids[i] == id)
      return TRUE;
  return FALSE;
}

/* Dynamic trials of the patient's earlier sessions with the label of one
 * of the reported trials, each with its newest analysis; those without
 * one are counted (m->earlier_unanalysed). */
static gboolean load_earlier(AdDb *db, AdReportModel *m, GError **error)
{
  g_autoptr(GPtrArray) sessions = ad_session_list(db, m->patient->id, error);
  if (!sessions)
    return FALSE;
  /* ad_session_list gives the latest first: walk backwards, oldest first. */
  for (guint i = sessions->len; i-- > 0;) {
    const AdSession *s = sessions->pdata[i];
    if (s->id == m->session->id || g_strcmp0(s->date, m->session->date) > 0 ||
        (g_strcmp0(s->date, m->session->date) == 0 && s->id > m->session->id))
      continue;
    g_autoptr(GPtrArray) trials = ad_trial_list(db, s->id, error);
    if (!trials)
      return FALSE;
    for (guint k = 0; k < trials->len; k++) {
      const AdTrial *tr = trials->pdata[k];
      gboolean same = FALSE;
      for (guint j = 0; j < m->trials->len && !same; j++) {
        const AdReportTrial *mine = m->trials->pdata[j];
        same = tr->kind == AD_TRIAL_DYNAMIC && tr->label && mine->trial->label &&
               g_utf8_collate(tr->label, mine->trial->label) == 0;
      }
      if (!same)
        continue;
      gboolean failed = FALSE;
      AdAnalysisRecord *a = newest_analysis(db, tr->id, &failed, error);
      if (failed)
        return FALSE;
      if (!a) {
        m->earlier_unanalysed++;
        continue;
      }
      AdReportEarlier *e = g_new0(AdReportEarlier, 1);
      e->session_date = g_strdup(s->date);
      e->session_id = s->id;
      e->trial_label = g_strdup(tr->label);
      e->analysis = a;
      g_ptr_array_add(m->earlier, e);
    }
  }
  return TRUE;
}

static gboolean load_cameras(AdDb *db, AdReportModel *m, GError **error)
{
  g_autoptr(GPtrArray) cams = ad_camera_list(db, m->session->id, error);
  if (!cams)
    return FALSE;
  for (guint i = 0; i < cams->len; i++) {
    AdReportCamera *c = g_new0(AdReportCamera, 1);
    c->camera = g_steal_pointer(&cams->pdata[i]);
    g_ptr_array_add(m->cameras, c);
    GError *local = NULL;
    c->calibration = ad_calibration_latest(db, c->camera->id, &local);
    if (!c->calibration && !g_error_matches(local, AD_DB_ERROR, AD_DB_ERROR_NOT_FOUND)) {
      g_propagate_error(error, local);
      return FALSE;
    }
    g_clear_error(&local);
  }
  return TRUE;
}

static gboolean load_trials(AdDb *db, AdReportModel *m, const gint64 *ids, gsize n_ids,
                            GError **error)
{
  for (gsize i = 0; i < n_ids; i++) {
    g_autoptr(AdTrial) t = ad_trial_get(db, ids[i], error);
    if (!t)
      return FALSE;
    if (t->session_id != m->session->id || t->kind != AD_TRIAL_DYNAMIC) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  t->kind != AD_TRIAL_DYNAMIC
                      /* Translators: %lld is a trial id */
                      ? _("Trial %lld is a static trial: only dynamic trials have results.")
                      /* Translators: trial id, session id */
                      : _("Trial %lld is not a trial of session %lld."),
                  (long long)ids[i], (long long)m->session->id);
      return FALSE;
    }
  }
  g_autoptr(GPtrArray) trials = ad_trial_list(db, m->session->id, error);
  if (!trials)
    return FALSE;
  /* Numbered as the window lists them: by kind, in the session's order
   * (the store's ids run across sessions: "Trial 3" and "Trial 4" for a
   * session's only two trials, look11's tour). */
  g_autofree guint *number = g_new(guint, trials->len + 1);
  g_autofree gboolean *only = g_new(gboolean, trials->len + 1);
  for (guint i = 0; i < trials->len; i++)
    number[i] = ad_trial_place(trials->pdata[i], trials, &only[i]);
  for (guint i = 0; i < trials->len; i++) {
    AdTrial *tr = trials->pdata[i];
    gboolean is_static = tr->kind == AD_TRIAL_STATIC;
    if (!is_static && n_ids > 0 && !chosen(ids, n_ids, tr->id))
      continue;
    trials->pdata[i] = NULL;
    AdReportTrial *t = load_trial(db, tr, m->cameras, error);
    if (!t)
      return FALSE;
    t->number = number[i];
    t->only_of_kind = only[i];
    if (is_static) {
      g_ptr_array_add(m->statics, t);
    } else if (t->analysis) {
      g_ptr_array_add(m->trials, t);
    } else if (n_ids > 0) {
      g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                  /* Translators: %lld is a trial id */
                  _("Trial %lld has no analysis yet: analyse it before writing the report."),
                  (long long)tr->id);
      trial_free(t);
      return FALSE;
    } else {
      trial_free(t);
    }
  }
  if (m->trials->len == 0) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID,
                /* Translators: %lld is a session id */
                _("Session %lld has no analysis yet: analyse a dynamic trial before writing "
                  "the report."),
                (long long)m->session->id);
    return FALSE;
  }
  return TRUE;
}

AdReportModel *ad_report_model_load(AdDb *db, gint64 session_id, const gint64 *trial_ids,
                                    gsize n_trial_ids, GError **error)
{
  g_autoptr(AdReportModel) m = g_new0(AdReportModel, 1);
  m->cameras = g_ptr_array_new_with_free_func(camera_free);
  m->statics = g_ptr_array_new_with_free_func(trial_free);
  m->trials = g_ptr_array_new_with_free_func(trial_free);
  m->earlier = g_ptr_array_new_with_free_func(earlier_free);
  m->session = ad_session_get(db, session_id, error);
  if (!m->session)
    return NULL;
  m->patient = ad_patient_get(db, m->session->patient_id, error);
  if (!m->patient || !load_cameras(db, m, error) ||
      !load_trials(db, m, trial_ids, n_trial_ids, error) || !load_earlier(db, m, error))
    return NULL;
  m->reports = ad_report_list(db, session_id, error);
  if (!m->reports)
    return NULL;
  return g_steal_pointer(&m);
}
