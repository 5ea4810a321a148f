#!/usr/bin/python3
"""The whole session through the window only (issue 12), from one recording
per camera: a fresh demo store's patient (Demo Giulia Ferrari) gets a new
session whose every step uses the demo's cam1.mp4 and cam2.mp4 (each
camera's cube, static and dynamic takes one after the other, as a camera
left recording films them), by real clicks and keys (xdotool), the store
read (db-probe, read-only) to decide what to do.

 0. New Session (Ctrl+Shift+N on the patient's page), its goal typed.
 1. Calibration: each camera's recording chosen in the file chooser (its
    name typed), the cube's frame typed in the card's frame number (frame
    10 of the cube take), then each point the card asks for: a click on
    its true image position (the takes' <take>-truth.csv beside the
    videos, shifted by the frames before the take); Enter where the card
    offers its ring (checked in the store within 1 px of the truth, else
    undone and clicked); S where the cube hides it.
 1b. The static and the dynamic trial added from the two recordings: Find
    from the Sound (must give the 7 frames the demo filmed camera 2 late),
    First and Last chosen on the preview (the frame typed, Set as First /
    Set as Last): the frames of the take the first session's trial of that
    kind has, so that its points are the technician's reference.
 2. Both trials digitised by bench-digitiser's simulated technician (its
    rules: e2e_technician.py). Every stored measured point lies within
    3 px of the virtual lab's truth.
 3. Analyse pressed in the header bar, the worker awaited.
 4. The report exported to PDF on the Report step (Export PDF…, the file
    named in the save dialog by keys): pdfinfo's pages, pdftotext's
    patient name and torque table.
 5. The stored analysis' torques equal the CLI chain's on the points the
    store holds (`armdyn-cli reconstruct --trial` ×2 + `analyse`).
 6. The clicks, keys and wall time of each step are printed, and the
    minutes of the technician's model (3 s a click, 0.5 s a key).

Each step is a function of e2e_whole_steps.py; steps 1 and 1b use
e2e_recording.py's (the recordings and their truth, the chooser, a card's
points, a trial added on the preview).
The per-take videos (cube-cam1.mp4 …) are walked by e2e-calibration and
e2e-digitiser. E2E_WHOLE_SHOTS=DIR saves a screenshot of each step there
(and the PDF's pages, pdftoppm -r 60); E2E_WHOLE_WINDOW=1366x768 sizes the
window (on a screen that size: the walk of a laptop).
E2E_WHOLE_DEBUG=1 prints every tracking run and every decision of the
technician (each click's stored point, each review), so that two runs can
be diffed (ARMDYN_DIG_DEBUG=1: the application prints each marker's stop).
E2E_WHOLE_LANG=it (or a fourth argument it / it_IT) walks the window in
Italian (it_IT: on the it_IT.UTF-8 locale too, its decimal comma), reading
its words from the build's catalogue (e2e_words.py).
usage: e2e-whole.py ARMDYN ARMDYN_CLI DB_PROBE [it|it_IT]   (exit 77 = skipped)
"""
import os
import sqlite3
import subprocess
import sys
import time
import types

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e_util import run, xdo  # noqa: E402
import e2e_util as e2e  # noqa: E402
import e2e_whole_steps as steps  # noqa: E402
import e2e_words  # noqa: E402

e2e.require_desktop()
e2e.private_runtime("e2e-whole-run-")
tree = e2e.dogtail()
e2e.timeout = 30

app_path, cli, probe = sys.argv[1:4]
lang = sys.argv[4] if len(sys.argv) > 4 else os.environ.get("E2E_WHOLE_LANG", "")
e2e_words.use(lang)
tmp = e2e.private_dirs()
os.environ["XDG_CACHE_HOME"] = os.path.join(tmp, "cache")
artefacts = os.environ.get("ARTEFACTS", tmp)
e2e.screenshot = os.path.join(artefacts, "whole-failed.png")
db = os.path.join(tmp, "demo.db")
videos = db + "-videos"

run(probe, "demo", db)
os.makedirs(os.environ["XDG_CONFIG_HOME"], exist_ok=True)
with open(os.path.join(os.environ["XDG_CONFIG_HOME"], "user-dirs.dirs"), "w") as f:
    f.write('XDG_VIDEOS_DIR="%s"\n' % videos)

# E2E_WHOLE_SHOTS=DIR: a screenshot of every step there (the walk's record);
# E2E_WHOLE_WINDOW=1366x768: the window's size (the screen's own, on a laptop).
shots = os.environ.get("E2E_WHOLE_SHOTS")
WINDOW = [int(x) for x in os.environ.get("E2E_WHOLE_WINDOW", "").split("x") if x]


def shot(name):
    if shots:
        os.makedirs(shots, exist_ok=True)
        e2e.shoot(os.path.join(shots, name + ".png"))


figures = []  # (step, clicks, keys, seconds)
counts = {"clicks": 0, "keys": 0}


def click_at(view, u, v, size):
    e2e.click_image(view, u, v, *size)
    counts["clicks"] += 1


def key(*names):
    for n in names:
        xdo("key", n)
        counts["keys"] += 1


CLICK_S, KEY_S = 3.0, 0.5  # the technician's model: seconds a click, a key


def step_done(name, t0, c0, k0, machine=None):
    """One step's figures: clicks, keys, the test's wall time, and the
    minutes of the model: the machine's time (the window's jobs; the step's
    wall time where not given) + 3 s a click + 0.5 s a key."""
    wall = time.time() - t0
    clicks, keys = counts["clicks"] - c0, counts["keys"] - k0
    machine = wall if machine is None else machine
    minutes = (machine + CLICK_S * clicks + KEY_S * keys) / 60.0
    figures.append((name, clicks, keys, wall, machine, minutes))
    print("step %s: %d clicks, %d keys, %.1f s wall; %.1f min by the model (machine %.0f s + "
          "%.0f s clicks + %.0f s keys)" % (name, clicks, keys, wall, minutes, machine,
                                            CLICK_S * clicks, KEY_S * keys), flush=True)


def store_rows(sql, *args):
    """Rows of a read-only query of the store (the session's id)."""
    con = sqlite3.connect("file:%s?mode=ro" % db, uri=True)
    try:
        return con.execute(sql, args).fetchall()
    finally:
        con.close()


def kill_on_error(kind, value, tb):
    """An unexpected error also ends the application (meson waits for it)."""
    for q in e2e.procs:
        q.kill()
    sys.__excepthook__(kind, value, tb)


sys.excepthook = kill_on_error
app_env = dict(os.environ)  # the window's language: the application's only (db-probe, the CLI: C)
if lang:
    app_env["LANGUAGE"] = "it"
if lang == "it_IT":
    e2e.italian_locale(app_env)
p = subprocess.Popen([app_path, "--db", db], env=app_env)
e2e.procs.append(p)
app = e2e.find_app(p.pid, 60)
win = e2e.main_window(app)
wid = e2e.place_window("--pid", str(p.pid))
if WINDOW:
    xdo("windowsize", wid, *WINDOW)
    time.sleep(0.5)

w = types.SimpleNamespace(app=app, win=win, wid=wid, proc=p, probe=probe, cli=cli, db=db,
                          videos=videos, tmp=tmp, artefacts=artefacts, shots=shots, session=None,
                          counts=counts, key=key, click_at=click_at, shot=shot,
                          step_done=step_done, store_rows=store_rows, static_full=0)
steps.new_session(w)                                   # 0. the session
steps.calibrate(w)                                     # 1. calibration
steps.add_trials(w)                                    # 1b. the trials
t_start = time.time()                                  # 2. digitising
static_id = steps.digitise(w, "static", e2e_words.T("Static trial"), t_start + 240)
dynamic_id = steps.digitise(w, "dynamic", e2e_words.T("Dynamic trials"), t_start + 600)
steps.analyse(w, dynamic_id)                           # 3. Analyse
pdf = steps.export_report(w)                           # 4. the report
steps.check_report(w, pdf)
steps.cli_chain(w, static_id, dynamic_id)              # 5. the CLI chain

# ---------------------------------------------------------------- 6. figures
total = sum(x[3] for x in figures)
cpu = os.times()
print("whole session through the window: %d clicks, %d keys, %.1f s wall (%.1f min); by the "
      "model (%.0f s a click, %.1f s a key) %.1f min; CPU: the application %.1f s, this test "
      "%.1f s, its other children (db-probe, xdotool, the CLI) %.1f s; load %s"
      % (sum(x[1] for x in figures), sum(x[2] for x in figures), total, total / 60.0, CLICK_S,
         KEY_S, sum(x[5] for x in figures), w.app_cpu, cpu.user + cpu.system,
         cpu.children_user + cpu.children_system - w.app_cpu,
         open("/proc/loadavg").read().split()[0]))
