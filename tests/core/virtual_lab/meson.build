# video-tracking: the virtual lab's rendered scenes and videos (vlab_scene.h,
# vlab_film.h, vlab_video.h), measured on the decoded files.
test('core-vlab-scene',
  executable('test-core-vlab-scene', 'test_vlab_scene.c',
    include_directories: test_inc, dependencies: core_dep),
  suite: 'core', env: test_env)
test('core-vlab-video',
  executable('test-core-vlab-video', 'test_vlab_video.c',
    include_directories: test_inc, dependencies: vlab_video_dep),
  suite: 'core', env: test_env, timeout: 300)
test('core-vlab-visibility',
  executable('test-core-vlab-visibility', 'test_vlab_visibility.c',
    include_directories: test_inc, dependencies: core_dep),
  suite: 'core', env: test_env, timeout: 120)
