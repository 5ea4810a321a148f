/* ad-sync-event-dialog.c — sync by marking one event in both views (see
 * the header): two video views, each with a slider and a frame number,
 * and the offset they give, live. */
#include "config.h"

#include "ad-sync-event-dialog.h"

#include "ad-format.h"

#include <glib/gi18n.h>

#define N_CAMS 2

struct _AdSyncEventDialog {
  GtkDialog parent_instance;
  char *path[N_CAMS];
  long start[N_CAMS];          /* the frames to show first */
  gboolean opened[N_CAMS];     /* the worker came back (source or error) */
  AdVideoView *view[N_CAMS];
  GtkAdjustment *frame[N_CAMS];
  GtkWidget *scale[N_CAMS], *spin[N_CAMS];
  GtkLabel *note[N_CAMS];
  GtkLabel *offset_label;
  GtkWidget *use_button;
  GCancellable *cancel;
};

G_DEFINE_FINAL_TYPE(AdSyncEventDialog, ad_sync_event_dialog, GTK_TYPE_DIALOG)

static void show_offset(AdSyncEventDialog *self)
{
  gboolean ready = self->opened[0] && self->opened[1] &&
                   ad_video_view_get_source(self->view[0]) &&
                   ad_video_view_get_source(self->view[1]);
  gtk_widget_set_sensitive(self->use_button, ready);
  if (!ready)
    return;
  int d = ad_sync_event_dialog_get_offset(self);
  /* Translators: the two frame numbers marked and the offset they give */
  g_autofree char *text = g_strdup_printf(
      _("Camera 1 frame %ld, camera 2 frame %ld: camera 2 starts later by %d frames."),
      (long)gtk_adjustment_get_value(self->frame[0]),
      (long)gtk_adjustment_get_value(self->frame[1]), d);
  gtk_label_set_text(self->offset_label, text);
}

static void on_frame_changed(GtkAdjustment *adj, AdSyncEventDialog *self)
{
  int c = adj == self->frame[0] ? 0 : 1;
  ad_video_view_set_frame(self->view[c], (long)gtk_adjustment_get_value(adj));
  show_offset(self);
}

static void on_opened(GObject *obj, GAsyncResult *res, gpointer user)
{
  if (g_cancellable_is_cancelled(g_task_get_cancellable(G_TASK(res))))
    return;
  AdSyncEventDialog *self = AD_SYNC_EVENT_DIALOG(obj);
  int c = GPOINTER_TO_INT(user);
  GError *error = NULL;
  g_autoptr(AdFrameSource) s = ad_frame_source_open_video_finish(res, NULL, &error);
  self->opened[c] = TRUE;
  if (!s) {
    gtk_label_set_text(self->note[c], error->message);
    g_clear_error(&error);
    show_offset(self);
    return;
  }
  long n = ad_frame_source_get_n_frames(s);
  ad_video_view_set_source(self->view[c], s);
  gtk_adjustment_configure(self->frame[c], (double)CLAMP(self->start[c], 0, n - 1), 0,
                           (double)(n - 1), 1, 10, 0);
  ad_video_view_set_frame(self->view[c], (long)gtk_adjustment_get_value(self->frame[c]));
  gtk_widget_set_sensitive(self->scale[c], TRUE);
  gtk_widget_set_sensitive(self->spin[c], TRUE);
  g_autofree char *hz = ad_format_number(ad_frame_source_get_rate_hz(s), 2);
  /* Translators: the frames of a video and its rate (the number with the
   * decimal separator) */
  g_autofree char *t = g_strdup_printf(_("%ld frames at %s Hz"), n, hz);
  gtk_label_set_text(self->note[c], t);
  show_offset(self);
}

gboolean ad_sync_event_dialog_is_ready(AdSyncEventDialog *self)
{
  g_return_val_if_fail(AD_IS_SYNC_EVENT_DIALOG(self), FALSE);
  return self->opened[0] && self->opened[1];
}

void ad_sync_event_dialog_set_frame(AdSyncEventDialog *self, int camera, long frame)
{
  g_return_if_fail(AD_IS_SYNC_EVENT_DIALOG(self) && camera >= 0 && camera < N_CAMS);
  gtk_adjustment_set_value(self->frame[camera], (double)frame);
}

AdVideoView *ad_sync_event_dialog_get_view(AdSyncEventDialog *self, int camera)
{
  g_return_val_if_fail(AD_IS_SYNC_EVENT_DIALOG(self) && camera >= 0 && camera < N_CAMS, NULL);
  return self->view[camera];
}

int ad_sync_event_dialog_get_offset(AdSyncEventDialog *self)
{
  g_return_val_if_fail(AD_IS_SYNC_EVENT_DIALOG(self), 0);
  return (int)gtk_adjustment_get_value(self->frame[0]) -
         (int)gtk_adjustment_get_value(self->frame[1]);
}

static void ad_sync_event_dialog_dispose(GObject *object)
{
  AdSyncEventDialog *self = AD_SYNC_EVENT_DIALOG(object);
  if (self->cancel)
    g_cancellable_cancel(self->cancel);
  g_clear_object(&self->cancel);
  G_OBJECT_CLASS(ad_sync_event_dialog_parent_class)->dispose(object);
}

static void ad_sync_event_dialog_finalize(GObject *object)
{
  AdSyncEventDialog *self = AD_SYNC_EVENT_DIALOG(object);
  for (int c = 0; c < N_CAMS; c++)
    g_free(self->path[c]);
  G_OBJECT_CLASS(ad_sync_event_dialog_parent_class)->finalize(object);
}

static void ad_sync_event_dialog_class_init(AdSyncEventDialogClass *klass)
{
  G_OBJECT_CLASS(klass)->dispose = ad_sync_event_dialog_dispose;
  G_OBJECT_CLASS(klass)->finalize = ad_sync_event_dialog_finalize;
}

static void ad_sync_event_dialog_init(AdSyncEventDialog *self)
{
  self->cancel = g_cancellable_new();
}

/* One camera's column: its name, view, slider with the frame number, and
 * what the video holds (or why it did not open). */
static GtkWidget *column(AdSyncEventDialog *self, int c)
{
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_VERTICAL, 6);
  /* Translators: camera number from 1 */
  g_autofree char *title = g_strdup_printf(_("Camera %d"), c + 1);
  GtkWidget *head = gtk_label_new(title);
  gtk_label_set_xalign(GTK_LABEL(head), 0.0);
  gtk_style_context_add_class(gtk_widget_get_style_context(head), "ad-subtitle");
  self->view[c] = AD_VIDEO_VIEW(ad_video_view_new());
  ad_video_view_set_loupe(self->view[c], FALSE);
  gtk_widget_set_size_request(GTK_WIDGET(self->view[c]), 400, 300);
  gtk_widget_set_vexpand(GTK_WIDGET(self->view[c]), TRUE);
  gtk_widget_set_hexpand(GTK_WIDGET(self->view[c]), TRUE);
  /* Translators: camera number from 1 */
  g_autofree char *vname = g_strdup_printf(_("Camera %d video"), c + 1);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->view[c])), vname);
  self->frame[c] = gtk_adjustment_new(0, 0, 0, 1, 10, 0);
  g_signal_connect(self->frame[c], "value-changed", G_CALLBACK(on_frame_changed), self);
  self->scale[c] = gtk_scale_new(GTK_ORIENTATION_HORIZONTAL, self->frame[c]);
  gtk_scale_set_draw_value(GTK_SCALE(self->scale[c]), FALSE);
  gtk_widget_set_hexpand(self->scale[c], TRUE);
  self->spin[c] = gtk_spin_button_new(self->frame[c], 1, 0);
  /* Translators: camera number from 1 */
  g_autofree char *fname = g_strdup_printf(_("Camera %d frame"), c + 1);
  atk_object_set_name(gtk_widget_get_accessible(self->scale[c]), fname);
  atk_object_set_name(gtk_widget_get_accessible(self->spin[c]), fname);
  gtk_widget_set_sensitive(self->scale[c], FALSE);
  gtk_widget_set_sensitive(self->spin[c], FALSE);
  GtkWidget *row = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  gtk_box_pack_start(GTK_BOX(row), self->scale[c], TRUE, TRUE, 0);
  gtk_box_pack_start(GTK_BOX(row), self->spin[c], FALSE, FALSE, 0);
  self->note[c] = GTK_LABEL(gtk_label_new(_("Opening the video…")));
  gtk_label_set_xalign(self->note[c], 0.0);
  gtk_label_set_line_wrap(self->note[c], TRUE);
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->note[c])),
                              "dim-label");
  gtk_box_pack_start(GTK_BOX(box), head, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), GTK_WIDGET(self->view[c]), TRUE, TRUE, 0);
  gtk_box_pack_start(GTK_BOX(box), row, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), GTK_WIDGET(self->note[c]), FALSE, FALSE, 0);
  return box;
}

static void build(AdSyncEventDialog *self)
{
  GtkDialog *dlg = GTK_DIALOG(self);
  gtk_window_set_title(GTK_WINDOW(self), _("Mark One Event in Both Videos"));
  gtk_dialog_add_button(dlg, _("_Cancel"), GTK_RESPONSE_CANCEL);
  self->use_button = gtk_dialog_add_button(dlg, _("_Use This Offset"), GTK_RESPONSE_ACCEPT);
  gtk_style_context_add_class(gtk_widget_get_style_context(self->use_button),
                              "suggested-action");
  gtk_widget_set_sensitive(self->use_button, FALSE);
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_VERTICAL, 12);
  g_object_set(box, "margin", 18, NULL);
  GtkWidget *help = gtk_label_new(
      _("Show the same instant in both views — a clap, a flash, a hand touching the table: the "
        "offset between the videos is the difference of the two frame numbers."));
  gtk_label_set_line_wrap(GTK_LABEL(help), TRUE);
  gtk_label_set_max_width_chars(GTK_LABEL(help), 80);
  gtk_label_set_xalign(GTK_LABEL(help), 0.0);
  GtkWidget *cols = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 18);
  gtk_box_set_homogeneous(GTK_BOX(cols), TRUE);
  for (int c = 0; c < N_CAMS; c++)
    gtk_box_pack_start(GTK_BOX(cols), column(self, c), TRUE, TRUE, 0);
  self->offset_label = GTK_LABEL(gtk_label_new(NULL));
  gtk_label_set_xalign(self->offset_label, 0.0);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->offset_label)),
                      _("Offset from the event"));
  gtk_box_pack_start(GTK_BOX(box), help, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), cols, TRUE, TRUE, 0);
  gtk_box_pack_start(GTK_BOX(box), GTK_WIDGET(self->offset_label), FALSE, FALSE, 0);
  gtk_container_add(GTK_CONTAINER(gtk_dialog_get_content_area(dlg)), box);
  gtk_widget_show_all(box);
}

GtkWidget *ad_sync_event_dialog_new(GtkWindow *parent, const char *video1, const char *video2,
                                    long frame1, int offset)
{
  AdSyncEventDialog *self = g_object_new(AD_TYPE_SYNC_EVENT_DIALOG, "use-header-bar", TRUE,
                                         "transient-for", parent, "modal", TRUE, NULL);
  build(self);
  const char *paths[N_CAMS] = {video1, video2};
  self->start[0] = frame1;
  self->start[1] = frame1 - offset;
  for (int c = 0; c < N_CAMS; c++) {
    self->path[c] = g_strdup(paths[c]);
    ad_frame_source_open_video(self, paths[c], self->cancel, on_opened, GINT_TO_POINTER(c));
  }
  return GTK_WIDGET(self);
}
