/* ad-video-view.h — one camera's video frame, to look at and click on.
 *
 * The reusable view of the calibration assistant and the digitiser
 * (UI.md Calibration, Digitiser): shows frame N of an AdFrameSource,
 * zooms with the scroll wheel around the cursor, pans with the middle
 * button or Space + drag, fits the frame to the view (F or
 * ad_video_view_fit), shows a magnifier loupe near the cursor, and draws
 * overlays: points with a state (shape and Okabe–Ito colour), a hollow
 * ring for a predicted position, polylines (epipolar lines), labels, a
 * highlight.
 *
 * Coordinates: everything the view takes and gives is in FULL-RESOLUTION
 * image pixels of the source — origin at the top-left corner, u right,
 * v down, pixel column i covers u ∈ [i, i + 1), so u = 0.5 is the centre of
 * the first column (core/image.h, dlt.h, track.h) — whatever the zoom.
 *
 * Frames are decoded off the main thread: ad_video_view_set_frame()
 * returns at once; the frame is read in a worker (through media's cache
 * for a video) and shown when it arrives ("frame-shown" is emitted then).
 * Asking for frames faster than they decode skips to the newest one.
 *
 * Usage (a digitiser view):
 *
 *   GtkWidget *view = ad_video_view_new();
 *   ad_video_view_set_source(AD_VIDEO_VIEW(view), source);  // ad-frame-source.h
 *   ad_video_view_set_frame(AD_VIDEO_VIEW(view), 120);
 *   g_signal_connect(view, "image-clicked", G_CALLBACK(on_click), self);
 *     // void on_click(AdVideoView *v, double u_px, double v_px, guint button,
 *     //               GdkModifierType state, gpointer self)
 *   ad_video_view_clear_overlays(AD_VIDEO_VIEW(view));
 *   ad_video_view_add_point(AD_VIDEO_VIEW(view), u, v, AD_MARK_MANUAL, "UA1", TRUE);
 *   ad_video_view_add_point(AD_VIDEO_VIEW(view), pu, pv, AD_MARK_PREDICTED, NULL, FALSE);
 *   ad_video_view_add_polyline(AD_VIDEO_VIEW(view), uv, n, AD_LINE_EPIPOLAR);
 *
 * Dragging a placed point: connect "image-pressed" (return TRUE when the
 * press took a point, found with ad_video_view_find_point); the view then
 * emits "image-dragged" while the button moves and "image-released" at the
 * end, instead of "image-clicked".
 *
 * Main thread only (GTK).
 */
#ifndef AD_VIDEO_VIEW_H
#define AD_VIDEO_VIEW_H

#include "ad-frame-source.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

/* A point's state: its shape and colour (UI.md, Okabe–Ito, never colour
 * alone). */
typedef enum {
  AD_MARK_MANUAL = 0, /* ● blue: placed by a click */
  AD_MARK_TRACKED,    /* ● green: found by the tracker */
  AD_MARK_PREDICTED,  /* ○ grey hollow ring: where it is expected */
  AD_MARK_UNCERTAIN,  /* ◆ orange: to review */
  AD_MARK_OCCLUDED,   /* ✕ vermilion: hidden in this frame */
  AD_MARK_EXCLUDED,   /* ✕ grey: left out by the technician (calibration) */
  AD_N_MARKS
} AdMarkState;

typedef enum {
  AD_LINE_EPIPOLAR = 0, /* dashed sky blue: the other camera's ray */
  AD_LINE_TRAIL,        /* thin blue: past positions */
  AD_LINE_GUIDE         /* thin yellow: a construction line (cube edges) */
} AdLineStyle;

#define AD_TYPE_VIDEO_VIEW (ad_video_view_get_type())
G_DECLARE_FINAL_TYPE(AdVideoView, ad_video_view, AD, VIDEO_VIEW, GtkDrawingArea)

GtkWidget *ad_video_view_new(void);

/* Shows `source` (a new reference is taken; NULL shows nothing) from its
 * frame 0, fitted to the view. */
void ad_video_view_set_source(AdVideoView *self, AdFrameSource *source);
AdFrameSource *ad_video_view_get_source(AdVideoView *self); /* transfer none */

/* Asks for frame `index` (clamped to the source); returns at once. */
void ad_video_view_set_frame(AdVideoView *self, long index);
/* The frame asked for last, and the one on the screen now (-1: none yet). */
long ad_video_view_get_frame(AdVideoView *self);
long ad_video_view_get_shown_frame(AdVideoView *self);
/* The picture on the screen now (transfer none; NULL before the first
 * frame): CAIRO_FORMAT_RGB24, full resolution. For snapping to a blob. */
cairo_surface_t *ad_video_view_get_frame_surface(AdVideoView *self);

/* Zoom: `scale` screen px per image px. Fit shows the whole frame. */
void ad_video_view_fit(AdVideoView *self);
double ad_video_view_get_scale(AdVideoView *self);
/* Zooms by `factor` keeping image point (u, v) where it is on the screen. */
void ad_video_view_zoom_at(AdVideoView *self, double factor, double u_px, double v_px);
/* Widget coordinates (px from the widget's top-left) ↔ image pixels. */
void ad_video_view_widget_to_image(AdVideoView *self, double x, double y, double *u_px,
                                   double *v_px);
void ad_video_view_image_to_widget(AdVideoView *self, double u_px, double v_px, double *x,
                                   double *y);

/* The loupe near the cursor (on by default). */
void ad_video_view_set_loupe(AdVideoView *self, gboolean on);

/* Overlays, redrawn on the next frame of the screen; they stay when the
 * frame changes (the caller sets those of the new frame). */
void ad_video_view_clear_overlays(AdVideoView *self);
/* Returns the point's index among the points (0, 1, …). `label` may be
 * NULL; `highlight` draws a ring round it (the current marker, the next
 * control point). */
guint ad_video_view_add_point(AdVideoView *self, double u_px, double v_px, AdMarkState state,
                              const char *label, gboolean highlight);
/* The box of point i's label as last drawn, widget px (x0, y0, x1, y1);
 * FALSE when it has none or it was not drawn yet. */
gboolean ad_video_view_get_label_box(AdVideoView *self, guint i, double box[4]);
/* n points uv[2 n] (image px). */
void ad_video_view_add_polyline(AdVideoView *self, const double *uv, gsize n, AdLineStyle style);
/* The overlay point within `radius` screen px of image point (u, v), the
 * nearest, or -1. Predicted points are not found. */
int ad_video_view_find_point(AdVideoView *self, double u_px, double v_px, double radius);

/* The colour of a state (Okabe–Ito), for legends and the timeline. */
void ad_mark_state_rgb(AdMarkState state, double rgb[3]);
/* Draws the state's symbol centred at (x, y) with radius r on `cr` (for
 * legends, lists and the timeline too). */
void ad_mark_state_draw(cairo_t *cr, AdMarkState state, double x, double y, double r);

G_END_DECLS

#endif
