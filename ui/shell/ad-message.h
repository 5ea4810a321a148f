/* ad-message.h — the error and confirmation dialogs of the GUI.
 *
 * Errors reach the technician as a modal message naming what failed and
 * why (the GError's message names file, field or SQLite reason).
 */
#ifndef AD_MESSAGE_H
#define AD_MESSAGE_H

#include <gtk/gtk.h>

G_BEGIN_DECLS

/* A modal error dialog titled `title` (also the window title) with the
 * error's message as secondary text; closes itself on any response. */
GtkWidget *ad_show_error(GtkWindow *parent, const char *title, const GError *error);

/* Asks "`question`" with `detail` under it, a Cancel button and a
 * destructive `action_label` button. `callback(confirmed, user_data)` runs
 * once the person answered. */
typedef void (*AdConfirmFunc)(gboolean confirmed, gpointer user_data);
void ad_confirm_destructive(GtkWindow *parent, const char *question, const char *detail,
                            const char *action_label, AdConfirmFunc callback,
                            gpointer user_data);

G_END_DECLS

#endif
