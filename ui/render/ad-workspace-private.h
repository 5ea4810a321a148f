/* ad-workspace-private.h — what the workspace view's files share
 * (ad-workspace-plot.c, ad-workspace-controls.c; ui/render, private):
 * the planes' axes, a panel's data range and place on the page, and the
 * mapping from centimetres to the page. */
#ifndef AD_WORKSPACE_PRIVATE_H
#define AD_WORKSPACE_PRIVATE_H

#include "ad-plot-private.h"

#include <math.h>
#include <stdbool.h>

/* Horizontal and vertical coordinate indices of each plane. */
static const int plane_axes[AD_WS_N_PLANES][2] = {
    [AD_WS_PLANE_SAGITTAL] = {0, 2}, [AD_WS_PLANE_FRONTAL] = {1, 2}, [AD_WS_PLANE_TRANSVERSE] = {1, 0}};

typedef struct {
  double u0, u1, v0, v1; /* data range, cm */
  double x, y, w, h;     /* panel area, user units */
  double cu, cv;         /* centre of the view, cm */
  double scale;          /* units per cm (shared) */
} AdWsPanel;

static inline bool finite3(const double *p)
{
  return isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]);
}

static inline double px(const AdWsPanel *pn, double u)
{
  return pn->x + pn->w / 2 + (u - pn->cu) * pn->scale;
}

static inline double py(const AdWsPanel *pn, double v)
{
  return pn->y + pn->h / 2 - (v - pn->cv) * pn->scale;
}

/* Panel pl's car controls (ad-workspace-controls.c): their symbols, then
 * their labels where they cover nothing; the boxes of both to
 * ws->symbol_boxes and ws->label_boxes when asked. Inside the panel's clip. */
void ad_ws_draw_controls(AdText *t, const AdWorkspace *ws, int pl, const AdWsPanel *p);

#endif
