/* ad-analyse-job.c — the Analyse action's worker (see the header). */
#include "config.h"

#include "ad-analyse-job.h"

#include <glib/gi18n.h>

typedef struct {
  char *db_path;
  gint64 session_id;
  AdAnalysisOptions options;
  char *parameters; /* how it was run, stored with each analysis */
} AnalyseJob;

static void analyse_job_free(gpointer p)
{
  AnalyseJob *j = p;
  g_free(j->db_path);
  g_free(j->parameters);
  g_free(j);
}

AdAnalysisOptions ad_analyse_options_for(const AdPatient *patient)
{
  AdAnalysisOptions o = ad_analysis_default_options();
  o.mass_kg = patient->mass_kg;
  o.height_m = patient->height_m;
  o.sex = patient->sex;
  AdPatientSide s = patient->affected_side == AD_PATIENT_SIDE_LEFT ||
                            patient->affected_side == AD_PATIENT_SIDE_RIGHT
                        ? patient->affected_side
                        : patient->dominant_side;
  o.side = s == AD_PATIENT_SIDE_LEFT ? AD_SIDE_LEFT : AD_SIDE_RIGHT;
  return o;
}

static gboolean job_cancelled(gpointer job)
{
  return ad_job_is_cancelled(job);
}

static gpointer analyse_thread(AdJob *job, gpointer data, GError **error)
{
  AnalyseJob *j = data;
  g_autoptr(AdDb) db = ad_db_open(j->db_path, AD_DB_OPEN_DEFAULT, error);
  if (!db)
    return NULL;
  g_autoptr(GPtrArray) trials = ad_trial_list(db, j->session_id, error);
  if (!trials)
    return NULL;
  gint64 static_id = 0;
  guint n_dynamic = 0;
  for (guint i = 0; i < trials->len; i++) {
    const AdTrial *t = trials->pdata[i];
    if (t->kind == AD_TRIAL_STATIC)
      static_id = t->id; /* the latest static trial */
    else
      n_dynamic++;
  }
  if (!static_id || !n_dynamic) {
    g_set_error(error, AD_DB_ERROR, AD_DB_ERROR_INVALID, "%s",
                _("The session needs a static and a dynamic trial."));
    return NULL;
  }
  guint done = 0;
  for (guint i = 0; i < trials->len; i++) {
    const AdTrial *t = trials->pdata[i];
    if (t->kind != AD_TRIAL_DYNAMIC)
      continue;
    /* Translators: progress of the analysis: trial number, trials, trial label */
    g_autofree char *detail = g_strdup_printf(_("Trial %u of %u: %s"), done + 1, n_dynamic,
                                              t->label ? t->label : "");
    ad_job_set_progress(job, (double)done / n_dynamic, detail);
    GError *local = NULL;
    gint64 id = ad_trial_analyse(db, t->id, static_id, &j->options, j->parameters,
                                 job_cancelled, job, &local);
    if (!id && !local)
      return ad_job_return_cancelled(error);
    if (!id) {
      g_propagate_error(error, local);
      return NULL;
    }
    done++;
  }
  ad_job_set_progress(job, 1.0, NULL);
  return GUINT_TO_POINTER(done);
}

gboolean ad_analyse_job_start(AdWorkerBar *bar, const char *db_path, gint64 session_id,
                              const AdPatient *patient, GAsyncReadyCallback callback,
                              gpointer user_data)
{
  AnalyseJob *j = g_new0(AnalyseJob, 1);
  j->db_path = g_strdup(db_path);
  j->session_id = session_id;
  j->options = ad_analyse_options_for(patient);
  /* The options as armdyn-cli takes them: a decimal point whatever
   * LC_NUMERIC. */
  char mass[G_ASCII_DTOSTR_BUF_SIZE], height[G_ASCII_DTOSTR_BUF_SIZE];
  g_ascii_formatd(mass, sizeof mass, "%.17g", j->options.mass_kg);
  g_ascii_formatd(height, sizeof height, "%.17g", j->options.height_m);
  j->parameters = g_strdup_printf("--mass=%s\n--height=%s\n--sex=%s\n--side=%s\n", mass, height,
                                  j->options.sex == AD_SEX_FEMALE ? "female" : "male",
                                  j->options.side == AD_SIDE_LEFT ? "left" : "right");
  return ad_worker_bar_run(bar, _("Analysing the session"), analyse_thread, j, analyse_job_free,
                           NULL, callback, user_data);
}

guint ad_analyse_job_finish(AdWorkerBar *bar, GAsyncResult *result, GError **error)
{
  return GPOINTER_TO_UINT(ad_worker_bar_finish(bar, result, error));
}
