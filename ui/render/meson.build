# ui/render/: the GTK-free renderer (DESIGN §2): plots, workspace views and
# bar charts on any cairo_t — the screen, PNG, SVG and the PDF report.
# cairo + pango (and the core's 2D hull) only, so armdyn-cli links it
# without GTK.
cairo_dep = dependency('cairo', version: '>= 1.16')
cairo_pdf_dep = dependency('cairo-pdf')
cairo_svg_dep = dependency('cairo-svg')
cairo_png_dep = dependency('cairo-png')
pangocairo_dep = dependency('pangocairo', version: '>= 1.50')
fontconfig_dep = dependency('fontconfig')

render_sources = files(
  'ad-plot-common.c',   # palette, line styles, nice ticks, text
  'ad-plot.c',          # time series: layout, axes, phases, cursor
  'ad-plot-legend.c',   # time series: the legend, toggled entries
  'ad-plot-norms.c',    # time series: norms as bars in lanes right of the area
  'ad-plot-series.c',   # one series: band and line, gaps, dense envelopes
  'ad-plot-pyramid.c',  # min/max pyramid of a series, built once, for long trials
  'ad-workspace-plot.c', # three planes, hull outline, car controls
  'ad-workspace-legend.c', # its control symbols and legend
  'ad-workspace-controls.c', # its controls' symbols and labels on one panel
  'ad-bar-chart.c',     # demand against capacity
  'ad-render-file.c',   # PNG / PDF / SVG files
  'ad-arm-plots.c',     # the arm's standard plots: quantities, labels, units
)

render_lib = static_library('armdyn-render', render_sources,
  include_directories: [config_inc, include_directories('.')],
  dependencies: [core_dep, cairo_dep, cairo_pdf_dep, cairo_svg_dep, cairo_png_dep,
                 pangocairo_dep, fontconfig_dep, m_dep],
  install: false)

render_dep = declare_dependency(
  link_with: render_lib,
  include_directories: [config_inc, include_directories('.')],
  dependencies: [core_dep, cairo_dep, pangocairo_dep, m_dep])

# report (issue 14): the printed report — model from the store, page flow,
# sections, PDF. GTK-free like the plots (armdyn-cli links it); GdkPixbuf
# (not GTK) reads the workshop's logo.
gdk_pixbuf_dep = dependency('gdk-pixbuf-2.0', version: '>= 2.42')
report_render_lib = static_library('armdyn-report-render', files(
    'ad-report-model.c',    # the session's material, read from the store once
    'ad-report-quality.c',  # its counts and words about the measurement quality
    'ad-report-settings.c', # the analysis' options in words
    'ad-report-warnings.c', # the static trial's warnings: short, lab checks
    'ad-report-format.c',   # numbers, dates and names as printed
    'ad-report-flow.c',     # blocks of the column and their layout
    'ad-report-flow-page.c', # pagination and drawing of the pages
    'ad-report-sections.c', # title, patient, quality, recommendations
    'ad-report-compare.c',  # earlier sessions of the patient
    'ad-report-results.c',  # per trial: the order of §3, the plots
    'ad-report-results-tables.c', # per trial: angle ranges, peaks, reach, torques
    'ad-report-sensitivity.c', # per trial: which input dominates the uncertainty (issue 16)
    'ad-report-controls.c', # the car controls and their verdicts
    'ad-report-norms.c',    # % of norm and car controls through core metrics
    'ad-report-control-band.c', # the band of a control's demand / capacity (issue 16)
    'ad-report-data-texts.c', # the data files' labels and sources, translated
    'ad-report-doc.c',      # pages with header and footer, the PDF
  ),
  include_directories: [config_inc, include_directories('.')],
  c_args: ['-DG_LOG_DOMAIN="armdyn"', '-DGLIB_VERSION_MIN_REQUIRED=GLIB_VERSION_2_74'],
  dependencies: [render_dep, db_dep, gdk_pixbuf_dep, cairo_pdf_dep],
  install: false)

report_render_dep = declare_dependency(
  link_with: report_render_lib,
  include_directories: [config_inc, include_directories('.')],
  dependencies: [render_dep, db_dep, gdk_pixbuf_dep, cairo_pdf_dep])
