# video-tracking: core/src/media (media.h) — frame-exact decoding, image
# sequences, the frame cache, audio, the writer. Videos are made in a
# scratch folder by the writer and by the ffmpeg program (when found).
ffmpeg_prog = find_program('ffmpeg', required: false)
media_test_args = ['-DFFMPEG_PROGRAM="@0@"'.format(
  ffmpeg_prog.found() ? ffmpeg_prog.full_path() : '')]
media_test_util = static_library('media-test-util', 'media_test_util.c',
  include_directories: test_inc, dependencies: media_dep, c_args: media_test_args)
foreach name : ['access', 'edits', 'errors', 'sequence', 'cache', 'audio', 'backward', 'proxy', 'held',
    'reduced', 'jump', 'bounds', 'rate', 'h264_keys', 'h264_sps', 'nal_check', 'join']
  test('core-media-' + name,
    executable('test-core-media-' + name, 'test_media_' + name + '.c',
      include_directories: [test_inc, include_directories('../../../core/src/media')],
      link_with: media_test_util, dependencies: media_dep, c_args: media_test_args),
    suite: 'core', env: test_env, timeout: 120)
endforeach
# Open-GOP H.264 with one IDR: seeks start at recovery points; every path
# gives the sequential decode's bytes, damage stays damage. The core suite
# (valgrind) runs the MP4 with fewer reads; the slow suite MP4, MKV and TS.
media_opengop = executable('test-core-media-opengop', 'test_media_opengop.c',
  include_directories: [test_inc, include_directories('../../../core/src/media')],
  link_with: media_test_util, dependencies: media_dep, c_args: media_test_args)
test('core-media-opengop', media_opengop, args: ['quick'], suite: 'core', env: test_env,
  timeout: 120)
test('core-media-opengop-all', media_opengop, suite: ['core', 'slow', 'whole-matrix'], env: test_env,
  timeout: 600)
# Conformance matrix: files made by ffmpeg's other encoders and muxers
# (HEVC, VP8/9, AV1, ProRes, DNxHR, FFV1, … phone MOVs, VFR, extra streams).
media_matrix = executable('test-core-media-matrix', 'test_media_matrix.c', 'media_matrix_cases.c',
  include_directories: [test_inc, include_directories('../../../core/src/media')],
  link_with: media_test_util, dependencies: media_dep, c_args: media_test_args)
# suite whole-matrix: the whole matrices, run in the normal build; the
# sanitizer build runs the slow-part files below instead (libav's own
# decoding, most of the matrix's time, is not instrumented by ASan)
test('core-media-matrix', media_matrix, suite: ['core', 'slow', 'whole-matrix'], env: test_env,
  timeout: 900)
# one file of the matrix per fix it led to, in the core suite (and valgrind);
# suite slow-part: the same program on the same file as core-media-matrix,
# so scripts/test.sh runs them only where the slow suite does not run
foreach c : [['opengop', 'h264-opengop.mp4'], ['mpeg-ps', 'mpeg2-interlaced.mpg'],
    ['avi-bframes', 'h264-bf.avi'], ['two-video', 'two-video.mp4'], ['cover', 'cover.mp4'],
    ['odd-size', 'odd-mpeg4.mp4'], ['alpha', 'prores-4444.mov']]
  test('core-media-other-' + c[0], media_matrix, args: [c[1]], suite: ['core', 'slow-part'],
    env: test_env, timeout: 120)
endforeach
# Damaged files (one packet zeroed, bits flipped, cut or lost; x265, x264,
# MPEG-4, MJPEG, open and closed GOP): a read gives the clean file's picture
# or an error naming the frame, never another picture. The core suite runs
# x265 and x264 closed GOP; the whole matrix is tests/bench's
# bench-media-damage (the same program without "quick").
media_damage = executable('test-core-media-damage', 'test_media_damage.c', 'media_damage_copy.c',
  include_directories: [test_inc, include_directories('../../../core/src/media')],
  link_with: media_test_util, dependencies: media_dep, c_args: media_test_args)
test('core-media-damage', media_damage, args: ['quick'], suite: 'core', env: test_env,
  timeout: 120)
