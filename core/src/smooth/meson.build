core_sources += files(
  'workspace.c',
  'band.c',
  'spline.c',
  'spline_bspline.c',
  'spline_bspline_grid.c',
  'spline_lanes.c',
  'butterworth.c',
  'gcv.c',
  'smooth.c',
  'smooth_run.c',
)
