core_sources += files(
  'dlt_model.c',
  'dlt_calibrate.c',
  'dlt_refine.c',
  'control_points.c',
)
