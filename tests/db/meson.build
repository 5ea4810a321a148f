# db tests: no display; each program works in its own temporary folder.
db_tests = {
  'patient': files('test_patient.c'),
  'store': files('test_store.c'),
  'measure': files('test_measure.c'),
  'crash': files('test_crash.c'),
  'concurrency': files('test_concurrency.c'),
  'calibration-draft': files('test_calibration_draft.c'),
  'trial-settings': files('test_trial_settings.c'),
  'analysis-bands': files('test_analysis_bands.c'), # issue 16: the window's Analyse stores bands
  'trial-markers': files('test_trial_markers.c'),  # formats (issue 15)
  'protocol-many': files('test_protocol_many.c'),  # issue 10: more than 8 markers per segment
  'comma-locale': files('test_comma_locale.c'),  # look5: numbers in the store's texts under it_IT.UTF-8
  'lab-checks': files('test_lab_checks.c'),  # look5: analyse's lab warnings kept for the window
  'calibration-skipped': files('test_calibration_skipped.c'),  # look5: schema 10, skipped points
  'analysis-peak-bands': files('test_analysis_peak_bands.c'),  # issue 16: schema 11, scalar bands
}
# The tests that want a fresh demo store copy one made once per build
# (tests/demo_store.h; the template of tests/meson.build).
demo_env = demo_template_env
db_env = environment(demo_env)
db_env.set('LC_ALL', 'C.UTF-8')
if conformance_dir != ''
  db_env.set('ARMDYN_CONFORMANCE_DATA', conformance_dir)
endif
# Only db-analysis-bands checks the bands that the window's Analyse adds
# (200 Monte Carlo samples, 50 per source): the others analyse with 20
# (ARMDYN_UNC_SAMPLES, ad-trial-analyse.c), which were 85 % of
# db-real-trials' CPU (15.0 -> 2.4 s).
db_env_few = environment(demo_env)
db_env_few.set('LC_ALL', 'C.UTF-8')
db_env_few.set('ARMDYN_UNC_SAMPLES', '20')
if conformance_dir != ''
  db_env_few.set('ARMDYN_CONFORMANCE_DATA', conformance_dir)
endif
foreach name, src : db_tests
  test('db-' + name,
    executable('test-db-' + name, src, '../demo_store.c',
      include_directories: [test_inc, db_private_inc, config_inc],
      dependencies: [db_dep, thread_dep]),
    suite: 'db', env: name == 'analysis-bands' ? db_env : db_env_few, timeout: 60)
endforeach

# GIO's opens of the store in the process vs a second process (ad-db-guard.c)
test('db-foreign-open',
  executable('test-db-foreign-open', files('test_foreign_open.c'),
    include_directories: [test_inc, db_private_inc, config_inc],
    dependencies: [db_dep, dependency('gio-2.0')]),
  suite: 'db', env: db_env, timeout: 60)

# issue 10 (schema v9): the window's Analyse against armdyn-cli analyse, run as a program
real_env = environment()
real_env.set('LC_ALL', 'C.UTF-8')
real_env.set('ARMDYN_UNC_SAMPLES', '20')
real_env.set('ARMDYN_CLI', armdyn_cli.full_path())
real_env.set('ARMDYN_DEMO_TEMPLATE_DIR', demo_env['ARMDYN_DEMO_TEMPLATE_DIR'])
real_env.set('ARMDYN_DEMO_KEY', demo_env['ARMDYN_DEMO_KEY'])
test('db-real-trials',
  executable('test-db-real-trials', files('test_real_trials.c', '../demo_store.c'),
    include_directories: [test_inc, db_private_inc, config_inc],
    dependencies: [db_dep, thread_dep]),
  suite: ['db', 'slow'], env: real_env, depends: armdyn_cli, timeout: 120)
