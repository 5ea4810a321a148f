/* ad-step-screen.h — what a workflow step's screen offers the session page.
 *
 * The Session level (ad-session-page.c) shows one screen per step of DESIGN
 * §1: Calibration, Static trial, Dynamic trials, Analysis, Report. Each
 * screen lives in its own folder (ui/calibration/, ui/digitiser/,
 * ui/results/, ui/report/) and implements this interface, so the session
 * page can hand it the session to show and learn when the screen changed
 * the store (the steps' states and reasons are then read again).
 */
#ifndef AD_STEP_SCREEN_H
#define AD_STEP_SCREEN_H

#include "armdyn-db.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define AD_TYPE_STEP_SCREEN (ad_step_screen_get_type())
G_DECLARE_INTERFACE(AdStepScreen, ad_step_screen, AD, STEP_SCREEN, GtkWidget)

struct _AdStepScreenInterface {
  GTypeInterface parent_iface;

  /* Shows session `session_id` of `db`. `db` (transfer none) stays open
   * until unload() or the next load(); the screen may keep the pointer
   * until then. FALSE with `error` when the session cannot be shown. */
  gboolean (*load)(AdStepScreen *self, AdDb *db, gint64 session_id, GError **error);
  /* The database is about to close or another session is shown: drop
   * the pointer to db, stop workers (cancel and wait). May be NULL. */
  void (*unload)(AdStepScreen *self);
};

gboolean ad_step_screen_load(AdStepScreen *self, AdDb *db, gint64 session_id, GError **error);
void ad_step_screen_unload(AdStepScreen *self);

/* Emits "store-changed": call after the screen wrote to the store (a
 * calibration saved, a trial added, an analysis stored…). The session
 * page reads the steps' states again; other screens are reloaded when
 * they are shown next. */
void ad_step_screen_store_changed(AdStepScreen *self);

G_END_DECLS

#endif
