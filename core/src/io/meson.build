core_sources += files(
  'csv.c',
)
# core-dynamics: the K.csv kinematics file of invdyn
core_sources += files('kinematics_csv.c')
