/* ad-digitiser-screen.c — the Digitiser screen (see the header): its
 * layout, the session's trials, opening a trial's videos, and drawing
 * what the model holds for the frame shown (overlays, marker list,
 * timeline). Clicks, keys, undo and tracking are in ad-digitiser-actions.c. */
#include "config.h"

#include "ad-digitiser-private.h"

#include "ad-step-screen.h"
#include "armdyn/track.h"

#include <glib/gi18n.h>
#include <math.h>

#define TRAIL_FRAMES 12
#define RESIDUAL_WARN_MM 10.0 /* a 3D residual above this is a mismatched click */

static void step_screen_iface_init(AdStepScreenInterface *iface);

G_DEFINE_FINAL_TYPE_WITH_CODE(AdDigitiserScreen, ad_digitiser_screen, GTK_TYPE_BOX,
                              G_IMPLEMENT_INTERFACE(AD_TYPE_STEP_SCREEN, step_screen_iface_init))

AdMarkState ad_dig_mark_state(guint8 state)
{
  switch (state) {
  case AD_DIG_TRACKED:
    return AD_MARK_TRACKED;
  case AD_DIG_PREDICTED:
    return AD_MARK_PREDICTED;
  case AD_DIG_OCCLUDED:
    return AD_MARK_OCCLUDED;
  case AD_DIG_UNCERTAIN:
    return AD_MARK_UNCERTAIN;
  default:
    return AD_MARK_MANUAL;
  }
}

static const char *state_text(guint8 state)
{
  switch (state) {
  case AD_DIG_MANUAL:
    return _("manual");
  case AD_DIG_TRACKED:
    return _("tracked");
  case AD_DIG_PREDICTED:
    return _("predicted");
  case AD_DIG_OCCLUDED:
    return _("occluded");
  case AD_DIG_UNCERTAIN:
    return _("to review");
  default:
    return _("not placed");
  }
}

void ad_dig_message(AdDigitiserScreen *self, GtkMessageType type, const char *text)
{
  if (!text) {
    gtk_widget_hide(GTK_WIDGET(self->info));
    return;
  }
  gtk_info_bar_set_message_type(self->info, type);
  gtk_label_set_text(self->info_label, text);
  gtk_widget_show(GTK_WIDGET(self->info));
}

void ad_dig_update_saved(AdDigitiserScreen *self)
{
  if (!self->model) {
    gtk_label_set_text(self->saved_label, "");
    return;
  }
  gsize n = ad_digitiser_model_n_stored(self->model);
  /* Translators: how many digitised points the store holds for the trial. */
  g_autofree char *t = g_strdup_printf(
      g_dngettext(GETTEXT_PACKAGE, "%zu point saved", "%zu points saved", n), (size_t)n);
  gtk_label_set_text(self->saved_label, t);
}

/* ------------------------------------------------------------ drawing */

static void refresh_list(AdDigitiserScreen *self)
{
  for (int k = 0; k < self->n_markers; k++) {
    AdDigMarkerRow *r = &self->rows[k];
    const AdDigCell *a = ad_digitiser_model_get(self->model, 0, k, self->frame);
    const AdDigCell *b = ad_digitiser_model_get(self->model, 1, k, self->frame);
    /* Translators: a marker's state in the two cameras, e.g. "tracked · manual". */
    g_autofree char *st = g_strdup_printf(_("%s · %s"), state_text(a->state), state_text(b->state));
    g_autofree char *shown = a->state == b->state ? g_strdup(state_text(a->state)) : g_strdup(st);
    gtk_label_set_text(r->state_label, shown);
    double uv[4] = {a->u_px, a->v_px, b->u_px, b->v_px};
    double gap = NAN;
    if (self->calibrated && ad_dig_cell_has_position(a) && ad_dig_cell_has_position(b))
      gap = ad_dig_ray_gap_mm(self->cams, uv);
    GtkStyleContext *ctx = gtk_widget_get_style_context(GTK_WIDGET(r->residual_label));
    gtk_style_context_remove_class(ctx, "ad-bad");
    g_autofree char *res = NULL;
    if (isfinite(gap)) {
      /* Translators: the 3D residual of a marker in this frame, millimetres. */
      res = g_strdup_printf(_("%.1f mm"), gap);
      if (gap > RESIDUAL_WARN_MM)
        gtk_style_context_add_class(ctx, "ad-bad");
    } else {
      res = g_strdup("—");
    }
    gtk_label_set_text(r->residual_label, res);
    /* Translators: accessible name of a marker row: label, states, 3D residual. */
    g_autofree char *acc = g_strdup_printf(_("%s: %s, 3D residual %s"), self->labels[k], st, res);
    atk_object_set_name(gtk_widget_get_accessible(r->row), acc);
    for (int c = 0; c < AD_DIG_N_CAMS; c++)
      gtk_widget_queue_draw(r->symbol[c]);
  }
  GtkListBoxRow *row = gtk_list_box_get_row_at_index(self->marker_list, self->marker);
  if (row && gtk_list_box_get_selected_row(self->marker_list) != row) {
    self->updating = TRUE;
    gtk_list_box_select_row(self->marker_list, row);
    self->updating = FALSE;
  }
}

static void refresh_overlays(AdDigitiserScreen *self, int c)
{
  AdVideoView *v = self->view[c];
  int o = 1 - c, f = self->frame, k0 = self->marker;
  ad_video_view_clear_overlays(v);
  g_array_set_size(self->point_marker[c], 0);
  /* The trail of the current marker: its positions in the frames before. */
  double trail[2 * TRAIL_FRAMES];
  gsize nt = 0;
  for (int g = f - self->direction * (TRAIL_FRAMES - 1); nt < TRAIL_FRAMES; g += self->direction) {
    const AdDigCell *cell = ad_digitiser_model_get(self->model, c, k0, g);
    if (ad_dig_cell_has_position(cell)) {
      trail[2 * nt] = cell->u_px;
      trail[2 * nt + 1] = cell->v_px;
      nt++;
    } else if (nt > 0 && g != f) {
      break;
    }
    if (g == f)
      break;
  }
  if (nt >= 2)
    ad_video_view_add_polyline(v, trail, nt, AD_LINE_TRAIL);
  /* The epipolar line of the current marker from the other view. */
  const AdDigCell *other = ad_digitiser_model_get(self->model, o, k0, f);
  AdFrameSource *src = ad_video_view_get_source(v);
  if (self->calibrated && src && ad_dig_cell_has_position(other)) {
    double uv[2 * 64];
    size_t n = 0;
    if (ad_epipolar_curve(uv, 64, &n, &self->cams[o], &self->cams[c], other->u_px, other->v_px,
                          ad_frame_source_get_width(src), ad_frame_source_get_height(src),
                          NULL) == AD_OK &&
        n >= 2)
      ad_video_view_add_polyline(v, uv, n, AD_LINE_EPIPOLAR);
  }
  for (int k = 0; k < self->n_markers; k++) {
    const AdDigCell *cell = ad_digitiser_model_get(self->model, c, k, f);
    if (!ad_dig_cell_has_position(cell))
      continue;
    ad_video_view_add_point(v, cell->u_px, cell->v_px, ad_dig_mark_state(cell->state),
                            self->labels[k], k == k0);
    g_array_append_val(self->point_marker[c], k);
  }
  /* Where the current marker is expected, when it has no position yet. */
  const AdDigCell *cur = ad_digitiser_model_get(self->model, c, k0, f);
  double pu, pv;
  if (cur->state == AD_DIG_EMPTY &&
      (ad_dig_predict(self->model, c, k0, f, self->direction, &pu, &pv) ||
       ad_dig_predict(self->model, c, k0, f, -self->direction, &pu, &pv))) {
    ad_video_view_add_point(v, pu, pv, AD_MARK_PREDICTED, self->labels[k0], TRUE);
    int none = -1;
    g_array_append_val(self->point_marker[c], none);
  }
}

void ad_dig_refresh_timeline(AdDigitiserScreen *self)
{
  /* A marker's strip: the worse of its two cameras' states in each frame
   * (to review, then occluded, then the lesser source). */
  static const int rank[] = {[AD_DIG_EMPTY] = 0,    [AD_DIG_MANUAL] = 1,
                             [AD_DIG_TRACKED] = 2,  [AD_DIG_PREDICTED] = 3,
                             [AD_DIG_OCCLUDED] = 4, [AD_DIG_UNCERTAIN] = 5};
  for (int k = 0; k < self->n_markers; k++)
    for (int f = 0; f < self->n_frames; f++) {
      guint8 a = ad_digitiser_model_get(self->model, 0, k, f)->state;
      guint8 b = ad_digitiser_model_get(self->model, 1, k, f)->state;
      guint8 s = a == AD_DIG_EMPTY ? b : b == AD_DIG_EMPTY ? a : rank[a] >= rank[b] ? a : b;
      ad_timeline_set_state(self->timeline, k, f,
                            s == AD_DIG_EMPTY ? -1 : (int)ad_dig_mark_state(s));
    }
}

static void refresh_review(AdDigitiserScreen *self)
{
  g_autoptr(GArray) r = ad_digitiser_model_review_frames(self->model);
  gtk_widget_set_sensitive(self->review_button, r->len > 0);
  if (r->len == 0) {
    gtk_label_set_text(self->review_label, _("Nothing to review"));
    return;
  }
  GString *s = g_string_new(NULL);
  for (guint i = 0; i < r->len && i < 12; i++)
    g_string_append_printf(s, i ? ", %d" : "%d", g_array_index(r, int, i) + 1);
  if (r->len > 12)
    g_string_append(s, ", …");
  /* Translators: the frames where the tracker stopped, e.g. "To review: frames 34, 87". */
  g_autofree char *t = g_strdup_printf(
      g_dngettext(GETTEXT_PACKAGE, "To review: frame %s", "To review: frames %s", r->len),
      s->str);
  g_string_free(s, TRUE);
  gtk_label_set_text(self->review_label, t);
}

void ad_dig_refresh(AdDigitiserScreen *self)
{
  if (!self->model)
    return;
  for (int c = 0; c < AD_DIG_N_CAMS; c++)
    refresh_overlays(self, c);
  refresh_list(self);
  refresh_review(self);
  ad_timeline_set_frame(self->timeline, self->frame);
  ad_timeline_set_current_marker(self->timeline, self->marker);
  gboolean idle = self->track_cancel == NULL;
  gtk_widget_set_sensitive(self->undo_button, idle && ad_digitiser_model_can_undo(self->model));
  gtk_widget_set_sensitive(self->redo_button, idle && ad_digitiser_model_can_redo(self->model));
  gtk_widget_set_sensitive(self->track_fwd_button, idle);
  gtk_widget_set_sensitive(self->track_back_button, idle);
  gtk_widget_set_sensitive(self->occluded_button, idle);
  ad_dig_update_saved(self);
}

void ad_dig_show_frame(AdDigitiserScreen *self, int frame)
{
  if (!self->model)
    return;
  frame = CLAMP(frame, 0, self->n_frames - 1);
  if (frame != self->frame)
    self->direction = frame > self->frame ? 1 : -1;
  self->frame = frame;
  for (int c = 0; c < AD_DIG_N_CAMS; c++)
    if (ad_video_view_get_source(self->view[c]))
      ad_video_view_set_frame(self->view[c], (long)frame + self->sync_offset[c]);
  self->updating = TRUE;
  gtk_adjustment_set_value(self->frame_adj, frame);
  self->updating = FALSE;
  /* Translators: the frame shown, counted from 1, of the trial's frames. */
  g_autofree char *t = g_strdup_printf(_("Frame %d of %d"), frame + 1, self->n_frames);
  gtk_label_set_text(self->frame_label, t);
  ad_dig_refresh(self);
}

void ad_dig_set_marker(AdDigitiserScreen *self, int marker)
{
  if (!self->model || self->n_markers == 0)
    return;
  self->marker = ((marker % self->n_markers) + self->n_markers) % self->n_markers;
  ad_dig_refresh(self);
}

/* ------------------------------------------------------------ layout */

static void on_frame_adj(GtkAdjustment *adj, AdDigitiserScreen *self)
{
  if (!self->updating)
    ad_dig_show_frame(self, (int)lround(gtk_adjustment_get_value(adj)));
}

static void on_timeline(AdTimeline *t, int frame, int marker, AdDigitiserScreen *self)
{
  (void)t;
  if (marker >= 0)
    self->marker = marker;
  ad_dig_show_frame(self, frame);
}

static void on_row_selected(GtkListBox *box, GtkListBoxRow *row, AdDigitiserScreen *self)
{
  (void)box;
  if (row && !self->updating)
    ad_dig_set_marker(self, gtk_list_box_row_get_index(row));
}

static gboolean play_tick(gpointer data)
{
  AdDigitiserScreen *self = data;
  if (!self->model || self->frame + 1 >= self->n_frames) {
    gtk_toggle_button_set_active(self->play, FALSE);
    return G_SOURCE_REMOVE;
  }
  ad_dig_show_frame(self, self->frame + 1);
  return G_SOURCE_CONTINUE;
}

static void on_play(GtkToggleButton *b, AdDigitiserScreen *self)
{
  gboolean on = gtk_toggle_button_get_active(b);
  gtk_button_set_image(GTK_BUTTON(b),
                       gtk_image_new_from_icon_name(on ? "media-playback-pause-symbolic"
                                                       : "media-playback-start-symbolic",
                                                    GTK_ICON_SIZE_BUTTON));
  if (on && !self->play_source) {
    double hz = 25.0;
    AdFrameSource *s = ad_video_view_get_source(self->view[0]);
    if (s && ad_frame_source_get_rate_hz(s) > 0)
      hz = ad_frame_source_get_rate_hz(s);
    self->play_source = g_timeout_add((guint)lround(1000.0 / hz), play_tick, self);
  } else if (!on && self->play_source) {
    g_source_remove(self->play_source);
    self->play_source = 0;
  }
}

static GtkWidget *icon_button(const char *icon, const char *label, const char *tooltip)
{
  GtkWidget *b = label ? gtk_button_new_with_mnemonic(label) : gtk_button_new();
  gtk_button_set_image(GTK_BUTTON(b), gtk_image_new_from_icon_name(icon, GTK_ICON_SIZE_BUTTON));
  gtk_button_set_always_show_image(GTK_BUTTON(b), TRUE);
  gtk_widget_set_tooltip_text(b, tooltip);
  if (!label)
    atk_object_set_name(gtk_widget_get_accessible(b), tooltip);
  gtk_widget_set_can_focus(b, FALSE); /* keys belong to the digitiser */
  return b;
}

static GtkWidget *make_header(AdDigitiserScreen *self)
{
  GtkWidget *bar = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  gtk_widget_set_margin_start(bar, 12);
  gtk_widget_set_margin_end(bar, 12);
  gtk_widget_set_margin_top(bar, 8);
  gtk_widget_set_margin_bottom(bar, 4);
  GtkWidget *lbl = gtk_label_new_with_mnemonic(_("T_rial"));
  gtk_style_context_add_class(gtk_widget_get_style_context(lbl), "dim-label");
  self->trial_combo = GTK_COMBO_BOX_TEXT(gtk_combo_box_text_new());
  gtk_label_set_mnemonic_widget(GTK_LABEL(lbl), GTK_WIDGET(self->trial_combo));
  gtk_widget_set_size_request(GTK_WIDGET(self->trial_combo), 260, -1);
  gtk_box_pack_start(GTK_BOX(bar), lbl, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(bar), GTK_WIDGET(self->trial_combo), FALSE, FALSE, 0);
  GtkWidget *saved_icon = gtk_image_new_from_icon_name("emblem-ok-symbolic", GTK_ICON_SIZE_BUTTON);
  gtk_style_context_add_class(gtk_widget_get_style_context(saved_icon), "dim-label");
  self->saved_label = GTK_LABEL(gtk_label_new(""));
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->saved_label)),
                              "dim-label");
  gtk_widget_set_margin_start(saved_icon, 12);
  gtk_box_pack_start(GTK_BOX(bar), saved_icon, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(bar), GTK_WIDGET(self->saved_label), FALSE, FALSE, 0);

  GtkWidget *edit = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 0);
  gtk_style_context_add_class(gtk_widget_get_style_context(edit), "linked");
  self->undo_button = icon_button("edit-undo-symbolic", NULL, _("Undo (Ctrl+Z)"));
  self->redo_button = icon_button("edit-redo-symbolic", NULL, _("Redo (Ctrl+Shift+Z)"));
  gtk_box_pack_start(GTK_BOX(edit), self->undo_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(edit), self->redo_button, FALSE, FALSE, 0);
  GtkWidget *track = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 0);
  gtk_style_context_add_class(gtk_widget_get_style_context(track), "linked");
  self->track_back_button =
      icon_button("media-seek-backward-symbolic", _("Track _Backward"), _("Track backward (Shift+T)"));
  self->track_fwd_button =
      icon_button("media-seek-forward-symbolic", _("_Track Forward"), _("Track forward (T)"));
  gtk_box_pack_start(GTK_BOX(track), self->track_back_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(track), self->track_fwd_button, FALSE, FALSE, 0);
  gtk_style_context_add_class(gtk_widget_get_style_context(self->track_fwd_button),
                              "suggested-action");
  self->occluded_button = icon_button("view-conceal-symbolic", _("_Occluded"),
                                      _("Mark the current marker hidden in this frame (O)"));
  gtk_box_pack_end(GTK_BOX(bar), track, FALSE, FALSE, 0);
  gtk_box_pack_end(GTK_BOX(bar), self->occluded_button, FALSE, FALSE, 6);
  gtk_box_pack_end(GTK_BOX(bar), edit, FALSE, FALSE, 6);
  return bar;
}

static GtkWidget *make_view(AdDigitiserScreen *self, int c)
{
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_VERTICAL, 4);
  self->view_title[c] = GTK_LABEL(gtk_label_new(""));
  gtk_label_set_xalign(self->view_title[c], 0);
  gtk_label_set_ellipsize(self->view_title[c], PANGO_ELLIPSIZE_MIDDLE);
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->view_title[c])),
                              "ad-heading");
  self->view[c] = AD_VIDEO_VIEW(ad_video_view_new());
  gtk_widget_set_hexpand(GTK_WIDGET(self->view[c]), TRUE);
  gtk_widget_set_vexpand(GTK_WIDGET(self->view[c]), TRUE);
  gtk_widget_set_size_request(GTK_WIDGET(self->view[c]), 320, 240);
  /* Translators: accessible name of a camera's video view. */
  g_autofree char *name = g_strdup_printf(_("Camera %d video"), c + 1);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->view[c])), name);
  GtkWidget *frame = gtk_frame_new(NULL);
  gtk_container_add(GTK_CONTAINER(frame), GTK_WIDGET(self->view[c]));
  gtk_box_pack_start(GTK_BOX(box), GTK_WIDGET(self->view_title[c]), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), frame, TRUE, TRUE, 0);
  self->view_box[c] = box;
  return box;
}

static gboolean draw_legend_symbol(GtkWidget *w, cairo_t *cr, gpointer data)
{
  (void)data;
  guint8 st = (guint8)GPOINTER_TO_INT(g_object_get_data(G_OBJECT(w), "state"));
  ad_mark_state_draw(cr, ad_dig_mark_state(st), gtk_widget_get_allocated_width(w) / 2.0,
                     gtk_widget_get_allocated_height(w) / 2.0, 4.0);
  return FALSE;
}

static GtkWidget *make_sidebar(AdDigitiserScreen *self)
{
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_VERTICAL, 4);
  gtk_widget_set_size_request(box, 310, -1);
  GtkWidget *head = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  GtkWidget *title = gtk_label_new(_("Markers"));
  gtk_style_context_add_class(gtk_widget_get_style_context(title), "ad-heading");
  gtk_label_set_xalign(GTK_LABEL(title), 0);
  GtkWidget *res = gtk_label_new(_("3D residual"));
  gtk_style_context_add_class(gtk_widget_get_style_context(res), "dim-label");
  gtk_widget_set_tooltip_text(res, _("Gap between the two cameras' rays through the marker in "
                                     "this frame: a few millimetres when both clicks are on the "
                                     "same marker."));
  gtk_box_pack_start(GTK_BOX(head), title, TRUE, TRUE, 0);
  gtk_box_pack_end(GTK_BOX(head), res, FALSE, FALSE, 0);
  self->marker_list = GTK_LIST_BOX(gtk_list_box_new());
  gtk_list_box_set_selection_mode(self->marker_list, GTK_SELECTION_BROWSE);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->marker_list)), _("Markers"));
  gtk_widget_set_can_focus(GTK_WIDGET(self->marker_list), FALSE);
  GtkWidget *sc = gtk_scrolled_window_new(NULL, NULL);
  gtk_scrolled_window_set_policy(GTK_SCROLLED_WINDOW(sc), GTK_POLICY_NEVER,
                                 GTK_POLICY_AUTOMATIC);
  gtk_scrolled_window_set_shadow_type(GTK_SCROLLED_WINDOW(sc), GTK_SHADOW_IN);
  gtk_container_add(GTK_CONTAINER(sc), GTK_WIDGET(self->marker_list));
  gtk_box_pack_start(GTK_BOX(box), head, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), sc, TRUE, TRUE, 0);
  /* The legend: each state's symbol and name. */
  GtkWidget *legend = gtk_flow_box_new();
  gtk_flow_box_set_selection_mode(GTK_FLOW_BOX(legend), GTK_SELECTION_NONE);
  gtk_flow_box_set_max_children_per_line(GTK_FLOW_BOX(legend), 3);
  gtk_flow_box_set_column_spacing(GTK_FLOW_BOX(legend), 6);
  static const guint8 st[] = {AD_DIG_MANUAL, AD_DIG_TRACKED, AD_DIG_PREDICTED, AD_DIG_UNCERTAIN,
                              AD_DIG_OCCLUDED};
  for (gsize i = 0; i < G_N_ELEMENTS(st); i++) {
    GtkWidget *item = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 4);
    GtkWidget *sym = gtk_drawing_area_new();
    gtk_widget_set_size_request(sym, 14, 14);
    g_object_set_data(G_OBJECT(sym), "state", GINT_TO_POINTER((int)st[i]));
    g_signal_connect(sym, "draw", G_CALLBACK(draw_legend_symbol), NULL);
    GtkWidget *l = gtk_label_new(state_text(st[i]));
    gtk_style_context_add_class(gtk_widget_get_style_context(l), "dim-label");
    gtk_box_pack_start(GTK_BOX(item), sym, FALSE, FALSE, 0);
    gtk_box_pack_start(GTK_BOX(item), l, FALSE, FALSE, 0);
    gtk_container_add(GTK_CONTAINER(legend), item);
  }
  gtk_box_pack_start(GTK_BOX(box), legend, FALSE, FALSE, 0);
  return box;
}

static GtkWidget *make_transport(AdDigitiserScreen *self)
{
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  self->play = GTK_TOGGLE_BUTTON(gtk_toggle_button_new());
  gtk_button_set_image(GTK_BUTTON(self->play),
                       gtk_image_new_from_icon_name("media-playback-start-symbolic",
                                                    GTK_ICON_SIZE_BUTTON));
  gtk_widget_set_tooltip_text(GTK_WIDGET(self->play), _("Play or pause (P)"));
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->play)), _("Play"));
  gtk_widget_set_can_focus(GTK_WIDGET(self->play), FALSE);
  g_signal_connect(self->play, "toggled", G_CALLBACK(on_play), self);
  self->frame_adj = gtk_adjustment_new(0, 0, 1, 1, 10, 0);
  g_signal_connect(self->frame_adj, "value-changed", G_CALLBACK(on_frame_adj), self);
  GtkWidget *scale = gtk_scale_new(GTK_ORIENTATION_HORIZONTAL, self->frame_adj);
  gtk_scale_set_draw_value(GTK_SCALE(scale), FALSE);
  gtk_widget_set_can_focus(scale, FALSE);
  atk_object_set_name(gtk_widget_get_accessible(scale), _("Frame"));
  self->frame_label = GTK_LABEL(gtk_label_new(""));
  gtk_label_set_width_chars(self->frame_label, 18);
  gtk_label_set_xalign(self->frame_label, 1);
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->frame_label)),
                              "ad-numeric");
  gtk_box_pack_start(GTK_BOX(box), GTK_WIDGET(self->play), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), scale, TRUE, TRUE, 0);
  gtk_box_pack_start(GTK_BOX(box), GTK_WIDGET(self->frame_label), FALSE, FALSE, 0);
  return box;
}

static GtkWidget *make_bottom(AdDigitiserScreen *self)
{
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  self->review_button = icon_button("go-next-symbolic", _("Next to _Review"),
                                    _("Go to the next frame the tracker left for review (U; "
                                      "Shift+U: the previous one)"));
  self->review_label = GTK_LABEL(gtk_label_new(""));
  gtk_label_set_xalign(self->review_label, 0);
  gtk_label_set_ellipsize(self->review_label, PANGO_ELLIPSIZE_END);
  gtk_box_pack_start(GTK_BOX(box), self->review_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), GTK_WIDGET(self->review_label), TRUE, TRUE, 0);
  GtkWidget *hint = gtk_label_new(_("Click: place · Enter: accept the ring · Tab: next marker · "
                                    "←/→: frame · Ctrl+1/2: one view"));
  gtk_style_context_add_class(gtk_widget_get_style_context(hint), "dim-label");
  gtk_label_set_ellipsize(GTK_LABEL(hint), PANGO_ELLIPSIZE_END);
  gtk_box_pack_end(GTK_BOX(box), hint, FALSE, FALSE, 0);
  return box;
}

static GtkWidget *make_progress(AdDigitiserScreen *self)
{
  self->progress_revealer = GTK_REVEALER(gtk_revealer_new());
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  self->progress = GTK_PROGRESS_BAR(gtk_progress_bar_new());
  gtk_progress_bar_set_show_text(self->progress, TRUE);
  gtk_widget_set_valign(GTK_WIDGET(self->progress), GTK_ALIGN_CENTER);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->progress)), _("Tracking"));
  GtkWidget *cancel = gtk_button_new_with_mnemonic(_("_Cancel"));
  self->cancel_button = cancel;
  gtk_box_pack_start(GTK_BOX(box), GTK_WIDGET(self->progress), TRUE, TRUE, 0);
  gtk_box_pack_start(GTK_BOX(box), cancel, FALSE, FALSE, 0);
  gtk_container_add(GTK_CONTAINER(self->progress_revealer), box);
  return GTK_WIDGET(self->progress_revealer);
}

static GtkWidget *make_empty(AdDigitiserScreen *self)
{
  GtkWidget *box = gtk_box_new(GTK_ORIENTATION_VERTICAL, 12);
  gtk_widget_set_valign(box, GTK_ALIGN_CENTER);
  gtk_widget_set_halign(box, GTK_ALIGN_CENTER);
  GtkWidget *icon = gtk_image_new_from_icon_name(
      self->kind == AD_TRIAL_STATIC ? "find-location-symbolic" : "camera-video-symbolic",
      GTK_ICON_SIZE_DIALOG);
  gtk_image_set_pixel_size(GTK_IMAGE(icon), 96);
  gtk_style_context_add_class(gtk_widget_get_style_context(icon), "dim-label");
  self->empty_title = GTK_LABEL(gtk_label_new(""));
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->empty_title)),
                              "ad-title");
  self->empty_label = GTK_LABEL(gtk_label_new(""));
  gtk_label_set_line_wrap(self->empty_label, TRUE);
  gtk_label_set_max_width_chars(self->empty_label, 60);
  gtk_label_set_justify(self->empty_label, GTK_JUSTIFY_CENTER);
  gtk_box_pack_start(GTK_BOX(box), icon, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), GTK_WIDGET(self->empty_title), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), GTK_WIDGET(self->empty_label), FALSE, FALSE, 0);
  return box;
}

void ad_dig_show_empty(AdDigitiserScreen *self, const char *title, const char *text)
{
  gtk_label_set_text(self->empty_title, title);
  gtk_label_set_text(self->empty_label, text);
  gtk_stack_set_visible_child_name(self->stack, "empty");
}

static void ad_digitiser_screen_init(AdDigitiserScreen *self)
{
  gtk_orientable_set_orientation(GTK_ORIENTABLE(self), GTK_ORIENTATION_VERTICAL);
  self->maximised = -1;
  self->direction = 1;
  for (int c = 0; c < AD_DIG_N_CAMS; c++) {
    self->point_marker[c] = g_array_new(FALSE, FALSE, sizeof(int));
    self->grey_frame[c] = -1;
  }
  self->labels = g_new0(char *, 1);
  self->header = make_header(self);
  gtk_box_pack_start(GTK_BOX(self), self->header, FALSE, FALSE, 0);
  self->info = GTK_INFO_BAR(gtk_info_bar_new());
  gtk_info_bar_set_show_close_button(self->info, TRUE);
  g_signal_connect(self->info, "response", G_CALLBACK(gtk_widget_hide), NULL);
  self->info_label = GTK_LABEL(gtk_label_new(""));
  gtk_label_set_line_wrap(self->info_label, TRUE);
  gtk_label_set_xalign(self->info_label, 0);
  gtk_container_add(GTK_CONTAINER(gtk_info_bar_get_content_area(self->info)),
                    GTK_WIDGET(self->info_label));
  gtk_widget_show(GTK_WIDGET(self->info_label));
  gtk_widget_set_no_show_all(GTK_WIDGET(self->info), TRUE);
  gtk_box_pack_start(GTK_BOX(self), GTK_WIDGET(self->info), FALSE, FALSE, 0);

  self->stack = GTK_STACK(gtk_stack_new());
  gtk_stack_add_named(self->stack, make_empty(self), "empty");
  GtkWidget *work = gtk_box_new(GTK_ORIENTATION_VERTICAL, 6);
  gtk_widget_set_margin_start(work, 12);
  gtk_widget_set_margin_end(work, 12);
  gtk_widget_set_margin_bottom(work, 8);
  GtkWidget *top = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 12);
  GtkWidget *views = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 8);
  gtk_box_set_homogeneous(GTK_BOX(views), TRUE);
  for (int c = 0; c < AD_DIG_N_CAMS; c++)
    gtk_box_pack_start(GTK_BOX(views), make_view(self, c), TRUE, TRUE, 0);
  gtk_box_pack_start(GTK_BOX(top), views, TRUE, TRUE, 0);
  gtk_box_pack_start(GTK_BOX(top), make_sidebar(self), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(work), top, TRUE, TRUE, 0);
  gtk_box_pack_start(GTK_BOX(work), make_transport(self), FALSE, FALSE, 0);
  self->timeline = AD_TIMELINE(ad_timeline_new());
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->timeline)), _("Timeline"));
  g_signal_connect(self->timeline, "frame-activated", G_CALLBACK(on_timeline), self);
  GtkWidget *tframe = gtk_frame_new(NULL);
  gtk_container_add(GTK_CONTAINER(tframe), GTK_WIDGET(self->timeline));
  gtk_box_pack_start(GTK_BOX(work), tframe, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(work), make_progress(self), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(work), make_bottom(self), FALSE, FALSE, 0);
  gtk_stack_add_named(self->stack, work, "work");
  gtk_box_pack_start(GTK_BOX(self), GTK_WIDGET(self->stack), TRUE, TRUE, 0);
  g_signal_connect(self->marker_list, "row-selected", G_CALLBACK(on_row_selected), self);
  ad_dig_actions_connect(self);
  gtk_widget_show_all(GTK_WIDGET(self));
  ad_dig_show_empty(self, "", "");
}

static void ad_digitiser_screen_dispose(GObject *o)
{
  AdDigitiserScreen *self = AD_DIGITISER_SCREEN(o);
  ad_dig_cancel_tracking(self, TRUE);
  ad_dig_close_trial(self);
  if (self->play_source) {
    g_source_remove(self->play_source);
    self->play_source = 0;
  }
  if (self->toplevel && self->key_handler)
    g_signal_handler_disconnect(self->toplevel, self->key_handler);
  self->key_handler = 0;
  self->toplevel = NULL;
  /* The children go with the parent's dispose: a second dispose must not
   * touch them. */
  for (int c = 0; c < AD_DIG_N_CAMS; c++)
    self->view[c] = NULL;
  self->marker_list = NULL;
  self->play = NULL;
  G_OBJECT_CLASS(ad_digitiser_screen_parent_class)->dispose(o);
}

static void ad_digitiser_screen_finalize(GObject *o)
{
  AdDigitiserScreen *self = AD_DIGITISER_SCREEN(o);
  for (int c = 0; c < AD_DIG_N_CAMS; c++)
    g_array_unref(self->point_marker[c]);
  g_strfreev(self->labels);
  G_OBJECT_CLASS(ad_digitiser_screen_parent_class)->finalize(o);
}

/* The digitiser's keys reach it before the focused widget's: connected
 * to the window while the screen is in one. */
static void on_hierarchy(GtkWidget *w, GtkWidget *previous, gpointer data)
{
  (void)previous;
  (void)data;
  AdDigitiserScreen *self = AD_DIGITISER_SCREEN(w);
  GtkWidget *top = gtk_widget_get_toplevel(w);
  if (!gtk_widget_is_toplevel(top))
    top = NULL;
  if (top == self->toplevel)
    return;
  if (self->toplevel && self->key_handler)
    g_signal_handler_disconnect(self->toplevel, self->key_handler);
  self->key_handler = 0;
  self->toplevel = top;
  if (top)
    self->key_handler = g_signal_connect(top, "key-press-event", G_CALLBACK(ad_dig_on_key), self);
}

static void on_map(GtkWidget *w, gpointer data)
{
  (void)data;
  AdDigitiserScreen *self = AD_DIGITISER_SCREEN(w);
  if (self->db && !self->model && self->wanted_trial > 0) {
    GError *error = NULL;
    if (!ad_dig_open_trial(self, self->wanted_trial, &error)) {
      ad_dig_message(self, GTK_MESSAGE_ERROR, error->message);
      g_error_free(error);
    }
  }
}

static void ad_digitiser_screen_class_init(AdDigitiserScreenClass *klass)
{
  G_OBJECT_CLASS(klass)->dispose = ad_digitiser_screen_dispose;
  G_OBJECT_CLASS(klass)->finalize = ad_digitiser_screen_finalize;
}

GtkWidget *ad_digitiser_screen_new(AdTrialKind kind)
{
  AdDigitiserScreen *self = g_object_new(AD_TYPE_DIGITISER_SCREEN, NULL);
  self->kind = kind;
  g_signal_connect(self, "hierarchy-changed", G_CALLBACK(on_hierarchy), NULL);
  g_signal_connect(self, "map", G_CALLBACK(on_map), NULL);
  return GTK_WIDGET(self);
}

GtkWidget *ad_digitiser_screen_new_static(void)
{
  return ad_digitiser_screen_new(AD_TRIAL_STATIC);
}

GtkWidget *ad_digitiser_screen_new_dynamic(void)
{
  return ad_digitiser_screen_new(AD_TRIAL_DYNAMIC);
}

/* ------------------------------------------------------------ step screen */

static gboolean screen_load(AdStepScreen *s, AdDb *db, gint64 session_id, GError **error)
{
  AdDigitiserScreen *self = AD_DIGITISER_SCREEN(s);
  ad_dig_cancel_tracking(self, TRUE);
  ad_dig_close_trial(self);
  self->db = db;
  self->session_id = session_id;
  if (!ad_dig_fill_trials(self, error))
    return FALSE;
  if (gtk_widget_get_mapped(GTK_WIDGET(self)))
    on_map(GTK_WIDGET(self), NULL);
  return TRUE;
}

static void screen_unload(AdStepScreen *s)
{
  AdDigitiserScreen *self = AD_DIGITISER_SCREEN(s);
  ad_dig_cancel_tracking(self, TRUE);
  ad_dig_close_trial(self);
  self->db = NULL;
  self->wanted_trial = 0;
}

static void step_screen_iface_init(AdStepScreenInterface *iface)
{
  iface->load = screen_load;
  iface->unload = screen_unload;
}

gboolean ad_digitiser_screen_open_trial(AdDigitiserScreen *self, gint64 trial_id, GError **error)
{
  g_return_val_if_fail(AD_IS_DIGITISER_SCREEN(self) && self->db, FALSE);
  ad_dig_cancel_tracking(self, TRUE);
  return ad_dig_open_trial(self, trial_id, error);
}

void ad_digitiser_screen_set_frame(AdDigitiserScreen *self, int frame)
{
  ad_dig_show_frame(self, frame);
}

int ad_digitiser_screen_get_frame(AdDigitiserScreen *self)
{
  return self->model ? self->frame : -1;
}

int ad_digitiser_screen_get_marker(AdDigitiserScreen *self)
{
  return self->marker;
}

void ad_digitiser_screen_add_to_header(AdDigitiserScreen *self, GtkWidget *widget)
{
  g_return_if_fail(AD_IS_DIGITISER_SCREEN(self) && GTK_IS_WIDGET(widget));
  gtk_box_pack_start(GTK_BOX(self->header), widget, FALSE, FALSE, 0);
  gtk_box_reorder_child(GTK_BOX(self->header), widget, 0);
  gtk_widget_set_margin_end(widget, 12);
  gtk_widget_show_all(widget);
}

GtkWidget *ad_digitiser_screen_get_view(AdDigitiserScreen *self, int camera)
{
  g_return_val_if_fail(camera >= 0 && camera < AD_DIG_N_CAMS, NULL);
  return GTK_WIDGET(self->view[camera]);
}
