# core motion tests: test(..., suite: 'core')
foreach name : ['smooth', 'smooth_conformance', 'pose']
  test('core-motion-' + name,
    executable('test-core-motion-' + name, 'test_' + name + '.c',
      include_directories: test_inc, dependencies: core_dep),
    suite: 'core', env: test_env)
endforeach
