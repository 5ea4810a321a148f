# cli tests: shell/python scripts driving armdyn-cli, suite: 'cli'
