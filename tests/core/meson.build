core_tests = {
  'csv': files('test_csv.c'),
}
foreach name, src : core_tests
  exe = executable('test-core-' + name, src,
    include_directories: test_inc,
    dependencies: core_dep)
  test('core-' + name, exe, suite: 'core', env: test_env)
endforeach
