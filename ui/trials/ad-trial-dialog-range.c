/* ad-trial-dialog-range.c — the frames of the Add Trial dialog
 * (ad-trial-dialog.h): the range offered by the two videos and their
 * offset, the cube's frame left out of a recording that also shows the
 * cube, and the preview on which First and Last are chosen — camera 1's
 * frame with a slider and a frame number, camera 2's frame of the same
 * instant beside it (camera 1's frame − offset), "Set as First" and "Set as
 * Last". The cards and the videos' facts are in ad-trial-dialog.c. */
#include "config.h"

#include "ad-trial-dialog.h"

#include "ad-trial-dialog-private.h"

#include <glib/gi18n.h>

/* ---- the range and the cube --------------------------------------------- */

/* The preview's marks (First, Last, the cube) and buttons for frame f. */
static void show_preview_state(AdTrialDialog *self)
{
  if (!self->preview_scale)
    return;
  long f = (long)gtk_adjustment_get_value(self->preview_frame);
  gboolean in_range = self->have[0] && self->have[1] && !self->busy && self->range_hi >= 0 &&
                      f >= self->range_lo && f <= self->range_hi;
  gtk_widget_set_sensitive(self->set_first_button, in_range);
  gtk_widget_set_sensitive(self->set_last_button, in_range);
  GtkScale *scale = GTK_SCALE(self->preview_scale);
  gtk_scale_clear_marks(scale);
  if (self->have[0] && self->have[1]) {
    gtk_scale_add_mark(scale, gtk_spin_button_get_value(self->first_spin), GTK_POS_BOTTOM,
                       _("First"));
    gtk_scale_add_mark(scale, gtk_spin_button_get_value(self->last_spin), GTK_POS_BOTTOM,
                       _("Last"));
  }
  int d = gtk_spin_button_get_value_as_int(self->offset_spin);
  long marked = -1;
  for (int c = 0; c < N_CAMS; c++) {
    long at = self->cube_frame[c] + (c == 0 ? 0 : d); /* in camera 1's frames */
    /* once, and only where camera 1 has that frame; a second mark close
     * to the first is not named again (the two names overlapped: "cube
     * cube", look18) */
    if (self->cube_frame[c] >= 0 && at != marked && at >= 0 && at < self->preview_n[0]) {
      gboolean near = marked >= 0 && ABS(at - marked) * 20 < self->preview_n[0];
      gtk_scale_add_mark(scale, (double)at, GTK_POS_TOP, near ? NULL : _("cube"));
      marked = at;
    }
  }
  /* camera 2's frame of the same instant, or why there is none */
  long f2 = f - d;
  gboolean has = f2 >= 0 && f2 < self->preview_n[1];
  if (has)
    ad_video_view_set_frame(self->preview[1], f2);
  else if (self->preview_n[1] > 0) /* the end camera 2 has on that side, faded */
    ad_video_view_set_frame(self->preview[1], f2 < 0 ? 0 : self->preview_n[1] - 1);
  gtk_widget_set_opacity(GTK_WIDGET(self->preview[1]), has || self->preview_n[1] <= 0 ? 1.0 : 0.3);
  g_autofree char *t = NULL;
  if (self->preview_n[1] <= 0)
    t = g_strdup("");
  else if (has)
    /* Translators: camera 2's frame number shown beside camera 1's */
    t = g_strdup_printf(_("Camera 2, frame %ld"), f2);
  else
    t = g_strdup(f2 < 0 ? _("Camera 2 is not recording yet") : _("Camera 2 has stopped"));
  gtk_label_set_text(self->preview_note, t);
  gtk_widget_set_visible(GTK_WIDGET(self->preview_note), *t != '\0');
}

void ad_trial_dialog_update(AdTrialDialog *self)
{
  gboolean ready = self->have[0] && self->have[1] && !self->busy;
  gtk_widget_set_sensitive(self->add_button, ready);
  gtk_widget_set_sensitive(self->sync_button, ready && self->facts[0].has_audio &&
                                                  self->facts[1].has_audio);
  gtk_widget_set_sensitive(self->event_button, ready);
  /* the values Add stores stay as they are while it hashes the files */
  gtk_widget_set_sensitive(GTK_WIDGET(self->offset_spin), !self->busy);
  gtk_widget_set_sensitive(GTK_WIDGET(self->first_spin), !self->busy);
  gtk_widget_set_sensitive(GTK_WIDGET(self->last_spin), !self->busy);
  ad_trial_dialog_show_sync_state(self, ready);
  if (self->have[0] && self->have[1]) {
    /* The frames camera 1 can use given the offset of camera 2 (trial
     * frame 0 is camera 1's `first`, camera 2's `first − offset`). */
    int d = gtk_spin_button_get_value_as_int(self->offset_spin);
    int lo = MAX(0, d), hi = (int)MIN(self->facts[0].n_frames, self->facts[1].n_frames + d) - 1;
    hi = MAX(lo, hi);
    /* All the frames both cameras have, unless narrowed by hand. */
    gboolean whole = self->range_hi < 0 ||
                     gtk_spin_button_get_value_as_int(self->last_spin) == self->range_hi;
    gboolean from_start = self->range_hi < 0 ||
                          gtk_spin_button_get_value_as_int(self->first_spin) == self->range_lo;
    gtk_spin_button_set_range(self->first_spin, lo, hi);
    gtk_spin_button_set_range(self->last_spin, lo, hi);
    if (from_start)
      gtk_spin_button_set_value(self->first_spin, lo);
    if (whole)
      gtk_spin_button_set_value(self->last_spin, hi);
    self->range_lo = lo;
    self->range_hi = hi;
  }
  /* One recording of the cube and the trials: the trial leaves the cube out. */
  g_autofree char *why = ad_trial_dialog_cube_in_range(self);
  if (why || self->cube_warned) {
    gtk_label_set_text(self->status_label, why ? why : "");
    self->cube_warned = why != NULL;
  }
  if (why)
    gtk_widget_set_sensitive(self->add_button, FALSE);
  show_preview_state(self);
}

char *ad_trial_dialog_cube_in_range(AdTrialDialog *self)
{
  if (!self->have[0] || !self->have[1])
    return NULL;
  int d = gtk_spin_button_get_value_as_int(self->offset_spin);
  int first = gtk_spin_button_get_value_as_int(self->first_spin);
  int last = gtk_spin_button_get_value_as_int(self->last_spin);
  for (int c = 0; c < N_CAMS; c++) {
    int shift = c == 0 ? 0 : d; /* camera 2's frame = camera 1's − offset */
    int f = self->cube_frame[c];
    if (f >= 0 && f >= first - shift && f <= last - shift) {
      g_autofree char *base = g_path_get_basename(self->path[c]);
      /* Translators: a file name, a camera number, the cube's frame of that
       * camera's video, then the frame range chosen for camera 1 */
      return g_strdup_printf(_("%s is also camera %d's cube video, which shows the cube at its "
                               "frame %d: set First and Last frame (%d–%d) to this trial's part "
                               "of the recording."),
                             base, c + 1, f, first, last);
    }
  }
  return NULL;
}

/* ---- the preview -------------------------------------------------------- */

static void on_preview_frame(GtkAdjustment *adj, AdTrialDialog *self)
{
  ad_video_view_set_frame(self->preview[0], (long)gtk_adjustment_get_value(adj));
  show_preview_state(self); /* and camera 2's frame */
}

static void set_end(AdTrialDialog *self, gboolean first)
{
  int f = (int)gtk_adjustment_get_value(self->preview_frame);
  GtkSpinButton *mine = first ? self->first_spin : self->last_spin;
  GtkSpinButton *other = first ? self->last_spin : self->first_spin;
  int o = gtk_spin_button_get_value_as_int(other);
  /* a first after the last takes the rest of the range, and a last before
   * the first its start */
  if (first ? f > o : f < o)
    gtk_spin_button_set_value(other, first ? self->range_hi : self->range_lo);
  gtk_spin_button_set_value(mine, f);
}

static void on_set_first(AdTrialDialog *self)
{
  set_end(self, TRUE);
}

static void on_set_last(AdTrialDialog *self)
{
  set_end(self, FALSE);
}

static void on_opened(GObject *obj, GAsyncResult *res, gpointer user)
{
  if (g_cancellable_is_cancelled(g_task_get_cancellable(G_TASK(res))))
    return;
  AdTrialDialog *self = AD_TRIAL_DIALOG(obj);
  int c = GPOINTER_TO_INT(user);
  const char *path = NULL;
  g_autoptr(AdFrameSource) s = ad_frame_source_open_video_finish(res, &path, NULL);
  if (g_strcmp0(path, self->path[c]) != 0)
    return; /* another file was chosen meanwhile; the card says why one fails */
  ad_video_view_set_source(self->preview[c], s);
  self->preview_n[c] = s ? ad_frame_source_get_n_frames(s) : 0;
  if (c == 0) {
    long n = self->preview_n[0];
    gtk_adjustment_configure(self->preview_frame, 0, 0, (double)MAX(n - 1, 0), 1, 10, 0);
    gtk_widget_set_sensitive(self->preview_scale, n > 0);
    gtk_widget_set_sensitive(self->preview_spin, n > 0);
  }
  on_preview_frame(self->preview_frame, self);
}

void ad_trial_dialog_preview_open(AdTrialDialog *self, int camera)
{
  ad_video_view_set_source(self->preview[camera], NULL);
  self->preview_n[camera] = 0;
  if (!self->path[camera])
    return;
  ad_frame_source_open_video(self, self->path[camera], self->cancel, on_opened,
                             GINT_TO_POINTER(camera));
}

AdVideoView *ad_trial_dialog_get_preview(AdTrialDialog *self, int camera)
{
  g_return_val_if_fail(AD_IS_TRIAL_DIALOG(self) && camera >= 0 && camera < N_CAMS, NULL);
  return self->preview[camera];
}

static GtkWidget *preview_view(AdTrialDialog *self, int c)
{
  self->preview[c] = AD_VIDEO_VIEW(ad_video_view_new());
  ad_video_view_set_loupe(self->preview[c], FALSE);
  gtk_widget_set_size_request(GTK_WIDGET(self->preview[c]), 320, 180);
  gtk_widget_set_hexpand(GTK_WIDGET(self->preview[c]), TRUE);
  gtk_widget_set_vexpand(GTK_WIDGET(self->preview[c]), TRUE);
  /* Translators: camera number from 1 */
  g_autofree char *name = g_strdup_printf(_("Camera %d video"), c + 1);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->preview[c])), name);
  if (c == 0)
    return GTK_WIDGET(self->preview[c]);
  /* Camera 2's frame number, or why it has none, over its view's corner:
   * beside Set as Last it made the dialog wider than it opened once a long
   * note came ("La telecamera 2 non sta ancora registrando", look17: 1000
   * → 1166 px). Not faded with the view. */
  self->preview_note = GTK_LABEL(gtk_label_new(NULL));
  GtkWidget *note = GTK_WIDGET(self->preview_note);
  gtk_style_context_add_class(gtk_widget_get_style_context(note), "ad-view-hint");
  gtk_label_set_line_wrap(self->preview_note, TRUE);
  gtk_label_set_max_width_chars(self->preview_note, 30);
  gtk_widget_set_halign(note, GTK_ALIGN_END);
  gtk_widget_set_valign(note, GTK_ALIGN_END);
  g_object_set(note, "margin", 6, NULL);
  gtk_widget_set_no_show_all(note, TRUE);
  GtkWidget *overlay = gtk_overlay_new();
  gtk_container_add(GTK_CONTAINER(overlay), GTK_WIDGET(self->preview[c]));
  gtk_overlay_add_overlay(GTK_OVERLAY(overlay), note);
  gtk_overlay_set_overlay_pass_through(GTK_OVERLAY(overlay), note, TRUE);
  return overlay;
}

int ad_trial_dialog_range_attach(AdTrialDialog *self, GtkGrid *grid, int row)
{
  self->first_spin = GTK_SPIN_BUTTON(gtk_spin_button_new_with_range(0, 0, 1));
  self->last_spin = GTK_SPIN_BUTTON(gtk_spin_button_new_with_range(0, 0, 1));
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->first_spin)), _("First frame"));
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->last_spin)), _("Last frame"));
  /* the two views of one instant */
  GtkWidget *views = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 12);
  gtk_box_set_homogeneous(GTK_BOX(views), TRUE);
  for (int c = 0; c < N_CAMS; c++)
    gtk_box_pack_start(GTK_BOX(views), preview_view(self, c), TRUE, TRUE, 0);
  self->preview_frame = gtk_adjustment_new(0, 0, 0, 1, 10, 0);
  g_signal_connect(self->preview_frame, "value-changed", G_CALLBACK(on_preview_frame), self);
  self->preview_scale = gtk_scale_new(GTK_ORIENTATION_HORIZONTAL, self->preview_frame);
  gtk_scale_set_draw_value(GTK_SCALE(self->preview_scale), FALSE);
  gtk_widget_set_hexpand(self->preview_scale, TRUE);
  self->preview_spin = gtk_spin_button_new(self->preview_frame, 1, 0);
  atk_object_set_name(gtk_widget_get_accessible(self->preview_scale), _("Camera 1 frame"));
  atk_object_set_name(gtk_widget_get_accessible(self->preview_spin), _("Camera 1 frame"));
  gtk_widget_set_sensitive(self->preview_scale, FALSE);
  gtk_widget_set_sensitive(self->preview_spin, FALSE);
  GtkWidget *slide = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  gtk_box_pack_start(GTK_BOX(slide), self->preview_scale, TRUE, TRUE, 0);
  gtk_box_pack_start(GTK_BOX(slide), self->preview_spin, FALSE, FALSE, 0);
  self->set_first_button = gtk_button_new_with_mnemonic(_("Set as _First"));
  self->set_last_button = gtk_button_new_with_mnemonic(_("Set as _Last"));
  gtk_widget_set_tooltip_text(self->set_first_button,
                              _("The trial starts at the frame shown"));
  gtk_widget_set_tooltip_text(self->set_last_button, _("The trial ends at the frame shown"));
  g_signal_connect_swapped(self->set_first_button, "clicked", G_CALLBACK(on_set_first), self);
  g_signal_connect_swapped(self->set_last_button, "clicked", G_CALLBACK(on_set_last), self);
  GtkWidget *range = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  gtk_box_pack_start(GTK_BOX(range), self->set_first_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(range), GTK_WIDGET(self->first_spin), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(range), gtk_label_new(_("to")), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(range), GTK_WIDGET(self->last_spin), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(range), self->set_last_button, FALSE, FALSE, 0);
  GtkWidget *cap = gtk_label_new(_("Frames of camera 1"));
  gtk_label_set_xalign(GTK_LABEL(cap), 1.0);
  gtk_label_set_yalign(GTK_LABEL(cap), 0.0);
  gtk_style_context_add_class(gtk_widget_get_style_context(cap), "dim-label");
  gtk_grid_attach(grid, cap, 0, row, 1, 1);
  gtk_grid_attach(grid, views, 1, row++, 2, 1);
  gtk_grid_attach(grid, slide, 1, row++, 2, 1);
  gtk_grid_attach(grid, range, 1, row++, 2, 1);
  /* the cube left out of a recording that also shows it */
  g_signal_connect_swapped(self->first_spin, "value-changed", G_CALLBACK(ad_trial_dialog_update),
                           self);
  g_signal_connect_swapped(self->last_spin, "value-changed", G_CALLBACK(ad_trial_dialog_update),
                           self);
  return row;
}
