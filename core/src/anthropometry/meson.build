core_sources += files(
  'anthropometry.c',
)
