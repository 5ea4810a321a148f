# ui tests (run under Xvfb by scripts/test.sh): test(..., suite: 'ui').
# Environment of STYLE §4: X11 backend, settings in memory, the schema from
# the build folder, a fixed theme; XDG folders are made per test so that
# nothing of the user's is read or written.
ui_test_env = environment()
ui_test_env.set('GDK_BACKEND', 'x11')
ui_test_env.set('GSETTINGS_BACKEND', 'memory')
ui_test_env.set('GSETTINGS_SCHEMA_DIR', meson.project_build_root() / 'data')
ui_test_env.set('NO_AT_BRIDGE', '1')
ui_test_env.set('G_DEBUG', 'fatal-criticals')
ui_test_env.set('LC_ALL', 'C.UTF-8')
# English messages whatever the caller's LANGUAGE (e2e-italian asks for Italian itself).
ui_test_env.set('LANGUAGE', 'en')
ui_test_env.set('GTK_THEME', 'Adwaita')
ui_test_env.set('ARMDYN_LOCALEDIR', meson.project_build_root() / 'po')
ui_test_env.set('ARTEFACTS', meson.current_build_dir())
# db-probe demo makes the demo store once per build and copies it (a dozen
# tests; the template the db tests copy too: tests/meson.build).
ui_test_env.set('ARMDYN_DEMO_TEMPLATE_DIR', demo_template_env['ARMDYN_DEMO_TEMPLATE_DIR'])
ui_test_env.set('ARMDYN_DEMO_KEY', demo_template_env['ARMDYN_DEMO_KEY'])

db_probe = executable('db-probe', 'db-probe.c', '../demo_store.c',
  include_directories: [test_inc],
  dependencies: [db_dep],
  install: false)

# db-probe serve reads what another process commits while it stays open.
test('probe-serve', files('check-probe-serve.sh'),
  args: [db_probe, armdyn_cli],
  env: ui_test_env,
  suite: 'ui',
  timeout: 30)

# End to end on the real window (xdotool): create, refuse, find, store.
test('e2e-patient', files('e2e-patient.sh'),
  args: [armdyn_gui, db_probe],
  env: ui_test_env,
  suite: 'ui',
  is_parallel: false,
  timeout: 120)

# A corrupt or foreign database gives an error dialog, not a crash.
test('e2e-corrupt-database', files('e2e-corrupt.sh'),
  args: [armdyn_gui, db_probe],
  env: ui_test_env,
  suite: 'ui',
  is_parallel: false,
  timeout: 120)

# The programs of one test file with ui-test-util.c, in ui_test_env, no
# arguments: test name: [program (its source: program + '.c'), timeout s,
# may run in parallel with other tests].
ui_util_tests = {
  # Widgets on their real templates (gtk_test_init).
  'widgets': ['test-widgets', 60, false],
  # Issue 10: the thorax plot and peaks, and the frames not analysed with their causes.
  'results-real': ['test-results-real', 60, false],
  # Issue 9: the Results screen warns when the session's static trial is under 2 s.
  'results-static-warning': ['test-results-static', 60, false],
  # The Results cursor and the digitiser's frame bound both ways in the session page.
  'results-cursor-link': ['test-cursor-link', 90, false],
  # One calibration card: the other camera's video refused, this one's file
  # guessed for the chooser, a hidden next point skipped (acceptance L3).
  'calibration-card': ['test-calibration-card', 60, false],
  # Each card's cube sketch as its own camera sees the cube (look11).
  'calibration-sketch': ['test-calibration-sketch', 30, false],
  # The report preview's zoom: whole page, fit width, 100 % (look11).
  'report-zoom': ['test-report-zoom', 30, false],
  # A trial page shows no suggested action of its own: its one is Analyse (look12).
  'trials-one-action': ['test-trials-one-action', 30, false],
  # Schema 10: a skipped control point is shown skipped after reopening.
  'calibration-reopen': ['test-calibration-reopen', 60, false],
  # A dynamic trial's Analysis Settings dialog against the store (issue 10).
  'trial-settings': ['test-trial-settings', 60, false],
  # The digitiser's model written through to the store, undo/redo, 3D residual, prediction.
  'digitiser-model': ['test-digitiser-model', 120, true],
  # Enter's still run: a still marker carried while its blob stays within 0.5 px (drawn video).
  'digitiser-still': ['test-digitiser-still', 60, true],
  # The tracking run stops a marker put on another marker's stored point, only there (drawn video).
  'digitiser-mate': ['test-digitiser-mate', 60, true],
  # U / Shift+U going round again, then Enter: the still run carried the way the review goes (drawn videos).
  'digitiser-review-way': ['test-digitiser-review-way', 60, true],
  # H on a static trial: a marker placed by hand where another marker's ball hides it held over the still frames (drawn video).
  'digitiser-hold-hidden': ['test-digitiser-hold-hidden', 60, true],
  # The tracking job with both cameras stepped together: a ball hidden in camera 1 tracked on (drawn videos).
  'digitiser-pair': ['test-digitiser-pair', 60, true],
  # The position offered where a marker's ball merges with a neighbour's: from its cluster and the other camera (drawn videos).
  'digitiser-offer': ['test-digitiser-offer', 60, true],
  # One camera alone (no stereo): no confident point on another marker's ball (drawn video).
  'digitiser-mono': ['test-digitiser-mono', 60, true],
  # A click's snap the same every time on the frame shown, caches busy; a click before its frame refused (drawn video).
  'digitiser-click-repeat': ['test-digitiser-click-repeat', 60, true],
}
foreach name, spec : ui_util_tests
  test(name, executable(spec[0], spec[0] + '.c', 'ui-test-util.c',
      include_directories: [config_inc, test_inc],
      dependencies: [ui_dep],
      install: false),
    env: ui_test_env,
    suite: 'ui',
    is_parallel: spec[2],
    timeout: spec[1])
endforeach

# The Italian catalogue compiles and covers every string.
test('po-italian-complete', files('check-translations.sh'),
  args: [meson.project_source_root()],
  suite: 'ui')

# `meson install --destdir` gives a complete application.
test('install-destdir', files('check-install.sh'),
  args: [meson.project_build_root(), get_option('prefix'), get_option('datadir')],
  depends: [armdyn_gui, armdyn_cli],
  suite: 'ui',
  is_parallel: false,
  timeout: 120)

# One instance: a second start hands its file to the running window.
test('e2e-single-instance', files('e2e-single-instance.sh'),
  args: [armdyn_gui, db_probe],
  env: ui_test_env,
  suite: 'ui',
  is_parallel: false,
  timeout: 120)

# The language follows the system (Italian here).
test('e2e-italian', files('e2e-italian.sh'),
  args: [armdyn_gui, db_probe],
  env: ui_test_env,
  suite: 'ui',
  is_parallel: false,
  timeout: 120)

# End to end through the accessibility tree (AT-SPI, dogtail): the system
# Python, where Debian installs python3-dogtail and python3-pyatspi.
system_python = find_program('/usr/bin/python3', 'python3', required: false)
# The scripts that take the window and db-probe only: test name (its
# script: name + '.py'): timeout s.
e2e_plain_tests = {
  # End to end through the accessibility tree (AT-SPI, dogtail).
  'e2e-a11y': 120,
  # Issue 10: the Analysis Settings dialog driven through AT-SPI (angles' zero,
  # shoulder centre), saved, then Analyse with them; screenshots *-real.png.
  'e2e-real': 240,
  # H and the Hold Still button on the real window: the carried points in the store.
  'e2e-digitiser-hold': 180,
  # Video files dragged (XDND, from another process) onto the trials screen and Add Trial's cards.
  'e2e-drop': 180,
}
if system_python.found()
  foreach name, timeout_s : e2e_plain_tests
    test(name, system_python,
      args: [files(name + '.py'), armdyn_gui, db_probe],
      env: ui_test_env,
      suite: 'ui',
      is_parallel: false,
      timeout: timeout_s)
  endforeach
endif

# report: the Report step in the window — preview, recommendations saved as
# typed, GtkPrintOperation exported to a PDF, Export PDF… recorded.
test_report_screen = executable('test-report-screen', 'test-report-screen.c', 'ui-test-util.c',
  '../demo_store.c',
  include_directories: [config_inc, test_inc],
  dependencies: [ui_dep],
  install: false)
test('report-screen', test_report_screen,
  args: [armdyn_cli],
  env: ui_test_env,
  suite: 'ui',
  is_parallel: false,
  timeout: 60)

# Export PDF…'s folder without the settings' schema (look21): the run's last
# export folder, absolute; Documents before any.
test('export-folder', executable('test-export-folder', 'test-export-folder.c', 'ui-test-util.c',
    include_directories: [config_inc, test_inc],
    dependencies: [ui_dep],
    install: false),
  env: ui_test_env,
  suite: 'ui',
  timeout: 60)

# results: the Results screen on a store filled by the test, in English
# and in Italian (screenshots results.png, results-it.png)
test_results = executable('test-results', 'test-results.c', 'ui-test-util.c',
  include_directories: [config_inc, test_inc],
  dependencies: [ui_dep],
  install: false)
test('results-screen', test_results, args: ['--cli', armdyn_cli],
  env: ui_test_env, suite: 'ui', is_parallel: false, timeout: 90)
test('results-screen-italian', test_results, args: ['--italian', '--cli', armdyn_cli],
  env: ui_test_env, suite: 'ui', is_parallel: false, timeout: 90)

# The video view widget: frames, pixel convention, zoom, pan, clicks, overlays.
test_video_view = executable('test-video-view', 'test-video-view.c', 'ui-test-util.c',
  'video-view-test-util.c',
  include_directories: [config_inc, test_inc],
  dependencies: [ui_dep],
  install: false)
test('video-view', test_video_view,
  env: ui_test_env,
  suite: 'ui',
  is_parallel: false,
  timeout: 60)

# The video view's frames sent to the X server ahead: same pixels, shown from there.
test('video-upload', executable('test-video-upload', 'test-video-upload.c', 'ui-test-util.c',
    'video-view-test-util.c',
    include_directories: [config_inc, test_inc],
    dependencies: [ui_dep],
    install: false),
  env: ui_test_env,
  suite: 'ui',
  is_parallel: false,
  timeout: 30)

# The calibration assistant by real clicks; the stored result equals the CLI's.
if system_python.found()
  test('e2e-calibration', system_python,
    args: [files('e2e-calibration.py'), armdyn_gui, armdyn_cli, db_probe,
           meson.project_source_root() / 'data' / 'cubes' / 'cube-1m.csv'],
    env: ui_test_env,
    suite: 'ui',
    is_parallel: false,
    timeout: 240)
endif
# The same in Italian (screenshot calibration-it.png), and on the real
# Italian locale it_IT.UTF-8 (decimal comma in LC_NUMERIC; skips when the
# locale is not generated). Where the locale is there (scripts/deps.sh
# generates it) the it_IT run only: the same Italian messages and the same
# code, on the comma locale as well, so the plain Italian run would repeat it
# (46 s of CI); where it is not, the plain Italian run instead of a skip.
ui_it_locale = run_command('sh', '-c', 'locale -a 2>/dev/null | grep -qiE "^it_IT\\.utf-?8$"',
                           check: false).returncode() == 0
ui_italian_runs = ui_it_locale ? ['it_IT'] : ['it']
# Under the sanitizers the Italian runs of e2e-calibration, e2e-analyse and
# trials are left to the normal build, as e2e-digitiser's below: the English
# run's code with other words (62 s of CI's ASan UI lane); the sanitizers keep
# the short Italian tests (digitiser-width-italian, results-screen-italian,
# calibration-card-narrow-it, session-date-it: Italian words in the widgets,
# the decimal comma in the formatted numbers).
ui_italian_runs_asan = get_option('b_sanitize') == 'none' ? ui_italian_runs : []
if system_python.found()
  foreach lang : ui_italian_runs_asan
    test('e2e-calibration-' + lang, system_python,
      args: [files('e2e-calibration.py'), armdyn_gui, armdyn_cli, db_probe,
             meson.project_source_root() / 'data' / 'cubes' / 'cube-1m.csv', lang],
      env: ui_test_env,
      suite: 'ui',
      is_parallel: false,
      timeout: 240)
  endforeach
endif

# The Analyse button: the demo session to a stored analysis equal to the CLI chain's.
if system_python.found()
  foreach lang : [''] + ui_italian_runs_asan
    test(lang == '' ? 'e2e-analyse' : 'e2e-analyse-' + lang, system_python,
      args: [files('e2e-analyse.py'), armdyn_gui, armdyn_cli, db_probe] + (lang == '' ? [] : [lang]),
      env: ui_test_env,
      suite: 'ui',
      is_parallel: false,
      timeout: 240)
  endforeach
endif

# Issue 12: the demo session from its videos through the window only, by
# real clicks and keys: both cameras calibrated, the static and the dynamic
# trial digitised, Analyse, the report exported to PDF, the torques compared
# with the CLI chain's. The normal build only (4–7 minutes at load 11–18; the per-take walk took 133 s in CI).
if system_python.found() and get_option('b_sanitize') == 'none'
  test('e2e-whole', system_python,
    args: [files('e2e-whole.py'), armdyn_gui, armdyn_cli, db_probe],
    env: ui_test_env,
    suite: 'ui',
    is_parallel: false,
    timeout: 600)
  # The same walk in Italian (look21), on the it_IT.UTF-8 locale where it is
  # generated: the window's words from the catalogue (e2e_words.py), its
  # numbers with a decimal comma.
  foreach lang : ui_italian_runs
    test('e2e-whole-' + lang, system_python,
      args: [files('e2e-whole.py'), armdyn_gui, armdyn_cli, db_probe, lang],
      env: ui_test_env,
      suite: 'ui',
      is_parallel: false,
      timeout: 600)
  endforeach
endif

# Tests run in English (NAME) and in Italian (NAME-it, --italian): test
# name: [program (its source: program + '.c'), timeout s, may run in
# parallel with other tests].
ui_lang_tests = {
  # The trials screen and the Add Trial dialog on the demo's real videos.
  'trials': ['test-trials', 180, false],
  # The session form's date as the window shows dates (look16).
  'session-date': ['test-session-date', 30, true],
  # A card as narrow as on a 1366 px screen cuts none of its words (look11).
  'calibration-card-narrow': ['test-calibration-card-narrow', 30, false],
}
foreach name, spec : ui_lang_tests
  exe = executable(spec[0], spec[0] + '.c', 'ui-test-util.c',
    name == 'trials' ? ['../demo_store.c'] : [],  # (test-trials copies the demo store)
    include_directories: [config_inc, test_inc],
    dependencies: [ui_dep],
    install: false)
  foreach lang : name == 'trials' and get_option('b_sanitize') != 'none' ? [''] : ['', '-it']
    test(name + lang, exe,
      args: lang == '' ? [] : ['--italian'],
      env: ui_test_env,
      suite: 'ui',
      is_parallel: spec[2],
      timeout: spec[1])
  endforeach
endforeach

# File choosers within a 1366 × 768 screen with no window manager (look16):
# on an Xvfb screen of its own that size.
xvfb_run = find_program('xvfb-run', required: false)
if xvfb_run.found()
  test('dialog-fit', xvfb_run,
    args: ['-a', '-s', '-screen 0 1366x768x24 -noreset',
           executable('test-dialog-fit', 'test-dialog-fit.c', 'ui-test-util.c',
             include_directories: [config_inc, test_inc],
             dependencies: [ui_dep],
             install: false)],
    env: ui_test_env,
    suite: 'ui',
    timeout: 30)
endif

# The digitiser by real clicks and tracking: undo/redo, screen = store, SIGKILL mid-run.
# In Italian too, in the normal build (under the sanitizers the Italian run
# repeats the English one's code with other words: 43 s of CI).
if system_python.found()
  foreach lang : get_option('b_sanitize') == 'none' ? ['en', 'it'] : ['en']
    test(lang == 'en' ? 'e2e-digitiser' : 'e2e-digitiser-it', system_python,
      args: [files('e2e-digitiser.py'), armdyn_gui, armdyn_cli, db_probe,
             meson.project_source_root() / 'data' / 'cubes' / 'cube-1m.csv'] + (lang == 'it' ? ['it'] : []),
      env: ui_test_env,
      suite: 'ui',
      is_parallel: false,
      timeout: 300)
  endforeach
endif

# A click's snap: onto the ball it lies on, not a neighbour's, not another marker's (drawn image).
test_digitiser_snap = executable('test-digitiser-snap', 'test-digitiser-snap.c',
  include_directories: [config_inc, test_inc],
  dependencies: [ui_dep],
  install: false)
test('digitiser-snap', test_digitiser_snap,
  suite: 'ui',
  timeout: 30)

# The digitiser's tracking job clusters markers by the trial's protocol (UA4 …).
test_dig_track_clusters = executable('test-digitiser-track-clusters',
  'test-digitiser-track-clusters.c',
  include_directories: [config_inc, test_inc],
  dependencies: [ui_dep],
  install: false)
test('digitiser-track-clusters', test_dig_track_clusters,
  args: [files('../../data/protocols/clusters-thorax.csv')],
  suite: 'ui',
  timeout: 30)

# The digitiser's timeline widget: states, frame ↔ x, clicks, colours drawn.
test_timeline = executable('test-timeline', 'test-timeline.c',
  include_directories: [config_inc, test_inc],
  dependencies: [ui_dep],
  install: false)
test('timeline', test_timeline,
  env: ui_test_env,
  suite: 'ui',
  is_parallel: false,
  timeout: 60)

# formats (issue 15): Import Markers (C3D) with the mapping, then Analyse without digitising.
test_trial_import = executable('test-trial-import', 'test-trial-import.c', 'ui-test-util.c',
  include_directories: [config_inc, test_inc],
  dependencies: [ui_dep],
  install: false)
test('trial-import', test_trial_import,
  args: [armdyn_cli],
  env: ui_test_env,
  suite: 'ui',
  is_parallel: false,
  timeout: 120)

# A real file chooser on the open store's folder, then a second process on
# the store: no write of the application may be lost (db/src/ad-db-guard.c).
test_chooser_store = executable('test-chooser-store', 'test-chooser-store.c',
  include_directories: [config_inc, test_inc],
  dependencies: [ui_dep],
  install: false)
test('chooser-store', test_chooser_store,
  env: ui_test_env,
  suite: 'ui',
  timeout: 60)

# A phone video's rotation tag: the digitiser's frames (its views' frame
# source) are in the stored orientation, as video frame and track.
test('frame-source-rotation', executable('test-frame-source-rotation',
    'test-frame-source-rotation.c',
    include_directories: [config_inc, test_inc],
    dependencies: [ui_dep],
    c_args: ['-DFFMPEG_PROGRAM="@0@"'.format(find_program('ffmpeg', required: false).found()
      ? find_program('ffmpeg', required: false).full_path() : '')],
    install: false),
  env: ui_test_env,
  suite: 'ui',
  timeout: 60)

# look6: the digitiser fits beside the session sidebar on a 1600 px screen, in English and Italian.
test_digitiser_width = executable('test-digitiser-width', 'test-digitiser-width.c', 'ui-test-util.c',
  include_directories: [config_inc, test_inc],
  dependencies: [ui_dep],
  install: false)
test('digitiser-width', test_digitiser_width, args: ['--probe', db_probe],
  env: ui_test_env, suite: 'ui', is_parallel: false, timeout: 30)
test('digitiser-width-italian', test_digitiser_width, args: ['--probe', db_probe, '--italian'],
  env: ui_test_env, suite: 'ui', is_parallel: false, timeout: 30)

# look6: the demand chart says "never produced" where the control table does.
test_results_demand = executable('test-results-demand', 'test-results-demand.c',
  include_directories: [config_inc, test_inc],
  dependencies: [ui_dep],
  install: false)
test('results-demand-chart', test_results_demand,
  env: ui_test_env, suite: 'ui', is_parallel: false, timeout: 30)
# look12: the other hand's car controls are not in the table, said once under it.
test('results-other-arm', executable('test-results-other-arm', 'test-results-other-arm.c',
    include_directories: [config_inc, test_inc], dependencies: [ui_dep], install: false),
  env: ui_test_env, suite: 'ui', is_parallel: false, timeout: 30)
# look7: the moments plot's norms, none for a noise-level peak.
test_results_norms = executable('test-results-norms', 'test-results-norms.c',
  include_directories: [config_inc, test_inc],
  dependencies: [ui_dep],
  install: false)
test('results-norm-bands', test_results_norms,
  env: ui_test_env, suite: 'ui', is_parallel: false, timeout: 30)
