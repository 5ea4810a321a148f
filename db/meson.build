# db/: the SQLite store, the only code that speaks SQL (DESIGN §2).
# GLib + SQLite; one module per aggregate; public headers in include/.
db_inc = include_directories('include')
glib_dep = dependency('glib-2.0', version: '>= 2.74')
sqlite_dep = dependency('sqlite3', version: '>= 3.40')

# Until the implementation lands in the next commit the dependency only
# carries the headers.
db_dep = declare_dependency(
  include_directories: db_inc,
  dependencies: [glib_dep, sqlite_dep])
