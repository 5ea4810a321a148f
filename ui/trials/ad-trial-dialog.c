/* ad-trial-dialog.c — the Add Trial dialog (see the header): its cards
 * and the videos' facts. The frames (range, cube, preview) are in
 * ad-trial-dialog-range.c. The slow parts (reading a video's
 * index, the SHA-256) run in GTasks through ad-trial-videos.c; the dialog
 * only shows their results. Add (hashing, storing) is in
 * ad-trial-dialog-add.c; how the offset is found (sound, one event marked)
 * and dropped files are in ad-trial-dialog-sync.c. */
#include "config.h"

#include "ad-trial-dialog.h"

#include "ad-trial-dialog-private.h"
#include "ad-trial-videos.h"

#include "ad-format.h"
#include "ad-same-file.h"

#include <glib/gi18n.h>

G_DEFINE_FINAL_TYPE(AdTrialDialog, ad_trial_dialog, GTK_TYPE_DIALOG)

enum { SIG_ADDED, N_SIGNALS };
static guint signals[N_SIGNALS];

typedef struct {
  char *path;
  AdVideoFacts facts;
  int camera;
} FactsJob;

static void facts_job_free(gpointer p)
{
  FactsJob *j = p;
  g_free(j->path);
  g_free(j);
}

static void facts_thread(GTask *task, gpointer obj, gpointer data, GCancellable *c)
{
  FactsJob *j = data;
  GError *error = NULL;
  if (ad_video_facts_read(j->path, &j->facts, &error))
    g_task_return_boolean(task, TRUE);
  else
    g_task_return_error(task, error);
}

/* The cube's frame when `path` is camera k's cube video (the session's
 * calibration draft or latest calibration), else -1. */
static int cube_frame_in(AdTrialDialog *self, int k, const char *path)
{
  if (!self->db)
    return -1;
  g_autoptr(AdCalibrationDraft) d = ad_calibration_draft_get(self->db, self->session_id, k, NULL);
  if (d && ad_same_file(path, d->image_path))
    return MAX(d->image_frame, 0);
  g_autoptr(GPtrArray) cams = ad_camera_list(self->db, self->session_id, NULL);
  for (guint j = 0; cams && j < cams->len; j++) {
    const AdCamera *cam = cams->pdata[j];
    if (cam->camera_index != k)
      continue;
    g_autoptr(AdCalibration) cal = ad_calibration_latest(self->db, cam->id, NULL);
    if (cal && ad_same_file(path, cal->image_path))
      return MAX(cal->image_frame, 0);
  }
  return -1;
}

/* Why `path` cannot be camera c's video of this trial, or NULL: it is the
 * other camera's video too, or the other camera's cube video (the file
 * chooser opens on the folder that holds both kinds). This camera's own
 * cube video is taken — a camera left recording films the cube and the
 * trials in one file — but the trial's frames must leave the cube's out
 * (cube_frame, checked in ad_trial_dialog_update). */
static char *video_refusal(AdTrialDialog *self, int c, const char *path)
{
  g_autofree char *base = g_path_get_basename(path);
  if (ad_same_file(path, self->path[1 - c]))
    /* Translators: a file name, then the other camera's number */
    return g_strdup_printf(_("%s is camera %d's video too: each camera needs the video it "
                             "filmed."),
                           base, 2 - c);
  if (cube_frame_in(self, 1 - c, path) >= 0)
    /* Translators: a file name, then a camera number */
    return g_strdup_printf(_("%s is camera %d's cube video (Calibration): choose the video of "
                             "this trial."),
                           base, 2 - c);
  return NULL;
}

static void on_facts(GObject *obj, GAsyncResult *res, gpointer user)
{
  if (g_cancellable_is_cancelled(g_task_get_cancellable(G_TASK(res))))
    return;
  AdTrialDialog *self = AD_TRIAL_DIALOG(obj);
  FactsJob *j = g_task_get_task_data(G_TASK(res));
  GError *error = NULL;
  int c = j->camera;
  if (g_strcmp0(j->path, self->path[c]) != 0)
    return; /* another file was chosen meanwhile */
  g_autofree char *refusal = NULL;
  if (g_task_propagate_boolean(G_TASK(res), &error) &&
      (refusal = video_refusal(self, c, j->path)) != NULL)
    g_set_error_literal(&error, G_IO_ERROR, G_IO_ERROR_INVALID_ARGUMENT, refusal);
  self->refused[c] = refusal != NULL;
  self->cube_frame[c] = refusal ? -1 : cube_frame_in(self, c, j->path);
  /* The other camera's video refused as this one's: read it again, now
   * that this camera has another (it stayed refused until chosen again). */
  int o = 1 - c;
  if (self->refused[o] && self->path[o] && !ad_same_file(self->path[o], j->path)) {
    g_autofree char *still = video_refusal(self, o, self->path[o]);
    if (!still) {
      g_autofree char *again = g_strdup(self->path[o]);
      ad_trial_dialog_set_video(self, o, again);
    }
  }
  if (error) {
    gtk_label_set_text(self->facts_label[c], error->message);
    gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->facts_label[c])),
                                "ad-field-error");
    self->have[c] = FALSE;
    g_clear_error(&error);
    ad_trial_dialog_update(self);
    return;
  }
  gtk_style_context_remove_class(gtk_widget_get_style_context(GTK_WIDGET(self->facts_label[c])),
                                 "ad-field-error");
  self->facts[c] = j->facts;
  self->have[c] = TRUE;
  g_autofree char *hz = ad_format_number(j->facts.rate_hz, 2);
  /* Translators: a video's frames, rate (the number with the decimal
   * separator), size, and whether it has sound */
  g_autofree char *text = g_strdup_printf(
      j->facts.has_audio ? _("%ld frames at %s Hz, %d × %d px, with sound")
                         : _("%ld frames at %s Hz, %d × %d px, no sound"),
      j->facts.n_frames, hz, j->facts.width_px, j->facts.height_px);
  gtk_label_set_text(self->facts_label[c], text);
  ad_trial_dialog_update(self);
}

void ad_trial_dialog_set_video(AdTrialDialog *self, int camera, const char *path)
{
  g_return_if_fail(AD_IS_TRIAL_DIALOG(self) && camera >= 0 && camera < N_CAMS);
  g_free(self->path[camera]);
  self->path[camera] = g_strdup(path);
  self->have[camera] = FALSE;
  gtk_label_set_text(self->facts_label[camera], _("Reading the video…"));
  if (path && g_strcmp0(gtk_file_chooser_get_filename(GTK_FILE_CHOOSER(self->chooser[camera])),
                        path) != 0)
    gtk_file_chooser_set_filename(GTK_FILE_CHOOSER(self->chooser[camera]), path);
  /* The other camera's video is most likely beside this one. */
  GtkFileChooser *other = GTK_FILE_CHOOSER(self->chooser[1 - camera]);
  g_autofree char *other_file = gtk_file_chooser_get_filename(other);
  g_autofree char *dir = path ? g_path_get_dirname(path) : NULL;
  if (dir && !other_file && g_file_test(dir, G_FILE_TEST_IS_DIR))
    gtk_file_chooser_set_current_folder(other, dir);
  FactsJob *j = g_new0(FactsJob, 1);
  j->path = g_strdup(path);
  j->camera = camera;
  GTask *task = g_task_new(self, self->cancel, on_facts, NULL);
  g_task_set_task_data(task, j, facts_job_free);
  g_task_run_in_thread(task, facts_thread);
  g_object_unref(task);
  ad_trial_dialog_preview_open(self, camera);
  ad_trial_dialog_update(self);
}

static void on_file_set(GtkFileChooserButton *b, AdTrialDialog *self)
{
  g_autofree char *path = gtk_file_chooser_get_filename(GTK_FILE_CHOOSER(b));
  ad_trial_dialog_set_video(self, b == self->chooser[0] ? 0 : 1, path);
}

void ad_trial_dialog_get_values(AdTrialDialog *self, int *offset, int *first, int *last)
{
  *offset = gtk_spin_button_get_value_as_int(self->offset_spin);
  *first = gtk_spin_button_get_value_as_int(self->first_spin);
  *last = gtk_spin_button_get_value_as_int(self->last_spin);
}

static void on_response(AdTrialDialog *self, int response)
{
  if (response == GTK_RESPONSE_ACCEPT)
    ad_trial_dialog_add(self);
  else
    gtk_widget_destroy(GTK_WIDGET(self));
}

static void on_offset_changed(AdTrialDialog *self)
{
  if (!self->offset_set) {
    self->offset_set = TRUE;
    gtk_label_set_text(self->sync_label,
                       _("An event at frame n of camera 1 is at frame n − offset of camera 2."));
  }
  ad_trial_dialog_update(self);
}

/* ---- construction ------------------------------------------------------- */

static GtkWidget *caption(const char *text)
{
  GtkWidget *l = gtk_label_new(text);
  gtk_label_set_xalign(GTK_LABEL(l), 1.0);
  gtk_style_context_add_class(gtk_widget_get_style_context(l), "dim-label");
  return l;
}

static void ad_trial_dialog_dispose(GObject *object)
{
  AdTrialDialog *self = AD_TRIAL_DIALOG(object);
  if (self->cancel)
    g_cancellable_cancel(self->cancel);
  g_clear_object(&self->cancel);
  G_OBJECT_CLASS(ad_trial_dialog_parent_class)->dispose(object);
}

static void ad_trial_dialog_finalize(GObject *object)
{
  AdTrialDialog *self = AD_TRIAL_DIALOG(object);
  for (int c = 0; c < N_CAMS; c++)
    g_free(self->path[c]);
  G_OBJECT_CLASS(ad_trial_dialog_parent_class)->finalize(object);
}

static void ad_trial_dialog_class_init(AdTrialDialogClass *klass)
{
  G_OBJECT_CLASS(klass)->dispose = ad_trial_dialog_dispose;
  G_OBJECT_CLASS(klass)->finalize = ad_trial_dialog_finalize;
  signals[SIG_ADDED] = g_signal_new("trial-added", G_TYPE_FROM_CLASS(klass), G_SIGNAL_RUN_LAST,
                                    0, NULL, NULL, NULL, G_TYPE_NONE, 1, G_TYPE_INT64);
}

static void ad_trial_dialog_init(AdTrialDialog *self)
{
  self->cancel = g_cancellable_new();
  self->range_lo = self->range_hi = -1;
  self->cube_frame[0] = self->cube_frame[1] = -1;
}

static void build(AdTrialDialog *self)
{
  GtkDialog *dlg = GTK_DIALOG(self);
  gtk_window_set_title(GTK_WINDOW(self), self->kind == AD_TRIAL_STATIC ? _("Add Static Trial")
                                                                       : _("Add Dynamic Trial"));
  gtk_dialog_add_button(dlg, _("_Cancel"), GTK_RESPONSE_CANCEL);
  self->add_button = gtk_dialog_add_button(dlg, _("_Add"), GTK_RESPONSE_ACCEPT);
  gtk_style_context_add_class(gtk_widget_get_style_context(self->add_button), "suggested-action");
  g_signal_connect(self, "response", G_CALLBACK(on_response), NULL);
  GtkWidget *grid = gtk_grid_new();
  g_object_set(grid, "margin", 18, "row-spacing", 8, "column-spacing", 12, NULL);
  int row = 0;
  self->label_entry = GTK_ENTRY(gtk_entry_new());
  gtk_entry_set_placeholder_text(self->label_entry, self->kind == AD_TRIAL_STATIC
                                                        ? _("e.g. static, arm hanging")
                                                        : _("e.g. reach forward 1"));
  gtk_widget_set_hexpand(GTK_WIDGET(self->label_entry), TRUE);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->label_entry)), _("Label"));
  gtk_grid_attach(GTK_GRID(grid), caption(_("Label")), 0, row, 1, 1);
  gtk_grid_attach(GTK_GRID(grid), GTK_WIDGET(self->label_entry), 1, row++, 2, 1);
  g_autofree char *folder = ad_trial_dialog_videos_folder(self->db, self->session_id);
  for (int c = 0; c < N_CAMS; c++) {
    /* Translators: camera number from 1 */
    g_autofree char *title = g_strdup_printf(_("Video of camera %d"), c + 1);
    GtkWidget *b = gtk_file_chooser_button_new(title, GTK_FILE_CHOOSER_ACTION_OPEN);
    GtkFileFilter *f = gtk_file_filter_new();
    gtk_file_filter_set_name(f, _("Videos"));
    gtk_file_filter_add_mime_type(f, "video/*");
    gtk_file_chooser_add_filter(GTK_FILE_CHOOSER(b), f);
    atk_object_set_name(gtk_widget_get_accessible(b), title);
    if (folder) /* not GTK's Recent: where the session's videos are */
      gtk_file_chooser_set_current_folder(GTK_FILE_CHOOSER(b), folder);
    g_signal_connect(b, "file-set", G_CALLBACK(on_file_set), self);
    self->chooser[c] = GTK_FILE_CHOOSER_BUTTON(b);
    self->facts_label[c] = GTK_LABEL(gtk_label_new(_("No video chosen")));
    gtk_label_set_xalign(self->facts_label[c], 0.0);
    gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->facts_label[c])),
                                "dim-label");
    /* Translators: camera number from 1 */
    g_autofree char *cap = g_strdup_printf(_("Camera %d"), c + 1);
    /* The camera's card: a video file dropped on it is chosen (two files
     * dropped fill both cameras). */
    GtkWidget *card = gtk_frame_new(NULL);
    GtkWidget *in = gtk_grid_new();
    g_object_set(in, "margin", 8, "row-spacing", 4, "column-spacing", 12, NULL);
    GtkWidget *hint = gtk_label_new(_("or drop the video here"));
    gtk_label_set_xalign(GTK_LABEL(hint), 0.0);
    gtk_style_context_add_class(gtk_widget_get_style_context(hint), "dim-label");
    gtk_widget_set_hexpand(b, TRUE);
    gtk_grid_attach(GTK_GRID(in), caption(cap), 0, 0, 1, 1);
    gtk_grid_attach(GTK_GRID(in), b, 1, 0, 1, 1);
    gtk_grid_attach(GTK_GRID(in), hint, 2, 0, 1, 1);
    gtk_grid_attach(GTK_GRID(in), GTK_WIDGET(self->facts_label[c]), 1, 1, 2, 1);
    gtk_container_add(GTK_CONTAINER(card), in);
    static const GtkTargetEntry uri_target = {(char *)"text/uri-list", 0, 0};
    gtk_drag_dest_set(card, GTK_DEST_DEFAULT_ALL, &uri_target, 1, GDK_ACTION_COPY);
    g_object_set_data(G_OBJECT(card), "ad-camera", GINT_TO_POINTER(c));
    g_signal_connect(card, "drag-data-received", G_CALLBACK(ad_trial_dialog_on_drag_data), self);
    gtk_grid_attach(GTK_GRID(grid), card, 0, row++, 3, 1);
  }
  self->offset_spin = GTK_SPIN_BUTTON(gtk_spin_button_new_with_range(-100000, 100000, 1));
  gtk_spin_button_set_value(self->offset_spin, 0); /* new_with_range starts at the minimum */
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->offset_spin)),
                      _("Camera 2 offset in frames"));
  g_signal_connect_swapped(self->offset_spin, "value-changed", G_CALLBACK(on_offset_changed),
                           self);
  self->sync_button = gtk_button_new_with_mnemonic(_("Find from the _Sound"));
  g_signal_connect_swapped(self->sync_button, "clicked",
                           G_CALLBACK(ad_trial_dialog_sync_from_sound), self);
  self->event_button = gtk_button_new_with_mnemonic(_("Mark an _Event…"));
  gtk_widget_set_tooltip_text(self->event_button,
                              _("Show the same instant (a clap, a flash) in both videos"));
  g_signal_connect_swapped(self->event_button, "clicked", G_CALLBACK(ad_trial_dialog_mark_event),
                           self);
  GtkWidget *sync_box = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  gtk_box_pack_start(GTK_BOX(sync_box), self->sync_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(sync_box), self->event_button, FALSE, FALSE, 0);
  gtk_grid_attach(GTK_GRID(grid), caption(_("Camera 2 starts later by (frames)")), 0, row, 1, 1);
  gtk_grid_attach(GTK_GRID(grid), GTK_WIDGET(self->offset_spin), 1, row, 1, 1);
  gtk_grid_attach(GTK_GRID(grid), sync_box, 2, row++, 1, 1);
  self->sync_label = GTK_LABEL(gtk_label_new(
      _("An event at frame n of camera 1 is at frame n − offset of camera 2.")));
  gtk_label_set_xalign(self->sync_label, 0.0);
  gtk_label_set_line_wrap(self->sync_label, TRUE);
  gtk_label_set_max_width_chars(self->sync_label, 50);
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->sync_label)),
                              "dim-label");
  gtk_grid_attach(GTK_GRID(grid), GTK_WIDGET(self->sync_label), 1, row++, 2, 1);
  row = ad_trial_dialog_range_attach(self, GTK_GRID(grid), row);
  self->status_label = GTK_LABEL(gtk_label_new(NULL));
  gtk_label_set_xalign(self->status_label, 0.0);
  gtk_label_set_line_wrap(self->status_label, TRUE);
  gtk_label_set_max_width_chars(self->status_label, 60);
  gtk_grid_attach(GTK_GRID(grid), GTK_WIDGET(self->status_label), 0, row++, 3, 1);
  gtk_container_add(GTK_CONTAINER(gtk_dialog_get_content_area(dlg)), grid);
  gtk_widget_show_all(grid);
  ad_trial_dialog_update(self);
}

GtkWidget *ad_trial_dialog_new(GtkWindow *parent, AdDb *db, gint64 session_id, AdTrialKind kind)
{
  AdTrialDialog *self = g_object_new(AD_TYPE_TRIAL_DIALOG, "use-header-bar", TRUE,
                                     "transient-for", parent, "modal", TRUE, NULL);
  self->db = db;
  self->session_id = session_id;
  self->kind = kind;
  build(self);
  return GTK_WIDGET(self);
}
