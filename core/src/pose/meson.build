core_sources += files(
  'rigid_fit.c',
)
