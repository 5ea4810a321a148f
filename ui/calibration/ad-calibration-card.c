/* ad-calibration-card.c — one camera's card of the calibration assistant
 * (see the header). The live DLT of the points placed so far (dlt.h) gives
 * each point's residual and the predicted position of the points still to
 * click; a click snaps to the marker blob under it (track.h). */
#include "config.h"

#include "ad-calibration-card.h"

#include "ad-cube-sketch.h"
#include "ad-video-view.h"

#include "armdyn/dlt.h"
#include "armdyn/track.h"

#include <glib/gi18n.h>
#include <math.h>

#define PICK_RADIUS_PX 8.0 /* screen px: a press this near a placed point takes it */
#define SNAP_MIN_QUALITY 0.8 /* a clean round marker (track.h) */
#define SNAP_MAX_PX 3.0      /* image px: farther blobs are another feature */

typedef struct {
  int point;
  double u, v;
  gboolean excluded;
} UndoStep;

struct _AdCalibrationCard {
  GtkBox parent_instance;
  int camera_index;
  /* the cube */
  gsize n;
  char **ids;
  double *xyz;   /* n × 3 m */
  int *order;    /* n: the clicking order (corners first) */
  /* the clicks */
  double *uv;    /* n × 2 px, NaN: not clicked */
  gboolean *excluded;
  double *residual; /* n px, live (NaN: none) */
  double *predicted;/* n × 2 px, NaN: none */
  int selected;  /* point chosen to re-click or drag, -1 */
  int dragging;  /* point being dragged, -1 */
  GArray *undo;  /* UndoStep */
  GArray *overlay_point; /* overlay index → point */
  /* the video */
  char *video;
  char *folder; /* where to look for a video first, or NULL */
  int width, height;
  AdImage8 *grey; /* of grey_frame, for snapping */
  long grey_frame;
  GCancellable *opening;
  /* widgets */
  GtkLabel *file_label, *progress_label, *next_label, *summary_label;
  AdVideoView *view;
  GtkAdjustment *frame_adj;
  GtkWidget *frame_row, *undo_button, *exclude_button, *remove_button;
  AdCubeSketch *sketch;
  GtkListStore *store;
  GtkTreeView *table;
  gulong table_changed_id;
};

G_DEFINE_FINAL_TYPE(AdCalibrationCard, ad_calibration_card, GTK_TYPE_BOX)

enum { SIG_CHANGED, N_SIGNALS };
static guint signals[N_SIGNALS];

enum { COL_POINT, COL_ID, COL_U, COL_V, COL_RESIDUAL, COL_STATE, N_COLS };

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

/* The DLT of the points placed so far: residuals and predictions. */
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
  }
  g_free(X);
  g_free(p);
  g_free(res);
  g_free(idx);
}

static void refresh(AdCalibrationCard *self)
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
    next = g_strdup_printf(_("Next: point %s — click its marker"), self->ids[cur]);
  gtk_label_set_text(self->next_label, next);
  gtk_widget_set_sensitive(self->undo_button, self->undo->len > 0);
  gtk_widget_set_sensitive(self->exclude_button, self->selected >= 0);
  gtk_widget_set_sensitive(self->remove_button,
                           self->selected >= 0 && placed(self, self->selected));
  gtk_button_set_label(GTK_BUTTON(self->exclude_button),
                       self->selected >= 0 && self->excluded[self->selected] ? _("Include")
                                                                              : _("Exclude"));
  /* The table. */
  g_signal_handler_block(gtk_tree_view_get_selection(self->table), self->table_changed_id);
  gtk_list_store_clear(self->store);
  for (gsize k = 0; k < self->n; k++) {
    int i = self->order[k];
    char u[32] = "", v[32] = "", r[32] = "";
    if (placed(self, i)) {
      g_snprintf(u, sizeof u, "%.1f", self->uv[2 * i]);
      g_snprintf(v, sizeof v, "%.1f", self->uv[2 * i + 1]);
    }
    if (isfinite(self->residual[i]))
      g_snprintf(r, sizeof r, "%.2f", self->residual[i]);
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
  refresh(self);
  g_signal_emit(self, signals[SIG_CHANGED], 0);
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

static void on_clicked(AdVideoView *view, double u, double v, guint button, GdkModifierType mods,
                       AdCalibrationCard *self)
{
  int cur = current_point(self);
  if (button != GDK_BUTTON_PRIMARY || cur < 0 || !self->video)
    return;
  place(self, cur, u, v);
}

static gboolean on_pressed(AdVideoView *view, double u, double v, guint button,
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
  refresh(self);
  return TRUE;
}

static void on_dragged(AdVideoView *view, double u, double v, AdCalibrationCard *self)
{
  if (self->dragging < 0)
    return;
  self->uv[2 * self->dragging] = u;
  self->uv[2 * self->dragging + 1] = v;
  refresh(self);
}

static void on_released(AdVideoView *view, double u, double v, AdCalibrationCard *self)
{
  int i = self->dragging;
  if (i < 0)
    return;
  self->dragging = -1;
  const UndoStep *last = &g_array_index(self->undo, UndoStep, self->undo->len - 1);
  if (last->u == self->uv[2 * i] && last->v == self->uv[2 * i + 1]) {
    /* Pressed without moving: the point is selected, nothing changed. */
    g_array_set_size(self->undo, self->undo->len - 1);
    refresh(self);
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

static void on_undo(AdCalibrationCard *self)
{
  undo(self);
}

static void on_exclude(AdCalibrationCard *self)
{
  int i = self->selected;
  if (i < 0)
    return;
  push_undo(self, i);
  self->excluded[i] = !self->excluded[i];
  self->selected = -1;
  changed(self);
}

static void on_remove(AdCalibrationCard *self)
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

static gboolean on_key(GtkWidget *w, GdkEventKey *e, AdCalibrationCard *self)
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
  if (e->keyval == GDK_KEY_Delete || e->keyval == GDK_KEY_BackSpace) {
    on_remove(self);
    return TRUE;
  }
  if (e->keyval == GDK_KEY_Escape && self->selected >= 0) {
    self->selected = -1;
    refresh(self);
    return TRUE;
  }
  return FALSE;
}

static void on_table_selection(GtkTreeSelection *sel, AdCalibrationCard *self)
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
  refresh(self);
}

/* ---- the video ---------------------------------------------------------- */

static gboolean is_still(const char *path)
{
  static const char *const ext[] = {".png", ".jpg", ".jpeg", ".pgm", ".ppm", ".bmp", ".tif",
                                    ".tiff"};
  g_autofree char *lower = g_ascii_strdown(path, -1);
  for (gsize k = 0; k < G_N_ELEMENTS(ext); k++)
    if (g_str_has_suffix(lower, ext[k]))
      return TRUE;
  return FALSE;
}

static void open_thread(GTask *task, gpointer object, gpointer data, GCancellable *cancel)
{
  const char *path = data;
  GError *error = NULL;
  AdFrameSource *s = is_still(path) ? ad_frame_source_new_for_image(path, &error)
                                    : ad_frame_source_new_for_video(path, &error);
  if (s)
    g_task_return_pointer(task, s, (GDestroyNotify)ad_frame_source_unref);
  else
    g_task_return_error(task, error);
}

static void on_opened(GObject *object, GAsyncResult *result, gpointer frame_p)
{
  GError *error = NULL;
  AdFrameSource *s = g_task_propagate_pointer(G_TASK(result), &error);
  if (g_cancellable_is_cancelled(g_task_get_cancellable(G_TASK(result)))) {
    /* Superseded by another video (or the card went away). */
    g_clear_error(&error);
    ad_frame_source_unref(s);
    return;
  }
  AdCalibrationCard *self = AD_CALIBRATION_CARD(object);
  g_clear_object(&self->opening);
  GtkStyleContext *ctx = gtk_widget_get_style_context(GTK_WIDGET(self->file_label));
  if (!s) {
    gtk_label_set_text(self->file_label, error->message);
    gtk_style_context_add_class(ctx, "ad-field-error");
    g_clear_error(&error);
    ad_video_view_set_source(self->view, NULL);
    return;
  }
  gtk_style_context_remove_class(ctx, "ad-field-error");
  g_autofree char *base = g_path_get_basename(self->video);
  gtk_label_set_text(self->file_label, base);
  gtk_widget_set_tooltip_text(GTK_WIDGET(self->file_label), self->video);
  self->width = ad_frame_source_get_width(s);
  self->height = ad_frame_source_get_height(s);
  long n = ad_frame_source_get_n_frames(s);
  int frame = CLAMP(GPOINTER_TO_INT(frame_p), 0, (int)n - 1);
  ad_video_view_set_source(self->view, s);
  gtk_adjustment_configure(self->frame_adj, frame, 0, (double)(n - 1), 1, 10, 0);
  gtk_widget_set_visible(self->frame_row, n > 1);
  ad_video_view_set_frame(self->view, frame);
  ad_frame_source_unref(s);
  refresh(self);
}

void ad_calibration_card_set_video(AdCalibrationCard *self, const char *path, int frame)
{
  g_return_if_fail(AD_IS_CALIBRATION_CARD(self));
  if (self->opening)
    g_cancellable_cancel(self->opening);
  g_clear_object(&self->opening);
  g_free(self->video);
  self->video = g_strdup(path);
  ad_video_view_set_source(self->view, NULL);
  gtk_widget_set_visible(self->frame_row, FALSE);
  if (!path) {
    gtk_label_set_text(self->file_label, _("No cube video"));
    refresh(self);
    return;
  }
  gtk_label_set_text(self->file_label, _("Opening…"));
  self->opening = g_cancellable_new();
  GTask *task = g_task_new(self, self->opening, on_opened, GINT_TO_POINTER(MAX(frame, 0)));
  g_task_set_task_data(task, g_strdup(path), g_free);
  g_task_run_in_thread(task, open_thread);
  g_object_unref(task);
  refresh(self);
}

static void on_chooser_response(GtkFileChooserNative *fc, int response, AdCalibrationCard *self)
{
  g_autofree char *path = response == GTK_RESPONSE_ACCEPT
                              ? gtk_file_chooser_get_filename(GTK_FILE_CHOOSER(fc))
                              : NULL;
  g_object_unref(fc);
  if (path) {
    ad_calibration_card_set_video(self, path, 0);
    g_signal_emit(self, signals[SIG_CHANGED], 0);
  }
}

static void on_choose(GtkWidget *button, AdCalibrationCard *self)
{
  /* Activated from the accessibility tree the button has no focus, and the
   * window's focus may be on a page that is no longer shown. */
  gtk_widget_grab_focus(button);
  GtkWidget *top = gtk_widget_get_toplevel(GTK_WIDGET(self));
  GtkFileChooserNative *fc = gtk_file_chooser_native_new(
      _("Choose the Cube Video"), GTK_IS_WINDOW(top) ? GTK_WINDOW(top) : NULL,
      GTK_FILE_CHOOSER_ACTION_OPEN, _("_Open"), _("_Cancel"));
  GtkFileFilter *f = gtk_file_filter_new();
  gtk_file_filter_set_name(f, _("Videos and images"));
  gtk_file_filter_add_mime_type(f, "video/*");
  gtk_file_filter_add_mime_type(f, "image/*");
  static const char *const pat[] = {"*.mp4", "*.mov", "*.avi", "*.mkv", "*.MP4", "*.MOV",
                                    "*.pgm", "*.ppm", "*.png", "*.jpg"};
  for (gsize k = 0; k < G_N_ELEMENTS(pat); k++)
    gtk_file_filter_add_pattern(f, pat[k]);
  gtk_file_chooser_add_filter(GTK_FILE_CHOOSER(fc), f);
  /* Where the cube videos are: this camera's, else the folder the screen
   * suggests (the other camera's), else the user's Videos folder. */
  g_autofree char *dir = self->video ? g_path_get_dirname(self->video) : g_strdup(self->folder);
  if (!dir && g_get_user_special_dir(G_USER_DIRECTORY_VIDEOS))
    dir = g_strdup(g_get_user_special_dir(G_USER_DIRECTORY_VIDEOS));
  if (dir && g_file_test(dir, G_FILE_TEST_IS_DIR))
    gtk_file_chooser_set_current_folder(GTK_FILE_CHOOSER(fc), dir);
  g_signal_connect(fc, "response", G_CALLBACK(on_chooser_response), self);
  gtk_native_dialog_set_modal(GTK_NATIVE_DIALOG(fc), TRUE);
  gtk_native_dialog_show(GTK_NATIVE_DIALOG(fc));
}

static void on_drop(GtkWidget *w, GdkDragContext *ctx, int x, int y, GtkSelectionData *data,
                    guint info, guint time, AdCalibrationCard *self)
{
  g_auto(GStrv) uris = gtk_selection_data_get_uris(data);
  g_autofree char *path = uris && uris[0] ? g_filename_from_uri(uris[0], NULL, NULL) : NULL;
  gtk_drag_finish(ctx, path != NULL, FALSE, time);
  if (path) {
    ad_calibration_card_set_video(self, path, 0);
    g_signal_emit(self, signals[SIG_CHANGED], 0);
  }
}

static void on_frame_changed(GtkAdjustment *adj, AdCalibrationCard *self)
{
  ad_video_view_set_frame(self->view, (long)gtk_adjustment_get_value(adj));
  if (ad_calibration_card_get_n_used(self) > 0)
    g_signal_emit(self, signals[SIG_CHANGED], 0);
}

/* ---- data in and out ---------------------------------------------------- */

static void free_cube(AdCalibrationCard *self)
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
  free_cube(self);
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
  refresh(self);
}

void ad_calibration_card_set_clicks(AdCalibrationCard *self, const double *uv,
                                    const gboolean *excluded)
{
  g_return_if_fail(AD_IS_CALIBRATION_CARD(self));
  memcpy(self->uv, uv, self->n * 2 * sizeof *uv);
  memcpy(self->excluded, excluded, self->n * sizeof *excluded);
  self->selected = -1;
  g_array_set_size(self->undo, 0);
  refresh(self);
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
  /* Translators: RMS and largest reprojection residual in pixels, the id of that point */
  g_autofree char *s = g_strdup_printf(_("Residual RMS %.2f px, largest %.2f px (point %s)"),
                                       rms_px, max_px, self->ids[worst]);
  gtk_label_set_text(self->summary_label, s);
}

/* ---- construction ------------------------------------------------------- */

static GtkWidget *icon_button(const char *icon, const char *tooltip)
{
  GtkWidget *b = gtk_button_new_from_icon_name(icon, GTK_ICON_SIZE_BUTTON);
  gtk_widget_set_tooltip_text(b, tooltip);
  atk_object_set_name(gtk_widget_get_accessible(b), tooltip);
  return b;
}

static GtkWidget *add_column(AdCalibrationCard *self, const char *title, int col, double xalign)
{
  GtkCellRenderer *r = gtk_cell_renderer_text_new();
  g_object_set(r, "xalign", xalign, "ypad", 0, NULL);
  GtkTreeViewColumn *c = gtk_tree_view_column_new_with_attributes(title, r, "text", col, NULL);
  gtk_tree_view_column_set_expand(c, TRUE);
  gtk_tree_view_append_column(self->table, c);
  return GTK_WIDGET(self->table);
}

static void build(AdCalibrationCard *self)
{
  GtkBox *box = GTK_BOX(self);
  gtk_orientable_set_orientation(GTK_ORIENTABLE(self), GTK_ORIENTATION_VERTICAL);
  gtk_box_set_spacing(box, 6);
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self)), "ad-card");

  /* Title, file, Choose. */
  GtkWidget *head = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 8);
  /* Translators: title of a camera's calibration card, camera number from 1 */
  g_autofree char *title = g_strdup_printf(_("Camera %d"), self->camera_index + 1);
  GtkWidget *tl = gtk_label_new(title);
  gtk_style_context_add_class(gtk_widget_get_style_context(tl), "ad-subtitle");
  self->file_label = GTK_LABEL(gtk_label_new(_("No cube video")));
  gtk_label_set_ellipsize(self->file_label, PANGO_ELLIPSIZE_MIDDLE);
  gtk_label_set_xalign(self->file_label, 0.0);
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->file_label)),
                              "dim-label");
  GtkWidget *choose = gtk_button_new_with_mnemonic(_("C_hoose Cube Video…"));
  /* Translators: accessible name of a camera's Choose Cube Video button */
  g_autofree char *choose_acc = g_strdup_printf(_("Choose the cube video of camera %d"),
                                                self->camera_index + 1);
  atk_object_set_name(gtk_widget_get_accessible(choose), choose_acc);
  g_signal_connect(choose, "clicked", G_CALLBACK(on_choose), self);
  gtk_box_pack_start(GTK_BOX(head), tl, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(head), GTK_WIDGET(self->file_label), TRUE, TRUE, 0);
  gtk_box_pack_end(GTK_BOX(head), choose, FALSE, FALSE, 0);
  gtk_box_pack_start(box, head, FALSE, FALSE, 0);

  /* The frame. */
  GtkWidget *frame = gtk_frame_new(NULL);
  self->view = AD_VIDEO_VIEW(ad_video_view_new());
  gtk_widget_set_size_request(GTK_WIDGET(self->view), 320, 240);
  /* Translators: accessible name of a camera's cube frame, camera number from 1 */
  g_autofree char *view_acc = g_strdup_printf(_("Camera %d cube frame"), self->camera_index + 1);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->view)), view_acc);
  g_signal_connect(self->view, "image-clicked", G_CALLBACK(on_clicked), self);
  g_signal_connect(self->view, "image-pressed", G_CALLBACK(on_pressed), self);
  g_signal_connect(self->view, "image-dragged", G_CALLBACK(on_dragged), self);
  g_signal_connect(self->view, "image-released", G_CALLBACK(on_released), self);
  g_signal_connect(self->view, "key-press-event", G_CALLBACK(on_key), self);
  gtk_container_add(GTK_CONTAINER(frame), GTK_WIDGET(self->view));
  gtk_box_pack_start(box, frame, TRUE, TRUE, 0);
  static const GtkTargetEntry uri = {(char *)"text/uri-list", 0, 0};
  gtk_drag_dest_set(GTK_WIDGET(self), GTK_DEST_DEFAULT_ALL, &uri, 1, GDK_ACTION_COPY);
  g_signal_connect(self, "drag-data-received", G_CALLBACK(on_drop), self);

  /* Frame slider and number. */
  self->frame_row = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  self->frame_adj = gtk_adjustment_new(0, 0, 0, 1, 10, 0);
  GtkWidget *fl = gtk_label_new(_("Cube frame"));
  gtk_style_context_add_class(gtk_widget_get_style_context(fl), "dim-label");
  GtkWidget *scale = gtk_scale_new(GTK_ORIENTATION_HORIZONTAL, self->frame_adj);
  gtk_scale_set_draw_value(GTK_SCALE(scale), FALSE);
  atk_object_set_name(gtk_widget_get_accessible(scale), _("Cube frame"));
  GtkWidget *spin = gtk_spin_button_new(self->frame_adj, 1, 0);
  atk_object_set_name(gtk_widget_get_accessible(spin), _("Cube frame number"));
  g_signal_connect(self->frame_adj, "value-changed", G_CALLBACK(on_frame_changed), self);
  gtk_box_pack_start(GTK_BOX(self->frame_row), fl, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(self->frame_row), scale, TRUE, TRUE, 0);
  gtk_box_pack_start(GTK_BOX(self->frame_row), spin, FALSE, FALSE, 0);
  gtk_box_pack_start(box, self->frame_row, FALSE, FALSE, 0);
  gtk_widget_set_no_show_all(self->frame_row, TRUE);

  /* Sketch beside progress, next point, actions, summary. */
  GtkWidget *row = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 12);
  self->sketch = AD_CUBE_SKETCH(ad_cube_sketch_new());
  gtk_widget_set_size_request(GTK_WIDGET(self->sketch), 170, 140);
  GtkWidget *info = gtk_box_new(GTK_ORIENTATION_VERTICAL, 4);
  self->progress_label = GTK_LABEL(gtk_label_new(NULL));
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->progress_label)),
                              "ad-heading");
  self->next_label = GTK_LABEL(gtk_label_new(NULL));
  /* Translators: accessible name of the line saying which point to click next */
  g_autofree char *next_acc = g_strdup_printf(_("Camera %d next point"), self->camera_index + 1);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->next_label)), next_acc);
  self->summary_label = GTK_LABEL(gtk_label_new(_("The residuals appear from 6 points on.")));
  gtk_style_context_add_class(gtk_widget_get_style_context(GTK_WIDGET(self->summary_label)),
                              "dim-label");
  GtkLabel *labels[] = {self->progress_label, self->next_label, self->summary_label};
  for (gsize k = 0; k < G_N_ELEMENTS(labels); k++) {
    gtk_label_set_xalign(labels[k], 0.0);
    gtk_label_set_line_wrap(labels[k], TRUE);
    gtk_label_set_max_width_chars(labels[k], 30);
    gtk_label_set_width_chars(labels[k], 20);
  }
  GtkWidget *actions = gtk_box_new(GTK_ORIENTATION_HORIZONTAL, 6);
  self->undo_button = icon_button("edit-undo-symbolic", _("Undo the last change (Ctrl+Z)"));
  self->exclude_button = gtk_button_new_with_label(_("Exclude"));
  gtk_widget_set_tooltip_text(self->exclude_button,
                              _("Leave the selected point out of the calibration"));
  self->remove_button = icon_button("edit-delete-symbolic", _("Remove the selected point (Delete)"));
  g_signal_connect_swapped(self->undo_button, "clicked", G_CALLBACK(on_undo), self);
  g_signal_connect_swapped(self->exclude_button, "clicked", G_CALLBACK(on_exclude), self);
  g_signal_connect_swapped(self->remove_button, "clicked", G_CALLBACK(on_remove), self);
  gtk_box_pack_start(GTK_BOX(actions), self->undo_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(actions), self->exclude_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(actions), self->remove_button, FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(info), GTK_WIDGET(self->progress_label), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(info), GTK_WIDGET(self->next_label), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(info), actions, FALSE, FALSE, 6);
  gtk_box_pack_start(GTK_BOX(info), GTK_WIDGET(self->summary_label), FALSE, FALSE, 0);

  /* The points, in clicking order. */
  self->store = gtk_list_store_new(N_COLS, G_TYPE_INT, G_TYPE_STRING, G_TYPE_STRING,
                                   G_TYPE_STRING, G_TYPE_STRING, G_TYPE_STRING);
  self->table = GTK_TREE_VIEW(gtk_tree_view_new_with_model(GTK_TREE_MODEL(self->store)));
  g_object_unref(self->store);
  /* Translators: accessible name of a camera's table of control points */
  g_autofree char *table_acc = g_strdup_printf(_("Camera %d control points"),
                                               self->camera_index + 1);
  atk_object_set_name(gtk_widget_get_accessible(GTK_WIDGET(self->table)), table_acc);
  add_column(self, _("Point"), COL_ID, 0.0);
  add_column(self, _("u (px)"), COL_U, 1.0);
  add_column(self, _("v (px)"), COL_V, 1.0);
  add_column(self, _("Residual (px)"), COL_RESIDUAL, 1.0);
  add_column(self, _("State"), COL_STATE, 0.0);
  self->table_changed_id = g_signal_connect(gtk_tree_view_get_selection(self->table), "changed",
                                            G_CALLBACK(on_table_selection), self);
  g_signal_connect(self->table, "key-press-event", G_CALLBACK(on_key), self);
  GtkWidget *sw = gtk_scrolled_window_new(NULL, NULL);
  gtk_scrolled_window_set_policy(GTK_SCROLLED_WINDOW(sw), GTK_POLICY_NEVER,
                                 GTK_POLICY_AUTOMATIC);
  gtk_scrolled_window_set_shadow_type(GTK_SCROLLED_WINDOW(sw), GTK_SHADOW_IN);
  gtk_scrolled_window_set_min_content_height(GTK_SCROLLED_WINDOW(sw), 120);
  gtk_container_add(GTK_CONTAINER(sw), GTK_WIDGET(self->table));

  gtk_box_pack_start(GTK_BOX(row), GTK_WIDGET(self->sketch), FALSE, FALSE, 0);
  gtk_box_pack_start(GTK_BOX(row), info, TRUE, TRUE, 0);
  gtk_box_pack_start(box, row, FALSE, FALSE, 0);
  gtk_box_pack_start(box, sw, FALSE, FALSE, 0);
  gtk_widget_show_all(GTK_WIDGET(self));
}

static void ad_calibration_card_dispose(GObject *object)
{
  AdCalibrationCard *self = AD_CALIBRATION_CARD(object);
  if (self->opening)
    g_cancellable_cancel(self->opening);
  g_clear_object(&self->opening);
  G_OBJECT_CLASS(ad_calibration_card_parent_class)->dispose(object);
}

static void ad_calibration_card_finalize(GObject *object)
{
  AdCalibrationCard *self = AD_CALIBRATION_CARD(object);
  free_cube(self);
  g_free(self->video);
  g_free(self->folder);
  ad_image8_free(self->grey);
  g_array_unref(self->undo);
  g_array_unref(self->overlay_point);
  G_OBJECT_CLASS(ad_calibration_card_parent_class)->finalize(object);
}

static void ad_calibration_card_class_init(AdCalibrationCardClass *klass)
{
  G_OBJECT_CLASS(klass)->dispose = ad_calibration_card_dispose;
  G_OBJECT_CLASS(klass)->finalize = ad_calibration_card_finalize;
  signals[SIG_CHANGED] = g_signal_new("changed", G_TYPE_FROM_CLASS(klass), G_SIGNAL_RUN_LAST, 0,
                                      NULL, NULL, NULL, G_TYPE_NONE, 0);
}

static void ad_calibration_card_init(AdCalibrationCard *self)
{
  self->selected = self->dragging = -1;
  self->grey_frame = -1;
  self->undo = g_array_new(FALSE, FALSE, sizeof(UndoStep));
  self->overlay_point = g_array_new(FALSE, FALSE, sizeof(int));
}

GtkWidget *ad_calibration_card_new(int camera_index)
{
  AdCalibrationCard *self = g_object_new(AD_TYPE_CALIBRATION_CARD, NULL);
  self->camera_index = camera_index;
  build(self);
  refresh(self);
  return GTK_WIDGET(self);
}
