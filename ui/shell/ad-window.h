/* ad-window.h — AdWindow, the main window of `armdyn`.
 *
 * Holds the open store (one per window) and the three levels of UI.md:
 * Patients → Patient → Session, plus the welcome page shown when no store
 * is open (the first run offers the demo database there). Stores are
 * opened in a worker thread (AdWorkerBar); a file that cannot be opened
 * (corrupt, foreign, newer) gives an error dialog and leaves the window as
 * it was.
 */
#ifndef AD_WINDOW_H
#define AD_WINDOW_H

#include "ad-application.h"
#include "ad-patient-list.h"
#include "ad-session-page.h"
#include "ad-worker-bar.h"
#include "armdyn-db.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define AD_TYPE_WINDOW (ad_window_get_type())
G_DECLARE_FINAL_TYPE(AdWindow, ad_window, AD, WINDOW, GtkApplicationWindow)

AdWindow *ad_window_new(AdApplication *app);

/* What a plain start opens: the most recent database that still exists,
 * else the default one (ad_db_default_path) if it exists, else the welcome
 * page with the demo database offered. */
void ad_window_open_default(AdWindow *self);

/* Opens `file` (a missing file is created as a new, empty database). */
void ad_window_open_file(AdWindow *self, GFile *file);

/* Opens the demo database (ad_window_demo_path), making it first when it
 * does not exist yet. */
void ad_window_open_demo(AdWindow *self);

/* $XDG_DATA_HOME/armdyn/demo.db, newly allocated. */
char *ad_window_demo_path(void);

/* The open store (transfer none) or NULL. */
AdDb *ad_window_get_db(AdWindow *self);

/* Levels: "welcome", "patients", "patient", "session". */
const char *ad_window_get_level(AdWindow *self);
gboolean ad_window_show_patient(AdWindow *self, gint64 patient_id);
gboolean ad_window_show_session(AdWindow *self, gint64 session_id);
void ad_window_go_back(AdWindow *self);

/* An in-app notification (UI.md) that can be dismissed; hides by itself
 * after a few seconds. */
void ad_window_notify(AdWindow *self, const char *text);
/* The notification shown now (owned by the window), NULL when none. */
const char *ad_window_get_notification(AdWindow *self);

AdPatientList *ad_window_get_patient_list(AdWindow *self);
AdSessionPage *ad_window_get_session_page(AdWindow *self);
AdWorkerBar *ad_window_get_worker_bar(AdWindow *self);

G_END_DECLS

#endif
