core_sources += files(
  'spline.c',
  'butterworth.c',
  'smooth.c',
)
