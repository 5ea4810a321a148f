core_sources += files(
  'trial_data.c',
  'raw.c',
  'consistent.c',
)
