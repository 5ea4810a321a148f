core_sources += files(
  'motions.c',
)
