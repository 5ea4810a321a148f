/* ad-plot-view-private.h — what the plot widget's three files share
 * (ad-plot-view.c: the widget, time series; ad-plot-view-input.c: mouse and
 * keyboard; ad-plot-view-workspace.c: the workspace mode's paths, hull and
 * car controls). Not an API. */
#ifndef AD_PLOT_VIEW_PRIVATE_H
#define AD_PLOT_VIEW_PRIVATE_H

#include "ad-plot-view.h"

typedef struct {
  char *label;
  double t0_s, rate_hz;
  double *y, *lo, *hi; /* n; lo/hi may be NULL */
  double *xyz;         /* workspace paths: n × 3 */
  AdPlotPyramid *pyramid; /* of y (lo, hi) for a long series, built once; NULL for short */
  gsize n;
  AdColor color;
  AdLineStyle style;
  gboolean visible;
} Series;

struct _AdPlotView {
  GtkDrawingArea parent_instance;
  gboolean workspace;
  char *title, *x_label, *y_label, *empty_text;
  char *font_family;   /* of the theme, at the last draw */
  GPtrArray *series;   /* of Series*, time series or paths */
  GArray *ranges;      /* of AdPlotRange, labels owned */
  GArray *phases;      /* of AdPlotPhase, labels owned */
  GArray *controls;    /* of AdWorkspaceControl, labels owned */
  double *hull;        /* n_hull × 3 */
  gsize n_hull;
  AdWorkspace words;
  double cursor_t_s;
  gboolean dragging;
  /* What the last draw used. */
  AdPlot plot;
  AdPlotSeries plot_series[AD_PLOT_MAX_SERIES];
  AdWorkspacePath paths[AD_WORKSPACE_MAX_PATHS];
  AdPlotLayout layout;
};

/* A series or path with its label and style (samples set by the caller). */
Series *ad_plot_view_series_new(const char *label, double t0_s, double rate_hz, gsize n,
                                AdColor color, AdLineStyle style);
/* The workspace description from what the view holds (borrowed pointers). */
void ad_plot_view_build_workspace(AdPlotView *self, AdWorkspace *ws);
/* Sets the widget class's button, motion and key handlers. */
void ad_plot_view_input_class_init(GtkWidgetClass *wc);

#endif
