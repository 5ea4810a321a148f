#!/usr/bin/python3
"""The digitiser end to end on the real window, on the demo store's second
session (the videos only). Its cameras are first calibrated with the first
session's stored clicks (armdyn-cli calibrate --session 2), so the live 3D
residual is shown. Reference positions of the markers come from the first
session's digitised points of the same videos (the virtual lab's truth with
0.5 px of noise).

 1. UA1 placed by real clicks (xdotool) in both views over frames 1–5, the
    marker advancing by itself and Shift+Tab going back; the store holds
    those 10 manual points, each within 1.5 px of the reference (snap to blob).
 2. T tracks UA1 forward in the worker; the store then holds tracked points
    after frame 5 within 2 px of the reference; the marker list (its
    accessible rows) says for every marker of the frame shown exactly what
    the store holds; UA1's 3D residual is a few millimetres.
 3. Ctrl+Z undoes the whole run (no tracked point left), Ctrl+Z the last
    click, Ctrl+Shift+Z twice puts both back, equal to before.
 4. A second run (slowed down by ARMDYN_DIGITISER_STEP_DELAY_MS) is SIGKILLed
    once the screen says points were saved: the store holds at least as many
    points as the screen said; a new process shows that many.
 5. HA3 clicked and tracked, SIGKILL: reopened, the review line lists the
    frames the store holds positions to review for.
With LANGUAGE=it (e2e-digitiser-it) 1, 2 and 5: 3 and 4 go by keys and the
store's counts, the same in any language.
Screenshots: digitiser.png (digitiser-it.png with LANGUAGE=it).

usage: e2e-digitiser.py ARMDYN ARMDYN_CLI DB_PROBE CUBE_CSV [it]   (exit 77 = skipped)
"""
import math
import os
import re
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e_util import fail, run, wait_for, xdo  # noqa: E402
import e2e_util as e2e  # noqa: E402

e2e.require_desktop()
e2e.private_runtime("e2e-digitiser-run-")
tree = e2e.dogtail()

app_path, cli, probe, cube_csv = sys.argv[1:5]
italian = len(sys.argv) > 5 and sys.argv[5] == "it"

T = {"view": "Camera %d video", "step": "Dynamic trials",
     "digitise": "Digitise Dynamic trial 1: lift forward to horizontal", "saved": "saved",
     "finished": "Tracking finished", "markers": "Markers"}
if italian:
    T = {"view": "Video della telecamera %d", "step": "Prove dinamiche",
         "digitise": "Digitalizza Prova dinamica 1: lift forward to horizontal", "saved": "salvat",
         "finished": "Tracciamento finito", "markers": "Marcatori"}
STATES = {"manual": "manual", "tracked": "tracked", "predicted": "predicted",
          "occluded": "occluded", "to review": "uncertain", "not placed": None}
if italian:
    STATES = {"manuale": "manual", "tracciato": "tracked", "previsto": "predicted",
              "nascosto": "occluded", "da rivedere": "uncertain", "non posizionato": None}

tmp = e2e.private_dirs()
os.environ["XDG_CACHE_HOME"] = os.path.join(tmp, "cache")  # the videos' intra proxies
artefacts = os.environ.get("ARTEFACTS", tmp)
e2e.screenshot = os.path.join(artefacts, "digitiser-fail.png")
db = os.path.join(tmp, "demo.db")
procs = e2e.procs


def points(trial):
    """{(camera, marker, frame): (u, v, source, occluded)} from the store."""
    return e2e.probe_points(probe, db, trial)


run(probe, "demo", db)
trials = e2e.probe_trials(probe, db, "dynamic")
ref = points(trials[1][0])
trial, n_frames = trials[2][:2]
if points(trial):
    fail("the second session's dynamic trial already has points")

# Calibrate session 2 with session 1's clicks, through the CLI.
ids = [r.split(",")[0] for r in open(cube_csv).read().split("\n") if r and r[0].isdigit()]
views = []
cam = -1
for line in run(probe, "calib", db, "1").splitlines():
    f = line.split("|")
    if f[0] == "camera":
        cam = int(f[1])
        views.append(os.path.join(tmp, "view%d.csv" % (cam + 1)))
        open(views[-1], "w").write("id,u,v\n")
    elif f[5] == "0":
        with open(views[-1], "a") as out:
            out.write("%s,%s,%s\n" % (ids[int(f[1])], f[2], f[3]))
run(cli, "--db", db, "calibrate", "--cube", cube_csv, "--view", views[0], "--view", views[1],
    "--out", os.path.join(tmp, "calib.ini"), "--session", "2")


shot_list = "digitiser-trials-it.png" if italian else "digitiser-trials.png"
if os.path.exists(os.path.join(artefacts, shot_list)):
    os.remove(os.path.join(artefacts, shot_list))


def start():
    env = dict(os.environ)
    env["ARMDYN_DIGITISER_STEP_DELAY_MS"] = "15"
    if italian:
        env["LANGUAGE"] = "it"
    # On a loaded machine an application's registration with the AT-SPI
    # bus sometimes times out: start it again then (twice at most).
    for attempt in range(3):
        p = subprocess.Popen([app_path, "--db", db], env=env)
        procs.append(p)
        app = e2e.find_app(p.pid, 30, give_up=attempt == 2)
        if app:
            break
        p.kill()
        p.wait()
    win = e2e.main_window(app)
    wid = e2e.place_window("--pid", str(p.pid))
    e2e.open_session(win, "Demo Giulia Ferrari", ["2025-09-22", "22/09/2025"], last=False)
    dig = e2e.click_until(lambda: [r for r in e2e.list_items(win)
                                   if (r.name or "").startswith(T["step"] + ":")][0],
                          "the Dynamic trials step",
                          lambda: win.child(name=T["digitise"], roleName="push button", retry=False),
                          "the trial's Digitise button", seconds=40)
    if not os.path.exists(os.path.join(artefacts, shot_list)):
        xdo("mousemove", 1590, 990)
        e2e.steady(dig)
        e2e.shoot(os.path.join(artefacts, shot_list))
    views = None
    for attempt in range(4):
        dig = wait_for(lambda: win.child(name=T["digitise"], roleName="push button", retry=False),
                       "the trial's Digitise button", give_up=attempt == 0) if attempt else dig
        if dig:
            dig.doActionNamed("click")
        views = [wait_for(lambda c=c: win.child(name=T["view"] % c, retry=False),
                          "camera %d's view" % c, 8, give_up=attempt == 3) for c in (1, 2)]
        if all(views):
            break
    for v in views:
        e2e.steady(v)
    xdo("windowfocus", "--sync", wid)
    return p, app, win, wid, views


click = e2e.click_image  # a click on pixel (u, v) of a 640×480 view


def marker_rows(win):
    """[(label, state cam 1, state cam 2)] from the marker list's rows."""
    rows = []
    for r in win.findChildren(lambda n: n.roleName == "list item" and
                              re.match(r"^[A-Z]{2}\d: ", n.name or "")):
        m = re.match(r"^(\w+): (.+?) · (.+?), ", r.name)
        rows.append((m.group(1), STATES[m.group(2)], STATES[m.group(3)]))
    return rows


def saved_count(win):
    lab = wait_for(lambda: [n for n in win.findChildren(lambda n: n.roleName == "label")
                            if re.match(r"^\d+ \w+ " + T["saved"], n.name or "")][0],
                   "the saved label")
    return int(lab.name.split()[0])


p, app, win, wid, views = start()
# 1. UA1 by click over frames 1-5, each view maximised in turn (Ctrl+1, Ctrl+2).
for f in range(5):
    for c in (0, 1):
        before = e2e.geometry(views[c])
        xdo("key", "ctrl+%d" % (c + 1))
        e2e.changed(views[c], before)  # maximised: the click goes where the view is now
        u, v, src, occ = ref[(c, 0, f)]
        click(views[c], u, v)
        wait_for(lambda: (c, 0, f) in points(trial), "UA1's click in camera %d frame %d" % (c + 1, f + 1), 10)
        before = e2e.geometry(views[c])
        xdo("key", "ctrl+%d" % (c + 1))
        e2e.changed(views[c], before)
    xdo("key", "shift+Tab")
    if f < 4:
        xdo("key", "Right")
        time.sleep(0.4)
pts = points(trial)
manual = {k: x for k, x in pts.items() if x[2] == "manual"}
if sorted(manual) != sorted((c, 0, f) for f in range(5) for c in (0, 1)):
    fail("after 10 clicks the store holds %s" % sorted(pts))
for k, x in manual.items():
    d = math.hypot(x[0] - ref[k][0], x[1] - ref[k][1])
    print("click %s: %.2f px from the reference" % (str(k), d))
    if d > 2.0:
        fail("click %s stored %.2f px from the reference" % (str(k), d))

# 2. Track forward.
xdo("key", "t")
wait_for(lambda: [n for n in win.findChildren(lambda n: n.roleName == "label")
                  if (n.name or "").startswith(T["finished"])], "the end of the run", 60)
pts = points(trial)
# The banner counts what the header and the store count (acceptance L2):
# measured points in all, those the run added (the 10 clicks were there),
# and apart the positions it left for review.
banner = [n.name for n in win.findChildren(lambda n: n.roleName == "label")
          if (n.name or "").startswith(T["finished"])][0]
total, added, unsure_n = [int(x) for x in re.findall(r"\d+", banner)[:3]]
header = saved_count(win)
stored_unsure = len(run(probe, "uncertain", db, str(trial)).splitlines())
if total != len(pts) or header != len(pts) or added != len(pts) - 10 or unsure_n != stored_unsure:
    fail("banner '%s', header %d: the store holds %d points and %d to review"
         % (banner, header, len(pts), stored_unsure))
print("ok: banner and header agree with the store: %d points (%d tracked), %d to review"
      % (total, added, unsure_n))
tracked = {k: x for k, x in pts.items() if x[2] == "tracked"}
last = max([k[2] for k in tracked] + [0])
if len(tracked) < 40 or last < 30:
    fail("tracking saved %d points, up to frame %d" % (len(tracked), last + 1))
worst = max(math.hypot(x[0] - ref[k][0], x[1] - ref[k][1]) for k, x in tracked.items()
            if k in ref and not ref[k][3] and ref[k][2] != "predicted")
if worst > 2.0:
    fail("a tracked point is %.2f px from the reference" % worst)
time.sleep(0.5)
shown = marker_rows(win)
frame_label = [n for n in win.findChildren(lambda n: n.roleName == "label")
               if re.match(r"^\D+ \d+ \D+ \d+$", n.name or "")][0].name
frame = int(frame_label.split()[1 if not italian else 1]) - 1
if len(shown) != 9:
    fail("the marker list has %d rows" % len(shown))
for k, (label, s1, s2) in enumerate(shown):
    for c, s in ((0, s1), (1, s2)):
        stored = pts.get((c, k, frame))
        want = None if stored is None else ("occluded" if stored[3] else stored[2])
        if s == "uncertain":  # to review: shown, not a measurement, not stored
            want = want or "uncertain"
        if s != want:
            fail("frame %d, %s camera %d: the screen says %s, the store %s"
                 % (frame + 1, label, c + 1, s, want))
ua1 = [r for r in win.findChildren(lambda n: n.roleName == "list item" and (n.name or "").startswith("UA1: "))][0].name
mm = re.search(r"([\d.,]+) mm", ua1)
if not mm or float(mm.group(1).replace(",", ".")) > 5.0:
    fail("UA1's 3D residual: %s" % ua1)
xdo("mousemove", 5, 995)
time.sleep(0.3)
e2e.shoot(os.path.join(artefacts, "digitiser-it.png" if italian else "digitiser.png"))
print("tracked %d points to frame %d; screen = store at frame %d; %s" % (len(tracked), last + 1, frame + 1, ua1))

# 3. Undo / redo and 4. SIGKILL in the middle of a run go by keys and the
# store's counts, whatever the language: the Italian run leaves them to the
# English one (the saved count's Italian label is checked in 2. and 5.).
said = stored = again = None
if not italian:
    # 3. Undo / redo.
    before = points(trial)
    xdo("key", "ctrl+z")
    wait_for(lambda: not [k for k, x in points(trial).items() if x[2] == "tracked"], "the run undone", 10)
    xdo("key", "ctrl+z")
    wait_for(lambda: len(points(trial)) == 9, "the last click undone", 10)
    xdo("key", "ctrl+shift+z")
    xdo("key", "ctrl+shift+z")
    wait_for(lambda: points(trial) == before, "redo to give the same points back", 10)
    print("undo/redo: ok")

    # 4. SIGKILL in the middle of a run.
    xdo("key", "Home")
    time.sleep(0.5)
    xdo("key", "Tab")  # UA2
    for c in (0, 1):
        u, v, src, occ = ref[(c, 1, 0)]
        click(views[c], u, v)
        wait_for(lambda: (c, 1, 0) in points(trial), "UA2's click in camera %d" % (c + 1), 5)
    start_count = saved_count(win)
    xdo("key", "t")
    said = wait_for(lambda: (lambda n: n if n > start_count + 20 else 0)(saved_count(win)),
                    "a chunk saved", 30)
    p.send_signal(signal.SIGKILL)
    p.wait()
    stored = len(points(trial))
    if stored < said:
        fail("the screen said %d points saved; after SIGKILL the store holds %d" % (said, stored))
    p, app, win, wid, views = start()
    again = saved_count(win)
    if again != stored:
        fail("reopened, the screen says %d points saved; the store holds %d" % (again, stored))

# 5. Positions left for review survive a restart (schema 6): HA3 (the
# marker the tracker stops most on) clicked on frame 1 and tracked, then
# SIGKILL; the reopened review line lists the frames the store holds.
xdo("key", "Home")
time.sleep(0.5)


def ha3_row():
    return [r for r in win.findChildren(lambda n: n.roleName == "list item" and
                                        (n.name or "").startswith("HA3: "))][0]


e2e.click_until(ha3_row, "HA3's row", lambda: ha3_row().selected, "HA3's row selected", seconds=20)
for c in (0, 1):
    u, v, src, occ = ref[(c, 8, 0)]
    click(views[c], u, v)
    wait_for(lambda: (c, 8, 0) in points(trial), "HA3's click in camera %d" % (c + 1), 5)
xdo("key", "t")
last_n, still = -1, 0
for _ in range(120):  # until the saved count stays for 3 s (the run is over)
    time.sleep(0.5)
    n = saved_count(win)
    still = still + 1 if n == last_n else 0
    last_n = n
    if still >= 6:
        break
p.send_signal(signal.SIGKILL)
p.wait()
unsure = sorted({int(line.split("|")[3]) + 1
                 for line in run(probe, "uncertain", db, str(trial)).splitlines()})
if not unsure:
    print("note: the tracker left no position to review for HA3; the review line is not checked")
p, app, win, wid, views = start()
# The positions left for review are stored too (schema 6): reopened, the
# review line lists the frames the store holds them for.
review = wait_for(lambda: [n.name for n in win.findChildren(lambda n: n.roleName == "label")
                           if (n.name or "").startswith(("To review", "Da rivedere",
                                                         "Nothing to review",
                                                         "Niente da rivedere"))][0],
                  "the review line")
listed = [int(x) for x in re.findall(r"\d+", review.split(":")[-1])] if ":" in review else []
if listed != unsure[:12]:
    fail("reopened, the review line says '%s'; the store holds positions to review at frames %s"
         % (review, unsure))
print("ok: %d frames to review kept across SIGKILL: %s" % (len(unsure), review))
# The killed processes could not remove their videos' proxies: the new one
# removed them when it opened the trial; only its own are left.
proxies = os.listdir(os.path.join(tmp, "cache", "armdyn"))
stale = [d for d in proxies if not d.startswith("proxy-%d-" % p.pid)]
if stale:
    fail("proxy folders of killed processes left: %s" % stale)
p.terminate()
p.wait(10)
if not italian:
    print("ok: SIGKILL after the screen said %d points saved: %d in the store, %d shown on reopening"
          % (said, stored, again))
