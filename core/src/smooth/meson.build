core_sources += files(
  'spline.c',
  'spline_bspline.c',
  'butterworth.c',
  'smooth.c',
)
