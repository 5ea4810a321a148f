/* ad-window-private.h — what the files of AdWindow share (not installed).
 *
 * AdWindow is split by what its parts do: ad-window.c (header bar, levels,
 * opening the store, the other win.* actions) and ad-window-records.c (the
 * patient and session actions). Both see the instance struct here.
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
  GMenu *recent_section;

  GSettings *settings; /* the application's, referenced */
  AdDb *db;            /* owned; NULL on the welcome page */
  guint notification_timeout;
  gboolean exit_when_ready; /* ARMDYN_EXIT_WHEN_READY: benchmark of the start-up */
  gulong ready_handler;     /* "draw" handler that reports the first usable frame */
  gulong first_frame_handler; /* "draw" handler that reports the first frame at all */
};
/* Sets the titles, the back button and the primary action for the level shown. */
void ad_window_update_header(AdWindow *self);

/* Adds the win.* patient and session actions (ad-window-records.c). */
void ad_window_add_record_actions(AdWindow *self);

#endif /* AD_WINDOW_PRIVATE_H */
