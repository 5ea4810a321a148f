/* ad-plot.h — the GTK-free renderer of ArmDyn's charts (DESIGN §2, ui/render).
 *
 * One renderer for the screen (a GtkDrawingArea's draw handler), PNG, SVG
 * and the PDF report: it draws on any cairo_t with cairo and pango only.
 * Three kinds of chart, each a plain description filled by the caller and
 * drawn by one call:
 *
 *   AdPlot       time series: axes with nice 1-2-5 ticks and units, a
 *                legend (a toggled-off series is greyed there and not
 *                drawn), shaded bands (a series' uncertainty lo/hi, a
 *                horizontal normative range), movement phases and a time
 *                cursor. A NaN sample is a gap: the line stops there and
 *                never joins the samples on either side of it.
 *   AdWorkspace  the hand path projected on the sagittal, frontal and
 *                transverse planes (cm, from the shoulder), the outline of
 *                its hull, and car controls as symbols (reachable ●, not
 *                reached in the trials ○, out of reach ✕).
 *   AdBarChart   grouped bars per category (demand against capacity per
 *                joint), with optional whiskers and a reference line.
 *
 * Colours are the Okabe–Ito palette; every series also has its own line
 * style (or bar fill), so that no information is carried by colour alone.
 * Units: the description's lengths are in cairo user units (points on a
 * PDF, pixels on screen); text sizes too (pango resolution 72). The
 * values are display units chosen by the caller (°, N·m, m/s, cm): the
 * renderer only maps them.
 *
 * Strings are the caller's (already translated), borrowed for the call.
 * Nothing is allocated that outlives a call; the descriptions are read,
 * never written. Thread-safe on distinct cairo_t.
 */
#ifndef AD_PLOT_H
#define AD_PLOT_H

#include <cairo.h>
#include <stdbool.h>
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- palette and line styles ------------------------------------------ */

/* Okabe & Ito (2008), "Color Universal Design", the eight colours. */
typedef enum {
  AD_COLOR_BLACK,          /* #000000 */
  AD_COLOR_ORANGE,         /* #E69F00 */
  AD_COLOR_SKY_BLUE,       /* #56B4E9 */
  AD_COLOR_BLUISH_GREEN,   /* #009E73 */
  AD_COLOR_YELLOW,         /* #F0E442 */
  AD_COLOR_BLUE,           /* #0072B2 */
  AD_COLOR_VERMILION,      /* #D55E00 */
  AD_COLOR_REDDISH_PURPLE, /* #CC79A7 */
  AD_N_COLORS
} AdColor;

/* rgb[3] in 0…1 of palette colour c. */
void ad_color_rgb(AdColor c, double rgb[3]);

/* The i-th colour and style of a chart with several series: the pair
 * differs for i = 0 … 27 (yellow, poor on white, is left out). */
AdColor ad_color_for_index(size_t i);

typedef enum {
  AD_LINE_SOLID,
  AD_LINE_DASHED,
  AD_LINE_DOTTED,
  AD_LINE_DASH_DOT,
  AD_N_LINE_STYLES
} AdLineStyle;

AdLineStyle ad_line_style_for_index(size_t i);

/* ---- nice ticks ------------------------------------------------------ */

/* Ticks of an axis over [lo, hi]: multiples of a step 1, 2 or 5 × 10^k,
 * chosen so that at most max_ticks (≥ 2) fall inside. Writes at most cap
 * ticks (ascending, all within [lo, hi] up to rounding) to ticks[] and
 * returns how many; *step (may be NULL) gets the step. lo < hi finite,
 * else 0. */
size_t ad_nice_ticks(double lo, double hi, size_t max_ticks, double *ticks, size_t cap,
                     double *step);

/* A range that contains [lo, hi] with its ends on multiples of the nice
 * step for about `n_ticks` ticks; a flat or empty range is widened. */
void ad_nice_range(double *lo, double *hi, size_t n_ticks);

/* ---- time series ------------------------------------------------------ */

#define AD_PLOT_MAX_SERIES 32

/* A min/max decimation pyramid of one series (ad-plot-pyramid.c), built
 * once by whoever keeps the samples (e.g. the plot widget) and handed to
 * every redraw in AdPlotSeries.pyramid: a series with more samples than
 * pixel columns is then drawn, and the automatic axis found, from buckets
 * of at most half a column instead of from every sample — the cost of a
 * redraw is set by the width, not by the length of the trial. Gaps stay
 * exact to the sample. It borrows y (and lo, hi: the band, may be NULL),
 * which must outlive it and not change; rebuild it when they do. NULL for
 * n = 0 or out of memory (a series without a pyramid is drawn from its
 * samples, as before). Not thread-safe to build, read-only afterwards. */
typedef struct AdPlotPyramid AdPlotPyramid;
AdPlotPyramid *ad_plot_pyramid_new(const double *y, const double *lo, const double *hi, size_t n);
void ad_plot_pyramid_free(AdPlotPyramid *p); /* NULL accepted */

typedef struct {
  const char *label;  /* legend text, e.g. "Elbow flexion" */
  size_t n;           /* samples */
  const double *t_s;  /* n times (s, ascending), or NULL: t0_s + i / rate_hz */
  double t0_s;        /* used when t_s is NULL */
  double rate_hz;     /* used when t_s is NULL, > 0 */
  const double *y;    /* n values in the axis unit; NaN (or ±Inf) = gap */
  const double *lo;   /* NULL, or n lower ends of the uncertainty band */
  const double *hi;   /* NULL, or n upper ends (drawn where both finite) */
  AdColor color;
  AdLineStyle style;
  double line_width;  /* user units; ≤ 0: the plot's default */
  bool hidden;        /* toggled off: greyed in the legend, not drawn */
  const AdPlotPyramid *pyramid; /* NULL, or built from this y (lo, hi) and n: used
                                 * when it matches them, ignored otherwise */
} AdPlotSeries;

/* A horizontal band across the plot, e.g. a normative range (mean ± SD of
 * a norm: ad-report-norms.h). */
typedef struct {
  const char *label;  /* legend text, or NULL for none */
  double y_lo, y_hi;  /* axis unit */
  AdColor color;
  int owner;          /* 0: stands alone; k > 0: belongs to series k − 1 — drawn, and
                       * counted in the automatic axis, only while that series is shown
                       * (greyed in the legend when it is not) */
  bool norm;          /* a norm of its series (a capacity, signed by the direction of the
                       * series' peak): drawn as a bar in its own lane right of the plot
                       * area, so that several norms never cover each other or the curves,
                       * and its off-scale marker reads its magnitude, as a table of norms
                       * states it; false: shaded across the area */
} AdPlotRange;

/* A movement phase: [t_start_s, t_end_s] marked by two vertical lines
 * and its label at the top; NaN end: a single marker at the start. */
typedef struct {
  const char *label;
  double t_start_s;
  double t_end_s;
} AdPlotPhase;

typedef struct {
  const char *title;    /* NULL for none */
  const char *x_label;  /* e.g. "Time (s)" */
  const char *y_label;  /* with its unit, e.g. "Moment (N·m)" */
  const AdPlotSeries *series;
  size_t n_series;      /* ≤ AD_PLOT_MAX_SERIES */
  const AdPlotRange *ranges;
  size_t n_ranges;
  const AdPlotPhase *phases;
  size_t n_phases;
  double cursor_t_s;    /* the time cursor, s; NaN for none */
  /* Axis limits: NaN for automatic (from the visible data, with nice
   * ends; time from the first to the last sample). */
  double t_min_s, t_max_s, y_min, y_max;
  bool legend;          /* draw the legend (under the plot area) */
  const char *empty_text; /* shown when no visible sample; NULL: "" */
  const char *font_family; /* NULL: "Sans" */
  double font_size;     /* user units; ≤ 0: 10 */
  double line_width;    /* default series width; ≤ 0: 1.5 */
} AdPlot;

/* A plot with every field at its default (NaN limits and cursor, legend
 * on, no series). */
AdPlot ad_plot_default(void);

/* Where things were drawn: for hit tests of a widget (clicks on the
 * legend, the cursor dragged along the time axis). */
typedef struct {
  double area_x, area_y, area_w, area_h; /* plot area, user units */
  double t_min_s, t_max_s, y_min, y_max; /* axis limits used */
  size_t n_legend;                       /* legend entries */
  struct {
    int series;                          /* index into p->series, -1 for a range */
    double x, y, w, h;                   /* the entry's box */
  } legend[AD_PLOT_MAX_SERIES * 2];
} AdPlotLayout;

/* Draws plot p in the rectangle (0, 0, w, h) of cr's user space (the
 * background is filled white). cr's state is saved and restored.
 * layout (may be NULL) receives the geometry. Long series are decimated
 * per device pixel column (min/max), so the drawing is bounded by the
 * width in pixels; with a series' pyramid (AdPlotSeries.pyramid) finding
 * each column's extremes and the axis no longer passes over the samples
 * either. */
void ad_plot_render(cairo_t *cr, const AdPlot *p, double w, double h);
void ad_plot_render_layout(cairo_t *cr, const AdPlot *p, double w, double h,
                           AdPlotLayout *layout);

/* Time (s) at x (user units) of a layout, clamped to its axis. */
double ad_plot_layout_time_at(const AdPlotLayout *l, double x);
/* x of time t in a layout. */
double ad_plot_layout_x_of(const AdPlotLayout *l, double t_s);
double ad_plot_layout_y_of(const AdPlotLayout *l, double y);
/* Index of the series whose legend entry holds (x, y), or -1. */
int ad_plot_layout_legend_hit(const AdPlotLayout *l, double x, double y);

/* ---- workspace: three planes ------------------------------------------ */

/* Every panel's axes increase to the right and up, and are labelled by
 * the caller (DESIGN §3 ground frame: X anterior, Y left, Z up). Named
 * AD_WS_PLANE_* so as not to clash with core workspace.h's AD_PLANE_*
 * (the same planes, for the metrics). */
typedef enum {
  AD_WS_PLANE_SAGITTAL,   /* horizontal X, vertical Z */
  AD_WS_PLANE_FRONTAL,    /* horizontal Y, vertical Z */
  AD_WS_PLANE_TRANSVERSE, /* horizontal Y, vertical X */
  AD_WS_N_PLANES
} AdWsPlane;

#define AD_WORKSPACE_MAX_PATHS 16

typedef struct {
  const char *label;     /* legend text, e.g. "Trial 2 — reach" */
  size_t n;              /* points */
  const double *xyz_cm;  /* n × 3, cm, from the shoulder centre, ground axes;
                          * a NaN coordinate is a gap */
  AdColor color;
  AdLineStyle style;
  bool hidden;
} AdWorkspacePath;

/* A car control's verdict (controls.h): ● reachable (inside the hull of
 * the trials); ○ not reached in the trials but within the arm's joint
 * ranges (record a reach towards it); ✕ out of reach. */
typedef struct {
  const char *label;     /* e.g. "Parking brake" */
  double xyz_cm[3];      /* cm, from the shoulder centre, ground axes */
  bool reachable;        /* ● (bluish green, filled) */
  bool in_arm_range;     /* when not reachable: ○ (orange ring); false: ✕ (vermilion) */
} AdWorkspaceControl;

typedef struct {
  const char *title;
  const char *plane_titles[AD_WS_N_PLANES];  /* NULL: none */
  const char *axis_labels[3];             /* X, Y, Z with unit: "X anterior (cm)"… */
  const AdWorkspacePath *paths;
  size_t n_paths;
  /* The hull: points whose projection's convex outline is drawn in each
   * plane (the vertices of the 3D hull, or simply all path points);
   * n_hull × 3, cm. NULL for none. NaN points are skipped. */
  const double *hull_xyz_cm;
  size_t n_hull;
  const AdWorkspaceControl *controls;
  size_t n_controls;
  const char *reachable_label;     /* legend text of ●, e.g. "reachable" */
  const char *not_reached_label;   /* legend text of ○, e.g. "not reached in the trials" */
  const char *unreachable_label;   /* legend text of ✕ */
  const char *hull_label;          /* legend text of the outline */
  double cursor_xyz_cm[3];         /* hand at the time cursor; NaN for none */
  bool show_shoulder;              /* a + at the origin (the coordinates are from the
                                    * shoulder centre); false for lab coordinates */
  bool legend;
  const char *empty_text;
  const char *font_family;
  double font_size;
  /* Optional outputs (tests): when not NULL, the boxes (x0, y0, x1, y1,
   * user units) of the control labels drawn and of the control symbols,
   * at most label_boxes_cap of each, their numbers in *n_label_boxes and
   * *n_symbol_boxes. */
  double (*label_boxes)[4];
  double (*symbol_boxes)[4];
  size_t label_boxes_cap;
  size_t *n_label_boxes, *n_symbol_boxes;
} AdWorkspace;

AdWorkspace ad_workspace_default(void);

/* Draws the three planes side by side (equal scale in the three, so
 * lengths compare) in (0, 0, w, h). */
void ad_workspace_render(cairo_t *cr, const AdWorkspace *ws, double w, double h);

/* ---- bar chart: demand against capacity ----------------------------- */

#define AD_BAR_MAX_SERIES 8

typedef enum {
  AD_FILL_SOLID,
  AD_FILL_HATCHED,
  AD_FILL_OUTLINE,
  AD_FILL_DOTS,
  AD_N_FILLS
} AdBarFill;

typedef struct {
  const char *label;   /* legend, e.g. "Demand", "Peak produced", "Norm" */
  AdColor color;
  AdBarFill fill;
  bool hidden;
} AdBarSeries;

typedef struct {
  const char *title;
  const char *y_label;           /* with unit: "Moment (N·m)" */
  const char *const *categories; /* n_categories labels, e.g. joints */
  size_t n_categories;
  const AdBarSeries *series;
  size_t n_series;               /* ≤ AD_BAR_MAX_SERIES */
  /* n_categories × n_series, row-major (category major); NaN: no bar,
   * "n/a" written in its place. */
  const double *values;
  const double *err_lo;          /* NULL or same shape: whisker ends */
  const double *err_hi;
  double reference_y;            /* a dashed horizontal line; NaN none */
  const char *reference_label;
  const char *na_text;           /* NULL: "n/a" */
  bool legend;
  const char *font_family;
  double font_size;
} AdBarChart;

AdBarChart ad_bar_chart_default(void);

void ad_bar_chart_render(cairo_t *cr, const AdBarChart *b, double w, double h);

/* ---- files ----------------------------------------------------------- */

typedef void (*AdRenderFunc)(cairo_t *cr, double w, double h, const void *data);

typedef enum {
  AD_RENDER_OK = 0,
  AD_RENDER_ERR_FORMAT, /* the file name ends in none of .png .pdf .svg */
  AD_RENDER_ERR_CAIRO,  /* the file cannot be created (msg: the system's reason) or
                         * cairo could not draw or write it */
} AdRenderStatus;

/* Draws `draw` into a w × h (points for PDF/SVG, pixels for PNG, then
 * times `png_scale` ≥ 1) file whose format is its extension. On failure
 * msg (may be NULL, cap bytes) gets the reason. */
AdRenderStatus ad_render_to_file(const char *path, double w, double h, double png_scale,
                                 AdRenderFunc draw, const void *data, char *msg, size_t cap);

/* Frees pango's default font map, cairo's static caches and fontconfig's,
 * so that a leak checker sees only what the program itself leaks. Call
 * it once, at the very end of a test program run under valgrind —
 * never while anything (GTK) may still use fonts; cairo asserts (debug
 * builds of Debian's cairo) when a surface still holds a font, which
 * PDF/SVG surfaces sometimes do after they are finished. */
void ad_render_release_fonts(void);

#ifdef __cplusplus
}
#endif

#endif
