/* ad-worker-bar.h — runs long work in a thread and shows its progress.
 *
 * AdWorkerBar is a revealer that appears while a job runs: the job's title,
 * a progress bar (pulsing while the fraction is unknown), a detail line and
 * Cancel. The job function runs in a GTask worker thread and must never
 * touch GTK; it reports progress through ad_job_set_progress() (thread-safe)
 * and checks ad_job_is_cancelled() between steps. Its result comes back on
 * the main loop through the callback given to ad_worker_bar_run().
 * One job at a time per bar.
 */
#ifndef AD_WORKER_BAR_H
#define AD_WORKER_BAR_H

#include <gtk/gtk.h>

G_BEGIN_DECLS

typedef struct _AdJob AdJob;

/* Runs in a worker thread. Returns a result owned by the caller of
 * ad_worker_bar_finish (freed with `result_free` if nobody takes it), or
 * NULL with `error` set. A job that sees ad_job_is_cancelled() should stop
 * and return NULL with G_IO_ERROR_CANCELLED (ad_job_return_cancelled). */
typedef gpointer (*AdJobFunc)(AdJob *job, gpointer data, GError **error);

/* Thread-safe: `fraction` in 0..1, or < 0 when unknown (the bar pulses);
 * `detail` (may be NULL) is copied, e.g. "frame 120 of 600". */
void ad_job_set_progress(AdJob *job, double fraction, const char *detail);
/* Thread-safe: TRUE once Cancel was pressed (or the bar was destroyed). */
gboolean ad_job_is_cancelled(AdJob *job);
/* Sets G_IO_ERROR_CANCELLED on `error` and returns NULL, for AdJobFunc. */
gpointer ad_job_return_cancelled(GError **error);

#define AD_TYPE_WORKER_BAR (ad_worker_bar_get_type())
G_DECLARE_FINAL_TYPE(AdWorkerBar, ad_worker_bar, AD, WORKER_BAR, GtkRevealer)

GtkWidget *ad_worker_bar_new(void);

/* Starts `func(job, data)` in a thread and reveals the bar. `data_free`
 * (may be NULL) frees `data` after the job; `result_free` frees a result
 * that the callback did not take. When the job ends (done, failed or
 * cancelled) the bar hides and `callback(bar, result, user_data)` runs on
 * the main loop; get the result with ad_worker_bar_finish(). Returns FALSE
 * (and starts nothing) while another job runs. */
gboolean ad_worker_bar_run(AdWorkerBar *bar, const char *title, AdJobFunc func, gpointer data,
                           GDestroyNotify data_free, GDestroyNotify result_free,
                           GAsyncReadyCallback callback, gpointer user_data);

/* The job's result (transfer full) or NULL with its error. */
gpointer ad_worker_bar_finish(AdWorkerBar *bar, GAsyncResult *result, GError **error);

/* TRUE while a job runs. */
gboolean ad_worker_bar_is_busy(AdWorkerBar *bar);

/* Presses Cancel (as the button does). */
void ad_worker_bar_cancel(AdWorkerBar *bar);

/* The fraction shown now (for tests): 0..1. */
double ad_worker_bar_get_fraction(AdWorkerBar *bar);

G_END_DECLS

#endif
