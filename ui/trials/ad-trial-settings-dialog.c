/* ad-trial-settings-dialog.c — the Analysis Settings dialog of a dynamic
 * trial (see the header). Everything is read and checked on the main
 * thread: the store row is one small read, a hand-load file a few
 * thousand CSV rows. */
#include "config.h"

#include "ad-trial-settings-dialog.h"

#include <glib/gi18n.h>
#include <math.h>

struct _AdTrialSettingsDialog {
  GtkDialog parent_instance;
  AdDb *db;
  gint64 trial_id;
  gchar *load_path, *load_sha256;
  GtkComboBoxText *shoulder_combo, *up_combo, *forward_combo;
  GtkComboBoxText *centre_combo, *neutral_combo; /* schema v9 */
  GtkSpinButton *mass_spin, *from_spin, *to_spin;
  GtkFileChooserButton *load_chooser;
  GtkLabel *load_label, *message_label;
  GtkToggleButton *window_check;
  GtkWidget *clear_button, *save_button;
  gboolean validation_shown; /* the message is update()'s, not a file's or the store's */
};

G_DEFINE_FINAL_TYPE(AdTrialSettingsDialog, ad_trial_settings_dialog, GTK_TYPE_DIALOG)

enum { SIG_SAVED, N_SIGNALS };
static guint signals[N_SIGNALS];

static const char *const axis_ids[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};

static void set_message(AdTrialSettingsDialog *self, const char *text, gboolean error)
{
  gtk_label_set_text(self->message_label, text ? text : "");
  GtkStyleContext *sc = gtk_widget_get_style_context(GTK_WIDGET(self->message_label));
  if (error)
    gtk_style_context_add_class(sc, "ad-field-error");
  else
    gtk_style_context_remove_class(sc, "ad-field-error");
}

/* Save only with two different axes and a window that ends after it starts. */
static void update(AdTrialSettingsDialog *self)
{
  AdAxisDir up = AD_AXIS_PZ, fw = AD_AXIS_PX;
  (void)ad_axis_dir_parse(gtk_combo_box_get_active_id(GTK_COMBO_BOX(self->up_combo)), &up);
  (void)ad_axis_dir_parse(gtk_combo_box_get_active_id(GTK_COMBO_BOX(self->forward_combo)), &fw);
  gboolean window = gtk_toggle_button_get_active(self->window_check);
  gtk_widget_set_sensitive(GTK_WIDGET(self->from_spin), window);
  gtk_widget_set_sensitive(GTK_WIDGET(self->to_spin), window);
  gtk_widget_set_sensitive(self->clear_button, self->load_path != NULL);
  const char *why = NULL;
  if ((int)up / 2 == (int)fw / 2)
    why = _("Up and forward must be two different axes.");
  else if (window && !(gtk_spin_button_get_value(self->from_spin) <
                       gtk_spin_button_get_value(self->to_spin)))
    why = _("The time window must end after it starts.");
  gtk_widget_set_sensitive(self->save_button, why == NULL);
  gtk_widget_set_tooltip_text(self->save_button, why);
  if (why)
    set_message(self, why, TRUE);
  else if (self->validation_shown)
    set_message(self, "", FALSE);
  self->validation_shown = why != NULL;
}

static void show_load(AdTrialSettingsDialog *self, const AdHandLoad *h)
{
  if (!self->load_path) {
    gtk_label_set_text(self->load_label, _("No load file: nothing pushes on the hand."));
    return;
  }
  /* Translators: rows of a load file, its time span in seconds, and whether it gives a
     moment and a point of application */
  g_autofree gchar *text = g_strdup_printf(
      _("%zu rows, %.3f to %.3f s%s%s"), h->n, h->t[0], h->t[h->n - 1],
      h->has_moment ? _(", with a moment") : "", h->has_point ? _(", at given points") : "");
  gtk_label_set_text(self->load_label, text);
}

gboolean ad_trial_settings_dialog_set_load_file(AdTrialSettingsDialog *self, const char *path)
{
  g_return_val_if_fail(AD_IS_TRIAL_SETTINGS_DIALOG(self), FALSE);
  if (!path) {
    g_clear_pointer(&self->load_path, g_free);
    g_clear_pointer(&self->load_sha256, g_free);
    gtk_file_chooser_unselect_all(GTK_FILE_CHOOSER(self->load_chooser));
    show_load(self, NULL);
    update(self);
    return TRUE;
  }
  AdHandLoad *h = NULL;
  AdError err;
  ad_error_clear(&err);
  GError *error = NULL;
  gchar *sha = NULL;
  if (ad_hand_load_read(&h, path, &err) != AD_OK || !(sha = ad_file_sha256(path, &error))) {
    set_message(self, h ? error->message : err.message, TRUE);
    g_clear_error(&error);
    ad_hand_load_free(h);
    update(self);
    return FALSE;
  }
  g_free(self->load_path);
  g_free(self->load_sha256);
  self->load_path = g_strdup(path);
  self->load_sha256 = sha;
  g_autofree gchar *shown = gtk_file_chooser_get_filename(GTK_FILE_CHOOSER(self->load_chooser));
  if (g_strcmp0(shown, path) != 0)
    gtk_file_chooser_set_filename(GTK_FILE_CHOOSER(self->load_chooser), path);
  show_load(self, h);
  ad_hand_load_free(h);
  set_message(self, "", FALSE);
  update(self);
  return TRUE;
}

static void on_load_set(GtkFileChooserButton *b, AdTrialSettingsDialog *self)
{
  g_autofree char *path = gtk_file_chooser_get_filename(GTK_FILE_CHOOSER(b));
  if (path)
    ad_trial_settings_dialog_set_load_file(self, path);
}

static void on_clear(AdTrialSettingsDialog *self)
{
  ad_trial_settings_dialog_set_load_file(self, NULL);
}

void ad_trial_settings_dialog_get(AdTrialSettingsDialog *self, AdTrialSettings *out)
{
  ad_trial_settings_init(out);
  out->shoulder = g_strcmp0(gtk_combo_box_get_active_id(GTK_COMBO_BOX(self->shoulder_combo)),
                            "fixed") == 0 ? AD_SHOULDER_FIXED : AD_SHOULDER_MOVING;
  (void)ad_axis_dir_parse(gtk_combo_box_get_active_id(GTK_COMBO_BOX(self->up_combo)),
                          &out->axes.up);
  (void)ad_axis_dir_parse(gtk_combo_box_get_active_id(GTK_COMBO_BOX(self->forward_combo)),
                          &out->axes.forward);
  (void)ad_trial_centre_parse(gtk_combo_box_get_active_id(GTK_COMBO_BOX(self->centre_combo)),
                              &out->shoulder_centre);
  out->neutral = g_strcmp0(gtk_combo_box_get_active_id(GTK_COMBO_BOX(self->neutral_combo)),
                           "static") == 0 ? AD_NEUTRAL_STATIC : AD_NEUTRAL_ANATOMICAL;
  out->hand_mass_kg = gtk_spin_button_get_value(self->mass_spin);
  out->hand_load_path = g_strdup(self->load_path);
  out->hand_load_sha256 = g_strdup(self->load_sha256);
  if (gtk_toggle_button_get_active(self->window_check)) {
    out->from_s = gtk_spin_button_get_value(self->from_spin);
    out->to_s = gtk_spin_button_get_value(self->to_spin);
  }
}

const char *ad_trial_settings_dialog_get_message(AdTrialSettingsDialog *self)
{
  return gtk_label_get_text(self->message_label);
}

gboolean ad_trial_settings_dialog_save(AdTrialSettingsDialog *self)
{
  g_return_val_if_fail(AD_IS_TRIAL_SETTINGS_DIALOG(self), FALSE);
  if (!gtk_widget_get_sensitive(self->save_button))
    return FALSE;
  AdTrialSettings s;
  ad_trial_settings_dialog_get(self, &s);
  GError *error = NULL;
  gboolean ok = ad_trial_settings_set(self->db, self->trial_id, &s, &error);
  ad_trial_settings_clear(&s);
  if (!ok) {
    set_message(self, error->message, TRUE);
    g_clear_error(&error);
    return FALSE;
  }
  g_signal_emit(self, signals[SIG_SAVED], 0);
  gtk_widget_destroy(GTK_WIDGET(self));
  return TRUE;
}

static void on_response(AdTrialSettingsDialog *self, int response)
{
  if (response == GTK_RESPONSE_ACCEPT)
    ad_trial_settings_dialog_save(self);
  else
    gtk_widget_destroy(GTK_WIDGET(self));
}

/* ---- construction ------------------------------------------------------- */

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
  g_signal_connect_swapped(c, "changed", G_CALLBACK(update), self);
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
 * first entry names the protocol's own method (set_protocol_method). */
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

/* The first entry of the centre's methods with the protocol's own. */
static void set_protocol_method(AdTrialSettingsDialog *self)
{
  g_autoptr(AdTrial) t = ad_trial_get(self->db, self->trial_id, NULL);
  g_autoptr(AdMarkerProtocol) p =
      !t ? NULL
         : t->protocol_id > 0 ? ad_marker_protocol_get(self->db, t->protocol_id, NULL)
                              : ad_marker_protocol_get_by_name(self->db, AD_DEFAULT_PROTOCOL_NAME,
                                                               NULL);
  if (!p)
    return;
  const char *id = gtk_combo_box_get_active_id(GTK_COMBO_BOX(self->centre_combo));
  g_autofree gchar *keep = g_strdup(id);
  gtk_combo_box_text_remove(self->centre_combo, 0);
  gtk_combo_box_text_insert(self->centre_combo, 0, "protocol",
                            p->shoulder_method == AD_SHOULDER_CENTRE_SCORE
                                ? _("As the marker protocol says (SCoRE)")
                                : _("As the marker protocol says (the acromion marker)"));
  gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->centre_combo), keep ? keep : "protocol");
}

static void build(AdTrialSettingsDialog *self)
{
  GtkDialog *dlg = GTK_DIALOG(self);
  gtk_window_set_title(GTK_WINDOW(self), _("Analysis Settings"));
  gtk_dialog_add_button(dlg, _("_Cancel"), GTK_RESPONSE_CANCEL);
  self->save_button = gtk_dialog_add_button(dlg, _("_Save"), GTK_RESPONSE_ACCEPT);
  gtk_style_context_add_class(gtk_widget_get_style_context(self->save_button),
                              "suggested-action");
  g_signal_connect(self, "response", G_CALLBACK(on_response), NULL);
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
  g_signal_connect(chooser, "file-set", G_CALLBACK(on_load_set), self);
  self->load_chooser = GTK_FILE_CHOOSER_BUTTON(chooser);
  self->clear_button = gtk_button_new_with_mnemonic(_("C_lear"));
  atk_object_set_name(gtk_widget_get_accessible(self->clear_button), _("Clear the load file"));
  g_signal_connect_swapped(self->clear_button, "clicked", G_CALLBACK(on_clear), self);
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
  g_signal_connect_swapped(self->window_check, "toggled", G_CALLBACK(update), self);
  gtk_grid_attach(g, GTK_WIDGET(self->window_check), 1, row++, 2, 1);
  self->from_spin = GTK_SPIN_BUTTON(gtk_spin_button_new_with_range(0.0, 1e5, 0.1));
  self->to_spin = GTK_SPIN_BUTTON(gtk_spin_button_new_with_range(0.0, 1e5, 0.1));
  gtk_spin_button_set_digits(self->from_spin, 2);
  gtk_spin_button_set_digits(self->to_spin, 2);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->from_spin)),
                      _("From, seconds"));
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->to_spin)), _("To, seconds"));
  g_signal_connect_swapped(self->from_spin, "value-changed", G_CALLBACK(update), self);
  g_signal_connect_swapped(self->to_spin, "value-changed", G_CALLBACK(update), self);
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

void ad_trial_settings_dialog_set(AdTrialSettingsDialog *self, const AdTrialSettings *s)
{
  g_return_if_fail(AD_IS_TRIAL_SETTINGS_DIALOG(self) && s);
  gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->shoulder_combo),
                              ad_shoulder_mode_name(s->shoulder));
  gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->centre_combo),
                              ad_trial_centre_name(s->shoulder_centre));
  gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->neutral_combo),
                              s->neutral == AD_NEUTRAL_STATIC ? "static" : "anatomical");
  gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->up_combo), ad_axis_dir_name(s->axes.up));
  gtk_combo_box_set_active_id(GTK_COMBO_BOX(self->forward_combo),
                              ad_axis_dir_name(s->axes.forward));
  gtk_spin_button_set_value(self->mass_spin, s->hand_mass_kg);
  gboolean window = !isnan(s->from_s) || !isnan(s->to_s);
  gtk_toggle_button_set_active(self->window_check, window);
  gtk_spin_button_set_value(self->from_spin, isnan(s->from_s) ? 0.0 : s->from_s);
  gtk_spin_button_set_value(self->to_spin, isnan(s->to_s) ? 1e5 : s->to_s);
  if (!s->hand_load_path)
    ad_trial_settings_dialog_set_load_file(self, NULL);
  else if (!ad_trial_settings_dialog_set_load_file(self, s->hand_load_path)) {
    /* keep the stored file (it may come back), say why it is unreadable */
    g_free(self->load_path);
    g_free(self->load_sha256);
    self->load_path = g_strdup(s->hand_load_path);
    self->load_sha256 = g_strdup(s->hand_load_sha256);
    gtk_label_set_text(self->load_label, s->hand_load_path);
  }
  update(self);
}

/* Shows the stored settings (the defaults when none or unreadable). */
static void load(AdTrialSettingsDialog *self)
{
  AdTrialSettings s;
  GError *error = NULL;
  gboolean ok = ad_trial_settings_get(self->db, self->trial_id, &s, &error);
  ad_trial_settings_dialog_set(self, &s);
  set_protocol_method(self);
  if (!ok) {
    set_message(self, error->message, TRUE);
    g_clear_error(&error);
  }
  ad_trial_settings_clear(&s);
}

static void ad_trial_settings_dialog_finalize(GObject *object)
{
  AdTrialSettingsDialog *self = AD_TRIAL_SETTINGS_DIALOG(object);
  g_free(self->load_path);
  g_free(self->load_sha256);
  G_OBJECT_CLASS(ad_trial_settings_dialog_parent_class)->finalize(object);
}

static void ad_trial_settings_dialog_class_init(AdTrialSettingsDialogClass *klass)
{
  G_OBJECT_CLASS(klass)->finalize = ad_trial_settings_dialog_finalize;
  signals[SIG_SAVED] = g_signal_new("settings-saved", G_TYPE_FROM_CLASS(klass),
                                    G_SIGNAL_RUN_LAST, 0, NULL, NULL, NULL, G_TYPE_NONE, 0);
}

static void ad_trial_settings_dialog_init(AdTrialSettingsDialog *self)
{
}

GtkWidget *ad_trial_settings_dialog_new(GtkWindow *parent, AdDb *db, gint64 trial_id)
{
  AdTrialSettingsDialog *self =
      g_object_new(AD_TYPE_TRIAL_SETTINGS_DIALOG, "use-header-bar", TRUE, "transient-for",
                   parent, "modal", TRUE, NULL);
  self->db = db;
  self->trial_id = trial_id;
  build(self);
  load(self);
  return GTK_WIDGET(self);
}
