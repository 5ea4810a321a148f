project('armdyn', 'c',
  version: '0.1.0',
  license: 'GPL-3.0-or-later',
  meson_version: '>= 1.0',
  default_options: [
    'c_std=c11',
    'warning_level=3',
    'werror=true',
    'buildtype=debugoptimized',
  ])

# Application id: the GtkApplication id, the GResource base path, the
# GSettings schema id and the desktop/metainfo file names all derive from it.
app_id = 'org.armdyn.ArmDyn'
app_resource_path = '/org/armdyn/ArmDyn'

cc = meson.get_compiler('c')
add_project_arguments(
  cc.get_supported_arguments([
    '-D_POSIX_C_SOURCE=200809L',
    '-Wshadow', '-Wstrict-prototypes', '-Wmissing-prototypes',
    '-Wformat=2', '-Wno-unused-parameter', '-Wvla',
    '-Wdouble-promotion',
  ]),
  language: 'c')

m_dep = cc.find_library('m', required: true)
lapacke_dep = dependency('lapacke')
lapack_dep = dependency('lapack')
thread_dep = dependency('threads')

conformance_dir = get_option('conformance_data')

# config.h for the GLib/GTK layers and the programs (never for core/).
conf = configuration_data()
conf.set_quoted('APP_ID', app_id)
conf.set_quoted('APP_RESOURCE_PATH', app_resource_path)
conf.set_quoted('GETTEXT_PACKAGE', meson.project_name())
conf.set_quoted('LOCALEDIR', get_option('prefix') / get_option('localedir'))
conf.set_quoted('PACKAGE_VERSION', meson.project_version())
conf.set_quoted('PKGDATADIR', get_option('prefix') / get_option('datadir') / meson.project_name())
conf.set_quoted('SOURCE_DATADIR', meson.project_source_root() / 'data')
configure_file(output: 'config.h', configuration: conf)
config_inc = include_directories('.')

subdir('core')
subdir('db')
subdir('ui')
subdir('data')
subdir('app')
subdir('po')
subdir('tests')
