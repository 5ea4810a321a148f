/* ad-cube-sketch.h — a drawing of the calibration cube with its control
 * points numbered and coloured by state, the next one to click
 * highlighted (UI.md Calibration). Draws from the cube definition's 3D
 * points (any cube), in a fixed oblique view from the cameras' side. */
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
/* state[i]: AD_MARK_MANUAL placed, AD_MARK_EXCLUDED excluded, AD_MARK_PREDICTED
 * still to click; `current` the next one (-1 none). */
void ad_cube_sketch_set_states(AdCubeSketch *self, const AdMarkState *state, int current);

G_END_DECLS

#endif
