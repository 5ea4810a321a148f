# tests/: one folder per layer; each defines its executables and registers
# them with test(..., suite: '<layer>'). Conformance tests read the folder
# named by ARMDYN_CONFORMANCE_DATA and exit 77 (skip) when it is unset.
test_inc = include_directories('.')
test_env = environment()
if conformance_dir != ''
  test_env.set('ARMDYN_CONFORMANCE_DATA', conformance_dir)
endif
test_env.set('LC_ALL', 'C.UTF-8')
# The demo store made once per build and copied (tests/demo_store.h: db-probe
# demo, the db and UI tests), one template for the db, UI, CLI and report
# tests; keyed on what it is made from: armdyn-cli, which links the whole
# demo (the db library, the virtual lab's renderer and the video writer),
# and the sources that make and copy it (demo_store.c, db-probe.c): a
# rebuilt or edited one makes a new template.
demo_template_env = {'ARMDYN_DEMO_TEMPLATE_DIR': meson.current_build_dir() / 'demo-templates',
                     'ARMDYN_DEMO_KEY': ':'.join([armdyn_cli.full_path(),
                       meson.current_source_dir() / 'demo_store.c',
                       meson.current_source_dir() / 'demo_store.h',
                       meson.current_source_dir() / 'ui' / 'db-probe.c'])}

subdir('core')
subdir('db')
subdir('render')
subdir('ui')  # (before cli: cli-database-engine copies the demo store with db-probe)
subdir('cli')
subdir('report')
subdir('bench')
subdir('fuzz')
