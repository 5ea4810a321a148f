# app/: the two programs. Thin mains over the libraries below them.
cli_sources = files(
  'cli/main.c',
  'cli/cli-util.c',
  'cli/cmd-demo.c',
)
cli_deps = [core_dep]

armdyn_cli = executable('armdyn-cli', cli_sources,
  dependencies: cli_deps,
  install: true)
