foreach name : ['csv', 'trc']
  test('core-io-' + name,
    executable('test-core-io-' + name, 'test_' + name + '.c',
      include_directories: test_inc, dependencies: core_dep),
    suite: 'core', env: test_env)
endforeach
