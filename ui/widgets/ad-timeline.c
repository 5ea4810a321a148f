/* ad-timeline.c — the digitiser's per-marker state strips (see the
 * header). Drawn with cairo from one state byte per marker and frame. */
#include "config.h"

#include "ad-timeline.h"

#include <math.h>
#include <string.h>

#define LABEL_W 44.0   /* px, the marker labels' column */
#define STRIP_H 14.0   /* px, one marker's strip at most */
#define STRIP_MIN_H 8.0 /* px, one marker's strip at least (a short window's, look21) */
#define PAD 4.0        /* px, around the strips */
#define SYMBOL_MIN_W 7.0 /* px per frame from which each frame gets its symbol */

struct _AdTimeline {
  GtkDrawingArea parent_instance;
  int n_markers, n_frames;
  char **labels;  /* n_markers + 1, NULL-terminated */
  gint8 *state;   /* n_markers × n_frames: AdMarkState or -1 */
  int frame, marker;
  gboolean dragging;
  int budget_h;   /* px the strips may take in all (ad_timeline_set_height_budget); 0: none */
  gboolean resize_queued;
};

G_DEFINE_FINAL_TYPE(AdTimeline, ad_timeline, GTK_TYPE_DRAWING_AREA)

enum { SIG_FRAME_ACTIVATED, N_SIGNALS };
static guint signals[N_SIGNALS];

GtkWidget *ad_timeline_new(void)
{
  return g_object_new(AD_TYPE_TIMELINE, NULL);
}

/* One strip's height in the timeline's allocation: the strips share it,
 * between STRIP_MIN_H and STRIP_H. */
static double strip_h(AdTimeline *self)
{
  if (self->n_markers <= 0)
    return STRIP_H;
  double h = (gtk_widget_get_allocated_height(GTK_WIDGET(self)) - 2 * PAD) / self->n_markers;
  return CLAMP(floor(h), STRIP_MIN_H, STRIP_H);
}

static double strips_w(AdTimeline *self)
{
  return MAX(1.0, gtk_widget_get_allocated_width(GTK_WIDGET(self)) - LABEL_W - 2 * PAD);
}

double ad_timeline_frame_to_x(AdTimeline *self, int frame)
{
  double fw = strips_w(self) / MAX(1, self->n_frames);
  return PAD + LABEL_W + (frame + 0.5) * fw;
}

int ad_timeline_x_to_frame(AdTimeline *self, double x)
{
  double fw = strips_w(self) / MAX(1, self->n_frames);
  int f = (int)floor((x - PAD - LABEL_W) / fw);
  return CLAMP(f, 0, MAX(0, self->n_frames - 1));
}

void ad_timeline_set_markers(AdTimeline *self, int n_markers, const char *const *labels,
                             int n_frames)
{
  g_return_if_fail(AD_IS_TIMELINE(self) && n_markers >= 0 && n_frames >= 0);
  g_strfreev(self->labels);
  self->labels = g_new0(char *, (gsize)n_markers + 1);
  for (int k = 0; k < n_markers; k++)
    self->labels[k] = g_strdup(labels ? labels[k] : "");
  g_free(self->state);
  self->n_markers = n_markers;
  self->n_frames = n_frames;
  self->state = g_new(gint8, (gsize)MAX(1, n_markers * n_frames));
  memset(self->state, -1, (gsize)MAX(1, n_markers * n_frames));
  gtk_widget_queue_resize(GTK_WIDGET(self));
  gtk_widget_queue_draw(GTK_WIDGET(self));
}

static gboolean resize_later(gpointer data)
{
  AdTimeline *self = data;
  self->resize_queued = FALSE;
  gtk_widget_queue_resize(GTK_WIDGET(self));
  return G_SOURCE_REMOVE;
}

/* (Called from a size allocation, where a resize queued at once is lost:
 * the resize waits for the main loop.) */
void ad_timeline_set_height_budget(AdTimeline *self, int height_px)
{
  g_return_if_fail(AD_IS_TIMELINE(self));
  if (self->budget_h != height_px) {
    self->budget_h = height_px;
    if (!self->resize_queued) {
      self->resize_queued = TRUE;
      g_idle_add_full(G_PRIORITY_HIGH_IDLE, resize_later, g_object_ref(self), g_object_unref);
    }
  }
}

/* Minimum: every strip STRIP_MIN_H; natural: STRIP_H each, or what the
 * budget gives each (at least STRIP_MIN_H). */
static void ad_timeline_get_preferred_height(GtkWidget *w, int *min, int *nat)
{
  AdTimeline *self = AD_TIMELINE(w);
  int n = self->n_markers;
  double each = STRIP_H;
  if (self->budget_h > 0 && n > 0)
    each = CLAMP(floor((self->budget_h - 2 * PAD) / n), STRIP_MIN_H, STRIP_H);
  *min = (int)(2 * PAD + n * STRIP_MIN_H);
  *nat = (int)(2 * PAD + n * each);
}

static void ad_timeline_get_preferred_width(GtkWidget *w, int *min, int *nat)
{
  (void)w;
  *min = *nat = 200;
}

void ad_timeline_set_state(AdTimeline *self, int marker, int frame, int state)
{
  g_return_if_fail(AD_IS_TIMELINE(self));
  if (marker < 0 || marker >= self->n_markers || frame < 0 || frame >= self->n_frames)
    return;
  gint8 s = (gint8)(state >= 0 && state < AD_N_MARKS ? state : -1);
  gint8 *p = &self->state[marker * self->n_frames + frame];
  if (*p != s) {
    *p = s;
    gtk_widget_queue_draw(GTK_WIDGET(self));
  }
}

int ad_timeline_get_state(AdTimeline *self, int marker, int frame)
{
  if (marker < 0 || marker >= self->n_markers || frame < 0 || frame >= self->n_frames)
    return -1;
  return self->state[marker * self->n_frames + frame];
}

/* The cursor's column at the current frame: a step draws again only the
 * old and the new cursor's columns, not every strip. */
static void queue_cursor(AdTimeline *self)
{
  if (self->n_frames <= 0)
    return;
  int x = (int)floor(ad_timeline_frame_to_x(self, self->frame));
  gtk_widget_queue_draw_area(GTK_WIDGET(self), x - 3, 0, 7,
                             gtk_widget_get_allocated_height(GTK_WIDGET(self)));
}

void ad_timeline_set_frame(AdTimeline *self, int frame)
{
  if (self->frame != frame) {
    queue_cursor(self);
    self->frame = frame;
    queue_cursor(self);
  }
}

void ad_timeline_set_current_marker(AdTimeline *self, int marker)
{
  if (self->marker != marker) {
    self->marker = marker;
    gtk_widget_queue_draw(GTK_WIDGET(self));
  }
}

/* A run of frames [x0, x1) of one state on the strip centred at yc. */
static void draw_run(cairo_t *cr, int state, double x0, double x1, double yc, double sh)
{
  double rgb[3];
  ad_mark_state_rgb((AdMarkState)state, rgb);
  double h = sh - 4.0;
  cairo_set_source_rgb(cr, rgb[0], rgb[1], rgb[2]);
  switch (state) {
  case AD_MARK_MANUAL:
    cairo_rectangle(cr, x0, yc - h / 2, x1 - x0, h);
    cairo_fill(cr);
    break;
  case AD_MARK_TRACKED:
    cairo_rectangle(cr, x0, yc - h / 4, x1 - x0, h / 2);
    cairo_fill(cr);
    break;
  case AD_MARK_PREDICTED:
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, x0 + 0.5, yc - h / 2 + 0.5, MAX(1.0, x1 - x0 - 1.0), h - 1.0);
    cairo_stroke(cr);
    break;
  default: { /* uncertain, occluded: symbols every few px along the run */
    double step = 7.0, r = MIN(2.6, h / 2.0);
    int n = MAX(1, (int)floor((x1 - x0) / step));
    double gap = (x1 - x0) / n;
    for (int i = 0; i < n; i++)
      ad_mark_state_draw(cr, (AdMarkState)state, x0 + (i + 0.5) * gap, yc, r);
    break;
  }
  }
}

static gboolean ad_timeline_draw(GtkWidget *w, cairo_t *cr)
{
  AdTimeline *self = AD_TIMELINE(w);
  GtkStyleContext *ctx = gtk_widget_get_style_context(w);
  double width = gtk_widget_get_allocated_width(w), height = gtk_widget_get_allocated_height(w);
  gtk_render_background(ctx, cr, 0, 0, width, height);
  GdkRGBA fg;
  gtk_style_context_get_color(ctx, gtk_style_context_get_state(ctx), &fg);
  double fw = strips_w(self) / MAX(1, self->n_frames), sh = strip_h(self);
  PangoLayout *layout = gtk_widget_create_pango_layout(w, NULL);
  PangoFontDescription *font = pango_font_description_from_string(sh >= 12.0 ? "Sans 8" : "Sans 7");
  pango_layout_set_font_description(layout, font);
  pango_font_description_free(font);
  for (int k = 0; k < self->n_markers; k++) {
    double y0 = PAD + k * sh, yc = y0 + sh / 2;
    if (k == self->marker) {
      cairo_set_source_rgba(cr, 0x56 / 255.0, 0xB4 / 255.0, 0xE9 / 255.0, 0.25);
      cairo_rectangle(cr, 0, y0, width, sh);
      cairo_fill(cr);
    } else if (k % 2) {
      cairo_set_source_rgba(cr, fg.red, fg.green, fg.blue, 0.04);
      cairo_rectangle(cr, PAD + LABEL_W, y0, strips_w(self), sh);
      cairo_fill(cr);
    }
    pango_layout_set_text(layout, self->labels[k], -1);
    int tw, th;
    pango_layout_get_pixel_size(layout, &tw, &th);
    gdk_cairo_set_source_rgba(cr, &fg);
    cairo_move_to(cr, PAD, yc - th / 2.0);
    pango_cairo_show_layout(cr, layout);
    const gint8 *row = &self->state[k * self->n_frames];
    for (int f = 0; f < self->n_frames;) {
      int g = f + 1;
      while (g < self->n_frames && row[g] == row[f])
        g++;
      if (row[f] >= 0) {
        double x0 = PAD + LABEL_W + f * fw, x1 = PAD + LABEL_W + g * fw;
        if (fw >= SYMBOL_MIN_W)
          for (int i = f; i < g; i++)
            ad_mark_state_draw(cr, (AdMarkState)row[f], PAD + LABEL_W + (i + 0.5) * fw, yc,
                               MIN(fw, sh) * 0.3);
        else
          draw_run(cr, row[f], x0, x1, yc, sh);
      }
      f = g;
    }
  }
  g_object_unref(layout);
  if (self->n_frames > 0) {
    double x = ad_timeline_frame_to_x(self, self->frame);
    cairo_set_source_rgb(cr, 0.9, 0.1, 0.1);
    cairo_set_line_width(cr, 1.5);
    cairo_move_to(cr, x, 0);
    cairo_line_to(cr, x, height);
    cairo_stroke(cr);
  }
  return FALSE;
}

static void activate_at(AdTimeline *self, double x, double y)
{
  if (self->n_frames <= 0)
    return;
  int f = ad_timeline_x_to_frame(self, x);
  int k = (int)floor((y - PAD) / strip_h(self));
  if (k < 0 || k >= self->n_markers)
    k = -1;
  g_signal_emit(self, signals[SIG_FRAME_ACTIVATED], 0, f, k);
}

static gboolean ad_timeline_button_press(GtkWidget *w, GdkEventButton *ev)
{
  AdTimeline *self = AD_TIMELINE(w);
  if (ev->button != GDK_BUTTON_PRIMARY || ev->type != GDK_BUTTON_PRESS)
    return FALSE;
  self->dragging = TRUE;
  gtk_widget_grab_focus(w);
  activate_at(self, ev->x, ev->y);
  return TRUE;
}

static gboolean ad_timeline_motion(GtkWidget *w, GdkEventMotion *ev)
{
  AdTimeline *self = AD_TIMELINE(w);
  if (self->dragging)
    activate_at(self, ev->x, -1.0); /* dragging moves the frame only */
  return self->dragging;
}

static gboolean ad_timeline_button_release(GtkWidget *w, GdkEventButton *ev)
{
  (void)ev;
  AD_TIMELINE(w)->dragging = FALSE;
  return FALSE;
}

static void ad_timeline_finalize(GObject *o)
{
  AdTimeline *self = AD_TIMELINE(o);
  g_strfreev(self->labels);
  g_free(self->state);
  G_OBJECT_CLASS(ad_timeline_parent_class)->finalize(o);
}

static void ad_timeline_class_init(AdTimelineClass *klass)
{
  GObjectClass *oc = G_OBJECT_CLASS(klass);
  GtkWidgetClass *wc = GTK_WIDGET_CLASS(klass);
  oc->finalize = ad_timeline_finalize;
  wc->draw = ad_timeline_draw;
  wc->get_preferred_height = ad_timeline_get_preferred_height;
  wc->get_preferred_width = ad_timeline_get_preferred_width;
  wc->button_press_event = ad_timeline_button_press;
  wc->motion_notify_event = ad_timeline_motion;
  wc->button_release_event = ad_timeline_button_release;
  signals[SIG_FRAME_ACTIVATED] =
      g_signal_new("frame-activated", G_TYPE_FROM_CLASS(klass), G_SIGNAL_RUN_LAST, 0, NULL, NULL,
                   NULL, G_TYPE_NONE, 2, G_TYPE_INT, G_TYPE_INT);
  gtk_widget_class_set_css_name(wc, "timeline");
}

static void ad_timeline_init(AdTimeline *self)
{
  self->labels = g_new0(char *, 1);
  self->state = g_new(gint8, 1);
  gtk_widget_add_events(GTK_WIDGET(self), GDK_BUTTON_PRESS_MASK | GDK_BUTTON_RELEASE_MASK |
                                              GDK_BUTTON1_MOTION_MASK);
  gtk_widget_set_hexpand(GTK_WIDGET(self), TRUE);
  gtk_widget_set_can_focus(GTK_WIDGET(self), FALSE);
}
