/* ad-trial-settings-build.c — the Analysis Settings dialog's widgets:
 * the shoulder's model, centre method and angles' zero, the hand load
 * (mass or file), the lab's axes and the time window, each with an
 * accessible name, wired to the dialog's checks.
 * Part of AdTrialSettingsDialog (ad-trial-settings-dialog.c;
 * ad-trial-settings-dialog-private.h).
 */
#include "config.h"

#include "ad-trial-settings-dialog-private.h"

#include "ad-format.h"

#include <glib/gi18n.h>

static const char *const axis_ids[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};

static GtkWidget *caption(const char *text, GtkWidget *target)
{
  GtkWidget *l = gtk_label_new_with_mnemonic(text);
  gtk_label_set_xalign(GTK_LABEL(l), 1.0);
  gtk_label_set_mnemonic_widget(GTK_LABEL(l), target);
  gtk_style_context_add_class(gtk_widget_get_style_context(l), "dim-label");
  return l;
}

static GtkComboBoxText *axis_combo(AdTrialSettingsDialog *self, const char *name)
{
  /* axis symbols, the same in every language */
  const char *labels[6] = {"+X", "−X", "+Y", "−Y", "+Z", "−Z"};
  GtkComboBoxText *c = GTK_COMBO_BOX_TEXT(gtk_combo_box_text_new());
  for (int k = 0; k < 6; k++)
    gtk_combo_box_text_append(c, axis_ids[k], labels[k]);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(c)), name);
  g_signal_connect_swapped(c, "changed", G_CALLBACK(ad_trial_settings_dialog_update), self);
  return c;
}

static GtkWidget *dim_label(const char *text)
{
  GtkWidget *l = gtk_label_new(text);
  gtk_label_set_xalign(GTK_LABEL(l), 0.0);
  gtk_label_set_line_wrap(GTK_LABEL(l), TRUE);
  gtk_label_set_max_width_chars(GTK_LABEL(l), 56);
  gtk_style_context_add_class(gtk_widget_get_style_context(l), "dim-label");
  return l;
}

/* The shoulder centre's method and the angles' zero (issue 10, v9); the
 * first entry names the protocol's own method (set_protocol_method,
 * ad-trial-settings-dialog.c). */
static int build_centre_neutral(AdTrialSettingsDialog *self, GtkGrid *g, int row)
{
  self->centre_combo = GTK_COMBO_BOX_TEXT(gtk_combo_box_text_new());
  gtk_combo_box_text_append(self->centre_combo, "protocol", _("As the marker protocol says"));
  gtk_combo_box_text_append(self->centre_combo, "acromion", _("The acromion marker"));
  gtk_combo_box_text_append(self->centre_combo, "score",
                            _("SCoRE: the centre of rotation found from the trial"));
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->centre_combo)),
                      _("Shoulder centre method"));
  gtk_grid_attach(g, caption(_("Centre _method"), GTK_WIDGET(self->centre_combo)), 0, row, 1, 1);
  gtk_grid_attach(g, GTK_WIDGET(self->centre_combo), 1, row++, 2, 1);
  gtk_grid_attach(g, dim_label(_("SCoRE (Ehrig et al. 2006) needs the arm to move about the "
                                 "shoulder in more than one direction.")), 1, row++, 2, 1);
  self->neutral_combo = GTK_COMBO_BOX_TEXT(gtk_combo_box_text_new());
  gtk_combo_box_text_append(self->neutral_combo, "anatomical",
                            _("The model's zero (arm hanging, palm forward)"));
  gtk_combo_box_text_append(self->neutral_combo, "static", _("The static trial's posture"));
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->neutral_combo)),
                      _("Angles measured from"));
  gtk_grid_attach(g, caption(_("_Angles from"), GTK_WIDGET(self->neutral_combo)), 0, row, 1, 1);
  gtk_grid_attach(g, GTK_WIDGET(self->neutral_combo), 1, row++, 2, 1);
  return row;
}

void ad_trial_settings_dialog_build(AdTrialSettingsDialog *self)
{
  GtkDialog *dlg = GTK_DIALOG(self);
  gtk_window_set_title(GTK_WINDOW(self), _("Analysis Settings"));
  gtk_dialog_add_button(dlg, _("_Cancel"), GTK_RESPONSE_CANCEL);
  self->save_button = gtk_dialog_add_button(dlg, _("_Save"), GTK_RESPONSE_ACCEPT);
  gtk_style_context_add_class(gtk_widget_get_style_context(self->save_button),
                              "suggested-action");
  g_signal_connect(self, "response", G_CALLBACK(ad_trial_settings_dialog_on_response), NULL);
  GtkGrid *g = GTK_GRID(gtk_grid_new());
  g_object_set(g, "margin", 18, "row-spacing", 8, "column-spacing", 12, NULL);
  int row = 0;
  self->shoulder_combo = GTK_COMBO_BOX_TEXT(gtk_combo_box_text_new());
  gtk_combo_box_text_append(self->shoulder_combo, "moving",
                            _("Moves with its marker (shoulder girdle free)"));
  gtk_combo_box_text_append(self->shoulder_combo, "fixed", _("Fixed (the paper's model)"));
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->shoulder_combo)),
                      _("Shoulder centre"));
  gtk_grid_attach(g, caption(_("_Shoulder centre"), GTK_WIDGET(self->shoulder_combo)), 0, row, 1,
                  1);
  gtk_grid_attach(g, GTK_WIDGET(self->shoulder_combo), 1, row++, 2, 1);
  gtk_grid_attach(g, dim_label(_("Without its marker in the dynamic trial the shoulder stays "
                                 "fixed.")), 1, row++, 2, 1);
  row = build_centre_neutral(self, g, row);
  self->mass_spin = GTK_SPIN_BUTTON(gtk_spin_button_new_with_range(0.0, 50.0, 0.1));
  gtk_spin_button_set_digits(self->mass_spin, 2);
  ad_format_spin_button(self->mass_spin); /* 0,50 in Italian; either separator typed */
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->mass_spin)),
                      _("Mass held in the hand in kilograms"));
  gtk_grid_attach(g, caption(_("_Held in the hand (kg)"), GTK_WIDGET(self->mass_spin)), 0, row,
                  1, 1);
  gtk_grid_attach(g, GTK_WIDGET(self->mass_spin), 1, row++, 1, 1);
  GtkWidget *chooser = gtk_file_chooser_button_new(_("Hand Load File"),
                                                   GTK_FILE_CHOOSER_ACTION_OPEN);
  GtkFileFilter *f = gtk_file_filter_new();
  gtk_file_filter_set_name(f, _("Load files (CSV)"));
  gtk_file_filter_add_pattern(f, "*.csv");
  gtk_file_filter_add_pattern(f, "*.CSV");
  gtk_file_chooser_add_filter(GTK_FILE_CHOOSER(chooser), f);
  atk_object_set_name(gtk_widget_get_accessible(chooser), _("Hand load file"));
  g_signal_connect(chooser, "file-set", G_CALLBACK(ad_trial_settings_dialog_on_load_set), self);
  self->load_chooser = GTK_FILE_CHOOSER_BUTTON(chooser);
  self->clear_button = gtk_button_new_with_mnemonic(_("C_lear"));
  atk_object_set_name(gtk_widget_get_accessible(self->clear_button), _("Clear the load file"));
  g_signal_connect_swapped(self->clear_button, "clicked",
                           G_CALLBACK(ad_trial_settings_dialog_on_clear), self);
  gtk_grid_attach(g, caption(_("Hand _load"), chooser), 0, row, 1, 1);
  gtk_grid_attach(g, chooser, 1, row, 1, 1);
  gtk_grid_attach(g, self->clear_button, 2, row++, 1, 1);
  self->load_label = GTK_LABEL(dim_label(NULL));
  gtk_grid_attach(g, GTK_WIDGET(self->load_label), 1, row++, 2, 1);
  gtk_grid_attach(g, dim_label(_("Columns t, Fx_N, Fy_N, Fz_N (optional Mx_Nm, My_Nm, Mz_Nm and "
                                 "px_m, py_m, pz_m): what the environment does to the hand, in "
                                 "the lab's axes. Outside its time span no load is applied.")),
                  1, row++, 2, 1);
  self->up_combo = axis_combo(self, _("Lab axis pointing up"));
  self->forward_combo = axis_combo(self, _("Lab axis the subject faces"));
  gtk_grid_attach(g, caption(_("Lab axis _up"), GTK_WIDGET(self->up_combo)), 0, row, 1, 1);
  gtk_grid_attach(g, GTK_WIDGET(self->up_combo), 1, row++, 1, 1);
  gtk_grid_attach(g, caption(_("Subject _faces"), GTK_WIDGET(self->forward_combo)), 0, row, 1, 1);
  gtk_grid_attach(g, GTK_WIDGET(self->forward_combo), 1, row++, 1, 1);
  self->window_check = GTK_TOGGLE_BUTTON(
      gtk_check_button_new_with_mnemonic(_("Analyse only _part of the trial")));
  g_signal_connect_swapped(self->window_check, "toggled",
                           G_CALLBACK(ad_trial_settings_dialog_update), self);
  gtk_grid_attach(g, GTK_WIDGET(self->window_check), 1, row++, 2, 1);
  self->from_spin = GTK_SPIN_BUTTON(gtk_spin_button_new_with_range(0.0, 1e5, 0.1));
  self->to_spin = GTK_SPIN_BUTTON(gtk_spin_button_new_with_range(0.0, 1e5, 0.1));
  gtk_spin_button_set_digits(self->from_spin, 2);
  gtk_spin_button_set_digits(self->to_spin, 2);
  ad_format_spin_button(self->from_spin);
  ad_format_spin_button(self->to_spin);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->from_spin)),
                      _("From, seconds"));
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->to_spin)), _("To, seconds"));
  g_signal_connect_swapped(self->from_spin, "value-changed",
                           G_CALLBACK(ad_trial_settings_dialog_update), self);
  g_signal_connect_swapped(self->to_spin, "value-changed",
                           G_CALLBACK(ad_trial_settings_dialog_update), self);
  GtkWidget *range = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  gtk_box_pack_start(GTK_BOX(range), GTK_WIDGET(self->from_spin), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(range), gtk_label_new(_("to")), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(range), GTK_WIDGET(self->to_spin), FALSE, FALSE, 0);
  gtk_grid_attach(g, caption(_("Time window (s)"), GTK_WIDGET(self->from_spin)), 0, row, 1, 1);
  gtk_grid_attach(g, range, 1, row++, 2, 1);
  self->message_label = GTK_LABEL(dim_label(NULL));
  gtk_grid_attach(g, GTK_WIDGET(self->message_label), 0, row++, 3, 1);
  gtk_container_add(GTK_CONTAINER(gtk_dialog_get_content_area(dlg)), GTK_WIDGET(g));
  gtk_widget_show_all(GTK_WIDGET(g));
}
