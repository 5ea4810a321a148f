/* ad-report-model.c — gathers the report's material from the store
 * (ad-report-model.h). Reads only; the counts and words about the
 * measurement quality are worked out here once, so that the sections only
 * format them.
 */
#include "config.h"

#include "ad-report-model.h"

#include "ad-report-format.h"

#include "armdyn/analysis.h"
#include "armdyn/invdyn.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

AdReportVerdict ad_report_calibration_verdict(double error_3d_mm)
{
  if (!isfinite(error_3d_mm))
    return AD_REPORT_VERDICT_UNKNOWN;
  if (error_3d_mm <= AD_REPORT_CALIB_GOOD_MM)
    return AD_REPORT_VERDICT_GOOD;
  if (error_3d_mm <= AD_REPORT_CALIB_ACCEPTABLE_MM)
    return AD_REPORT_VERDICT_ACCEPTABLE;
  return AD_REPORT_VERDICT_RECALIBRATE;
}

const AdSeries *ad_report_find_series(const AdAnalysisRecord *a, const char *name)
{
  if (!a)
    return NULL;
  for (guint i = 0; i < a->series->len; i++) {
    const AdSeries *s = a->series->pdata[i];
    if (g_strcmp0(s->name, name) == 0)
      return s;
  }
  return NULL;
}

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

/* The value of option `key` in an analysis' "key=value" lines, or NULL;
 * a flag without a value gives "". */
gchar *ad_report_parameter(const char *parameters, const char *key)
{
  if (!parameters)
    return NULL;
  g_auto(GStrv) lines = g_strsplit(parameters, "\n", -1);
  size_t n = strlen(key);
  for (char **l = lines; *l; l++) {
    if (strncmp(*l, key, n) == 0 && ((*l)[n] == '=' || (*l)[n] == '\0'))
      return g_strdup((*l)[n] == '=' ? *l + n + 1 : "");
  }
  return NULL;
}

/* The smoothing in words and the options that change the numbers, from
 * the options the analysis was run with (cli-db-store.c keeps them). */
static void describe_options(AdReportTrial *t)
{
  const char *params = t->analysis->parameters;
  g_autofree gchar *cutoff = ad_report_parameter(params, "--cutoff");
  g_autofree gchar *smoother = ad_report_parameter(params, "--smoother");
  g_autofree gchar *spline = ad_report_parameter(params, "--spline");
  g_autofree gchar *kinematics = ad_report_parameter(params, "--kinematics");
  if (g_strcmp0(kinematics, "rts") == 0) {
    /* The joint-space smoother: no spline or filter on the markers. */
    t->smoothing = cutoff && *cutoff
                       /* Translators: %s is a frequency as typed, e.g. "6" */
                       ? g_strdup_printf(_("fixed cut-off at %s Hz, joint-space Kalman smoother"),
                                         cutoff)
                       : g_strdup(_("joint-space Kalman smoother, cut-offs chosen "
                                    "automatically from the data"));
  } else if (cutoff && *cutoff) {
    gboolean bw = g_strcmp0(smoother, "butterworth") == 0;
    t->smoothing = g_strdup_printf(
        bw ? _("fixed cut-off at %s Hz, zero-lag Butterworth filter")
           /* Translators: %s is a frequency as typed, e.g. "15" */
           : _("fixed cut-off at %s Hz, smoothing spline"),
        cutoff);
  } else {
    t->smoothing = g_strdup(g_strcmp0(spline, "cubic") == 0
                                ? _("cubic spline, cut-off chosen automatically from the data")
                                : _("quintic spline, cut-off chosen automatically from the data"));
  }
  g_autofree gchar *effective = ad_report_parameter(params, "cutoff-effective-hz");
  double lo, hi;
  char *end;
  if (effective && (lo = g_ascii_strtod(effective, &end), end != effective) &&
      (hi = g_ascii_strtod(end, NULL), isfinite(lo) && isfinite(hi))) {
    g_autofree gchar *l = ad_report_number(lo, 1), *h = ad_report_number(hi, 1);
    /* The joint-space smoother's are one per joint coordinate, the lowest
     * that of a joint that hardly moved (0.2 Hz, its search's floor): "the
     * effective cut-off 0.2 Hz" read as the whole movement smoothed so. */
    gchar *s = g_strcmp0(kinematics, "rts") == 0
                   /* Translators: the smoothing in words, then the range of the
                    * joint-space smoother's cut-offs, one per joint coordinate, Hz */
                   ? g_strdup_printf(_("%s (equivalent cut-off of each joint coordinate "
                                       "between %s and %s Hz)"),
                                     t->smoothing, l, h)
                   /* Translators: the smoothing in words, then the range of the
                    * effective cut-off frequencies, Hz */
                   : g_strdup_printf(_("%s (effective cut-off %s–%s Hz)"), t->smoothing, l, h);
    g_free(t->smoothing);
    t->smoothing = s;
  }
  static const char *const keys[] = {"--anthropometry", "--kinematics", "--sex", "--side",
                                     "--cutoff", "--smoother", "--spline", "--max-gap",
                                     "--neutral", "shoulder-centre"};
  GString *s = g_string_new(NULL);
  for (size_t k = 0; k < G_N_ELEMENTS(keys); k++) {
    g_autofree gchar *v = ad_report_parameter(params, keys[k]);
    if (!v)
      continue;
    g_string_append_printf(s, "%s%s%s%s", s->len ? " " : "", keys[k], *v ? " " : "", v);
  }
  t->options = g_string_free(s, FALSE);
  t->settings = ad_report_settings_words(params);
}

/* Frames without a result and frames flagged near-singular, from the
 * analysis' series (excluded frames are NAN in every torque). */
static void count_frames(AdReportTrial *t)
{
  const AdSeries *torque = ad_report_find_series(t->analysis, "T10x1");
  const AdSeries *rcond = ad_report_find_series(t->analysis, "rcond");
  const AdSeries *flag = ad_report_find_series(t->analysis, "near_singular");
  if (!torque && t->analysis->series->len > 0)
    torque = t->analysis->series->pdata[0];
  if (!torque)
    return;
  t->frames = (int)torque->n_samples;
  for (gsize i = 0; i < torque->n_samples; i++) {
    gboolean valid = isfinite(torque->samples[i]);
    if (!valid)
      t->excluded++;
    if (flag && i < flag->n_samples)
      t->near_singular += flag->samples[i] > 0.5;
    else if (valid && rcond && i < rcond->n_samples && isfinite(rcond->samples[i]))
      /* The stricter of the two solvers' bars (invdyn.h). */
      t->near_singular += rcond->samples[i] < AD_INVDYN_RCOND_MIN_FAST;
  }
}

static gboolean count_points(AdDb *db, AdReportTrial *t, const GPtrArray *cameras,
                             GError **error)
{
  g_autoptr(AdMarkerProtocol) protocol =
      t->trial->protocol_id ? ad_marker_protocol_get(db, t->trial->protocol_id, error)
                            : ad_marker_protocol_get_by_name(db, AD_DEFAULT_PROTOCOL_NAME, error);
  if (!protocol)
    return FALSE;
  for (guint i = 0; i < protocol->markers->len; i++) {
    const AdProtocolMarker *mk = &g_array_index(protocol->markers, AdProtocolMarker, i);
    if (t->trial->kind == AD_TRIAL_STATIC || mk->dynamic)
      t->n_markers++;
  }
  AdReportPointCounts *c = &t->points;
  /* static trial: cameras seeing each marker in each frame (issue 9) */
  gsize n_mk = protocol->markers->len, n_fr = (gsize)MAX(t->trial->frame_count, 0);
  gboolean is_static = t->trial->kind == AD_TRIAL_STATIC;
  g_autofree guint8 *seen = is_static ? g_new0(guint8, n_mk * n_fr + 1) : NULL;
  for (guint k = 0; k < cameras->len; k++) {
    const AdReportCamera *cam = cameras->pdata[k];
    g_autoptr(GArray) pts = ad_points_get(db, t->trial->id, cam->camera->id, error);
    if (!pts)
      return FALSE;
    for (guint i = 0; i < pts->len; i++) {
      const AdPoint *p = &g_array_index(pts, AdPoint, i);
      if (seen && !p->occluded && !p->uncertain && p->marker_index >= 0 &&
          (gsize)p->marker_index < n_mk && p->frame >= 0 && (gsize)p->frame < n_fr)
        seen[(gsize)p->marker_index * n_fr + (gsize)p->frame]++;
      if (p->occluded)
        c->occluded++;
      else if (p->source == AD_POINT_MANUAL)
        c->manual++;
      else if (p->source == AD_POINT_TRACKED)
        c->tracked++;
      else
        c->predicted++;
    }
  }
  /* the fewest frames of two views over the markers digitised at all (as the static trial's
   * average counts them, static_trial.c) */
  for (gsize m = 0; seen && m < n_mk; m++) {
    int two = 0, any = 0;
    for (gsize f = 0; f < n_fr; f++) {
      two += seen[m * n_fr + f] >= 2;
      any |= seen[m * n_fr + f] > 0;
    }
    if (any && (t->static_frames == 0 || two < t->static_frames))
      t->static_frames = two;
  }
  c->expected = (gint64)t->trial->frame_count * t->n_markers * (gint64)cameras->len;
  gint64 have = c->manual + c->tracked + c->predicted + c->occluded;
  c->missing = c->expected > have ? c->expected - have : 0;
  return TRUE;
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
  if (failed || !count_points(db, t, cameras, error)) {
    trial_free(t);
    return NULL;
  }
  if (t->analysis) {
    describe_options(t);
    count_frames(t);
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
 * of the reported trials, each with its newest analysis. */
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
      if (!a)
        continue;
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
  for (guint i = 0; i < trials->len; i++) {
    AdTrial *tr = trials->pdata[i];
    gboolean is_static = tr->kind == AD_TRIAL_STATIC;
    if (!is_static && n_ids > 0 && !chosen(ids, n_ids, tr->id))
      continue;
    trials->pdata[i] = NULL;
    AdReportTrial *t = load_trial(db, tr, m->cameras, error);
    if (!t)
      return FALSE;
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
