/* ad-workspace-controls.c — the car controls on one panel of the
 * workspace view (ui/render, no GTK): each control's symbol at its place,
 * then its name beside it where it covers no other label or symbol and
 * stays in the panel (controls at one place share one label, "(+N)"
 * after it). Called by ad-workspace-plot.c for each plane; the symbols
 * themselves are drawn by ad-workspace-legend.c.
 */
#include "ad-workspace-private.h"

#include <stdio.h>
#include <stdlib.h>

/* A rectangle on the page, user units. */
typedef struct {
  double x0, y0, x1, y1;
} Box;

static bool box_free(const Box *b, const Box *taken, int n)
{
  for (int i = 0; i < n; i++)
    if (b->x0 < taken[i].x1 && taken[i].x0 < b->x1 && b->y0 < taken[i].y1 && taken[i].y0 < b->y1)
      return false;
  return true;
}

/* Whether a shown hand path has a sample inside b in plane pl. */
static bool box_on_path(const Box *b, const AdWorkspace *ws, int pl, const AdWsPanel *p)
{
  for (size_t k = 0; k < ws->n_paths && k < AD_WORKSPACE_MAX_PATHS; k++) {
    const AdWorkspacePath *path = &ws->paths[k];
    for (size_t i = 0; !path->hidden && path->xyz_cm && i < path->n; i++) {
      const double *q = &path->xyz_cm[3 * i];
      double x = px(p, q[plane_axes[pl][0]]), y = py(p, q[plane_axes[pl][1]]);
      if (x > b->x0 && x < b->x1 && y > b->y0 && y < b->y1)
        return true;
    }
  }
  return false;
}

/* A control's label next to its symbol (at (cx, cy)), where it covers no
 * other label or symbol and stays inside the panel: to the right, to the
 * left, or above or below on either side, in that order, cut with an
 * ellipsis to the room there (the widest free place wins), off the hand
 * path when a place of three characters or more is, across it otherwise.
 * With no free place of three characters or more the label is left out:
 * the car-controls table beside the view names every control. The box
 * used joins `taken`. */
static void place_label(AdText *t, const AdWorkspace *ws, int pl, const AdWsPanel *p,
                        const char *label, double cx, double cy, double fs, Box *taken,
                        int *n_taken)
{
  double w, h;
  ad_text_measure(t, label, 0.75, false, &w, &h);
  /* side (+1 right, −1 left) and the label's vertical anchor */
  static const double cand[6][2] = {{1, 0.5}, {-1, 0.5}, {1, 1}, {1, 0}, {-1, 1}, {-1, 0}};
  Box best = {0, 0, 0, 0};
  double best_w = 0;
  for (int pass = 0; pass < 2 && best_w < 1.5 * fs; pass++)
  for (int k = 0; k < 6 && best_w < w; k++) {
    double side = cand[k][0], ay = cand[k][1];
    double x = cx + side * (ay == 0.5 ? 0.6 * fs : 0.3 * fs);
    double y = ay == 0.5 ? cy : cy + (ay == 1 ? -0.5 * fs : 0.5 * fs);
    double lw = fmin(w, side > 0 ? p->x + p->w - x : x - p->x);
    Box b = {side > 0 ? x : x - lw, y - ay * h, side > 0 ? x + lw : x, y - ay * h + h};
    if (lw > best_w + 0.5 && b.y0 >= p->y && b.y1 <= p->y + p->h &&
        box_free(&b, taken, *n_taken) && (pass > 0 || !box_on_path(&b, ws, pl, p))) {
      best = b;
      best_w = lw;
    }
  }
  if (best_w < 1.5 * fs)
    return;
  pango_layout_set_width(t->layout, best_w < w ? (int)(best_w * PANGO_SCALE) : -1);
  pango_layout_set_height(t->layout, -1);
  pango_layout_set_ellipsize(t->layout, PANGO_ELLIPSIZE_END);
  ad_text_draw(t, label, 0.75, false, best.x0, best.y0, 0, 0, 0);
  pango_layout_set_width(t->layout, -1);
  pango_layout_set_ellipsize(t->layout, PANGO_ELLIPSIZE_NONE);
  taken[(*n_taken)++] = best;
}

void ad_ws_draw_controls(AdText *t, const AdWorkspace *ws, int pl, const AdWsPanel *p)
{
  cairo_t *cr = t->cr;
  double fs = t->size;
  /* The symbols first, so that no label covers one. */
  Box *taken = malloc(sizeof(Box) * (2 * ws->n_controls + 1));
  int n_taken = 0;
  for (size_t i = 0; i < ws->n_controls; i++) {
    const AdWorkspaceControl *ct = &ws->controls[i];
    if (!finite3(ct->xyz_cm))
      continue;
    double cx = px(p, ct->xyz_cm[plane_axes[pl][0]]), cy = py(p, ct->xyz_cm[plane_axes[pl][1]]);
    ad_ws_control_symbol(cr, cx, cy, 0.4 * fs, ad_ws_control_sym(ct));
    if (taken)
      taken[n_taken++] = (Box){cx - 0.4 * fs, cy - 0.4 * fs, cx + 0.4 * fs, cy + 0.4 * fs};
  }
  int n_symbols = n_taken;
  for (size_t i = 0; taken && i < ws->n_controls; i++) {
    const AdWorkspaceControl *ct = &ws->controls[i];
    if (!finite3(ct->xyz_cm))
      continue;
    double cx = px(p, ct->xyz_cm[plane_axes[pl][0]]), cy = py(p, ct->xyz_cm[plane_axes[pl][1]]);
    /* Controls at one place in this view (the grips of a steering rim
     * turned either way…) share the first one's label, "(+N)" after it:
     * labels written over each other say nothing. */
    bool first = true;
    int same = 0;
    for (size_t j = 0; j < ws->n_controls; j++) {
      const double *q = ws->controls[j].xyz_cm;
      if (j == i || !finite3(q))
        continue;
      bool near = fabs(px(p, q[plane_axes[pl][0]]) - cx) < 0.6 * fs &&
                  fabs(py(p, q[plane_axes[pl][1]]) - cy) < 0.6 * fs;
      first = first && !(near && j < i);
      same += near;
    }
    if (!first)
      continue;
    char more[32] = "";
    if (same > 0)
      snprintf(more, sizeof more, " (+%d)", same);
    char label[512];
    snprintf(label, sizeof label, "%s%s", ct->label ? ct->label : "", more);
    ad_set_grey(cr, 0.15, 1);
    place_label(t, ws, pl, p, label, cx, cy, fs, taken, &n_taken);
  }
  for (int k = 0; k < n_taken; k++) { /* the boxes, for whoever asked */
    bool sym = k < n_symbols;
    double(*out)[4] = sym ? ws->symbol_boxes : ws->label_boxes;
    size_t *n_out = sym ? ws->n_symbol_boxes : ws->n_label_boxes;
    if (out && n_out && *n_out < ws->label_boxes_cap) {
      const Box *b = &taken[k];
      out[*n_out][0] = b->x0, out[*n_out][1] = b->y0, out[*n_out][2] = b->x1,
      out[(*n_out)++][3] = b->y1;
    }
  }
  free(taken);
}
