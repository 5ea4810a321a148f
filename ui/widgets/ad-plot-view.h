/* ad-plot-view.h — a reusable plot widget (ui/widgets): a GtkDrawingArea
 * whose draw handler only calls the GTK-free renderer (ui/render,
 * ad_plot_render / ad_workspace_render). It owns copies of the data it
 * shows; a click on a legend entry toggles that series; a click or a drag
 * in the plot area moves the time cursor (←/→ by keyboard; keys 1…9 toggle
 * the series) ("cursor-time", s; AD_NO_CURSOR for
 * none),
 * which other views and the digitiser can bind to.
 */
#ifndef AD_PLOT_VIEW_H
#define AD_PLOT_VIEW_H

#include "ad-plot.h"

#include <gtk/gtk.h>

G_BEGIN_DECLS

/* The value of a "cursor-time" property with no cursor (a GParamSpec
 * cannot carry NaN); the C getters and setters take NaN. */
#define AD_NO_CURSOR (-G_MAXDOUBLE)

#define AD_TYPE_PLOT_VIEW (ad_plot_view_get_type())
G_DECLARE_FINAL_TYPE(AdPlotView, ad_plot_view, AD, PLOT_VIEW, GtkDrawingArea)

GtkWidget *ad_plot_view_new(void);

/* Removes every series, range, phase, path and control; keeps the mode. */
void ad_plot_view_clear(AdPlotView *self);

/* A time-series plot (the default) or a workspace view. */
void ad_plot_view_set_workspace_mode(AdPlotView *self, gboolean workspace);

/* Title, axis labels (with units) and what to say with nothing to plot;
 * strings copied, NULL for none. */
void ad_plot_view_set_labels(AdPlotView *self, const char *title, const char *x_label,
                             const char *y_label, const char *empty_text);

/* Adds a time series (samples copied; NaN = gap); returns its index. A
 * series of 4096 samples or more gets its min/max pyramid (ad-plot.h),
 * built here once, so that redraws cost in proportion to the width. */
guint ad_plot_view_add_series(AdPlotView *self, const char *label, double t0_s, double rate_hz,
                              const double *y, gsize n, AdColor color, AdLineStyle style);
/* An uncertainty band of series i (n lo/hi values, copied). */
void ad_plot_view_set_band(AdPlotView *self, guint i, const double *lo, const double *hi);
void ad_plot_view_add_range(AdPlotView *self, const char *label, double y_lo, double y_hi,
                            AdColor color);
/* A norm of series i, e.g. mean ± SD of a moment's normative strength
 * (its colour; drawn only while the series is shown): a bar in its own
 * lane right of the plot (AdPlotRange.norm). */
void ad_plot_view_add_series_range(AdPlotView *self, guint i, const char *label, double y_lo,
                                   double y_hi);
void ad_plot_view_add_phase(AdPlotView *self, const char *label, double t_start_s,
                            double t_end_s);

guint ad_plot_view_get_n_series(AdPlotView *self);
const char *ad_plot_view_get_series_label(AdPlotView *self, guint i);
gboolean ad_plot_view_get_series_visible(AdPlotView *self, guint i);
/* Emits "series-toggled" (index) when the visibility changes. */
void ad_plot_view_set_series_visible(AdPlotView *self, guint i, gboolean visible);

/* Workspace mode: the workspace words (plane titles…) from `words`
 * (strings borrowed: static or translated); a hand path (xyz_cm n × 3,
 * copied; sampled at t0_s + i / rate_hz, for the cursor); the hull
 * points; car controls. */
void ad_plot_view_set_workspace_words(AdPlotView *self, const AdWorkspace *words);
guint ad_plot_view_add_path(AdPlotView *self, const char *label, double t0_s, double rate_hz,
                            const double *xyz_cm, gsize n, AdColor color, AdLineStyle style);
void ad_plot_view_set_hull(AdPlotView *self, const double *xyz_cm, gsize n);
/* A car control at xyz_cm (cm, the paths' frame): ● reachable, else ○
 * when in_arm_range (not reached in the trials), else ✕ (ad-plot.h). */
void ad_plot_view_add_control(AdPlotView *self, const char *label, const double xyz_cm[3],
                              gboolean reachable, gboolean in_arm_range);
/* The controls added (for tests): n, and control i as drawn. */
guint ad_plot_view_get_n_controls(AdPlotView *self);
const AdWorkspaceControl *ad_plot_view_get_control(AdPlotView *self, guint i);

double ad_plot_view_get_cursor_time(AdPlotView *self);
void ad_plot_view_set_cursor_time(AdPlotView *self, double t_s);

/* What the view draws now (for tests and printing): valid until the
 * next change. The layout is the one of the last draw. */
const AdPlot *ad_plot_view_get_plot(AdPlotView *self);
const AdPlotLayout *ad_plot_view_get_layout(AdPlotView *self);

/* Draws the view as it is into cr (w × h), e.g. for an export. */
void ad_plot_view_render(AdPlotView *self, cairo_t *cr, double w, double h);

G_END_DECLS

#endif
