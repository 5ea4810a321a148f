/* ad-calibration-card-private.h — the calibration card's state, shared by
 * its three files: ad-calibration-card.c (clicks, live DLT, overlays,
 * input), ad-calibration-card-video.c (the cube video: opening in a worker,
 * file chooser, drop, frame) and ad-calibration-card-build.c (data in and
 * out, widgets, the type). Not for other code: use ad-calibration-card.h. */
#ifndef AD_CALIBRATION_CARD_PRIVATE_H
#define AD_CALIBRATION_CARD_PRIVATE_H

#include "ad-calibration-card.h"

#include "ad-cube-sketch.h"
#include "ad-video-view.h"

#include "armdyn/image.h"

G_BEGIN_DECLS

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
  char *other_video; /* the other camera's cube video, or NULL */
  int width, height;
  AdImage8 *grey; /* of grey_frame, for snapping */
  long grey_frame;
  GCancellable *opening;
  /* widgets */
  GtkLabel *file_label, *progress_label, *next_label, *summary_label;
  GtkWidget *choose_button; /* "Choose Cube Video…", "Change…" once one is open */
  GtkLabel *file_error; /* under the title row, wrapped: why a video was refused */
  GtkLabel *zoom_label; /* "Shown at 43 %: zoom in…" below 1:1 (ad-calibration-card-zoom.c) */
  guint zoom_idle;
  AdVideoView *view;
  GtkAdjustment *frame_adj;
  gboolean frame_from_store; /* the frame set as the video opens: no edit */
  int opening_frame;         /* while the video opens: the frame it will show */
  GtkWidget *frame_row, *undo_button, *exclude_button, *remove_button;
  AdCubeSketch *sketch;
  GtkListStore *store;
  GtkTreeView *table;
  gulong table_changed_id;
};

enum { SIG_CHANGED, N_SIGNALS };
extern guint ad_calibration_card_signals[N_SIGNALS];

enum { COL_POINT, COL_ID, COL_U, COL_V, COL_RESIDUAL, COL_STATE, N_COLS };

/* ad-calibration-card-zoom.c: the zoom hint's label (hidden, no show-all;
 * an overlay of the view), brought up to date after each drawing of
 * self->view (made first). */
GtkLabel *ad_calibration_card_zoom_hint_new(AdCalibrationCard *self);

/* ad-calibration-card.c */
void ad_calibration_card_refresh(AdCalibrationCard *self);
void ad_calibration_card_on_clicked(AdVideoView *view, double u, double v, guint button,
                                    GdkModifierType mods, AdCalibrationCard *self);
gboolean ad_calibration_card_on_pressed(AdVideoView *view, double u, double v, guint button,
                                        GdkModifierType mods, AdCalibrationCard *self);
void ad_calibration_card_on_dragged(AdVideoView *view, double u, double v, AdCalibrationCard *self);
void ad_calibration_card_on_released(AdVideoView *view, double u, double v,
                                     AdCalibrationCard *self);
void ad_calibration_card_on_undo(AdCalibrationCard *self);
void ad_calibration_card_on_exclude(AdCalibrationCard *self);
void ad_calibration_card_on_remove(AdCalibrationCard *self);
gboolean ad_calibration_card_on_key(GtkWidget *w, GdkEventKey *e, AdCalibrationCard *self);
void ad_calibration_card_on_table_selection(GtkTreeSelection *sel, AdCalibrationCard *self);
/* ad-calibration-card-video.c */
void ad_calibration_card_on_choose(GtkWidget *button, AdCalibrationCard *self);
void ad_calibration_card_on_drop(GtkWidget *w, GdkDragContext *ctx, int x, int y,
                                 GtkSelectionData *data, guint info, guint time,
                                 AdCalibrationCard *self);
void ad_calibration_card_on_frame_changed(GtkAdjustment *adj, AdCalibrationCard *self);
/* ad-calibration-card-build.c */
void ad_calibration_card_free_cube(AdCalibrationCard *self);

G_END_DECLS

#endif
