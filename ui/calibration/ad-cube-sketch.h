/* ad-cube-sketch.h — a drawing of the calibration cube with its control
 * points numbered and coloured by state, the next one to click
 * highlighted (UI.md Calibration). Draws from the cube definition's 3D
 * points (any cube) as one camera sees them, so that the technician finds
 * each point where it is in that camera's picture (look11: camera 2 films
 * the cube from the other side, and one drawing for both misled). */
#ifndef AD_CUBE_SKETCH_H
#define AD_CUBE_SKETCH_H

#include "ad-video-view.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

#define AD_TYPE_CUBE_SKETCH (ad_cube_sketch_get_type())
G_DECLARE_FINAL_TYPE(AdCubeSketch, ad_cube_sketch, AD, CUBE_SKETCH, GtkDrawingArea)

GtkWidget *ad_cube_sketch_new(void);
/* n points: ids (copied) and xyz (n × 3 m, copied). */
void ad_cube_sketch_set_cube(AdCubeSketch *self, gsize n, const char *const *ids,
                             const double *xyz);
/* The camera's view: L1..L11 of its DLT (dlt.h: px, u right, v down;
 * copied), the lens terms left out; NULL, or a view that puts a corner of
 * the cube behind the camera: a fixed oblique view from the front-right.
 * caption (copied; NULL none): one line drawn under the cube, whose view
 * it is, also the tooltip. */
void ad_cube_sketch_set_view(AdCubeSketch *self, const double *L, const char *caption);
/* Where point i is drawn in the widget as allocated (px); FALSE when there
 * is no such point. */
gboolean ad_cube_sketch_get_point(AdCubeSketch *self, gsize i, double *x, double *y);
/* The box of point i's id as drawn (px: x0, y0, x1, y1); FALSE when it
 * has none (no such point). */
gboolean ad_cube_sketch_get_label_box(AdCubeSketch *self, gsize i, double box[4]);
/* state[i]: AD_MARK_MANUAL placed, AD_MARK_EXCLUDED excluded, AD_MARK_PREDICTED
 * still to click; `current` the next one (-1 none). */
void ad_cube_sketch_set_states(AdCubeSketch *self, const AdMarkState *state, int current);

G_END_DECLS

#endif
