/* ad-calibration-screen-private.h — what the files of the Calibration
 * screen share (not installed): the instance struct, read by
 * ad-calibration-screen.c (loading, cards, drafts) and
 * ad-calibration-solve.c (solving, the verdict, saving).
 */
#ifndef AD_CALIBRATION_SCREEN_PRIVATE_H
#define AD_CALIBRATION_SCREEN_PRIVATE_H

#include "ad-calibration-card.h"
#include "ad-calibration-screen.h"
#include "armdyn-db.h"

#define N_CARDS 2 /* the two cameras of DESIGN §1 */
#define CUBE_NAME "cube-1m"

struct _AdCalibrationScreen {
  GtkBox parent_instance;
  AdDb *db; /* transfer none, between load and unload */
  gint64 session_id;
  gsize n;  /* cube points */
  char **ids;
  double *xyz;
  AdCalibrationCard *card[N_CARDS];
  GtkImage *verdict_icon;
  GtkLabel *verdict_label, *reason_label, *saved_label;
  gboolean loading;
};

/* Solves every camera from the cards' clicks; saves when `save`. TRUE
 * when a calibration was saved (ad-calibration-solve.c). */
gboolean ad_calibration_screen_solve(AdCalibrationScreen *self, gboolean save);

#endif /* AD_CALIBRATION_SCREEN_PRIVATE_H */
