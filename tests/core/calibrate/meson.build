# core calibrate tests: test(..., suite: 'core')
foreach name : ['dlt', 'dlt_conformance', 'vlab', 'calib_solve']
  test('core-calibrate-' + name,
    executable('test-core-calibrate-' + name, 'test_' + name + '.c',
      include_directories: test_inc, dependencies: core_dep),
    suite: 'core', env: test_env)
endforeach
