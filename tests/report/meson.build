# report (issue 14): the printed report. The CLI's PDF is checked with
# poppler's tools (suite 'cli'); the Report screen and its print operation
# under Xvfb are in tests/ui (suite 'ui').
report_test_env = environment(demo_template_env)  # (db-probe demo: the demo store's copy)
report_test_env.set('LC_ALL', 'C.UTF-8')
report_test_env.set('ARMDYN_LOCALEDIR', meson.project_build_root() / 'po')
test('cli-report', find_program('python3'),
  args: [files('test_report_cli.py'), armdyn_cli, meson.project_source_root(), db_probe],
  env: report_test_env, suite: 'cli', timeout: 120)

# A line never breaks between a number and its unit, in a paragraph or a
# table cell (suite 'render': the page flow alone, no display, no store).
test_report_units = executable('test-report-units', 'test-report-units.c',
  include_directories: test_inc,
  dependencies: [report_render_dep],
  install: false)
test('report-units', test_report_units, env: test_env, suite: 'render', timeout: 30)

# The band of a car control's demand / capacity in the report and the
# results screen (issue 16): by hand against stored per-frame bands.
test_report_control_band = executable('test-report-control-band', 'test-report-control-band.c',
  include_directories: test_inc,
  dependencies: [report_render_dep],
  install: false)
test('report-control-band', test_report_control_band, env: test_env, suite: 'render', timeout: 30)

# The cameras seeing each static marker, counted once in the store for the
# readiness and the report's fewest frames of two views (look21): by hand on
# a protocol whose marker indices are 3, 5, 9.
test_report_points = executable('test-report-points', 'test-report-points.c',
  include_directories: test_inc,
  dependencies: [report_render_dep],
  install: false)
test('report-points', test_report_points, env: test_env, suite: 'render', timeout: 30)
