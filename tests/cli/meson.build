# cli tests: shell/python scripts driving armdyn-cli, suite: 'cli'

# database
test('cli-database', find_program('test_db_cli.sh'), args: [armdyn_cli],
  suite: 'cli', env: test_env, timeout: 60)
