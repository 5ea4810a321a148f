# db/: the SQLite store, the only code that speaks SQL (DESIGN §2).
# GLib + SQLite; one module per aggregate; public headers in include/.
db_inc = include_directories('include')
db_private_inc = include_directories('src')
glib_dep = dependency('glib-2.0', version: '>= 2.74')
sqlite_dep = dependency('sqlite3', version: '>= 3.40')

db_sources = files(
  'src/ad-db.c',       # open, migrations driver, close
  'src/ad-db-guard.c', # the store's locks safe from the process's own opens (GIO)
  'src/ad-db-check.c', # integrity checks, backup, verify, restore
  'src/ad-db-helpers.c', # shared helpers: errors, statements, transactions, audit
  'src/ad-schema.c',   # the schema of every version: steps 1-5, the list of all
  'src/ad-schema-v6-v9.c', # schema steps 6-9 (SQL kept verbatim)
  'src/ad-schema-v10.c',   # schema step 10: skipped calibration points
  'src/ad-schema-v11.c',   # schema step 11: the bands of an analysis' scalars (issue 16)
  'src/ad-migrate.c',  # the migrations that run its steps
  'src/ad-text.c',     # search key folding, validation helpers
  'src/ad-patient.c',
  'src/ad-patient-value.c', # the patient value: new, copy, free, validation
  'src/ad-session.c',
  'src/ad-camera.c',   # cameras and DLT calibrations
  'src/ad-calibration-save.c', # a session's calibration from clicks (CLI and GUI)
  'src/ad-calibration-draft.c', # the calibration clicks kept before a calibration (v6)
  'src/ad-trial.c',    # trials and their videos
  'src/ad-trial-settings.c', # a trial's real-trial analysis settings (v7)
  'src/ad-points.c',   # digitised 2D points (the digitiser's hot path)
  'src/ad-analysis.c', # analyses, result series and peaks
  'src/ad-trial-analyse.c', # store → 3D markers → stored analysis (CLI and GUI)
  'src/ad-trial-reconstruct.c', # a trial's digitised points → 3D markers
  'src/ad-analysis-record.c', # an analysis run → the stored record (series, peaks)
  'src/ad-analysis-bands.c', # uncertainty bands as series of the record (issue 16)
  'src/ad-trial-unc.c', # the window's bands from every source the store allows (issue 16)
  'src/ad-trial-markers.c', # formats: imported 3D markers (C3D/TRC) of a trial
  'src/ad-report.c',   # reports issued for a session
  'src/ad-protocol.c', # marker protocols and cube definitions as data
  'src/ad-protocol-analysis.c', # a stored protocol as the analysis's (v9 roles)
  'src/ad-analysis-exclusions.c', # excluded stretches and thorax angles (v9)
  'src/ad-audit.c',    # reading the audit log
  'src/ad-demo.c',
  'src/ad-demo-lab.c', # the demo's recordings, made by the core's virtual lab
  'src/ad-demo-video.c', # the demo's videos (links core's media part)
)

db_lib = static_library('armdyn-db', db_sources,
  include_directories: [db_inc, config_inc],
  dependencies: [glib_dep, sqlite_dep, m_dep, core_dep, vlab_video_dep],
  install: false)

db_dep = declare_dependency(
  link_with: db_lib,
  include_directories: db_inc,
  dependencies: [glib_dep, sqlite_dep, core_dep, vlab_video_dep])
