#!/usr/bin/python3
"""Drag and drop of video files onto the application, through the real X
drag-and-drop protocol (XDND) between two processes: a small GTK window of
this test offers the demo's two dynamic videos as text/uri-list, and
xdotool drags them with the mouse
 1. onto the Dynamic trials screen: Add Trial opens with camera 1 and
    camera 2 filled, in the order dropped (each card then reads its video:
    frames, rate, size);
 2. one file onto camera 1's card of that dialog: camera 1 now has that
    video (the other one), and refuses it under the card, since camera 2
    has it too; camera 2 keeps its own.
The truth is the files dropped: each card must name the file it was given.
Screenshot: drop.png.

usage: e2e-drop.py ARMDYN DB_PROBE   (exit 77 = skipped)
"""
import glob
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e_util import fail, wait_for, xdo  # noqa: E402
import e2e_util as e2e  # noqa: E402

e2e.require_desktop()
e2e.private_runtime("e2e-drop-run-")
tree = e2e.dogtail()

app_path, probe = sys.argv[1:3]
tmp = e2e.private_dirs()
artefacts = os.environ.get("ARTEFACTS", tmp)
e2e.screenshot = os.path.join(artefacts, "drop-failed.png")
db = os.path.join(tmp, "demo.db")

subprocess.run([probe, "demo", db], check=True)
videos = sorted(glob.glob(os.path.join(tmp, "**", "dynamic-cam*.mp4"), recursive=True))
if len(videos) != 2:
    fail("the demo's dynamic videos: %s" % videos)
cam1, cam2 = videos

# The drag source: a window of its own (another X client), bottom right.
SOURCE = r'''
import sys, gi
gi.require_version("Gtk", "3.0")
from gi.repository import Gtk, Gdk, GLib
uris = [GLib.filename_to_uri(p, None) for p in sys.argv[1:]]
w = Gtk.Window(title="drag-source")
w.set_default_size(180, 90)
w.move(1400, 880)
box = Gtk.EventBox()
box.add(Gtk.Label(label="%d files" % len(uris)))
w.add(box)
box.drag_source_set(Gdk.ModifierType.BUTTON1_MASK,
                    [Gtk.TargetEntry.new("text/uri-list", 0, 0)], Gdk.DragAction.COPY)
box.connect("drag-data-get", lambda wid, ctx, data, info, t: data.set_uris(uris))
w.connect("destroy", Gtk.main_quit)
w.show_all()
Gtk.main()
'''


def drag(files, x, y):
    """Drags `files` from a source window of this test to screen (x, y)."""
    env = dict(os.environ)
    env.pop("GTK_MODULES", None)
    src = subprocess.Popen([sys.executable, "-c", SOURCE] + files, env=env)
    e2e.procs.append(src)
    wid = wait_for(lambda: e2e.x_windows("--name", "^drag-source$")[0], "the drag source")
    xdo("windowmove", wid, 1400, 880)
    time.sleep(0.5)
    xdo("mousemove", 1490, 925)
    time.sleep(0.2)
    xdo("mousedown", 1)
    # Past GTK's drag threshold in small moves, then to the target.
    for k in range(1, 6):
        xdo("mousemove", 1490 - 4 * k, 925 - 4 * k)
        time.sleep(0.05)
    for k in range(1, 11):
        xdo("mousemove", int(1470 + (x - 1470) * k / 10), int(905 + (y - 905) * k / 10))
        time.sleep(0.08)
    time.sleep(0.4)
    xdo("mouseup", 1)
    time.sleep(0.8)
    src.terminate()
    src.wait(5)


p = subprocess.Popen([app_path, "--db", db])
e2e.procs.append(p)
app = e2e.find_app(p.pid, 30)
win = e2e.main_window(app)
e2e.place_window("--pid", str(p.pid))
e2e.open_session(win, "Demo Giulia Ferrari", ["2025-09-22"], last=False)
trials_list = e2e.click_until(lambda: [r for r in e2e.list_items(win)
                                       if (r.name or "").startswith("Dynamic trials:")][0],
                              "the Dynamic trials step",
                              lambda: win.child(name="Trials", retry=False), "the trials list",
                              seconds=40)
e2e.steady(trials_list)  # the screen slides in: the drop goes where it is now


def cards():
    """The file each camera card of the Add Trial dialog shows, and its facts line."""
    dlg = app.child(name="Add Dynamic Trial", roleName="dialog", retry=False)
    out = []
    for c in (1, 2):
        b = dlg.child(name="Video of camera %d" % c, retry=False)
        names = [n.name for n in b.findChildren(lambda n: bool(n.name))] + [b.name]
        out.append(names)
    facts = [n.name for n in dlg.findChildren(lambda n: n.roleName == "label" and
                                              " frames at " in (n.name or ""))]
    return dlg, out, facts


# 1. Both files onto the trials screen.
drag([cam1, cam2], 900, 500)
dlg, names, facts = wait_for(lambda: (lambda r: r if len(r[2]) == 2 else None)(cards()),
                             "Add Trial with both videos read", 30)
b1, b2 = os.path.basename(cam1), os.path.basename(cam2)
if b1 not in names[0] or b2 not in names[1]:
    fail("dropped %s, %s on the screen; the cards show %s" % (b1, b2, names))
print("ok: two files dropped on the trials screen: camera 1 %s, camera 2 %s; %s"
      % (b1, b2, facts))

# 2. One file onto camera 1's card: camera 2's video there.
card_btn = dlg.child(name="Video of camera 1")
e2e.steady(card_btn)
(cx, cy), (cw, ch) = card_btn.position, card_btn.size
drag([cam2], cx + cw // 2, cy + ch + 12)
too = "%s is camera 2's video too" % b2


def refused():
    return [n.name for n in dlg.findChildren(lambda n: n.roleName == "label" and
                                             (n.name or "").startswith(too))]


dlg, names, facts = wait_for(lambda: (lambda r: r if b2 in r[1][0] and refused() else None)(
    cards()), "camera 1's card to take the dropped video and refuse it", 30)
if b2 not in names[1]:
    fail("camera 2's card lost its video: %s" % names)
e2e.shoot(os.path.join(artefacts, "drop.png"))
print("ok: one file dropped on camera 1's card: camera 1 %s (refused: %s), camera 2 %s"
      % (b2, refused()[0], b2))
for q in e2e.procs:
    q.terminate()
