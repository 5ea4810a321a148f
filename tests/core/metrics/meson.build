# core metrics tests (issue 13): hull, reach speed and SPARC, external
# load, norms, car controls. suite: 'core'.
metrics_c_args = ['-DAD_SOURCE_DATADIR="@0@"'.format(meson.project_source_root() / 'data')]
foreach name : ['workspace', 'reach', 'ext_load', 'norms', 'controls', 'power', 'analysis_load']
  test('core-metrics-' + name,
    executable('test-core-metrics-' + name, 'test_' + name + '.c',
      include_directories: test_inc, dependencies: core_dep, c_args: metrics_c_args),
    suite: 'core', env: test_env)
endforeach
