# core motion tests: test(..., suite: 'core')
motion_test_args = ['-DAD_DATA_DIR="' + meson.project_source_root() / 'data' + '"']
foreach name : ['smooth', 'smooth_conformance', 'pose', 'static_trial', 'kinematics_raw', 'arm_trial', 'vlab_end_to_end', 'kinematics_fit', 'linalg_motion', 'smooth_gaps', 'analysis_flags', 'markers', 'many_markers', 'score', 'thorax', 'shared_workspace', 'smooth_at']
  test('core-motion-' + name,
    executable('test-core-motion-' + name, 'test_' + name + '.c',
      include_directories: test_inc, dependencies: core_dep, c_args: motion_test_args),
    suite: 'core', env: test_env)
endforeach

# issue 9: the default against raw on independent trials (about a second;
# also in suite `slow` so that a valgrind run can leave it out).
test('core-motion-default_vs_raw',
  executable('test-core-motion-default_vs_raw', 'test_default_vs_raw.c',
    include_directories: test_inc, dependencies: core_dep, c_args: motion_test_args),
  suite: ['core', 'slow'], env: test_env)

# The consistent path's chain (private header of core/src/kinematics).
test('core-motion-kinematics_chain',
  executable('test-core-motion-kinematics_chain', 'test_kinematics_chain.c',
    include_directories: [test_inc, include_directories('../../../core/src/kinematics')],
    dependencies: core_dep, c_args: motion_test_args),
  suite: 'core', env: test_env)

# issue 9: the joint-space Kalman / RTS kinematics against the virtual
# lab's truth (well under 2 s).
test('core-motion-kinematics_rts',
  executable('test-core-motion-kinematics_rts', 'test_kinematics_rts.c',
    include_directories: test_inc, dependencies: core_dep, c_args: motion_test_args),
  suite: 'core', env: test_env)

# issue 9: the RTS kinematics' filter and backward pass (private header)
# against a textbook dense RTS smoother, and its segmented long-trial run.
test('core-motion-rts_filter',
  executable('test-core-motion-rts_filter', 'test_rts_filter.c',
    include_directories: [test_inc, include_directories('../../../core/src/kinematics')],
    dependencies: core_dep, c_args: motion_test_args),
  suite: 'core', env: test_env)

# issue 9: the RTS kinematics' AVX2 kernels against the SSE2 ones (the same bits).
test('core-motion-rts_simd',
  executable('test-core-motion-rts_simd', 'test_rts_simd.c',
    include_directories: [test_inc, include_directories('../../../core/src/kinematics')],
    dependencies: core_dep, c_args: motion_test_args),
  suite: 'core', env: test_env)

# issue 9: the RTS kinematics' likelihood search (private header) against a
# plain scalar Kalman filter's likelihood over a dense grid of cut-offs.
test('core-motion-rts_noise',
  executable('test-core-motion-rts_noise', 'test_rts_noise.c',
    include_directories: [test_inc, include_directories('../../../core/src/kinematics')],
    dependencies: core_dep, c_args: motion_test_args),
  suite: 'core', env: test_env)

# issue 9: the scalar filters' prediction and adjoint in Taylor units (private
# header, the Ruffini–Horner shift) against explicit matrix products.
test('core-motion-rts_taylor',
  executable('test-core-motion-rts_taylor', 'test_rts_taylor.c',
    include_directories: [test_inc, include_directories('../../../core/src/kinematics')],
    dependencies: core_dep, c_args: motion_test_args),
  suite: 'core', env: test_env)

# issue 9: the rts kinematics' per-frame angles unwrapped (2 px, 2 cm clusters).
test('core-motion-rts_unwrap',
  executable('test-core-motion-rts_unwrap', 'test_rts_unwrap.c',
    include_directories: test_inc, dependencies: core_dep, c_args: motion_test_args),
  suite: 'core', env: test_env)

# issue 9: the default (rts) on a reach that stops dead and holds (0.25 s
# CPU; also in suite `slow` so that the valgrind run, 16 s there, leaves it out).
test('core-motion-abrupt_stop',
  executable('test-core-motion-abrupt_stop', 'test_abrupt_stop.c',
    include_directories: test_inc, dependencies: core_dep, c_args: motion_test_args),
  suite: ['core', 'slow'], env: test_env)

# issue 9: the warning on a short static trial (AdAnalysis.static_short).
test('core-motion-static_length',
  executable('test-core-motion-static_length', 'test_static_length.c',
    include_directories: test_inc, dependencies: core_dep, c_args: motion_test_args),
  suite: 'core', env: test_env)

# issue 9: the accuracy matrix's per-joint error measure (tests/joint_metric.h).
test('core-motion-joint_metric',
  executable('test-core-motion-joint_metric', 'test_joint_metric.c',
    include_directories: test_inc, dependencies: core_dep, c_args: motion_test_args),
  suite: 'core', env: test_env)

# issue 9: the RTS kinematics' process noise that varies over the trial
# (private header) on draws of its own model with a known burst of noise.
test('core-motion-rts_local_noise',
  executable('test-core-motion-rts_local_noise', 'test_rts_local_noise.c',
    include_directories: [test_inc, include_directories('../../../core/src/kinematics')],
    dependencies: core_dep, c_args: motion_test_args),
  suite: 'core', env: test_env)

# issue 9: the rts kinematics' per-frame fits (private header) against a
# full Gauss–Newton fit done in the test (1 and 3 mm, 2 cm clusters, markers
# missing, a fast reach; about 0.01 s).
test('core-motion-rts_measure',
  executable('test-core-motion-rts_measure', 'test_rts_measure.c',
    include_directories: [test_inc, include_directories('../../../core/src/kinematics')],
    dependencies: core_dep, c_args: motion_test_args),
  suite: 'core', env: test_env)

# issue 9: after an analysis the allocator keeps what it frees (memory.h):
# 4 MB of 64 kB blocks taken a second time touch no fresh pages (961 before;
# about 0.05 s).
test('core-motion-memory_keep',
  executable('test-core-motion-memory_keep', 'test_memory_keep.c',
    include_directories: test_inc, dependencies: core_dep, c_args: motion_test_args),
  suite: 'core', env: test_env)
