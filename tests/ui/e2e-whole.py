#!/usr/bin/python3
"""The whole demo session through the window only (issue 12): a fresh demo
store's second session (Demo Giulia Ferrari, 22 September 2025: its videos
only) taken from its videos to a printed report by real clicks and keys
(xdotool), the store read (db-probe, read-only) to decide what to do.

 1. Calibration: each camera's cube video chosen in the file chooser, then
    each point the card asks for: a click on its true image position (the
    demo video's <video>-truth.csv beside it, at the card's frame); Enter
    where the card offers its ring (checked in the store within 1 px of
    the truth, else undone and clicked); S where the cube hides it.
 2. The static and the dynamic trial digitised by bench-digitiser's
    simulated technician (its rules: e2e_technician.py; its reference is the
    first session's points of the same videos). Every stored measured point
    lies within 3 px of the virtual lab's truth (<video>-truth.csv).
 3. Analyse pressed in the header bar, the worker awaited.
 4. The report exported to PDF on the Report step (Export PDF…, the file
    named in the save dialog by keys): pdfinfo's pages, pdftotext's
    patient name and torque table.
 5. The stored analysis' torques equal the CLI chain's on the points the
    store holds (`armdyn-cli reconstruct --trial` ×2 + `analyse`).
 6. The clicks, keys and wall time of each step are printed, and the
    minutes of the technician's model (3 s a click, 0.5 s a key).

E2E_WHOLE_DEBUG=1 prints every tracking run and every decision of the
technician (each click's stored point, each review), so that two runs can
be diffed (ARMDYN_DIG_DEBUG=1: the application prints each marker's stop).
usage: e2e-whole.py ARMDYN ARMDYN_CLI DB_PROBE   (exit 77 = skipped)
"""
import csv
import math
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e_util import fail, run, wait_for, xdo  # noqa: E402
import e2e_util as e2e  # noqa: E402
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
e2e.open_session(win, "Demo Giulia Ferrari", ["2025-09-22", "22/09/2025"], last=False)

# ---------------------------------------------------------------- 1. calibration
t0, c0, k0 = time.time(), counts["clicks"], counts["keys"]
e2e.show_step(win, "Calibration")
wait_for(lambda: win.child(name="Camera 1 cube frame", retry=False), "the calibration cards")


def drafts(session):
    """{camera: (image path, frame, [(i, u, v)])} of the session's calibration drafts."""
    out = {}
    for line in run(probe, "drafts", db, str(session)).splitlines():
        f = line.split("|")
        if f[0] == "draft":
            cur = out[int(f[1])] = (f[2], int(f[3]), [])
        elif f[0] == "draft-point":
            cur[2].append((int(f[1]), float(f[2]), float(f[3])))
    return out


def placed(c):
    """[(i, u, v)] of camera c's control points in the store: the draft's,
    or the calibration's once the last point made it (the draft then goes)."""
    d = drafts(2)
    if c - 1 in d:
        return d[c - 1][2]
    out, cam = [], None
    for line in run(probe, "calib", db, "2").splitlines():
        f = line.split("|")
        if f[0] == "camera":
            cam = int(f[1])
        elif f[0] == "point" and cam == c - 1:
            out.append((int(f[1]), float(f[2]), float(f[3])))
    return out


def truth_csv(path):
    """{frame: {name: (u, v, visible)}} from <video>-truth.csv: the
    projected position, also of a point the cube hides."""
    out = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            out.setdefault(int(r["frame"]), {})[r["marker"]] = (float(r["u"]), float(r["v"]),
                                                                r["visible"] == "1")
    return out


CAL_NEAR_PX = 1.0  # a ring this close to the true point is accepted (Enter)
rings = [0, 0]  # rings accepted, of which undone and clicked
cal_wait = [0.0]  # s: the card's answer to a click or key (the machine's time)
title = "Choose the Cube Video"
for c in (1, 2):
    chooser_button = "Choose the cube video of camera %d" % c
    e2e.click_until(lambda: win.child(name=chooser_button, roleName="push button", retry=False),
                    "camera %d's Choose button" % c,
                    lambda: e2e.x_windows("--name", title), "the file chooser")
    counts["clicks"] += 1
    chooser = wait_for(lambda: app.child(name=title, retry=False), "the chooser on the bus")
    e2e.steady(chooser)
    cell = wait_for(lambda: chooser.child(name="cube-cam%d.mp4" % c, roleName="table cell",
                                          retry=False), "cube-cam%d.mp4 in the chooser" % c)
    cell.grabFocus()
    e2e.click_until(lambda: chooser.child(name="Open", roleName="push button", retry=False),
                    "the chooser's Open", lambda: not e2e.x_windows("--name", title),
                    "the chooser to close")
    counts["clicks"] += 1
    wait_for(lambda: c - 1 in drafts(2), "camera %d's cube video in the store" % c)

for c in (1, 2):
    view = win.child(name="Camera %d cube frame" % c)
    label = win.child(name="Camera %d next point" % c)
    image, frame, _ = drafts(2)[c - 1]
    every = truth_csv(image[:-4] + "-truth.csv")  # the cube stands still: any frame
    truth = every.get(frame, every[max(every)])
    size = tuple(int(x) for x in
                 re.findall(r"\d+", run("ffprobe", "-v", "error", "-select_streams", "v:0",
                                        "-show_entries", "stream=width,height", "-of",
                                        "csv=p=0", image))[:2])
    e2e.steady(view)
    focused = False
    for k in range(40):
        text = label.queryText().getText(0, -1)
        words = text.split()
        if len(words) < 3 or words[1] != "point":
            break
        u, v, seen = truth[words[2]]
        if not seen or "Enter" in text:
            if not focused:  # the keyboard to the card's view (Tab, counted as a key)
                view.grabFocus()
                counts["keys"] += 1
                focused = True
            before = placed(c) if seen else None
            key("s" if not seen else "Return")
        else:
            click_at(view, u, v, size)
            focused = True
        w0 = time.time()
        wait_for(lambda: label.queryText().getText(0, -1) != text,
                 "the next point after %s" % words[2], 15)
        cal_wait[0] += time.time() - w0
        if seen and "Enter" in text:
            # The ring accepted: undone and clicked when it was not on the ball.
            new = wait_for(lambda: [q for q in placed(c) if q not in before],
                           "the accepted ring of point %s in the store" % words[2], 5,
                           give_up=False) or []
            if not new or math.hypot(new[0][1] - u, new[0][2] - v) > CAL_NEAR_PX:
                key("ctrl+z")
                wait_for(lambda: label.queryText().getText(0, -1) == text,
                         "point %s asked again after Ctrl+Z" % words[2], 15)
                click_at(view, u, v, size)
                wait_for(lambda: label.queryText().getText(0, -1) != text,
                         "the next point after %s" % words[2], 15)
                rings[1] += 1
            rings[0] += 1
xdo("mousemove", 5, 995)
cal = [l.split("|") for l in run(probe, "calib", db, "2").splitlines() if l.startswith("camera")]
if len(cal) != 2:
    fail("after the clicks the store holds %d calibrated cameras for session 2" % len(cal))
e3d = float(cal[0][8])
print("calibration: 3D error %.2f mm, RMS %s / %s px; %d rings accepted by Enter (%d of them "
      "undone and clicked)" % (e3d, cal[0][7], cal[1][7], rings[0], rings[1]))
if not e3d < 5.0:
    fail("3D error %.2f mm with the true points clicked or accepted" % e3d)
step_done("calibration", t0, c0, k0, cal_wait[0])

# ---------------------------------------------------------------- 2. digitising
size = (int(cal[0][2]), int(cal[0][3]))


def digitise(kind, step, deadline):
    """The trial of that kind digitised by bench-digitiser's technician
    (e2e_technician.py); the stored measured points checked against the
    reference. Returns the trial's id."""
    t0, c0, k0 = time.time(), counts["clicks"], counts["keys"]
    trials = e2e.probe_trials(probe, db, kind)
    ref = e2e.probe_points(probe, db, trials[1][0])
    trial, nf = trials[2][:2]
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
    # Against the virtual lab's truth (the <video>-truth.csv beside each
    # video, at trial frame + the video's sync offset): every measured point.
    labels = {int(x.split(":")[0]): x.split(":")[1]
              for x in [l for l in run(probe, "trial-markers", db, "2").splitlines()
                        if l.split("|")[1] == str(trial)][0].split("|")[5].split(",")}
    truth = {}
    for line in run(probe, "videos", db, str(trial)).splitlines():
        _, c, offset, path = line.split("|", 3)
        for f, by_name in truth_csv(path[:-4] + "-truth.csv").items():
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
    rows = [l.split("|") for l in run(probe, "trials", db, "2").splitlines()]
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

# ---------------------------------------------------------------- 4. the report
# Export PDF… on the Report step; the file named in the save dialog by keys.
t0, c0, k0 = time.time(), counts["clicks"], counts["keys"]
e2e.show_step(win, "Report")
export = wait_for(lambda: win.child(name="Export the report as PDF", roleName="push button",
                                    retry=False), "the Report step's Export PDF… button")
wait_for(lambda: export.sensitive, "the report's pages (Export PDF… sensitive)", 60)
time.sleep(1.0)  # the step's cross-fade over (the screenshot caught the Results under the pages)
e2e.shoot(os.path.join(artefacts, "whole-report.png"))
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
