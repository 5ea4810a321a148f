core_sources += files(
  'dlt_model.c',
  'dlt_calibrate.c',
  'control_points.c',
)
