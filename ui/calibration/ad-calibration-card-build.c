/* ad-calibration-card-build.c — the calibration card's widgets and type
 * (ad-calibration-card.h). Its data in and out (the cube, the clicks, the
 * results) are in ad-calibration-card-data.c. */
#include "config.h"

#include "ad-calibration-card-private.h"

#include <glib/gi18n.h>

G_DEFINE_FINAL_TYPE(AdCalibrationCard, ad_calibration_card, GTK_TYPE_BOX)

guint ad_calibration_card_signals[N_SIGNALS];

/* ---- construction ------------------------------------------------------- */

static GtkWidget *icon_button(const char *icon, const char *tooltip)
{
  GtkWidget *b = gtk_button_new_from_icon_name(icon, GTK_ICON_SIZE_BUTTON);
  gtk_widget_set_tooltip_text(b, tooltip);
  atk_object_set_name(gtk_widget_get_accessible(b), tooltip);
  return b;
}

static GtkWidget *add_column(AdCalibrationCard *self, const char *title, int col, double xalign)
{
  GtkCellRenderer *r = gtk_cell_renderer_text_new();
  g_object_set(r, "xalign", xalign, "ypad", 0, NULL);
  GtkTreeViewColumn *c = gtk_tree_view_column_new_with_attributes(title, r, "text", col, NULL);
  gtk_tree_view_column_set_expand(c, TRUE);
  gtk_tree_view_append_column(self->table, c);
  return GTK_WIDGET(self->table);
}

static void build(AdCalibrationCard *self)
{
  GtkBox *box = GTK_BOX(self);
  gtk_orientable_set_orientation(GTK_ORIENTABLE(self), GTK_ORIENTATION_VERTICAL);
  /* 4 px between the rows: with the cube frame's slider shown the Italian
   * Calibration step needed 720 px at 1366 px, 2 more than 768 px hold */
  gtk_box_set_spacing(box, 4);
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self)), "ad-card");

  /* Title, file, Choose. */
  GtkWidget *head = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 8);
  /* Translators: title of a camera's calibration card, camera number from 1 */
  g_autofree char *title = g_strdup_printf(_("Camera %d"), self->camera_index + 1);
  GtkWidget *tl = gtk_label_new(title);
  gtk_style_context_add_class(gtk_widget_get_style_context(tl), "ad-subtitle");
  /* The file's name only: empty until a video is chosen (the frame says
   * "No video"); a refusal goes in the wrapped line under the row, which a
   * narrow card would otherwise cut to "Nessun…el cubo". */
  self->file_label = GTK_LABEL(gtk_label_new(NULL));
  gtk_label_set_ellipsize(self->file_label, PANGO_ELLIPSIZE_MIDDLE);
  gtk_label_set_xalign(self->file_label, 0.0);
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->file_label)),
                              "dim-label");
  GtkWidget *choose = self->choose_button = gtk_button_new_with_mnemonic(_("C_hoose Cube Video…"));
  /* Translators: accessible name of a camera's Choose Cube Video button */
  g_autofree char *choose_acc = g_strdup_printf(_("Choose the cube video of camera %d"),
                                                self->camera_index + 1);
  atk_object_set_name(gtk_widget_get_accessible(choose), choose_acc);
  g_signal_connect(choose, "clicked", G_CALLBACK(ad_calibration_card_on_choose), self);
  gtk_box_pack_start(GTK_BOX(head), tl, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(head), GTK_WIDGET(self->file_label), TRUE, TRUE, 0);
  gtk_box_pack_end(GTK_BOX(head), choose, FALSE, FALSE, 0);
  gtk_box_pack_start(box, head, FALSE, FALSE, 0);
  self->file_error = GTK_LABEL(gtk_label_new(NULL));
  gtk_label_set_line_wrap(self->file_error, TRUE);
  gtk_label_set_xalign(self->file_error, 0.0);
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->file_error)),
                              "ad-field-error");
  gtk_widget_set_no_show_all(GTK_WIDGET(self->file_error), TRUE);
  gtk_box_pack_start(box, GTK_WIDGET(self->file_error), FALSE, FALSE, 0);

  /* The frame. */
  GtkWidget *frame = gtk_frame_new(NULL);
  self->view = AD_VIDEO_VIEW(ad_video_view_new());
  /* 320 × 180 at least, larger as the window allows: the two cards side
   * by side fit a 1366 × 768 screen (a 240 px minimum did not). */
  gtk_widget_set_size_request(GTK_WIDGET(self->view), 320, 180);
  /* Translators: accessible name of a camera's cube frame, camera number from 1 */
  g_autofree char *view_acc = g_strdup_printf(_("Camera %d cube frame"), self->camera_index + 1);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->view)), view_acc);
  g_signal_connect(self->view, "image-clicked", G_CALLBACK(ad_calibration_card_on_clicked), self);
  g_signal_connect(self->view, "image-pressed", G_CALLBACK(ad_calibration_card_on_pressed), self);
  g_signal_connect(self->view, "image-dragged", G_CALLBACK(ad_calibration_card_on_dragged), self);
  g_signal_connect(self->view, "image-released", G_CALLBACK(ad_calibration_card_on_released), self);
  g_signal_connect(self->view, "key-press-event", G_CALLBACK(ad_calibration_card_on_key), self);
  /* The zoom hint over the frame's top left corner: a line of the card
   * would make the Calibration step taller than a 768 px screen holds. */
  GtkWidget *overlay = gtk_overlay_new();
  gtk_container_add(GTK_CONTAINER(overlay), GTK_WIDGET(self->view));
  GtkWidget *zoom = GTK_WIDGET(ad_calibration_card_zoom_hint_new(self));
  gtk_overlay_add_overlay(GTK_OVERLAY(overlay), zoom);
  gtk_overlay_set_overlay_pass_through(GTK_OVERLAY(overlay), zoom, TRUE);
  gtk_container_add(GTK_CONTAINER(frame), overlay);
  gtk_box_pack_start(box, frame, TRUE, TRUE, 0);
  static const GtkTargetEntry uri = {(char *)"text/uri-list", 0, 0};
  gtk_drag_dest_set(GTK_WIDGET(self), GTK_DEST_DEFAULT_ALL, &uri, 1, GDK_ACTION_COPY);
  g_signal_connect(self, "drag-data-received", G_CALLBACK(ad_calibration_card_on_drop), self);

  /* Frame slider and number. */
  self->frame_row = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  self->frame_adj = gtk_adjustment_new(0, 0, 0, 1, 10, 0);
  GtkWidget *fl = gtk_label_new(_("Cube frame"));
  gtk_style_context_add_class(gtk_widget_get_style_context(fl), "dim-label");
  GtkWidget *scale = gtk_scale_new(GTK_ORIENTATION_HORIZONTAL, self->frame_adj);
  gtk_scale_set_draw_value(GTK_SCALE(scale), FALSE);
  atk_object_set_name(gtk_widget_get_accessible(scale), _("Cube frame"));
  GtkWidget *spin = gtk_spin_button_new(self->frame_adj, 1, 0);
  atk_object_set_name(gtk_widget_get_accessible(spin), _("Cube frame number"));
  g_signal_connect(self->frame_adj, "value-changed", G_CALLBACK(ad_calibration_card_on_frame_changed), self);
  gtk_box_pack_start(GTK_BOX(self->frame_row), fl, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(self->frame_row), scale, TRUE, TRUE, 0);
  gtk_box_pack_start(GTK_BOX(self->frame_row), spin, FALSE, FALSE, 0);
  gtk_box_pack_start(box, self->frame_row, FALSE, FALSE, 0);
  /* shown with a video of more than one frame: its children now, since
   * show_all stops at a no-show-all widget (the row was shown empty, and a
   * recording's cube frame could not be chosen: look17) */
  gtk_widget_show(fl);
  gtk_widget_show(scale);
  gtk_widget_show(spin);
  gtk_widget_set_no_show_all(self->frame_row, TRUE);

  /* Sketch beside progress, next point, actions, summary. */
  GtkWidget *row = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 12);
  self->sketch = AD_CUBE_SKETCH(ad_cube_sketch_new());
  gtk_widget_set_size_request(GTK_WIDGET(self->sketch), 170, 140);
  GtkWidget *info = gtk_box_new(GTK_ORIENTATION_VERTICAL, 4);
  self->progress_label = GTK_LABEL(gtk_label_new(NULL));
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->progress_label)),
                              "ad-heading");
  self->next_label = GTK_LABEL(gtk_label_new(NULL));
  /* Translators: accessible name of the line saying which point to click next */
  g_autofree char *next_acc = g_strdup_printf(_("Camera %d next point"), self->camera_index + 1);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->next_label)), next_acc);
  self->summary_label = GTK_LABEL(gtk_label_new(_("The residuals appear from 6 points on.")));
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->summary_label)),
                              "dim-label");
  GtkLabel *labels[] = {self->progress_label, self->next_label, self->summary_label};
  for (gsize k = 0; k < G_N_ELEMENTS(labels); k++) {
    gtk_label_set_xalign(labels[k], 0.0);
    gtk_label_set_line_wrap(labels[k], TRUE);
    gtk_label_set_max_width_chars(labels[k], 30);
    gtk_label_set_width_chars(labels[k], 20);
  }
  GtkWidget *actions = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  self->undo_button = icon_button("edit-undo-symbolic", _("Undo the last change (Ctrl+Z)"));
  self->exclude_button = gtk_button_new_with_label(_("Skip")); /* refresh sets it */
  self->remove_button = icon_button("edit-delete-symbolic", _("Remove the selected point (Delete)"));
  g_signal_connect_swapped(self->undo_button, "clicked", G_CALLBACK(ad_calibration_card_on_undo), self);
  g_signal_connect_swapped(self->exclude_button, "clicked", G_CALLBACK(ad_calibration_card_on_exclude), self);
  g_signal_connect_swapped(self->remove_button, "clicked", G_CALLBACK(ad_calibration_card_on_remove), self);
  gtk_box_pack_start(GTK_BOX(actions), self->undo_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(actions), self->exclude_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(actions), self->remove_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(info), GTK_WIDGET(self->progress_label), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(info), GTK_WIDGET(self->next_label), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(info), actions, FALSE, FALSE, 6);
  gtk_box_pack_start(GTK_BOX(info), GTK_WIDGET(self->summary_label), FALSE, FALSE, 0);

  /* The points, in clicking order. */
  self->store = gtk_list_store_new(N_COLS, G_TYPE_INT, G_TYPE_STRING, G_TYPE_STRING,
                                   G_TYPE_STRING, G_TYPE_STRING, G_TYPE_STRING);
  self->table = GTK_TREE_VIEW(gtk_tree_view_new_with_model(GTK_TREE_MODEL(self->store)));
  g_object_unref(self->store);
  /* Translators: accessible name of a camera's table of control points */
  g_autofree char *table_acc = g_strdup_printf(_("Camera %d control points"),
                                               self->camera_index + 1);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->table)), table_acc);
  add_column(self, _("Point"), COL_ID, 0.0);
  add_column(self, _("u (px)"), COL_U, 1.0);
  add_column(self, _("v (px)"), COL_V, 1.0);
  add_column(self, _("Residual (px)"), COL_RESIDUAL, 1.0);
  add_column(self, _("State"), COL_STATE, 0.0);
  self->table_changed_id = g_signal_connect(gtk_tree_view_get_selection(self->table), "changed",
                                            G_CALLBACK(ad_calibration_card_on_table_selection), self);
  g_signal_connect(self->table, "key-press-event", G_CALLBACK(ad_calibration_card_on_key), self);
  GtkWidget *sw = gtk_scrolled_window_new(NULL, NULL);
  gtk_scrolled_window_set_policy(GTK_SCROLLED_WINDOW(sw), GTK_POLICY_NEVER,
                                 GTK_POLICY_AUTOMATIC);
  gtk_scrolled_window_set_shadow_type(GTK_SCROLLED_WINDOW(sw), GTK_SHADOW_IN);
  /* three rows and the header: a fourth made the Italian window 778 px
   * tall on a 768 px screen with no window manager (look16) */
  gtk_scrolled_window_set_min_content_height(GTK_SCROLLED_WINDOW(sw), 78);
  gtk_container_add(GTK_CONTAINER(sw), GTK_WIDGET(self->table));

  gtk_box_pack_start(GTK_BOX(row), GTK_WIDGET(self->sketch), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(row), info, TRUE, TRUE, 0);
  gtk_box_pack_start(box, row, FALSE, FALSE, 0);
  gtk_box_pack_start(box, sw, FALSE, FALSE, 0);
  gtk_widget_show_all(GTK_WIDGET(self));
}

static void ad_calibration_card_dispose(GObject *object)
{
  AdCalibrationCard *self = AD_CALIBRATION_CARD(object);
  if (self->opening)
    g_cancellable_cancel(self->opening);
  g_clear_object(&self->opening);
  g_clear_handle_id(&self->zoom_idle, g_source_remove);
  G_OBJECT_CLASS(ad_calibration_card_parent_class)->dispose(object);
}

static void ad_calibration_card_finalize(GObject *object)
{
  AdCalibrationCard *self = AD_CALIBRATION_CARD(object);
  ad_calibration_card_free_cube(self);
  g_free(self->video);
  g_free(self->other_video);
  g_free(self->folder);
  ad_image8_free(self->grey);
  g_array_unref(self->undo);
  g_array_unref(self->overlay_point);
  G_OBJECT_CLASS(ad_calibration_card_parent_class)->finalize(object);
}

static void ad_calibration_card_class_init(AdCalibrationCardClass *klass)
{
  G_OBJECT_CLASS(klass)->dispose = ad_calibration_card_dispose;
  G_OBJECT_CLASS(klass)->finalize = ad_calibration_card_finalize;
  ad_calibration_card_signals[SIG_CHANGED] = g_signal_new("changed", G_TYPE_FROM_CLASS(klass), G_SIGNAL_RUN_LAST, 0,
                                      NULL, NULL, NULL, G_TYPE_NONE, 0);
}

static void ad_calibration_card_init(AdCalibrationCard *self)
{
  self->selected = self->dragging = -1;
  self->grey_frame = -1;
  self->undo = g_array_new(FALSE, FALSE, sizeof(UndoStep));
  self->overlay_point = g_array_new(FALSE, FALSE, sizeof(int));
}

GtkWidget *ad_calibration_card_new(int camera_index)
{
  AdCalibrationCard *self = g_object_new(AD_TYPE_CALIBRATION_CARD, NULL);
  self->camera_index = camera_index;
  build(self);
  ad_calibration_card_set_view(self, NULL);
  ad_calibration_card_refresh(self);
  return GTK_WIDGET(self);
}

