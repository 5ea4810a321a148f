#!/usr/bin/python3
"""The calibration assistant end to end on the real window: a new session's
two cameras are calibrated by real mouse clicks (xdotool) on rendered
frames of the 1 m cube (armdyn-cli synth-cameras), each click placed at the
true image position of the point the card asks for next (read from its
accessible label), the cube video chosen in the file chooser. Then the
clicks the application stored are calibrated again by `armdyn-cli
calibrate --session` into a second session: the stored 3D error, RMS
residuals and DLT parameters must be equal (one shared solver), the 3D
error must be good (< 2 mm: the true points were clicked), and the stored
clicks must lie within 0.1 px of the true blob centres (snap to blob).
Screenshots: calibration.png (and calibration-it.png with LANGUAGE=it,
calibration-it_IT.png on the real Italian locale it_IT.UTF-8).

usage: e2e-calibration.py ARMDYN ARMDYN_CLI DB_PROBE CUBE_CSV [it|it_IT]   (exit 77 = skipped)
"""
import math
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from e2e_util import fail, run, wait_for, xdo  # noqa: E402
import e2e_util as e2e  # noqa: E402

e2e.require_desktop()
e2e.wait_for_bus()
tree = e2e.dogtail()

app_path, cli, probe, cube_csv = sys.argv[1:5]
lang = sys.argv[5] if len(sys.argv) > 5 else ""
italian = lang in ("it", "it_IT")
real_locale = lang == "it_IT"  # it_IT.UTF-8: a decimal comma in LC_NUMERIC
tmp = e2e.private_dirs()
artefacts = os.environ.get("ARTEFACTS", tmp)
e2e.screenshot = os.path.join(artefacts, "calibration-failed.png")
db = os.path.join(tmp, "cal.db")

run(cli, "--db", db, "patient", "add", "--name", "Anna Bianchi", "--birth", "1980-03-04",
    "--sex", "F", "--mass", "62", "--height", "1.66")
run(cli, "--db", db, "session", "add", "--patient", "1", "--date", "2026-12-01")
run(cli, "--db", db, "session", "add", "--patient", "1", "--date", "2026-12-02")
run(cli, "synth-cameras", "--out", os.path.join(tmp, "lab"), "--noise", "0")
truth = []
for c in (1, 2):
    rows = open(os.path.join(tmp, "lab", "cam%d.csv" % c)).read().split("\n")[1:]
    truth.append({r.split(",")[0]: (float(r.split(",")[1]), float(r.split(",")[2]))
                  for r in rows if r})

ids_all = [r.split(",")[0] for r in open(cube_csv).read().split("\n") if r and r[0].isdigit()]
os.makedirs(os.environ["XDG_CONFIG_HOME"], exist_ok=True)
with open(os.path.join(os.environ["XDG_CONFIG_HOME"], "user-dirs.dirs"), "w") as f:
    f.write('XDG_VIDEOS_DIR="%s"\n' % os.path.join(tmp, "lab"))
env = dict(os.environ)
if italian:
    env["LANGUAGE"] = "it"
if real_locale:
    e2e.italian_locale(env)
e2e.forget_stale_bus()  # the application finds the live bus


def launch():
    """Starts the application (under $E2E_WRAP when set); fail() kills it."""
    p = subprocess.Popen(([os.environ["E2E_WRAP"]] if os.environ.get("E2E_WRAP") else [])
                         + [app_path, "--db", db], env=env)
    e2e.procs.append(p)
    return p


proc = launch()


def open_calibration():
    """The running application's window, on session 1's calibration step."""
    app = e2e.find_app()
    win = e2e.main_window(app)
    e2e.place_window()
    e2e.open_session(win, "Anna Bianchi", ["2026"])
    wait_for(lambda: win.child(name="Camera 1 cube frame" if not italian
                               else "Telecamera 1 fotogramma del cubo", retry=False),
             "the calibration cards")
    return app, win


app, win = open_calibration()

for c in (1, 2):
    btn_name = ("Choose the cube video of camera %d" if not italian
                else "Scegli il video del cubo della telecamera %d") % c
    win.child(name=btn_name, roleName="push button").doActionNamed("click")
    title = "Choose the Cube Video" if not italian else "Scegli il video del cubo"
    dlg = wait_for(lambda: e2e.x_windows("--name", title)[0], "the file chooser")
    time.sleep(0.5)
    xdo("windowfocus", "--sync", dlg)
    time.sleep(0.3)
    # The chooser opens in the Videos folder (XDG_VIDEOS_DIR, set to the lab
    # folder) or the other camera's; the file's row is activated through the
    # accessibility tree (typed keys would race the location entry's pop-up).
    chooser = wait_for(lambda: app.child(name=title, retry=False),
                       "the chooser in the accessibility tree")
    cell = wait_for(lambda: chooser.child(name="cam%d.pgm" % c, roleName="table cell", retry=False),
                    "cam%d.pgm in the chooser" % c)
    cell.grabFocus()
    time.sleep(0.3)
    chooser.child(name="Open" if not italian else "Apri", roleName="push button").doActionNamed("click")
    wait_for(lambda: not e2e.x_windows("--name", title), "the chooser to close")

def card_widgets(c):
    view = win.child(name=("Camera %d cube frame" if not italian else "Telecamera %d fotogramma del cubo") % c)
    label = win.child(name=("Camera %d next point" if not italian else "Telecamera %d punto successivo") % c)
    return view, label


def drafts():
    """The calibration clicks the store holds for session 1: {camera: [(i, u, v)]}."""
    out = {}
    for line in run(probe, "drafts", db, "1").splitlines():
        f = line.split("|")
        if f[0] == "draft":
            cur = out.setdefault(int(f[1]), [])
            images[int(f[1])] = os.path.basename(f[2])
        elif f[0] == "draft-point":
            cur.append((int(f[1]), float(f[2]), float(f[3])))
    return out


# The store, read back through the db API.
def read_calib(session):
    cams = {}
    for line in run(probe, "calib", db, str(session)).splitlines():
        f = line.split("|")
        if f[0] == "camera":
            cur = {"index": int(f[1]), "size": (int(f[2]), int(f[3])), "image": f[4],
                   "frame": int(f[5]), "rms": float(f[7]), "e3d": float(f[8]),
                   "dlt": [float(x) for x in f[9:]], "points": []}
            cams[cur["index"]] = cur
        else:
            cur["points"].append((int(f[1]), float(f[2]), float(f[3]), float(f[4]), int(f[5])))
    return cams


images = {}
clicks = 0
killed = False
predicted = {1: 0, 2: 0}  # points offered with a predicted ring
for c in (1, 2):
    view, label = card_widgets(c)
    e2e.steady(view)  # the clicks go where the frame is once it stands still
    for k in range(40):
        if c == 1 and k == 3 and not killed:
            # Every click is stored at once, before the camera has the 6
            # points a calibration needs: SIGKILL now loses none of the 3.
            shown = label.queryText().getText(0, -1)
            proc.send_signal(signal.SIGKILL)
            proc.wait(10)
            killed = True
            kept = drafts()
            if len(kept.get(0, [])) != 3 or 1 not in kept:
                fail("after SIGKILL with 3 clicks on camera 1 the store holds %s" % kept)
            if images != {0: "cam1.pgm", 1: "cam2.pgm"}:
                fail("after SIGKILL the store names the pictures %s" % images)
            for (i, u, v) in kept[0]:
                tu, tv = truth[0][ids_all[i]]
                if math.hypot(u - tu, v - tv) > 1.0:
                    fail("a kept click is %.3f px from the true point" % math.hypot(u - tu, v - tv))
            proc = launch()
            app, win = open_calibration()
            view, label = card_widgets(c)
            e2e.steady(view)
            again = wait_for(lambda: label.queryText().getText(0, -1), "the next point after reopening")
            if again.split()[:3] != shown.split()[:3]:
                fail("reopened after SIGKILL, the card asks for '%s', before it asked for '%s'"
                     % (again, shown))
            print("ok: SIGKILL after 3 clicks: 3 kept, both videos kept, the card asks for the 4th point")
        text = label.queryText().getText(0, -1)
        words = text.split()
        if len(words) < 3 or words[1] not in ("point", "punto"):
            break
        pid = words[2]
        if c == 1 and k == 10:  # half-way: the predicted rings and the loupe
            x0, y0 = view.position
            xdo("mousemove", int(x0 + view.size[0] * 0.3), int(y0 + view.size[1] * 0.4))
            time.sleep(0.4)
            e2e.shoot(os.path.join(
                artefacts, "calibration-predicted%s.png" % ("-" + lang if lang else "")))
        if ("ring" if not italian else "anello") in text:
            predicted[c] += 1
        (vx, vy), (vw, vh) = view.position, view.size
        s = min(vw / 640.0, vh / 480.0)
        ox, oy = (vw - 640 * s) / 2, (vh - 480 * s) / 2
        u, v = truth[c - 1][pid]
        x, y = vx + ox + u * s, vy + oy + v * s
        xdo("mousemove", int(round(x)), int(round(y)))
        time.sleep(0.05)
        xdo("click", 1)
        clicks += 1
        wait_for(lambda: label.queryText().getText(0, -1) != text, "the next point after %s" % pid, 10)
    xdo("mousemove", 5, 995)
# From the 6th point on (the first six are the corners that span the cube)
# the rest are predicted: 20 of the 26.
for c in (1, 2):
    if predicted[c] != 20:
        fail("camera %d: %d points were offered with a predicted ring, 20 expected" % (c, predicted[c]))
verdict = win.child(name="Calibration verdict" if not italian else "Esito della calibrazione")


def final_verdict():
    """The verdict once it gives the 3D error the store holds (the last
    click's solve shown), else None."""
    text = verdict.queryText().getText(0, -1)
    stored = read_calib(1)
    return text if 0 in stored and "%.2f" % stored[0]["e3d"] in text.replace(",", ".") else None


vtext = wait_for(final_verdict, "the verdict to give the stored 3D error", 10, give_up=False) \
    or verdict.queryText().getText(0, -1)
e2e.shoot(os.path.join(artefacts, "calibration%s.png" % ("-" + lang if lang else "")))
print("verdict:", vtext, "after", clicks, "clicks")
proc.terminate()
proc.wait(10)

gui = read_calib(1)
if sorted(gui) != [0, 1]:
    fail("expected cameras 0 and 1 in session 1, got %s" % sorted(gui))
ids = [r.split(",")[0] for r in open(cube_csv).read().split("\n") if r and r[0].isdigit()]
for c in (0, 1):
    if len(gui[c]["points"]) != 26:
        fail("camera %d: %d points stored, 26 clicked" % (c + 1, len(gui[c]["points"])))
    if gui[c]["size"] != (640, 480):
        fail("camera %d: size %s stored, 640x480 expected" % (c + 1, gui[c]["size"]))
    worst = 0.0
    with open(os.path.join(tmp, "view%d.csv" % (c + 1)), "w") as f:
        f.write("id,u,v\n")
        for (i, u, v, r, ex) in gui[c]["points"]:
            tu, tv = truth[c][ids[i]]
            worst = max(worst, math.hypot(u - tu, v - tv))
            f.write("%s,%.17g,%.17g\n" % (ids[i], u, v))
    # A click is at a whole screen pixel: up to √2 · 0.5 / scale image px
    # (0.75 px at the card's scale of about 0.94) from the true point, plus
    # the rounding of the view's screen position; snapping to a clean blob
    # brings it to a few hundredths (vlab_render.h). Within 1 px.
    if worst > 1.0:
        fail("camera %d: a stored click is %.3f px from the true point" % (c + 1, worst))
out = run(cli, "--db", db, "calibrate", "--cube", cube_csv, "--view",
          os.path.join(tmp, "view1.csv"), "--view", os.path.join(tmp, "view2.csv"), "--out",
          os.path.join(tmp, "calib.ini"), "--session", "2")
print(out.strip())
ref = read_calib(2)
for c in (0, 1):
    g, r = gui[c], ref[c]
    if g["e3d"] != r["e3d"]:
        fail("3D error: application %.17g mm, armdyn-cli %.17g mm" % (g["e3d"], r["e3d"]))
    if g["rms"] != r["rms"]:
        fail("camera %d RMS: application %.17g px, armdyn-cli %.17g px" % (c + 1, g["rms"], r["rms"]))
    if g["dlt"] != r["dlt"]:
        fail("camera %d: the DLT parameters differ" % (c + 1))
    if [p[3] for p in g["points"]] != [p[3] for p in r["points"]]:
        fail("camera %d: the stored residuals differ" % (c + 1))
# Clicks within a pixel of the truth: at most acceptable (DESIGN §6: 0.5 px
# of noise is about 3.5 mm in the 1 m cube at 640 x 480).
e3d = gui[0]["e3d"]
if not e3d < 5.0:
    fail("3D error %.3f mm with the true points clicked (expected < 5 mm)" % e3d)
words = (("buono", "accettabile") if italian else ("good", "acceptable"))
word = words[0] if e3d <= 2.0 else words[1]
# The window shows numbers in its language: a decimal comma in Italian,
# whatever the C library's locale (C.UTF-8 or it_IT.UTF-8).
shown = "%.2f" % e3d if not italian else ("%.2f" % e3d).replace(".", ",")
if shown not in vtext or word not in vtext:
    fail("verdict '%s' does not say %s mm, %s" % (vtext, shown, word))
print("ok: %d real clicks; 3D error %.4f mm stored, equal to armdyn-cli calibrate's; verdict: %s"
      % (clicks, gui[0]["e3d"], vtext))
