# video-tracking: core/src/media (media.h) — frame-exact decoding, image
# sequences, the frame cache, audio, the writer. Videos are made in a
# scratch folder by the writer and by the ffmpeg program (when found).
ffmpeg_prog = find_program('ffmpeg', required: false)
media_test_args = ['-DFFMPEG_PROGRAM="@0@"'.format(
  ffmpeg_prog.found() ? ffmpeg_prog.full_path() : '')]
media_test_util = static_library('media-test-util', 'media_test_util.c',
  include_directories: test_inc, dependencies: media_dep, c_args: media_test_args)
foreach name : ['access', 'edits', 'errors', 'sequence', 'cache', 'audio', 'backward', 'proxy', 'held',
    'reduced', 'jump']
  test('core-media-' + name,
    executable('test-core-media-' + name, 'test_media_' + name + '.c',
      include_directories: [test_inc, include_directories('../../../core/src/media')],
      link_with: media_test_util, dependencies: media_dep, c_args: media_test_args),
    suite: 'core', env: test_env, timeout: 120)
endforeach
# Conformance matrix: files made by ffmpeg's other encoders and muxers
# (HEVC, VP8/9, AV1, ProRes, DNxHR, FFV1, … phone MOVs, VFR, extra streams).
test('core-media-matrix',
  executable('test-core-media-matrix', 'test_media_matrix.c',
    include_directories: [test_inc, include_directories('../../../core/src/media')],
    link_with: media_test_util, dependencies: media_dep, c_args: media_test_args),
  suite: ['core', 'slow'], env: test_env, timeout: 900)
