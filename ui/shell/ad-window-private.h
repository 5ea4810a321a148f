/* ad-window-private.h — what the files of AdWindow share (not installed).
 *
 * AdWindow is split by what its parts do: ad-window.c (notifications,
 * Analyse, the other win.* actions, the instance), ad-window-levels.c (the
 * levels and the header bar), ad-window-open.c (opening the store),
 * ad-window-records.c (the patient and session actions) and
 * ad-window-database.c (the database actions). All see the instance
 * struct here.
 */
#ifndef AD_WINDOW_PRIVATE_H
#define AD_WINDOW_PRIVATE_H

#include "ad-patient-page.h"
#include "ad-window.h"

struct _AdWindow {
  GtkApplicationWindow parent_instance;

  GtkHeaderBar *header_bar;
  GtkWidget *back_button;
  GtkMenuButton *menu_button;
  GtkButton *primary_button;
  GtkWidget *saved_label;
  AdWorkerBar *worker_bar;
  GtkStack *stack;
  AdPatientList *patient_list;
  AdPatientPage *patient_page;
  AdSessionPage *session_page;
  GtkRevealer *notification_revealer;
  GtkLabel *notification_label;
  GtkLabel *welcome_title;
  GtkLabel *welcome_text;
  GtkWidget *welcome_buttons; /* insensitive while a store is being opened or made */
  GMenu *recent_section;

  GSettings *settings; /* the application's, referenced */
  AdDb *db;            /* owned; NULL on the welcome page */
  guint notification_timeout;
  gboolean exit_when_ready; /* ARMDYN_EXIT_WHEN_READY: benchmark of the start-up */
  gulong ready_handler;     /* "draw" handler that reports the first usable frame */
  gulong first_frame_handler; /* "draw" handler that reports the first frame at all */
};
/* Sets the titles, the back button and the primary action for the level
 * shown (ad-window-levels.c). */
void ad_window_update_header(AdWindow *self);

/* Enables or disables the win.* action `name` (ad-window-levels.c). */
void ad_window_enable(AdWindow *self, const char *name, gboolean on);

/* Enables Analyse when the session shown can be analysed and no job runs
 * (ad-window.c). */
void ad_window_update_analyse(AdWindow *self);

/* ARMDYN_EXIT_WHEN_READY: hooks the start-up benchmark's reports to the
 * window's first frames (ad-window-open.c). */
void ad_window_watch_start_up(AdWindow *self);

/* Adds the win.* patient and session actions (ad-window-records.c). */
void ad_window_add_record_actions(AdWindow *self);

/* Makes db (owned; NULL: none, the welcome page) the window's store
 * (ad-window-open.c). */
void ad_window_set_db(AdWindow *self, AdDb *db);

/* Opens (create: or creates; demo: the demonstration copy) path in a
 * worker (ad-window-open.c). */
void ad_window_open_path(AdWindow *self, const char *path, gboolean create, gboolean demo);

/* Runs the full check of the open store in a worker; quiet: only problems
 * are shown, and the file is then closed (ad-window-database.c). */
void ad_window_start_check(AdWindow *self, gboolean quiet);

/* Adds the win.* database actions (ad-window-database.c). */
void ad_window_add_database_actions(AdWindow *self);

#endif /* AD_WINDOW_PRIVATE_H */
