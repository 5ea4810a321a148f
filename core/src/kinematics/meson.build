core_sources += files(
  'trial_data.c',
  'marker_smoothing.c',
  'raw.c',
  'chain.c',
  'consistent.c',
  'pronation.c',
  'chain_output.c',
  'fit_angles.c',
  'rts_measure.c',
  'rts_noise.c',
  'rts_filter.c',
  'rts_smoother.c',
)
