/* ad-calibration-card-video.c — the calibration card's cube video
 * (ad-calibration-card.h): a video or a still opened in a worker (media's
 * frame cache, or gdk-pixbuf), chosen in a file chooser or dropped, and the
 * cube frame chosen with the slider. */
#include "config.h"

#include "ad-calibration-card-private.h"

#include "ad-same-file.h"
#include "armdyn/dlt.h"
#include "armdyn/track.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

/* ---- the video ---------------------------------------------------------- */

static gboolean is_still(const char *path)
{
  static const char *const ext[] = {".png", ".jpg", ".jpeg", ".pgm", ".ppm", ".bmp", ".tif",
                                    ".tiff"};
  g_autofree char *lower = g_ascii_strdown(path, -1);
  for (gsize k = 0; k < G_N_ELEMENTS(ext); k++)
    if (g_str_has_suffix(lower, ext[k]))
      return TRUE;
  return FALSE;
}

static void open_thread(GTask *task, gpointer object, gpointer data, GCancellable *cancel)
{
  const char *path = data;
  GError *error = NULL;
  AdFrameSource *s = is_still(path) ? ad_frame_source_new_for_image(path, &error)
                                    : ad_frame_source_new_for_video(path, &error);
  if (s)
    g_task_return_pointer(task, s, (GDestroyNotify)ad_frame_source_unref);
  else
    g_task_return_error(task, error);
}

/* Why the last video was refused, in the wrapped line under the title
 * row (NULL: nothing refused, the line hidden). */
static void show_refusal(AdCalibrationCard *self, const char *why)
{
  gtk_label_set_text(self->file_error, why ? why : "");
  gtk_widget_set_visible(GTK_WIDGET(self->file_error), why != NULL);
}

/* The file's name and the Choose button's words: with a video open the
 * button says only "Change…", which leaves the name room beside the
 * camera's title (it read "cube-c…1.mp4" in Italian at 1366 px). */
static void show_file(AdCalibrationCard *self, const char *name)
{
  gtk_label_set_text(self->file_label, name ? name : "");
  gtk_button_set_label(GTK_BUTTON(self->choose_button),
                       name ? _("C_hange…") : _("C_hoose Cube Video…"));
  gtk_widget_set_tooltip_text(self->choose_button,
                              name ? _("Choose another cube video") : NULL);
}

static void on_opened(GObject *object, GAsyncResult *result, gpointer frame_p)
{
  GError *error = NULL;
  AdFrameSource *s = g_task_propagate_pointer(G_TASK(result), &error);
  if (g_cancellable_is_cancelled(g_task_get_cancellable(G_TASK(result)))) {
    /* Superseded by another video (or the card went away). */
    g_clear_error(&error);
    ad_frame_source_unref(s);
    return;
  }
  AdCalibrationCard *self = AD_CALIBRATION_CARD(object);
  g_clear_object(&self->opening);
  if (!s) {
    show_file(self, NULL);
    show_refusal(self, error->message);
    g_clear_error(&error);
    ad_video_view_set_source(self->view, NULL);
    return;
  }
  show_refusal(self, NULL);
  g_autofree char *base = g_path_get_basename(self->video);
  show_file(self, base);
  gtk_widget_set_tooltip_text(GTK_WIDGET(self->file_label), self->video);
  self->width = ad_frame_source_get_width(s);
  self->height = ad_frame_source_get_height(s);
  long n = ad_frame_source_get_n_frames(s);
  int frame = CLAMP(GPOINTER_TO_INT(frame_p), 0, (int)n - 1);
  ad_video_view_set_source(self->view, s);
  /* The frame the video was stored with is no edit: as a change it saved
   * the calibration again each time the session was opened (twice, the
   * first with camera 2's frame still 0: look18). */
  self->frame_from_store = TRUE;
  gtk_adjustment_configure(self->frame_adj, frame, 0, (double)(n - 1), 1, 10, 0);
  self->frame_from_store = FALSE;
  gtk_widget_set_visible(self->frame_row, n > 1);
  ad_video_view_set_frame(self->view, frame);
  ad_frame_source_unref(s);
  ad_calibration_card_refresh(self);
}

void ad_calibration_card_set_video(AdCalibrationCard *self, const char *path, int frame)
{
  g_return_if_fail(AD_IS_CALIBRATION_CARD(self));
  if (self->opening)
    g_cancellable_cancel(self->opening);
  g_clear_object(&self->opening);
  g_free(self->video);
  self->video = g_strdup(path);
  ad_video_view_set_source(self->view, NULL);
  gtk_widget_set_visible(self->frame_row, FALSE);
  if (!path) {
    show_file(self, NULL);
    show_refusal(self, NULL);
    ad_calibration_card_refresh(self);
    return;
  }
  gtk_label_set_text(self->file_label, _("Opening…"));
  self->opening = g_cancellable_new();
  self->opening_frame = MAX(frame, 0);
  GTask *task = g_task_new(self, self->opening, on_opened, GINT_TO_POINTER(self->opening_frame));
  g_task_set_task_data(task, g_strdup(path), g_free);
  g_task_run_in_thread(task, open_thread);
  g_object_unref(task);
  ad_calibration_card_refresh(self);
}

/* ---- which file: the other camera's is refused, this one's guessed ---- */

void ad_calibration_card_set_other_video(AdCalibrationCard *self, const char *path)
{
  g_return_if_fail(AD_IS_CALIBRATION_CARD(self));
  g_free(self->other_video);
  self->other_video = g_strdup(path);
}

gboolean ad_calibration_card_choose_video(AdCalibrationCard *self, const char *path)
{
  g_return_val_if_fail(AD_IS_CALIBRATION_CARD(self) && path, FALSE);
  if (ad_same_file(path, self->other_video)) {
    g_autofree char *base = g_path_get_basename(path);
    /* Translators: a file name, then the other camera's number and this one's */
    g_autofree char *t = g_strdup_printf(
        _("%s is camera %d's cube video: each camera needs the video it filmed. Choose "
          "camera %d's."),
        base, 2 - self->camera_index, self->camera_index + 1);
    show_refusal(self, t);
    return FALSE;
  }
  ad_calibration_card_set_video(self, path, 0);
  g_signal_emit(self, ad_calibration_card_signals[SIG_CHANGED], 0);
  return TRUE;
}

/* Where "cam1", "camera_2"… (any case) names camera `number` in `name`:
 * the digit's offset, or -1. */
static gssize camera_number_at(const char *name, int number)
{
  static const char *const tag[] = {"camera", "cam"};
  for (const char *p = name; *p; p++)
    for (gsize t = 0; t < G_N_ELEMENTS(tag); t++) {
      gsize n = strlen(tag[t]);
      if (g_ascii_strncasecmp(p, tag[t], n) != 0)
        continue;
      const char *d = p + n;
      if (*d == '-' || *d == '_' || *d == ' ')
        d++;
      if (g_ascii_isdigit(*d) && *d - '0' == number && !g_ascii_isdigit(d[1]))
        return d - name;
    }
  return -1;
}

char *ad_calibration_guess_video(const char *folder, int camera_index, const char *other_video)
{
  int me = camera_index + 1, other = 2 - camera_index;
  if (other_video) {
    /* The other camera's file with its number changed. */
    g_autofree char *dir = g_path_get_dirname(other_video);
    g_autofree char *base = g_path_get_basename(other_video);
    gssize at = camera_number_at(base, other);
    if (at >= 0) {
      base[at] = (char)('0' + me);
      char *path = g_build_filename(dir, base, NULL);
      if (g_file_test(path, G_FILE_TEST_IS_REGULAR))
        return path;
      g_free(path);
    }
  }
  GDir *d = folder ? g_dir_open(folder, 0, NULL) : NULL;
  if (!d)
    return NULL;
  char *best = NULL;
  for (const char *name; (name = g_dir_read_name(d));) {
    g_autofree char *path = g_build_filename(folder, name, NULL);
    g_autofree char *lower = g_ascii_strdown(name, -1);
    gboolean video = is_still(name) || g_str_has_suffix(lower, ".mp4") ||
                     g_str_has_suffix(lower, ".mov") || g_str_has_suffix(lower, ".avi") ||
                     g_str_has_suffix(lower, ".mkv");
    if (!video || camera_number_at(name, me) < 0 || ad_same_file(path, other_video) ||
        !g_file_test(path, G_FILE_TEST_IS_REGULAR))
      continue;
    /* A cube's video first, then the first name in order. */
    gboolean cube = strstr(lower, "cube") || strstr(lower, "calib");
    g_autofree char *best_lower = best ? g_ascii_strdown(best, -1) : NULL;
    gboolean best_cube = best && (strstr(best_lower, "cube") || strstr(best_lower, "calib"));
    if (!best || (cube && !best_cube) || (cube == best_cube && strcmp(path, best) < 0)) {
      g_free(best);
      best = g_steal_pointer(&path);
    }
  }
  g_dir_close(d);
  return best;
}

static void on_chooser_response(GtkFileChooserNative *fc, int response, AdCalibrationCard *self)
{
  g_autofree char *path = response == GTK_RESPONSE_ACCEPT
                              ? gtk_file_chooser_get_filename(GTK_FILE_CHOOSER(fc))
                              : NULL;
  g_object_unref(fc);
  if (path)
    ad_calibration_card_choose_video(self, path);
}

void ad_calibration_card_on_choose(GtkWidget *button, AdCalibrationCard *self)
{
  /* Activated from the accessibility tree the button has no focus, and the
   * window's focus may be on a page that is no longer shown. */
  gtk_widget_grab_focus(button);
  GtkWidget *top = gtk_widget_get_toplevel(GTK_WIDGET(self));
  GtkFileChooserNative *fc = gtk_file_chooser_native_new(
      _("Choose the Cube Video"), GTK_IS_WINDOW(top) ? GTK_WINDOW(top) : NULL,
      GTK_FILE_CHOOSER_ACTION_OPEN, _("_Open"), _("_Cancel"));
  GtkFileFilter *f = gtk_file_filter_new();
  gtk_file_filter_set_name(f, _("Videos and images"));
  gtk_file_filter_add_mime_type(f, "video/*");
  gtk_file_filter_add_mime_type(f, "image/*");
  static const char *const pat[] = {"*.mp4", "*.mov", "*.avi", "*.mkv", "*.MP4", "*.MOV",
                                    "*.pgm", "*.ppm", "*.png", "*.jpg"};
  for (gsize k = 0; k < G_N_ELEMENTS(pat); k++)
    gtk_file_filter_add_pattern(f, pat[k]);
  gtk_file_chooser_add_filter(GTK_FILE_CHOOSER(fc), f);
  /* Where the cube videos are: this camera's, else the folder the screen
   * suggests (the other camera's), else the user's Videos folder. */
  g_autofree char *dir = self->video ? g_path_get_dirname(self->video) : g_strdup(self->folder);
  if (!dir && g_get_user_special_dir(G_USER_DIRECTORY_VIDEOS))
    dir = g_strdup(g_get_user_special_dir(G_USER_DIRECTORY_VIDEOS));
  /* This camera's likely file preselected (never the other camera's):
   * Enter alone then picks the right one. */
  g_autofree char *guess = self->video ? NULL
                                       : ad_calibration_guess_video(dir, self->camera_index,
                                                                    self->other_video);
  if (guess)
    gtk_file_chooser_set_filename(GTK_FILE_CHOOSER(fc), guess);
  else if (dir && g_file_test(dir, G_FILE_TEST_IS_DIR))
    gtk_file_chooser_set_current_folder(GTK_FILE_CHOOSER(fc), dir);
  g_signal_connect(fc, "response", G_CALLBACK(on_chooser_response), self);
  gtk_native_dialog_set_modal(GTK_NATIVE_DIALOG(fc), TRUE);
  gtk_native_dialog_show(GTK_NATIVE_DIALOG(fc));
}

void ad_calibration_card_on_drop(GtkWidget *w, GdkDragContext *ctx, int x, int y, GtkSelectionData *data,
                    guint info, guint time, AdCalibrationCard *self)
{
  g_auto(GStrv) uris = gtk_selection_data_get_uris(data);
  g_autofree char *path = uris && uris[0] ? g_filename_from_uri(uris[0], NULL, NULL) : NULL;
  gtk_drag_finish(ctx, path != NULL, FALSE, time);
  if (path)
    ad_calibration_card_choose_video(self, path);
}

void ad_calibration_card_on_frame_changed(GtkAdjustment *adj, AdCalibrationCard *self)
{
  ad_video_view_set_frame(self->view, (long)gtk_adjustment_get_value(adj));
  /* kept at once, also before the first click (the draft holds the frame) */
  if (!self->frame_from_store)
    g_signal_emit(self, ad_calibration_card_signals[SIG_CHANGED], 0);
}

