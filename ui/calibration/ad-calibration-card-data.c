/* ad-calibration-card-data.c — the calibration card's data in and out
 * (ad-calibration-card.h): the cube and its clicking order, the view its
 * sketch is drawn from, the stored clicks, the video's facts read back and
 * the residuals' summary. The widgets and the type are in
 * ad-calibration-card-build.c. */
#include "config.h"

#include "ad-calibration-card-private.h"

#include "armdyn/dlt.h"
#include "armdyn/vlab_cameras.h"

#include "ad-format.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

void ad_calibration_card_free_cube(AdCalibrationCard *self)
{
  g_strfreev(self->ids);
  g_free(self->xyz);
  g_free(self->order);
  g_free(self->uv);
  g_free(self->excluded);
  g_free(self->residual);
  g_free(self->predicted);
}

void ad_calibration_card_set_cube(AdCalibrationCard *self, gsize n, const char *const *ids,
                                  const double *xyz)
{
  g_return_if_fail(AD_IS_CALIBRATION_CARD(self));
  ad_calibration_card_free_cube(self);
  self->n = n;
  self->ids = g_new0(char *, n + 1);
  for (gsize i = 0; i < n; i++)
    self->ids[i] = g_strdup(ids[i]);
  self->xyz = g_memdup2(xyz, n * 3 * sizeof *xyz);
  self->uv = g_new(double, 2 * n + 1);
  self->predicted = g_new(double, 2 * n + 1);
  self->residual = g_new(double, n + 1);
  self->excluded = g_new0(gboolean, n + 1);
  for (gsize i = 0; i < 2 * n; i++)
    self->uv[i] = NAN;
  /* The order: the corners of the bounding box first (the first six span
   * the volume, so the DLT predicts the rest), then the others. */
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (gsize i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) {
      lo[k] = MIN(lo[k], xyz[3 * i + k]);
      hi[k] = MAX(hi[k], xyz[3 * i + k]);
    }
  self->order = g_new(int, n + 1);
  gsize m = 0;
  for (int pass = 0; pass < 2; pass++)
    for (gsize i = 0; i < n; i++) {
      gboolean corner = TRUE;
      for (int k = 0; k < 3; k++)
        corner = corner && (fabs(xyz[3 * i + k] - lo[k]) < 1e-9 || fabs(xyz[3 * i + k] - hi[k]) < 1e-9);
      if (corner == (pass == 0))
        self->order[m++] = (int)i;
    }
  self->selected = self->dragging = -1;
  g_array_set_size(self->undo, 0);
  ad_cube_sketch_set_cube(self->sketch, n, ids, xyz);
  ad_calibration_card_refresh(self);
}

void ad_calibration_card_set_view(AdCalibrationCard *self, const double *L)
{
  g_return_if_fail(AD_IS_CALIBRATION_CARD(self));
  gboolean calibrated = L != NULL;
  AdDltCamera nominal;
  if (!L) {
    /* Where the protocol puts this camera: the virtual lab's, the demo's
     * and the paper's placement (vlab_cameras.h), until it is calibrated. */
    AdVlabCamera cam;
    ad_vlab_camera_default(&cam, self->camera_index, AD_VLAB_VGA, 0);
    if (ad_vlab_camera_dlt(&cam, &nominal) == AD_OK)
      L = nominal.L;
  }
  /* The caption says whose view it is: a calibrated camera's is its own;
   * before that it is the demo's (virtual lab's) camera, the same for
   * every workshop, so only a guess to check against the picture. */
  g_autofree char *caption =
      calibrated
          /* Translators: under the cube sketch (about 30 characters); %d
           * is the camera's number */
          ? g_strdup_printf(_("As camera %d sees it"), self->camera_index + 1)
          /* Translators: under the cube sketch before the camera is
           * calibrated (about 30 characters): the cube drawn from where
           * the demo's camera stands, not this workshop's; %d is the
           * camera's number */
          : g_strdup_printf(_("Camera %d placed as in the demo"), self->camera_index + 1);
  ad_cube_sketch_set_view(self->sketch, L, caption);
}

void ad_calibration_card_set_clicks(AdCalibrationCard *self, const double *uv,
                                    const gboolean *excluded)
{
  g_return_if_fail(AD_IS_CALIBRATION_CARD(self));
  memcpy(self->uv, uv, self->n * 2 * sizeof *uv);
  memcpy(self->excluded, excluded, self->n * sizeof *excluded);
  self->selected = -1;
  g_array_set_size(self->undo, 0);
  ad_calibration_card_refresh(self);
}

void ad_calibration_card_set_folder(AdCalibrationCard *self, const char *folder)
{
  g_return_if_fail(AD_IS_CALIBRATION_CARD(self));
  g_free(self->folder);
  self->folder = g_strdup(folder);
}

const char *ad_calibration_card_get_video(AdCalibrationCard *self)
{
  return self->video;
}

int ad_calibration_card_get_frame(AdCalibrationCard *self)
{
  /* While the video opens its slider still reads 0: a save then (the other
   * card changed) would store this camera on frame 0 (review6). */
  if (self->opening)
    return self->opening_frame;
  return (int)gtk_adjustment_get_value(self->frame_adj);
}

void ad_calibration_card_get_size(AdCalibrationCard *self, int *width_px, int *height_px)
{
  *width_px = self->width;
  *height_px = self->height;
}

const double *ad_calibration_card_get_clicks(AdCalibrationCard *self)
{
  return self->uv;
}

const gboolean *ad_calibration_card_get_excluded(AdCalibrationCard *self)
{
  return self->excluded;
}

void ad_calibration_card_set_result(AdCalibrationCard *self, double rms_px, double max_px,
                                    int worst)
{
  g_return_if_fail(AD_IS_CALIBRATION_CARD(self));
  if (!isfinite(rms_px) || worst < 0 || (gsize)worst >= self->n) {
    /* No joint solution (the other camera lacks points): this camera's
     * own DLT of the points so far, if there is one. */
    double s2 = 0.0;
    gsize m = 0;
    max_px = 0.0;
    worst = -1;
    for (gsize i = 0; i < self->n; i++)
      if (isfinite(self->residual[i])) {
        s2 += self->residual[i] * self->residual[i];
        m++;
        if (self->residual[i] >= max_px) {
          max_px = self->residual[i];
          worst = (int)i;
        }
      }
    if (m == 0) {
      gtk_label_set_text(self->summary_label,
                         ad_calibration_card_get_n_used(self) >= 6
                             ? _("These points do not determine the camera yet: click points "
                                 "off the floor plane too.")
                             : _("The residuals appear from 6 points on."));
      return;
    }
    rms_px = sqrt(s2 / (double)m);
  }
  g_autofree char *rms = ad_format_number(rms_px, 2), *max = ad_format_number(max_px, 2);
  /* Translators: RMS and largest reprojection residual in pixels (the
   * numbers with the decimal separator), the id of that point */
  g_autofree char *s = g_strdup_printf(_("Residual RMS %s px, largest %s px (point %s)"), rms,
                                       max, self->ids[worst]);
  gtk_label_set_text(self->summary_label, s);
}
