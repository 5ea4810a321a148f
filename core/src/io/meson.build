core_sources += files(
  'csv.c',
  'textfile.c',
  'trc.c',
  'trc_read.c',
  'trc_fields.c',
  'trc_write.c',
  'c3d_param.c',  # formats: C3D parameter section and byte orders
  'c3d_read.c',
  'c3d_data.c',
  'c3d_labels.c',
  'c3d_write.c',
  'markers_read.c',  # formats: C3D or TRC by content
  'marker_map.c',
  'mot_write.c',  # formats: OpenSim .mot/.sto
  'points_csv.c',
  'calib_ini.c',
  'pnm.c',  # the P5/P6 reader and writer that pgm.c and ppm.c share
  'pgm.c',
  'ppm.c',  # video-tracking: RGB frames (image_rgb.h)
)
# core-dynamics: the K.csv kinematics file of invdyn
core_sources += files('kinematics_csv.c')
# formats (#15): the readers the fuzz harnesses drive (tests/fuzz), compiled
# again there with coverage instrumentation; no LAPACK, no other stage.
core_io_fuzz_sources = files(
  '../common/status.c', 'csv.c', 'textfile.c', 'trc.c', 'trc_read.c', 'trc_fields.c',
  'points_csv.c', 'calib_ini.c', 'c3d_param.c', 'c3d_read.c', 'c3d_data.c', 'c3d_labels.c',
  'markers_read.c', 'marker_map.c')
