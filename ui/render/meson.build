# ui/render/: the GTK-free renderer (DESIGN §2): plots, workspace views and
# bar charts on any cairo_t — the screen, PNG, SVG and the PDF report.
# cairo + pango only, so armdyn-cli links it without GTK.
cairo_dep = dependency('cairo', version: '>= 1.16')
cairo_pdf_dep = dependency('cairo-pdf')
cairo_svg_dep = dependency('cairo-svg')
cairo_png_dep = dependency('cairo-png')
pangocairo_dep = dependency('pangocairo', version: '>= 1.50')

render_sources = files(
  'ad-plot-common.c',   # palette, line styles, nice ticks, text
  'ad-plot.c',          # time series
  'ad-workspace-plot.c', # three planes, hull outline, car controls
  'ad-bar-chart.c',     # demand against capacity
  'ad-render-file.c',   # PNG / PDF / SVG files
  'ad-arm-plots.c',     # the arm's standard plots: quantities, labels, units
)

render_lib = static_library('armdyn-render', render_sources,
  include_directories: [config_inc, include_directories('.')],
  dependencies: [cairo_dep, cairo_pdf_dep, cairo_svg_dep, cairo_png_dep, pangocairo_dep, m_dep],
  install: false)

render_dep = declare_dependency(
  link_with: render_lib,
  include_directories: [config_inc, include_directories('.')],
  dependencies: [cairo_dep, pangocairo_dep, m_dep])
