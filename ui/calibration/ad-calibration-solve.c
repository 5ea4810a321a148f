/* ad-calibration-solve.c — the Calibration screen's solve: every camera's
 * DLT from the cards' clicks on the cube (armdyn/calib_solve.h), the
 * verdict shown from the 3D error and what it means, and the calibration
 * saved with the session. Part of AdCalibrationScreen
 * (ad-calibration-screen.c; ad-calibration-screen-private.h).
 */
#include "config.h"

#include "ad-calibration-screen-private.h"

#include "ad-step-screen.h"
#include "armdyn/calib_solve.h"

#include "ad-format.h"

#include <glib/gi18n.h>
#include <math.h>

static void set_verdict(AdCalibrationScreen *self, const char *icon, const char *css,
                        const char *text, const char *reason)
{
  gtk_image_set_from_icon_name(self->verdict_icon, icon, GTK_ICON_SIZE_DIALOG);
  GtkStyleContext *ctx = gtk_widget_get_style_context(GTK_WIDGET(self->verdict_icon));
  const char *all[] = {"ad-good", "ad-acceptable", "ad-bad", "dim-label"};
  for (gsize k = 0; k < G_N_ELEMENTS(all); k++)
    gtk_style_context_remove_class(ctx, all[k]);
  gtk_style_context_add_class(ctx, css);
  gtk_label_set_text(self->verdict_label, text);
  gtk_label_set_text(self->reason_label, reason);
}

/* Solves every camera from the cards' clicks; saves when `save`. TRUE
 * when a calibration was saved. */
gboolean ad_calibration_screen_solve(AdCalibrationScreen *self, gboolean save)
{
  gboolean saved = FALSE;
  gsize n = self->n;
  g_autofree char *text = NULL, *reason = NULL;
  for (int c = 0; c < N_CARDS; c++) {
    gsize used = ad_calibration_card_get_n_used(self->card[c]);
    if (used < 6) {
      for (int k = 0; k < N_CARDS; k++)
        ad_calibration_card_set_result(self->card[k], NAN, NAN, -1);
      /* Translators: camera number, points placed */
      reason = g_strdup_printf(
          _("Camera %d has %zu of the 6 points the calibration needs at least."), c + 1,
          (size_t)used);
      set_verdict(self, "radio-symbolic", "dim-label", _("Not calibrated yet"), reason);
      return FALSE;
    }
  }
  double *uv = g_new(double, n * N_CARDS * 2), *clicked = g_new(double, n * N_CARDS * 2);
  double *res = g_new(double, n * N_CARDS), *e3d = g_new(double, n);
  for (gsize i = 0; i < n; i++)
    for (int c = 0; c < N_CARDS; c++) {
      const double *q = ad_calibration_card_get_clicks(self->card[c]) + 2 * i;
      gboolean ex = ad_calibration_card_get_excluded(self->card[c])[i];
      double *o = &uv[(i * N_CARDS + (gsize)c) * 2], *k = &clicked[(i * N_CARDS + (gsize)c) * 2];
      k[0] = q[0];
      k[1] = q[1];
      o[0] = ex ? (double)NAN : q[0];
      o[1] = ex ? (double)NAN : q[1];
    }
  AdCalib calib;
  ad_calib_init(&calib);
  AdCalibSolveReport rep;
  AdError err;
  AdStatus st = ad_calib_solve(&calib, res, e3d, &rep, self->xyz, n, uv, N_CARDS, NULL, &err);
  if (st != AD_OK) {
    for (int k = 0; k < N_CARDS; k++)
      ad_calibration_card_set_result(self->card[k], NAN, NAN, -1);
    /* Translators: camera number, the reason the calibration failed */
    reason = g_strdup_printf(_("Camera %d: %s"), (int)rep.failed_camera + 1,
                                              err.message);
    set_verdict(self, "dialog-warning-symbolic", "ad-acceptable",
                _("These points do not calibrate the cameras yet"), reason);
    goto done;
  }
  for (int c = 0; c < N_CARDS; c++)
    ad_calibration_card_set_result(self->card[c], rep.rms_px[c], rep.max_px[c],
                                   (int)rep.worst[c]);
  double mm = 1e3 * rep.rms_3d_m, worst_mm = 1e3 * rep.max_3d_m;
  /* A usable solution is how each camera sees the cube: its sketch follows
   * (a "recalibrate" one could draw it askew, so the last view stays). */
  if (ad_calib_verdict(mm) != AD_CALIB_RECALIBRATE)
    for (int c = 0; c < N_CARDS; c++)
      ad_calibration_card_set_view(self->card[c], calib.cameras[c].L);
  int wc = rep.max_px[1] > rep.max_px[0] ? 1 : 0;
  {
    /* The numbers as the window shows them (the language's separator). */
    g_autofree char *mm_s = ad_format_number(mm, 2), *worst_s = ad_format_number(worst_mm, 2);
    g_autofree char *px_s = ad_format_number(rep.max_px[wc], 2);
    switch (ad_calib_verdict(mm)) {
    case AD_CALIB_GOOD:
      /* Translators: 3D error of the control points in millimetres (%s: the
       * number with the decimal separator) */
      text = g_strdup_printf(_("3D error %s mm — good"), mm_s);
      /* Translators: points reconstructed, the worst point's id and its error in mm */
      reason = g_strdup_printf(_("The %zu control points are reconstructed within 2 mm (RMS): the "
                                 "cameras can be used. Largest error: point %s, %s mm."),
                               (size_t)rep.n_3d, self->ids[rep.worst_3d], worst_s);
      set_verdict(self, "emblem-ok-symbolic", "ad-good", text, reason);
      break;
    case AD_CALIB_ACCEPTABLE:
      text = g_strdup_printf(_("3D error %s mm — acceptable"), mm_s);
      /* Translators: the worst point's id, its error in mm */
      reason = g_strdup_printf(_("Between 2 and 5 mm: usable, but point %s (%s mm) is worth "
                                 "re-clicking or excluding."),
                               self->ids[rep.worst_3d], worst_s);
      set_verdict(self, "dialog-warning-symbolic", "ad-acceptable", text, reason);
      break;
    case AD_CALIB_RECALIBRATE:
    default:
      text = g_strdup_printf(_("3D error %s mm — recalibrate"), mm_s);
      /* Translators: camera number, point id, residual in px */
      reason = g_strdup_printf(_("More than 5 mm: the markers would be placed too far off. Check "
                                 "camera %d, point %s (%s px): re-click or exclude it, or film "
                                 "the cube again."),
                               wc + 1, self->ids[rep.worst[wc]], px_s);
      set_verdict(self, "dialog-error-symbolic", "ad-bad", text, reason);
      break;
    }
  }

  if (save && self->db) {
    AdCalibrationSource src[N_CARDS];
    /* A point excluded without a click is a skipped one: kept as such. */
    gboolean *skipped = g_new0(gboolean, N_CARDS * n + 1);
    for (int c = 0; c < N_CARDS; c++) {
      int w, h;
      ad_calibration_card_get_size(self->card[c], &w, &h);
      const double *q = ad_calibration_card_get_clicks(self->card[c]);
      const gboolean *ex = ad_calibration_card_get_excluded(self->card[c]);
      for (gsize i = 0; i < n; i++)
        skipped[(gsize)c * n + i] = ex[i] && !(isfinite(q[2 * i]) && isfinite(q[2 * i + 1]));
      src[c] = (AdCalibrationSource){ad_calibration_card_get_video(self->card[c]),
                                     ad_calibration_card_get_video(self->card[c]),
                                     ad_calibration_card_get_frame(self->card[c]), w, h,
                                     skipped + (gsize)c * n};
    }
    GError *error = NULL;
    gboolean ok = ad_session_save_calibration(self->db, self->session_id, &calib, CUBE_NAME,
                                              (const char *const *)self->ids, self->xyz, n, uv,
                                              res, clicked, src, NULL, &error);
    g_free(skipped);
    if (ok) {
      gtk_label_set_text(self->saved_label, ""); /* the header bar says it */
      ad_step_screen_store_changed(AD_STEP_SCREEN(self));
      saved = TRUE;
    } else {
      /* Translators: the reason the calibration could not be saved */
      g_autofree char *msg = g_strdup_printf(_("Not saved: %s"), error->message);
      gtk_label_set_text(self->saved_label, msg);
      g_clear_error(&error);
    }
  }
done:
  g_free(uv);
  g_free(clicked);
  g_free(res);
  g_free(e3d);
  return saved;
}
