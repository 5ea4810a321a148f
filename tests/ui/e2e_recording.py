"""e2e_recording.py — the one-recording session's steps for e2e-whole.py:
each camera's recording (the demo's cam1.mp4, cam2.mp4: the cube, static
and dynamic takes one after the other) and its truth, the calibration
drafts the store keeps, a file chosen in a file chooser by its name typed,
a calibration card's points placed, and a trial added on the Add Trial
preview by its frames.

`w` is the walk's state (e2e-whole.py's Walk): the application and its
window on the bus (app, win), db-probe and the store (probe, db), the
session, the counts of clicks and keys, key() and click_at(), shot().
"""
import csv
import math
import os
import re
import time

import e2e_util as e2e
from e2e_words import T, number, pattern
from e2e_util import fail, run, wait_for, xdo

TAKES = ("cube", "static", "dynamic")  # in each recording, in this order
CAL_NEAR_PX = 1.0  # a ring this close to the true point is accepted (Enter)


def truth_csv(path, shift=0, out=None):
    """{frame + shift: {name: (u, v, visible)}} from <video>-truth.csv:
    the projected position, also of a point the cube hides."""
    out = {} if out is None else out
    with open(path) as f:
        for r in csv.DictReader(f):
            out.setdefault(int(r["frame"]) + shift, {})[r["marker"]] = (
                float(r["u"]), float(r["v"]), r["visible"] == "1")
    return out


def frames_of(path):
    return int(run("ffprobe", "-v", "error", "-count_packets", "-select_streams", "v:0",
                   "-show_entries", "stream=nb_read_packets", "-of", "csv=p=0", path))


def recordings(videos):
    """(takes, truth): takes[c][kind] the frame of camera c's recording
    where that take starts; truth[c] the recording's truth, the takes'
    truths each shifted by the frames before it. Fails when a recording is
    not its three takes one after the other."""
    takes, truth = [{}, {}], [{}, {}]
    for c in (0, 1):
        at = 0
        for kind in TAKES:
            take = os.path.join(videos, "%s-cam%d.mp4" % (kind, c + 1))
            takes[c][kind] = at
            truth_csv(take[:-4] + "-truth.csv", at, truth[c])
            at += frames_of(take)
        if at != frames_of(os.path.join(videos, "cam%d.mp4" % (c + 1))):
            fail("cam%d.mp4 is not its three takes one after the other" % (c + 1))
    return takes, truth


def drafts(w):
    """{camera: (image path, frame, [(i, u, v)])} of the session's calibration drafts."""
    out = {}
    for line in run(w.probe, "drafts", w.db, str(w.session)).splitlines():
        f = line.split("|")
        if f[0] == "draft":
            cur = out[int(f[1])] = (f[2], int(f[3]), [])
        elif f[0] == "draft-point":
            cur[2].append((int(f[1]), float(f[2]), float(f[3])))
    return out


def placed(w, c):
    """[(i, u, v)] of camera c's control points in the store: the draft's,
    or the calibration's once the last point made it (the draft then goes)."""
    d = drafts(w)
    if c - 1 in d:
        return d[c - 1][2]
    out, cam = [], None
    for line in run(w.probe, "calib", w.db, str(w.session)).splitlines():
        f = line.split("|")
        if f[0] == "camera":
            cam = int(f[1])
        elif f[0] == "point" and cam == c - 1:
            out.append((int(f[1]), float(f[2]), float(f[3])))
    return out


def choose_file(w, button, title, name, where):
    """The file chooser opened by a click on `button`, the file `name`
    (in the folder it opens on) typed in its location entry, Open."""
    e2e.click_until(button, "the button of the %s" % where,
                    lambda: e2e.x_windows("--name", "^%s$" % title), "the file chooser")
    w.counts["clicks"] += 1
    chooser = wait_for(lambda: w.app.child(name=title, retry=False), "the chooser on the bus")
    e2e.steady(chooser)
    xdo("windowfocus", "--sync", e2e.x_windows("--name", "^%s$" % title)[-1])
    w.key("ctrl+l")
    time.sleep(0.3)
    xdo("type", "--delay", "15", name)
    w.counts["keys"] += 1
    time.sleep(0.3)
    w.key("Return")
    wait_for(lambda: not e2e.x_windows("--name", "^%s$" % title), "the chooser to close")


def place_points(w, c, truth, frame):
    """Camera c's card: each point it asks for clicked on its true image
    position (`truth`: {name: (u, v, visible)}), Enter where it offers its
    ring (checked in the store within CAL_NEAR_PX of the truth, else undone
    and clicked), S where the cube hides it. The first point must be stored
    on `frame`. Returns (rings accepted, of them undone and clicked, the
    seconds the card took to answer)."""
    view = w.win.child(name=T("Camera %d cube frame") % c)
    label = w.win.child(name=T("Camera %d next point") % c)
    # "Next: point 12 — click it, or press Enter to accept the ring" (its ring offered)
    next_point = T("Next: point %s").split("%s")[0]
    ring = pattern("Next: point %s — click it, or press Enter to accept the ring")
    image = drafts(w)[c - 1][0]
    size = tuple(int(x) for x in
                 re.findall(r"\d+", run("ffprobe", "-v", "error", "-select_streams", "v:0",
                                        "-show_entries", "stream=width,height", "-of",
                                        "csv=p=0", image))[:2])
    e2e.steady(view)
    focused, rings, undone, waited = False, 0, 0, 0.0
    for k in range(40):
        text = label.queryText().getText(0, -1)
        if not text.startswith(next_point):
            break
        words = [None, None, text[len(next_point):].split()[0]]  # (the point's id third)
        offered = ring.match(text) is not None
        u, v, seen = truth[words[2]]
        if not seen or offered:
            if not focused:  # the keyboard to the card's view (Tab, counted as a key)
                view.grabFocus()
                w.counts["keys"] += 1
                focused = True
            before = placed(w, c) if seen else None
            w.key("s" if not seen else "Return")
        else:
            w.click_at(view, u, v, size)
            focused = True
        w0 = time.time()
        wait_for(lambda: label.queryText().getText(0, -1) != text,
                 "the next point after %s" % words[2], 15)
        waited += time.time() - w0
        if k == 0 and drafts(w)[c - 1][1] != frame:
            fail("camera %d's first point stored on frame %d, not the cube frame chosen (%d)"
                 % (c, drafts(w)[c - 1][1], frame))
        if seen and offered:
            # The ring accepted: undone and clicked when it was not on the ball.
            new = wait_for(lambda: [q for q in placed(w, c) if q not in before],
                           "the accepted ring of point %s in the store" % words[2], 5,
                           give_up=False) or []
            if not new or math.hypot(new[0][1] - u, new[0][2] - v) > CAL_NEAR_PX:
                w.key("ctrl+z")
                wait_for(lambda: label.queryText().getText(0, -1) == text,
                         "point %s asked again after Ctrl+Z" % words[2], 15)
                w.click_at(view, u, v, size)
                wait_for(lambda: label.queryText().getText(0, -1) != text,
                         "the next point after %s" % words[2], 15)
                undone += 1
            rings += 1
    return rings, undone, waited


def session_trial(w, kind):
    """The id of the session's trial of that kind (None before it)."""
    ids = [int(f[0]) for f in (l.split("|") for l in run(w.probe, "trials", w.db, str(w.session))
                               .splitlines()) if f[1] == kind]
    return ids[0] if ids else None


def add_trial(w, takes, kind, step, label_text):
    """The trial of that kind added with Add Trial… from the two
    recordings: Find from the Sound (must give the frames the demo filmed
    camera 2 late), First and Last chosen on the preview (its frame number
    typed, Set as First / Set as Last) as the frames the first session's
    trial of that kind has in its take, Add; the store's trial checked.
    Returns its id."""
    first_trial = e2e.probe_trials(w.probe, w.db, kind, sessions=(1,))[1]
    starts = {int(l.split("|")[1]): int(l.split("|")[2])
              for l in run(w.probe, "videos", w.db, str(first_trial[0])).splitlines()}
    first = takes[0][kind] + starts[0]
    last = first + first_trial[1] - 1
    want_offset = first - (takes[1][kind] + starts[1])
    e2e.show_step(w.win, step)
    title = T("Add %s Trial" % kind.capitalize())
    e2e.click_until(lambda: w.win.child(name=T("_Add Trial…"), roleName="push button",
                                        retry=False),
                    "the Add Trial… button", lambda: e2e.x_windows("--name", "^%s$" % title),
                    "the Add Trial dialog")
    w.counts["clicks"] += 1
    dlg = wait_for(lambda: w.app.child(name=title, roleName="dialog", retry=False),
                   "the dialog on the bus")
    e2e.steady(dlg)
    dlg.child(name=T("Label")).grabFocus()
    xdo("type", "--delay", "15", label_text)
    w.counts["keys"] += 1
    for c in (1, 2):
        choose_file(w, lambda: dlg.child(name=T("Video of camera %d") % c, retry=False),
                    T("Video of camera %d") % c, "cam%d.mp4" % c, "dialog's camera %d" % c)
    frames_at = pattern("%d frames at %s Hz", whole=False)
    wait_for(lambda: len(dlg.findChildren(lambda n: n.roleName == "label" and
                                          frames_at.search(n.name or ""))) == 2,
             "both recordings read", 30)
    sound = dlg.child(name=T("Find from the _Sound"), roleName="push button")
    wait_for(lambda: sound.sensitive, "Find from the Sound sensitive", 30)
    offset = dlg.child(name=T("Camera 2 offset in frames"))
    e2e.click_until(lambda: sound, "Find from the Sound",
                    lambda: int(offset.queryValue().currentValue) != 0, "the offset found", 60)
    w.counts["clicks"] += 1
    got = int(offset.queryValue().currentValue)
    if got != want_offset:
        fail("%s trial: Find from the Sound on the recordings gives %d frames, the demo filmed "
             "camera 2 %d late" % (kind, got, want_offset))
    frame = dlg.child(name=T("Camera 1 frame"), roleName="spin button")
    wait_for(lambda: frame.sensitive, "the preview's frame number", 30)
    for at, button, spin in ((first, T("Set as _First"), T("First frame")),
                             (last, T("Set as _Last"), T("Last frame"))):
        frame.grabFocus()
        w.key("ctrl+a")
        xdo("type", "--delay", "15", str(at))
        w.counts["keys"] += 1
        w.key("Tab")
        wait_for(lambda: int(frame.queryValue().currentValue) == at, "the preview at %d" % at)
        w.shot("04-%s-preview-%d" % (kind, at))
        e2e.click_until(lambda: dlg.child(name=button, roleName="push button", retry=False),
                        button, lambda: int(dlg.child(name=spin).queryValue().currentValue) == at,
                        "%s = %d" % (spin, at))
        w.counts["clicks"] += 1
    e2e.click_until(lambda: dlg.child(name=T("_Add"), roleName="push button", retry=False), "Add",
                    lambda: e2e.gone(dlg) or not e2e.x_windows("--name", "^%s$" % title),
                    "the dialog to close", seconds=60)
    w.counts["clicks"] += 1
    trial = wait_for(lambda: session_trial(w, kind), "the %s trial in the store" % kind)
    stored = {int(l.split("|")[1]): int(l.split("|")[2])
              for l in run(w.probe, "videos", w.db, str(trial)).splitlines()}
    if stored != {0: first, 1: first - want_offset}:
        fail("%s trial stored from frames %s; chosen camera 1's %d (camera 2's %d)"
             % (kind, stored, first, first - want_offset))
    rows = T("%d frames at %s Hz") % (first_trial[1], number("60.00"))
    wait_for(lambda: w.win.findChildren(lambda n: n.roleName == "label" and n.showing and
                                        (n.name or "").startswith(rows)),
             "the trial's row saying \"%s\"" % rows)
    print("%s trial added: cam1.mp4 frames %d–%d, offset %d (Find from the Sound)"
          % (kind, first, last, got))
    return trial
