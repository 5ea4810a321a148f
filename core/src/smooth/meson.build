core_sources += files(
  'band.c',
  'spline.c',
  'spline_bspline.c',
  'butterworth.c',
  'gcv.c',
  'smooth.c',
)
