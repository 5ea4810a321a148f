/* ad-timeline.h — the digitiser's timeline: one thin strip per marker
 * along the trial's frames, coloured AND shaped by the marker's state in
 * each frame (UI.md Digitiser, Okabe–Ito: manual ● blue, tracked ● green,
 * predicted ○ grey, uncertain ◆ orange, occluded ✕ vermilion), the marker
 * labels at the left, the current frame as a cursor line and the current
 * marker's strip highlighted; so gaps and stretches to review are seen at
 * a glance.
 *
 * Shapes when a frame is narrow (< 7 screen px): manual a full-height bar,
 * tracked a half-height bar, predicted a hollow outline, uncertain a row
 * of diamonds, occluded a row of crosses; wider frames get each state's
 * own symbol (ad_mark_state_draw).
 *
 * The strips are 14 px tall, 8 px where the window is short
 * (ad_timeline_set_height_budget). A click or drag on the strips emits "frame-activated" (int frame, int
 * marker: the strip under the pointer, -1 over no strip). Main thread only.
 */
#ifndef AD_TIMELINE_H
#define AD_TIMELINE_H

#include "ad-video-view.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define AD_TYPE_TIMELINE (ad_timeline_get_type())
G_DECLARE_FINAL_TYPE(AdTimeline, ad_timeline, AD, TIMELINE, GtkDrawingArea)

GtkWidget *ad_timeline_new(void);

/* n_markers strips of n_frames frames, all empty; labels: n_markers
 * strings (copied). */
void ad_timeline_set_markers(AdTimeline *self, int n_markers, const char *const *labels,
                             int n_frames);
/* Marker k's state in frame f: an AdMarkState, or -1 for nothing. */
void ad_timeline_set_state(AdTimeline *self, int marker, int frame, int state);
int ad_timeline_get_state(AdTimeline *self, int marker, int frame);
/* The height (px, 0: none) the strips should keep within: each strip is
 * 14 px, or less down to 8 px when n_markers of them would pass it (the
 * digitiser gives a share of its height: at 1366 × 768 the static trial's
 * 16 strips took 232 px of the video's, look21). The strips share
 * whatever height the timeline is given, 8 to 14 px each. */
void ad_timeline_set_height_budget(AdTimeline *self, int height_px);
void ad_timeline_set_frame(AdTimeline *self, int frame);
void ad_timeline_set_current_marker(AdTimeline *self, int marker);

/* Widget x (px) of the centre of frame f, and the frame at x: for tests. */
double ad_timeline_frame_to_x(AdTimeline *self, int frame);
int ad_timeline_x_to_frame(AdTimeline *self, double x);

G_END_DECLS

#endif
