# Benchmarks: separate executables that print figures; they are not tests.
# Build them with `ninja -C build benchmarks` and run e.g. build/tests/bench/bench-invdyn.
# Each area appends its executables to bench_targets.
bench_targets = []

# core-dynamics
bench_targets += executable('bench-invdyn', 'bench_invdyn.c',
  include_directories: [test_inc, include_directories('../core/dynamics')],
  dependencies: core_dep)
bench_targets += executable('bench-simulate', 'bench_simulate.c', dependencies: core_dep)

# calibrate-reconstruct
bench_targets += executable('bench-dlt', 'bench_dlt.c', dependencies: core_dep)

# motion-analysis
bench_targets += executable('bench-motion', 'bench_motion.c',
  include_directories: test_inc, dependencies: core_dep)

# database
bench_targets += executable('bench-db', 'bench_db.c',
  include_directories: [db_private_inc, config_inc],
  dependencies: [db_dep, m_dep])

# app-shell

if bench_targets.length() > 0
  alias_target('benchmarks', bench_targets)
endif
