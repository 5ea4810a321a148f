core_sources += files(
  'csv.c',
  'textfile.c',
  'trc.c',
)
# core-dynamics: the K.csv kinematics file of invdyn
core_sources += files('kinematics_csv.c')
