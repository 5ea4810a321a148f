/* ad-digitiser-trial.c — the Digitiser screen's trials: the session's
 * trials of the screen's kind in the trial menu, and opening one — its
 * protocol's markers, the two cameras and their videos (sync offsets), the
 * calibration, the points stored so far. */
#include "config.h"

#include "ad-digitiser-private.h"

#include <glib/gi18n.h>

static void on_trial_changed(GtkComboBox *box, AdDigitiserScreen *self)
{
  if (self->updating || !self->db)
    return;
  const char *id = gtk_combo_box_get_active_id(box);
  gint64 trial = id ? g_ascii_strtoll(id, NULL, 10) : 0;
  if (trial <= 0 || trial == self->trial_id)
    return;
  ad_dig_cancel_tracking(self, TRUE);
  GError *error = NULL;
  if (!ad_dig_open_trial(self, trial, &error)) {
    ad_dig_message(self, GTK_MESSAGE_ERROR, error->message);
    g_error_free(error);
  }
}

gboolean ad_dig_fill_trials(AdDigitiserScreen *self, GError **error)
{
  g_autoptr(GPtrArray) trials = ad_trial_list(self->db, self->session_id, error);
  if (!trials)
    return FALSE;
  if (!g_object_get_data(G_OBJECT(self->trial_combo), "ad-connected")) {
    g_signal_connect(self->trial_combo, "changed", G_CALLBACK(on_trial_changed), self);
    g_object_set_data(G_OBJECT(self->trial_combo), "ad-connected", GINT_TO_POINTER(1));
  }
  self->updating = TRUE;
  gtk_combo_box_text_remove_all(self->trial_combo);
  self->wanted_trial = 0;
  int n = 0;
  for (guint i = 0; i < trials->len; i++) {
    const AdTrial *t = trials->pdata[i];
    if (t->kind != self->kind)
      continue;
    n++;
    g_autofree char *id = g_strdup_printf("%" G_GINT64_FORMAT, t->id);
    g_autofree char *title = ad_trial_title(t, trials);
    gtk_combo_box_text_append(self->trial_combo, id, title);
    if (!self->wanted_trial)
      self->wanted_trial = t->id;
  }
  g_ptr_array_set_free_func(trials, (GDestroyNotify)ad_trial_free);
  self->updating = FALSE;
  gtk_widget_set_sensitive(GTK_WIDGET(self->trial_combo), n > 1);
  if (n == 0)
    ad_dig_show_empty(self,
                      self->kind == AD_TRIAL_STATIC ? _("No static trial yet")
                                                    : _("No dynamic trial yet"),
                      _("Record the trial with both cameras and add its two videos to the "
                        "session: its markers are digitised here, by click or by tracking."));
  return TRUE;
}

void ad_dig_close_trial(AdDigitiserScreen *self)
{
  if (self->play)
    gtk_toggle_button_set_active(self->play, FALSE);
  ad_digitiser_model_free(self->model);
  self->model = NULL;
  self->trial_id = 0;
  for (int c = 0; c < AD_DIG_N_CAMS; c++) {
    g_clear_pointer(&self->video_path[c], g_free);
    ad_image8_free(self->grey[c]);
    self->grey[c] = NULL;
    self->grey_frame[c] = -1;
    if (self->view[c]) {
      ad_video_view_set_source(self->view[c], NULL);
      ad_video_view_clear_overlays(self->view[c]);
    }
  }
  g_clear_pointer(&self->marker_index, g_free);
  g_free(self->rows);
  self->rows = NULL;
  if (self->marker_list) {
    GList *children = gtk_container_get_children(GTK_CONTAINER(self->marker_list));
    for (GList *l = children; l; l = l->next)
      gtk_widget_destroy(l->data);
    g_list_free(children);
  }
  self->n_markers = 0;
  self->n_frames = 0;
}

static gboolean draw_row_symbol(GtkWidget *w, cairo_t *cr, AdDigitiserScreen *self)
{
  if (!self->model)
    return FALSE;
  int k = GPOINTER_TO_INT(g_object_get_data(G_OBJECT(w), "marker"));
  int c = GPOINTER_TO_INT(g_object_get_data(G_OBJECT(w), "camera"));
  const AdDigCell *cell = ad_digitiser_model_get(self->model, c, k, self->frame);
  double x = gtk_widget_get_allocated_width(w) / 2.0, y = gtk_widget_get_allocated_height(w) / 2.0;
  if (cell->state == AD_DIG_EMPTY) {
    cairo_set_source_rgba(cr, 0.5, 0.5, 0.5, 0.6);
    cairo_arc(cr, x, y, 1.8, 0, 2 * G_PI);
    cairo_fill(cr);
  } else {
    ad_mark_state_draw(cr, ad_dig_mark_state(cell->state), x, y, 4.5);
  }
  return FALSE;
}

static void make_rows(AdDigitiserScreen *self)
{
  self->rows = g_new0(AdDigMarkerRow, (gsize)self->n_markers);
  for (int k = 0; k < self->n_markers; k++) {
    AdDigMarkerRow *r = &self->rows[k];
    GtkWidget *box = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
    gtk_widget_set_margin_start(box, 8);
    gtk_widget_set_margin_end(box, 8);
    gtk_widget_set_margin_top(box, 3);
    gtk_widget_set_margin_bottom(box, 3);
    for (int c = 0; c < AD_DIG_N_CAMS; c++) {
      r->symbol[c] = gtk_drawing_area_new();
      gtk_widget_set_size_request(r->symbol[c], 14, 14);
      g_object_set_data(G_OBJECT(r->symbol[c]), "marker", GINT_TO_POINTER(k));
      g_object_set_data(G_OBJECT(r->symbol[c]), "camera", GINT_TO_POINTER(c));
      g_signal_connect(r->symbol[c], "draw", G_CALLBACK(draw_row_symbol), self);
      /* Translators: tooltip of a marker's state symbol, camera number. */
      g_autofree char *tip = g_strdup_printf(_("State in camera %d"), c + 1);
      gtk_widget_set_tooltip_text(r->symbol[c], tip);
      atk_object_set_name(gtk_widget_get_accessible(r->symbol[c]), tip);
      gtk_box_pack_start(GTK_BOX(box), r->symbol[c], FALSE, FALSE, 0);
    }
    GtkWidget *name = gtk_label_new(self->labels[k]);
    gtk_label_set_width_chars(GTK_LABEL(name), 5);
    gtk_label_set_xalign(GTK_LABEL(name), 0);
    gtk_style_context_add_class(gtk_widget_get_style_context(name), "ad-marker-label");
    r->state_label = GTK_LABEL(gtk_label_new(""));
    gtk_label_set_xalign(r->state_label, 0);
    gtk_label_set_ellipsize(r->state_label, PANGO_ELLIPSIZE_END);
    gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(r->state_label)),
                                "dim-label");
    r->residual_label = GTK_LABEL(gtk_label_new("—"));
    gtk_label_set_xalign(r->residual_label, 1);
    gtk_label_set_width_chars(r->residual_label, 8);
    gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(r->residual_label)),
                                "ad-numeric");
    gtk_box_pack_start(GTK_BOX(box), name, FALSE, FALSE, 0);
    gtk_box_pack_start(GTK_BOX(box), GTK_WIDGET(r->state_label), TRUE, TRUE, 0);
    gtk_box_pack_end(GTK_BOX(box), GTK_WIDGET(r->residual_label), FALSE, FALSE, 0);
    r->row = gtk_list_box_row_new();
    gtk_widget_set_can_focus(r->row, FALSE);
    gtk_container_add(GTK_CONTAINER(r->row), box);
    gtk_widget_show_all(r->row);
    gtk_container_add(GTK_CONTAINER(self->marker_list), r->row);
  }
}

/* The protocol's markers the trial digitises: all for a static trial, the
 * dynamic ones (UA1–3, FA1–3, HA1–3) for a dynamic trial. */
static gboolean load_markers(AdDigitiserScreen *self, const AdTrial *t, GError **error)
{
  g_autoptr(AdMarkerProtocol) p =
      t->protocol_id > 0 ? ad_marker_protocol_get(self->db, t->protocol_id, error)
                         : ad_marker_protocol_get_by_name(self->db, AD_DEFAULT_PROTOCOL_NAME, error);
  if (!p)
    return FALSE;
  /* The segments' markers for the tracking's clusters; a protocol the
   * analysis cannot use still digitises, grouped by the default's names. */
  if (!ad_marker_protocol_to_analysis(p, &self->protocol, NULL))
    self->protocol = ad_protocol_default();
  g_auto(GStrv) old = self->labels;
  GPtrArray *labels = g_ptr_array_new();
  GArray *index = g_array_new(FALSE, FALSE, sizeof(int));
  for (guint i = 0; i < p->markers->len; i++) {
    const AdProtocolMarker *m = &g_array_index(p->markers, AdProtocolMarker, i);
    if (t->kind == AD_TRIAL_DYNAMIC && !m->dynamic)
      continue;
    g_ptr_array_add(labels, g_strdup(m->label));
    g_array_append_val(index, m->index);
  }
  g_ptr_array_add(labels, NULL);
  self->n_markers = (int)index->len;
  self->labels = (char **)g_ptr_array_free(labels, FALSE);
  self->marker_index = (int *)(void *)g_array_free(index, FALSE);
  if (self->n_markers == 0) {
    g_set_error(error, G_IO_ERROR, G_IO_ERROR_INVALID_DATA,
                _("The marker protocol “%s” has no markers for this trial."), p->name);
    return FALSE;
  }
  return TRUE;
}

gboolean ad_dig_open_trial(AdDigitiserScreen *self, gint64 trial_id, GError **error)
{
  ad_dig_close_trial(self);
  ad_dig_message(self, GTK_MESSAGE_INFO, NULL);
  g_autoptr(AdTrial) t = ad_trial_get(self->db, trial_id, error);
  if (!t || !load_markers(self, t, error))
    return FALSE;
  g_autoptr(GPtrArray) cams = ad_camera_list(self->db, t->session_id, error);
  if (!cams)
    return FALSE;
  g_ptr_array_set_free_func(cams, (GDestroyNotify)ad_camera_free);
  if (cams->len < AD_DIG_N_CAMS || t->frame_count <= 0) {
    ad_dig_show_empty(self, _("This trial cannot be digitised yet"),
                      cams->len < AD_DIG_N_CAMS
                          ? _("The session needs two cameras: add them on the Calibration step.")
                          : _("The trial has no frames."));
    return TRUE;
  }
  AdFrameSource *src[AD_DIG_N_CAMS] = {NULL, NULL};
  for (int c = 0; c < AD_DIG_N_CAMS; c++) {
    const AdCamera *cam = cams->pdata[c];
    self->camera_id[c] = cam->id;
    for (guint i = 0; t->videos && i < t->videos->len; i++) {
      const AdTrialVideo *v = &g_array_index(t->videos, AdTrialVideo, i);
      if (v->camera_id == cam->id) {
        self->video_path[c] = g_strdup(v->video_path);
        self->sync_offset[c] = v->sync_offset_frames;
      }
    }
    GError *local = NULL;
    if (self->video_path[c])
      src[c] = ad_frame_source_new_for_video_with_proxy(self->video_path[c], &local);
    if (!src[c]) {
      /* Translators: camera number, then why its video cannot be shown. */
      g_autofree char *why = g_strdup_printf(
          _("Camera %d: %s"), c + 1,
          local ? local->message : _("the trial has no video of this camera."));
      g_clear_error(&local);
      ad_dig_show_empty(self, _("The trial's videos cannot be shown"), why);
      for (int k = 0; k < c; k++)
        ad_frame_source_unref(src[k]);
      return TRUE;
    }
  }
  self->model = ad_digitiser_model_new(self->db, trial_id, self->camera_id, self->n_markers,
                                       self->marker_index, t->frame_count, error);
  if (!self->model) {
    for (int c = 0; c < AD_DIG_N_CAMS; c++)
      ad_frame_source_unref(src[c]);
    return FALSE;
  }
  self->trial_id = trial_id;
  self->n_frames = t->frame_count;
  GError *local = NULL;
  self->calibrated = ad_dig_load_cameras(self->db, self->camera_id, self->cams, &local);
  if (local) {
    ad_dig_message(self, GTK_MESSAGE_WARNING, local->message);
    g_clear_error(&local);
  }
  for (int c = 0; c < AD_DIG_N_CAMS; c++) {
    ad_video_view_set_source(self->view[c], src[c]);
    g_autofree char *base = g_path_get_basename(self->video_path[c]);
    /* Translators: a video view's title: camera number, file name. */
    g_autofree char *title = g_strdup_printf(_("Camera %d · %s"), c + 1, base);
    gtk_label_set_text(self->view_title[c], title);
    ad_frame_source_unref(src[c]);
  }
  make_rows(self);
  ad_timeline_set_markers(self->timeline, self->n_markers, (const char *const *)self->labels,
                          self->n_frames);
  ad_dig_refresh_timeline(self);
  g_autofree char *id = g_strdup_printf("%" G_GINT64_FORMAT, trial_id);
  /* A trial added since the screen was loaded is not in the list yet: the
   * Trial box stayed empty. */
  self->updating = TRUE;
  gboolean listed = gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->trial_combo), id);
  self->updating = FALSE;
  if (!listed)
    ad_dig_fill_trials(self, NULL);
  self->updating = TRUE;
  gtk_adjustment_configure(self->frame_adj, 0, 0, self->n_frames - 1, 1, 10, 0);
  gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->trial_combo), id);
  self->updating = FALSE;
  self->frame = -1;
  self->marker = 0;
  gtk_stack_set_visible_child_name(self->stack, "work");
  ad_dig_show_frame(self, 0);
  if (!self->calibrated)
    ad_dig_message(self, GTK_MESSAGE_INFO,
                   _("The cameras are not calibrated yet: no epipolar lines and no 3D "
                     "residuals until they are (Calibration step)."));
  return TRUE;
}
