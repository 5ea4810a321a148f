core_sources += files(
  'motions.c',
  # motion-analysis: markers, static trial and truth of a virtual trial
  'trial.c',
  # calibrate-reconstruct: cube, cameras, noise, rendered frames
  'rng.c',
  'cube.c',
  'cameras.c',
  'render.c',
  'demo_points.c',
)
