/* ad-calibration-screen.h — the Calibration step (DESIGN §1 step 3, UI.md
 * Calibration): one card per camera (ad-calibration-card.h) and the
 * verdict on the 3D error of the control points. Every edit that leaves
 * each camera with enough points is solved for all cameras together
 * (core ad_calib_solve) and saved at once with its clicks
 * (ad_session_save_calibration), exactly as `armdyn-cli calibrate
 * --session` saves it. Implements AdStepScreen. */
#ifndef AD_CALIBRATION_SCREEN_H
#define AD_CALIBRATION_SCREEN_H

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define AD_TYPE_CALIBRATION_SCREEN (ad_calibration_screen_get_type())
G_DECLARE_FINAL_TYPE(AdCalibrationScreen, ad_calibration_screen, AD, CALIBRATION_SCREEN, GtkBox)

GtkWidget *ad_calibration_screen_new(void);

/* The cards, for tests: camera 0, 1, … (NULL past the last). */
GtkWidget *ad_calibration_screen_get_card(AdCalibrationScreen *self, int camera_index);

G_END_DECLS

#endif
