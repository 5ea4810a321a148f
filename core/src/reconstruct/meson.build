core_sources += files(
  'triangulate.c',
  'control_error.c',
  'trial.c',
)
