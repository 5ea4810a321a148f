core_sources += files(
  'motions.c',

  # calibrate-reconstruct: cube, cameras, noise, rendered frames
  'rng.c',
  'cube.c',
  'cameras.c',
  'render.c',
  'demo_points.c',
)
