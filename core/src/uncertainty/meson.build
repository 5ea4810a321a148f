core_sources += files(
  'anthro_spread.c',
  'bias_noise.c',
  'linear_bands.c',
  'linear_steps.c',
  'mc_2d.c',
  'mc_samples.c',
  'monte_carlo.c',
  'pronation_base.c',
  'smoothing_bias.c',
  'unc_series.c',
)
