core_sources += files(
  'dlt_model.c',
  'dlt_calibrate.c',
  'dlt_refine.c',
  'control_points.c',
  'calib_solve.c',     # every camera of a session from its clicks, and the 3D error
)
