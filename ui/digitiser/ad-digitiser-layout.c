/* ad-digitiser-layout.c — the Digitiser screen's widgets: the bar over
 * the views (trial, saved count, undo/redo, occluded, track), the two
 * camera views, the marker list with its legend, the frame slider with
 * play/pause, the timeline, the tracking progress with Cancel, the review
 * line, the empty page; and the handlers that only move the frame or the
 * marker. Built once, by ad_dig_build() from the instance init. */
#include "config.h"

#include "ad-digitiser-private.h"

#include <glib/gi18n.h>
#include <math.h>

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

/* A button with its icon alone, named for people and the accessibility
 * tree as its mnemonic label would have been ("Track _Backward" → "Track
 * Backward"; the tests find it by that name); the tooltip gives its key. */
static GtkWidget *icon_only_button(const char *icon, const char *mnemonic, const char *tooltip)
{
  GtkWidget *b = icon_button(icon, NULL, tooltip);
  g_autoptr(GString) name = g_string_new(mnemonic);
  g_string_replace(name, "_", "", 0);
  atk_object_set_name(gtk_widget_get_accessible(b), name->str);
  g_autofree char *tip = g_strdup_printf("%s — %s", name->str, tooltip);
  gtk_widget_set_tooltip_text(b, tip);
  return b;
}

/* The bar over the views. Track Backward and Occluded are icons alone
 * (their names in the tooltips and the accessibility tree): with every
 * button in words the bar asked 1168 px in English, 1280 in Italian, and
 * the session page 1390 / 1502 px — more than a 1366 px laptop screen
 * (tests/ui/test-digitiser-width.c). Track Forward, the step most used,
 * and Hold Still keep their words. */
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
  /* The trial's name ellipsized rather than a fixed 260 px: in Italian
   * the bar's buttons left no room for it beside the session sidebar on a
   * 1600 px screen (tests/ui/test-digitiser-width.c). */
  gtk_widget_set_size_request(GTK_WIDGET(self->trial_combo), 150, -1);
  GList *cells = gtk_cell_layout_get_cells(GTK_CELL_LAYOUT(self->trial_combo));
  for (GList *l = cells; l; l = l->next)
    if (GTK_IS_CELL_RENDERER_TEXT(l->data))
      g_object_set(l->data, "ellipsize", PANGO_ELLIPSIZE_END, NULL);
  g_list_free(cells);
  gtk_box_pack_start(GTK_BOX(bar), lbl, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(bar), GTK_WIDGET(self->trial_combo), FALSE, FALSE, 0);

  GtkWidget *edit = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 0);
  gtk_style_context_add_class(gtk_widget_get_style_context(edit), "linked");
  self->undo_button = icon_button("edit-undo-symbolic", NULL, _("Undo (Ctrl+Z)"));
  self->redo_button = icon_button("edit-redo-symbolic", NULL, _("Redo (Ctrl+Shift+Z)"));
  gtk_box_pack_start(GTK_BOX(edit), self->undo_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(edit), self->redo_button, FALSE, FALSE, 0);
  GtkWidget *track = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 0);
  gtk_style_context_add_class(gtk_widget_get_style_context(track), "linked");
  self->track_back_button = icon_only_button("media-seek-backward-symbolic", _("Track _Backward"),
                                             _("Track backward (Shift+T)"));
  self->track_fwd_button =
      icon_button("media-seek-forward-symbolic", _("_Track Forward"), _("Track forward (T)"));
  gtk_box_pack_start(GTK_BOX(track), self->track_back_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(track), self->track_fwd_button, FALSE, FALSE, 0);
  gtk_style_context_add_class(gtk_widget_get_style_context(self->track_fwd_button),
                              "suggested-action");
  self->occluded_button =
      icon_only_button("view-conceal-symbolic", _("_Occluded"),
                       _("Mark the current marker hidden in this frame (O)"));
  self->hold_button = icon_button("changes-prevent-symbolic", _("_Hold Still"),
                                  _("Carry the markers placed in this frame through the frames in "
                                    "which they stay still (H)"));
  gtk_box_pack_end(GTK_BOX(bar), track, FALSE, FALSE, 0);
  gtk_box_pack_end(GTK_BOX(bar), self->hold_button, FALSE, FALSE, 6);
  gtk_box_pack_end(GTK_BOX(bar), self->occluded_button, FALSE, FALSE, 0);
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
  atk_object_set_name(gtk_widget_get_accessible(legend), _("Legend of the marker states"));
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
    atk_object_set_name(gtk_widget_get_accessible(sym), ad_dig_state_text(st[i]));
    GtkWidget *l = gtk_label_new(ad_dig_state_text(st[i]));
    gtk_style_context_add_class(gtk_widget_get_style_context(l), "dim-label");
    gtk_box_pack_start(GTK_BOX(item), sym, FALSE, FALSE, 0);
    gtk_box_pack_start(GTK_BOX(item), l, FALSE, FALSE, 0);
    gtk_container_add(GTK_CONTAINER(legend), item);
  }
  gtk_box_pack_start(GTK_BOX(box), legend, FALSE, FALSE, 0);
  /* The points saved, under the legend: in the bar over the views they
   * took the room of the trial's name, cut at 1366 px to "Dynamic trial
   * 1: lift forward to hori…" (look15; tests/ui/test-digitiser-width.c). */
  GtkWidget *saved = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  GtkWidget *saved_icon = gtk_image_new_from_icon_name("emblem-ok-symbolic", GTK_ICON_SIZE_BUTTON);
  gtk_style_context_add_class(gtk_widget_get_style_context(saved_icon), "dim-label");
  self->saved_label = GTK_LABEL(gtk_label_new(""));
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->saved_label)),
                              "dim-label");
  gtk_box_pack_start(GTK_BOX(saved), saved_icon, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(saved), GTK_WIDGET(self->saved_label), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(box), saved, FALSE, FALSE, 0);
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
  /* The keys only, the whole of it in the tooltip: with "Click: place"
   * first, the Italian line was cut at 1366 px (look16). */
  GtkWidget *hint = gtk_label_new(
      _("Enter: accept the ring · Tab: next marker · ←/→: frame · Ctrl+1/2: one view"));
  gtk_widget_set_tooltip_text(hint, _("Click places the current marker and goes to the next "
                                      "one; Enter accepts the ring; Tab goes to the next marker, "
                                      "←/→ one frame, Ctrl+1/2 shows one view"));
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

/* The timeline's strips keep within a fifth of the screen's height: at
 * 1366 × 768 the static trial's 16 strips took 232 px (look21). */
static void on_allocate(GtkWidget *w, GdkRectangle *a, AdDigitiserScreen *self)
{
  (void)w;
  ad_timeline_set_height_budget(self->timeline, a->height / 5);
}

void ad_dig_build(AdDigitiserScreen *self)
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
  g_signal_connect(self, "size-allocate", G_CALLBACK(on_allocate), self);
  ad_dig_actions_connect(self);
  gtk_widget_show_all(GTK_WIDGET(self));
  ad_dig_show_empty(self, "", "");
}
