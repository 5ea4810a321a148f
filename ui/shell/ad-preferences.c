/* ad-preferences.c — display units, default cut-off, report header.
 *
 * Every widget is bound to its key with g_settings_bind, so the dialog has
 * no state of its own; only the logo (a file chooser has no file property)
 * is written by hand. The language is the system's (gettext picks it from
 * the locale): the dialog says which one is in use.
 */
#include "config.h"

#include "ad-preferences.h"

#include "ad-settings.h"

#include "ad-format.h"

#include <glib/gi18n.h>

struct _AdPreferences {
  GtkDialog parent_instance;
  GtkComboBoxText *angle_combo, *length_combo;
  GtkSpinButton *cutoff_spin;
  GtkEntry *workshop_entry;
  GtkTextView *address_view;
  GtkFileChooserButton *logo_button;
  GtkLabel *language_label;
  GSettings *settings;
};

G_DEFINE_FINAL_TYPE(AdPreferences, ad_preferences, GTK_TYPE_DIALOG)

static void on_logo_set(AdPreferences *self, GtkFileChooserButton *button)
{
  g_autofree char *path = gtk_file_chooser_get_filename(GTK_FILE_CHOOSER(button));
  g_settings_set_string(self->settings, AD_SETTINGS_WORKSHOP_LOGO, path ? path : "");
}

static void on_logo_clear(AdPreferences *self, GtkButton *button)
{
  gtk_file_chooser_unselect_all(GTK_FILE_CHOOSER(self->logo_button));
  g_settings_set_string(self->settings, AD_SETTINGS_WORKSHOP_LOGO, "");
}

static void ad_preferences_dispose(GObject *object)
{
  AdPreferences *self = AD_PREFERENCES(object);
  g_clear_object(&self->settings);
  G_OBJECT_CLASS(ad_preferences_parent_class)->dispose(object);
}

static void ad_preferences_class_init(AdPreferencesClass *klass)
{
  GtkWidgetClass *wc = GTK_WIDGET_CLASS(klass);
  G_OBJECT_CLASS(klass)->dispose = ad_preferences_dispose;
  gtk_widget_class_set_template_from_resource(wc, APP_RESOURCE_PATH "/ui/ad-preferences.ui");
  gtk_widget_class_bind_template_child(wc, AdPreferences, angle_combo);
  gtk_widget_class_bind_template_child(wc, AdPreferences, length_combo);
  gtk_widget_class_bind_template_child(wc, AdPreferences, cutoff_spin);
  gtk_widget_class_bind_template_child(wc, AdPreferences, workshop_entry);
  gtk_widget_class_bind_template_child(wc, AdPreferences, address_view);
  gtk_widget_class_bind_template_child(wc, AdPreferences, logo_button);
  gtk_widget_class_bind_template_child(wc, AdPreferences, language_label);
  gtk_widget_class_bind_template_callback(wc, on_logo_set);
  gtk_widget_class_bind_template_callback(wc, on_logo_clear);
}

static void ad_preferences_init(AdPreferences *self)
{
  gtk_widget_init_template(GTK_WIDGET(self));
}

AdPreferences *ad_preferences_new(GtkWindow *parent, GSettings *settings)
{
  g_return_val_if_fail(G_IS_SETTINGS(settings), NULL);
  AdPreferences *self = g_object_new(AD_TYPE_PREFERENCES, "use-header-bar", TRUE,
                                     "transient-for", parent, NULL);
  self->settings = g_object_ref(settings);
  g_settings_bind(settings, AD_SETTINGS_ANGLE_UNIT, self->angle_combo, "active-id",
                  G_SETTINGS_BIND_DEFAULT);
  g_settings_bind(settings, AD_SETTINGS_LENGTH_UNIT, self->length_combo, "active-id",
                  G_SETTINGS_BIND_DEFAULT);
  ad_format_spin_button(self->cutoff_spin); /* the language's decimal separator */
  g_settings_bind(settings, AD_SETTINGS_CUTOFF_HZ, self->cutoff_spin, "value",
                  G_SETTINGS_BIND_DEFAULT);
  g_settings_bind(settings, AD_SETTINGS_WORKSHOP_NAME, self->workshop_entry, "text",
                  G_SETTINGS_BIND_DEFAULT);
  g_settings_bind(settings, AD_SETTINGS_WORKSHOP_ADDRESS,
                  gtk_text_view_get_buffer(self->address_view), "text", G_SETTINGS_BIND_DEFAULT);
  g_autofree char *logo = g_settings_get_string(settings, AD_SETTINGS_WORKSHOP_LOGO);
  if (logo && *logo)
    gtk_file_chooser_set_filename(GTK_FILE_CHOOSER(self->logo_button), logo);

  const char *const *langs = g_get_language_names();
  const char *lang = langs && langs[0] ? langs[0] : "C";
  /* Translators: %s is a locale name such as "it_IT.UTF-8". */
  g_autofree char *text = g_strdup_printf(
      _("ArmDyn follows the language of the system (%s); change it in the system settings."),
      lang);
  gtk_label_set_text(self->language_label, text);
  return self;
}
