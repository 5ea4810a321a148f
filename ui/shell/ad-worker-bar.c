/* ad-worker-bar.c — long work in a GTask thread, with progress and Cancel.
 *
 * Used by every screen that starts something slow (opening and checking a
 * database now; decoding, tracking, analysis and reports later). The worker
 * thread only writes the job's progress under a mutex; the bar reads it
 * from a main-loop timer, so no GTK call ever happens off the main thread.
 */
#include "config.h"

#include "ad-worker-bar.h"

#include <gio/gio.h>
#include <glib/gi18n.h>

struct _AdJob {
  GMutex lock;
  double fraction; /* 0..1, < 0 unknown; guarded by lock */
  char *detail;    /* guarded by lock */
  gboolean detail_changed;
  GCancellable *cancellable; /* thread-safe by itself */
  AdJobFunc func;
  gpointer data;
  GDestroyNotify data_free;
  GDestroyNotify result_free;
};

struct _AdWorkerBar {
  GtkRevealer parent_instance;
  GtkLabel *title_label;
  GtkProgressBar *progress_bar;
  GtkLabel *detail_label;
  GtkButton *cancel_button;
  AdJob *job;        /* the running job (owned by its task), NULL when idle */
  guint poll_source; /* main-loop timer that shows the job's progress */
};

G_DEFINE_FINAL_TYPE(AdWorkerBar, ad_worker_bar, GTK_TYPE_REVEALER)

/* How often the bar shows the job's progress (ms). */
#define AD_WORKER_POLL_MS 100

static void job_free(gpointer p)
{
  AdJob *job = p;
  if (job->data_free)
    job->data_free(job->data);
  g_clear_object(&job->cancellable);
  g_free(job->detail);
  g_mutex_clear(&job->lock);
  g_free(job);
}

void ad_job_set_progress(AdJob *job, double fraction, const char *detail)
{
  g_return_if_fail(job != NULL);
  g_mutex_lock(&job->lock);
  job->fraction = fraction > 1.0 ? 1.0 : fraction;
  if (g_strcmp0(detail, job->detail) != 0) {
    g_free(job->detail);
    job->detail = g_strdup(detail);
    job->detail_changed = TRUE;
  }
  g_mutex_unlock(&job->lock);
}

gboolean ad_job_is_cancelled(AdJob *job)
{
  g_return_val_if_fail(job != NULL, TRUE);
  return g_cancellable_is_cancelled(job->cancellable);
}

gpointer ad_job_return_cancelled(GError **error)
{
  g_set_error_literal(error, G_IO_ERROR, G_IO_ERROR_CANCELLED, _("The work was cancelled."));
  return NULL;
}

static gboolean poll_progress(gpointer user_data)
{
  AdWorkerBar *self = user_data;
  if (!self->job)
    return G_SOURCE_CONTINUE;
  g_mutex_lock(&self->job->lock);
  double fraction = self->job->fraction;
  char *detail = self->job->detail_changed ? g_strdup(self->job->detail) : NULL;
  gboolean changed = self->job->detail_changed;
  self->job->detail_changed = FALSE;
  g_mutex_unlock(&self->job->lock);

  if (fraction < 0)
    gtk_progress_bar_pulse(self->progress_bar);
  else
    gtk_progress_bar_set_fraction(self->progress_bar, fraction);
  if (changed)
    gtk_label_set_text(self->detail_label, detail ? detail : "");
  g_free(detail);
  return G_SOURCE_CONTINUE;
}

static void job_thread(GTask *task, gpointer source, gpointer task_data, GCancellable *c)
{
  AdJob *job = task_data;
  GError *error = NULL;
  gpointer result = job->func(job, job->data, &error);
  if (result)
    g_task_return_pointer(task, result, job->result_free);
  else if (error)
    g_task_return_error(task, error);
  else
    g_task_return_new_error(task, G_IO_ERROR, G_IO_ERROR_FAILED, "%s",
                            _("The work ended without a result."));
}

typedef struct {
  GAsyncReadyCallback callback;
  gpointer user_data;
} DoneClosure;

static void job_done(GObject *source, GAsyncResult *result, gpointer user_data)
{
  AdWorkerBar *self = AD_WORKER_BAR(source);
  DoneClosure *done = user_data;
  g_clear_handle_id(&self->poll_source, g_source_remove);
  self->job = NULL;
  gtk_revealer_set_reveal_child(GTK_REVEALER(self), FALSE);
  if (done->callback)
    done->callback(source, result, done->user_data);
  g_free(done);
}

gboolean ad_worker_bar_run(AdWorkerBar *bar, const char *title, AdJobFunc func, gpointer data,
                           GDestroyNotify data_free, GDestroyNotify result_free,
                           GAsyncReadyCallback callback, gpointer user_data)
{
  g_return_val_if_fail(AD_IS_WORKER_BAR(bar), FALSE);
  g_return_val_if_fail(func != NULL, FALSE);
  if (bar->job)
    return FALSE;

  AdJob *job = g_new0(AdJob, 1);
  g_mutex_init(&job->lock);
  job->fraction = -1.0;
  job->cancellable = g_cancellable_new();
  job->func = func;
  job->data = data;
  job->data_free = data_free;
  job->result_free = result_free;

  DoneClosure *done = g_new0(DoneClosure, 1);
  done->callback = callback;
  done->user_data = user_data;

  GTask *task = g_task_new(bar, job->cancellable, job_done, done);
  g_task_set_task_data(task, job, job_free);
  bar->job = job;

  gtk_label_set_text(bar->title_label, title ? title : "");
  gtk_label_set_text(bar->detail_label, "");
  gtk_progress_bar_set_fraction(bar->progress_bar, 0.0);
  gtk_widget_set_sensitive(GTK_WIDGET(bar->cancel_button), TRUE);
  gtk_revealer_set_reveal_child(GTK_REVEALER(bar), TRUE);
  bar->poll_source = g_timeout_add(AD_WORKER_POLL_MS, poll_progress, bar);

  g_task_run_in_thread(task, job_thread);
  g_object_unref(task);
  return TRUE;
}

gpointer ad_worker_bar_finish(AdWorkerBar *bar, GAsyncResult *result, GError **error)
{
  g_return_val_if_fail(g_task_is_valid(result, bar), NULL);
  return g_task_propagate_pointer(G_TASK(result), error);
}

gboolean ad_worker_bar_is_busy(AdWorkerBar *bar)
{
  g_return_val_if_fail(AD_IS_WORKER_BAR(bar), FALSE);
  return bar->job != NULL;
}

void ad_worker_bar_cancel(AdWorkerBar *bar)
{
  g_return_if_fail(AD_IS_WORKER_BAR(bar));
  if (!bar->job)
    return;
  g_cancellable_cancel(bar->job->cancellable);
  gtk_widget_set_sensitive(GTK_WIDGET(bar->cancel_button), FALSE);
  gtk_label_set_text(bar->detail_label, _("Cancelling…"));
}

double ad_worker_bar_get_fraction(AdWorkerBar *bar)
{
  g_return_val_if_fail(AD_IS_WORKER_BAR(bar), 0.0);
  return gtk_progress_bar_get_fraction(bar->progress_bar);
}

static void on_cancel_clicked(AdWorkerBar *self, GtkButton *button)
{
  ad_worker_bar_cancel(self);
}

static void ad_worker_bar_dispose(GObject *object)
{
  AdWorkerBar *self = AD_WORKER_BAR(object);
  if (self->job)
    g_cancellable_cancel(self->job->cancellable);
  g_clear_handle_id(&self->poll_source, g_source_remove);
  G_OBJECT_CLASS(ad_worker_bar_parent_class)->dispose(object);
}

static void ad_worker_bar_class_init(AdWorkerBarClass *klass)
{
  GtkWidgetClass *widget_class = GTK_WIDGET_CLASS(klass);
  G_OBJECT_CLASS(klass)->dispose = ad_worker_bar_dispose;
  gtk_widget_class_set_template_from_resource(widget_class,
                                              APP_RESOURCE_PATH "/ui/ad-worker-bar.ui");
  gtk_widget_class_bind_template_child(widget_class, AdWorkerBar, title_label);
  gtk_widget_class_bind_template_child(widget_class, AdWorkerBar, progress_bar);
  gtk_widget_class_bind_template_child(widget_class, AdWorkerBar, detail_label);
  gtk_widget_class_bind_template_child(widget_class, AdWorkerBar, cancel_button);
  gtk_widget_class_bind_template_callback(widget_class, on_cancel_clicked);
}

static void ad_worker_bar_init(AdWorkerBar *self)
{
  gtk_widget_init_template(GTK_WIDGET(self));
}

GtkWidget *ad_worker_bar_new(void)
{
  return g_object_new(AD_TYPE_WORKER_BAR, NULL);
}
