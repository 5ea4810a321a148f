foreach name : ['csv', 'trc', 'calib_ini', 'points', 'io_robust', 'comma_locale']
  test('core-io-' + name,
    executable('test-core-io-' + name, 'test_' + name + '.c',
      include_directories: test_inc, dependencies: core_dep,
      c_args: '-DARMDYN_SOURCE_DIR="' + meson.project_source_root() + '"'),
    suite: 'core', env: test_env)
endforeach
# core-dynamics: the K.csv reader
test('core-io-kinematics-csv',
  executable('test-core-io-kinematics-csv', 'test_kinematics_csv.c',
    include_directories: test_inc, dependencies: core_dep),
  suite: 'core', env: test_env)
# formats (#15): C3D and TRC conformance (BTKData), round trips and broken files
foreach name : ['c3d_conformance', 'trc_conformance', 'c3d_roundtrip', 'markers', 'mot']
  test('core-io-' + name.underscorify(),
    executable('test-core-io-' + name, 'test_' + name + '.c',
      include_directories: test_inc, dependencies: core_dep),
    suite: 'core', env: test_env)
endforeach
