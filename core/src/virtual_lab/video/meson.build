# The virtual lab's videos: its takes encoded by core/media's writer, a
# library of its own (vlab_video_dep) so that core_lib stays free of libav.
vlab_video_lib = static_library('armdyn-vlab-video',
  'film_video.c',
  'session_video.c',
  include_directories: core_inc,
  dependencies: [media_dep],
  install: false)

vlab_video_dep = declare_dependency(
  link_with: vlab_video_lib,
  include_directories: core_inc,
  dependencies: [media_dep])
