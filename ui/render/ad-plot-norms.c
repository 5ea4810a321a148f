/* ad-plot-norms.c — the norms of a time-series plot (AdPlotRange.norm;
 * ui/render, no GTK): each a bar in its own lane right of the plot area,
 * its mean a line across it. Called by ad-plot.c, which leaves the lanes'
 * width free and draws the off-scale norms as arrows at the edge.
 */
#include "ad-plot-private.h"

#include <math.h>
#include <stdint.h>

/* Norms (AdPlotRange.norm) are bars in lanes right of the area, one lane
 * per norm in the order given, whether shown or not (toggling a series
 * does not move the others): overlapping norms of several moments shaded
 * across one plot hid each other and the curves (look6's tour). */
#define LANE_W 0.55 /* × font size */
#define LANE_GAP 0.3

static size_t n_norm_lanes(const AdPlot *p)
{
  size_t n = 0;
  for (size_t r = 0; r < p->n_ranges; r++)
    n += p->ranges[r].norm;
  return n;
}

double ad_plot_norm_lanes_width(const AdPlot *p, double fs)
{
  size_t n = n_norm_lanes(p);
  return n ? (double)n * (LANE_W + LANE_GAP) * fs : 0;
}

void ad_plot_draw_norm_lanes(cairo_t *cr, const AdPlot *p, const AdPlotLayout *l, double fs,
                             uint64_t far)
{
  cairo_save(cr);
  double x0 = l->area_x + l->area_w + LANE_GAP * fs;
  cairo_rectangle(cr, x0, l->area_y, ad_plot_norm_lanes_width(p, fs), l->area_h);
  cairo_clip(cr);
  size_t lane = 0;
  for (size_t r = 0; r < p->n_ranges; r++) {
    const AdPlotRange *rg = &p->ranges[r];
    if (!rg->norm)
      continue;
    double x = x0 + (double)lane++ * (LANE_W + LANE_GAP) * fs;
    if (!isfinite(rg->y_lo) || !isfinite(rg->y_hi) || !ad_plot_range_shown(p, rg) ||
        (r < 64 && (far & (UINT64_C(1) << r))))
      continue;
    double ya = ad_plot_layout_y_of(l, rg->y_hi), yb = ad_plot_layout_y_of(l, rg->y_lo);
    double ym = ad_plot_layout_y_of(l, 0.5 * (rg->y_lo + rg->y_hi));
    ad_set_color(cr, rg->color, 0.45);
    cairo_rectangle(cr, x, ya, LANE_W * fs, fmax(yb - ya, 1));
    cairo_fill(cr);
    ad_set_color(cr, rg->color, 1);
    cairo_rectangle(cr, x, ym - 1, LANE_W * fs, 2);
    cairo_fill(cr);
  }
  cairo_restore(cr);
}
