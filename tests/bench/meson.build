# Benchmarks: separate executables that print figures; they are not tests.
# Build them with `ninja -C build benchmarks` and run e.g. build/tests/bench/bench-invdyn.
# None is built by default: CI (normal and ASan trees) does not compile them.
# Each area appends its executables to bench_targets.
bench_targets = []

# core-dynamics
bench_targets += executable('bench-invdyn', 'bench_invdyn.c',
  include_directories: [test_inc, include_directories('../core/dynamics')],
  dependencies: core_dep,
  build_by_default: false)
bench_targets += executable('bench-simulate', 'bench_simulate.c', dependencies: core_dep,
  build_by_default: false)

# calibrate-reconstruct
bench_targets += executable('bench-dlt', 'bench_dlt.c', dependencies: core_dep,
  build_by_default: false)

# motion-analysis
bench_targets += executable('bench-motion', 'bench_motion.c',
  include_directories: test_inc, dependencies: core_dep,
  build_by_default: false)
bench_targets += executable('bench-kinematics', 'bench_kinematics.c',
  include_directories: test_inc, dependencies: core_dep,
  build_by_default: false)
bench_targets += executable('bench-kinematics-seeds', 'bench_kinematics_seeds.c',
  include_directories: test_inc, dependencies: core_dep,
  build_by_default: false)
bench_targets += executable('bench-kinematics-matrix', 'bench_kinematics_matrix.c',
  'bench_kinematics_motions.c', 'bench_kinematics_matrix_means.c',
  include_directories: test_inc, dependencies: core_dep,
  build_by_default: false)
# issue 10: the pose stage with 3 and 4 markers per segment
bench_targets += executable('bench-markers', 'bench_markers.c',
  include_directories: test_inc, dependencies: core_dep,
  build_by_default: false)

# formats (issue 15): reading a 10-minute, 60-marker, 200 Hz C3D, MB/s vs the disk
bench_targets += executable('bench-c3d', 'bench_c3d.c', dependencies: core_dep,
  build_by_default: false)

# video-tracking: tracking frames per second, clicks needed
bench_targets += executable('bench-track', 'bench_track.c',
  include_directories: test_inc, dependencies: core_dep,
  build_by_default: false)

# database
bench_targets += executable('bench-db', 'bench_db.c',
  include_directories: [db_private_inc, config_inc],
  dependencies: [db_dep, m_dep],
  build_by_default: false)

# app-shell: start to usable window, and patient search among 100 000
# (run under xvfb-run: build/tests/bench/bench-app-startup).
bench_app_startup = executable('bench-app-startup', 'bench-app-startup.c',
  include_directories: config_inc,
  c_args: ['-DBUILD_ROOT="@0@"'.format(meson.project_build_root())],
  dependencies: [ui_dep],
  build_by_default: false,
  install: false)
bench_targets += bench_app_startup

# report: the PDF report of the demo session (goal <= 1 s)
bench_targets += executable('bench-report', 'bench_report.c',
  dependencies: [report_render_dep],
  build_by_default: false)

# results: redraw of a 10-minute trial's plot (goal <= 16 ms)
bench_targets += executable('bench-render', 'bench_render.c', dependencies: render_dep,
  build_by_default: false)

# video-tracking: decoding, random access, the frame cache
bench_targets += executable('bench-media', 'bench_media.c', dependencies: media_dep,
  build_by_default: false)
# video-tracking: seeks in open-GOP H.264 with a single IDR (recovery points)
bench_targets += executable('bench-media-opengop', 'bench_media_opengop.c',
  dependencies: media_dep, build_by_default: false)

# video-tracking: the damage matrix (every codec, damage and packet: good /
# refused / wrong reads; the core suite's core-media-damage runs a part)
bench_targets += executable('bench-media-damage',
  files('../core/media/test_media_damage.c', '../core/media/media_damage_copy.c'),
  include_directories: [test_inc, include_directories('../../core/src/media')],
  link_with: media_test_util, dependencies: media_dep, c_args: media_test_args,
  build_by_default: false)

# results (issue 13): metrics of a 10 s trial
bench_targets += executable('bench-metrics', 'bench_metrics.c', dependencies: core_dep,
  build_by_default: false)

# video-tracking: rendering and encoding the virtual lab's videos
bench_targets += executable('bench-vlab-video', 'bench_vlab_video.c',
  dependencies: vlab_video_dep,
  build_by_default: false)

# calibration-digitiser: clicks per marker-frame on the demo trial, 1080p frame
# step latency (run under xvfb-run: build/tests/bench/bench-digitiser).
bench_targets += executable('bench-digitiser', 'bench-digitiser.c', 'bench-digitiser-step.c',
  'bench-digitiser-util.c', 'bench-digitiser-tech.c', 'bench-digitiser-why.c',
  include_directories: [config_inc, include_directories('../../ui/digitiser')],
  dependencies: [ui_dep],
  build_by_default: false,
  install: false)

# calibration-digitiser: frame step of the video view widget at 1080p
# (run under xvfb-run: build/tests/bench/bench-video-view).
bench_targets += executable('bench-video-view', 'bench-video-view.c',
  include_directories: config_inc,
  dependencies: [ui_dep],
  build_by_default: false,
  install: false)

# calibration-digitiser: where a 1080p step's time goes in the view's worker.
bench_targets += executable('bench-frame-source', 'bench-frame-source.c',
  include_directories: [config_inc, include_directories('../../ui/widgets')],
  dependencies: [ui_dep],
  build_by_default: false,
  install: false)

# uncertainty (issue 16): 1000 Monte Carlo samples of a 10 s trial
# issues 9 and 16: every number of two analyses and a Monte Carlo, to compare builds
bench_targets += executable('bench-speed-check', 'bench_speed_check.c',
  include_directories: test_inc, dependencies: core_dep,
  build_by_default: false)
# issue 9: every number of five rts analyses, to compare builds of the rts path
bench_targets += executable('bench-rts-check', 'bench_rts_check.c',
  include_directories: test_inc, dependencies: core_dep,
  build_by_default: false)
# issue 9: the time of the rts kinematics, its stages and page faults
bench_targets += executable('bench-rts-speed', 'bench_rts_speed.c',
  include_directories: [test_inc, include_directories('../../core/src/kinematics')],
  dependencies: core_dep,
  build_by_default: false)
bench_targets += executable('bench-uncertainty', 'bench_uncertainty.c',
  include_directories: [test_inc, include_directories('../core/uncertainty')], dependencies: core_dep,
  build_by_default: false,
  install: false)

# issue 9: the matrix's worst cells taken apart (metric, measurement, truth)
bench_targets += executable('bench-kinematics-matrix-cells', 'bench_kinematics_matrix_cells.c',
  'bench_kinematics_matrix_experiments.c', 'bench_kinematics_motions.c',
  'bench_kinematics_static_length.c', 'bench_kinematics_rts_oracle.c',
  'bench_kinematics_loss_cause.c',
  include_directories: test_inc, dependencies: core_dep,
  build_by_default: false)

# uncertainty (issue 16): the first-order method against Monte Carlo
bench_targets += executable('bench-unc-linear', 'bench_unc_linear.c',
  include_directories: [test_inc, include_directories('../core/uncertainty')],
  dependencies: core_dep,
  build_by_default: false)

# uncertainty (issue 16): the true error split by source against each source's band
bench_targets += executable('bench-unc-cause', 'bench_unc_cause.c',
  include_directories: [test_inc, include_directories('../core/uncertainty', '../../core/src/uncertainty')], dependencies: core_dep,
  build_by_default: false)
# uncertainty (issue 16): the markers' true bias against the smoothing's and the RTS bias term
bench_targets += executable('bench-unc-bias', 'bench_unc_bias.c',
  include_directories: [test_inc, include_directories('../core/uncertainty', '../../core/src/uncertainty')], dependencies: core_dep,
  build_by_default: false)
# uncertainty (issue 16): the static trial's part, step by step, samples against realisations
bench_targets += executable('bench-unc-static', 'bench_unc_static.c',
  include_directories: [test_inc, include_directories('../core/uncertainty', '../../core/src/uncertainty')], dependencies: core_dep,
  build_by_default: false)

if bench_targets.length() > 0
  alias_target('benchmarks', bench_targets)
endif
