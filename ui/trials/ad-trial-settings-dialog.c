/* ad-trial-settings-dialog.c — the Analysis Settings dialog of a dynamic
 * trial (see the header): reading, checking and saving what it shows; its
 * widgets are made in ad-trial-settings-build.c. Everything is read and
 * checked on the main thread: the store row is one small read, a
 * hand-load file a few thousand CSV rows. */
#include "config.h"

#include "ad-trial-settings-dialog-private.h"

#include "ad-format.h"

#include <glib/gi18n.h>
#include <math.h>

G_DEFINE_FINAL_TYPE(AdTrialSettingsDialog, ad_trial_settings_dialog, GTK_TYPE_DIALOG)

enum { SIG_SAVED, N_SIGNALS };
static guint signals[N_SIGNALS];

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
void ad_trial_settings_dialog_update(AdTrialSettingsDialog *self)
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
  g_autofree char *t0 = ad_format_number(h->t[0], 3), *t1 = ad_format_number(h->t[h->n - 1], 3);
  g_autofree gchar *text = g_strdup_printf(
      _("%zu rows, %s to %s s%s%s"), h->n, t0, t1,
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
    ad_trial_settings_dialog_update(self);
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
    ad_trial_settings_dialog_update(self);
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
  ad_trial_settings_dialog_update(self);
  return TRUE;
}

void ad_trial_settings_dialog_on_load_set(GtkFileChooserButton *b, AdTrialSettingsDialog *self)
{
  g_autofree char *path = gtk_file_chooser_get_filename(GTK_FILE_CHOOSER(b));
  if (path)
    ad_trial_settings_dialog_set_load_file(self, path);
}

void ad_trial_settings_dialog_on_clear(AdTrialSettingsDialog *self)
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

void ad_trial_settings_dialog_on_response(AdTrialSettingsDialog *self, int response)
{
  if (response == GTK_RESPONSE_ACCEPT)
    ad_trial_settings_dialog_save(self);
  else
    gtk_widget_destroy(GTK_WIDGET(self));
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
  ad_trial_settings_dialog_update(self);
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
  ad_trial_settings_dialog_build(self);
  load(self);
  return GTK_WIDGET(self);
}
