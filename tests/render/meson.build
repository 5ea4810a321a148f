# render tests: the GTK-free renderer into image surfaces, no display
# (suite 'render').
test_render = executable('test-render', 'test-render.c',
  include_directories: test_inc,
  dependencies: [render_dep],
  install: false)
test('render', test_render, env: test_env, suite: 'render', timeout: 60)

# The report's page flow: headings kept with what follows (suite 'render').
test_report_flow = executable('test-report-flow', 'test-report-flow.c',
  include_directories: test_inc,
  dependencies: [report_render_dep],
  install: false)
test('report-flow', test_report_flow, env: test_env, suite: 'render', timeout: 60)
