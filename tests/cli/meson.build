# cli tests: shell/python scripts driving armdyn-cli, suite: 'cli'
# calibrate-reconstruct
test('cli-calibrate', find_program('test_calibrate.sh'),
  args: [armdyn_cli, meson.project_source_root()],
  suite: 'cli', env: test_env, timeout: 120)
