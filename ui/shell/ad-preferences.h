/* ad-preferences.h — the Preferences dialog, bound to GSettings.
 * Changes apply at once (no Apply button), as GNOME preferences do. */
#ifndef AD_PREFERENCES_H
#define AD_PREFERENCES_H

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define AD_TYPE_PREFERENCES (ad_preferences_get_type())
G_DECLARE_FINAL_TYPE(AdPreferences, ad_preferences, AD, PREFERENCES, GtkDialog)

/* A new dialog over `settings` (org.armdyn.ArmDyn, referenced). */
AdPreferences *ad_preferences_new(GtkWindow *parent, GSettings *settings);

G_END_DECLS

#endif
