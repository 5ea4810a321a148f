#!/usr/bin/python3
"""H (hold) and the Hold Still button on the real window, on the demo
store's second session's static trial (the videos only; the arm hangs
still, so every marker's truth is one position in all 150 frames).

 1. UA1 placed by real clicks (xdotool) in both views on frame 1, then the
    key H: the store holds UA1 as tracked (carried) in both cameras on the
    frames after frame 1 — at least 140 of the 149, one unbroken run from
    frame 2 — each within 1 px of the virtual lab's truth (the video's
    -truth.csv), and the header's "N points saved" says what the store holds.
 2. UA2 placed the same way, then a real click on the Hold Still button:
    UA2 carried the same way; UA1's points unchanged.
 3. Ctrl+Z undoes the button's hold in one step: UA2's carried points
    gone, its two clicks and all of UA1 kept.
Screenshot: digitiser-hold.png.

usage: e2e-digitiser-hold.py ARMDYN DB_PROBE   (exit 77 = skipped)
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

e2e.require_desktop()
e2e.private_runtime("e2e-digitiser-hold-run-")
tree = e2e.dogtail()

app_path, probe = sys.argv[1:3]
tmp = e2e.private_dirs()
os.environ["XDG_CACHE_HOME"] = os.path.join(tmp, "cache")
artefacts = os.environ.get("ARTEFACTS", tmp)
e2e.screenshot = os.path.join(artefacts, "digitiser-hold-fail.png")
db = os.path.join(tmp, "demo.db")


def points(trial):
    """{(camera, marker, frame): (u, v, source)} from the store."""
    return {key: x[:3] for key, x in e2e.probe_points(probe, db, trial).items()}


run(probe, "demo", db)
static = e2e.probe_trials(probe, db, "static")
ref = points(static[1][0])  # where the technician clicks: session 1's points
trial, n_frames, label = static[2]
if points(trial):
    fail("the second session's static trial already has points")

# The truth: the virtual lab's image positions, one per marker in every frame.
truth = {}
for c in (0, 1):
    with open(os.path.join(db + "-videos", "static-cam%d-truth.csv" % (c + 1))) as fh:
        for row in csv.DictReader(fh):
            if row["marker"] in ("UA1", "UA2"):
                truth.setdefault((c, row["marker"]), set()).add((float(row["u"]), float(row["v"])))
for key, at in truth.items():
    if len(at) != 1:
        fail("the premise: %s camera %d does not stand still in the truth (%d positions)"
             % (key[1], key[0] + 1, len(at)))
truth = {key: at.pop() for key, at in truth.items()}

p = subprocess.Popen([app_path, "--db", db])
e2e.procs.append(p)
app = e2e.find_app(p.pid, 30)
win = e2e.main_window(app)
wid = e2e.place_window("--pid", str(p.pid))
e2e.open_session(win, "Demo Giulia Ferrari", ["2025-09-22"], last=False)
e2e.click_until(lambda: [r for r in e2e.list_items(win)
                         if (r.name or "").startswith("Static trial:")][0],
                "the Static trial step",
                lambda: win.child(name="Digitise Static trial: " + label, roleName="push button", retry=False),
                "the trial's Digitise button", seconds=40)
views = None
for attempt in range(4):
    dig = wait_for(lambda: win.child(name="Digitise Static trial: " + label, roleName="push button",
                                     retry=False), "the trial's Digitise button")
    dig.doActionNamed("click")
    views = [wait_for(lambda c=c: win.child(name="Camera %d video" % c, retry=False),
                      "camera %d's view" % c, 8, give_up=attempt == 3) for c in (1, 2)]
    if all(views):
        break
for v in views:
    e2e.steady(v)
xdo("windowfocus", "--sync", wid)


def saved_count():
    lab = wait_for(lambda: [n for n in win.findChildren(lambda n: n.roleName == "label")
                            if re.match(r"^\d+ \w+ saved", n.name or "")][0], "the saved label")
    return int(lab.name.split()[0])


def place(k, name):
    """Marker slot k clicked in both views on frame 1 at session 1's point."""
    for c in (0, 1):
        u, v, src = ref[(c, k, 0)]
        e2e.click_image(views[c], u, v)
        wait_for(lambda: (c, k, 0) in points(trial), "%s's click in camera %d" % (name, c + 1), 10)


def carried(k, name, what):
    """Checks slot k's carried points in both cameras against the truth."""
    pts = points(trial)
    for c in (0, 1):
        frames = sorted(f for (cc, kk, f), x in pts.items() if cc == c and kk == k and f > 0)
        if any(pts[(c, k, f)][2] != "tracked" for f in frames):
            fail("%s camera %d: a point after frame 1 is not tracked" % (name, c + 1))
        if len(frames) < 140 or frames != list(range(1, len(frames) + 1)):
            fail("%s (%s) camera %d: carried over %d frames (%s…), want >= 140 from frame 2"
                 % (name, what, c + 1, len(frames), frames[:5]))
        tu, tv = truth[(c, name)]
        worst = max(math.hypot(pts[(c, k, f)][0] - tu, pts[(c, k, f)][1] - tv) for f in frames)
        if worst > 1.0:
            fail("%s camera %d: a carried point %.2f px from the truth" % (name, c + 1, worst))
        print("ok: %s by %s, camera %d: frames 2-%d carried, worst %.2f px from the truth"
              % (name, what, c + 1, frames[-1] + 1, worst))
    want = len(pts)
    shown = wait_for(lambda: saved_count() == want, "the header to say %d points saved" % want)
    if not shown:
        fail("the header says %d points saved, the store holds %d" % (saved_count(), want))
    return pts


def settled(k):
    """The number of slot k's points once it stays the same for 1 s."""
    last, same = -1, 0
    for _ in range(60):
        n = len([1 for (c, kk, f) in points(trial) if kk == k])
        same = same + 1 if n == last and n > 2 else 0
        last = n
        if same >= 4:
            return n
        time.sleep(0.25)
    return last


# 1. UA1, then H.
place(0, "UA1")
xdo("key", "h")
wait_for(lambda: len([1 for key in points(trial) if key[1] == 0]) > 2 * 100, "UA1 held (H)", 30)
settled(0)
before = carried(0, "UA1", "H")

# 2. UA2 (now the current marker), then the Hold Still button.
place(1, "UA2")
e2e.click_until(lambda: win.child(name="Hold Still", roleName="push button", retry=False),
                "the Hold Still button",
                lambda: len([1 for key in points(trial) if key[1] == 1]) > 2 * 100,
                "UA2 held (the button)", seconds=40)
settled(1)
after = carried(1, "UA2", "the Hold Still button")
if {key: x for key, x in after.items() if key[1] == 0} != {key: x for key, x in before.items()
                                                          if key[1] == 0}:
    fail("UA1's points changed when UA2 was held")
xdo("mousemove", 5, 995)
time.sleep(0.3)
e2e.shoot(os.path.join(artefacts, "digitiser-hold.png"))

# 3. One Ctrl+Z undoes the whole hold.
xdo("key", "ctrl+z")
wait_for(lambda: len([1 for key in points(trial) if key[1] == 1]) == 2, "the hold undone", 10)
pts = points(trial)
if sorted(key for key in pts if key[1] == 1) != [(0, 1, 0), (1, 1, 0)] or \
        any(pts[key][2] != "manual" for key in pts if key[1] == 1):
    fail("after Ctrl+Z UA2 has %s" % sorted(key for key in pts if key[1] == 1))
if {key: x for key, x in pts.items() if key[1] == 0} != {key: x for key, x in before.items()
                                                        if key[1] == 0}:
    fail("Ctrl+Z of UA2's hold changed UA1's points")
print("ok: Ctrl+Z undid the hold in one step (UA2's 2 clicks and UA1's %d points kept)"
      % len([1 for key in pts if key[1] == 0]))
p.terminate()
p.wait(10)
