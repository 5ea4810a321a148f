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
  # video-tracking: colour frames of the workshop, cube and subject; the clap
  'scene.c',
  'scene_texture.c',
  'scene_background.c',
  'scene_shapes.c',
  'scene_cube.c',
  'scene_subject.c',
  'scene_audio.c',
  'film.c',
)
