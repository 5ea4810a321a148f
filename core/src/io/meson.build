core_sources += files(
  'csv.c',
  'textfile.c',
  'trc.c',
  'points_csv.c',
  'calib_ini.c',
  'pgm.c',
)
