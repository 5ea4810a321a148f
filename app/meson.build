# app/: the two programs. Thin mains over the libraries below them.
cli_sources = files(
  'cli/main.c',
  'cli/cli-util.c',
)
cli_deps = [core_dep]

# core-dynamics
cli_sources += files('cli/cmd-demo.c')
cli_sources += files('cli/cmd-invdyn.c')

# calibrate-reconstruct
cli_sources += files('cli/cmd-calibrate.c', 'cli/cmd-reconstruct.c', 'cli/cmd-synth-cameras.c')

# motion-analysis
cli_sources += files('cli/cmd-analyse.c', 'cli/cli-torques-csv.c', 'cli/cmd-synth.c')

# database (adds db_dep to cli_deps)
cli_deps += [db_dep]
cli_sources += files('cli/cli-db.c', 'cli/cli-db-store.c', 'cli/cli-record.c',
  'cli/cmd-patient.c', 'cli/cmd-session.c', 'cli/cmd-backup.c', 'cli/cmd-check.c', 'cli/cmd-trial.c',
  'cli/cmd-audit.c')

# video-tracking (adds media_dep: only the programs link libav*)
cli_deps += [media_dep]
cli_sources += files('cli/cmd-video.c')
cli_deps += [vlab_video_dep]
cli_sources += files('cli/cmd-synth-video.c')

# results: plots through the GTK-free renderer
cli_deps += [render_dep]
cli_sources += files('cli/cmd-plot.c')

# report: the printed report (ui/render/ad-report-doc.h)
cli_deps += [report_render_dep]
cli_sources += files('cli/cmd-report.c')

# results (issue 13): analyse --summary S.json (json-glib; core stays GLib-free)
cli_deps += [dependency('json-glib-1.0')]
cli_sources += files('cli/cli-summary.c', 'cli/cli-summary-json.c', 'cli/cli-exclusions.c')
cli_sources += files('cli/cli-real-trial.c')
# uncertainty (issue 16): analyse --uncertainty N
cli_sources += files('cli/cli-uncertainty.c', 'cli/cli-stored-trial.c')

cli_sources += files('cli/cmd-track.c', 'cli/cmd-track-pair.c', 'cli/cmd-sync.c')

# formats (issue 15): C3D/TRC/MOT/STO conversion and the marker loader
cli_sources += files('cli/cmd-convert.c', 'cli/cli-markers.c', 'cli/cmd-trial-import.c')

armdyn_cli = executable('armdyn-cli', cli_sources,
  include_directories: config_inc,
  dependencies: cli_deps,
  install: true)

# app-shell: the GTK application (app/gui)
armdyn_gui = executable('armdyn', 'gui/main.c',
  include_directories: config_inc,
  dependencies: [ui_dep],
  install: true)
