/* ad-session-state.h — where a session stands in the workflow.
 *
 * Reads what the store holds for a session (cameras and their latest
 * calibrations, trials, analyses, reports) and gives each step of the
 * session workspace its state and a one-line reason, e.g. "camera 2: 3D
 * error 6.1 mm". No widgets here: AdSessionPage shows the result.
 */
#ifndef AD_SESSION_STATE_H
#define AD_SESSION_STATE_H

#include "ad-session-page.h"
#include "armdyn-db.h"

G_BEGIN_DECLS

/* 3D error of the control points above which a calibration needs
 * attention (UI.md: ≤ 2 mm good, ≤ 5 mm acceptable, more: recalibrate). */
#define AD_CALIBRATION_ACCEPTABLE_MM 5.0

typedef struct {
  AdStepState state;
  char *reason; /* translated sentence, g_free */
} AdStepStatus;

/* Whether Analyse can run with the steps in these states: the cameras
 * calibrated (done) and a static and a dynamic trial started in the
 * digitiser (done, or needing attention because only part is digitised). */
gboolean ad_session_state_can_analyse(AdStepState calibration, AdStepState static_trial,
                                      AdStepState dynamic_trials);

/* Fills `out[AD_N_STEPS]` for session `session_id`. On FALSE (the store
 * could not be read) `out` is untouched. Free with ad_step_status_clear. */
gboolean ad_session_state_compute(AdDb *db, gint64 session_id, AdStepStatus out[AD_N_STEPS],
                                  GError **error);
void ad_step_status_clear(AdStepStatus status[AD_N_STEPS]);

/* TRUE when Analyse can run: the session is calibrated and has a static
 * trial and at least one dynamic trial with points (or markers from a
 * file). FALSE too when the store could not be read. */
gboolean ad_session_state_ready_to_analyse(AdDb *db, gint64 session_id);

G_END_DECLS

#endif
