/* ad-calibration-card.c — one camera's card of the calibration assistant
 * (see the header): the clicks, the live DLT, the overlays and the input.
 * The live DLT of the points placed so far (dlt.h) gives
 * each point's residual and the predicted position of the points still to
 * click; a click snaps to the marker blob under it (track.h). */
#include "config.h"

#include "ad-calibration-card-private.h"

#include "armdyn/dlt.h"
#include "armdyn/track.h"

#include "ad-format.h"

#include <glib/gi18n.h>
#include <math.h>
#include <string.h>

static gboolean placed(AdCalibrationCard *self, int i)
{
  return isfinite(self->uv[2 * i]) && isfinite(self->uv[2 * i + 1]);
}

/* The point the next click places: the one chosen, else the first in order
 * neither placed nor excluded; -1 when all are done. */
static int current_point(AdCalibrationCard *self)
{
  if (self->selected >= 0)
    return self->selected;
  for (gsize k = 0; k < self->n; k++)
    if (!placed(self, self->order[k]) && !self->excluded[self->order[k]])
      return self->order[k];
  return -1;
}

gsize ad_calibration_card_get_n_used(AdCalibrationCard *self)
{
  gsize n = 0;
  for (gsize i = 0; i < self->n; i++)
    n += placed(self, (int)i) && !self->excluded[i];
  return n;
}

/* From this many of its own points, fitted within LIVE_VIEW_RMS_PX, a
 * camera's live DLT is how it sees the cube: the sketch follows it
 * without waiting for the other camera (7: one more than the 11
 * parameters need, so the RMS says something). */
#define LIVE_VIEW_POINTS 7
#define LIVE_VIEW_RMS_PX 2.0

/* The DLT of the points placed so far: residuals, predictions and, once
 * it fits, the sketch's view. */
static void solve_live(AdCalibrationCard *self)
{
  for (gsize i = 0; i < self->n; i++) {
    self->residual[i] = NAN;
    self->predicted[2 * i] = self->predicted[2 * i + 1] = NAN;
  }
  gsize m = ad_calibration_card_get_n_used(self);
  if (m < 6)
    return;
  AdVec3 *X = g_new(AdVec3, m);
  double *p = g_new(double, 2 * m), *res = g_new(double, m);
  int *idx = g_new(int, m);
  gsize k = 0;
  for (gsize i = 0; i < self->n; i++)
    if (placed(self, (int)i) && !self->excluded[i]) {
      X[k] = ad_v3(self->xyz[3 * i], self->xyz[3 * i + 1], self->xyz[3 * i + 2]);
      p[2 * k] = self->uv[2 * i];
      p[2 * k + 1] = self->uv[2 * i + 1];
      idx[k++] = (int)i;
    }
  AdDltCamera cam;
  AdDltReport rep;
  AdDltOptions opt = ad_dlt_default_options();
  if (ad_dlt_calibrate(&cam, &rep, res, X, p, m, &opt, NULL) == AD_OK) {
    for (k = 0; k < m; k++)
      self->residual[idx[k]] = res[k];
    for (gsize i = 0; i < self->n; i++) {
      double u, v;
      AdVec3 Xi = ad_v3(self->xyz[3 * i], self->xyz[3 * i + 1], self->xyz[3 * i + 2]);
      if (!placed(self, (int)i) && ad_dlt_project(&cam, Xi, &u, &v) == 0) {
        self->predicted[2 * i] = u;
        self->predicted[2 * i + 1] = v;
      }
    }
    if (m >= LIVE_VIEW_POINTS && rep.rms_px <= LIVE_VIEW_RMS_PX)
      ad_calibration_card_set_view(self, cam.L);
  }
  g_free(X);
  g_free(p);
  g_free(res);
  g_free(idx);
}

void ad_calibration_card_refresh(AdCalibrationCard *self)
{
  solve_live(self);
  int cur = current_point(self);
  /* Overlays: placed points, predicted rings, the current one highlighted. */
  ad_video_view_clear_overlays(self->view);
  g_array_set_size(self->overlay_point, 0);
  AdMarkState *state = g_new(AdMarkState, self->n ? self->n : 1);
  for (gsize i = 0; i < self->n; i++) {
    gboolean hl = (int)i == cur;
    if (placed(self, (int)i)) {
      state[i] = self->excluded[i] ? AD_MARK_EXCLUDED : AD_MARK_MANUAL;
      ad_video_view_add_point(self->view, self->uv[2 * i], self->uv[2 * i + 1], state[i],
                              self->ids[i], hl);
      int pi = (int)i;
      g_array_append_val(self->overlay_point, pi);
    } else {
      state[i] = self->excluded[i] ? AD_MARK_EXCLUDED : AD_MARK_PREDICTED;
      if (isfinite(self->predicted[2 * i]) && !self->excluded[i]) {
        ad_video_view_add_point(self->view, self->predicted[2 * i], self->predicted[2 * i + 1],
                                AD_MARK_PREDICTED, hl ? self->ids[i] : NULL, hl);
        int none = -1;
        g_array_append_val(self->overlay_point, none);
      }
    }
  }
  ad_cube_sketch_set_states(self->sketch, state, cur);
  g_free(state);
  /* Progress and what to do next. */
  gsize n_placed = 0, n_excl = 0;
  for (gsize i = 0; i < self->n; i++) {
    n_placed += placed(self, (int)i) && !self->excluded[i];
    n_excl += self->excluded[i];
  }
  /* Translators: control points placed of the points to place */
  g_autofree char *progress = g_strdup_printf(_("%zu of %zu points"), (size_t)n_placed,
                                              (size_t)(self->n - n_excl));
  gtk_label_set_text(self->progress_label, progress);
  g_autofree char *next = NULL;
  if (!self->video)
    next = g_strdup(_("Choose the video of the cube filmed by this camera."));
  else if (cur < 0)
    next = g_strdup(_("All points placed. Drag a point to correct it, or select it to exclude it."));
  else if (isfinite(self->predicted[2 * cur]))
    /* Translators: the id of the next control point */
    next = g_strdup_printf(_("Next: point %s — click it, or press Enter to accept the ring"),
                           self->ids[cur]);
  else
    /* Translators: the id of the next control point */
    next = g_strdup_printf(_("Next: point %s — click its marker, or press S if it is hidden"),
                           self->ids[cur]);
  gtk_label_set_text(self->next_label, next);
  gtk_widget_set_sensitive(self->undo_button, self->undo->len > 0);
  /* Nothing selected: the button skips the next point (hidden on this
   * camera), so the following clicks go to the following points. */
  gboolean skip = self->selected < 0;
  gtk_widget_set_sensitive(self->exclude_button, !skip || (cur >= 0 && self->video));
  gtk_widget_set_sensitive(self->remove_button,
                           self->selected >= 0 && placed(self, self->selected));
  gtk_button_set_label(GTK_BUTTON(self->exclude_button),
                       skip ? _("Skip")
                       : self->excluded[self->selected] ? _("Include")
                                                        : _("Exclude"));
  gtk_widget_set_tooltip_text(self->exclude_button,
                              skip ? _("The next point is hidden on this camera: leave it out "
                                       "and go on to the one after (S)")
                                   : _("Leave the selected point out of the calibration"));
  /* The table. */
  g_signal_handler_block(gtk_tree_view_get_selection(self->table), self->table_changed_id);
  gtk_list_store_clear(self->store);
  for (gsize k = 0; k < self->n; k++) {
    int i = self->order[k];
    /* In the language's decimal notation (ad_format_number). */
    g_autofree char *u = placed(self, i) ? ad_format_number(self->uv[2 * i], 1) : g_strdup("");
    g_autofree char *v = placed(self, i) ? ad_format_number(self->uv[2 * i + 1], 1) : g_strdup("");
    g_autofree char *r =
        isfinite(self->residual[i]) ? ad_format_number(self->residual[i], 2) : g_strdup("");
    const char *st = self->excluded[i] ? _("excluded")
                     : placed(self, i) ? _("placed")
                     : i == cur        ? _("next")
                                       : "";
    GtkTreeIter it;
    gtk_list_store_insert_with_values(self->store, &it, -1, COL_POINT, i, COL_ID, self->ids[i],
                                      COL_U, u, COL_V, v, COL_RESIDUAL, r, COL_STATE, st, -1);
    if (i == self->selected)
      gtk_tree_selection_select_iter(gtk_tree_view_get_selection(self->table), &it);
  }
  if (self->selected < 0)
    gtk_tree_selection_unselect_all(gtk_tree_view_get_selection(self->table));
  g_signal_handler_unblock(gtk_tree_view_get_selection(self->table), self->table_changed_id);
}

static void push_undo(AdCalibrationCard *self, int i)
{
  UndoStep s = {i, self->uv[2 * i], self->uv[2 * i + 1], self->excluded[i]};
  g_array_append_val(self->undo, s);
}

static void changed(AdCalibrationCard *self)
{
  ad_calibration_card_refresh(self);
  g_signal_emit(self, ad_calibration_card_signals[SIG_CHANGED], 0);
}

/* (u, v) moved onto the centre of the marker blob under it, if any. */
static void snap(AdCalibrationCard *self, double *u, double *v)
{
  cairo_surface_t *s = ad_video_view_get_frame_surface(self->view);
  long f = ad_video_view_get_shown_frame(self->view);
  if (!s)
    return;
  int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  if (!self->grey || self->grey_frame != f || self->grey->width != w || self->grey->height != h) {
    ad_image8_free(self->grey);
    self->grey = ad_image8_new(w, h, 0);
    if (!self->grey)
      return;
    cairo_surface_flush(s);
    const guint8 *d = cairo_image_surface_get_data(s);
    int stride = cairo_image_surface_get_stride(s);
    for (int j = 0; j < h; j++) {
      const guint32 *row = (const guint32 *)(const void *)(d + (gsize)j * (gsize)stride);
      for (int i = 0; i < w; i++) {
        guint32 p = row[i];
        self->grey->pixels[(gsize)j * (gsize)w + (gsize)i] = (unsigned char)(
            (77 * ((p >> 16) & 0xff) + 150 * ((p >> 8) & 0xff) + 29 * (p & 0xff) + 128) >> 8);
      }
    }
    self->grey_frame = f;
  }
  /* Only a clean round marker near the click moves it: where a marker
   * touches the cube's edges the blob found is the junction, whose centre
   * is pixels off, and the click itself is the better estimate. */
  double radius = CLAMP(12.0 / ad_video_view_get_scale(self->view), 4.0, 40.0);
  AdBlobOptions opt = ad_blob_default_options();
  AdBlob blob;
  int found = 0;
  if (ad_blob_snap(&blob, &found, self->grey, *u, *v, radius, &opt, NULL) == AD_OK && found &&
      blob.quality >= SNAP_MIN_QUALITY && hypot(blob.u_px - *u, blob.v_px - *v) <= SNAP_MAX_PX) {
    *u = blob.u_px;
    *v = blob.v_px;
  }
}

static void place(AdCalibrationCard *self, int i, double u, double v)
{
  snap(self, &u, &v);
  push_undo(self, i);
  self->uv[2 * i] = u;
  self->uv[2 * i + 1] = v;
  self->excluded[i] = FALSE;
  self->selected = -1;
  changed(self);
}

void ad_calibration_card_on_clicked(AdVideoView *view, double u, double v, guint button, GdkModifierType mods,
                       AdCalibrationCard *self)
{
  int cur = current_point(self);
  if (button != GDK_BUTTON_PRIMARY || cur < 0 || !self->video)
    return;
  place(self, cur, u, v);
}

gboolean ad_calibration_card_on_pressed(AdVideoView *view, double u, double v, guint button,
                           GdkModifierType mods, AdCalibrationCard *self)
{
  int k = ad_video_view_find_point(view, u, v, PICK_RADIUS_PX);
  if (k < 0 || (guint)k >= self->overlay_point->len)
    return FALSE;
  int i = g_array_index(self->overlay_point, int, k);
  if (i < 0)
    return FALSE;
  /* Nearer to the ring of the point to place than to the placed one: it
   * is the click that places it (control points can be close together). */
  int cur = current_point(self);
  if (cur >= 0 && isfinite(self->predicted[2 * cur]) &&
      hypot(self->predicted[2 * cur] - u, self->predicted[2 * cur + 1] - v) <
          hypot(self->uv[2 * i] - u, self->uv[2 * i + 1] - v))
    return FALSE;
  push_undo(self, i);
  self->selected = i;
  self->dragging = i;
  ad_calibration_card_refresh(self);
  return TRUE;
}

void ad_calibration_card_on_dragged(AdVideoView *view, double u, double v, AdCalibrationCard *self)
{
  if (self->dragging < 0)
    return;
  self->uv[2 * self->dragging] = u;
  self->uv[2 * self->dragging + 1] = v;
  ad_calibration_card_refresh(self);
}

void ad_calibration_card_on_released(AdVideoView *view, double u, double v, AdCalibrationCard *self)
{
  int i = self->dragging;
  if (i < 0)
    return;
  self->dragging = -1;
  const UndoStep *last = &g_array_index(self->undo, UndoStep, self->undo->len - 1);
  if (last->u == self->uv[2 * i] && last->v == self->uv[2 * i + 1]) {
    /* Pressed without moving: the point is selected, nothing changed. */
    g_array_set_size(self->undo, self->undo->len - 1);
    ad_calibration_card_refresh(self);
    return;
  }
  snap(self, &u, &v);
  self->uv[2 * i] = u;
  self->uv[2 * i + 1] = v;
  changed(self);
}

static void undo(AdCalibrationCard *self)
{
  if (self->undo->len == 0)
    return;
  UndoStep s = g_array_index(self->undo, UndoStep, self->undo->len - 1);
  g_array_set_size(self->undo, self->undo->len - 1);
  self->uv[2 * s.point] = s.u;
  self->uv[2 * s.point + 1] = s.v;
  self->excluded[s.point] = s.excluded;
  self->selected = -1;
  changed(self);
}

void ad_calibration_card_on_undo(AdCalibrationCard *self)
{
  undo(self);
}

void ad_calibration_card_on_exclude(AdCalibrationCard *self)
{
  /* The selected point, else the next one (skipped: hidden). */
  int i = self->selected >= 0 ? self->selected : self->video ? current_point(self) : -1;
  if (i < 0)
    return;
  push_undo(self, i);
  self->excluded[i] = !self->excluded[i];
  self->selected = -1;
  changed(self);
}

void ad_calibration_card_on_remove(AdCalibrationCard *self)
{
  int i = self->selected;
  if (i < 0 || !placed(self, i))
    return;
  push_undo(self, i);
  self->uv[2 * i] = self->uv[2 * i + 1] = NAN;
  self->excluded[i] = FALSE;
  self->selected = -1;
  changed(self);
}

gboolean ad_calibration_card_on_key(GtkWidget *w, GdkEventKey *e, AdCalibrationCard *self)
{
  GdkModifierType mods = e->state & gtk_accelerator_get_default_mod_mask();
  if (mods == GDK_CONTROL_MASK && (e->keyval == GDK_KEY_z || e->keyval == GDK_KEY_Z)) {
    undo(self);
    return TRUE;
  }
  if (mods)
    return FALSE;
  int cur = current_point(self);
  if ((e->keyval == GDK_KEY_Return || e->keyval == GDK_KEY_KP_Enter) && cur >= 0 &&
      isfinite(self->predicted[2 * cur])) {
    place(self, cur, self->predicted[2 * cur], self->predicted[2 * cur + 1]);
    return TRUE;
  }
  /* S, or Delete with nothing selected: skip the next point (hidden). */
  if (e->keyval == GDK_KEY_s || e->keyval == GDK_KEY_S ||
      (self->selected < 0 && e->keyval == GDK_KEY_Delete)) {
    if (self->selected < 0)
      ad_calibration_card_on_exclude(self);
    return TRUE;
  }
  if (e->keyval == GDK_KEY_Delete || e->keyval == GDK_KEY_BackSpace) {
    ad_calibration_card_on_remove(self);
    return TRUE;
  }
  if (e->keyval == GDK_KEY_Escape && self->selected >= 0) {
    self->selected = -1;
    ad_calibration_card_refresh(self);
    return TRUE;
  }
  return FALSE;
}

void ad_calibration_card_on_table_selection(GtkTreeSelection *sel, AdCalibrationCard *self)
{
  GtkTreeModel *model;
  GtkTreeIter it;
  /* Only the technician's choice in the table: the tree view also moves
   * its selection by itself (its cursor row) when the rows change. */
  if (!gtk_widget_has_focus(GTK_WIDGET(self->table)) ||
      !gtk_tree_selection_get_selected(sel, &model, &it))
    return;
  int i;
  gtk_tree_model_get(model, &it, COL_POINT, &i, -1);
  self->selected = i;
  ad_calibration_card_refresh(self);
}

