core_sources += files(
  'csv.c',
  'textfile.c',
  'trc.c',
)
