# ui/: GTK 3 widgets and windows of the armdyn application (DESIGN §2).
# A static library so that app/gui/main.c stays thin and the tests link the
# same code; the GResource (templates, CSS, icon) is compiled into it, so it
# is linked whole.
gnome = import('gnome')
gtk_dep = dependency('gtk+-3.0', version: '>= 3.24')

# app-shell
ui_resources = gnome.compile_resources('ad-resources',
  '../data/org.armdyn.ArmDyn.gresource.xml',
  source_dir: '../data',
  c_name: 'ad_resources')

ui_sources = files(
  'ad-application.c',
  'ad-format.c',
  'ad-message.c',
  'ad-patient-dialog.c',
  'ad-patient-list.c',
  'ad-patient-page.c',
  'ad-preferences.c',
  'ad-session-dialog.c',
  'ad-session-page.c',
  'ad-session-state.c',
  'ad-window.c',
  'ad-worker-bar.c',
)

# The generated resource bundle is one long string literal: pedantic C
# warns about its length, so it builds apart with that one warning off.
ui_resources_lib = static_library('armdyn-ui-resources', ui_resources,
  c_args: ['-Wno-overlength-strings'],
  dependencies: [gtk_dep],
  install: false)

ui_lib = static_library('armdyn-ui', ui_sources, ui_resources[1],
  include_directories: config_inc,
  c_args: ['-DG_LOG_DOMAIN="armdyn"',
           '-DGLIB_VERSION_MIN_REQUIRED=GLIB_VERSION_2_74',
           '-DGDK_VERSION_MIN_REQUIRED=GDK_VERSION_3_24'],
  dependencies: [gtk_dep, db_dep],
  install: false)

ui_dep = declare_dependency(
  link_whole: [ui_lib, ui_resources_lib],
  include_directories: include_directories('.'),
  dependencies: [gtk_dep, db_dep])
