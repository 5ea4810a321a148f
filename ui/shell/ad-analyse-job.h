/* ad-analyse-job.h — the session's Analyse action as a worker job
 * (DESIGN §1 step 6): every dynamic trial of the session with its static
 * trial, from the store's calibration and digitised points to a stored
 * analysis (db ad_trial_analyse, the same chain `armdyn-cli analyse
 * --trial` stores), in a worker thread with its own connection, progress
 * per trial and Cancel. */
#ifndef AD_ANALYSE_JOB_H
#define AD_ANALYSE_JOB_H

#include "ad-worker-bar.h"
#include "armdyn-db.h"

G_BEGIN_DECLS

/* The analysis options for `patient`: mass, height and sex; the side is
 * the affected one (left or right), else the dominant one, else right. */
AdAnalysisOptions ad_analyse_options_for(const AdPatient *patient);

/* Starts the job on `bar` for session `session_id` of the store at
 * `db_path`. FALSE when the bar is busy. */
gboolean ad_analyse_job_start(AdWorkerBar *bar, const char *db_path, gint64 session_id,
                              const AdPatient *patient, GAsyncReadyCallback callback,
                              gpointer user_data);
/* The number of trials analysed, or 0 with error (G_IO_ERROR_CANCELLED
 * after Cancel). */
guint ad_analyse_job_finish(AdWorkerBar *bar, GAsyncResult *result, GError **error);

G_END_DECLS

#endif
