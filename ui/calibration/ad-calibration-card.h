/* ad-calibration-card.h — one camera's card of the calibration assistant
 * (UI.md Calibration): the cube frame of that camera's video (slider and
 * frame number), the clicks on it in the order the cube sketch shows (the
 * next point highlighted; snap to the marker blob; loupe), undo, dragging,
 * re-clicking or excluding a placed point, and from 6 points on the live
 * residual of every point (px) and the predicted position of the points
 * still to click (the DLT of the points so far), so the rest are one click
 * (or Enter) each.
 *
 * The card holds the clicks; the screen (ad-calibration-screen.c) solves
 * all cameras together and saves. "changed" is emitted after every edit.
 */
#ifndef AD_CALIBRATION_CARD_H
#define AD_CALIBRATION_CARD_H

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define AD_TYPE_CALIBRATION_CARD (ad_calibration_card_get_type())
G_DECLARE_FINAL_TYPE(AdCalibrationCard, ad_calibration_card, AD, CALIBRATION_CARD, GtkBox)

GtkWidget *ad_calibration_card_new(int camera_index);

/* The cube: n points, ids and xyz (n × 3 m), copied. Clears the clicks. */
void ad_calibration_card_set_cube(AdCalibrationCard *self, gsize n, const char *const *ids,
                                  const double *xyz);
/* Shows the cube video (or still) `path` at `frame`, opened in a worker;
 * NULL shows none. */
void ad_calibration_card_set_video(AdCalibrationCard *self, const char *path, int frame);
/* The folder the file chooser opens in when this camera has no video yet
 * (the other camera's); NULL: the user's Videos folder. */
void ad_calibration_card_set_folder(AdCalibrationCard *self, const char *folder);
/* The other camera's cube video (NULL: none): the file chooser then
 * preselects this camera's likely file, and choosing the same file is
 * refused. */
void ad_calibration_card_set_other_video(AdCalibrationCard *self, const char *path);
/* `path` as if chosen by the technician (file chooser or drop): shown and
 * "changed" emitted; FALSE, with the reason shown on the card, when it is
 * the other camera's video. */
gboolean ad_calibration_card_choose_video(AdCalibrationCard *self, const char *path);
/* The file in `folder` most likely camera `camera_index`'s (0-based)
 * cube video: the other camera's name with its camera number changed
 * ("cube-cam1.mp4" → "cube-cam2.mp4"), else a video or picture whose name
 * says this camera ("cam2", "camera_2"…) and is not `other_video`; NULL
 * when none (g_free). */
char *ad_calibration_guess_video(const char *folder, int camera_index, const char *other_video);
/* The view the cube sketch shows: this camera's DLT L1..L11 (dlt.h,
 * copied) once it is calibrated; NULL: where the protocol puts this
 * camera (vlab_cameras.h's default cameras, the demo's), until it is. The
 * sketch's caption (and tooltip) says which. The card also sets its own
 * view once 7 of its points fit a DLT within 2 px (RMS), so a camera's
 * sketch need not wait for the other camera's clicks. */
void ad_calibration_card_set_view(AdCalibrationCard *self, const double *L);
/* Clicks read back from the store: uv n × 2 px (NaN: not clicked),
 * excluded n flags. No "changed". */
void ad_calibration_card_set_clicks(AdCalibrationCard *self, const double *uv,
                                    const gboolean *excluded);

/* What the screen saves (valid until the next edit). */
const char *ad_calibration_card_get_video(AdCalibrationCard *self); /* NULL: none */
int ad_calibration_card_get_frame(AdCalibrationCard *self);
void ad_calibration_card_get_size(AdCalibrationCard *self, int *width_px, int *height_px);
/* n × 2 px, NaN where not clicked. */
const double *ad_calibration_card_get_clicks(AdCalibrationCard *self);
const gboolean *ad_calibration_card_get_excluded(AdCalibrationCard *self);
/* Points placed and not excluded. */
gsize ad_calibration_card_get_n_used(AdCalibrationCard *self);

/* The joint solution's RMS and largest residual (px) of this camera and
 * the point of the latter, for the summary line; rms NaN says why there
 * is none. */
void ad_calibration_card_set_result(AdCalibrationCard *self, double rms_px, double max_px,
                                    int worst);

G_END_DECLS

#endif
