# data/: see DESIGN §2. Each area adds its own files under its marker.
i18n = import('i18n')
gnome = import('gnome')

# app-shell: GSettings schema, desktop entry, AppStream metainfo, icon.
# (The .ui templates, CSS and help overlay are compiled into the ui library
# by ui/meson.build from org.armdyn.ArmDyn.gresource.xml.)
install_data('org.armdyn.ArmDyn.gschema.xml',
  install_dir: get_option('datadir') / 'glib-2.0' / 'schemas')
# Compiled in the build folder so that tests and scripts/run.sh can use
# GSETTINGS_SCHEMA_DIR=<build>/data before anything is installed.
app_schemas = gnome.compile_schemas(depend_files: 'org.armdyn.ArmDyn.gschema.xml')

desktop_file = i18n.merge_file(
  input: 'org.armdyn.ArmDyn.desktop.in',
  output: 'org.armdyn.ArmDyn.desktop',
  type: 'desktop',
  po_dir: meson.project_source_root() / 'po',
  install: true,
  install_dir: get_option('datadir') / 'applications')

metainfo_file = i18n.merge_file(
  input: 'org.armdyn.ArmDyn.metainfo.xml.in',
  output: 'org.armdyn.ArmDyn.metainfo.xml',
  po_dir: meson.project_source_root() / 'po',
  install: true,
  install_dir: get_option('datadir') / 'metainfo')

install_data('icons/hicolor/scalable/apps/org.armdyn.ArmDyn.svg',
  install_dir: get_option('datadir') / 'icons' / 'hicolor' / 'scalable' / 'apps')

desktop_validate = find_program('desktop-file-validate', required: false)
if desktop_validate.found()
  test('desktop-file-validate', desktop_validate, args: [desktop_file],
    suite: 'ui')
endif
appstream_util = find_program('appstream-util', required: false)
if appstream_util.found()
  test('appstream-util-validate', appstream_util,
    args: ['validate-relax', '--nonet', metainfo_file],
    suite: 'ui')
endif
# AppStream's own validator too (what software centres run); --no-net: no
# screenshot or URL is fetched.
appstreamcli = find_program('appstreamcli', required: false)
if appstreamcli.found()
  test('appstreamcli-validate', appstreamcli,
    args: ['validate', '--no-net', metainfo_file],
    suite: 'ui')
endif
glib_compile_schemas = find_program('glib-compile-schemas', required: false)
if glib_compile_schemas.found()
  test('gschema-strict', glib_compile_schemas,
    args: ['--strict', '--dry-run', meson.current_source_dir()],
    suite: 'ui')
endif

gnome.post_install(
  glib_compile_schemas: true,
  gtk_update_icon_cache: true,
  update_desktop_database: true)

# calibrate-reconstruct: calibration cube definitions
install_data('cubes/cube-1m.csv', install_dir: get_option('datadir') / meson.project_name() / 'cubes')

# motion-analysis (protocols/)
install_data('protocols/default.csv', 'protocols/clusters-thorax.csv',
  install_dir: get_option('datadir') / meson.project_name() / 'protocols')

# results (issue 13): normative moments and the car-control library
install_data('norms/isometric.csv', 'norms/factors.csv',
  install_dir: get_option('datadir') / meson.project_name() / 'norms')
install_data('controls/compact-car.csv',
  install_dir: get_option('datadir') / meson.project_name() / 'controls')

# core-dynamics (tables)
