/* ad-plot-private.h — what the renderer's files share: text through pango,
 * the frame of an axis box, colours and dashes. Not installed, not for
 * callers (they use ad-plot.h).
 */
#ifndef AD_PLOT_PRIVATE_H
#define AD_PLOT_PRIVATE_H

#include "ad-plot.h"

#include <pango/pangocairo.h>
#include <stdint.h>

#define AD_RENDER_PI 3.14159265358979323846

/* One pango layout reused for every text of a chart. */
typedef struct {
  cairo_t *cr;
  PangoLayout *layout;
  PangoFontDescription *font;
  double size; /* user units */
} AdText;

void ad_text_init(AdText *t, cairo_t *cr, const char *family, double size);
void ad_text_clear(AdText *t);
/* Starts a chart of w × h user units on cr: saves cr's state, clips to
 * the area and paints it white, and readies t for the chart's texts (the
 * caller ends with ad_text_clear(t) and cairo_restore(cr)). */
void ad_chart_begin(cairo_t *cr, AdText *t, double w, double h, const char *family, double size);
/* Size of `s` at scale × the chart's size (bold when asked). */
void ad_text_measure(AdText *t, const char *s, double scale, bool bold, double *w, double *h);
/* Draws `s` with its box's point (ax, ay) ∈ [0,1]² at (x, y); angle in
 * radians (counter-clockwise, about that point). */
void ad_text_draw(AdText *t, const char *s, double scale, bool bold, double x, double y,
                  double ax, double ay, double angle);
/* Wraps at `width` (≤ 0: no wrap), centred, at most three lines, for the
 * following calls. */
void ad_text_set_width(AdText *t, double width);

void ad_set_color(cairo_t *cr, AdColor c, double alpha);
void ad_set_grey(cairo_t *cr, double level, double alpha);
/* Dash pattern of a line style for line width lw. */
void ad_set_line_style(cairo_t *cr, AdLineStyle s, double lw);

/* Tick label of v for a step (decimals from the step; a true minus). */
void ad_format_tick(char *buf, size_t cap, double v, double step);

/* Series s (its band, then its line) in the area of layout l, line
 * width lw (ad-plot-series.c). */
void ad_plot_draw_series(cairo_t *cr, const AdPlotLayout *l, const AdPlotSeries *s, double lw);

/* The legend (ad-plot-legend.c): places the entries in rows of width w
 * from (x, y) into l and returns the height used; draws them. */
double ad_plot_legend_place(AdText *t, const AdPlot *p, double x, double y, double w,
                            AdPlotLayout *l);
void ad_plot_legend_draw(AdText *t, const AdPlot *p, const AdPlotLayout *l, double lw);
/* Range r is drawn: it stands alone, or the series it belongs to is shown. */
bool ad_plot_range_shown(const AdPlot *p, const AdPlotRange *r);

/* The norms' lanes (ad-plot-norms.c): the width they take right of the
 * area (0 without a norm); drawn for layout l, the ranges of bit r of
 * `far` (off the axis: ad-plot.c marks them) left out. */
double ad_plot_norm_lanes_width(const AdPlot *p, double fs);
void ad_plot_draw_norm_lanes(cairo_t *cr, const AdPlot *p, const AdPlotLayout *l, double fs,
                             uint64_t far);

/* Walking a series by spans (ad-plot-pyramid.c): span() gets consecutive
 * valid samples first … last with their lowest and highest value (one
 * sample, or a bucket of the pyramid), gap() an invalid one (or a run of
 * them), in index order. */
typedef struct {
  void (*span)(void *ctx, size_t first, size_t last, double vmin, double vmax);
  void (*gap)(void *ctx);
  void *ctx;
} AdPlotVisitor;

/* The samples i0 … i1 of the line (band false) or of the band, by
 * buckets of at most max_span samples where they are all valid. */
void ad_plot_pyramid_visit(const AdPlotPyramid *p, bool band, size_t i0, size_t i1,
                           size_t max_span, const AdPlotVisitor *v);
/* p was built from s's samples (and its band, when s has one). */
bool ad_plot_pyramid_matches(const AdPlotPyramid *p, const AdPlotSeries *s);
/* Lowest and highest valid value of the line (or band); false when none. */
bool ad_plot_pyramid_extent(const AdPlotPyramid *p, bool band, double *vmin, double *vmax);

/* The workspace view's control symbols and legend (ad-workspace-legend.c). */
typedef enum {
  AD_WS_SYM_REACHABLE,
  AD_WS_SYM_NOT_REACHED,
  AD_WS_SYM_OUT_OF_REACH,
  AD_WS_N_SYMS
} AdWsSym;
AdWsSym ad_ws_control_sym(const AdWorkspaceControl *c);
void ad_ws_control_symbol(cairo_t *cr, double x, double y, double r, AdWsSym sym);
/* The legend in one row at y: paths, hull, the control symbols in use. */
void ad_ws_draw_legend(AdText *t, const AdWorkspace *ws, double x, double y);

/* Device pixels per user unit along x (≥ tiny). */
double ad_device_scale(cairo_t *cr);

#endif
