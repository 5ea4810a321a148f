/* ad-workspace-plot.c — the hand's workspace on the sagittal, frontal and
 * transverse planes (ui/render, no GTK): the hand paths (gaps where a
 * coordinate is NaN), the convex outline of the hull's projection (the
 * core's ad_hull2d, the one that gives the projections' areas), the
 * shoulder at the origin, and car controls as symbols — ● reachable,
 * ○ not reached in the trials, ✕ out of reach — with their names (the
 * symbols and the legend: ad-workspace-legend.c; their placing:
 * ad-workspace-controls.c). The three panels share
 * one scale (cm per unit) so that distances compare from one plane to the
 * next.
 */
#include "ad-plot-private.h"
#include "ad-workspace-private.h"

#include "armdyn/workspace.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

AdWorkspace ad_workspace_default(void)
{
  AdWorkspace ws;
  memset(&ws, 0, sizeof ws);
  ws.cursor_xyz_cm[0] = ws.cursor_xyz_cm[1] = ws.cursor_xyz_cm[2] = NAN;
  ws.legend = true;
  ws.show_shoulder = true;
  return ws;
}

static void extend(AdWsPanel *pn, int pl, const double *xyz)
{
  if (!finite3(xyz))
    return;
  double u = xyz[plane_axes[pl][0]], v = xyz[plane_axes[pl][1]];
  pn->u0 = fmin(pn->u0, u), pn->u1 = fmax(pn->u1, u);
  pn->v0 = fmin(pn->v0, v), pn->v1 = fmax(pn->v1, v);
}

static void draw_hull(cairo_t *cr, const AdWorkspace *ws, int pl, const AdWsPanel *pn)
{
  if (!ws->hull_xyz_cm || ws->n_hull == 0)
    return;
  /* the hull's points on the plane (u, v), its outline, the hull's scratch */
  size_t n = ws->n_hull;
  double *uv = malloc(2 * n * sizeof *uv), *h = malloc(2 * (n + 1) * sizeof *h),
         *scratch = malloc((4 * n + 4) * sizeof *scratch);
  if (!uv || !h || !scratch) {
    free(uv), free(h), free(scratch);
    return;
  }
  for (size_t i = 0; i < n; i++) {
    const double *p = ws->hull_xyz_cm + 3 * i;
    bool ok = finite3(p);
    uv[2 * i] = ok ? p[plane_axes[pl][0]] : (double)NAN;
    uv[2 * i + 1] = ok ? p[plane_axes[pl][1]] : (double)NAN;
  }
  double area;
  size_t m = ad_hull2d(h, n + 1, &area, uv, n, scratch);
  if (m >= 3) {
    cairo_move_to(cr, px(pn, h[0]), py(pn, h[1]));
    for (size_t i = 1; i < m; i++)
      cairo_line_to(cr, px(pn, h[2 * i]), py(pn, h[2 * i + 1]));
    cairo_close_path(cr);
    ad_set_grey(cr, 0.5, 0.10);
    cairo_fill_preserve(cr);
    ad_set_grey(cr, 0.35, 1);
    ad_set_line_style(cr, AD_LINE_DASHED, 1.0);
    cairo_stroke(cr);
  }
  free(uv);
  free(h);
  free(scratch);
}

/* The path in one plane. Points closer than a pixel to the last one
 * drawn add nothing and are skipped; the path is stroked in pieces of a
 * few hundred points, because a long path that crosses itself (ten
 * minutes of reaching) makes one stroke's tessellation crawl, while
 * opaque pieces look the same. */
static void draw_path(cairo_t *cr, const AdWorkspacePath *p, int pl, const AdWsPanel *pn)
{
  ad_set_color(cr, p->color, 1);
  ad_set_line_style(cr, p->style, 1.5);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  double min_d = 1.0 / ad_device_scale(cr), lx = 0, ly = 0;
  bool pen = false;
  int in_piece = 0;
  for (size_t i = 0; i < p->n; i++) {
    const double *q = p->xyz_cm + 3 * i;
    if (!finite3(q)) {
      pen = false;
      continue;
    }
    double x = px(pn, q[plane_axes[pl][0]]), y = py(pn, q[plane_axes[pl][1]]);
    if (pen && fabs(x - lx) < min_d && fabs(y - ly) < min_d && i + 1 < p->n)
      continue;
    if (pen)
      cairo_line_to(cr, x, y);
    else
      cairo_move_to(cr, x, y);
    pen = true;
    lx = x, ly = y;
    if (++in_piece >= 256 && p->style == AD_LINE_SOLID) {
      cairo_stroke(cr);
      cairo_move_to(cr, x, y);
      in_piece = 0;
    }
  }
  cairo_stroke(cr);
}

/* The multiples of step within [lo, hi], at most cap. */
static size_t multiples(double lo, double hi, double step, double *out, size_t cap)
{
  size_t n = 0;
  for (double k = ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9 && n < cap; k++)
    out[n++] = k * step;
  return n;
}

static void draw_panel_axes(AdText *t, const AdWsPanel *pn, const char *ulabel, const char *vlabel)
{
  cairo_t *cr = t->cr;
  double u0 = pn->cu - pn->w / 2 / pn->scale, u1 = pn->cu + pn->w / 2 / pn->scale;
  double v0 = pn->cv - pn->h / 2 / pn->scale, v1 = pn->cv + pn->h / 2 / pn->scale;
  double ut[32], vt[32], us = 1, vs = 1;
  size_t max_u = (size_t)fmax(2, floor(pn->w / (3.5 * t->size)));
  size_t max_v = (size_t)fmax(2, floor(pn->h / (2.2 * t->size)));
  size_t nu = ad_nice_ticks(u0, u1, max_u < 32 ? max_u : 32, ut, 32, &us);
  size_t nv = ad_nice_ticks(v0, v1, max_v < 32 ? max_v : 32, vt, 32, &vs);
  /* One step for both axes: a square grid shows the equal scale. Each
   * axis gets every multiple of it: keeping only the ticks of its own
   * step that fell on the other's (20 cm ticks under a 50 cm step) left
   * the report's up axes with the 0 alone. */
  double step = fmax(us, vs);
  nu = multiples(u0, u1, step, ut, 32);
  nv = multiples(v0, v1, step, vt, 32);
  cairo_set_dash(cr, NULL, 0, 0);
  cairo_set_line_width(cr, 1);
  ad_set_grey(cr, 0.9, 1);
  char buf[64];
  for (size_t i = 0; i < nu; i++)
    if (fmod(fabs(ut[i]) + step * 1e-9, step) < step * 1e-6) {
      cairo_move_to(cr, round(px(pn, ut[i])) + 0.5, pn->y);
      cairo_line_to(cr, round(px(pn, ut[i])) + 0.5, pn->y + pn->h);
    }
  for (size_t i = 0; i < nv; i++)
    if (fmod(fabs(vt[i]) + step * 1e-9, step) < step * 1e-6) {
      cairo_move_to(cr, pn->x, round(py(pn, vt[i])) + 0.5);
      cairo_line_to(cr, pn->x + pn->w, round(py(pn, vt[i])) + 0.5);
    }
  cairo_stroke(cr);
  ad_set_grey(cr, 0.25, 1);
  for (size_t i = 0; i < nu; i++)
    if (fmod(fabs(ut[i]) + step * 1e-9, step) < step * 1e-6) {
      ad_format_tick(buf, sizeof buf, ut[i], step);
      ad_text_draw(t, buf, 0.85, false, px(pn, ut[i]), pn->y + pn->h + 0.25 * t->size, 0.5, 0,
                   0);
    }
  for (size_t i = 0; i < nv; i++)
    if (fmod(fabs(vt[i]) + step * 1e-9, step) < step * 1e-6) {
      ad_format_tick(buf, sizeof buf, vt[i], step);
      ad_text_draw(t, buf, 0.85, false, pn->x - 0.3 * t->size, py(pn, vt[i]), 1, 0.5, 0);
    }
  ad_text_draw(t, ulabel, 0.85, false, pn->x + pn->w / 2, pn->y + pn->h + 1.4 * t->size, 0.5,
               0, 0);
  ad_text_draw(t, vlabel, 0.85, false, pn->x - 2.6 * t->size, pn->y + pn->h / 2, 0.5, 1,
               AD_RENDER_PI / 2);
  ad_set_grey(cr, 0.35, 1);
  cairo_rectangle(cr, round(pn->x) + 0.5, round(pn->y) + 0.5, round(pn->w), round(pn->h));
  cairo_stroke(cr);
}

void ad_workspace_render(cairo_t *cr, const AdWorkspace *ws, double w, double h)
{
  if (ws->n_label_boxes)
    *ws->n_label_boxes = 0;
  if (ws->n_symbol_boxes)
    *ws->n_symbol_boxes = 0;
  AdText t;
  ad_chart_begin(cr, &t, w, h, ws->font_family, ws->font_size);
  double fs = t.size, pad = 0.6 * fs;
  AdWsPanel pn[AD_WS_N_PLANES];
  bool any = false;
  for (int pl = 0; pl < AD_WS_N_PLANES; pl++) {
    pn[pl] = (AdWsPanel){INFINITY, -INFINITY, INFINITY, -INFINITY, 0, 0, 0, 0, 0, 0, 0};
    double origin[3] = {0, 0, 0};
    if (ws->show_shoulder)
      extend(&pn[pl], pl, origin); /* the shoulder is always in view */
    for (size_t k = 0; k < ws->n_paths; k++)
      if (!ws->paths[k].hidden)
        for (size_t i = 0; i < ws->paths[k].n; i++)
          extend(&pn[pl], pl, ws->paths[k].xyz_cm + 3 * i);
    for (size_t i = 0; ws->hull_xyz_cm && i < ws->n_hull; i++)
      extend(&pn[pl], pl, ws->hull_xyz_cm + 3 * i);
    for (size_t i = 0; i < ws->n_controls; i++)
      extend(&pn[pl], pl, ws->controls[i].xyz_cm);
    any = any || pn[pl].u1 > pn[pl].u0 || pn[pl].v1 > pn[pl].v0;
  }
  double title_h = 0;
  if (ws->title && *ws->title)
    ad_text_measure(&t, ws->title, 1.1, true, NULL, &title_h);
  double top = pad + (title_h > 0 ? title_h + 0.3 * fs : 0) + 1.3 * fs; /* plane titles */
  double legend_h = ws->legend ? 1.6 * fs : 0;
  double left_m = 4.4 * fs, bottom_m = 2.9 * fs;
  double panel_w = (w - 2 * pad) / AD_WS_N_PLANES - left_m - pad;
  double panel_h = h - top - bottom_m - legend_h - pad;
  double side = fmax(2 * fs, fmin(panel_w, panel_h));
  /* One scale: the largest span of any plane (plus a margin) fills a side. */
  double span = 1;
  for (int pl = 0; pl < AD_WS_N_PLANES; pl++)
    span = fmax(span, fmax(pn[pl].u1 - pn[pl].u0, pn[pl].v1 - pn[pl].v0));
  double scale = side / (span * 1.12);
  /* The block (titles, panels, legend) centred vertically. */
  double block = top + side + bottom_m + legend_h + pad;
  double shift = h > block ? (h - block) / 2 : 0;
  top += shift;
  double row_w = AD_WS_N_PLANES * (left_m + side) + (AD_WS_N_PLANES - 1) * pad;
  double x0 = (w - row_w) / 2;
  if (title_h > 0) {
    ad_set_grey(cr, 0.1, 1);
    ad_text_draw(&t, ws->title, 1.1, true, pad, pad + shift, 0, 0, 0);
  }
  for (int pl = 0; pl < AD_WS_N_PLANES; pl++) {
    AdWsPanel *p = &pn[pl];
    p->x = x0 + pl * (left_m + side + pad) + left_m;
    p->y = top;
    p->w = p->h = side;
    p->scale = scale;
    p->cu = (p->u0 + p->u1) / 2, p->cv = (p->v0 + p->v1) / 2;
    ad_set_grey(cr, 0.1, 1);
    ad_text_draw(&t, ws->plane_titles[pl], 0.95, true, p->x + side / 2, top - 0.2 * fs, 0.5, 1,
                 0);
    draw_panel_axes(&t, p, ws->axis_labels[plane_axes[pl][0]],
                    ws->axis_labels[plane_axes[pl][1]]);
    cairo_save(cr);
    cairo_rectangle(cr, p->x, p->y, p->w, p->h);
    cairo_clip(cr);
    draw_hull(cr, ws, pl, p);
    for (size_t k = 0; k < ws->n_paths && k < AD_WORKSPACE_MAX_PATHS; k++)
      if (!ws->paths[k].hidden && ws->paths[k].xyz_cm)
        draw_path(cr, &ws->paths[k], pl, p);
    if (ws->show_shoulder) { /* the shoulder: a black plus at the origin */
      cairo_set_dash(cr, NULL, 0, 0);
      cairo_set_line_width(cr, 1.5);
      ad_set_grey(cr, 0, 1);
      cairo_move_to(cr, px(p, 0) - 5, py(p, 0));
      cairo_rel_line_to(cr, 10, 0);
      cairo_move_to(cr, px(p, 0), py(p, 0) - 5);
      cairo_rel_line_to(cr, 0, 10);
      cairo_stroke(cr);
    }
    const double *c = ws->cursor_xyz_cm;
    if (finite3(c)) {
      cairo_arc(cr, px(p, c[plane_axes[pl][0]]), py(p, c[plane_axes[pl][1]]), 4, 0,
                2 * AD_RENDER_PI);
      ad_set_grey(cr, 0.1, 1);
      cairo_set_line_width(cr, 1.5);
      cairo_stroke(cr);
    }
    ad_ws_draw_controls(&t, ws, pl, p);
    cairo_restore(cr);
  }
  if (!any && ws->empty_text) {
    ad_set_grey(cr, 0.4, 1);
    ad_text_draw(&t, ws->empty_text, 1.0, false, w / 2, top + side / 2, 0.5, 0.5, 0);
  }
  if (ws->legend)
    ad_ws_draw_legend(&t, ws, x0 + left_m, top + side + bottom_m + 0.8 * fs);
  ad_text_clear(&t);
  cairo_restore(cr);
}
