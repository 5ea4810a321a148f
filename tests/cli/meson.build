# cli tests: shell/python scripts driving armdyn-cli, suite: 'cli'
python3 = find_program('python3')

# core-dynamics
foreach mode : ['golden', 'errors']
  test('cli-invdyn-' + mode, python3,
    args: [files('test_invdyn.py'), armdyn_cli, mode],
    suite: 'cli', env: test_env)
endforeach
test('cli-demo', python3, args: [files('test_demo.py'), armdyn_cli],
  suite: 'cli', env: test_env)

# calibrate-reconstruct
test('cli-calibrate', find_program('test_calibrate.sh'),
  args: [armdyn_cli, meson.project_source_root()],
  suite: 'cli', env: test_env, timeout: 120)

# motion-analysis
foreach mode : ['chain', 'conformance', 'errors']
  test('cli-analyse-' + mode, python3,
    args: [files('test_analyse.py'), armdyn_cli, mode],
    suite: 'cli', env: test_env, timeout: 120)
endforeach

# database
test('cli-database', find_program('test_db_cli.sh'), args: [armdyn_cli],
  suite: 'cli', env: test_env, timeout: 60)
# (its demo store a copy of the tests' template, db-probe demo: cli-demo-videos
# checks demo-db's own store)
cli_demo_env = environment(demo_template_env)
cli_demo_env.set('LC_ALL', 'C.UTF-8')
test('cli-database-engine', find_program('test_db_engine.sh'), args: [armdyn_cli, db_probe],
  suite: 'cli', env: cli_demo_env, timeout: 120)

# video-tracking
test('cli-video', python3, args: [files('test_video.py'), armdyn_cli],
  suite: 'cli', env: test_env, timeout: 120)
# other systems' C3D/TRC files (BTKData) through convert and trial import
# (suite whole-matrix: the normal build only; under the sanitizers and
# valgrind the same readers read the same files whole in
# core-io-c3d_conformance and core-io-trc_conformance)
test('cli-conformance-markers', python3, args: [files('test_conformance_markers.py'),
    armdyn_cli], suite: ['cli', 'slow', 'whole-matrix'], env: test_env, timeout: 300)
# a phone's rotation tag: video info, video frame and track in the stored orientation
test('cli-video-rotation', python3, args: [files('test_video_rotation.py'), armdyn_cli],
  suite: 'cli', env: test_env, timeout: 120)

# results: armdyn-cli plot writes valid PNG, PDF and SVG files
test('cli-plot', python3, args: [files('test_plot.py'), armdyn_cli],
  suite: 'cli', env: test_env, timeout: 120)

# results (issue 13): analyse --summary S.json
test('cli-analyse-summary', python3,
  args: [files('test_summary.py'), armdyn_cli, meson.project_source_root()],
  suite: 'cli', env: test_env, timeout: 120)

# video-tracking: the demo store's videos and synth --video
test('cli-demo-videos', python3, args: [files('test_demo_videos.py'), armdyn_cli],
  suite: 'cli', env: test_env, timeout: 300)

test('cli-track', python3, args: [files('test_track.py'), armdyn_cli],
  suite: 'cli', env: test_env, timeout: 300)

# issue 10: markers per segment and the causes of excluded frames.
test('cli-analyse-markers', python3,
  args: [files('test_markers.py'), armdyn_cli, meson.project_source_root() / 'data/protocols/default.csv'],
  suite: 'cli', env: test_env, timeout: 120)

# issue 10: trial add|import --protocol FILE with a 12-marker cluster
test('cli-trial-protocol', python3,
  args: [files('test_trial_protocol.py'), armdyn_cli, meson.project_source_root() / 'data/protocols/default.csv'],
  suite: 'cli', env: test_env, timeout: 120)

# issue 10: moving shoulder, hand load, lab axes, time window
test('cli-analyse-real-trial', python3, args: [files('test_real_trial.py'), armdyn_cli],
  suite: 'cli', env: test_env, timeout: 120)

# issue 9: analyse warns on a static trial under 2 s
test('cli-analyse-static-warning', python3, args: [files('test_static_warning.py'), armdyn_cli],
  suite: 'cli', env: test_env, timeout: 60)

# video-tracking: track on synth --video's own videos against the renderer's
# truth: both cameras tracked together (track with two videos, --calib,
# --offset) on synth --video's lift, camera 1's hand re-acquired through
# camera 2; and each camera alone (cli-track-vlab's checks, on the same runs)
test('cli-track-vlab-pair', python3, args: [files('test_track_vlab_pair.py'), armdyn_cli],
  suite: ['cli', 'slow'], env: test_env, timeout: 600)

# uncertainty (issue 16): analyse --uncertainty N
test('cli-analyse-uncertainty', python3,
  args: [files('test_uncertainty.py'), armdyn_cli],
  suite: 'cli', env: test_env, timeout: 300)

# formats (issue 15): convert C3D/TRC/MOT/STO, analyse from C3D with --map
test('cli-convert', python3, args: [files('test_convert.py'), armdyn_cli],
  suite: 'cli', env: test_env, timeout: 120)
