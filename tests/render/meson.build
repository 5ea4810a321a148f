# render tests: the GTK-free renderer into image surfaces, no display
# (suite 'render').
test_render = executable('test-render', 'test-render.c',
  include_directories: test_inc,
  dependencies: [render_dep],
  install: false)
test('render', test_render, env: test_env, suite: 'render', timeout: 60)
