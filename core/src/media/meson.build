# core/src/media: video decoding and encoding, the only part of core that
# links FFmpeg's libraries. A library of its own (armdyn-media) over
# armdyn-core, so that core_lib stays libc + libm + LAPACKE: link media_dep
# (the CLI, the GUI, the media tests) to use armdyn/media.h.
libav_deps = [
  dependency('libavformat'),
  dependency('libavcodec'),
  dependency('libswscale'),
  dependency('libswresample'),
  dependency('libavutil'),
]

media_lib = static_library('armdyn-media',
  'video_open.c',
  'video_index.c',
  'h264_keys.c',
  'h264_sps.c',
  'nal_check.c',
  'video_decode.c',
  'video_damage.c',
  'video_backward.c',
  'video_proxy.c',
  'video_convert.c',
  'video_sequence.c',
  'video_audio.c',
  'frame_cache.c',
  'frame_cache_read.c',
  'frame_cache_proxy.c',
  'frame_cache_reduced.c',
  'video_writer.c',
  'video_writer_audio.c',
  'video_join.c',
  'still_write.c',
  include_directories: core_inc,
  dependencies: [core_dep, libav_deps, thread_dep],
  install: false)

media_dep = declare_dependency(
  link_with: media_lib,
  include_directories: core_inc,
  dependencies: [core_dep, libav_deps, thread_dep])
