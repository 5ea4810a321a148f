/* ad-calibration-screen.c — the Calibration step's screen (see the
 * header): loads the session's cameras and their latest calibrations into
 * the cards, solves and saves after each edit (ad-calibration-solve.c
 * solves and says what the 3D error means). */
#include "config.h"

#include "ad-calibration-screen-private.h"

#include "ad-calibration-card.h"
#include "ad-step-screen.h"
#include "armdyn-db.h"

#include "armdyn/calib_solve.h"
#include "armdyn/points_io.h"

#include <glib/gi18n.h>
#include <math.h>

static void step_screen_iface_init(AdStepScreenInterface *iface);

G_DEFINE_FINAL_TYPE_WITH_CODE(AdCalibrationScreen, ad_calibration_screen, GTK_TYPE_BOX,
                              G_IMPLEMENT_INTERFACE(AD_TYPE_STEP_SCREEN, step_screen_iface_init))

/* The cube: the store's definition, else the data file (then stored with
 * the first calibration). */
static gboolean load_cube(AdCalibrationScreen *self, GError **error)
{
  g_strfreev(self->ids);
  g_clear_pointer(&self->xyz, g_free);
  self->ids = NULL;
  self->n = 0;
  GError *local = NULL;
  g_autoptr(AdCubeDefinition) c = ad_cube_definition_get_by_name(self->db, CUBE_NAME, &local);
  if (c) {
    self->n = c->points->len;
    self->ids = g_new0(char *, self->n + 1);
    self->xyz = g_new(double, 3 * self->n);
    for (guint i = 0; i < c->points->len; i++) {
      const AdCubePoint *p = &g_array_index(c->points, AdCubePoint, i);
      self->ids[i] = g_strdup(p->label);
      self->xyz[3 * i] = p->x_m;
      self->xyz[3 * i + 1] = p->y_m;
      self->xyz[3 * i + 2] = p->z_m;
    }
    return TRUE;
  }
  g_clear_error(&local);
  const char *dirs[] = {PKGDATADIR, SOURCE_DATADIR};
  AdPointTable *t = NULL;
  AdError err;
  g_autofree char *path = NULL;
  for (gsize k = 0; k < G_N_ELEMENTS(dirs) && !t; k++) {
    g_free(path);
    path = g_build_filename(dirs[k], "cubes", CUBE_NAME ".csv", NULL);
    if (g_file_test(path, G_FILE_TEST_EXISTS) && ad_cube_read(path, &t, &err) != AD_OK) {
      g_set_error(error, G_IO_ERROR, G_IO_ERROR_FAILED, "%s", err.message);
      return FALSE;
    }
  }
  if (!t) {
    g_set_error(error, G_IO_ERROR, G_IO_ERROR_NOT_FOUND,
                _("The calibration cube definition %s.csv is not installed."), CUBE_NAME);
    return FALSE;
  }
  self->n = t->n;
  self->ids = g_new0(char *, self->n + 1);
  for (gsize i = 0; i < t->n; i++)
    self->ids[i] = g_strdup(t->ids[i]);
  self->xyz = g_memdup2(t->xyz, t->n * 3 * sizeof *t->xyz);
  ad_point_table_free(t);
  return TRUE;
}

/* Every click is kept the moment it is made (schema 6): while the cameras
 * do not calibrate yet, the cards' clicks are the session's drafts. */
static void save_drafts(AdCalibrationScreen *self)
{
  for (int c = 0; c < N_CARDS && self->db; c++) {
    GError *error = NULL;
    if (!ad_calibration_draft_save(self->db, self->session_id, c,
                                   ad_calibration_card_get_video(self->card[c]),
                                   ad_calibration_card_get_video(self->card[c])
                                       ? ad_calibration_card_get_frame(self->card[c])
                                       : -1,
                                   self->n, ad_calibration_card_get_clicks(self->card[c]),
                                   ad_calibration_card_get_excluded(self->card[c]), &error)) {
      /* Translators: the reason the clicks could not be saved */
      g_autofree char *msg = g_strdup_printf(_("Not saved: %s"), error->message);
      gtk_label_set_text(self->saved_label, msg);
      g_clear_error(&error);
      return;
    }
  }
}

/* Each card knows the other camera's video (its chooser's guess, and the
 * same file is refused). */
static void share_videos(AdCalibrationScreen *self)
{
  for (int c = 0; c < N_CARDS; c++)
    ad_calibration_card_set_other_video(self->card[c],
                                        ad_calibration_card_get_video(self->card[N_CARDS - 1 - c]));
}

static void on_card_changed(AdCalibrationScreen *self)
{
  share_videos(self);
  for (int c = 0; c < N_CARDS; c++) {
    const char *v = ad_calibration_card_get_video(self->card[c]);
    if (v) {
      g_autofree char *dir = g_path_get_dirname(v);
      for (int k = 0; k < N_CARDS; k++)
        ad_calibration_card_set_folder(self->card[k], dir);
    }
  }
  if (!self->loading && !ad_calibration_screen_solve(self, TRUE))
    save_drafts(self);
}

static gboolean screen_load(AdStepScreen *screen, AdDb *db, gint64 session_id, GError **error)
{
  AdCalibrationScreen *self = AD_CALIBRATION_SCREEN(screen);
  self->db = db;
  self->session_id = session_id;
  if (!load_cube(self, error))
    return FALSE;
  g_autoptr(GPtrArray) cams = ad_camera_list(db, session_id, error);
  if (!cams)
    return FALSE;
  self->loading = TRUE;
  double *uv = g_new(double, 2 * self->n + 1);
  gboolean *ex = g_new(gboolean, self->n + 1);
  for (int c = 0; c < N_CARDS; c++) {
    AdCalibrationCard *card = self->card[c];
    ad_calibration_card_set_cube(card, self->n, (const char *const *)self->ids, self->xyz);
    for (gsize i = 0; i < 2 * self->n; i++)
      uv[i] = NAN;
    memset(ex, 0, self->n * sizeof *ex);
    const char *video = NULL;
    int frame = 0;
    g_autoptr(AdCalibration) k = NULL;
    for (guint j = 0; j < cams->len; j++) {
      const AdCamera *cam = cams->pdata[j];
      if (cam->camera_index == c)
        k = ad_calibration_latest(db, cam->id, NULL);
    }
    /* The sketch as this camera sees the cube: its calibration's view,
     * else where the protocol puts it. */
    ad_calibration_card_set_view(card, k ? k->dlt : NULL);
    /* A draft is newer than any calibration (saving one removes them). */
    g_autoptr(AdCalibrationDraft) d = ad_calibration_draft_get(db, session_id, c, NULL);
    GArray *points = d ? d->points : k ? k->points : NULL;
    if (points) {
      for (guint j = 0; j < points->len; j++) {
        const AdCalibrationPoint *p = &g_array_index(points, AdCalibrationPoint, j);
        if (p->point_index < 0 || (gsize)p->point_index >= self->n)
          continue;
        uv[2 * p->point_index] = p->u_px;
        uv[2 * p->point_index + 1] = p->v_px;
        ex[p->point_index] = p->excluded;
      }
      /* Skipped points (schema 10): excluded without a click, so that the
       * card shows them skipped and does not offer them again. */
      GArray *skipped = d ? d->skipped : k->skipped;
      for (guint j = 0; skipped && j < skipped->len; j++) {
        int i = g_array_index(skipped, int, j);
        if (i >= 0 && (gsize)i < self->n && isnan(uv[2 * i]))
          ex[i] = TRUE;
      }
      video = d ? d->image_path : k->image_path;
      frame = MAX(d ? d->image_frame : k->image_frame, 0);
    }
    /* A calibration from point files (the CLI) has no picture to show. */
    gboolean picture = video && g_file_test(video, G_FILE_TEST_IS_REGULAR) &&
                       !g_str_has_suffix(video, ".csv");
    ad_calibration_card_set_video(card, picture ? video : NULL, frame);
    ad_calibration_card_set_clicks(card, uv, ex);
  }
  g_free(uv);
  g_free(ex);
  /* The file chooser opens where the session's videos are. */
  g_autoptr(GPtrArray) trials = ad_trial_list(db, session_id, NULL);
  for (guint i = 0; trials && i < trials->len; i++) {
    const AdTrial *t = trials->pdata[i];
    if (t->videos && t->videos->len > 0) {
      g_autofree char *dir =
          g_path_get_dirname(g_array_index(t->videos, AdTrialVideo, 0).video_path);
      for (int c = 0; c < N_CARDS; c++)
        ad_calibration_card_set_folder(self->card[c], dir);
      break;
    }
  }
  share_videos(self);
  gtk_label_set_text(self->saved_label, "");
  ad_calibration_screen_solve(self, FALSE);
  self->loading = FALSE;
  return TRUE;
}

static void screen_unload(AdStepScreen *screen)
{
  AD_CALIBRATION_SCREEN(screen)->db = NULL;
}

static void step_screen_iface_init(AdStepScreenInterface *iface)
{
  iface->load = screen_load;
  iface->unload = screen_unload;
}

GtkWidget *ad_calibration_screen_get_card(AdCalibrationScreen *self, int camera_index)
{
  g_return_val_if_fail(AD_IS_CALIBRATION_SCREEN(self), NULL);
  return camera_index >= 0 && camera_index < N_CARDS ? GTK_WIDGET(self->card[camera_index])
                                                     : NULL;
}

static void ad_calibration_screen_finalize(GObject *object)
{
  AdCalibrationScreen *self = AD_CALIBRATION_SCREEN(object);
  g_strfreev(self->ids);
  g_free(self->xyz);
  G_OBJECT_CLASS(ad_calibration_screen_parent_class)->finalize(object);
}

static void ad_calibration_screen_class_init(AdCalibrationScreenClass *klass)
{
  G_OBJECT_CLASS(klass)->finalize = ad_calibration_screen_finalize;
}

static void ad_calibration_screen_init(AdCalibrationScreen *self)
{
  GtkBox *box = GTK_BOX(self);
  gtk_orientable_set_orientation(GTK_ORIENTABLE(self), GTK_ORIENTATION_VERTICAL);
  gtk_box_set_spacing(box, 12);
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self)), "ad-screen");
  GtkWidget *head = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 12);
  GtkWidget *text = gtk_box_new(GTK_ORIENTATION_VERTICAL, 2);
  GtkWidget *title = gtk_label_new(_("Calibration"));
  gtk_style_context_add_class(gtk_widget_get_style_context(title), "ad-subtitle");
  GtkWidget *help = gtk_label_new(_("In each camera's frame of the cube, click the control "
                                    "points in the order the sketch shows; from 6 points on the "
                                    "rest are predicted (rings): click them or press Enter."));
  gtk_label_set_line_wrap(GTK_LABEL(help), TRUE);
  gtk_label_set_xalign(GTK_LABEL(title), 0.0);
  gtk_label_set_xalign(GTK_LABEL(help), 0.0);
  gtk_style_context_add_class(gtk_widget_get_style_context(help), "dim-label");
  gtk_box_pack_start(GTK_BOX(text), title, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(text), help, FALSE, FALSE, 0);
  self->saved_label = GTK_LABEL(gtk_label_new(NULL));
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->saved_label)),
                              "dim-label");
  gtk_widget_set_valign(GTK_WIDGET(self->saved_label), GTK_ALIGN_START);
  gtk_box_pack_start(GTK_BOX(head), text, TRUE, TRUE, 0);
  gtk_box_pack_end(GTK_BOX(head), GTK_WIDGET(self->saved_label), FALSE, FALSE, 0);
  gtk_box_pack_start(box, head, FALSE, FALSE, 0);

  GtkWidget *cards = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 12);
  gtk_box_set_homogeneous(GTK_BOX(cards), TRUE);
  for (int c = 0; c < N_CARDS; c++) {
    self->card[c] = AD_CALIBRATION_CARD(ad_calibration_card_new(c));
    g_signal_connect_swapped(self->card[c], "changed", G_CALLBACK(on_card_changed), self);
    gtk_box_pack_start(GTK_BOX(cards), GTK_WIDGET(self->card[c]), TRUE, TRUE, 0);
  }
  gtk_box_pack_start(box, cards, TRUE, TRUE, 0);

  GtkWidget *verdict = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 12);
  gtk_style_context_add_class(gtk_widget_get_style_context(verdict), "ad-verdict");
  self->verdict_icon = GTK_IMAGE(gtk_image_new());
  gtk_image_set_pixel_size(self->verdict_icon, 32);
  GtkWidget *vt = gtk_box_new(GTK_ORIENTATION_VERTICAL, 2);
  self->verdict_label = GTK_LABEL(gtk_label_new(NULL));
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->verdict_label)),
                      _("Calibration verdict"));
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->verdict_label)),
                              "ad-heading");
  self->reason_label = GTK_LABEL(gtk_label_new(NULL));
  gtk_label_set_line_wrap(self->reason_label, TRUE);
  gtk_label_set_xalign(self->verdict_label, 0.0);
  gtk_label_set_xalign(self->reason_label, 0.0);
  gtk_box_pack_start(GTK_BOX(vt), GTK_WIDGET(self->verdict_label), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(vt), GTK_WIDGET(self->reason_label), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(verdict), GTK_WIDGET(self->verdict_icon), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(verdict), vt, TRUE, TRUE, 0);
  gtk_box_pack_start(box, verdict, FALSE, FALSE, 0);
  gtk_widget_show_all(GTK_WIDGET(self));
}

GtkWidget *ad_calibration_screen_new(void)
{
  return g_object_new(AD_TYPE_CALIBRATION_SCREEN, NULL);
}
