/* ad-label-place.h — where the labels of points drawn on a view go so that
 * none covers another label or a point: beside its point where that is
 * free, else further out with a line to it. The digitiser's markers
 * (ad-video-view-labels.c) and the calibration cube's ids
 * (ad-cube-sketch.c) use it. */
#ifndef AD_LABEL_PLACE_H
#define AD_LABEL_PLACE_H

#include <glib.h>

G_BEGIN_DECLS

typedef struct {
  double x, y;        /* the point, view px */
  double w, h;        /* its label's size, px; w ≤ 0: no label */
  gboolean highlight; /* placed first, and always placed */
  double box[4];      /* out: the label's box x0, y0, x1, y1 (all 0: none) */
  gboolean leader;    /* out: the label stands off, a line from the point to it */
} AdLabelSpot;

/* Places the labels of the n spots in a view_w × view_h view whose point
 * symbols have radius radius_px: beside the point, then `rings` − 1 rings
 * further out (4, 7, 10 … × radius_px, with a line). A label that finds no
 * free place is left out (box all 0), except a highlighted one, or any
 * when keep_all, placed where it covers least. */
void ad_label_place(AdLabelSpot *spots, guint n, double radius_px, double view_w, double view_h,
                    int rings, gboolean keep_all);

G_END_DECLS

#endif
