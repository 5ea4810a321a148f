core_sources += files(
  'trial_data.c',
  'marker_smoothing.c',
  'raw.c',
  'chain.c',
  'consistent.c',
  'pronation.c',
  'fit_angles.c',
)
