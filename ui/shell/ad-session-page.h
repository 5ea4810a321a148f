/* ad-session-page.h — the Session level: the workflow of one session.
 *
 * A sidebar of the steps of DESIGN §1 — Calibration, Static trial, Dynamic
 * trials, Analysis, Report — each with its state (to do, done, needs
 * attention: an icon of its own shape, never colour alone) and a one-line
 * reason, and the step's screen beside it. A screen is an AdStepScreen
 * (ad-step-screen.h) named in the table of steps in ad-session-page.c; a
 * step without one shows a page that says what it will hold.
 */
#ifndef AD_SESSION_PAGE_H
#define AD_SESSION_PAGE_H

#include "armdyn-db.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

typedef enum {
  AD_STEP_CALIBRATION = 0,
  AD_STEP_STATIC_TRIAL,
  AD_STEP_DYNAMIC_TRIALS,
  AD_STEP_ANALYSIS,
  AD_STEP_REPORT,
  AD_N_STEPS
} AdSessionStep;

typedef enum {
  AD_STEP_STATE_TODO = 0,
  AD_STEP_STATE_DONE,
  AD_STEP_STATE_ATTENTION
} AdStepState;

#define AD_TYPE_SESSION_PAGE (ad_session_page_get_type())
G_DECLARE_FINAL_TYPE(AdSessionPage, ad_session_page, AD, SESSION_PAGE, GtkBox)

GtkWidget *ad_session_page_new(void);

/* Loads session `id` (and its patient, for the titles) from `db`
 * (transfer none), resets the steps to their states and shows the first
 * step that is not done. */
gboolean ad_session_page_load(AdSessionPage *self, AdDb *db, gint64 id, GError **error);

/* Unloads the step screens (before the store closes). */
void ad_session_page_unload(AdSessionPage *self);

/* Reads the steps' states and reasons again from the store, keeping the
 * step shown (a screen calls this through "store-changed"). */
gboolean ad_session_page_refresh_states(AdSessionPage *self, GError **error);

const AdSession *ad_session_page_get_session(AdSessionPage *self); /* owned, may be NULL */
const AdPatient *ad_session_page_get_patient(AdSessionPage *self); /* owned, may be NULL */

/* Sets a step's state and its one-line reason (copied, may be NULL). */
void ad_session_page_set_step_state(AdSessionPage *self, AdSessionStep step, AdStepState state,
                                    const char *reason);
AdStepState ad_session_page_get_step_state(AdSessionPage *self, AdSessionStep step);

/* Replaces the step's placeholder page by `widget` (transfer floating). */
void ad_session_page_set_step_widget(AdSessionPage *self, AdSessionStep step, GtkWidget *widget);

/* Selects the step in the sidebar and shows its page. */
void ad_session_page_show_step(AdSessionPage *self, AdSessionStep step);
/* The widget of a step (its screen, or the placeholder page), owned by the
 * page. "step-shown" is emitted whenever another step is shown (the window
 * then sets the step's primary action in the header bar). */
GtkWidget *ad_session_page_get_step_widget(AdSessionPage *self, AdSessionStep step);
AdSessionStep ad_session_page_get_current_step(AdSessionPage *self);

/* The translated name of a step ("Calibration"…); static. */
const char *ad_session_step_name(AdSessionStep step);

G_END_DECLS

#endif
