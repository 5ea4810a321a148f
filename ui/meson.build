# ui/: GTK 3 widgets and windows of the armdyn application (DESIGN §2).
# A static library so that app/gui/main.c stays thin and the tests link the
# same code; the GResource (templates, CSS, icon) is compiled into it, so it
# is linked whole.
gnome = import('gnome')
gtk_dep = dependency('gtk+-3.0', version: '>= 3.24')

# results: the GTK-free renderer first (the CLI links it too)
subdir('render')

# app-shell
ui_resources = gnome.compile_resources('ad-resources',
  '../data/org.armdyn.ArmDyn.gresource.xml',
  source_dir: '../data',
  c_name: 'ad_resources')

ui_sources = files(
  'calibration/ad-calibration-card.c',   # one camera's clicks on the cube frame
  'calibration/ad-calibration-card-build.c', # … its widgets, type
  'calibration/ad-calibration-card-data.c', # … its data in and out
  'calibration/ad-calibration-card-video.c', # … its cube video
  'calibration/ad-calibration-card-zoom.c', # … its zoom hint below 1:1
  'calibration/ad-calibration-screen.c', # the Calibration step: cards, drafts
  'calibration/ad-calibration-solve.c', # … solving, the verdict, saving
  'calibration/ad-cube-sketch.c',        # the cube drawing with the next point
  'digitiser/ad-digitiser-actions.c',  # clicks, keys, undo on the digitiser
  'digitiser/ad-digitiser-tracking.c', # … a tracking run: chunks stored, progress, end
  'digitiser/ad-digitiser-geometry.c', # cameras, 3D residual, prediction
  'digitiser/ad-digitiser-layout.c',   # the screen's widgets
  'digitiser/ad-digitiser-model.c',    # the shown points, written through to the store
  'digitiser/ad-digitiser-hold.c',     # … its still runs read in a worker thread
  'digitiser/ad-digitiser-holding.c',  # … H / Enter's hold: progress, cancel, one undo step
  'digitiser/ad-digitiser-still.c',    # Enter carries a still marker over the frames it stays put
  'digitiser/ad-digitiser-screen.c',   # the Static/Dynamic trials step: the type, frames
  'digitiser/ad-digitiser-refresh.c',  # … what the model holds for the frame shown
  'digitiser/ad-digitiser-track.c',    # track forward/backward in a worker
  'digitiser/ad-digitiser-track-step.c', # … one frame: the pair step, what its points become
  'digitiser/ad-digitiser-rigid.c',    # … the position offered at a stop, from the cluster
  'digitiser/ad-digitiser-parts.c',    # … refined on a merged blob
  'digitiser/ad-digitiser-trial.c',    # the session's trials, opening one
  'digitiser/ad-trial-step.c',         # a trials step: the trial list, then the digitiser
  'shell/ad-analyse-job.c',   # the Analyse action's worker
  'shell/ad-application.c',
  'shell/ad-cursor-link.c',   # the Results cursor <-> the digitiser's frame
  'shell/ad-dialog-fit.c',    # file choosers kept within the screen
  'shell/ad-format.c',
  'shell/ad-date-field.c',   # a form's date entry (patient, session)
  'shell/ad-message.c',
  'shell/ad-same-file.c',
  'shell/ad-patient-dialog.c',
  'shell/ad-patient-list.c',
  'shell/ad-patient-page.c',
  'shell/ad-preferences.c',
  'shell/ad-session-dialog.c',
  'shell/ad-session-page.c',
  'shell/ad-session-state.c',
  'shell/ad-step-screen.c',
  'shell/ad-window.c',
  'shell/ad-window-levels.c', # … its levels and header bar
  'shell/ad-window-open.c', # … opening the store
  'shell/ad-window-records.c', # … its patient and session actions
  'shell/ad-window-database.c', # … its database actions: open, new, recent, check
  'trials/ad-trial-dialog.c',   # Add Trial: a video per camera, sync, frames
  'trials/ad-trial-dialog-range.c', # … its frames: range, cube left out, preview
  'trials/ad-trial-dialog-add.c', # … Add: the videos' SHA-256, the trial stored
  'trials/ad-trial-settings-dialog.c', # a dynamic trial's analysis settings (issue 10)
  'trials/ad-trial-settings-build.c', # … its widgets
  'trials/ad-trial-dialog-sync.c', # its offset from the sound or one event; dropped files
  'trials/ad-sync-event-dialog.c', # sync by marking one event in both views
  'trials/ad-trial-videos.c',   # video facts, sound sync, SHA-256 checks (workers)
  'trials/ad-trials-screen.c',  # the trials of a step and their videos' state
  'trials/ad-trials-row.c',     # one trial's row: buttons, videos, Relink…
  'trials/ad-trial-import-dialog.c', # formats: Import Markers (C3D/TRC) with the mapping
  'shell/ad-worker-bar.c',
  'widgets/ad-frame-source.c',  # where a video view's pictures come from
  'widgets/ad-frame-source-media.c', # a video through core/media's frame cache
  'widgets/ad-timeline.c',      # per-marker state strips along the frames
  'widgets/ad-label-place.c',   # labels placed apart (video view, cube sketch)
  'widgets/ad-video-view.c',    # one camera's frame: zoom, pan, loupe, overlays
  'widgets/ad-video-view-draw.c',   # … painting the frame, overlays, loupe
  'widgets/ad-video-view-labels.c', # … the markers' labels, placed apart
  'widgets/ad-video-view-frames.c', # … frames read in a worker, read-ahead
  'widgets/ad-video-view-read.c',   # … a frame read into a surface
  'widgets/ad-video-view-rescale.c', # … the frame shown reduced again after a zoom
  'widgets/ad-video-view-kept.c',    # … the frames kept
  'widgets/ad-paint-wait.c',         # … waiting for the next paint (read-ahead, uploads)
  'widgets/ad-video-view-upload.c',  # … the frames sent to the display server ahead
)

# results: the plot widget and the Results screen
ui_sources += files(
  'widgets/ad-plot-view.c',
  'widgets/ad-plot-view-workspace.c',
  'widgets/ad-plot-view-input.c',
  'results/ad-results-compare.c',
  'results/ad-results-data.c',
  'results/ad-results-screen.c',
  'results/ad-results-screen-build.c', # … its widgets
  'results/ad-results-sensitivity.c',
  'results/ad-results-tables.c',
)

# report: the Report step's screen (ui/report), over the report renderer
ui_sources += files('report/ad-report-screen.c', 'report/ad-report-output.c',
                     'report/ad-report-preview.c') # … the page preview and its zoom
ui_screen_deps = [report_render_dep]
ui_screen_inc = ['report']

# The generated resource bundle is one long string literal: pedantic C
# warns about its length, so it builds apart with that one warning off.
ui_resources_lib = static_library('armdyn-ui-resources', ui_resources,
  c_args: ['-Wno-overlength-strings'],
  dependencies: [gtk_dep],
  install: false)

ui_lib = static_library('armdyn-ui', ui_sources, ui_resources[1],
  c_pch: 'pch/ui-pch.h',
  include_directories: [config_inc, include_directories('shell', 'widgets', 'results', 'calibration', 'trials', 'digitiser', ui_screen_inc)],
  c_args: ['-DG_LOG_DOMAIN="armdyn"',
           '-DGLIB_VERSION_MIN_REQUIRED=GLIB_VERSION_2_74',
           '-DGDK_VERSION_MIN_REQUIRED=GDK_VERSION_3_24'],
  dependencies: [gtk_dep, db_dep, render_dep, ui_screen_deps, media_dep],
  install: false)

ui_dep = declare_dependency(
  link_whole: [ui_lib, ui_resources_lib],
  include_directories: include_directories('.', 'shell', 'widgets', 'results', 'calibration', 'trials', 'digitiser', ui_screen_inc),
  dependencies: [gtk_dep, db_dep, render_dep, ui_screen_deps, media_dep])
