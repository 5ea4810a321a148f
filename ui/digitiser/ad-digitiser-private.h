/* ad-digitiser-private.h — the Digitiser screen's state, shared by its
 * files: ad-digitiser-screen.c (type, moving to a frame),
 * ad-digitiser-refresh.c (drawing what is shown),
 * ad-digitiser-layout.c (widgets), ad-digitiser-trial.c (opening a trial),
 * ad-digitiser-actions.c (clicks, keys, undo, tracking). Not an API. */
#ifndef AD_DIGITISER_PRIVATE_H
#define AD_DIGITISER_PRIVATE_H

#include "ad-digitiser-geometry.h"
#include "ad-digitiser-model.h"
#include "ad-digitiser-screen.h"
#include "ad-timeline.h"
#include "ad-video-view.h"

#include "armdyn/image.h"

#define AD_DIG_N_CAMS 2

typedef struct {
  GtkWidget *row;
  GtkWidget *symbol[AD_DIG_N_CAMS]; /* drawing areas: the state in each camera */
  GtkLabel *state_label, *residual_label;
  guint8 drawn_state[AD_DIG_N_CAMS]; /* the state its symbols show (AdDigState) */
} AdDigMarkerRow;

struct _AdDigitiserScreen {
  GtkBox parent_instance;
  AdTrialKind kind;
  AdDb *db; /* transfer none, between load and unload */
  gint64 session_id;

  /* widgets */
  GtkWidget *header;          /* the bar over the views */
  GtkComboBoxText *trial_combo;
  GtkLabel *saved_label;
  GtkStack *stack;            /* "empty" or "work" */
  GtkLabel *empty_title, *empty_label;
  GtkInfoBar *info;
  GtkLabel *info_label;
  GtkWidget *view_box[AD_DIG_N_CAMS];
  GtkLabel *view_title[AD_DIG_N_CAMS];
  AdVideoView *view[AD_DIG_N_CAMS];
  GtkListBox *marker_list;
  AdDigMarkerRow *rows;       /* n_markers */
  GtkAdjustment *frame_adj;
  GtkLabel *frame_label;
  GtkToggleButton *play;
  AdTimeline *timeline;
  GtkRevealer *progress_revealer;
  GtkProgressBar *progress;
  GtkLabel *review_label;
  GtkWidget *undo_button, *redo_button, *track_back_button, *track_fwd_button,
      *occluded_button, *hold_button, *review_button, *cancel_button;

  /* the open trial */
  gint64 trial_id;        /* 0: none */
  gint64 wanted_trial;    /* to open when first shown */
  int n_frames, n_markers;
  char **labels;          /* n_markers + 1 */
  AdProtocol protocol;    /* the trial's (its segments' markers: the tracking's clusters) */
  int *marker_index;      /* n_markers store indices */
  gint64 camera_id[AD_DIG_N_CAMS];
  char *video_path[AD_DIG_N_CAMS];
  int sync_offset[AD_DIG_N_CAMS];
  AdDigitiserModel *model;
  AdDltCamera cams[AD_DIG_N_CAMS];
  gboolean calibrated;

  /* what is shown */
  int frame, marker;
  int active_camera;      /* the view last clicked or pointed at */
  int direction;          /* +1 / −1: the way the technician last moved */
  int maximised;          /* −1, or the camera shown alone */
  gboolean click_refused; /* the info bar says a click came before its frame */
  GArray *point_marker[AD_DIG_N_CAMS]; /* overlay point index → marker */
  AdImage8 *grey[AD_DIG_N_CAMS];
  long grey_frame[AD_DIG_N_CAMS];
  guint play_source;
  gboolean updating;      /* setting the slider from code */

  /* tracking */
  GCancellable *track_cancel; /* non-NULL while a run is going */
  int track_from, track_direction;
  gsize stored_before;    /* measured points stored when the run started */
  int uncertain_points;   /* positions the run left for review */

  GtkWidget *toplevel;
  gulong key_handler;
};

/* ad-digitiser-refresh.c */
void ad_dig_refresh(AdDigitiserScreen *self); /* overlays, list, timeline column, buttons */
void ad_dig_refresh_timeline(AdDigitiserScreen *self);
void ad_dig_set_text(GtkLabel *l, const char *text); /* only when it changes */

/* ad-digitiser-screen.c */
void ad_dig_show_frame(AdDigitiserScreen *self, int frame);
void ad_dig_set_marker(AdDigitiserScreen *self, int marker);
void ad_dig_message(AdDigitiserScreen *self, GtkMessageType type, const char *text);
void ad_dig_update_saved(AdDigitiserScreen *self);
AdMarkState ad_dig_mark_state(guint8 state);
const char *ad_dig_state_text(guint8 state); /* "manual", "tracked"… (translated) */

/* ad-digitiser-layout.c */
void ad_dig_build(AdDigitiserScreen *self);

void ad_dig_show_empty(AdDigitiserScreen *self, const char *title, const char *text);

/* ad-digitiser-trial.c */
gboolean ad_dig_fill_trials(AdDigitiserScreen *self, GError **error);
gboolean ad_dig_open_trial(AdDigitiserScreen *self, gint64 trial_id, GError **error);
void ad_dig_close_trial(AdDigitiserScreen *self);

/* ad-digitiser-actions.c */
void ad_dig_actions_connect(AdDigitiserScreen *self);
gboolean ad_dig_apply(AdDigitiserScreen *self, const AdDigEdit *edits, gsize n);
void ad_dig_track(AdDigitiserScreen *self, int direction);
void ad_dig_cancel_tracking(AdDigitiserScreen *self, gboolean wait);
/* ad-digitiser-holding.c: the still runs of job (taken) in a worker, after
 * `first` (n edits, may be 0) is applied; one undo step; next_marker: the
 * current marker moves on once `first` is stored (Enter). */
struct AdDigHoldJob;
void ad_dig_hold(AdDigitiserScreen *self, struct AdDigHoldJob *job, const AdDigEdit *first,
                 gsize n, gboolean next_marker);
void ad_dig_undo(AdDigitiserScreen *self, gboolean redo);
void ad_dig_mark_occluded(AdDigitiserScreen *self);
void ad_dig_next_review(AdDigitiserScreen *self, int direction);
gboolean ad_dig_on_key(GtkWidget *w, GdkEventKey *ev, AdDigitiserScreen *self);

#endif
