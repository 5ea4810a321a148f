# uncertainty (issue 16): Monte Carlo bands, anthropometric spread.
unc_test_args = ['-DAD_DATA_DIR="' + meson.project_source_root() / 'data' + '"']
# The coverage matrix runs thousands of analyses: also in suite `slow`, so
# that the valgrind run can leave it out.
unc_coverage_exe = executable('test-core-unc-coverage', 'test_unc_coverage.c',
    include_directories: test_inc, dependencies: core_dep, c_args: unc_test_args)
test('core-unc-coverage', unc_coverage_exe,
  suite: ['core', 'slow'], env: test_env, timeout: 300)

# The static trial's part on 128 static trials (the 3 mm conditions; suite
# slow: not under valgrind; the sanitizers run its quick variant,
# ARMDYN_UNC_QUICK).
test('core-unc-static',
  executable('test-core-unc-static', 'test_unc_static.c',
    include_directories: [test_inc, include_directories('../../../core/src/uncertainty')], dependencies: core_dep, c_args: unc_test_args),
  suite: ['core', 'slow'], env: test_env, timeout: 300)

test('core-unc-basics',
  executable('test-core-unc-basics', 'test_unc_basics.c',
    include_directories: test_inc, dependencies: core_dep, c_args: unc_test_args),
  suite: 'core', env: test_env)
# The pixel input's coverage matrix (suite whole-matrix: run in the normal
# build only; under the sanitizers db-analysis-bands runs the same Monte
# Carlo on the demo store's clicked pixels, 2 cameras, in a quarter of its
# 96 s of ASan time).
test('core-unc-coverage-2d',
  executable('test-core-unc-coverage-2d', 'test_unc_2d.c',
    include_directories: test_inc, dependencies: core_dep, c_args: unc_test_args),
  suite: ['core', 'slow', 'whole-matrix'], env: test_env, timeout: 300)
test('core-unc-linear-held',
  executable('test-core-unc-linear-held', 'test_unc_linear_held.c',
    include_directories: [test_inc, include_directories('../../../core/src/uncertainty')], dependencies: core_dep, c_args: unc_test_args),
  suite: 'core', env: test_env)
test('core-unc-model-base',
  executable('test-core-unc-model-base', 'test_unc_model_base.c',
    include_directories: [test_inc, include_directories('../../../core/src/uncertainty')], dependencies: core_dep, c_args: unc_test_args),
  suite: 'core', env: test_env)
# The linearised RTS samples against the whole analysis (issue 16,
# rts_nominal_levels 3; with part 4 0.75 s CPU (unc16), 1.0 s at load 15): suite slow, so not under valgrind (about
# 20 s there); the sanitizers run ARMDYN_UNC_QUICK.
test('core-unc-rts-linear',
  executable('test-core-unc-rts-linear', 'test_unc_rts_linear.c',
    include_directories: [test_inc, include_directories('../../../core/src/uncertainty')], dependencies: core_dep, c_args: unc_test_args),
  suite: ['core', 'slow'], env: test_env)
# The samples' batched normal draws against ad_rng_gauss (mc_draws.c; cheap).
test('core-unc-draws',
  executable('test-core-unc-draws', 'test_unc_draws.c',
    include_directories: [test_inc, include_directories('../../../core/src/uncertainty')], dependencies: core_dep, c_args: unc_test_args),
  suite: 'core', env: test_env)
# The band of a car control's demand / capacity (control_band.c; cheap);
# its 2000-draw convergence check in suite slow (9 s under valgrind).
unc_control_band_exe = executable('test-core-unc-control-band', 'test_unc_control_band.c',
    include_directories: test_inc, dependencies: core_dep, c_args: unc_test_args)
test('core-unc-control-band', unc_control_band_exe, suite: 'core', env: test_env)
test('core-unc-control-band-converge', unc_control_band_exe, args: ['converge'],
  suite: ['core', 'slow'], env: test_env)
