/* ad-video-view.c — one camera's frame with zoom, pan, loupe and overlays
 * (see the header for the coordinate convention and usage). Frames are
 * read in a GTask worker; the draw handler only paints the last frame that
 * arrived and the overlays on top. */
#include "config.h"

#include "ad-video-view.h"

#include <glib/gi18n.h>
#include <math.h>

#define ZOOM_STEP 1.25      /* one wheel notch */
#define MAX_SCALE 40.0      /* screen px per image px */
#define CLICK_SLOP_PX 4.0   /* a press that moves more is a pan, not a click */
#define POINT_RADIUS_PX 5.0 /* overlay symbols, screen px (any zoom) */
#define LOUPE_RADIUS_PX 72.0
#define LOUPE_OFFSET_PX 96.0
#define AHEAD_SLOTS 4       /* converted frames kept for stepping */

typedef struct {
  double u, v; /* image px */
  AdMarkState state;
  char *label;
  gboolean highlight;
} ViewPoint;

typedef struct {
  double *uv; /* n × 2 image px */
  gsize n;
  AdLineStyle style;
} ViewLine;

typedef enum { DRAG_NONE, DRAG_PAN, DRAG_POINT, DRAG_CLICK } DragMode;

struct _AdVideoView {
  GtkDrawingArea parent_instance;
  AdFrameSource *source;
  cairo_surface_t *frame; /* the picture shown, RGB24 full resolution */
  cairo_surface_t *scaled;/* the same at scaled_scale (< 1), made by the worker, or NULL */
  double scaled_scale;
  /* The frames read ahead (the next one after each frame shown), so that
   * stepping forward only draws: index -1 for an empty slot. */
  struct {
    long index;
    cairo_surface_t *full, *scaled;
    double scale;
  } ahead[AHEAD_SLOTS];
  guint ahead_next;       /* slot the next read-ahead fills */
  long shown, wanted;     /* frame indices; -1 none */
  gboolean loading;
  guint generation;       /* bumped when the source changes: late frames are dropped */
  char *error;            /* why the last frame did not come, or NULL */
  double scale, ox, oy;   /* widget = image · scale + o */
  gboolean fitted;        /* follow the widget's size */
  gboolean loupe_on, pointer_in, space_down;
  double px, py;          /* pointer, widget px */
  DragMode drag;
  guint press_button;
  GdkModifierType press_state;
  double press_x, press_y, pan_ox, pan_oy;
  GArray *points; /* ViewPoint */
  GArray *lines;  /* ViewLine */
};

G_DEFINE_FINAL_TYPE(AdVideoView, ad_video_view, GTK_TYPE_DRAWING_AREA)

enum { SIG_CLICKED, SIG_PRESSED, SIG_DRAGGED, SIG_RELEASED, SIG_FRAME_SHOWN, N_SIGNALS };
static guint signals[N_SIGNALS];

/* ---- marks -------------------------------------------------------------- */

void ad_mark_state_rgb(AdMarkState state, double rgb[3])
{
  static const double c[AD_N_MARKS][3] = {
      [AD_MARK_MANUAL] = {0x00 / 255.0, 0x72 / 255.0, 0xB2 / 255.0},    /* blue */
      [AD_MARK_TRACKED] = {0x00 / 255.0, 0x9E / 255.0, 0x73 / 255.0},   /* bluish green */
      [AD_MARK_PREDICTED] = {0.62, 0.62, 0.62},                         /* grey */
      [AD_MARK_UNCERTAIN] = {0xE6 / 255.0, 0x9F / 255.0, 0x00 / 255.0}, /* orange */
      [AD_MARK_OCCLUDED] = {0xD5 / 255.0, 0x5E / 255.0, 0x00 / 255.0},  /* vermilion */
      [AD_MARK_EXCLUDED] = {0.55, 0.55, 0.55},                          /* grey */
  };
  AdMarkState s = state < AD_N_MARKS ? state : AD_MARK_MANUAL;
  for (int k = 0; k < 3; k++)
    rgb[k] = c[s][k];
}

void ad_mark_state_draw(cairo_t *cr, AdMarkState state, double x, double y, double r)
{
  double rgb[3];
  ad_mark_state_rgb(state, rgb);
  cairo_save(cr);
  cairo_new_path(cr);
  switch (state) {
  case AD_MARK_PREDICTED:
    cairo_arc(cr, x, y, r + 1.0, 0, 2 * G_PI);
    cairo_set_line_width(cr, 4.0);
    cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
    cairo_stroke_preserve(cr);
    cairo_set_line_width(cr, 2.0);
    cairo_set_source_rgb(cr, rgb[0] + 0.2, rgb[1] + 0.2, rgb[2] + 0.2);
    cairo_stroke(cr);
    break;
  case AD_MARK_UNCERTAIN:
    cairo_move_to(cr, x, y - 1.3 * r);
    cairo_line_to(cr, x + 1.3 * r, y);
    cairo_line_to(cr, x, y + 1.3 * r);
    cairo_line_to(cr, x - 1.3 * r, y);
    cairo_close_path(cr);
    cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
    cairo_fill_preserve(cr);
    cairo_set_line_width(cr, 1.5);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_stroke(cr);
    break;
  case AD_MARK_OCCLUDED:
  case AD_MARK_EXCLUDED:
    cairo_move_to(cr, x - r, y - r);
    cairo_line_to(cr, x + r, y + r);
    cairo_move_to(cr, x + r, y - r);
    cairo_line_to(cr, x - r, y + r);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_width(cr, 4.5);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_stroke_preserve(cr);
    cairo_set_line_width(cr, 2.5);
    cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
    cairo_stroke(cr);
    break;
  case AD_MARK_MANUAL:
  case AD_MARK_TRACKED:
  default:
    cairo_arc(cr, x, y, r, 0, 2 * G_PI);
    cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
    cairo_fill_preserve(cr);
    cairo_set_line_width(cr, 1.5);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_stroke(cr);
    break;
  }
  cairo_restore(cr);
}

/* ---- coordinates -------------------------------------------------------- */

void ad_video_view_widget_to_image(AdVideoView *self, double x, double y, double *u_px,
                                   double *v_px)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self));
  *u_px = (x - self->ox) / self->scale;
  *v_px = (y - self->oy) / self->scale;
}

void ad_video_view_image_to_widget(AdVideoView *self, double u_px, double v_px, double *x,
                                   double *y)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self));
  *x = self->ox + u_px * self->scale;
  *y = self->oy + v_px * self->scale;
}

static double fit_scale(AdVideoView *self)
{
  if (!self->source)
    return 1.0;
  double w = gtk_widget_get_allocated_width(GTK_WIDGET(self));
  double h = gtk_widget_get_allocated_height(GTK_WIDGET(self));
  double s = MIN(w / ad_frame_source_get_width(self->source),
                 h / ad_frame_source_get_height(self->source));
  return s > 0 ? s : 1.0;
}

void ad_video_view_fit(AdVideoView *self)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self));
  self->fitted = TRUE;
  self->scale = fit_scale(self);
  if (self->source) {
    self->ox = (gtk_widget_get_allocated_width(GTK_WIDGET(self)) -
                self->scale * ad_frame_source_get_width(self->source)) / 2.0;
    self->oy = (gtk_widget_get_allocated_height(GTK_WIDGET(self)) -
                self->scale * ad_frame_source_get_height(self->source)) / 2.0;
  }
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

double ad_video_view_get_scale(AdVideoView *self)
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), 1.0);
  return self->scale;
}

void ad_video_view_zoom_at(AdVideoView *self, double factor, double u_px, double v_px)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self) && factor > 0);
  double x, y;
  ad_video_view_image_to_widget(self, u_px, v_px, &x, &y);
  double s = CLAMP(self->scale * factor, 0.5 * fit_scale(self), MAX_SCALE);
  self->scale = s;
  self->ox = x - u_px * s;
  self->oy = y - v_px * s;
  self->fitted = FALSE;
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

/* ---- frames ------------------------------------------------------------- */

typedef struct {
  AdFrameSource *source;
  long index;
  guint generation;
  double scale;            /* the view's scale when asked: < 1 also makes a scaled copy */
  gboolean ahead;          /* read ahead: kept, not shown */
  cairo_surface_t *scaled; /* out: that copy, or NULL */
} LoadJob;

static void load_job_free(gpointer p)
{
  LoadJob *j = p;
  ad_frame_source_unref(j->source);
  if (j->scaled)
    cairo_surface_destroy(j->scaled);
  g_free(j);
}

/* The frame reduced to the view's scale, so that the first draw of a new
 * frame copies the pixels on the screen without scaling 2 million of them
 * on the main thread (DESIGN §6: a frame step ≤ 16 ms at 1080p). */
static cairo_surface_t *scale_down(cairo_surface_t *full, double scale)
{
  int w = (int)ceil(cairo_image_surface_get_width(full) * scale);
  int h = (int)ceil(cairo_image_surface_get_height(full) * scale);
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, MAX(w, 1), MAX(h, 1));
  cairo_t *cr = cairo_create(s);
  cairo_scale(cr, scale, scale);
  cairo_set_source_surface(cr, full, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_BILINEAR);
  cairo_paint(cr);
  cairo_destroy(cr);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    return NULL;
  }
  return s;
}

static void load_thread(GTask *task, gpointer object, gpointer data, GCancellable *cancel)
{
  LoadJob *j = data;
  int w = ad_frame_source_get_width(j->source), h = ad_frame_source_get_height(j->source);
  cairo_surface_t *s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    g_task_return_new_error(task, G_IO_ERROR, G_IO_ERROR_FAILED, "%s",
                            _("out of memory for the frame"));
    return;
  }
  cairo_surface_flush(s);
  GError *error = NULL;
  if (!ad_frame_source_read(j->source, j->index, cairo_image_surface_get_data(s),
                            cairo_image_surface_get_stride(s), &error)) {
    cairo_surface_destroy(s);
    g_task_return_error(task, error);
    return;
  }
  cairo_surface_mark_dirty(s);
  if (j->scale < 1.0)
    j->scaled = scale_down(s, j->scale);
  g_task_return_pointer(task, s, (GDestroyNotify)cairo_surface_destroy);
}

static void start_load(AdVideoView *self);
static void on_loaded(GObject *object, GAsyncResult *result, gpointer user_data);

static void clear_ahead(AdVideoView *self)
{
  for (int k = 0; k < AHEAD_SLOTS; k++) {
    self->ahead[k].index = -1;
    g_clear_pointer(&self->ahead[k].full, cairo_surface_destroy);
    g_clear_pointer(&self->ahead[k].scaled, cairo_surface_destroy);
  }
}

/* Shows `full` (and its copy at `scale`) as frame `index`; takes both. */
static void show_frame(AdVideoView *self, long index, cairo_surface_t *full,
                       cairo_surface_t *scaled, double scale)
{
  if (self->frame)
    cairo_surface_destroy(self->frame);
  self->frame = full;
  g_clear_pointer(&self->scaled, cairo_surface_destroy);
  self->scaled = scaled;
  self->scaled_scale = scale;
  self->shown = index;
  g_clear_pointer(&self->error, g_free);
  gtk_widget_queue_draw(GTK_WIDGET(self));
  g_signal_emit(self, signals[SIG_FRAME_SHOWN], 0, (gint64)index);
}


static void run_load(AdVideoView *self, long index, gboolean ahead)
{
  LoadJob *j = g_new0(LoadJob, 1);
  j->source = ad_frame_source_ref(self->source);
  j->index = index;
  j->generation = self->generation;
  j->scale = self->scale;
  j->ahead = ahead;
  GTask *task = g_task_new(self, NULL, on_loaded, NULL);
  g_task_set_task_data(task, j, load_job_free);
  self->loading = TRUE;
  g_task_run_in_thread(task, load_thread);
  g_object_unref(task);
}

/* After a frame is shown: read the next one ahead if it is not kept. */
static void read_ahead(AdVideoView *self)
{
  long next = self->shown + 1;
  if (self->loading || !self->source || self->shown < 0 ||
      next >= ad_frame_source_get_n_frames(self->source))
    return;
  for (int k = 0; k < AHEAD_SLOTS; k++)
    if (self->ahead[k].index == next)
      return;
  run_load(self, next, TRUE);
}

static void on_loaded(GObject *object, GAsyncResult *result, gpointer user_data)
{
  AdVideoView *self = AD_VIDEO_VIEW(object);
  LoadJob *j = g_task_get_task_data(G_TASK(result));
  GError *error = NULL;
  cairo_surface_t *s = g_task_propagate_pointer(G_TASK(result), &error);
  if (j->generation != self->generation) {
    /* A frame of the previous source: the current one's load runs on. */
    if (s)
      cairo_surface_destroy(s);
    g_clear_error(&error);
    return;
  }
  self->loading = FALSE;
  if (j->ahead) {
    if (s) {
      guint k = self->ahead_next++ % AHEAD_SLOTS;
      g_clear_pointer(&self->ahead[k].full, cairo_surface_destroy);
      g_clear_pointer(&self->ahead[k].scaled, cairo_surface_destroy);
      self->ahead[k].index = j->index;
      self->ahead[k].full = s;
      self->ahead[k].scaled = g_steal_pointer(&j->scaled);
      self->ahead[k].scale = j->scale;
    }
    g_clear_error(&error);
    if (self->wanted != self->shown)
      start_load(self);
    else
      read_ahead(self);
    return;
  }
  if (s) {
    show_frame(self, j->index, s, g_steal_pointer(&j->scaled), j->scale);
  } else {
    g_free(self->error);
    self->error = g_strdup(error->message);
    self->shown = -1;
    g_clear_error(&error);
    gtk_widget_queue_draw(GTK_WIDGET(self));
  }
  if (self->source && self->wanted != self->shown && self->wanted != j->index)
    start_load(self);
  else
    read_ahead(self);
}

static void start_load(AdVideoView *self)
{
  if (self->loading || !self->source || self->wanted < 0)
    return;
  for (int k = 0; k < AHEAD_SLOTS; k++)
    if (self->ahead[k].index == self->wanted && self->ahead[k].full) {
      /* Read ahead: shown at once. */
      gboolean same = self->ahead[k].scaled && self->ahead[k].scale == self->scale;
      show_frame(self, self->wanted, cairo_surface_reference(self->ahead[k].full),
                 same ? cairo_surface_reference(self->ahead[k].scaled) : NULL,
                 same ? self->ahead[k].scale : 0.0);
      read_ahead(self);
      return;
    }
  run_load(self, self->wanted, FALSE);
}

void ad_video_view_set_source(AdVideoView *self, AdFrameSource *source)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self));
  if (source)
    ad_frame_source_ref(source);
  ad_frame_source_unref(self->source);
  self->source = source;
  self->generation++;
  self->loading = FALSE; /* a running load belongs to the old generation */
  clear_ahead(self);
  g_clear_pointer(&self->frame, cairo_surface_destroy);
  g_clear_pointer(&self->scaled, cairo_surface_destroy);
  g_clear_pointer(&self->error, g_free);
  self->shown = -1;
  self->wanted = source ? 0 : -1;
  ad_video_view_fit(self);
  start_load(self);
}

AdFrameSource *ad_video_view_get_source(AdVideoView *self)
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), NULL);
  return self->source;
}

void ad_video_view_set_frame(AdVideoView *self, long index)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self));
  if (!self->source)
    return;
  self->wanted = CLAMP(index, 0, ad_frame_source_get_n_frames(self->source) - 1);
  if (self->wanted != self->shown)
    start_load(self);
}

long ad_video_view_get_frame(AdVideoView *self)
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), -1);
  return self->wanted;
}

long ad_video_view_get_shown_frame(AdVideoView *self)
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), -1);
  return self->shown;
}

cairo_surface_t *ad_video_view_get_frame_surface(AdVideoView *self)
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), NULL);
  return self->frame;
}

void ad_video_view_set_loupe(AdVideoView *self, gboolean on)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self));
  self->loupe_on = on;
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

/* ---- overlays ----------------------------------------------------------- */

static void point_clear(gpointer p)
{
  g_free(((ViewPoint *)p)->label);
}

static void line_clear(gpointer p)
{
  g_free(((ViewLine *)p)->uv);
}

void ad_video_view_clear_overlays(AdVideoView *self)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self));
  g_array_set_size(self->points, 0);
  g_array_set_size(self->lines, 0);
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

guint ad_video_view_add_point(AdVideoView *self, double u_px, double v_px, AdMarkState state,
                              const char *label, gboolean highlight)
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), 0);
  ViewPoint p = {u_px, v_px, state, g_strdup(label), highlight};
  g_array_append_val(self->points, p);
  gtk_widget_queue_draw(GTK_WIDGET(self));
  return self->points->len - 1;
}

void ad_video_view_add_polyline(AdVideoView *self, const double *uv, gsize n, AdLineStyle style)
{
  g_return_if_fail(AD_IS_VIDEO_VIEW(self) && (uv || n == 0));
  if (n < 2)
    return;
  ViewLine l = {g_memdup2(uv, n * 2 * sizeof *uv), n, style};
  g_array_append_val(self->lines, l);
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

int ad_video_view_find_point(AdVideoView *self, double u_px, double v_px, double radius)
{
  g_return_val_if_fail(AD_IS_VIDEO_VIEW(self), -1);
  int best = -1;
  double best_d = radius;
  for (guint i = 0; i < self->points->len; i++) {
    const ViewPoint *p = &g_array_index(self->points, ViewPoint, i);
    if (p->state == AD_MARK_PREDICTED)
      continue;
    double d = hypot(p->u - u_px, p->v - v_px) * self->scale;
    if (d <= best_d) {
      best_d = d;
      best = (int)i;
    }
  }
  return best;
}

/* ---- drawing ------------------------------------------------------------ */

static void draw_label(AdVideoView *self, cairo_t *cr, double x, double y, const char *text)
{
  PangoLayout *layout = gtk_widget_create_pango_layout(GTK_WIDGET(self), text);
  PangoFontDescription *fd = pango_font_description_from_string("Sans Bold 9");
  pango_layout_set_font_description(layout, fd);
  pango_font_description_free(fd);
  cairo_move_to(cr, x, y);
  pango_cairo_layout_path(cr, layout);
  cairo_set_line_width(cr, 3.0);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_source_rgba(cr, 0, 0, 0, 0.75);
  cairo_stroke_preserve(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_fill(cr);
  g_object_unref(layout);
}

/* The frame and the overlays with the transform (scale, ox, oy). */
static void draw_scene(AdVideoView *self, cairo_t *cr, double scale, double ox, double oy,
                       gboolean labels)
{
  if (self->scaled && scale == self->scale && scale == self->scaled_scale) {
    /* The worker's copy at this very scale: a plain copy. */
    cairo_save(cr);
    cairo_set_source_surface(cr, self->scaled, round(ox), round(oy));
    cairo_paint(cr);
    cairo_restore(cr);
  } else if (self->frame) {
    cairo_save(cr);
    cairo_translate(cr, ox, oy);
    cairo_scale(cr, scale, scale);
    cairo_set_source_surface(cr, self->frame, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr),
                             scale >= 2.0 ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_BILINEAR);
    cairo_rectangle(cr, 0, 0, cairo_image_surface_get_width(self->frame),
                    cairo_image_surface_get_height(self->frame));
    cairo_fill(cr);
    cairo_restore(cr);
  }
  for (guint i = 0; i < self->lines->len; i++) {
    const ViewLine *l = &g_array_index(self->lines, ViewLine, i);
    cairo_save(cr);
    cairo_new_path(cr);
    for (gsize k = 0; k < l->n; k++)
      cairo_line_to(cr, ox + l->uv[2 * k] * scale, oy + l->uv[2 * k + 1] * scale);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_width(cr, 3.5);
    cairo_set_source_rgba(cr, 0, 0, 0, 0.5);
    cairo_stroke_preserve(cr);
    cairo_set_line_width(cr, 1.5);
    if (l->style == AD_LINE_EPIPOLAR) {
      static const double dash[] = {6.0, 4.0};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_set_source_rgb(cr, 0x56 / 255.0, 0xB4 / 255.0, 0xE9 / 255.0);
    } else if (l->style == AD_LINE_GUIDE) {
      cairo_set_source_rgb(cr, 0xF0 / 255.0, 0xE4 / 255.0, 0x42 / 255.0);
    } else {
      cairo_set_source_rgb(cr, 0x00 / 255.0, 0x72 / 255.0, 0xB2 / 255.0);
    }
    cairo_stroke(cr);
    cairo_restore(cr);
  }
  for (guint i = 0; i < self->points->len; i++) {
    const ViewPoint *p = &g_array_index(self->points, ViewPoint, i);
    double x = ox + p->u * scale, y = oy + p->v * scale;
    if (p->highlight) {
      cairo_save(cr);
      cairo_arc(cr, x, y, 2.4 * POINT_RADIUS_PX, 0, 2 * G_PI);
      cairo_set_line_width(cr, 4.5);
      cairo_set_source_rgba(cr, 0, 0, 0, 0.6);
      cairo_stroke_preserve(cr);
      cairo_set_line_width(cr, 2.5);
      cairo_set_source_rgb(cr, 0xF0 / 255.0, 0xE4 / 255.0, 0x42 / 255.0);
      cairo_stroke(cr);
      cairo_restore(cr);
    }
    ad_mark_state_draw(cr, p->state, x, y, POINT_RADIUS_PX);
    if (labels && p->label)
      draw_label(self, cr, x + 1.6 * POINT_RADIUS_PX, y - 3.4 * POINT_RADIUS_PX, p->label);
  }
}

static void draw_loupe(AdVideoView *self, cairo_t *cr, double w, double h)
{
  double u, v;
  ad_video_view_widget_to_image(self, self->px, self->py, &u, &v);
  double cx = self->px + LOUPE_OFFSET_PX, cy = self->py - LOUPE_OFFSET_PX;
  if (cx + LOUPE_RADIUS_PX > w)
    cx = self->px - LOUPE_OFFSET_PX;
  if (cy - LOUPE_RADIUS_PX < 0)
    cy = self->py + LOUPE_OFFSET_PX;
  double s = CLAMP(4.0 * self->scale, 4.0, MAX_SCALE);
  cairo_save(cr);
  cairo_arc(cr, cx, cy, LOUPE_RADIUS_PX, 0, 2 * G_PI);
  cairo_set_source_rgba(cr, 0, 0, 0, 0.35);
  cairo_set_line_width(cr, 6.0);
  cairo_stroke_preserve(cr);
  cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
  cairo_fill_preserve(cr);
  cairo_clip(cr);
  draw_scene(self, cr, s, cx - u * s, cy - v * s, FALSE);
  /* Cross-hair on the pixel under the cursor. */
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
  cairo_move_to(cr, cx - LOUPE_RADIUS_PX, cy);
  cairo_line_to(cr, cx - 6, cy);
  cairo_move_to(cr, cx + 6, cy);
  cairo_line_to(cr, cx + LOUPE_RADIUS_PX, cy);
  cairo_move_to(cr, cx, cy - LOUPE_RADIUS_PX);
  cairo_line_to(cr, cx, cy - 6);
  cairo_move_to(cr, cx, cy + 6);
  cairo_line_to(cr, cx, cy + LOUPE_RADIUS_PX);
  cairo_stroke(cr);
  cairo_reset_clip(cr);
  cairo_arc(cr, cx, cy, LOUPE_RADIUS_PX, 0, 2 * G_PI);
  cairo_set_line_width(cr, 2.0);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_stroke(cr);
  cairo_restore(cr);
}

static gboolean ad_video_view_draw(GtkWidget *widget, cairo_t *cr)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  double w = gtk_widget_get_allocated_width(widget), h = gtk_widget_get_allocated_height(widget);
  cairo_set_source_rgb(cr, 0.17, 0.17, 0.18);
  cairo_paint(cr);
  draw_scene(self, cr, self->scale, self->ox, self->oy, TRUE);
  const char *msg = self->error ? self->error
                    : !self->source ? _("No video")
                    : !self->frame  ? _("Reading the frame…")
                                    : NULL;
  if (msg) {
    PangoLayout *layout = gtk_widget_create_pango_layout(widget, msg);
    pango_layout_set_width(layout, (int)(w * 0.8) * PANGO_SCALE);
    pango_layout_set_alignment(layout, PANGO_ALIGN_CENTER);
    int lw, lh;
    pango_layout_get_pixel_size(layout, &lw, &lh);
    cairo_move_to(cr, (w - lw) / 2.0, (h - lh) / 2.0);
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    pango_cairo_show_layout(cr, layout);
    g_object_unref(layout);
  }
  if (self->loupe_on && self->pointer_in && self->frame && self->drag != DRAG_PAN)
    draw_loupe(self, cr, w, h);
  return FALSE;
}

/* ---- input -------------------------------------------------------------- */

static gboolean ad_video_view_scroll(GtkWidget *widget, GdkEventScroll *e)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  double factor = 1.0;
  if (e->direction == GDK_SCROLL_UP)
    factor = ZOOM_STEP;
  else if (e->direction == GDK_SCROLL_DOWN)
    factor = 1.0 / ZOOM_STEP;
  else if (e->direction == GDK_SCROLL_SMOOTH)
    factor = pow(ZOOM_STEP, -e->delta_y);
  if (factor == 1.0 || !self->source)
    return FALSE;
  double u, v;
  ad_video_view_widget_to_image(self, e->x, e->y, &u, &v);
  ad_video_view_zoom_at(self, factor, u, v);
  return TRUE;
}

static gboolean ad_video_view_button_press(GtkWidget *widget, GdkEventButton *e)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  if (e->type != GDK_BUTTON_PRESS)
    return FALSE;
  gtk_widget_grab_focus(widget);
  self->press_x = e->x;
  self->press_y = e->y;
  self->pan_ox = self->ox;
  self->pan_oy = self->oy;
  self->press_button = e->button;
  self->press_state = e->state & gtk_accelerator_get_default_mod_mask();
  if (e->button == GDK_BUTTON_MIDDLE || (e->button == GDK_BUTTON_PRIMARY && self->space_down)) {
    self->drag = DRAG_PAN;
    gtk_widget_queue_draw(widget);
    return TRUE;
  }
  if (e->button != GDK_BUTTON_PRIMARY && e->button != GDK_BUTTON_SECONDARY)
    return FALSE;
  double u, v;
  ad_video_view_widget_to_image(self, e->x, e->y, &u, &v);
  gboolean taken = FALSE;
  if (e->button == GDK_BUTTON_PRIMARY)
    g_signal_emit(self, signals[SIG_PRESSED], 0, u, v, e->button, self->press_state, &taken);
  self->drag = taken ? DRAG_POINT : DRAG_CLICK;
  return TRUE;
}

static gboolean ad_video_view_motion(GtkWidget *widget, GdkEventMotion *e)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  self->px = e->x;
  self->py = e->y;
  self->pointer_in = TRUE;
  if (self->drag == DRAG_CLICK &&
      hypot(e->x - self->press_x, e->y - self->press_y) > CLICK_SLOP_PX)
    self->drag = DRAG_PAN; /* dragging the picture moves it */
  if (self->drag == DRAG_PAN) {
    self->ox = self->pan_ox + e->x - self->press_x;
    self->oy = self->pan_oy + e->y - self->press_y;
    self->fitted = FALSE;
  } else if (self->drag == DRAG_POINT) {
    double u, v;
    ad_video_view_widget_to_image(self, e->x, e->y, &u, &v);
    g_signal_emit(self, signals[SIG_DRAGGED], 0, u, v);
  }
  gtk_widget_queue_draw(widget);
  return FALSE;
}

static gboolean ad_video_view_button_release(GtkWidget *widget, GdkEventButton *e)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  if (e->button != self->press_button)
    return FALSE;
  double u, v;
  ad_video_view_widget_to_image(self, e->x, e->y, &u, &v);
  DragMode was = self->drag;
  self->drag = DRAG_NONE;
  if (was == DRAG_POINT)
    g_signal_emit(self, signals[SIG_RELEASED], 0, u, v);
  else if (was == DRAG_CLICK && self->source)
    g_signal_emit(self, signals[SIG_CLICKED], 0, u, v, e->button, self->press_state);
  gtk_widget_queue_draw(widget);
  return was != DRAG_NONE;
}

static gboolean ad_video_view_crossing(GtkWidget *widget, GdkEventCrossing *e)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  self->pointer_in = e->type == GDK_ENTER_NOTIFY;
  self->px = e->x;
  self->py = e->y;
  gtk_widget_queue_draw(widget);
  return FALSE;
}

static gboolean ad_video_view_key_press(GtkWidget *widget, GdkEventKey *e)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  GdkModifierType mods = e->state & gtk_accelerator_get_default_mod_mask();
  if (e->keyval == GDK_KEY_space && !mods) {
    self->space_down = TRUE;
    return TRUE;
  }
  if (mods == GDK_CONTROL_MASK && (e->keyval == GDK_KEY_0 || e->keyval == GDK_KEY_KP_0)) {
    ad_video_view_fit(self);
    return TRUE;
  }
  if (self->source && (e->keyval == GDK_KEY_plus || e->keyval == GDK_KEY_equal ||
                       e->keyval == GDK_KEY_minus || e->keyval == GDK_KEY_KP_Add ||
                       e->keyval == GDK_KEY_KP_Subtract)) {
    gboolean in = e->keyval == GDK_KEY_plus || e->keyval == GDK_KEY_equal ||
                  e->keyval == GDK_KEY_KP_Add;
    double u, v;
    ad_video_view_widget_to_image(self, gtk_widget_get_allocated_width(widget) / 2.0,
                                  gtk_widget_get_allocated_height(widget) / 2.0, &u, &v);
    ad_video_view_zoom_at(self, in ? ZOOM_STEP : 1.0 / ZOOM_STEP, u, v);
    return TRUE;
  }
  return GTK_WIDGET_CLASS(ad_video_view_parent_class)->key_press_event(widget, e);
}

static gboolean ad_video_view_key_release(GtkWidget *widget, GdkEventKey *e)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  if (e->keyval == GDK_KEY_space) {
    self->space_down = FALSE;
    return TRUE;
  }
  return GTK_WIDGET_CLASS(ad_video_view_parent_class)->key_release_event(widget, e);
}

static void ad_video_view_size_allocate(GtkWidget *widget, GtkAllocation *a)
{
  AdVideoView *self = AD_VIDEO_VIEW(widget);
  GTK_WIDGET_CLASS(ad_video_view_parent_class)->size_allocate(widget, a);
  if (self->fitted)
    ad_video_view_fit(self);
}

static void ad_video_view_dispose(GObject *object)
{
  AdVideoView *self = AD_VIDEO_VIEW(object);
  self->generation++;
  g_clear_pointer(&self->source, ad_frame_source_unref);
  g_clear_pointer(&self->frame, cairo_surface_destroy);
  g_clear_pointer(&self->scaled, cairo_surface_destroy);
  clear_ahead(self);
  G_OBJECT_CLASS(ad_video_view_parent_class)->dispose(object);
}

static void ad_video_view_finalize(GObject *object)
{
  AdVideoView *self = AD_VIDEO_VIEW(object);
  g_free(self->error);
  g_array_unref(self->points);
  g_array_unref(self->lines);
  G_OBJECT_CLASS(ad_video_view_parent_class)->finalize(object);
}

static void ad_video_view_class_init(AdVideoViewClass *klass)
{
  GObjectClass *oc = G_OBJECT_CLASS(klass);
  GtkWidgetClass *wc = GTK_WIDGET_CLASS(klass);
  oc->dispose = ad_video_view_dispose;
  oc->finalize = ad_video_view_finalize;
  wc->draw = ad_video_view_draw;
  wc->scroll_event = ad_video_view_scroll;
  wc->button_press_event = ad_video_view_button_press;
  wc->button_release_event = ad_video_view_button_release;
  wc->motion_notify_event = ad_video_view_motion;
  wc->enter_notify_event = ad_video_view_crossing;
  wc->leave_notify_event = ad_video_view_crossing;
  wc->key_press_event = ad_video_view_key_press;
  wc->key_release_event = ad_video_view_key_release;
  wc->size_allocate = ad_video_view_size_allocate;
  /* (u_px, v_px, button, modifiers): a click that did not drag. */
  signals[SIG_CLICKED] =
      g_signal_new("image-clicked", G_TYPE_FROM_CLASS(klass), G_SIGNAL_RUN_LAST, 0, NULL, NULL,
                   NULL, G_TYPE_NONE, 4, G_TYPE_DOUBLE, G_TYPE_DOUBLE, G_TYPE_UINT,
                   GDK_TYPE_MODIFIER_TYPE);
  /* (u_px, v_px, button, modifiers) → TRUE to drag what is there. */
  signals[SIG_PRESSED] = g_signal_new("image-pressed", G_TYPE_FROM_CLASS(klass),
                                      G_SIGNAL_RUN_LAST, 0, g_signal_accumulator_true_handled,
                                      NULL, NULL, G_TYPE_BOOLEAN, 4, G_TYPE_DOUBLE,
                                      G_TYPE_DOUBLE, G_TYPE_UINT, GDK_TYPE_MODIFIER_TYPE);
  signals[SIG_DRAGGED] = g_signal_new("image-dragged", G_TYPE_FROM_CLASS(klass),
                                      G_SIGNAL_RUN_LAST, 0, NULL, NULL, NULL, G_TYPE_NONE, 2,
                                      G_TYPE_DOUBLE, G_TYPE_DOUBLE);
  signals[SIG_RELEASED] = g_signal_new("image-released", G_TYPE_FROM_CLASS(klass),
                                       G_SIGNAL_RUN_LAST, 0, NULL, NULL, NULL, G_TYPE_NONE, 2,
                                       G_TYPE_DOUBLE, G_TYPE_DOUBLE);
  /* (frame index): the frame asked for is on the screen. */
  signals[SIG_FRAME_SHOWN] = g_signal_new("frame-shown", G_TYPE_FROM_CLASS(klass),
                                          G_SIGNAL_RUN_LAST, 0, NULL, NULL, NULL, G_TYPE_NONE,
                                          1, G_TYPE_INT64);
  gtk_widget_class_set_css_name(wc, "ad-video-view");
}

static void ad_video_view_init(AdVideoView *self)
{
  self->shown = self->wanted = -1;
  for (int k = 0; k < AHEAD_SLOTS; k++)
    self->ahead[k].index = -1;
  self->scale = 1.0;
  self->fitted = TRUE;
  self->loupe_on = TRUE;
  self->points = g_array_new(FALSE, FALSE, sizeof(ViewPoint));
  g_array_set_clear_func(self->points, point_clear);
  self->lines = g_array_new(FALSE, FALSE, sizeof(ViewLine));
  g_array_set_clear_func(self->lines, line_clear);
  gtk_widget_set_can_focus(GTK_WIDGET(self), TRUE);
  gtk_widget_add_events(GTK_WIDGET(self), GDK_BUTTON_PRESS_MASK | GDK_BUTTON_RELEASE_MASK |
                                              GDK_POINTER_MOTION_MASK | GDK_SCROLL_MASK |
                                              GDK_ENTER_NOTIFY_MASK | GDK_LEAVE_NOTIFY_MASK |
                                              GDK_KEY_PRESS_MASK | GDK_KEY_RELEASE_MASK);
  gtk_widget_set_size_request(GTK_WIDGET(self), 160, 120);
}

GtkWidget *ad_video_view_new(void)
{
  return g_object_new(AD_TYPE_VIDEO_VIEW, NULL);
}
