/* ad-application.h — AdApplication, the GtkApplication of `armdyn`.
 *
 * Single instance (application id APP_ID); `startup` installs the app.*
 * actions and the accelerators, `activate` presents the one main window,
 * `open` opens a database file in it. Owns the GSettings of the program.
 */
#ifndef AD_APPLICATION_H
#define AD_APPLICATION_H

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define AD_TYPE_APPLICATION (ad_application_get_type())
G_DECLARE_FINAL_TYPE(AdApplication, ad_application, AD, APPLICATION, GtkApplication)

/* A new application (transfer full). Fails with a message on stderr and
 * returns NULL when the GSettings schema is not installed (run from the
 * build tree with GSETTINGS_SCHEMA_DIR=<build>/data). */
AdApplication *ad_application_new(void);

/* The application's settings (transfer none, lives as long as `app`). */
GSettings *ad_application_get_settings(AdApplication *app);

/* Puts `path` first in the recent databases (at most AD_RECENT_DATABASES_MAX)
 * and in the desktop's recent files. */
void ad_application_note_recent(AdApplication *app, const char *path);

/* Loads the application's CSS (data/ui/style.css) and its icon resource
 * path for the default screen, once. startup calls it; widget tests call
 * it themselves. */
void ad_application_load_style(void);

G_END_DECLS

#endif
