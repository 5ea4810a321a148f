/* ad-trials-row.c — one trial's row of the trials screen (see
 * ad-trials-screen.h): its name and frames, Digitise… (emits the screen's
 * "digitise-trial"), a dynamic trial's Analysis Settings…, and a line per
 * video with what the SHA-256 check found; Relink… on a missing or changed
 * video accepts only a file with the stored content, then reloads the
 * screen. */
#include "config.h"

#include "ad-trials-screen-private.h"

#include "ad-step-screen.h"
#include "ad-trial-settings-dialog.h"
#include "ad-trial-videos.h"

#include "ad-format.h"

#include <glib/gi18n.h>

static const char *check_text(AdVideoCheck c)
{
  switch (c) {
  case AD_VIDEO_OK:
    return _("unchanged");
  case AD_VIDEO_MISSING:
    return _("missing: moved or deleted — relink it, until then the trial is read-only");
  case AD_VIDEO_CHANGED:
    return _("changed since it was added (another SHA-256) — the trial is read-only");
  case AD_VIDEO_UNHASHED:
  default:
    return _("present (no SHA-256 stored to compare)");
  }
}

typedef struct {
  AdTrialsScreen *self;
  gint64 trial_id, camera_id;
} Relink;

static void on_relink_response(GtkFileChooserNative *fc, int response, Relink *r)
{
  AdTrialsScreen *self = r->self;
  g_autofree char *path = response == GTK_RESPONSE_ACCEPT
                              ? gtk_file_chooser_get_filename(GTK_FILE_CHOOSER(fc))
                              : NULL;
  g_object_unref(fc);
  if (path && self->db) {
    GError *error = NULL;
    /* Same content as stored, else it is another video: refused. */
    const AdTrialVideo *v = NULL;
    for (guint i = 0; i < self->trials->len && !v; i++) {
      const AdTrial *t = self->trials->pdata[i];
      for (guint k = 0; t->id == r->trial_id && t->videos && k < t->videos->len; k++)
        if (g_array_index(t->videos, AdTrialVideo, k).camera_id == r->camera_id)
          v = &g_array_index(t->videos, AdTrialVideo, k);
    }
    g_autofree char *sha = ad_file_sha256(path, &error);
    if (sha && v && v->video_sha256 && g_ascii_strcasecmp(sha, v->video_sha256) != 0) {
      /* Translators: the file chosen to relink a video */
      gtk_label_set_text(self->summary,
                         _("That file is not the trial's video: its content differs."));
    } else if (sha && ad_trial_relink_video(self->db, r->trial_id, r->camera_id, path, sha,
                                            &error)) {
      ad_step_screen_store_changed(AD_STEP_SCREEN(self));
      ad_step_screen_load(AD_STEP_SCREEN(self), self->db, self->session_id, NULL);
    }
    if (error) {
      gtk_label_set_text(self->summary, error->message);
      g_clear_error(&error);
    }
  }
  g_object_unref(self);
  g_free(r);
}

static void on_relink(GtkButton *b, AdTrialsScreen *self)
{
  Relink *r = g_new0(Relink, 1);
  r->self = g_object_ref(self);
  r->trial_id = GPOINTER_TO_SIZE(g_object_get_data(G_OBJECT(b), "trial"));
  r->camera_id = GPOINTER_TO_SIZE(g_object_get_data(G_OBJECT(b), "camera"));
  GtkWidget *top = gtk_widget_get_toplevel(GTK_WIDGET(self));
  GtkFileChooserNative *fc = gtk_file_chooser_native_new(
      _("Find the Video"), GTK_IS_WINDOW(top) ? GTK_WINDOW(top) : NULL,
      GTK_FILE_CHOOSER_ACTION_OPEN, _("_Relink"), _("_Cancel"));
  g_signal_connect(fc, "response", G_CALLBACK(on_relink_response), r);
  gtk_native_dialog_set_modal(GTK_NATIVE_DIALOG(fc), TRUE);
  gtk_native_dialog_show(GTK_NATIVE_DIALOG(fc));
}

static void on_digitise(GtkButton *b, AdTrialsScreen *self)
{
  gint64 id = (gint64)GPOINTER_TO_SIZE(g_object_get_data(G_OBJECT(b), "trial"));
  g_signal_emit_by_name(self, "digitise-trial", id);
}

/* A dynamic trial's Analysis Settings… (issue 10: load, shoulder, lab axes). */
static void on_settings(GtkButton *b, AdTrialsScreen *self)
{
  gint64 id = (gint64)GPOINTER_TO_SIZE(g_object_get_data(G_OBJECT(b), "trial"));
  GtkWidget *top = gtk_widget_get_toplevel(GTK_WIDGET(self));
  GtkWidget *dlg = ad_trial_settings_dialog_new(GTK_IS_WINDOW(top) ? GTK_WINDOW(top) : NULL,
                                                self->db, id);
  g_signal_connect_object(dlg, "settings-saved", G_CALLBACK(ad_step_screen_store_changed), self,
                          G_CONNECT_SWAPPED);
  gtk_widget_show(dlg);
}

GtkWidget *ad_trials_screen_row(AdTrialsScreen *self, const AdTrial *t, guint *check_index)
{
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_VERTICAL, 4);
  g_object_set(box, "margin", 12, NULL);
  g_autofree char *name = ad_trial_title(t, self->trials); /* the trials of this kind */
  GtkWidget *title = gtk_label_new(name);
  gtk_label_set_xalign(GTK_LABEL(title), 0.0);
  gtk_style_context_add_class(gtk_widget_get_style_context(title), "ad-heading");
  g_autofree char *hz = ad_format_number(t->frame_rate_hz, 2);
  /* Translators: a trial's frame count and frame rate (the number with the
   * decimal separator) */
  g_autofree char *facts = g_strdup_printf(_("%d frames at %s Hz"), t->frame_count, hz);
  GtkWidget *sub = gtk_label_new(facts);
  gtk_label_set_xalign(GTK_LABEL(sub), 0.0);
  gtk_style_context_add_class(gtk_widget_get_style_context(sub), "dim-label");
  /* The title line: the trial's name and Digitise… (the digitiser). */
  GtkWidget *head = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 12);
  /* A plain button: the page's one suggested action is Analyse in the
   * header bar (UI.md); a blue Digitise… on every row made three. */
  GtkWidget *digitise = gtk_button_new_with_mnemonic(_("_Digitise…"));
  gtk_widget_set_valign(digitise, GTK_ALIGN_CENTER);
  /* Translators: accessible name of a trial's Digitise button, the trial's name */
  g_autofree char *dname =
      g_strdup_printf(_("Digitise %s"), name);
  atk_object_set_name(gtk_widget_get_accessible(digitise), dname);
  g_object_set_data(G_OBJECT(digitise), "trial", GSIZE_TO_POINTER((gsize)t->id));
  g_signal_connect(digitise, "clicked", G_CALLBACK(on_digitise), self);
  GtkWidget *titles = gtk_box_new(GTK_ORIENTATION_VERTICAL, 4);
  gtk_box_pack_start(GTK_BOX(titles), title, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(titles), sub, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(head), titles, TRUE, TRUE, 0);
  gtk_box_pack_end(GTK_BOX(head), digitise, FALSE, FALSE, 0);
  if (t->kind == AD_TRIAL_DYNAMIC) {
    GtkWidget *settings = gtk_button_new_with_mnemonic(_("Analysis _Settings…"));
    gtk_widget_set_valign(settings, GTK_ALIGN_CENTER);
    /* Translators: accessible name of a trial's Analysis Settings button, the trial's name */
    g_autofree char *sname = g_strdup_printf(_("Analysis settings of %s"), t->label ? t->label : "");
    atk_object_set_name(gtk_widget_get_accessible(settings), sname);
    g_object_set_data(G_OBJECT(settings), "trial", GSIZE_TO_POINTER((gsize)t->id));
    g_signal_connect(settings, "clicked", G_CALLBACK(on_settings), self);
    gtk_box_pack_end(GTK_BOX(head), settings, FALSE, FALSE, 0);
  }
  gtk_box_pack_start(GTK_BOX(box), head, FALSE, FALSE, 0);
  gboolean read_only = FALSE;
  for (guint k = 0; t->videos && k < t->videos->len; k++) {
    const AdTrialVideo *v = &g_array_index(t->videos, AdTrialVideo, k);
    AdVideoCheck c = self->checks && *check_index < self->checks->len
                         ? g_array_index(self->checks, AdVideoCheck, *check_index)
                         : AD_VIDEO_UNHASHED;
    (*check_index)++;
    GtkWidget *line = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 8);
    GtkWidget *icon = gtk_image_new_from_icon_name(
        !self->checks ? "content-loading-symbolic"
        : c == AD_VIDEO_OK || c == AD_VIDEO_UNHASHED ? "emblem-ok-symbolic"
                                                     : "dialog-warning-symbolic",
        GTK_ICON_SIZE_MENU);
    g_autofree char *base = g_path_get_basename(v->video_path);
    /* Translators: camera number, video file name, the video frame that is the
     * trial's frame 0, what the check found */
    g_autofree char *text = g_strdup_printf(_("Camera %d: %s from frame %d — %s"), (int)k + 1,
                                            base, v->sync_offset_frames,
                                            self->checks ? check_text(c) : _("checking…"));
    GtkWidget *l = gtk_label_new(text);
    gtk_label_set_xalign(GTK_LABEL(l), 0.0);
    gtk_label_set_ellipsize(GTK_LABEL(l), PANGO_ELLIPSIZE_MIDDLE);
    gtk_widget_set_tooltip_text(l, v->video_path);
    gtk_box_pack_start(GTK_BOX(line), icon, FALSE, FALSE, 0);
    gtk_box_pack_start(GTK_BOX(line), l, TRUE, TRUE, 0);
    if (self->checks && (c == AD_VIDEO_MISSING || c == AD_VIDEO_CHANGED)) {
      read_only = TRUE;
      GtkWidget *b = gtk_button_new_with_label(_("Relink…"));
      g_object_set_data(G_OBJECT(b), "trial", GSIZE_TO_POINTER((gsize)t->id));
      g_object_set_data(G_OBJECT(b), "camera", GSIZE_TO_POINTER((gsize)v->camera_id));
      g_signal_connect(b, "clicked", G_CALLBACK(on_relink), self);
      gtk_box_pack_end(GTK_BOX(line), b, FALSE, FALSE, 0);
    }
    gtk_box_pack_start(GTK_BOX(box), line, FALSE, FALSE, 0);
  }
  if (read_only) {
    gtk_widget_set_sensitive(digitise, FALSE);
    gtk_widget_set_tooltip_text(digitise, _("Relink the trial's videos first."));
  }
  gboolean imported = FALSE;
  if (self->db && ad_trial_has_markers(self->db, t->id, &imported, NULL) && imported) {
    gtk_widget_set_sensitive(digitise, FALSE);
    gtk_widget_set_tooltip_text(digitise, _("Its 3D markers were imported: nothing to digitise."));
  }
  GtkWidget *row = gtk_list_box_row_new();
  gtk_container_add(GTK_CONTAINER(row), box);
  g_object_set_data(G_OBJECT(row), "read-only", GINT_TO_POINTER(read_only));
  gtk_widget_show_all(row);
  return row;
}
