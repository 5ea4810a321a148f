# core anthropometry tests (sim branch): Table II, published fractions,
# conformance against the public tables, bad input.
foreach name : ['anthropometry', 'anthropometry_tables']
  test('core-anthropometry-' + name,
    executable('test-core-anthropometry-' + name, 'test_' + name + '.c',
      include_directories: test_inc, dependencies: core_dep),
    suite: 'core', env: test_env)
endforeach
