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

Steps 1 and 1b are e2e_recording.py's (the recordings and their truth, the
chooser, a card's points, a trial added on the preview).
The per-take videos (cube-cam1.mp4 …) are walked by e2e-calibration and
e2e-digitiser. E2E_WHOLE_SHOTS=DIR saves a screenshot of each step there
(and the PDF's pages, pdftoppm -r 60); E2E_WHOLE_WINDOW=1366x768 sizes the
window (on a screen that size: the walk of a laptop).
E2E_WHOLE_DEBUG=1 prints every tracking run and every decision of the
technician (each click's stored point, each review), so that two runs can
be diffed (ARMDYN_DIG_DEBUG=1: the application prints each marker's stop).
usage: e2e-whole.py ARMDYN ARMDYN_CLI DB_PROBE   (exit 77 = skipped)
"""
import csv
import math
import os
import re
import sqlite3
import subprocess
import sys
import time
import types

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e_util import fail, run, wait_for, xdo  # noqa: E402
import e2e_util as e2e  # noqa: E402
import e2e_recording as recording  # noqa: E402
import e2e_technician as technician  # noqa: E402

e2e.require_desktop()
e2e.private_runtime("e2e-whole-run-")
tree = e2e.dogtail()
e2e.timeout = 30

app_path, cli, probe = sys.argv[1:4]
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


def kill_on_error(kind, value, tb):
    """An unexpected error also ends the application (meson waits for it)."""
    for q in e2e.procs:
        q.kill()
    sys.__excepthook__(kind, value, tb)


sys.excepthook = kill_on_error
p = subprocess.Popen([app_path, "--db", db], env=dict(os.environ))
e2e.procs.append(p)
app = e2e.find_app(p.pid, 60)
win = e2e.main_window(app)
wid = e2e.place_window("--pid", str(p.pid))
if WINDOW:
    xdo("windowsize", wid, *WINDOW)
    time.sleep(0.5)

# ---------------------------------------------------------------- 0. the session
# A new session of the demo patient (New Session, Ctrl+Shift+N on her page),
# whose every step works on the two recordings cam1.mp4 and cam2.mp4.
t0, c0, k0 = time.time(), counts["clicks"], counts["keys"]


def store_rows(sql, *args):
    """Rows of a read-only query of the store (the session's id)."""
    con = sqlite3.connect("file:%s?mode=ro" % db, uri=True)
    try:
        return con.execute(sql, args).fetchall()
    finally:
        con.close()


before = {r[0] for r in store_rows("SELECT id FROM sessions")}
patient = wait_for(lambda: win.child(name="Demo Giulia Ferrari", roleName="table cell",
                                     retry=False), "the demo patient in the list")
e2e.activate(patient)
wait_for(lambda: [r for r in e2e.list_items(win) if "2025-09-22" in (r.name or "")],
         "the patient's sessions")
xdo("windowfocus", "--sync", wid)
key("ctrl+shift+n")
wait_for(lambda: e2e.x_windows("--name", "^New Session$"), "the New Session dialog")
time.sleep(0.5)
xdo("type", "--delay", "15", "whole session from one recording per camera")
counts["keys"] += 1
key("Return")
session = wait_for(lambda: [i for (i,) in store_rows("SELECT id FROM sessions") if i not in before],
                   "the new session in the store")[0]
wait_for(lambda: [r for r in e2e.list_items(win) if (r.name or "").startswith("Calibration:")],
         "the new session's steps")
shot("01-session")
step_done("new session", t0, c0, k0)

# ---------------------------------------------------------------- 1. calibration
# Each camera's recording chosen in the file chooser (its name typed, as a
# technician whose chooser preselects the cube take's own file does), the
# cube's frame chosen on the card's frame number, then each point.
t0, c0, k0 = time.time(), counts["clicks"], counts["keys"]
e2e.show_step(win, "Calibration")
wait_for(lambda: win.child(name="Camera 1 cube frame", retry=False), "the calibration cards")
# The recordings' takes and truth; the cube frame chosen on each card (the
# card opens on frame 0).
takes, recording_truth = recording.recordings(videos)
CUBE_FRAME = 10
w = types.SimpleNamespace(app=app, win=win, probe=probe, db=db, session=session, counts=counts,
                          key=key, click_at=click_at, shot=shot)

for c in (1, 2):
    recording.choose_file(w, lambda: win.child(name="Choose the cube video of camera %d" % c,
                                               roleName="push button", retry=False),
                          "Choose the Cube Video", "cam%d.mp4" % c, "camera %d's card" % c)
    wait_for(lambda: c - 1 in recording.drafts(w) and
             recording.drafts(w)[c - 1][0].endswith("/cam%d.mp4" % c),
             "camera %d's recording in the store" % c)
    spin = wait_for(lambda: [n for n in win.findChildren(
        lambda n: n.name == "Cube frame number" and n.showing)][c - 1],
        "camera %d's cube frame number" % c)
    spin.grabFocus()
    key("ctrl+a")
    xdo("type", "--delay", "15", str(CUBE_FRAME))
    counts["keys"] += 1
    key("Tab")
    # (stored with the first point placed on it)
    wait_for(lambda: int(spin.queryValue().currentValue) == CUBE_FRAME,
             "camera %d's cube frame %d" % (c, CUBE_FRAME))
shot("02-cube-frames")

rings, cal_wait = [0, 0], 0.0  # rings accepted, of them undone and clicked; the card's answers
for c in (1, 2):
    got = recording.place_points(w, c, recording_truth[c - 1][CUBE_FRAME], CUBE_FRAME)
    rings = [rings[0] + got[0], rings[1] + got[1]]
    cal_wait += got[2]
xdo("mousemove", 5, 995)
cal = [l.split("|") for l in run(probe, "calib", db, str(session)).splitlines()
       if l.startswith("camera")]
if len(cal) != 2:
    fail("after the clicks the store holds %d calibrated cameras for the session" % len(cal))
e3d = float(cal[0][8])
print("calibration on cam1.mp4/cam2.mp4 frame %d: 3D error %.2f mm, RMS %s / %s px; %d rings "
      "accepted by Enter (%d of them undone and clicked)"
      % (CUBE_FRAME, e3d, cal[0][7], cal[1][7], rings[0], rings[1]))
if not e3d < 5.0:
    fail("3D error %.2f mm with the true points clicked or accepted" % e3d)
shot("03-calibrated")
step_done("calibration", t0, c0, k0, cal_wait)

# ---------------------------------------------------------------- 1b. the trials
# Each trial added from the two recordings: Find from the Sound for the
# offset, First and Last chosen on the preview (its frame number typed, Set
# as First / Set as Last): the frames the first session's trial of that
# kind has in its take, so that its points are the technician's reference.
trial_ids = {}
for kind, step, label in (("static", "Static trial", "static, arm hanging"),
                          ("dynamic", "Dynamic trials", "lift forward to horizontal")):
    t0, c0, k0 = time.time(), counts["clicks"], counts["keys"]
    trial_ids[kind] = recording.add_trial(w, takes, kind, step, label)
    step_done("add the %s trial" % kind, t0, c0, k0)

# ---------------------------------------------------------------- 2. digitising
size = (int(cal[0][2]), int(cal[0][3]))


def digitise(kind, step, deadline):
    """The trial of that kind digitised by bench-digitiser's technician
    (e2e_technician.py); the stored measured points checked against the
    reference. Returns the trial's id."""
    t0, c0, k0 = time.time(), counts["clicks"], counts["keys"]
    first_trial = e2e.probe_trials(probe, db, kind, sessions=(1,))[1]
    ref = e2e.probe_points(probe, db, first_trial[0])
    trial, nf = trial_ids[kind], first_trial[1]
    e2e.show_step(win, step)
    e2e.click_until(lambda: [b for b in win.findChildren(
        lambda n: n.roleName == "push button" and n.showing)
        if (b.name or "").startswith("Digitise ")][0], "the trial's Digitise button",
        lambda: [n for n in win.findChildren(lambda n: n.roleName == "label" and n.showing)
                 if technician.FRAME_RE.match(n.name or "")], "the digitiser", seconds=40)
    counts["clicks"] += 1
    xdo("windowfocus", "--sync", wid)
    tech = technician.Technician(win, probe, db, trial, nf, ref, size, counts,
                                 debug=bool(os.environ.get("E2E_WHOLE_DEBUG")))
    pts, unsure = tech.digitise(kind, deadline, t0)
    tech.close()
    step_done("%s trial (%d tracking runs, %d reviews, %d store reads after a review, %d "
              "snapped clicks undone and Shift+clicked, %d hidden markers placed)"
              % (kind, tech.runs, tech.reviews, tech.rereads, tech.unsnapped, tech.estimated),
              t0, c0, k0, tech.job_s)
    if unsure:
        fail("%s trial: %d positions still to review" % (kind, len(unsure)))
    # Against the virtual lab's truth (the takes' <video>-truth.csv, at the
    # recording's frame: trial frame + the trial's first frame in it): every
    # measured point.
    # (the markers of the first session's trial: the same protocol, and the
    # new session's dynamic trial has none before it is digitised)
    labels = {int(x.split(":")[0]): x.split(":")[1]
              for x in [l for l in run(probe, "trial-markers", db, "1").splitlines()
                        if l.split("|")[1] == str(first_trial[0])][0].split("|")[5].split(",")}
    truth = {}
    for line in run(probe, "videos", db, str(trial)).splitlines():
        _, c, offset, path = line.split("|", 3)
        if not path.endswith("/cam%d.mp4" % (int(c) + 1)):
            fail("%s trial: camera %d's video is %s, not the recording" % (kind, int(c) + 1, path))
        for f, by_name in recording_truth[int(c)].items():
            for name, t in by_name.items():
                truth[(int(c), name, f - int(offset))] = t
    off = sorted(((math.hypot(x[0] - t[0], x[1] - t[1]), k, x[2]) for k, x in pts.items()
                  if not x[3] for t in [truth.get((k[0], labels[k[1]], k[2]))] if t and t[2]),
                 reverse=True)
    rms = math.sqrt(sum(d * d for d, _, _ in off) / len(off))
    print("%s trial: %d points stored, %d of them measured and visible: RMS %.2f px from the "
          "virtual lab's truth, the farthest %.2f px; %d more than 3 px off%s"
          % (kind, len(pts), len(off), rms, off[0][0], sum(d > 3.0 for d, _, _ in off),
             "".join("\n  %.2f px: camera %d, %s, frame %d (%s)"
                     % (d, k[0] + 1, labels[k[1]], k[2] + 1, src)
                     for d, k, src in off if d > 3.0)))
    if off[0][0] > 3.0:
        fail("%s trial: a stored point is %.2f px from the truth" % (kind, off[0][0]))
    if kind == "static":
        # H holds the markers placed by hand where the arm hides them (ELM,
        # WRU, MC5 in camera 2) too: the frames where every marker placed
        # on frame 1 has a point in both cameras are the static posture
        # analysed (one frame on the code before: the report warned).
        placed = {k for (c, k, f) in pts if f == 0}
        full = sum(all((c, k, f) in pts for c in (0, 1) for k in placed) for f in range(nf))
        print("static trial: %d of its %d frames hold every marker placed on frame 1 in both "
              "cameras" % (full, nf))
        static_full[0] = full
    e2e.shoot(os.path.join(artefacts, "whole-%s.png" % kind))
    shot("05-%s-digitised" % kind)
    return trial


static_full = [0]
t_start = time.time()
static_id = digitise("static", "Static trial", t_start + 240)
dynamic_id = digitise("dynamic", "Dynamic trials", t_start + 600)

# ---------------------------------------------------------------- 3. Analyse
t0, c0, k0 = time.time(), counts["clicks"], counts["keys"]
e2e.show_step(win, "Dynamic trials")
button = wait_for(lambda: win.child(name="Analyse", roleName="push button", retry=False),
                  "the Analyse button")
wait_for(lambda: button.sensitive, "Analyse to become sensitive")


def analysed():
    rows = [l.split("|") for l in run(probe, "trials", db, str(session)).splitlines()]
    return [t[3] for t in rows if t[0] == str(dynamic_id)] == ["1"]


e2e.click_until(lambda: button, "the Analyse button",
                lambda: not button.sensitive or analysed(), "the analysis to start")
counts["clicks"] += 1
wait_for(analysed, "the analysis in the store", 120)
wait_for(lambda: [r for r in e2e.list_items(win)
                  if (r.name or "").startswith("Analysis:") and r.selected],
         "the Analysis step shown", 20)
step_done("analyse", t0, c0, k0)
xdo("mousemove", 1590, 990)
e2e.shoot(os.path.join(artefacts, "whole.png"))
shot("06-analysis")

# ---------------------------------------------------------------- 4. the report
# Export PDF… on the Report step; the file named in the save dialog by keys.
t0, c0, k0 = time.time(), counts["clicks"], counts["keys"]
e2e.show_step(win, "Report")
export = wait_for(lambda: win.child(name="Export the report as PDF", roleName="push button",
                                    retry=False), "the Report step's Export PDF… button")
wait_for(lambda: export.sensitive, "the report's pages (Export PDF… sensitive)", 60)
time.sleep(1.0)  # the step's cross-fade over (the screenshot caught the Results under the pages)
e2e.shoot(os.path.join(artefacts, "whole-report.png"))
shot("07-report")
title = "Export the Report"
e2e.click_until(lambda: export, "Export PDF…", lambda: e2e.x_windows("--name", title),
                "the export dialog")
counts["clicks"] += 1
dialog = wait_for(lambda: app.child(name=title, retry=False), "the export dialog on the bus")
e2e.steady(dialog)
pdf = os.path.join(tmp, "report.pdf")
xdo("key", "ctrl+a")
xdo("type", "--delay", "15", pdf)
xdo("key", "Return")
counts["keys"] += len(pdf) + 2
wait_for(lambda: not e2e.x_windows("--name", title), "the export dialog to close", 30)
wait_for(lambda: [n for n in win.findChildren(lambda n: n.roleName == "label" and n.showing)
                  if (n.name or "") == "Report exported to report.pdf"],
         "\"Report exported to report.pdf\"", 60)
step_done("report", t0, c0, k0)
with open("/proc/%d/stat" % p.pid) as f:  # utime, stime: fields 14, 15 after the name
    app_cpu = sum(int(x) for x in f.read().rsplit(")", 1)[1].split()[11:13]) / os.sysconf(
        "SC_CLK_TCK")
p.terminate()
p.wait(10)
info = run("pdfinfo", pdf)
pages = int(re.search(r"^Pages:\s+([0-9]+)", info, re.M).group(1))
text = " ".join(run("pdftotext", pdf, "-").split())
for want in ("Demo Giulia Ferrari", "Peak values", "Torque component",
             "Elbow flexion–extension torque (T12y1)"):
    if want not in text:
        fail("the exported report (%d pages) does not say \"%s\"" % (pages, want))
if pages < 1:
    fail("the exported report has no page")
if "the static trial is" in text:
    fail("the exported report warns that the static trial is short (%d frames with every marker"
         "): \"%s\"" % (static_full[0], text[text.find("the static trial is") - 40:][:160]))
print("report: %s, %d pages, with the patient's name and the torque table" % (pdf, pages))
if shots:  # every page, to look at
    run("pdftoppm", "-png", "-r", "60", pdf, os.path.join(shots, "08-report-page"))

# ---------------------------------------------------------------- 5. the CLI chain
s_trc, d_trc, out = (os.path.join(tmp, n) for n in ("static.trc", "dynamic.trc", "torques.csv"))
run(cli, "--db", db, "reconstruct", "--trial", str(static_id), "--out", s_trc)
run(cli, "--db", db, "reconstruct", "--trial", str(dynamic_id), "--out", d_trc)
run(cli, "analyse", "--markers", d_trc, "--static", s_trc, "--mass", "62", "--height", "1.66",
    "--sex", "female", "--side", "right", "--out", out)
rows = list(csv.DictReader(open(out)))
worst = 0.0
for name in ("T10x1", "T10y1", "T10z1", "T12y1", "T21x2", "T32y2", "T32z2"):
    stored = [float(x) for x in run(probe, "series", db, str(dynamic_id), name).split()]
    want = [float(r[name]) if r[name] else float("nan") for r in rows]
    if len(stored) != len(want):
        fail("%s: %d stored samples, %d from the CLI" % (name, len(stored), len(want)))
    both = [(a, b) for a, b in zip(stored, want) if not (math.isnan(a) and math.isnan(b))]
    if not both or any(math.isnan(a) != math.isnan(b) for a, b in both):
        fail("%s: the valid frames differ (or none)" % name)
    span = max(b for a, b in both) - min(b for a, b in both)
    # The CLI's markers go through a TRC file (mm, a few decimals).
    for k, (a, b) in enumerate(both):
        worst = max(worst, abs(a - b) / max(span, 1e-9))
        if abs(a - b) > 1e-3 * max(span, 1.0):
            fail("%s frame %d: stored %.9g N·m, CLI %.9g N·m (range %.3g)" % (name, k, a, b, span))
print("ok: 7 torques stored by the window equal the CLI chain's (largest difference %.2g of "
      "the range)" % worst)

# ---------------------------------------------------------------- 6. figures
total = sum(x[3] for x in figures)
cpu = os.times()
print("whole session through the window: %d clicks, %d keys, %.1f s wall (%.1f min); by the "
      "model (%.0f s a click, %.1f s a key) %.1f min; CPU: the application %.1f s, this test "
      "%.1f s, its other children (db-probe, xdotool, the CLI) %.1f s; load %s"
      % (sum(x[1] for x in figures), sum(x[2] for x in figures), total, total / 60.0, CLICK_S,
         KEY_S, sum(x[5] for x in figures), app_cpu, cpu.user + cpu.system,
         cpu.children_user + cpu.children_system - app_cpu,
         open("/proc/loadavg").read().split()[0]))
