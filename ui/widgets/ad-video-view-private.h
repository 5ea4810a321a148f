/* ad-video-view-private.h — the video view's state, shared by its three
 * files: ad-video-view.c (coordinates, overlays, input, the type),
 * ad-video-view-frames.c (reading frames in a worker, read-ahead),
 * ad-video-view-read.c (a frame read into a surface),
 * ad-video-view-kept.c (the frames kept),
 * ad-video-view-rescale.c (the frame shown reduced again after a zoom),
 * ad-video-view-upload.c (frames sent to the display server ahead) and
 * ad-video-view-draw.c (painting the frame, the overlays and the loupe).
 * Not for other code: use ad-video-view.h. */
#ifndef AD_VIDEO_VIEW_PRIVATE_H
#define AD_VIDEO_VIEW_PRIVATE_H

#include "ad-paint-wait.h"
#include "ad-video-view.h"

G_BEGIN_DECLS

#define ZOOM_STEP 1.25      /* one wheel notch */
#define MAX_SCALE 40.0      /* screen px per image px */
#define CLICK_SLOP_PX 4.0   /* a press that moves more is a pan, not a click */
#define POINT_RADIUS_PX 5.0 /* overlay symbols, screen px (any zoom) */
#define LOUPE_RADIUS_PX 72.0
#define LOUPE_OFFSET_PX 96.0
#define KEPT_SLOTS 6        /* converted frames kept: read ahead and recently shown */
#define READ_AHEAD 2        /* frames read ahead in the direction of the last step */
#define JUMP_WAIT_MS 1000  /* the next job after a jump when no paint comes */
#define RESCALE_DELAY_MS 60 /* after a zoom or resize settles: the frame reduced again */

typedef struct {
  double u, v; /* image px */
  AdMarkState state;
  char *label;
  gboolean highlight;
  double box[4]; /* its label as last drawn: x0, y0, x1, y1 widget px (0 0 0 0: none) */
  gboolean leader; /* that label stands off, a line from the marker to it */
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
  cairo_surface_t *frame; /* the picture shown, RGB24 full resolution; NULL while only
                             `scaled` was read (ad_video_view_ensure_full reads it) */
  cairo_surface_t *scaled;/* the same at scaled_scale (< 1), made by the worker, or NULL */
  double scaled_scale;
  /* Converted frames kept: the READ_AHEAD frames after the one shown in
   * the direction of the last step, and the frames shown recently, so that
   * stepping either way, and back and forth, only draws. index -1 for an
   * empty slot; the least recently used slot is reused. */
  struct {
    long index;
    cairo_surface_t *full, *scaled;
    double scale;
    guint64 used;         /* tick of the last use */
  } kept[KEPT_SLOTS];
  guint64 tick;
  guint rescale_id;       /* pending ad_video_view_rescale_later, or 0 */
  guint upload_id;        /* pending ad_video_view_upload_later's idle, or 0 */
  AdPaintWait upload_wait; /* its start after the next paint */
  AdPaintWait jump_wait;   /* the next job after a jump, after its paint */
  gboolean upload_failed; /* no server surfaces here: the images are painted */
  guint n_uploads;        /* copies sent to the server so far (tests) */
  int direction;          /* +1 or −1: the last step's */
  long shown, wanted;     /* frame indices; -1 none */
  gboolean loading;       /* the frame wanted is being read */
  gboolean bg_loading;    /* a read-ahead (frame bg_index) or a loupe's full frame (−1) */
  long bg_index;
  gboolean full_pending;  /* the frame shown's full frame is read next (the loupe) */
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

enum { SIG_CLICKED, SIG_PRESSED, SIG_DRAGGED, SIG_RELEASED, SIG_FRAME_SHOWN, N_SIGNALS };
extern guint ad_video_view_signals[N_SIGNALS];

/* ad-video-view-kept.c: drops the frames kept; the slot keeping frame
 * `index` (−1: none); TRUE when the full-resolution frame is wanted
 * (zoomed in, or the loupe up with the pointer over the view); TRUE when
 * kept slot k can be shown as it is at the view's scale. */
void ad_video_view_clear_ahead(AdVideoView *self);
int ad_video_view_find_kept(AdVideoView *self, long index);
gboolean ad_video_view_wants_full(AdVideoView *self);
gboolean ad_video_view_kept_fits(AdVideoView *self, int k);
/* ad-video-view-rescale.c: once the zoom has settled (RESCALE_DELAY_MS),
 * reduces the frame shown to the new scale in a worker, so that drawing it
 * zoomed out copies a small surface instead of scaling the full frame. */
void ad_video_view_rescale_later(AdVideoView *self);
/* ad-video-view-read.c: frame `index` of `source` at `scale` (< 1) read
 * by the source itself (NULL with `error` on failure); the same at full
 * resolution; */
cairo_surface_t *ad_video_view_read_reduced(AdFrameSource *source, long index, double scale,
                                           GError **error);
cairo_surface_t *ad_video_view_read_full(AdFrameSource *source, long index, GError **error);
/* `full` reduced to `scale` by cairo (NULL when out of memory); */
cairo_surface_t *ad_video_view_scale_down(cairo_surface_t *full, double scale);
/* ad-video-view-kept.c: keeps frame `index` (takes references; full or
 * scaled may be NULL) in its own slot or the least recently used one. */
void ad_video_view_keep(AdVideoView *self, long index, cairo_surface_t *full,
                        cairo_surface_t *scaled, double scale);
/* ad-video-view-frames.c: reads the full-resolution frame shown when only
 * its reduced copy was read (a source that scales itself), on this thread. */
void ad_video_view_ensure_full(AdVideoView *self);
/* ad-video-view-frames.c: the same in the worker (the loupe: the pointer
 * came over the view or the loupe was turned on); drawn when it comes. */
void ad_video_view_request_full(AdVideoView *self);
/* ad-video-view-upload.c: when the main loop is idle, copies the frame
 * shown's and the kept frames' copies at the view's scale into surfaces
 * of the display server's, drawn from instead (no pixels sent in a step's
 * paint); stops that; the server's copy of `image`, or NULL. */
void ad_video_view_upload_later(AdVideoView *self);
void ad_video_view_upload_stop(AdVideoView *self);
cairo_surface_t *ad_video_view_uploaded(cairo_surface_t *image);
/* ad-video-view-draw.c: the draw handler. */
gboolean ad_video_view_draw_cb(GtkWidget *widget, cairo_t *cr);
/* ad-video-view.c: screen px per image px that shows the whole frame. */
double ad_video_view_fit_scale(AdVideoView *self);
/* ad-video-view-labels.c: the points' label boxes (ViewPoint.box,
 * .leader) for the transform (scale, ox, oy), then the labels drawn. */
void ad_video_view_place_labels(AdVideoView *self, double scale, double ox, double oy);
void ad_video_view_draw_labels(AdVideoView *self, cairo_t *cr, double scale, double ox, double oy);

G_END_DECLS

#endif
